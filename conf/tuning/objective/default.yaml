# The objective every tuning study minimizes (fsmc_lab/experiment/tuning.py): per draw the weighted sum of run metrics,
# in N per unit of the metric, then the mean over the tuning draws (uncertainty.seed values the evaluation
# never uses). A diverged or failed draw scores `failed`.
terms:
  force_error_rms: 1.0         # N per N: normal force error f_n - f_d, RMS over the run
  time_out_of_contact: 20.0    # N per s: lost contact (20 N for 1 s away from the surface)
  saturated_fraction: 100.0    # N per unit: share of samples with a joint at its torque limit (1 N per 1 %)
  torque_hf_rms: 1.0           # N per N m: torque above ~50 Hz (10 ms mean removed), RMS
  tangential_error_rms: 1000.0 # N per m: path error along the surface (1 N per mm)
draws: [1000, 1001]            # uncertainty.seed of the tuning draws (the benchmark evaluates 0, 1, 2)
failed: 1000.0                 # N, value of a draw that diverges or fails
