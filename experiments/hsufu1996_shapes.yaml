# @package _global_
# HF96 ellipse: the truth is configuration. Other shapes (round 55 x 50 mm, thin 65 x 40 mm) and centres
# (the controller is still told a 50 mm circle about (0.50, 0)), all rotated 10 deg. The contour
# correction must land on each within a lap. (65 x 40 about these centres: the contact point runs 3-5x
# faster in lap 1, the curvature check warns.)
#   fsmc-lab run -m +experiment=hsufu1996_shapes hydra/launcher=joblib
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afcf

experiment: hsufu1996_shapes
record: false
task:
  angle_deg: 10.0

hydra:
  sweeper:
    params:
      controller: afcf,fsmc2
      task.semi_axes: "[0.055,0.050],[0.065,0.040]"
      task.center: "[0.505,-0.004],[0.502,0.003]"
