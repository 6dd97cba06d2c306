# @package _global_
# Tune impedance's normal axis on the plane task with Optuna (TPE, sampler seed 0, 20 trials) over the whole 3 s task (force rise, circle, release), on the
# tuning draws of conf/tuning/objective/default.yaml (uncertainty.seed 1000, 1001: the benchmark never uses them).
# Its best_params (optimization_results.yaml in the sweep directory) are the gain set
# conf/gains/tuned/impedance_plane.yaml (gain_set=tuned). Needs the extra [tune].
#   fsmc-lab run -m +experiment=tune_impedance_plane hydra.sweep.dir=multirun/tune/impedance_plane
defaults:
  - /tuning/objective@objective: default
  - override /task: plane
  - override /robot: puma560_3link
  - override /uncertainty: mass30
  - override /controller: impedance
  - override /hydra/sweeper: optuna     # passed on the command line by fsmc-lab run (config.yaml's sweeper outranks it here)

experiment: tune_impedance_plane
record: false

hydra:
  sweeper:
    direction: minimize
    n_trials: 20
    n_jobs: 1                            # trials in sequence: each TPE suggestion sees every earlier trial
    sampler:
      seed: 0
    params:
      controller.stiffness.0: tag(log, interval(200.0, 100000.0))    # K_n, N/m (20000 was hit: widened)
      controller.damping.0: tag(log, interval(5.0, 3000.0))          # B_n, N s/m (20 was nearly hit: widened)
