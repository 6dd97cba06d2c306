# FSMC2 with the literal reconstruction of M99 Table 2, kept for the record: rows M and P step from PM|NM
# and PB|NB straight across s_p = 0, so their slope dy/d(s/phi) is 2.5 and 3.5 and K_d T = 2.76 / 3.87 at
# 2 kHz with M99's gains, past the zero-order-hold limit 2: the torque chatters at the Nyquist frequency of
# the controller (docs/sampling.md). The default fsmc2.yaml crosses through PS|NS in those rows.
defaults:
  - fsmc2
  - _self_
name: fsmc2_literal
table:                       # rows: d = Z, S, M, P; columns: s_p = NH ... PH
  - [PB, PM, PS, Zp, Zn, NS, NM, NB]
  - [PB, PB, PM, PS, NS, NM, NB, NB]
  - [PB, PB, PB, PM, NM, NB, NB, NB]
  - [PB, PB, PB, PB, NB, NB, NB, NB]
