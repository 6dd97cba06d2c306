# Joint torque disturbance on top of the M99 mass/inertia error.
defaults:
  - mass30
  - _self_
name: disturbance
disturbance_amplitude: 1.0   # N m
disturbance_frequency: 1.0   # Hz
