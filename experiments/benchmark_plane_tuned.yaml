# @package _global_
# The benchmark on the plane task, tuned rows: hybrid_pi and impedance with the gains their Optuna
# studies chose for this task (gain_set=tuned, conf/gains/tuned/), on the same draws and horizon as
# benchmark_plane.yaml.
# Evaluation draws uncertainty.seed = 0, 1, 2 of the 30 % mass/inertia error (the tuning used 1000, 1001),
# run as one batch per cell (draws=3: one run directory, every draw in its draws.parquet).
#   fsmc-lab run -m +experiment=benchmark_plane_tuned hydra/launcher=joblib
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: hybrid_pi
  - override /gain_set: tuned          # the base config builds too; the sweep names gain_set for the report

experiment: benchmark
record: false
draws: 3                       # uncertainty.seed 0, 1, 2

hydra:
  sweeper:
    params:
      controller: hybrid_pi,impedance
      gain_set: tuned
