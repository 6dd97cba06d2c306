# @package _global_
# HF95 with the environment adaptation off (gamma_1 = gamma_2 = 0: k_e_hat stays at its initial 5000 N/m and
# k_e x_s_hat at 0), paper's task otherwise (true surface 5 mm before the nominal one), with and without
# the fuzzy term: the ablation for the rows on e_p (Fig. 4) and on the force error (Fig. 3), which must fail
# here if they measure the adaptation (HF95 eqs. 9-10) and not the set-up.
#   fsmc-lab run -m +experiment=hsufu1995_noadapt
defaults:
  - override /task: circle
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: afhc

experiment: hsufu1995_noadapt
record: false
controller:
  gamma_ke: 0.0              # gamma_1: k_e_hat frozen
  gamma_xi: 0.0              # gamma_2: k_e x_s_hat frozen

hydra:
  sweeper:
    params:
      controller.fuzzy: true,false
