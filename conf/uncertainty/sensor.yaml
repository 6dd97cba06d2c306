# Force-sensor noise on top of the M99 mass/inertia error.
defaults:
  - mass30
  - _self_
name: sensor
sensor_noise: 0.1            # N, white noise per axis (seeded)
