# @package _global_
# HF96 ellipse: storing the contour by polar angle (docs/tasks.md#ellipse, default) against HF96's literal "same phase"
# x_{k+1}(t) = x_s(t - T), which replays the previous lap's timing and adds the tool's lag every lap.
#   fsmc-lab run -m +experiment=hsufu1996_storage hydra/launcher=joblib
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afcf

experiment: hsufu1996_storage
record: false

hydra:
  sweeper:
    params:
      controller: afcf,fsmc2
      task.contour_storage: polar,phase
