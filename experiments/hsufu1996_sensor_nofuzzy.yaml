# @package _global_
# The no-fuzzy row of hsufu1996_sensor (same set-up): afcf with its adaptive fuzzy
# compensator off (K s + f_d + f_e only, plus gravity compensation), the ablation every contour/force row
# of that experiment is checked against.
#   fsmc-lab run -m +experiment=hsufu1996_sensor_nofuzzy
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: sensor
  - override /controller: afcf

experiment: hsufu1996_sensor_nofuzzy
record: false
task:
  ke_nominal: 7500.0         # N/m, the controller's k_e (truth 10 000)
uncertainty:
  sensor_noise: 0.5          # N, white noise per axis
  sensor_bias: [0.2, 0.2, 0.0]   # N, world axes
  sensor_delay: 2            # control samples (1 ms at 2 kHz)
hydra:
  sweeper:
    params:
      controller.fuzzy: choice(false)   # single value: the ablation
