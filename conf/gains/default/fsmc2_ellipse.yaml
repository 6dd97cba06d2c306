# @package _global_
# fsmc2 on the HF96 ellipse: G_d = 0.5 instead of the file's 1.0, chosen after a sweep (below), because with
# G_d = 1 the tangent axis (task axis 1) sits in the steep rows of Table 2 and chatters at the Nyquist
# frequency: at the visited states K_d T (both table inputs moving with the velocity error, docs/sampling.md)
# is above 2 for 3.0 % of the samples, period-2 share of the torque variation 0.74, high-frequency torque RMS
# 2.22 N m. With G_d = 0.5: 0.35 % of the samples, share 0.03, 0.77 N m — at a higher force SSE (595 against
# 361 N², the chattering run pressed harder). Swept on the default ellipse (mass30, 12 s): G_d 0.5 / 0.7 / 1.0
# gave shares 0.03 / 0.27 / 0.74; phi x1.25 / x1.5 gave 0.23 / 0.10 (HF RMS 1.88 / 2.05 N m). The first
# setting under the 1 % visited-state threshold was kept. controller.d_gain=1.0 restores the file's value.
controller: {d_gain: 0.5}
gains:
  controller: fsmc2
  task: ellipse
  chosen_after: a sweep of controller.d_gain (0.5, 0.7, 1.0) and controller.phi (x1, x1.25, x1.5) on the ellipse
