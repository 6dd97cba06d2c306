# @package _global_
# HF96 contour learning as a test of the controller: the controller is told k_e_hat = 7500 N/m (truth
# 10 000) and reads a force sensor with 0.5 N white noise per axis, a 0.2 N bias on world x and y (0.28 N,
# below the task's 0.5 N frame threshold) and a 2-sample (1 ms) delay, on top of the 30 % model error.
# With k_e known and a perfect sensor every contact point x_s = x_p - f/k_e is exact for any controller that
# keeps contact (hsufu1996.yaml), so the lap-2 contour says nothing about afcf. Here x_s carries
# f (1/k_e_hat - 1/k_e) (0.333 mm at 10 N), bias/k_e_hat and the noise, so the contour per lap (HF96 Fig. 7)
# depends on how well each controller holds the force. afcf with and without its fuzzy term against smc and
# hybrid_pi; afcf's no-fuzzy row is in hsufu1996_sensor_nofuzzy.yaml.
#   fsmc-lab run -m +experiment=hsufu1996_sensor
#   fsmc-lab run -m +experiment=hsufu1996_sensor_nofuzzy
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: sensor
  - override /controller: afcf

experiment: hsufu1996_sensor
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
      controller: afcf,smc,hybrid_pi
