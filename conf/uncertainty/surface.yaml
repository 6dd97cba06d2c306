# The controller's nominal surface lies 5 mm beyond the true one (into the material), on top of any
# offset the task itself has (HF95, HF96, J). On the circle task this adds to task.surface_offset.
defaults:
  - uncertainty_schema
  - _self_
name: surface
surface_offset: 0.005        # m, along n1
