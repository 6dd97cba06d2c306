# M99 plane task (docs/tasks.md#plane): press 10 N on the plane x = 0.30 m while drawing a 0.05 m circle.
defaults:
  - plane_schema
  - _self_
name: plane
robot: puma560_3link         # default robot
dt: 0.0005                   # s, RK4 step
control_period: 0.0005       # s, controller at 2 kHz (K_d*T < 2, docs/sampling.md#the-loop-figure)
duration: 3.0                # s
ke: 10000.0                  # N/m, true environment stiffness
be: 0.0                      # N s/m, true environment damping
ke_nominal: null             # N/m, controller's k_e (null = the true value, as in M99)
surface_x: 0.30              # m
force_peak: 10.0             # N
force_rise: 0.25             # s, cycloidal 0 -> peak
force_release_start: 2.75    # s
force_release: 0.25          # s, cycloidal peak -> 0
center: [0.30, 0.972]        # m, (y, z) of the circle on the plane (reconstruction, docs/tasks.md#plane)
radius: 0.05                 # m (0 = hold the start point)
q_guess: [1.194, -0.314, 0.303]   # rad, IK seed of the start pose (3-link arm; first 3 joints otherwise)
