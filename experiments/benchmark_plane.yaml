# @package _global_
# The benchmark on the plane task: every controller that builds on it, with its own gains (the papers'
# for the papers' controllers, the defaults for the baselines), over the whole 3 s task;
# afhc is refused on this task (it runs on the 5-DOF tool-axis arm only).
# Evaluation draws uncertainty.seed = 0, 1, 2 of the 30 % mass/inertia error (the tuning used 1000, 1001),
# run as one batch per cell (draws=3: one run directory, every draw in its draws.parquet).
#   fsmc-lab run -m +experiment=benchmark_plane hydra/launcher=joblib
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: smc

experiment: benchmark
record: false
draws: 3                       # uncertainty.seed 0, 1, 2

hydra:
  sweeper:
    params:
      controller: smc,fsmc1,fsmc2,afcf,fsmhic,hybrid_pi,impedance
