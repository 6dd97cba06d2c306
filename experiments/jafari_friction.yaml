# @package _global_
# Jafari et al.: the surface friction mu is unknown to the law (J §IV: "unknown friction coefficient
# mu = 0.2"; L of J eq. 9 depends on it). The jafari set-up (exact model, 1 kHz), 10 s (impact, settling and
# two laps of the circle), mu = 0, 0.1, 0.2 (J) and 0.4; fsmhic with its fuzzy reaching law and with no
# reaching term (E = 0, the control).
#   fsmc-lab run -m +experiment=jafari_friction
defaults:
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: exact
  - override /controller: fsmhic

experiment: jafari_friction
record: false
task:
  duration: 10.0             # s

hydra:
  sweeper:
    params:
      task.friction: 0.0,0.1,0.2,0.4
      controller.reaching_gain: "[20.0,20.0,20.0,2.0,2.0,2.0],[0.0,0.0,0.0,0.0,0.0,0.0]"
