# @package _global_
# The benchmark on the circle task, tuned rows: hybrid_pi and impedance with the gains their Optuna
# studies chose for this task (gain_set=tuned, conf/gains/tuned/), on the same draws and horizon as
# benchmark_circle.yaml.
# Evaluation draws uncertainty.seed = 0, 1, 2 of the 30 % mass/inertia error (the tuning used 1000, 1001),
# run as one batch per cell (draws=3: one run directory, every draw in its draws.parquet).
#   fsmc-lab run -m +experiment=benchmark_circle_tuned hydra/launcher=joblib
defaults:
  - override /task: circle
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: hybrid_pi
  - override /gain_set: tuned          # the base config builds too; the sweep names gain_set for the report

experiment: benchmark
record: false
draws: 3                       # uncertainty.seed 0, 1, 2
task:
  duration: 4.0                # s, one 4 s lap of the 12 s task

hydra:
  sweeper:
    params:
      controller: hybrid_pi,impedance
      gain_set: tuned
