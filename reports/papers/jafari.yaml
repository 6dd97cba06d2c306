# One paper of the registry read by fsmc_lab/report/registry.py; format and verdict rules: reports/papers/README.md.
title: Jafari et al. — VSMRC fuzzy sliding mode hybrid impedance control, 6-DOF PUMA 560, tilted plane
order: 30
experiments:
- jafari
- jafari_sign
- jafari_models
- jafari_rate
- jafari_reaching
- jafari_no_reaching
- jafari_disturbance
- jafari_disturbance_damping
- jafari_disturbance_smc
- jafari_samerate
- jafari_samerate_friction
- jafari_robust_gain
- jafari_robust_gain_constant
- jafari_reaching_robust
- jafari_saturation
- jafari_disturbance_saturation
- jafari_friction
- jafari_friction_smoothing
- jafari_samerate_no_reaching
- jafari_disturbance_smc_no_reaching
report: jafari.md
notes: notes/jafari.md
published:
  title: Jafari et al., VSMRC fuzzy sliding mode hybrid impedance control, 6-DOF PUMA 560, tilted plane with friction, free-space
    approach and impact
  by: controller
  metric: impact_time
  unit: s
  reference: fsmhic
  claims:
  - '§IV, Fig. 4: a collision happens at about t = 0.29 s; the commanded impedance limits the approach velocity, so the impact
    force is bounded (impact_time, impact_peak_force; with h0 = 19 mm the objective impedance predicts M_d/C_d + h0 C_d/F_d
    = 0.292 s).'
  - '§IV, Figs. 3–4: after the collision position and contact force track the desired circle and F_d = 10 N (force_error_rms_after_impact,
    path_error_rms, contact_lost_after_impact).'
  - '§III.C, Fig. 5: the fuzzy reaching law removes the chattering of the control torques that a sign-based sliding mode shows
    (chattering_index of fsmhic with reaching = fuzzy vs sign, same E).'
  - 'Theorem 3.1, eq. (40): the sliding surface is reached in finite time, t_r ≤ t_max.'
presentation:
  summary_metrics:
  - impact_time
  - impact_peak_force
  - contact_lost_after_impact
  - force_error_rms_after_impact
  - force_error_max_after_impact
  - path_error_rms
  - path_error_max
  - chattering_index
  - chattering_index_after_impact
  - peak_torque
  ratio_plots: false
  sse_scatter: false
  contour_plot:
    origin:
    - 0.45
    - 0.0
    - 0.6
    axes:
    - - 0.8660254037844387
      - 0.0
      - -0.5
    - - 0.0
      - -1.0
      - 0.0
    labels:
    - along n2 (down the slope)
    - along n3 = −y
    where:
      uncertainty:
      - exact
      experiment:
      - jafari
      - jafari_sign
    caption: tool path on the tilted plane (cf. J Fig. 3) and tangential error, exact-model runs
  selected_plots:
  - name: impact
    caption: normal force around the impact (cf. J Fig. 4), exact-model runs
    columns:
    - f_n
    labels:
    - f_n [N]
    reference: f_d
    t_range:
    - 0.0
    - 1.5
    where:
      uncertainty:
      - exact
      experiment:
      - jafari
      - jafari_sign
  - name: torques
    caption: joint torques (cf. J Fig. 5), exact-model runs
    columns:
    - tau_0
    - tau_1
    - tau_2
    - tau_3
    - tau_4
    - tau_5
    labels:
    - τ_1 [N·m]
    - τ_2 [N·m]
    - τ_3 [N·m]
    - τ_4 [N·m]
    - τ_5 [N·m]
    - τ_6 [N·m]
    where:
      uncertainty:
      - exact
      experiment:
      - jafari
      - jafari_sign
  - name: torques_zoom
    caption: joint torques over 0.1 s of the circle, exact-model runs
    columns:
    - tau_0
    - tau_1
    - tau_2
    - tau_3
    - tau_4
    - tau_5
    labels:
    - τ_1 [N·m]
    - τ_2 [N·m]
    - τ_3 [N·m]
    - τ_4 [N·m]
    - τ_5 [N·m]
    - τ_6 [N·m]
    t_range:
    - 10.0
    - 10.1
    where:
      uncertainty:
      - exact
      experiment:
      - jafari
      - jafari_sign
  - name: force_disturbance
    caption: 'normal force under ±50 % model error and a 10 N·m joint disturbance (jafari_disturbance, 1 kHz): fuzzy reaching
      law, sign law, no reaching term (E = 0) and E = 0 with D + E/σ'
    columns:
    - f_err
    labels:
    - f_n − f_d [N]
    t_range:
    - 0.5
    - 5.0
    where:
      experiment:
      - jafari_disturbance
      - jafari_disturbance_damping
    label:
    - experiment
    - controller.reaching
    - controller.reaching_gain
  - name: torques_samerate
    caption: joint torques 1–3 of fsmhic and boundary-layer smc at the same 2 kHz, exact model (jafari_samerate), 50 ms of
      the circle
    columns:
    - tau_0
    - tau_1
    - tau_2
    labels:
    - τ_1 [N·m]
    - τ_2 [N·m]
    - τ_3 [N·m]
    t_range:
    - 3.0
    - 3.05
    where:
      experiment:
      - jafari_samerate
    label:
    - controller
rows:
- claim: impact time of fsmhic, exact model, within 10 % of M_d/C_d + h0 C_d/F_d = 0.292 s
  source: J §IV, Fig. 4
  published: ≈ 0.29 s
  check:
    metric: impact_time
    where:
      controller: fsmhic
      controller.reaching: fuzzy
      uncertainty: exact
      experiment: jafari
    op: within
    value:
    - 0.292
    - 0.0292
  by_construction: 'the start height h0 = 19 mm was chosen so that the objective impedance''s free-space approach (M_d ë +
    C_d ė = F_d: speed F_d/C_d after a lag M_d/C_d) lands on J''s 0.29 s; every fsmhic variant touches then (E = 0: {{ impact_time
    @ experiment=jafari_reaching, controller.reaching_gain=[0.0, 0.0, 0.0, 0.0, 0.0, 0.0] | sig=3 }} s, sign law {{ impact_time
    @ experiment=jafari_sign, uncertainty=exact | sig=3 }} s), while smc, which knows where the plane is, touches at {{ impact_time
    @ experiment=jafari, controller=smc, uncertainty=exact | sig=2 }} s'
