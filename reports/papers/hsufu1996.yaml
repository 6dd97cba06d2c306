# One paper of the registry read by fsmc_lab/report/registry.py; format and verdict rules: reports/papers/README.md.
title: Hsu & Fu 1996 — adaptive fuzzy contour following of an unknown ellipse, 5-DOF arm, repetitive contour correction
order: 50
experiments:
- hsufu1996
- hsufu1996_stiffness
- hsufu1996_shapes
- hsufu1996_afcf
- hsufu1996_storage
- hsufu1996_long
- hsufu1996_sensor
- hsufu1996_sensor_nofuzzy
- hsufu1996_bias
- hsufu1996_slope_bound
- hsufu1996_frictionless
- hsufu1996_gamma
report: hsufu1996.md
notes: notes/hsufu1996.md
published:
  title: Hsu & Fu 1996 (ICRA), adaptive fuzzy contour following of an unknown ellipse, 5-DOF arm, repetitive contour correction
  by: controller
  metric: force_error_rms
  unit: N
  reference: afcf
  claims:
  - 'Fig. 7: the virtual desired contour converges to the real contour of the object; the contour of lap 2 (k = 2) lies on
    it (contour_rms_per_lap, contour_max_per_lap).'
  - 'Fig. 5: the position error ‖e_p‖ is large in the first period (Θ(0) = 0: like a PD controller) and is then quickly driven
    towards zero (position_rms_per_lap).'
  - 'Fig. 6: the force error e_fm converges to zero (force_rms_per_lap).'
  - 'Theorem 1: the tracking errors converge to a neighbourhood of zero.'
presentation:
  summary_metrics:
  - force_error_rms
  - force_error_max
  - tangential_error_rms
  - time_out_of_contact
  - chattering_index
  - peak_torque
  list_metrics:
  - contour_rms_per_lap
  - contour_max_per_lap
  - force_rms_per_lap
  - position_rms_per_lap
  - contact_lag_per_lap
  - virtual_lag_per_lap
  ratio_plots: false
  sse_scatter: false
  selected_plots:
  - name: position_error_main
    caption: position error ‖e_p‖ = ‖x_pd − x_p‖ (cf. HF96 Fig. 5), main experiment
    columns:
    - e_0
    - e_1
    - e_2
    norm: ‖e_p‖ [m]
    where:
      experiment:
      - hsufu1996
    label:
    - controller
  - name: force_error_main
    caption: force error f_n − f_d (cf. HF96 Fig. 6), main experiment
    columns:
    - f_err
    labels:
    - f_n − f_d [N]
    where:
      experiment:
      - hsufu1996
    label:
    - controller
  - name: force_error_afcf_long
    caption: afcf force error over 7 laps, with and without the fuzzy term
    columns:
    - f_err
    labels:
    - f_n − f_d [N]
    where:
      experiment:
      - hsufu1996_long
    label:
    - controller.fuzzy
  contour_laps_plot:
    caption: 'virtual desired contour of each lap over the true ellipse (cf. HF96 Fig. 7) and its distance from the truth:
      main case, k̂_e = 5000, two other shapes, same-phase storage, then the sensor set-up (k̂_e = 7500, noise, bias, delay)
      for afcf, afcf without the fuzzy term, smc and hybrid_pi, and the 0.71 N bias for afcf and smc'
    panels:
    - experiment:
      - hsufu1996
      controller:
      - afcf
    - experiment:
      - hsufu1996_stiffness
      controller:
      - afcf
    - experiment:
      - hsufu1996_shapes
      controller:
      - afcf
      task.semi_axes:
      - - 0.065
        - 0.04
      task.center:
      - - 0.502
        - 0.003
    - experiment:
      - hsufu1996_shapes
      controller:
      - afcf
      task.semi_axes:
      - - 0.055
        - 0.05
      task.center:
      - - 0.505
        - -0.004
    - experiment:
      - hsufu1996_storage
      controller:
      - afcf
      task.contour_storage:
      - phase
    - experiment:
      - hsufu1996_sensor
      controller:
      - afcf
    - experiment:
      - hsufu1996_sensor_nofuzzy
    - experiment:
      - hsufu1996_sensor
      controller:
      - smc
    - experiment:
      - hsufu1996_sensor
      controller:
      - hybrid_pi
    - experiment:
      - hsufu1996_bias
      controller:
      - afcf
    - experiment:
      - hsufu1996_bias
      controller:
      - smc
  lap_plots:
  - name: laps_main
    caption: per-lap contour, position and force errors, main experiment
    where:
      experiment:
      - hsufu1996
    label:
    - controller
    metrics: &id001
    - metric: contour_rms_per_lap
      label: contour error RMS [mm]
      factor: 1000.0
      scale: log
    - metric: position_rms_per_lap
      label: ‖e_p‖ RMS [mm]
      factor: 1000.0
      scale: log
    - metric: force_rms_per_lap
      label: force error RMS [N]
      factor: 1.0
      scale: log
  - name: laps_sensor
    caption: per-lap contour, position and force errors under k̂_e = 7500 N/m and a noisy, biased, delayed sensor (hsufu1996_sensor),
      per controller
    where:
      experiment:
      - hsufu1996_sensor
      - hsufu1996_sensor_nofuzzy
    label:
    - controller
    - controller.fuzzy
    metrics: *id001
