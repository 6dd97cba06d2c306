# Sliding mode with boundary layer (M99 §4.1, eqs. 18-21). Gains per position axis (normal, tangential y, z).
defaults:
  - sliding_mode_schema
  - _self_
name: smc
gains: paper                 # paper: printed G, K | design: eqs. 22-25 from the configured uncertainty
lam: [50.0, 50.0, 50.0]      # 1/s, sliding-line slope lambda
phi: [0.005, 0.005, 0.005]   # m/s, boundary layer (lambda * 0.1 mm precision)
k: [22.67, 25.21, 28.32]     # m/s^2, switching gain K (M99 §5)
g: [0.485, 0.439, 0.389]     # G, inverse of the estimated control gain (M99 §5)
eta: 0.1                     # m/s^2, reaching margin for gains=design
rotation:                    # orientation axes of 5/6-DOF robots (our choice, within the 2 kHz sampling limit)
  lam: 50.0                  # 1/s
  phi: 0.05                  # rad/s
  k: 50.0                    # rad/s^2
  g: 0.5
