# How the report engine displays metrics of metrics.json: unit shown and factor from the metrics.json unit
# (SI) to it. A metric not listed here is shown as it is, without a unit. A paper's registry file
# (reports/papers/<paper>.yaml, presentation.summary_metrics) chooses its summary columns by name; `summary`
# below is the choice for runs of no registered paper. Adding a metric to the core needs no engine edit:
# list it here for its unit, and in a paper's summary_metrics to show it.
summary: [force_sse, force_error_rms, force_error_max, tangential_error_rms, chattering_index, torque_hf_rms,
          peak_torque, time_out_of_contact]
units:
  force_sse: {unit: N², factor: 1.0}
  force_error_rms: {unit: N, factor: 1.0}
  force_error_max: {unit: N, factor: 1.0}
  tangential_error_rms: {unit: mm, factor: 1000.0}
  chattering_index: {unit: N·m/s, factor: 1.0}
  chattering_index_after_impact: {unit: N·m/s, factor: 1.0}
  peak_torque: {unit: N·m, factor: 1.0}
  time_out_of_contact: {unit: s, factor: 1.0}
  impact_time: {unit: s, factor: 1.0}
  impact_peak_force: {unit: N, factor: 1.0}
  contact_lost_after_impact: {unit: s, factor: 1.0}
  force_error_rms_after_impact: {unit: N, factor: 1.0}
  force_error_max_after_impact: {unit: N, factor: 1.0}
  path_error_rms: {unit: mm, factor: 1000.0}
  path_error_max: {unit: mm, factor: 1000.0}
  # per-period / per-lap list metrics
  force_rms_per_period: {unit: N, factor: 1.0}
  ep_rms_per_period: {unit: N, factor: 1.0}
  tangential_rms_per_period: {unit: mm, factor: 1000.0}
  tilt_rms_per_period: {unit: mrad, factor: 1000.0}
  contour_rms_per_lap: {unit: mm, factor: 1000.0}
  contour_max_per_lap: {unit: mm, factor: 1000.0}
  force_rms_per_lap: {unit: N, factor: 1.0}
  position_rms_per_lap: {unit: mm, factor: 1000.0}
  tangential_rms_per_lap: {unit: mm, factor: 1000.0}
  height_rms_per_lap: {unit: mm, factor: 1000.0}
  contact_point_error_rms_per_lap: {unit: mm, factor: 1000.0}
  contact_lag_per_lap: {unit: deg, factor: 57.29577951308232}
  virtual_lag_per_lap: {unit: deg, factor: 57.29577951308232}
  # metrics added with the sampling and actuator checks
  torque_hf_rms: {unit: N·m, factor: 1.0}
  torque_period2_share: {unit: '', factor: 1.0}
  peak_torque_demanded: {unit: N·m, factor: 1.0}
  saturated_fraction: {unit: '', factor: 1.0}
  zoh_figure_max: {unit: '', factor: 1.0}
  time_zoh_figure_above_limit: {unit: s, factor: 1.0}
  zoh_visited_above_limit_share: {unit: '%', factor: 100.0}
  zoh_visited_p99: {unit: '', factor: 1.0}
  max_penetration: {unit: mm, factor: 1000.0}
  tangential_error_max: {unit: mm, factor: 1000.0}
  position_error_rms_after_impact: {unit: mm, factor: 1000.0}
  # J's approach, sliding surface and reaching phase
  approach_speed_max: {unit: mm/s, factor: 1000.0}
  impedance_residual_rms_after_impact: {unit: N, factor: 1.0}
  impedance_on_surface_share: {unit: '%', factor: 100.0}
  reaching_time: {unit: s, factor: 1.0}
  reaching_time_over_impact_time: {unit: '', factor: 1.0}
