# @package _global_
# M99 sensitivity: FSMC2/SMC force SSE against the d-normalization gain G_d, which the paper leaves to
# "a correlation process" (docs/controllers.md#fsmc2). SMC is the reference row; published FSMC2/SMC = 0.43.
#   fsmc-lab run -m +experiment=marques1999_dgain hydra/launcher=joblib
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: fsmc2

experiment: marques1999

hydra:
  sweeper:
    params:
      controller.d_gain: 0.5,1.0,1.5,2.0,2.5,3.0
