# @package _global_
# Tune hybrid_pi's force loop on the tilted_plane task with Optuna (TPE, sampler seed 0, 24 trials) over 6 s of the 20 s task: approach, impact, speed ramp and one lap, on the
# tuning draws of conf/tuning/objective/default.yaml (uncertainty.seed 1000, 1001: the benchmark never uses them).
# Its best_params (optimization_results.yaml in the sweep directory) are the gain set
# conf/gains/tuned/hybrid_pi_tilted_plane.yaml (gain_set=tuned). Needs the extra [tune].
#   fsmc-lab run -m +experiment=tune_hybrid_pi_tilted_plane hydra.sweep.dir=multirun/tune/hybrid_pi_tilted_plane
defaults:
  - /tuning/objective@objective: default
  - override /task: tilted_plane
  - override /robot: puma560
  - override /uncertainty: mass30
  - override /controller: hybrid_pi
  - override /hydra/sweeper: optuna     # passed on the command line by fsmc-lab run (config.yaml's sweeper outranks it here)

experiment: tune_hybrid_pi_tilted_plane
record: false
task:
  duration: 6.0                # s, 6 s of the 20 s task: approach, impact, speed ramp and one lap

hydra:
  sweeper:
    direction: minimize
    n_trials: 24
    n_jobs: 1                            # trials in sequence: each TPE suggestion sees every earlier trial
    sampler:
      seed: 0
    params:
      controller.force_proportional: tag(log, interval(0.1, 20.0))   # K_fp
      controller.force_integral: tag(log, interval(1.0, 500.0))      # K_fi, 1/s
      controller.force_damping: tag(log, interval(20.0, 3000.0))     # K_fv, N s/m