- claim: the impact is bounded, peak normal force < 1.5 F_d (every fsmhic run, max)
  source: J §III.A eqs. (15)–(16), §IV Fig. 4
  published: bounded collision force
  label: 'target ours: J prints no peak (Fig. 4 reads ≈ 11 N on F_d = 10 N); the bound comes from the objective impedance,
    not the reaching law (E = 0: {{ impact_peak_force @ experiment=jafari_reaching, controller.reaching=fuzzy, controller.reaching_gain=[0.0,
    0.0, 0.0, 0.0, 0.0, 0.0] | sig=3 }} N); the hybrid PI baseline, without it, hits {{ impact_peak_force @ experiment=jafari,
    controller=hybrid_pi | sig=3 }} N'
  check:
    metric: impact_peak_force
    where:
      controller: fsmhic
      controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
    stat: max
    op: <
    value: 15.0
  control:
    off: E = 0
    where: {controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'}
- claim: contact is kept after the impact (every fsmhic run, max) [s]
  source: J §IV, Figs. 3–4
  published: stable contact
  check:
    metric: contact_lost_after_impact
    where:
      controller: fsmhic
    stat: max
    op: <=
    value: 0.0
  by_construction: boundary-layer smc and the hybrid PI baseline keep contact after the impact on the same runs as well
    (only impedance control loses it); staying on a surface pushed with 10 N is what any force-holding controller does here,
    so the row is not evidence about VSMRC
- claim: normal force tracks F_d after the impact, force error RMS < 0.1 N (fsmhic, worst of the exact and ±30 % models)
  source: J §IV, Fig. 4
  published: tracks F_d = 10 N
  label: 'target ours: 1 % of F_d, finer than Fig. 4 can show'
  check:
    metric: force_error_rms_after_impact
    where:
      controller: fsmhic
      experiment: jafari
    stat: max
    op: <
    value: 0.1
  by_construction: 'the same runs with the reaching term off (E = 0, jafari_no_reaching) track F_d too: {{ force_error_rms_after_impact
    @ experiment=jafari_no_reaching, uncertainty=exact | sig=3 }} N exact, {{ force_error_rms_after_impact @ experiment=jafari_no_reaching,
    uncertainty=mass30 | sig=3 }} N with ±30 % links, so the row shows the sliding surface and the hybrid structure, not
    the fuzzy reaching law; what the law adds under ±30 % is the ratio {{ force_error_rms_after_impact @ experiment=jafari,
    controller=fsmhic, uncertainty=mass30 | sig=3 }} / {{ force_error_rms_after_impact @ experiment=jafari_no_reaching,
    uncertainty=mass30 | sig=3 }}, and under ±50 % links with a disturbance the force-error row of jafari_disturbance below
    (smc, with the same contact, misses the target with ±30 % links: {{ force_error_rms_after_impact @ experiment=jafari,
    controller=smc, uncertainty=mass30 | sig=3 }} N)'
- claim: the circle is tracked, tangential error RMS < 1 mm (fsmhic, worst run of the J sweeps)
  source: J §IV, Fig. 3
  published: stable desired circle tracking
  label: 'target from Fig. 3: its grid is 20 mm, nothing below ≈ 1 mm is visible'
  check:
    metric: path_error_rms
    where:
      controller: fsmhic
      experiment: jafari
    stat: max
    op: <
    value: 0.001
  pass: reproduced with a deviation
  deviation: 'the error ({{ path_error_rms @ controller=fsmhic, experiment=jafari, uncertainty=exact | scale=1000, sig=3 }}
    mm with the exact model) is the friction floor μF_d/K_d = 0.2 × 10 N / 4000 N/m = 0.5 mm: J eq. (17) puts the whole measured
    force, the surface friction included, into e_f, and on the position axes K_d e = −e_f then holds the tool behind the circle;
    with e_f zeroed there (controller.tangential_force_error=false) it is {{ path_error_rms @ experiment=jafari_samerate_friction
    | scale=1000000, sig=2 }} µm'
  control:
    off: E = 0
    where: {experiment: jafari_no_reaching}
- claim: fsmhic tracks the circle better than boundary-layer SMC at the same control rate (2 kHz, exact model; path error
    ratio < 1)
  source: J abstract, §IV ("improves tracking error as well")
  published: better tracking than traditional SMC
  check:
    ratio:
      metric: path_error_rms
      where:
        experiment: jafari_samerate
        controller: fsmhic
        controller.tangential_force_error: true
      over:
        experiment: jafari_samerate
        controller: smc
    op: <
    value: 1.0
  mechanism: J eq. (17) leaves the friction floor μF_d/K_d in fsmhic's tangential error ({{ path_error_rms @ experiment=jafari_samerate,
    controller=fsmhic, controller.tangential_force_error=true | scale=1000, sig=3 }} mm), while smc (M99's gains, implicit
    force control on the known plane) tracks to {{ path_error_rms @ experiment=jafari_samerate, controller=smc | scale=1000000,
    sig=2 }} µm
  control:
    off: E = 0
    where: {experiment: jafari_samerate_no_reaching, controller: fsmhic, controller.tangential_force_error: true}
- claim: the same with e_f zeroed on the position axes (our variant of J eq. 17, controller.tangential_force_error=false)
  source: J eq. (17); ours
  published: better tracking than traditional SMC
  label: our variant, not J's law
  check:
    ratio:
      metric: path_error_rms
      where:
        experiment: jafari_samerate_friction
      over:
        experiment: jafari_samerate
        controller: smc
    op: <
    value: 1.0
  pass: reproduced with a deviation
  deviation: 'only without the friction in e_f on the position axes, which J''s eq. (17) keeps: {{ path_error_rms @ experiment=jafari_samerate_friction
    | scale=1000000, sig=2 }} µm against smc''s {{ path_error_rms @ experiment=jafari_samerate, controller=smc | scale=1000000,
    sig=2 }} µm'
  control:
    off: E = 0
    where: {experiment: jafari_samerate_no_reaching, controller.tangential_force_error: false}