rows:
- claim: 'lap-1 contour error RMS, afcf [m]: the initial 50 mm circle against the 60 × 45 mm ellipse (analytic 5.45 mm)'
  source: HF96 §4, Fig. 7 (k = 1)
  published: (Fig. 7, k = 1)
  check:
    metric: contour_rms_per_lap[0]
    where:
      experiment: hsufu1996
      controller: afcf
    op: within
    value:
    - 0.005448
    - 1.0e-05
  by_construction: 'geometry: lap 1 runs on the initial virtual contour, a 50 mm circle, and its distance from the 60 × 45
    mm ellipse is fixed before any controller acts'
  short: lap-1 contour error is the initial circle's
- claim: 'lap-2 contour error max, afcf [m]: the virtual contour lies on the real one after one lap'
  source: HF96 §4, Fig. 7 (k = 2), eqs. (9)–(12)
  published: lap 2 on the real contour
  check:
    metric: contour_max_per_lap[1]
    where:
      experiment: hsufu1996
      controller: afcf
    op: <
    value: 0.001
  by_construction: 'with k_e known and an ideal sensor every contact point x_s = x_p − f/k_e is exactly on the undeformed
    surface for any controller that keeps contact (smc {{ contour_max_per_lap[1] @ experiment=hsufu1996, controller=smc |
    scale=1000000, sig=2 }} µm, hybrid_pi {{ contour_max_per_lap[1] @ experiment=hsufu1996, controller=hybrid_pi | scale=1000000,
    sig=2 }} µm, afcf {{ contour_max_per_lap[1] @ experiment=hsufu1996, controller=afcf | scale=1000000, sig=2 }} µm; the
    µm left is the 8-harmonic fit; impedance, which loses contact, ends lap 2 {{ contour_max_per_lap[1] @ experiment=hsufu1996,
    controller=impedance | scale=1000, sig=2 }} mm off): it reproduces HF96''s repetitive update law (eqs. 9–12), which HF96
    states for a known k_e, and says nothing about afcf'
  short: virtual contour on the real one after lap 1
- claim: 'lap-3 contour error RMS with a wrong stiffness and a poor sensor (k̂_e = 7500 N/m, 0.5 N noise, 0.28 N bias, 1 ms
    delay), afcf [m]: the floor f_n (1/k̂_e − 1/k_e) = 0.333 mm ± 25 %'
  source: HF96 eqs. (9)–(12) beyond their assumptions (HF96 assumes k_e known, f_c measured)
  published: (k_e known, ideal sensor)
  label: 'set-up ours: hsufu1996_sensor'
  check:
    metric: contour_rms_per_lap[2]
    where:
      experiment: hsufu1996_sensor
      controller: afcf
      controller.fuzzy: true
    op: within
    value:
    - 0.000333
    - 8.33e-05
  by_construction: 'the contact points carry f_n (1/k̂_e − 1/k_e), the same for every controller that holds the force: lap
    3 is {{ contour_rms_per_lap[2] @ experiment=hsufu1996_sensor, controller=smc | scale=1000, sig=3 }} mm (smc), {{ contour_rms_per_lap[2]
    @ experiment=hsufu1996_sensor, controller=hybrid_pi | scale=1000, sig=3 }} mm (hybrid_pi), {{ contour_rms_per_lap[2] @
    experiment=hsufu1996_sensor_nofuzzy | scale=1000, sig=3 }} mm (afcf without the fuzzy term) and {{ contour_rms_per_lap[2]
    @ experiment=hsufu1996_sensor, controller=afcf, controller.fuzzy=true | scale=1000, sig=3 }} mm (afcf): the noise averages
    out in the Fourier fit, the bias adds ≈ bias/k̂_e = 0.04 mm, and a controller enters only through its force error times
    (1/k̂_e − 1/k_e) = 0.033 mm/N'
  short: contour floor with wrong k̂_e, poor sensor
