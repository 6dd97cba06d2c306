# PUMA 560 links 1-3, tool point at the wrist centre (M99) (docs/robots.md#puma560_3link).
defaults:
  - robot_schema
  - _self_
name: puma560_3link
lump_wrist: false            # true: links 4-6 (1.25 kg) as a point mass at the wrist centre
# N m, peak joint torques of PUMA joints 1-3: the plant applies the commanded torque clipped to +-these.
# The figures commonly used with Corke's PUMA model, attributed to Armstrong, Khatib & Burdick (ICRA 1986,
# "maximum torque") - not checked against a primary source (fsmc_lab/core/robots/puma560.py).
# null = no actuator limits (the papers' literal reading).
torque_limits: [97.6, 186.4, 89.4]