- claim: fsmhic's torques chatter less than boundary-layer SMC's at the same control rate (2 kHz, exact model; chattering
    ratio < 0.5)
  source: J abstract, §I ("removing the chattering in comparison with the traditional sliding mode controller technique using
    boundary layer"), Fig. 5
  published: chattering removed relative to boundary-layer SMC
  label: 'target ours: "removing" read as at least halving'
  check:
    ratio:
      metric: chattering_index
      where:
        experiment: jafari_samerate
        controller: fsmhic
        controller.tangential_force_error: true
      over:
        experiment: jafari_samerate
        controller: smc
    op: <
    value: 0.5
  mechanism: 'both laws are continuous inside their layers: after the impact the torque total variation is {{ chattering_index_after_impact
    @ experiment=jafari_samerate, controller=fsmhic, controller.tangential_force_error=true | sig=3 }} N·m/s (fsmhic) against
    {{ chattering_index_after_impact @ experiment=jafari_samerate, controller=smc | sig=3 }} N·m/s (smc); the whole-run difference
    is smc''s earlier, harder touch-down. With ±30 % models at 2 kHz (jafari_rate) it is {{ chattering_index @ experiment=jafari_rate,
    controller=fsmhic, sim.control_period=0.0005 | sig=3 }} against {{ chattering_index @ experiment=jafari_rate, controller=smc,
    sim.control_period=0.0005 | sig=3 }} N·m/s'
  control:
    off: E = 0
    where: {experiment: jafari_samerate_no_reaching, controller: fsmhic, controller.tangential_force_error: true}
- claim: at J's 1 kHz fsmhic chatters far less than smc (chattering ratio < 0.05, exact model)
  source: J Fig. 5
  published: chattering removed relative to boundary-layer SMC
  check:
    ratio:
      metric: chattering_index
      where:
        experiment: jafari
        controller: fsmhic
        controller.reaching: fuzzy
        uncertainty: exact
      over:
        experiment: jafari
        controller: smc
        uncertainty: exact
    op: <
    value: 0.05
  by_construction: 'smc runs M99''s gains, whose K_d T = 2.2 at 1 kHz exceeds the zero-order-hold limit 2: it chatters at
    the Nyquist frequency ({{ chattering_index @ experiment=jafari, controller=smc, uncertainty=exact | sig=2 }} N·m/s) because
    of its sampling, not its boundary layer; at the same 2 kHz the two are alike (row above)'
- claim: the fuzzy reaching law removes the chattering of the sign law, exact model (chattering fuzzy / sign < 0.05)
  source: J §III.C, Table 1 vs eq. (30)
  published: no chattering, unlike sign-based SMC
  check:
    ratio:
      metric: chattering_index
      where:
        experiment: jafari
        controller: fsmhic
        controller.reaching: fuzzy
        uncertainty: exact
      over:
        experiment: jafari_sign
        uncertainty: exact
    op: <
    value: 0.05
  pass: reproduced with a deviation
  deviation: 'it shows that the fuzzy law is continuous, not that it is needed: with no reaching term at all (E = 0) the torque
    is as smooth (jafari_reaching: {{ chattering_index @ experiment=jafari_reaching, controller.reaching=fuzzy, controller.reaching_gain=[0.0,
    0.0, 0.0, 0.0, 0.0, 0.0] | sig=3 }} against {{ chattering_index @ experiment=jafari_reaching, controller.reaching=fuzzy,
    controller.reaching_gain=[20.0, 20.0, 20.0, 2.0, 2.0, 2.0] | sig=3 }} N·m/s with the fuzzy law); what the fuzzy law buys
    is in the disturbance rows below'
  control:
    off: E = 0
    where: {experiment: jafari_no_reaching}