- claim: with the same wrong stiffness and poor sensor afcf's force error still falls lap by lap because of the fuzzy term
    (lap-3 force RMS with / without <= 0.5)
  source: HF96 §4, Fig. 6, beyond its assumptions
  published: converges to zero (k_e known, ideal sensor)
  label: 'set-up and target ours: hsufu1996_sensor'
  check:
    ratio:
      metric: force_rms_per_lap[2]
      where:
        experiment: hsufu1996_sensor
        controller: afcf
        controller.fuzzy: true
      over:
        experiment: hsufu1996_sensor_nofuzzy
    op: <=
    value: 0.5
  no_control: 'the ratio''s denominator is the law with its fuzzy term off: the control is the check itself'
  short: fuzzy term cuts force error, wrong k̂_e, poor sensor
- claim: contact kept when the force sensor reads a 0.71 N bias (above the moving frame's 0.5 N threshold), afcf [s out of
    contact]
  source: HF96 §2 (n1 = f_c/‖f_c‖; assumption "f_c measurable")
  published: (ideal sensor)
  label: 'set-up ours: hsufu1996_bias'
  check:
    metric: time_out_of_contact
    where:
      experiment: hsufu1996_bias
      controller: afcf
    op: <=
    value: 0.0
  mechanism: the bias shifts the measured normal force by its component along n1 (±0.5 N, changing sign around the contour)
    and tilts n1 by up to ≈ 6°; afcf's force loop is marginal (on the defaults its force dips far below f_d in the transient
    of the velocity-jump start), so it loses the wall, and out of contact the sensor still reads 0.71 N, above the threshold,
    so the moving frame takes n1 = f/‖f‖ along the bias, away from the object, and the tool never returns ({{ time_out_of_contact
    @ experiment=hsufu1996_bias, controller=afcf | sig=3 }} s out of contact); smc keeps contact ({{ time_out_of_contact @
    experiment=hsufu1996_bias, controller=smc | sig=2 }} s) and its contour carries the bias/k_e offset ({{ contour_rms_per_lap[2]
    @ experiment=hsufu1996_bias, controller=smc | scale=1000, sig=2 }} mm in lap 3)
  control:
    off: smc in afcf's place (a baseline that keeps contact)
    where: {controller: smc}
  short: contact kept with a 0.71 N sensor bias
- claim: 'lap-3 contour error RMS with k̂_e = 5000, afcf [m]: the floor f_n (1/k̂_e − 1/k_e) = 1 mm'
  source: HF96 eqs. (9)–(12) (HF96 assumes k_e known)
  published: (k_e known)
  check:
    metric: contour_rms_per_lap[2]
    where:
      experiment: hsufu1996_stiffness
      controller: afcf
    op: within
    value:
    - 0.001
    - 0.0001
  by_construction: the floor is the geometry of x_s = x_p − f/k̂_e at f ≈ f_d, the same for smc ({{ contour_rms_per_lap[2]
    @ experiment=hsufu1996_stiffness, controller=smc | scale=1000, sig=3 }} mm) and fsmc2 ({{ contour_rms_per_lap[2] @ experiment=hsufu1996_stiffness,
    controller=fsmc2 | scale=1000, sig=3 }} mm)
  short: contour floor with k̂_e = 5000
