# @package _global_
# Hsu & Fu 1996 (ICRA): contour following of an unknown ellipse (60 x 45 mm, told only a 50 mm circle
# around its centre) with the moving frame and the repetitive contour correction of the ellipse task,
# k_e = 10 N/mm known. afcf (HF96 §3) against the M99 sliding-mode controllers on the same moving-frame
# reference, with afhc (HF95) and the practitioners' baselines as reference rows. HF96 prints no numbers
# (Figs. 5-7). Variants: hsufu1996_stiffness (k_e_hat = 5000), hsufu1996_shapes (other truths),
# hsufu1996_afcf (afcf ablations), hsufu1996_storage (polar vs same-phase storage), hsufu1996_long (7 laps).
#   fsmc-lab run -m +experiment=hsufu1996 hydra/launcher=joblib
defaults:
  - override /task: ellipse
  - override /robot: arm5dof
  - override /uncertainty: mass30   # the model error of the model-based controllers; afcf uses only g_hat
  - override /controller: afcf

experiment: hsufu1996
record: false

hydra:
  sweeper:
    params:
      controller: afcf,smc,fsmc1,fsmc2,afhc,hybrid_pi,impedance
