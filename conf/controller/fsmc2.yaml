# Two-input fuzzy sliding mode (M99 Fig. 2, eq. 13, Table 2 as reconstructed in docs/controllers.md#fsmc2).
# Inputs on the normalized phase plane: s_p = (e_N + de_N)/sqrt2 in [-sqrt2, sqrt2] and
# d = d_gain * |de_N - e_N|/sqrt2 in [0, sqrt2].
defaults:
  - smc
  - _self_
name: fsmc2
d_gain: 1.0                  # G_d, normalization gain of d (M99 leaves it open; 1 = literal reading)
cores_sp: [-1.414214, -1.010153, -0.606092, -0.202031, 0.202031, 0.606092, 1.010153, 1.414214]  # NH NM NL Zn Zp PL PM PH
cores_d: [0.0, 0.2, 0.5, 1.414214]                       # Z S M P
output_sets: {NB: -1.0, NM: -0.714286, NS: -0.428571, Zn: -0.142857, Zp: 0.142857, PS: 0.428571, PM: 0.714286, PB: 1.0}
# Rows: d = Z, S, M, P; columns: s_p = NH ... PH (bracketed Z-row cells least readable). Rows M and P
# cross s_p = 0 through PS|NS (the literal reconstruction has PM|NM and PB|NB there, controller=fsmc2_literal):
# the steepest row then has dy/d(s/phi) = 1.5, K_d T = 1.66 at 2 kHz with M99's gains, inside the
# zero-order-hold limit 2 (docs/sampling.md); the literal table reaches 3.87 and chatters at 1 kHz.
table:
  - [PB, PM, PS, Zp, Zn, NS, NM, NB]
  - [PB, PB, PM, PS, NS, NM, NB, NB]
  - [PB, PB, PB, PS, NS, NB, NB, NB]
  - [PB, PB, PB, PS, NS, NB, NB, NB]
