# @package _global_
# hybrid_pi gains tuned on the ellipse task by +experiment=tune_hybrid_pi_ellipse (TPESampler, seed 0, 24 trials):
# written by fsmc_lab.experiment.tuning.gain_set_text from the study's sweep directory; select with gain_set=tuned.
controller: {force_proportional: 10.1422, force_integral: 231.65, force_damping: 1571.17}
gains:
  controller: hybrid_pi
  task: ellipse
  experiment: tune_hybrid_pi_ellipse
  sampler: TPESampler
  sampler_seed: 0
  trials: 24
  search: {controller.force_proportional: 'tag(log, interval(0.1, 20.0))', controller.force_integral: 'tag(log,
      interval(1.0, 500.0))', controller.force_damping: 'tag(log, interval(20.0, 3000.0))'}
  objective:
    terms: {force_error_rms: 1.0, time_out_of_contact: 20.0, saturated_fraction: 100.0, torque_hf_rms: 1.0, tangential_error_rms: 1000.0}
    mean_over_draws: [1000, 1001]
    failed: 1000.0
  horizon_s: 4.0
  best_objective: 3.996647
