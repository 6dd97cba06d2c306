# HF95 circle task (docs/tasks.md#circle): press f_d = 10(1 - e^-t) N on a horizontal surface of unknown
# stiffness and position while drawing a 0.05 m circle (period 4 s) with the tool pointing down.
defaults:
  - circle_schema
  - _self_
name: circle
robot: arm5dof               # default robot (PUMA links 1-5, tool 0.15 m along z5)
dt: 0.0005                   # s, RK4 step (HF95: fixed 0.5 ms)
control_period: 0.0005       # s, controller at 2 kHz
duration: 12.0               # s, three laps
ke: 10000.0                  # N/m, true stiffness (HF95), unknown to the controller
be: 0.0                      # N s/m
ke_nominal: 5000.0           # N/m, what the controller is told (afhc: k_e_hat(0), HF95)
surface_offset: 0.005        # m, true surface displaced from the nominal one towards the tool (HF95 x_s = 5 mm)
center: [0.50, 0.0, 0.50]    # m, circle centre on the true surface (cond(J) 6.9-7.3 with the tool down, docs/robots.md#arm5dof)
radius: 0.05                 # m
period: 4.0                  # s per lap (also the window of the per-period metrics)
speed_profile: jump          # jump: theta = omega t from rest (HF95's x_d(t)) | ramp: smooth speed ramp
ramp_time: 1.0               # s, duration of the speed ramp (ramp only)
force_final: 10.0            # N, f_d = F (1 - exp(-t/tau_f))
force_time_constant: 1.0     # s, tau_f
q_guess: [0.276, 0.871, -3.346, 0.0, -0.666]   # rad, IK seed (elbow up, wrist flipped: joints 15-25 deg from limits)
