# @package _global_
# Tune impedance's normal axis on the circle task with Optuna (TPE, sampler seed 0, 20 trials) over one 4 s lap of the 12 s task, on the
# tuning draws of conf/tuning/objective/default.yaml (uncertainty.seed 1000, 1001: the benchmark never uses them).
# Its best_params (optimization_results.yaml in the sweep directory) are the gain set
# conf/gains/tuned/impedance_circle.yaml (gain_set=tuned). Needs the extra [tune].
#   fsmc-lab run -m +experiment=tune_impedance_circle hydra.sweep.dir=multirun/tune/impedance_circle
defaults:
  - /tuning/objective@objective: default
  - override /task: circle
  - override /robot: arm5dof
  - override /uncertainty: mass30
  - override /controller: impedance
  - override /hydra/sweeper: optuna     # passed on the command line by fsmc-lab run (config.yaml's sweeper outranks it here)

experiment: tune_impedance_circle
record: false
task:
  duration: 4.0                # s, one 4 s lap of the 12 s task

hydra:
  sweeper:
    direction: minimize
    n_trials: 20
    n_jobs: 1                            # trials in sequence: each TPE suggestion sees every earlier trial
    sampler:
      seed: 0
    params:
      controller.stiffness.0: tag(log, interval(200.0, 20000.0))     # K_n, N/m
      controller.damping.0: tag(log, interval(20.0, 3000.0))         # B_n, N s/m