- claim: the same with ±30 % models (mass30 draws 0–4)
  source: J §III.C, Table 1 vs eq. (30)
  published: no chattering, unlike sign-based SMC
  check:
    ratio:
      metric: chattering_index
      where:
        controller: fsmhic
        controller.reaching: fuzzy
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
        uncertainty: mass30
        uncertainty.pattern: random
      over:
        controller: fsmhic
        controller.reaching: sign
        uncertainty: mass30
        uncertainty.pattern: random
    op: <
    value: 0.05
  control:
    off: E = 0
    where: {experiment: jafari_no_reaching, controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'}
- claim: under model error and disturbance the fuzzy reaching law lowers the force error (fuzzy / E = 0 < 0.8; ±50 % links,
    10 N·m joint disturbance)
  source: J §III.C–D, Theorem 3.1 (robustness against modelling errors and F(t))
  published: robust to parametric uncertainty and external disturbance
  label: 'set-up and target ours (J gives neither): jafari_disturbance'
  check:
    ratio:
      metric: force_error_rms_after_impact
      where:
        experiment: jafari_disturbance
        controller: fsmhic
        controller.reaching: fuzzy
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
        sim.control_period: 0.001
      over:
        experiment: jafari_disturbance
        controller: fsmhic
        controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'
        controller.reaching: fuzzy
    op: <
    value: 0.8
  pass: reproduced with a deviation
  deviation: 'the fuzzy law acts here as a linear gain: near s_s = 0 J Table 1''s ZE row gives E τ_fs ≈ −(E/σ) s_s, 1000 N·s/m
    on the translational axes beside D = 100 diag(M̂_r(q0)) (711 N·s/m on the normal). With E = 0 and D raised by E/σ (jafari_disturbance_damping)
    the force error is {{ force_error_rms_after_impact @ experiment=jafari_disturbance_damping | sig=3 }} N against {{ force_error_rms_after_impact
    @ experiment=jafari_disturbance, controller=fsmhic, controller.reaching=fuzzy, controller.reaching_gain=[20.0, 20.0, 20.0,
    2.0, 2.0, 2.0], sim.control_period=0.001 | sig=3 }} N with the fuzzy law and {{ force_error_rms_after_impact @ experiment=jafari_disturbance,
    controller.reaching_gain=[0.0, 0.0, 0.0, 0.0, 0.0, 0.0], controller.reaching=fuzzy | sig=3 }} N without'
  control:
    off: 'fuzzy law made linear: E = 0 with D raised by E/σ'
    where: {experiment: jafari_disturbance_damping, controller.reaching_gain: null, sim.control_period: null}
- claim: the fuzzy law keeps the sign law's disturbance rejection (force error fuzzy / sign <= 1, same set-up)
  source: J §III.C (fuzzy engine in place of eq. 30)
  published: robustness of sliding mode without its chattering
  label: 'set-up ours: jafari_disturbance'
  check:
    ratio:
      metric: force_error_rms_after_impact
      where:
        experiment: jafari_disturbance
        controller: fsmhic
        controller.reaching: fuzzy
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
        sim.control_period: 0.001
      over:
        experiment: jafari_disturbance
        controller: fsmhic
        controller.reaching: sign
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
    op: <=
    value: 1.0
  control:
    off: E = 0
    where: {controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'}
- claim: '... and without the sign law''s chattering (chattering fuzzy / sign < 0.05, same set-up)'
  source: J §III.C
  published: no chattering, unlike sign-based SMC
  label: 'set-up ours: jafari_disturbance'
  check:
    ratio:
      metric: chattering_index
      where:
        experiment: jafari_disturbance
        controller: fsmhic
        controller.reaching: fuzzy
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
        sim.control_period: 0.001
      over:
        experiment: jafari_disturbance
        controller: fsmhic
        controller.reaching: sign
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
    op: <
    value: 0.05
  control:
    off: E = 0
    where: {controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]', sim.control_period: null}
- claim: fsmhic holds the force better than boundary-layer smc under the same disturbance at the same 2 kHz (force error ratio
    < 1)
  source: J §I, §III.D (robust hybrid impedance control vs traditional SMC)
  published: more robust than traditional SMC
  label: 'set-up ours: jafari_disturbance_smc'
  check:
    ratio:
      metric: force_error_rms_after_impact
      where:
        experiment: jafari_disturbance_smc
        controller: fsmhic
      over:
        experiment: jafari_disturbance_smc
        controller: smc
    op: <
    value: 1.0
  control:
    off: E = 0
    where: {experiment: jafari_disturbance_smc_no_reaching}
- claim: the reaching law shortens the reaching phase from a large sliding error (start 20 mm off the circle, z(0) = 0; sliding-variable
    RMS fuzzy / E = 0 < 0.8)
  source: J abstract, §III.B–C ("the reaching transient response is undertaken with prescribed quality")
  published: prescribed reaching transient
  label: 'set-up and target ours: jafari_reaching'
  check:
    ratio:
      metric: sliding_variable_rms
      where:
        experiment: jafari_reaching
        controller.reaching: fuzzy
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
      over:
        experiment: jafari_reaching
        controller.reaching: fuzzy
        controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'
    op: <
    value: 0.8
  mechanism: 'far from the surface −D s_s dominates: s_s(0) = F1 e(0) = 0.4 m/s = 20σ on each tangential axis, where D s_s(0)
    is ≈ 440 and 990 N against E = 20 N, and the start demands {{ peak_torque_demanded @ experiment=jafari_reaching, controller.reaching=fuzzy,
    controller.reaching_gain=[20.0, 20.0, 20.0, 2.0, 2.0, 2.0] | sig=3 }} N·m, so the PUMA''s torque limits saturate the joints
    for {{ saturated_fraction @ experiment=jafari_reaching, controller.reaching=fuzzy, controller.reaching_gain=[20.0, 20.0,
    20.0, 2.0, 2.0, 2.0] | scale=100, sig=2 }} % of the run; the fuzzy law adds its bounded ±E only near the surface, and
    the sign law (E sgn s_s) does no better ({{ sliding_variable_rms @ experiment=jafari_reaching, controller.reaching=sign,
    controller.reaching_gain=[20.0, 20.0, 20.0, 2.0, 2.0, 2.0] | sig=3 }} against {{ sliding_variable_rms @ experiment=jafari_reaching,
    controller.reaching=fuzzy, controller.reaching_gain=[20.0, 20.0, 20.0, 2.0, 2.0, 2.0] | sig=3 }} and {{ sliding_variable_rms
    @ experiment=jafari_reaching, controller.reaching=fuzzy, controller.reaching_gain=[0.0, 0.0, 0.0, 0.0, 0.0, 0.0] | sig=3
    }} with E = 0); impact, peak and path error are the same'
  no_control: 'the ratio''s denominator is the law with its reaching term off (E = 0): the control is the check itself'
- claim: the sliding surface is reached in finite time, t_r <= t_max of eq. (40) (fsmhic, fuzzy law, start 20 mm off the
    circle, jafari_reaching)
  source: J §III.D, eqs. (34)–(40)
  published: finite-time reaching
  label: 't_r: the time by which both tangential components of s_s, 20 σ off at the start, have crossed zero; t_max of eq.
    (40) from M_r(q0), D, E and s_s(0): {{ reaching_time_bound @ experiment=jafari_reaching, controller.reaching=fuzzy, controller.reaching_gain=[20.0,
    20.0, 20.0, 2.0, 2.0, 2.0] | sig=3 }} s'
  check:
    metric: reaching_time_over_bound
    where:
      experiment: jafari_reaching
      controller.reaching: fuzzy
      controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
    stat: max
    op: <=
    value: 1.0
  by_construction: 'without any reaching term (E = 0) s_s crosses zero at {{ reaching_time @ experiment=jafari_reaching,
    controller.reaching=fuzzy, controller.reaching_gain=[0.0, 0.0, 0.0, 0.0, 0.0, 0.0] | sig=3 }} s as well, and the fuzzy law
    at {{ reaching_time @ experiment=jafari_reaching, controller.reaching=fuzzy, controller.reaching_gain=[20.0, 20.0, 20.0,
    2.0, 2.0, 2.0] | sig=3 }} s: the impact at {{ impact_time @ experiment=jafari_reaching, controller.reaching=fuzzy, controller.reaching_gain=[20.0,
    20.0, 20.0, 2.0, 2.0, 2.0] | sig=3 }} s drives s_s through zero, so the row does not show the law''s finite-time reaching.
    Only the sign law reaches before the impact ({{ reaching_time @ experiment=jafari_reaching, controller.reaching=sign, controller.reaching_gain=[20.0,
    20.0, 20.0, 2.0, 2.0, 2.0] | sig=3 }} s); eq. (40) assumes |τ_fs,i| = 1 off the surface, which the fuzzy law''s ZE cells
    break near it: without the impact its reaching is only asymptotic (tests/test_fsmhic.py, 5 mm start)'
