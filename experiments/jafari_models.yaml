# @package _global_
# Jafari et al.: fuzzy vs sign reaching law of fsmhic over random ±30 % mass/inertia models (mass30 draws
# 1-4; draw 0 is in jafari.yaml / jafari_sign.yaml).
#   fsmc-lab run -m +experiment=jafari_models hydra/launcher=joblib
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: mass30
  - override /controller: fsmhic

experiment: jafari
record: false
uncertainty:
  seed: 1
draws: 4                     # uncertainty.seed 1-4 as one batch per run (draws.parquet)

hydra:
  sweeper:
    params:
      controller.reaching: fuzzy,sign