- claim: force error RMS lap 3, afcf with / without the fuzzy term (Fig. 6; per-lap values in the report)
  source: HF96 §4, Fig. 6
  published: converges to zero; PD-like in the first period
  check:
    ratio:
      metric: force_rms_per_lap[2]
      where:
        experiment: hsufu1996_afcf
        controller.fuzzy: true
        controller.gravity_compensation: true
        controller.rotation.s_universe: '[-2.0, 2.0]'
      over:
        experiment: hsufu1996_afcf
        controller.fuzzy: false
        controller.gravity_compensation: true
        controller.rotation.s_universe: '[-2.0, 2.0]'
    op: <=
    value: 0.3
  label: 'our default: learned slopes bounded from the sampling rate (controller.slope_bound=sampling)'
  no_control: 'the ratio''s denominator is the law with its fuzzy term off: the control is the check itself'
  mechanism: 'the sampling bound on the learned slopes (ours, to keep the loop inside the zero-order-hold limit) limits what
    the tables learn: lap 2 → 3 {{ force_rms_per_lap[1] @ experiment=hsufu1996, controller=afcf | sig=3 }} → {{ force_rms_per_lap[2]
    @ experiment=hsufu1996, controller=afcf | sig=3 }} N; with HF96''s unbounded update (next row) the ratio is {{ force_rms_per_lap[2]
    @ experiment=hsufu1996_slope_bound, controller.slope_bound=none / force_rms_per_lap[2] @ experiment=hsufu1996_afcf, controller.fuzzy=false,
    controller.gravity_compensation=true, controller.rotation.s_universe=[-2.0, 2.0] | sig=2 }}'
  short: fuzzy term cuts lap-3 force error, bounded slopes
- claim: the same with HF96's unbounded update of the tables (controller.slope_bound=none)
  source: HF96 §3, eq. (22), §4 Fig. 6
  published: converges to zero; PD-like in the first period
  check:
    ratio:
      metric: force_rms_per_lap[2]
      where:
        experiment: hsufu1996_slope_bound
        controller.slope_bound: none
      over:
        experiment: hsufu1996_afcf
        controller.fuzzy: false
        controller.gravity_compensation: true
        controller.rotation.s_universe: '[-2.0, 2.0]'
    op: <=
    value: 0.3
  pass: reproduced with a deviation
  deviation: 'at the price of chattering HF96 does not mention: the learned tilt slope passes the zero-order-hold limit in
    lap 3 and the torque oscillates at the Nyquist frequency (chattering index {{ chattering_index @ experiment=hsufu1996_slope_bound,
    controller.slope_bound=none | sig=3 }} N·m/s against {{ chattering_index @ experiment=hsufu1996_slope_bound, controller.slope_bound=sampling
    | sig=3 }} bounded)'
  mechanism: the unbounded tables reach {{ force_rms_per_lap[2] @ experiment=hsufu1996_slope_bound, controller.slope_bound=none
    | sig=3 }} N in lap 3
  no_control: 'the ratio''s denominator is the law with its fuzzy term off: the control is the check itself'
  short: fuzzy term cuts lap-3 force error, unbounded tables
- claim: 'the force error converges to zero: lap-7 force error RMS, afcf [N] < 0.2 N'
  source: HF96 §4, Fig. 6 ("the error is converging to zero"), Theorem 1
  published: converges to zero
  label: 'target ours: 2 % of F_d'
  check:
    metric: force_rms_per_lap[6]
    where:
      experiment: hsufu1996_long
      controller.fuzzy: true
    op: <
    value: 0.2
  mechanism: 'from lap 3 on it stays near {{ force_rms_per_lap[2] @ experiment=hsufu1996_long, controller.fuzzy=true | sig=2
    }} N ({{ force_rms_per_lap[4] @ experiment=hsufu1996_long, controller.fuzzy=true | sig=2 }} N in lap 5, {{ force_rms_per_lap[6]
    @ experiment=hsufu1996_long, controller.fuzzy=true | sig=2 }} N in lap 7; without the fuzzy term {{ force_rms_per_lap[6]
    @ experiment=hsufu1996_long, controller.fuzzy=false | sig=3 }} N): the floor is the plant''s joint Coulomb friction (≈
    45 N at the tool), which reverses with each joint''s velocity along the contour while a table indexed by x_cj and s_j
    cannot tell the two sides of the ellipse apart, and our default bound on the learned slopes (controller.slope_bound=sampling)
    stops the tables earlier still. HF96''s eq. (3) has this robot friction in it, D(x_c, ẋ_c), and its f_s is meant to
    compensate it with the rest of the dynamics; what HF96 neglects ("the friction forces are small") is the friction of
    the contact, which the plant here has none of. On a plant without joint friction (next row) afcf reaches {{ force_rms_per_lap[6]
    @ experiment=hsufu1996_frictionless, controller.fuzzy=true | sig=2 }} N in lap 7'
  control:
    off: fuzzy term off (PD on s)
    where: {controller.fuzzy: false}
  short: force error → 0 by lap 7, PUMA plant
