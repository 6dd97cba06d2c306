# @package _global_
# Jafari et al.: controller rate 1 kHz (J, the task default) vs 2 kHz, RK4 at 0.5 ms, with every link's
# mass and inertia +30 % in the controller's model (the case with the thinnest sampling margin for fsmhic)
# and smc's M99 gains (K_d T = 2.2 at 1 kHz: beyond the zero-order-hold limit 2, docs/sampling.md#the-loop-figure).
#   fsmc-lab run -m +experiment=jafari_rate hydra/launcher=joblib
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: mass30
  - override /controller: fsmhic

experiment: jafari
record: false
task:
  dt: 0.0005                 # s, RK4 step (both rates are multiples of it)

hydra:
  sweeper:
    params:
      controller: fsmhic,smc
      sim.control_period: 0.001,0.0005
      uncertainty.pattern: choice(fixed)   # fixed_pattern default: +1 on every link, i.e. +30 %
