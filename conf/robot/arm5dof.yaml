# PUMA 560 links 1-5 standing in for the NTU 5-DOF arm of HF95/HF96 (docs/robots.md#arm5dof).
defaults:
  - robot_schema
  - _self_
name: arm5dof
tool_length: 0.15            # m, tool point along z5
# N m, peak joint torques of PUMA joints 1-5: the plant applies the commanded torque clipped to +-these.
# The figures commonly used with Corke's PUMA model, attributed to Armstrong, Khatib & Burdick (ICRA 1986,
# "maximum torque") - not checked against a primary source (fsmc_lab/core/robots/puma560.py).
# null = no actuator limits (the papers' literal reading).
torque_limits: [97.6, 186.4, 89.4, 24.2, 20.1]
