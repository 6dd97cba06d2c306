# @package _global_
# Hsu & Fu 1995, the baselines at their Optuna-tuned gains (gain_set=tuned: the gain sets the benchmark tuned
# on the circle, conf/gains/tuned/) on the hsufu1995 set-up, against the force targets HF95's afhc meets. A
# check that a well-tuned practitioners' controller passes too would not be evidence about afhc.
#   fsmc-lab run -m +experiment=hsufu1995_tuned_baselines hydra/launcher=joblib
defaults:
  - override /task: circle
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: hybrid_pi
  - override /gain_set: tuned

experiment: hsufu1995_tuned_baselines

hydra:
  sweeper:
    params:
      controller: hybrid_pi,impedance
