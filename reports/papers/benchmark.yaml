# A report defined by data alone: every controller on every task it builds on, the same evaluation draws, the
# baselines both with their default gains and with the gains an Optuna study chose per task (gain_set=tuned,
# conf/gains/tuned/; the studies: +experiment=tune_<controller>_<task>). Format: reports/papers/README.md.
title: Cross-paper benchmark — every controller on every task, same draws, baselines tuned
order: 90
ours: true                 # our claims, not a paper's: counted apart in the index
experiments: [benchmark_plane, benchmark_plane_tuned, benchmark_circle, benchmark_circle_tuned, benchmark_ellipse,
              benchmark_ellipse_tuned, benchmark_tilted_plane, benchmark_tilted_plane_tuned]
report: benchmark.md
notes: notes/benchmark.md
presentation:
  by: controller
  summary_metrics: [force_error_rms, force_sse, tangential_error_rms, torque_hf_rms, torque_period2_share,
                    zoh_visited_above_limit_share, saturated_fraction, time_out_of_contact, wall_time_s]
  list_metrics: [contour_rms_per_lap, contour_max_per_lap]   # the ellipse's contour error (one lap)
  ratio_plots: false
  sse_scatter: false
  trace_plots: false
  matrix:
    title: Benchmark matrix
    caption: >-
      Rows: controller and gain set (default = the paper's gains for the papers' controllers, the default file
      for the baselines; tuned = the Optuna study's gains for that task). Columns: tasks, each on its default
      robot and on a shortened horizon (see Notes). Draws: uncertainty.seed 0, 1, 2 of the 30 % mass/inertia
      error for every cell.
    rows: [controller, gain_set]
    columns: task
    metrics:
    - {metric: force_error_rms, label: normal force error RMS, best: min, scale: log}
    - {metric: tangential_error_rms, label: path error along the surface RMS, best: min, scale: log}
    - {metric: torque_hf_rms, label: high-frequency torque RMS, best: min, scale: log}
    - {metric: saturated_fraction, label: share of samples at a torque limit, best: min}
    - {metric: time_out_of_contact, label: time out of contact, best: min}
rows:
- claim: tuning brings hybrid_pi's force error on the M99 plane within 10 × SMC's (median over the draws)
  source: ours (issue 13; no paper tunes its baseline)
  published: (not in any paper)
  check:
    ratio:
      metric: force_error_rms
      where: {controller: hybrid_pi, gain_set: tuned, task: plane}
      over: {controller: smc, task: plane}
    op: <=
    value: 10
  control:
    off: tuning off (default gains)
    where: {gain_set: default}
- claim: tuning lowers impedance control's lost contact on the M99 plane below 0.1 s (median over the draws)
  source: ours (issue 13)
  published: (not in any paper)
  check:
    metric: time_out_of_contact
    where: {controller: impedance, gain_set: tuned, task: plane}
    op: <
    value: 0.1
  control:
    off: tuning off (default gains)
    where: {gain_set: default}
- claim: the tuned hybrid_pi has a force error RMS at least 10 % lower than its default gains on the plane task
    (median over the draws)
  source: ours (issue 13; the study's objective also weighs lost contact, saturation, HF torque and path error)
  published: (not in any paper)
  label: 'margin ours, set after these runs had been read (the ordering check it replaces counted a 0.1 % difference)'
  check:
    ratio:
      metric: force_error_rms
      where: {controller: hybrid_pi, task: plane, gain_set: tuned}
      over: {controller: hybrid_pi, task: plane, gain_set: default}
    op: <=
    value: 0.9
  no_control: 'the ratio''s denominator is the default gain set: the control is the check itself'

- claim: the tuned hybrid_pi has a force error RMS at least 10 % lower than its default gains on the circle task
    (median over the draws)
  source: ours (issue 13; the study's objective also weighs lost contact, saturation, HF torque and path error)
  published: (not in any paper)
  label: 'margin ours, set after these runs had been read (the ordering check it replaces counted a 0.1 % difference)'
  check:
    ratio:
      metric: force_error_rms
      where: {controller: hybrid_pi, task: circle, gain_set: tuned}
      over: {controller: hybrid_pi, task: circle, gain_set: default}
    op: <=
    value: 0.9
  no_control: 'the ratio''s denominator is the default gain set: the control is the check itself'

- claim: the tuned hybrid_pi has a force error RMS at least 10 % lower than its default gains on the ellipse task
    (median over the draws)
  source: ours (issue 13; the study's objective also weighs lost contact, saturation, HF torque and path error)
  published: (not in any paper)
  label: 'margin ours, set after these runs had been read (the ordering check it replaces counted a 0.1 % difference)'
  check:
    ratio:
      metric: force_error_rms
      where: {controller: hybrid_pi, task: ellipse, gain_set: tuned}
      over: {controller: hybrid_pi, task: ellipse, gain_set: default}
    op: <=
    value: 0.9
  no_control: 'the ratio''s denominator is the default gain set: the control is the check itself'

- claim: the tuned hybrid_pi has a force error RMS at least 10 % lower than its default gains on the tilted_plane task
    (median over the draws)
  source: ours (issue 13; the study's objective also weighs lost contact, saturation, HF torque and path error)
  published: (not in any paper)
  label: 'margin ours, set after these runs had been read (the ordering check it replaces counted a 0.1 % difference)'
  check:
    ratio:
      metric: force_error_rms
      where: {controller: hybrid_pi, task: tilted_plane, gain_set: tuned}
      over: {controller: hybrid_pi, task: tilted_plane, gain_set: default}
    op: <=
    value: 0.9
  no_control: 'the ratio''s denominator is the default gain set: the control is the check itself'

- claim: the tuned impedance has a force error RMS at least 10 % lower than its default gains on the plane task
    (median over the draws)
  source: ours (issue 13; the study's objective also weighs lost contact, saturation, HF torque and path error)
  published: (not in any paper)
  label: 'margin ours, set after these runs had been read (the ordering check it replaces counted a 0.1 % difference)'
  check:
    ratio:
      metric: force_error_rms
      where: {controller: impedance, task: plane, gain_set: tuned}
      over: {controller: impedance, task: plane, gain_set: default}
    op: <=
    value: 0.9
  no_control: 'the ratio''s denominator is the default gain set: the control is the check itself'

- claim: the tuned impedance has a force error RMS at least 10 % lower than its default gains on the circle task
    (median over the draws)
  source: ours (issue 13; the study's objective also weighs lost contact, saturation, HF torque and path error)
  published: (not in any paper)
  label: 'margin ours, set after these runs had been read (the ordering check it replaces counted a 0.1 % difference)'
  check:
    ratio:
      metric: force_error_rms
      where: {controller: impedance, task: circle, gain_set: tuned}
      over: {controller: impedance, task: circle, gain_set: default}
    op: <=
    value: 0.9
  mechanism: >-
    impedance control has no force feedback: on the circle the surface is 5 mm nearer than the controller is told
    (HF95), so the spring's equilibrium lies too deep by a fixed amount and the force error is set by that offset
    whatever K_n; the study's gains remove the lost contact instead
    ({{ time_out_of_contact @ controller=impedance, gain_set=default, task=circle }} s →
    {{ time_out_of_contact @ controller=impedance, gain_set=tuned, task=circle }} s), which its objective weighs
  no_control: 'the ratio''s denominator is the default gain set: the control is the check itself'

- claim: the tuned impedance has a force error RMS at least 10 % lower than its default gains on the ellipse task
    (median over the draws)
  source: ours (issue 13; the study's objective also weighs lost contact, saturation, HF torque and path error)
  published: (not in any paper)
  label: 'margin ours, set after these runs had been read (the ordering check it replaces counted a 0.1 % difference)'
  check:
    ratio:
      metric: force_error_rms
      where: {controller: impedance, task: ellipse, gain_set: tuned}
      over: {controller: impedance, task: ellipse, gain_set: default}
    op: <=
    value: 0.9
  mechanism: >-
    as on the circle, impedance control has no force feedback, and on the ellipse the study's gains leave the force error
    where it was (ratio {{ force_error_rms @ controller=impedance, gain_set=tuned, task=ellipse / force_error_rms @ controller=impedance,
    gain_set=default, task=ellipse | sig=3 }}) and the contact lost as well ({{ time_out_of_contact @ controller=impedance,
    gain_set=default, task=ellipse | sig=2 }} s → {{ time_out_of_contact @ controller=impedance, gain_set=tuned, task=ellipse
    | sig=2 }} s); the earlier ordering check called a 0.1 % difference a reproduction
  no_control: 'the ratio''s denominator is the default gain set: the control is the check itself'

- claim: the tuned impedance has a force error RMS at least 10 % lower than its default gains on the tilted_plane task
    (median over the draws)
  source: ours (issue 13; the study's objective also weighs lost contact, saturation, HF torque and path error)
  published: (not in any paper)
  label: 'margin ours, set after these runs had been read (the ordering check it replaces counted a 0.1 % difference)'
  check:
    ratio:
      metric: force_error_rms
      where: {controller: impedance, task: tilted_plane, gain_set: tuned}
      over: {controller: impedance, task: tilted_plane, gain_set: default}
    op: <=
    value: 0.9
  no_control: 'the ratio''s denominator is the default gain set: the control is the check itself'