- claim: 'the controller needs neither the environment''s stiffness nor its location: force error after the impact with the
    nominal plane 5 mm off equals the one with k_e told half (ratio within 1 ± 0.05)'
  source: J abstract, §III.A ("the distance between the end-effector and the environment is totally unknown")
  published: unknown environment
  check:
    ratio:
      metric: force_error_rms_after_impact
      where:
        experiment: jafari
        controller: fsmhic
        uncertainty: surface
      over:
        experiment: jafari
        controller: fsmhic
        uncertainty: stiffness
    op: within
    value:
    - 1.0
    - 0.05
  by_construction: 'fsmhic''s law reads neither k̂_e nor the nominal plane''s position, so its two runs are one simulation
    ({{ force_error_rms_after_impact @ experiment=jafari, controller=fsmhic, uncertainty=surface | sig=10 }} and {{ force_error_rms_after_impact
    @ experiment=jafari, controller=fsmhic, uncertainty=stiffness | sig=10 }} N): the ratio is 1 for any law that reads neither,
    with or without its reaching term; the row shows that structure, which smc lacks, not a robustness measured against
    a model error the law sees'
  label: the law uses neither (no K_d on the force axis, S drops r_d along the normal), with or without its reaching term
    (E = 0, jafari_no_reaching, ratio {{ force_error_rms_after_impact @ experiment=jafari_no_reaching, uncertainty=surface | sig=3
    }} / {{ force_error_rms_after_impact @ experiment=jafari_no_reaching, uncertainty=stiffness | sig=3 }}); smc, which does implicit
    force control on the nominal plane, has {{ force_error_rms_after_impact @ experiment=jafari, controller=smc, uncertainty=surface | sig=3
    }} N with the plane 5 mm off and {{ force_error_rms_after_impact @ experiment=jafari, controller=smc, uncertainty=stiffness
    | sig=3 }} N with k_e told half
- claim: the objective impedance bounds the free-space approach speed, n1·ṙ <= F_d/C_d = 66.7 mm/s (every fuzzy fsmhic
    run of the jafari sweeps, max)
  source: J §III.A, eq. (16)
  published: approach velocity limited by the commanded impedance
  label: 'F_d/C_d = 10 N / 150 N·s/m, to 3 significant figures; with no reaching term (E = 0, jafari_no_reaching) the
    approach is the same ({{ max approach_speed_max @ experiment=jafari_no_reaching | scale=1000, sig=4 }} mm/s), as eq.
    (16) says: the bound is the objective impedance''s. The hybrid PI baseline, without it, approaches at {{ approach_speed_max
    @ experiment=jafari, controller=hybrid_pi, uncertainty=exact | scale=1000, sig=3 }} mm/s'
  check:
    metric: approach_speed_max
    where:
      experiment: jafari
      controller: fsmhic
      controller.reaching: fuzzy
    stat: max
    op: <=
    value: 0.0667
  control:
    'off': 'the objective impedance (hybrid PI baseline)'
    check:
      metric: approach_speed_max
      where:
        experiment: jafari
        controller: hybrid_pi
      stat: max
      op: <=
      value: 0.0667
- claim: 'on the sliding surface the error obeys the objective impedance M_d ë_I + C_d ė_I + K_d e = −e_f: residual RMS
    after the impact < 0.05 F_d = 0.5 N (every fuzzy fsmhic run of the jafari sweeps, max)'
  source: J §III.B, eqs. (18)–(23)
  published: the objective impedance holds on s_s = 0
  label: 'target ours; the residual is taken from the logged motion and the measured force over the samples with every |s_s,i|
    <= σ_i, from 0.2 s after the first contact: with the exact model all of them ({{ impedance_on_surface_share @ experiment=jafari,
    controller=fsmhic, controller.reaching=fuzzy, uncertainty=exact | scale=100, sig=3 }} %, residual {{ impedance_residual_rms_after_impact
    @ experiment=jafari, controller=fsmhic, controller.reaching=fuzzy, uncertainty=exact | sig=2 }} N), with ±30 % links only
    {{ impedance_on_surface_share @ experiment=jafari, controller=fsmhic, controller.reaching=fuzzy, uncertainty=mass30, uncertainty.pattern=random,
    uncertainty.seed=0 | scale=100, sig=2 }} % of them'
  check:
    metric: impedance_residual_rms_after_impact
    where:
      experiment: jafari
      controller: fsmhic
      controller.reaching: fuzzy
    stat: max
    op: <
    value: 0.5
  by_construction: 'with the compensator gains of eq. (23) the residual is M_d(ṡ_s − F2AF2⁻¹s_s), so the row measures how
    still s_s is held, and the equivalent control with −D s_s holds it without any reaching term: E = 0 (jafari_no_reaching)
    gives {{ max impedance_residual_rms_after_impact @ experiment=jafari_no_reaching | sig=3 }} N at most ({{ impedance_residual_rms_after_impact
    @ experiment=jafari_no_reaching, uncertainty=exact | sig=2 }} N exact). The row shows the surface design of eqs. (19)–(23),
    not the fuzzy reaching law; the sign law, which chatters on the surface, leaves {{ impedance_residual_rms_after_impact
    @ experiment=jafari_disturbance, controller.reaching=sign, controller.reaching_gain=[20.0, 20.0, 20.0, 2.0, 2.0, 2.0] | sig=3
    }} N under ±50 % links and the disturbance'
  control:
    'off': 'E = 0'
    where: {experiment: jafari_no_reaching}
