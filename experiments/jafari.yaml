# @package _global_
# Jafari et al. (VSMRC fuzzy sliding mode hybrid impedance): fsmhic against smc and the practitioners'
# baselines hybrid_pi and impedance, 6-DOF PUMA 560, tilted plane with friction, free-space approach and
# impact, 20 s at 1 kHz. Published: bounded impact at ~0.29 s, chattering-free tracking of circle and F_d.
# The sign-law variant of fsmhic is in jafari_sign.yaml, random models in jafari_models.yaml, the
# controller rate (1 vs 2 kHz) in jafari_rate.yaml:
#   fsmc-lab run -m +experiment=jafari hydra/launcher=joblib
#   fsmc-lab run -m +experiment=jafari_sign hydra/launcher=joblib
#   fsmc-lab run -m +experiment=jafari_models hydra/launcher=joblib
#   fsmc-lab run -m +experiment=jafari_rate hydra/launcher=joblib
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari
record: false                # 20 s 6-DOF recordings are large; `fsmc-lab reproduce` reruns any job with record=true

hydra:
  sweeper:
    params:
      controller: fsmhic,smc,hybrid_pi,impedance
      # exact: the controller's model is the plant's (friction included); mass30: ±30 % links (draw 0);
      # surface: nominal plane 5 mm behind the true one; stiffness: k_e told as half the truth
      uncertainty: exact,mass30,surface,stiffness
