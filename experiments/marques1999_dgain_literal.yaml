# @package _global_
# M99 sensitivity of FSMC2/SMC to the d-normalization gain G_d with the literal reconstruction of Table 2
# (controller fsmc2_literal: rows M and P step PM|NM and PB|NB straight across s_p = 0) beside the default
# table's sweep in marques1999_dgain.yaml. Draw 0, 2 kHz ZOH; SMC is the marques1999 reference row.
# Published FSMC2/SMC = 0.43.
#   fsmc-lab run -m +experiment=marques1999_dgain_literal
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: fsmc2_literal

experiment: marques1999_dgain_literal
record: false

hydra:
  sweeper:
    params:
      controller.d_gain: 0.5,1.0,1.5,2.0,2.5,3.0
