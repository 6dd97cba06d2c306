# The controller's k_e is half the truth (HF95, HF96, J).
defaults:
  - uncertainty_schema
  - _self_
name: stiffness
ke_scale: 0.5
