# RK4 integrator; dt, control period and duration default to the task's.
defaults:
  - sim_schema
  - _self_
dt: ${task.dt}               # s
control_period: ${task.control_period}   # s, multiple of dt
duration: ${task.duration}   # s
control_mode: zoh            # zoh: sampled + zero-order hold | per_stage: law at every RK4 stage
max_joint_speed: 30.0        # rad/s, divergence threshold
max_penetration: 0.05        # m, divergence threshold
sse_sample_period: 0.001     # s, force SSE sampling (M99: 1 ms)
backend: fast                # fast: compiled kernels (numba, fsmc_lab/kernels) | python: the readable reference
dynamics: compiled          # fast backend's dynamics: compiled (numba ABA, one call per RK4 step) | pinocchio (pin.aba per stage)
loop: compiled               # fast backend's loop: compiled (one kernel from the first step to the last, where every part has one) | python (the loop in Python over the kernels)
law: compiled                # fast backend's control law: compiled (the law's kernel, where it has one) | python (the controller's step in Python)
