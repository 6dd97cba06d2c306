# Controller model = plant inertia; the plant keeps joint friction the controller does not model.
defaults:
  - uncertainty_schema
  - _self_
name: none
