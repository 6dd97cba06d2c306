# Raibert-Craig hybrid position/force control (docs/controllers.md#baselines): PD on position axes, PI + feedforward +
# damping on the normal force, gravity compensation. Per-axis lists as in fsmhic.yaml (6-DOF order).
defaults:
  - hybrid_pi_schema
  - _self_
name: hybrid_pi
selection: [0, 1, 1, 1, 1, 1]                         # 1 = position axis, 0 = force axis (normal only)
stiffness: [0.0, 20000.0, 20000.0, 300.0, 300.0, 300.0]  # K_p, N/m (N m/rad)
damping: [0.0, 800.0, 800.0, 12.0, 12.0, 12.0]        # K_v, N s/m (N m s/rad)
force_proportional: 2.0      # K_fp
force_integral: 50.0         # K_fi, 1/s
force_damping: 600.0         # K_fv, N s/m, active damping on the force axis
integral_limit: 50.0         # N, anti-windup clamp of the integral term
