# Fuzzy sliding mode hybrid impedance control by VSMRC (J §III, docs/controllers.md#fsmhic). Per-axis lists are for the
# 6-DOF task vector (normal, tangential n2, tangential n3, rotations about n1, n2, n3); the 3-link arm
# uses the first 3 values, the 5-DOF arm the first 5.
defaults:
  - fsmhic_schema
  - _self_
name: fsmhic
reaching: fuzzy              # fuzzy: J Table 1 | sign: -E sgn(s_s) (J eq. 30) | saturation: -E sat(s_s/boundary_layer)
selection: [0, 1, 1, 1, 1, 1]                         # S: 1 = position axis, 0 = force axis
desired_inertia: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]       # M_d, kg (kg m^2)
desired_damping: [150.0, 126.5, 126.5, 60.0, 60.0, 60.0]   # C_d, N s/m (N m s/rad); 126.5 = 2 sqrt(K_d M_d)
desired_stiffness: [0.0, 4000.0, 4000.0, 900.0, 900.0, 900.0]  # K_d, N/m (N m/rad); 0 on the force axis
compensator_a: -1.0          # A = a I, 1/s (negative semi-definite)
f1: 20.0                     # F1 = f1 I, 1/s
f2: 1.0                      # F2 = f2 I (non-singular)
reaching_gain: [20.0, 20.0, 20.0, 2.0, 2.0, 2.0]      # E, N (N m)
sliding_damping: null        # D diagonal, N s/m (N m s/rad); null = sliding_damping_scale * diag(M_r(q0))
sliding_damping_scale: 100.0 # 1/s
s_normalization: [0.02, 0.02, 0.02, 0.05, 0.05, 0.05] # m/s (rad/s): s_s is divided by this
boundary_layer: [0.02, 0.02, 0.02, 0.05, 0.05, 0.05]  # phi, m/s (rad/s), of the saturation law (slope E/phi = the fuzzy law's E/sigma)
sdot_normalization_factor: 3.0   # ds_s/dt is divided by factor * E_i / M_r,ii(q0)
sdot_filter_time_constant: 0.005 # s, low-pass of the backward difference of s_s
z_initial: sliding           # sliding: z(0) makes s_s(0) = 0 | zero: z(0) = 0
tangential_force_error: true # J eq. 17: friction stays in e_f on position axes (floor mu F_d / K_d)
robust_gain: 0.0             # K of the robust term (J Theorem 3.1); 0 = off (docs/controllers.md#fsmhic)
robust_inertia_error: 0.3    # relative bound on M_r in delta_T
robust_gravity_error: 0.3    # relative bound on G_r in delta_T
robust_bound: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]          # N (N m), constant part of delta_T
singular_condition: 100.0    # cond(J) above which metrics flag near_singularity
condition_start: tracked     # cond(J)'s Jacobi SVD from the last sample's singular vectors | fresh: from J
cores: [-1.0, -0.666667, -0.333333, 0.0, 0.333333, 0.666667, 1.0]   # NB NM NS ZE PS PM PB, both inputs
output_sets: {NB: -1.0, NM: -0.666667, NS: -0.333333, ZE: 0.0, PS: 0.333333, PM: 0.666667, PB: 1.0}
table:                       # J Table 1 as printed: rows ds_s = PB ... NB, columns s_s = PB ... NB
  - [NB, NB, NB, ZE, ZE, ZE, ZE]
  - [NB, NB, NB, ZE, ZE, ZE, PS]
  - [NB, NB, NM, ZE, ZE, PS, PM]
  - [NB, NM, NS, ZE, PS, PM, PB]
  - [NM, NS, ZE, ZE, PM, PB, PB]
  - [NS, ZE, ZE, ZE, PB, PB, PB]
  - [ZE, ZE, ZE, ZE, PB, PB, PB]
