# @package _global_
# The benchmark on the tilted_plane task, tuned rows: hybrid_pi and impedance with the gains their Optuna
# studies chose for this task (gain_set=tuned, conf/gains/tuned/), on the same draws and horizon as
# benchmark_tilted_plane.yaml.
# Evaluation draws uncertainty.seed = 0, 1, 2 of the 30 % mass/inertia error (the tuning used 1000, 1001),
# run as one batch per cell (draws=3: one run directory, every draw in its draws.parquet).
#   fsmc-lab run -m +experiment=benchmark_tilted_plane_tuned hydra/launcher=joblib
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: mass30
  - override /controller: hybrid_pi
  - override /gain_set: tuned          # the base config builds too; the sweep names gain_set for the report

experiment: benchmark
record: false
draws: 3                       # uncertainty.seed 0, 1, 2
task:
  duration: 6.0                # s, 6 s of the 20 s task: approach, impact, speed ramp and one lap

hydra:
  sweeper:
    params:
      controller: hybrid_pi,impedance
      gain_set: tuned