- claim: 'the same on a plant without joint friction (robot.friction=false): lap-7 force error RMS, afcf [N] < 0.2 N'
  source: HF96 §4, Fig. 6, Theorem 1
  published: converges to zero
  label: 'set-up ours: hsufu1996_frictionless; HF96 models the robot friction (eq. 3), so this is not its plant but the
    plant on which its f_s has no friction to learn; target as above'
  check:
    metric: force_rms_per_lap[6]
    where:
      experiment: hsufu1996_frictionless
      controller.fuzzy: true
    op: <
    value: 0.2
  control:
    off: fuzzy term off (PD on s)
    where: {controller.fuzzy: false}
  pass: reproduced with a deviation
  deviation: 'only without the plant''s joint friction, which HF96''s eq. (3) includes: laps 1–7 {{ force_rms_per_lap[0] @
    experiment=hsufu1996_frictionless, controller.fuzzy=true | sig=2 }} → {{ force_rms_per_lap[2] @ experiment=hsufu1996_frictionless,
    controller.fuzzy=true | sig=2 }} → {{ force_rms_per_lap[6] @ experiment=hsufu1996_frictionless, controller.fuzzy=true
    | sig=2 }} N; on the PUMA plant {{ force_rms_per_lap[6] @ experiment=hsufu1996_long, controller.fuzzy=true | sig=2 }} N
    (row above)'
  mechanism: '{{ force_rms_per_lap[6] @ experiment=hsufu1996_frictionless, controller.fuzzy=true | sig=3 }} N in lap 7'
  short: force error → 0 by lap 7, frictionless plant
- claim: 'the first period is PD-like (Θ(0) = 0): lap-1 force error RMS with / without the fuzzy term within 1 ± 0.3'
  source: HF96 §4 (Figs. 5–6 text)
  published: like a PD controller in the first period
  check:
    ratio:
      metric: force_rms_per_lap[0]
      where:
        experiment: hsufu1996_afcf
        controller.fuzzy: true
        controller.gravity_compensation: true
        controller.rotation.s_universe: '[-2.0, 2.0]'
      over:
        experiment: hsufu1996_afcf
        controller.fuzzy: false
        controller.gravity_compensation: true
        controller.rotation.s_universe: '[-2.0, 2.0]'
    op: within
    value:
    - 1.0
    - 0.3
  no_control: 'the ratio''s denominator is the law with its fuzzy term off: a likeness to the law''s own PD part, no term left to switch off'
  mechanism: 'HF96 gives no adaptation gain γ, and on this plant none passes both this row and the lap-3 row (ratio <= 0.3):
    lap-1 / lap-3 force RMS against the PD alone, γ = 2000: {{ force_rms_per_lap[0] @ experiment=hsufu1996_gamma, controller.gamma=[2000.0, 2000.0, 2000.0] / force_rms_per_lap[0] @ experiment=hsufu1996_afcf, controller.fuzzy=false, controller.gravity_compensation=true, controller.rotation.s_universe=[-2.0, 2.0] | sig=3 }} / {{ force_rms_per_lap[2] @ experiment=hsufu1996_gamma, controller.gamma=[2000.0, 2000.0, 2000.0] / force_rms_per_lap[2] @ experiment=hsufu1996_afcf, controller.fuzzy=false, controller.gravity_compensation=true, controller.rotation.s_universe=[-2.0, 2.0] | sig=3 }}; γ = 7000: {{ force_rms_per_lap[0] @ experiment=hsufu1996_gamma, controller.gamma=[7000.0, 7000.0, 7000.0] / force_rms_per_lap[0] @ experiment=hsufu1996_afcf, controller.fuzzy=false, controller.gravity_compensation=true, controller.rotation.s_universe=[-2.0, 2.0] | sig=3 }} / {{ force_rms_per_lap[2] @ experiment=hsufu1996_gamma, controller.gamma=[7000.0, 7000.0, 7000.0] / force_rms_per_lap[2] @ experiment=hsufu1996_afcf, controller.fuzzy=false, controller.gravity_compensation=true, controller.rotation.s_universe=[-2.0, 2.0] | sig=3 }}; γ = 2·10⁴ (default): {{ force_rms_per_lap[0] @ experiment=hsufu1996_gamma, controller.gamma=[20000.0, 20000.0, 20000.0] / force_rms_per_lap[0] @ experiment=hsufu1996_afcf, controller.fuzzy=false, controller.gravity_compensation=true, controller.rotation.s_universe=[-2.0, 2.0] | sig=3 }} / {{ force_rms_per_lap[2] @ experiment=hsufu1996_gamma, controller.gamma=[20000.0, 20000.0, 20000.0] / force_rms_per_lap[2] @ experiment=hsufu1996_afcf, controller.fuzzy=false, controller.gravity_compensation=true, controller.rotation.s_universe=[-2.0, 2.0] | sig=3 }}; γ = 7·10⁴: {{ force_rms_per_lap[0] @ experiment=hsufu1996_gamma, controller.gamma=[70000.0, 70000.0, 70000.0] / force_rms_per_lap[0] @ experiment=hsufu1996_afcf, controller.fuzzy=false, controller.gravity_compensation=true, controller.rotation.s_universe=[-2.0, 2.0] | sig=3 }} / {{ force_rms_per_lap[2] @ experiment=hsufu1996_gamma, controller.gamma=[70000.0, 70000.0, 70000.0] / force_rms_per_lap[2] @ experiment=hsufu1996_afcf, controller.fuzzy=false, controller.gravity_compensation=true, controller.rotation.s_universe=[-2.0, 2.0] | sig=3 }} (hsufu1996_gamma: the default, a decade around it and 7000): a γ small enough
    to leave lap 1 PD-like learns too little by lap 3, and the default learns within lap 1 already'
  short: lap 1 PD-like
