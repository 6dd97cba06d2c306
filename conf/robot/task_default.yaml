# The robot the task names as its default (task.robot).
defaults:
  - robot_schema
  - _self_
name: ${task.robot}
