# @package _global_
# impedance gains tuned on the tilted_plane task by +experiment=tune_impedance_tilted_plane (TPESampler, seed 0, 20 trials):
# written by fsmc_lab.experiment.tuning.gain_set_text from the study's sweep directory; select with gain_set=tuned.
controller:
  stiffness: [11582.1, 20000.0, 20000.0, 300.0, 300.0, 300.0]
  damping: [107.887, 800.0, 800.0, 12.0, 12.0, 12.0]
gains:
  controller: impedance
  task: tilted_plane
  experiment: tune_impedance_tilted_plane
  sampler: TPESampler
  sampler_seed: 0
  trials: 20
  search: {controller.stiffness.0: 'tag(log, interval(200.0, 20000.0))', controller.damping.0: 'tag(log, interval(20.0,
      3000.0))'}
  objective:
    terms: {force_error_rms: 1.0, time_out_of_contact: 20.0, saturated_fraction: 100.0, torque_hf_rms: 1.0, tangential_error_rms: 1000.0}
    mean_over_draws: [1000, 1001]
    failed: 1000.0
  horizon_s: 6.0
  best_objective: 10.14254
