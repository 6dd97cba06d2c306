# Full 6-DOF PUMA 560 (J) (docs/robots.md#puma560).
defaults:
  - robot_schema
  - _self_
name: puma560
tool_length: 0.10            # m, tool point along z6
# N m, peak joint torques of PUMA joints 1-6: the plant applies the commanded torque clipped to +-these.
# The figures commonly used with Corke's PUMA model, attributed to Armstrong, Khatib & Burdick (ICRA 1986,
# "maximum torque") - not checked against a primary source (fsmc_lab/core/robots/puma560.py).
# null = no actuator limits (the papers' literal reading).
torque_limits: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]