- claim: Theorem 3.1's robust term K τ_df lowers the force error under model error and disturbance (force error K = 1 /
    K = 0 < 0.8; ±50 % links, 10 N·m joint disturbance, fuzzy law)
  source: J Theorem 3.1, eqs. (31)–(33)
  published: robust to parametric uncertainty and external disturbance
  label: 'set-up, K and target ours (J prints neither K nor δ_T): jafari_robust_gain; δ_T = 0.3 |M̂_r||r̈_eq| + 0.3 |Ĝ_r|
    is our reading of eq. (31). K = 0.5: {{ force_error_rms_after_impact @ experiment=jafari_robust_gain, controller.robust_gain=0.5
    | sig=3 }} N; K = 2: {{ force_error_rms_after_impact @ experiment=jafari_robust_gain, controller.robust_gain=2.0 | sig=3
    }} N, the torque clipped {{ saturated_fraction @ experiment=jafari_robust_gain, controller.robust_gain=2.0 | scale=100,
    sig=2 }} % of the time'
  check:
    ratio:
      metric: force_error_rms_after_impact
      where:
        experiment: jafari_robust_gain
        controller.robust_gain: 1.0
      over:
        experiment: jafari_robust_gain
        controller.robust_gain: 0.0
    op: <
    value: 0.8
  by_construction: 'the same extra gain without the model-error bound does as well: K = 0 with E raised by δ_T''s mean over
    the K = 1 run (jafari_robust_gain_constant) gives {{ force_error_rms_after_impact @ experiment=jafari_robust_gain_constant
    | sig=3 }} N against {{ force_error_rms_after_impact @ experiment=jafari_robust_gain, controller.robust_gain=1.0 | sig=3
    }} N with K = 1 and {{ force_error_rms_after_impact @ experiment=jafari_robust_gain, controller.robust_gain=0.0 | sig=3
    }} N at K = 0: the term acts as a larger reaching gain, and δ_T''s dependence on |M̂_r||r̈_eq| and |Ĝ_r| adds nothing
    measurable'
  control:
    'off': 'δ_T''s model bound (K = 0, E raised by δ_T''s mean)'
    where: {experiment: jafari_robust_gain_constant, controller.robust_gain: 0.0}
- claim: '... and keeps the torque chattering-free (chattering K = 1 / K = 0 < 2, same set-up)'
  source: J Theorem 3.1, §III.C
  published: chattering-free robust control
  label: 'target ours: jafari_robust_gain'
  check:
    ratio:
      metric: chattering_index
      where:
        experiment: jafari_robust_gain
        controller.robust_gain: 1.0
      over:
        experiment: jafari_robust_gain
        controller.robust_gain: 0.0
    op: <
    value: 2.0
  mechanism: 'δ_T contains |r̈_eq| = |S r̈_d − F1 ė − F2 ż|, which the law evaluates from the sampled state, so K δ_T τ_fs
    multiplies the fuzzy output by a signal that moves from sample to sample: {{ chattering_index @ experiment=jafari_robust_gain,
    controller.robust_gain=1.0 | sig=3 }} against {{ chattering_index @ experiment=jafari_robust_gain, controller.robust_gain=0.0
    | sig=3 }} N·m/s, and {{ chattering_index @ experiment=jafari_robust_gain, controller.robust_gain=2.0 | sig=3 }} N·m/s at
    K = 2. The constant gain of the same mean (jafari_robust_gain_constant) chatters no more than K = 0 ({{ chattering_index
    @ experiment=jafari_robust_gain_constant | sig=3 }} N·m/s)'
  control:
    'off': 'δ_T''s model bound (K = 0, E raised by δ_T''s mean)'
    where: {experiment: jafari_robust_gain_constant, controller.robust_gain: 0.0}
