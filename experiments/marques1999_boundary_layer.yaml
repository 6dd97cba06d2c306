# @package _global_
# Marques & Sá da Costa 1999, ablation: boundary-layer SMC with the boundary layer the fuzzy laws act like.
# FSMC1's F1 has slope 1/0.9 at the origin, i.e. sat(s/phi) with phi 0.9 times as wide: phi = 0.0045 m/s.
# FSMC2's loop runs at the sampling figure K_d T = 1.67 (zoh_figure_max); SMC reaches it with phi = 0.00334 m/s.
# Same plant, task and five draws as marques1999.yaml; only the controller's phi differs; smc's default
# phi = 0.005 m/s is swept too, so that the three widths make one ordering (the M99 rows' alternative).
#   fsmc-lab run -m +experiment=marques1999_boundary_layer hydra/launcher=joblib
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: smc

experiment: marques1999_boundary_layer
draws: 5                     # uncertainty.seed 0-4 as one batch per run (draws.parquet)

hydra:
  sweeper:
    params:
      controller.phi: "[0.005,0.005,0.005],[0.0045,0.0045,0.0045],[0.00334,0.00334,0.00334]"
