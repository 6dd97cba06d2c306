# The controller knows everything, friction included (a reference, not a paper case).
defaults:
  - uncertainty_schema
  - _self_
name: exact
friction_modelled: true
