# Hogan impedance control (docs/controllers.md#baselines): F = K (x_0 - x) - B de + gravity compensation, equilibrium
# behind the surface. Per-axis lists as in fsmhic.yaml (6-DOF order).
defaults:
  - impedance_schema
  - _self_
name: impedance
stiffness: [1000.0, 20000.0, 20000.0, 300.0, 300.0, 300.0]  # K, N/m (N m/rad); K_n = first value
damping: [400.0, 800.0, 800.0, 12.0, 12.0, 12.0]      # B, N s/m (N m s/rad)
equilibrium: series          # series: x_0 = x_d + f_d/K_n (f = f_d at x_d) | literal: x_0 = x_d (f_d/k_e behind)