- claim: position error ‖e_p‖ RMS lap 3, afcf with / without the fuzzy term (Fig. 5)
  source: HF96 §4, Fig. 5
  published: quickly driven towards zero after the first period
  check:
    ratio:
      metric: position_rms_per_lap[2]
      where:
        experiment: hsufu1996_afcf
        controller.fuzzy: true
        controller.gravity_compensation: true
        controller.rotation.s_universe: '[-2.0, 2.0]'
      over:
        experiment: hsufu1996_afcf
        controller.fuzzy: false
        controller.gravity_compensation: true
        controller.rotation.s_universe: '[-2.0, 2.0]'
    op: <=
    value: 0.5
  no_control: 'the ratio''s denominator is the law with its fuzzy term off: the control is the check itself'
  short: fuzzy term halves lap-3 position error
- claim: contact kept, afcf with gravity compensation [s out of contact]
  source: HF96 §2 (the analysis assumes the end effector always in contact)
  published: contact kept
  check:
    metric: time_out_of_contact
    where:
      experiment: hsufu1996
      controller: afcf
    op: <=
    value: 0.0
  pass: reproduced with a deviation
  deviation: only with gravity compensation ĝ added to HF96's law, which has no model terms (next row)
  by_construction: 'what keeps contact is the gravity compensation we add, not the adaptive fuzzy term: with the fuzzy term
    off and ĝ on (hsufu1996_afcf) afcf is {{ max time_out_of_contact @ experiment=hsufu1996_afcf, controller.fuzzy=false, controller.gravity_compensation=true
    | sig=3 }} s out of contact as well, with the fuzzy term on and ĝ off {{ max time_out_of_contact @ experiment=hsufu1996_afcf,
    controller.fuzzy=true, controller.gravity_compensation=false | sig=3 }} s; on the same runs smc ({{ time_out_of_contact
    @ experiment=hsufu1996, controller=smc | sig=3 }} s) and hybrid_pi ({{ time_out_of_contact @ experiment=hsufu1996, controller=hybrid_pi
    | sig=3 }} s) keep contact too'
  short: contact kept, with our gravity compensation
