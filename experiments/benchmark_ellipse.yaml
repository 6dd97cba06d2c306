# @package _global_
# The benchmark on the ellipse task: every controller that builds on it, with its own gains (the papers'
# for the papers' controllers, the defaults for the baselines), over one 4 s lap of the 12 s task (so no lap-by-lap contour correction yet).
# Evaluation draws uncertainty.seed = 0, 1, 2 of the 30 % mass/inertia error (the tuning used 1000, 1001),
# run as one batch per cell (draws=3: one run directory, every draw in its draws.parquet).
#   fsmc-lab run -m +experiment=benchmark_ellipse hydra/launcher=joblib
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: smc

experiment: benchmark
record: false
draws: 3                       # uncertainty.seed 0, 1, 2
task:
  duration: 4.0                # s, one 4 s lap of the 12 s task (so no lap-by-lap contour correction yet)

hydra:
  sweeper:
    params:
      controller: smc,fsmc1,fsmc2,afhc,afcf,fsmhic,hybrid_pi,impedance
