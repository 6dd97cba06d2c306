# Adaptive fuzzy contour following (Hsu & Fu 1996, docs/controllers.md#afcf): F = K s + f_d + f_e + f_s on the moving
# frame and desired position the ellipse task builds, with the decentralized adaptive fuzzy compensator
# shared with afhc. HF96 prints no gains: afhc's (docs/controllers.md#afhc), with the two departures below (mechanisms
# in reports/notes/hsufu1996.md).
defaults:
  - afcf_schema
  - _self_
name: afcf
k: [2000.0, 2000.0, 2000.0]  # N/(m/s), K on the sliding vector (normal, n2, n3)
lam: [30.0, 30.0, 30.0]      # 1/s, Lambda
gamma: [20000.0, 20000.0, 20000.0]   # fuzzy adaptation gain, N/(m/s) per s
deadzone: [-0.0005, 0.0005]  # m/s, [alpha, beta] of the update deadzone
x_universe: [[-0.080, 0.080], [-0.080, 0.080], [-0.040, 0.040]]   # m, world x, y, z of the tool about `origin`
s_universe: [-0.1, 0.1]      # m/s
n_sets: 21                   # triangular sets per input (21 x 21 rules per axis)
rotation:                    # tilt axes of the 5-DOF arm (rotation axes of the 6-DOF one)
  k: 20.0                    # N m/(rad/s)
  lam: 30.0                  # 1/s
  gamma: 200.0               # N m/(rad/s) per s
  deadzone: [-0.0005, 0.0005]   # rad/s
  x_universe: [-0.05, 0.05]  # rad, tilt of the tool axis from the desired one
  s_universe: [-2.0, 2.0]    # rad/s (afhc: 0.5; at 0.5 the learned tilt slope chatters at 1 kHz in lap 3)
fuzzy: true                  # false: no fuzzy term (PD on s only)
compensator_frame: world     # world: HF96's {W} axes, x_c = tool position - origin | task: moving-frame axes
origin: null                 # m, [x, y, z] of the world-frame inputs; null = the task's nominal path centre
stiffness_damping: true      # HF96 eq. (14) f_e = (k_e/lambda_1) n1 n1^T de/dt (reconstruction, as in afhc)
slope_bound: axis            # axis: each compensator axis's own loop figure T (K + slope)/m stays below
                             # slope_bound_fraction x 2 at the current pose, every 10 ms (docs/sampling.md) | coupled: the
                             # coupled figure (caps world x, lap-3 force RMS 1.16 -> 1.46 N) | none: HF96's unbounded update
slope_bound_fraction: 0.7    # fraction of the zero-order-hold limit 2 the bounded figure may use
gravity_compensation: true   # add g_hat(q) (HF96 uses none: without it gravity pulls the tool off the wall at 0.14 s)
