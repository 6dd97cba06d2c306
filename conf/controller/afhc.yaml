# Adaptive fuzzy hybrid force/position control (Hsu & Fu 1995, docs/controllers.md#afhc): stiffness/surface estimation,
# virtual desired position, PD on the sliding vector plus a decentralized adaptive fuzzy compensator.
# Gains: docs/controllers.md#afhc (HF95 prints none). Position axes: normal, n2, n3; tilt axes under `rotation`.
defaults:
  - afhc_schema
  - _self_
name: afhc
k: [2000.0, 2000.0, 2000.0]  # N/(m/s), PD gain K on the sliding vector
lam: [30.0, 30.0, 30.0]      # 1/s, Lambda
gamma: [20000.0, 20000.0, 20000.0]   # fuzzy adaptation gain, N/(m/s) per s
deadzone: [-0.0005, 0.0005]  # m/s, [alpha, beta] of the update deadzone
x_universe: [[-0.020, 0.030], [-0.070, 0.070], [-0.070, 0.070]]   # m: x_c1 from the nominal surface; x_c2, x_c3 from the centre
s_universe: [-0.1, 0.1]      # m/s (narrower universes let the learned slope reach the sampling limit)
n_sets: 21                   # triangular sets per input (21 x 21 rules per axis)
rotation:                    # tilt axes of the 5-DOF arm
  k: 20.0                    # N m/(rad/s)
  lam: 30.0                  # 1/s
  gamma: 200.0               # N m/(rad/s) per s
  deadzone: [-0.0005, 0.0005]   # rad/s (our choice, same number as the position axes)
  x_universe: [-0.05, 0.05]  # rad, tilt of the tool axis from the desired one (-e_m, docs/robots.md#five-dof-tilt-coordinates)
  s_universe: [-0.5, 0.5]    # rad/s
fuzzy: true                  # false: no fuzzy term (PD + stiffness adaptation only)
gamma_ke: 2.0e7              # gamma_1 of d(ke_hat)/dt = gamma_1 e_p x_c1
gamma_xi: 20.0               # gamma_2 of d(xi_hat)/dt = -gamma_2 e_p, 1/s
ke_min: 1000.0               # N/m, sigma of the projection ke_hat >= sigma
ke_initial: null             # N/m, ke_hat(0); null = the task's nominal k_e (circle: 5000, HF95)
xi_initial: 0.0              # N, xi_hat(0) (HF95)
xd_rate_includes_adaptation: true   # rate of x_d1_hat includes the d(ke_hat)/dt, d(xi_hat)/dt terms
stiffness_damping: true      # HF95 eq. (4) term (ke_hat/lambda_1) de_1/dt on the normal axis (reconstruction)
slope_bound: coupled         # coupled: the coupled loop figure T max Re eig(H^-1 (K + slopes)) stays below
                             # slope_bound_fraction x 2 at the current pose, every 10 ms (docs/sampling.md) | axis: each
                             # axis on its own (not enough on the circle) | none: the unbounded update of HF95
slope_bound_fraction: 0.8    # fraction of the zero-order-hold limit 2 the bounded figure may use
gravity_compensation: false  # add g_hat(q) of the controller's model (HF95's simulation uses no model terms)
