# J tilted plane (docs/tasks.md#tilted_plane): free-space approach, impact, then a 0.05 m circle at F_d = 10 N
# on a plane tilted 30° about world y, with friction mu = 0.2. Placement and timing are our reconstruction.
defaults:
  - tilted_plane_schema
  - _self_
name: tilted_plane
robot: puma560               # default robot (6-DOF, tool 0.10 m)
dt: 0.001                    # s, RK4 step (J: 1 ms)
control_period: 0.001        # s, 1 kHz: fsmhic's fastest loop has omega*T ~ 0.3 (sampling_figure), far below 2
duration: 20.0               # s (J: 20 s)
ke: 10000.0                  # N/m, true stiffness (unknown to fsmhic, which does not use it)
be: 0.0                      # N s/m
ke_nominal: null             # N/m, k_e told to the implicit-force controllers (smc, impedance); null = truth
friction: 0.2                # mu (J)
friction_smoothing: 0.001    # m/s, v_eps of the smoothed friction direction
angle_deg: 30.0              # deg, tilt about world y (J: not given)
center: [0.45, 0.0, 0.60]    # m, point of the plane and circle centre (checked placement, docs/tasks.md#tilted_plane)
radius: 0.05                 # m
force: 10.0                  # N, F_d (constant from t = 0: it drives fsmhic's approach)
start_height: 0.019          # m, h0: start above the circle's first point along the normal (sets t_imp)
circle_start: 1.0            # s, circle starts after the impact has settled
circle_ramp: 1.0             # s, smooth angular-speed ramp (cycloidal step)
circle_period: 4.0           # s per lap at full speed
impact_settle: 0.2           # s, impact transient left out of the "after impact" metrics
q_guess: [0.2749, 0.9198, -3.3387, 0.1443, -1.2332, 0.1915]   # rad, IK start (checked pose, docs/tasks.md#tilted_plane)
q_initial: null              # rad, explicit start pose (J's [0.22, 2.1, 2.5, 0, 2.43, -0.28] is refused)
initial_offset: [0.0, 0.0, 0.0]   # m, start displacement in the task frame (n1, n2, n3)
max_condition: 30.0          # refuse a start pose with cond(J) above this
joint_margin_deg: 5.0        # deg, refuse a start pose closer than this to a joint limit