- claim: contact kept with HF96's own law (no model terms, controller.gravity_compensation=false) [s out of contact]
  source: HF96 §3, eq. (16)
  published: contact kept
  check:
    metric: time_out_of_contact
    where:
      experiment: hsufu1996_afcf
      controller.fuzzy: true
      controller.gravity_compensation: false
      controller.rotation.s_universe: '[-2.0, 2.0]'
    op: <=
    value: 0.0
  mechanism: at the start vertex gravity pulls the tool 25.7 N out of the object, the PD force loop passes 1/7 of it and the
    velocity-jump start the rest, and contact is lost at 0.14 s, before the tables (Θ(0) = 0) have learnt it; off the wall
    x_pd moves with the tool and the approach speed is limited to λ f_d/k̂_e, so it is off the wall until ≈ 3 s (time series) ({{ time_out_of_contact
    @ experiment=hsufu1996_afcf, controller.fuzzy=true, controller.gravity_compensation=false, controller.rotation.s_universe=[-2.0,
    2.0] | sig=3 }} s out of contact in all)
  control:
    off: fuzzy term off (PD on s, no model terms)
    where: {controller.fuzzy: false}
  short: contact kept with HF96's own law
- claim: contact kept on other shapes and centres (55 × 50 and 65 × 40 mm, two centres), afcf, worst of 4 [s out of contact]
  source: HF96 (one ellipse; ours)
  published: (one ellipse)
  label: 'set-up ours: hsufu1996_shapes'
  check:
    metric: time_out_of_contact
    where:
      experiment: hsufu1996_shapes
      controller: afcf
    stat: max
    op: <=
    value: 0.0
  mechanism: 'afcf, which has no inertia model, loses contact on the 65 × 40 mm ellipse at (0.505, −0.004) rotated 10° (curvature
    warning: near the start vertex the contact point must go from rest to ≈ 0.37 m/s around a 25 mm radius of curvature),
    and its lap-2 contour is then {{ max contour_max_per_lap[1] @ experiment=hsufu1996_shapes, controller=afcf | scale=1000,
    sig=2 }} mm off; fsmc2 (model-based) keeps contact on all four (worst {{ max time_out_of_contact @ experiment=hsufu1996_shapes,
    controller=fsmc2 | sig=2 }} s) with lap-2 contours {{ min contour_max_per_lap[1] @ experiment=hsufu1996_shapes, controller=fsmc2
    | scale=1000000, sig=2 }}–{{ max contour_max_per_lap[1] @ experiment=hsufu1996_shapes, controller=fsmc2 | scale=1000000,
    sig=2 }} µm off (by construction, as on the main ellipse)'

  control:
    off: fsmc2 in afcf's place (a model-based law that keeps contact)
    where: {controller: fsmc2}
  short: contact kept on other ellipses
- claim: 'the position error is driven towards zero: lap-3 ‖e_p‖ RMS, afcf < 0.1 mm'
  source: HF96 §4, Fig. 5 ("quickly driven toward zero")
  published: quickly driven towards zero after the first period
  label: 'target ours, fixed before the run: M99''s precision ε = 0.1 mm (HF96 prints no figure)'
  check:
    metric: position_rms_per_lap[2]
    where: {experiment: hsufu1996, controller: afcf}
    op: <
    value: 0.0001
  control:
    off: fuzzy term off (PD on s)
    where: {experiment: hsufu1996_afcf, controller: null, controller.fuzzy: false, controller.gravity_compensation: true,
            controller.rotation.s_universe: '[-2.0, 2.0]'}
  mechanism: '{{ position_rms_per_lap[2] @ experiment=hsufu1996, controller=afcf | scale=1000, sig=3 }} mm in lap 3 ({{ position_rms_per_lap[0]
    @ experiment=hsufu1996, controller=afcf | scale=1000, sig=3 }} mm in lap 1)'
  short: lap-3 position error below 0.1 mm
- claim: 'the height of the path is tracked: lap-3 RMS of z_d − z, afcf < 0.1 mm'
  source: HF96 §4 (the path rises and falls by 25 mm along the lap, z = z_0 + 0.025 (1 − cos θ))
  published: (Fig. 5 shows ‖e_p‖ only)
  label: 'target ours, fixed before the run: M99''s precision ε = 0.1 mm'
  check:
    metric: height_rms_per_lap[2]
    where: {experiment: hsufu1996, controller: afcf}
    op: <
    value: 0.0001
  control:
    off: fuzzy term off (PD on s)
    where: {experiment: hsufu1996_afcf, controller: null, controller.fuzzy: false, controller.gravity_compensation: true,
            controller.rotation.s_universe: '[-2.0, 2.0]'}
  mechanism: '{{ height_rms_per_lap[2] @ experiment=hsufu1996, controller=afcf | scale=1000, sig=3 }} mm in lap 3'

  short: lap-3 height error below 0.1 mm