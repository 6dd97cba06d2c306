# @package _global_
# Marques & Sá da Costa 1999 (IFAC): SMC vs FSMC1 vs FSMC2 on the PUMA 560 3-link, plane task,
# 30 % mass/inertia error. Published force SSE: 143.8 / 116.5 / 61.32 N².
#   fsmc-lab run -m +experiment=marques1999 hydra/launcher=joblib
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: smc

experiment: marques1999

hydra:
  sweeper:
    params:
      controller: smc,fsmc1,fsmc2
      uncertainty.seed: range(0,5)   # five perturbation draws (the paper reports one)
