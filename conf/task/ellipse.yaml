# HF96 ellipse task (docs/tasks.md#ellipse): follow the contour of an elliptic cylinder whose shape, centre and
# orientation are unknown to the controller, with a moving task frame from the measured force and the
# repetitive contour correction (lap-by-lap update of the virtual desired contour), tool pointing down.
defaults:
  - ellipse_schema
  - _self_
name: ellipse
robot: arm5dof               # default robot (PUMA links 1-5, tool 0.15 m along z5); 3-link: position only
dt: 0.0005                   # s, RK4 step
control_period: 0.0005       # s, controller at 2 kHz
duration: 12.0               # s, three laps
ke: 10000.0                  # N/m, true stiffness (HF96: 10 N/mm)
be: 0.0                      # N s/m
ke_nominal: null             # N/m, the controller's k_e; null = the truth (known in HF96); x uncertainty.ke_scale
semi_axes: [0.060, 0.045]    # m, true semi-axes [a, b] (HF96's are unreadable; docs/tasks.md#ellipse default)
center: [0.50, 0.0]          # m, true centre [x, y]
angle_deg: 0.0               # deg, true orientation of the semi-axis a about z
nominal_center: [0.50, 0.0]  # m, centre the controller is told: initial circle and pole of the polar storage
radius: 0.05                 # m, initial virtual circle (HF96: 50 mm); needs R > a - b^2/a (checked)
period: 4.0                  # s per lap (HF96: x = 50 cos(0.5 pi t) mm)
table_height: 0.465          # m, z_t: cylinder bottom (path 0.475-0.525 m: cond(J) ~7 with the tool down, docs/robots.md#arm5dof)
cylinder_height: 0.07        # m, the cylinder spans [z_t, z_t + 0.07] (docs/tasks.md#ellipse: keeps the path off the rims)
path_base: 0.01              # m, z_0 = z_t + 0.01
height_amplitude: 0.025      # m, z = z_0 + 0.025 (1 - cos theta) (HF96)
force_final: 10.0            # N, f_d = F - F_s exp(-t/tau_f) (HF96: 10 - 5 exp(-t))
force_step: 5.0              # N, F_s; f_d(0) = 5 N is the initial contact force
force_time_constant: 1.0     # s, tau_f
force_threshold: 0.5         # N, below it n1 is held and no contact point is recorded
contour_storage: polar       # polar: by polar angle about nominal_center (docs/tasks.md#ellipse) | phase: HF96's same phase
harmonics: 8                 # harmonics of the least-squares periodic fit of the stored contour
min_coverage: 0.75           # fraction of a turn the stored points must cover to replace the contour
speed_ratio_warn: 3.0        # warn when the contact point runs this many times faster (docs/tasks.md#ellipse curvature check)
q_guess:                     # rad, IK seed of the start pose per robot (elbow up, wrist flipped)
  arm5dof: [0.271, 0.807, -3.309, 0.0, -0.639]
  puma560: [0.271, 0.706, -3.289, 0.0, -0.558, 0.0]
  puma560_3link: [0.271, 0.494, -3.210]
