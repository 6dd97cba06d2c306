# @package _global_
# M99 sampling, the literal reading beside our default: M99 §5 integrates with RK4 and implements "the
# control laws ... and all integrations required by the controllers ... with a time step of 1 ms" in
# Simulink. Here the RK4 step is 1 ms and the law is either evaluated at every RK4 stage
# (sim.control_mode=per_stage, what a continuous Simulink block does) or sampled at 1 kHz with
# zero-order hold. Our default (marques1999.yaml) is RK4 0.5 ms with a 2 kHz ZOH controller, chosen
# because SMC's and FSMC1's K_d T exceeds the ZOH limit 2 at 1 kHz (docs/sampling.md#the-loop-figure); this file puts
# both readings beside it. Perturbation draw 0 (the paper reports one draw).
#   fsmc-lab run -m +experiment=marques1999_sampling
defaults:
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: smc

experiment: marques1999_sampling
record: false
task:
  dt: 0.001                  # s, RK4 step (M99: 1 ms)
  control_period: 0.001      # s

hydra:
  sweeper:
    params:
      controller: smc,fsmc1,fsmc2
      sim.control_mode: per_stage,zoh