- claim: with the robust term (K = 1) the fuzzy law reaches s_s = 0 in finite time and before the impact (t_r / t_imp < 1;
    start 20 mm off the circle, z(0) = 0)
  source: J §III.D, Theorem 3.1, eqs. (34)–(40)
  published: finite-time reaching
  label: 'set-up ours: jafari_reaching_robust; t_r = {{ reaching_time @ experiment=jafari_reaching_robust, controller.reaching=fuzzy
    | sig=3 }} s, impact at {{ impact_time @ experiment=jafari_reaching_robust, controller.reaching=fuzzy | sig=3 }} s, eq. (40)''s
    bound {{ reaching_time_bound @ experiment=jafari_reaching_robust, controller.reaching=fuzzy | sig=3 }} s. At K = 0 the fuzzy
    law crosses only with the impact (t_r / t_imp = {{ reaching_time_over_impact_time @ experiment=jafari_reaching, controller.reaching=fuzzy,
    controller.reaching_gain=[20.0, 20.0, 20.0, 2.0, 2.0, 2.0] | sig=3 }}; E = 0: {{ reaching_time_over_impact_time @ experiment=jafari_reaching,
    controller.reaching=fuzzy, controller.reaching_gain=[0.0, 0.0, 0.0, 0.0, 0.0, 0.0] | sig=3 }}); the boundary-layer law
    with K = 1 reaches at {{ reaching_time @ experiment=jafari_reaching_robust, controller.reaching=saturation | sig=3 }} s'
  check:
    metric: reaching_time_over_impact_time
    where:
      experiment: jafari_reaching_robust
      controller.reaching: fuzzy
    op: <
    value: 1.0
  control:
    'off': 'K = 0'
    where: {experiment: jafari_reaching, controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'}
- claim: fsmhic tracks the circle better than the same VSMRC with a boundary-layer reaching term (J's comparator read as
    −E sat(s_s/φ), φ = σ; path error ratio < 0.9, J's 1 kHz, exact model)
  source: J abstract, §IV ("improves tracking error as well"), §I ("traditional sliding mode ... using boundary layer")
  published: better tracking than traditional SMC
  label: 'comparator and target ours: J does not define its SMC; "better" read as at least 10 % lower, the index''s rule for
    a "beats" row, chosen after both runs had been read (0.496 mm each); φ = σ gives the saturation law the fuzzy
    law''s slope E/σ at s_s = 0 (jafari_saturation)'
  check:
    ratio:
      metric: path_error_rms
      where:
        experiment: jafari
        controller: fsmhic
        controller.reaching: fuzzy
        uncertainty: exact
      over:
        experiment: jafari_saturation
        controller.boundary_layer: '[0.02, 0.02, 0.02, 0.05, 0.05, 0.05]'
        uncertainty: exact
    op: <
    value: 0.9
  mechanism: 'both laws keep s_s inside their layers, where the fuzzy law''s ZE row is the saturation law''s slope, so both
    leave the friction floor μF_d/K_d of eq. (17): {{ path_error_rms @ experiment=jafari, controller=fsmhic, controller.reaching=fuzzy,
    uncertainty=exact | scale=1000, sig=4 }} mm against {{ path_error_rms @ experiment=jafari_saturation, controller.boundary_layer=[0.02,
    0.02, 0.02, 0.05, 0.05, 0.05], uncertainty=exact | scale=1000, sig=4 }} mm (±30 % links: {{ path_error_rms @ experiment=jafari,
    controller=fsmhic, controller.reaching=fuzzy, uncertainty=mass30, uncertainty.pattern=random, uncertainty.seed=0 | scale=1000,
    sig=4 }} against {{ path_error_rms @ experiment=jafari_saturation, controller.boundary_layer=[0.02, 0.02, 0.02, 0.05, 0.05,
    0.05], uncertainty=mass30 | scale=1000, sig=4 }} mm)'
  control:
    'off': 'E = 0'
    where: {experiment: jafari_no_reaching}
- claim: fsmhic's torques chatter less than the boundary-layer VSMRC's (chattering ratio < 0.5, φ = σ, J's 1 kHz, exact
    model)
  source: J abstract, §I ("removing the chattering in comparison with the traditional sliding mode controller technique using
    boundary layer"), Fig. 5
  published: chattering removed relative to boundary-layer SMC
  label: 'comparator and target ours: "removing" read as at least halving; jafari_saturation'
  check:
    ratio:
      metric: chattering_index
      where:
        experiment: jafari
        controller: fsmhic
        controller.reaching: fuzzy
        uncertainty: exact
      over:
        experiment: jafari_saturation
        controller.boundary_layer: '[0.02, 0.02, 0.02, 0.05, 0.05, 0.05]'
        uncertainty: exact
    op: <
    value: 0.5
  mechanism: 'near s_s = 0 the fuzzy law is the saturation law (same slope E/σ), and neither leaves the layer after the impact:
    {{ chattering_index @ experiment=jafari, controller=fsmhic, controller.reaching=fuzzy, uncertainty=exact | sig=4 }} against
    {{ chattering_index @ experiment=jafari_saturation, controller.boundary_layer=[0.02, 0.02, 0.02, 0.05, 0.05, 0.05], uncertainty=exact
    | sig=4 }} N·m/s. What chatters is a thin layer: with φ = σ/4 the boundary-layer law reaches {{ chattering_index @ experiment=jafari_saturation,
    controller.boundary_layer=[0.005, 0.005, 0.005, 0.0125, 0.0125, 0.0125], uncertainty=exact | sig=3 }} N·m/s (row below)'
  control:
    'off': 'E = 0'
    where: {experiment: jafari_no_reaching}
- claim: the same against a layer four times thinner (φ = σ/4; chattering ratio < 0.5)
  source: J §I, Fig. 5
  published: chattering removed relative to boundary-layer SMC
  label: 'φ = σ/4 ours (J prints no layer width): its slope E/φ is four times the fuzzy law''s at s_s = 0'
  check:
    ratio:
      metric: chattering_index
      where:
        experiment: jafari
        controller: fsmhic
        controller.reaching: fuzzy
        uncertainty: exact
      over:
        experiment: jafari_saturation
        controller.boundary_layer: '[0.005, 0.005, 0.005, 0.0125, 0.0125, 0.0125]'
        uncertainty: exact
    op: <
    value: 0.5
  by_construction: 'any law that does not steepen the loop passes: with no reaching term at all (E = 0, jafari_no_reaching)
    the torque varies {{ chattering_index @ experiment=jafari_no_reaching, uncertainty=exact | sig=3 }} N·m/s against the thin
    layer''s {{ chattering_index @ experiment=jafari_saturation, controller.boundary_layer=[0.005, 0.005, 0.005, 0.0125, 0.0125,
    0.0125], uncertainty=exact | sig=3 }} N·m/s: the ratio shows the thin layer''s slope E/φ = 4000 N·s/m at 1 kHz, not the fuzzy
    law'
  control:
    'off': 'E = 0'
    where: {experiment: jafari_no_reaching}
- claim: fsmhic holds the force better than the boundary-layer VSMRC under ±50 % links and a 10 N·m joint disturbance (force
    error ratio < 0.9, φ = σ, 1 kHz)
  source: J §I, §III.D (robust hybrid impedance control vs traditional SMC)
  published: more robust than traditional SMC
  label: 'set-up, comparator and target ours, the target (at least 10 % lower) chosen after both runs had been read:
    jafari_disturbance_saturation'
  check:
    ratio:
      metric: force_error_rms_after_impact
      where:
        experiment: jafari_disturbance
        controller: fsmhic
        controller.reaching: fuzzy
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
      over:
        experiment: jafari_disturbance_saturation
        controller.robust_gain: 0.0
    op: <
    value: 0.9
  mechanism: 'the force error is set by the linear part both laws share near s_s = 0 (E/σ beside D): {{ force_error_rms_after_impact
    @ experiment=jafari_disturbance, controller.reaching=fuzzy, controller.reaching_gain=[20.0, 20.0, 20.0, 2.0, 2.0, 2.0] | sig=4
    }} N (fuzzy) against {{ force_error_rms_after_impact @ experiment=jafari_disturbance_saturation, controller.robust_gain=0.0
    | sig=4 }} N (saturation); with K = 1 {{ force_error_rms_after_impact @ experiment=jafari_robust_gain, controller.robust_gain=1.0
    | sig=4 }} against {{ force_error_rms_after_impact @ experiment=jafari_disturbance_saturation, controller.robust_gain=1.0
    | sig=4 }} N'
  control:
    'off': 'E = 0'
    where: {controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'}
- claim: force tracking needs no knowledge of the surface friction (force error RMS after the impact < 0.1 N for μ = 0, 0.1,
    0.2, 0.4; fsmhic, exact model, max)
  source: J §II eq. (9), §IV ("unknown friction coefficient μ = 0.2")
  published: unknown friction coefficient
  label: 'μ values ours (J runs μ = 0.2 only): jafari_friction'
  check:
    metric: force_error_rms_after_impact
    where:
      experiment: jafari_friction
      controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
    stat: max
    op: <
    value: 0.1
  by_construction: 'the law reads no μ (the measured friction force enters e_f as it is), with or without its reaching term:
    E = 0 keeps {{ max force_error_rms_after_impact @ experiment=jafari_friction, controller.reaching_gain=[0.0, 0.0, 0.0, 0.0,
    0.0, 0.0] | sig=3 }} N at most over the same μ'
  control:
    'off': 'E = 0'
    where: {controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'}
- claim: '... and the circle error does not grow with μ (path error RMS μ = 0.4 / μ = 0.1 within 1 ± 0.5)'
  source: J §IV, Fig. 3 (circle tracked with unknown μ)
  published: stable desired circle tracking with unknown friction
  label: 'target ours: jafari_friction'
  check:
    ratio:
      metric: path_error_rms
      where:
        experiment: jafari_friction
        task.friction: 0.4
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
      over:
        experiment: jafari_friction
        task.friction: 0.1
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
    op: within
    value:
    - 1.0
    - 0.5
  mechanism: 'J eq. (17) puts the measured friction force into e_f on the position axes, so K_d e = −e_f holds the tool μF_d/K_d
    behind the circle: {{ path_error_rms @ experiment=jafari_friction, task.friction=0.0, controller.reaching_gain=[20.0, 20.0,
    20.0, 2.0, 2.0, 2.0] | scale=1000, sig=2 }} / {{ path_error_rms @ experiment=jafari_friction, task.friction=0.1, controller.reaching_gain=[20.0,
    20.0, 20.0, 2.0, 2.0, 2.0] | scale=1000, sig=3 }} / {{ path_error_rms @ experiment=jafari_friction, task.friction=0.2, controller.reaching_gain=[20.0,
    20.0, 20.0, 2.0, 2.0, 2.0] | scale=1000, sig=3 }} / {{ path_error_rms @ experiment=jafari_friction, task.friction=0.4, controller.reaching_gain=[20.0,
    20.0, 20.0, 2.0, 2.0, 2.0] | scale=1000, sig=3 }} mm at μ = 0 / 0.1 / 0.2 / 0.4 (μF_d/K_d = 0 / 0.25 / 0.5 / 1 mm); with e_f
    zeroed there (controller.tangential_force_error=false, our variant) the floor goes: {{ path_error_rms @ experiment=jafari_samerate_friction
    | scale=1000000, sig=2 }} µm at μ = 0.2 (2 kHz, jafari_samerate_friction)'
  control:
    'off': 'E = 0'
    where: {controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'}
    over: {controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'}
- claim: '... and the torque stays chattering-free (chattering μ = 0.4 / μ = 0.2 < 2)'
  source: J §IV, Fig. 5
  published: no chattering
  label: 'target ours: jafari_friction'
  check:
    ratio:
      metric: chattering_index
      where:
        experiment: jafari_friction
        task.friction: 0.4
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
      over:
        experiment: jafari_friction
        task.friction: 0.2
        controller.reaching_gain: '[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]'
    op: <
    value: 2.0
  mechanism: 'the plant''s Coulomb friction on the plane is smoothed over v_ε = 1 mm/s (task.friction_smoothing, our model), so
    its slope μf_n/v_ε along the tangential speed, 4000 N·s/m at μ = 0.4, enters the loop the law closes at 1 kHz: {{ chattering_index
    @ experiment=jafari_friction, task.friction=0.4, controller.reaching_gain=[20.0, 20.0, 20.0, 2.0, 2.0, 2.0] | sig=3 }} against
    {{ chattering_index @ experiment=jafari_friction, task.friction=0.2, controller.reaching_gain=[20.0, 20.0, 20.0, 2.0, 2.0, 2.0]
    | sig=3 }} N·m/s; with no reaching term (E = 0) {{ chattering_index @ experiment=jafari_friction, task.friction=0.4, controller.reaching_gain=[0.0,
    0.0, 0.0, 0.0, 0.0, 0.0] | sig=3 }} N·m/s, and μ = 0.4 with v_ε = 2 mm/s (the slope of μ = 0.2; jafari_friction_smoothing)
    {{ chattering_index @ experiment=jafari_friction_smoothing | sig=3 }} N·m/s: the plant''s friction model, not the reaching law'
  control:
    'off': 'E = 0'
    where: {controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'}
    over: {controller.reaching_gain: '[0.0, 0.0, 0.0, 0.0, 0.0, 0.0]'}
- claim: J requires no acceleration or force-derivative measurement
  source: J §I
  published: no acceleration, no force derivative
  not_studied: 'structural, not a run: the sign law needs neither, but the fuzzy law''s second input ṡ_s = ë_I + F1 ė + F2
    ż contains the acceleration; we estimate it by a backward difference of s_s through a 5 ms low-pass (controller.sdot_filter_time_constant),
    a choice J does not describe'
- claim: J's initial pose q(0) = [0.22, 2.1, 2.5, 0, 2.43, −0.28] rad
  source: J §IV
  published: the simulation's start
  not_studied: 'not usable: q5 = 139° lies outside the PUMA 560''s ±100° for every whole turn (q3 = 143° is −217° after
    one turn, inside its [−225°, 45°]; the start pose is checked modulo whole turns); we start at rest 19 mm above the circle''s
    first point by inverse kinematics (task.start_height, task.q_guess)'
