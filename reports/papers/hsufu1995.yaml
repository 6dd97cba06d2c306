# One paper of the registry read by fsmc_lab/report/registry.py; format and verdict rules: reports/papers/README.md.
title: Hsu & Fu 1995 — adaptive fuzzy hybrid force/position control, 5-DOF arm, circle, unknown k_e and surface
order: 40
experiments:
- hsufu1995
- hsufu1995_afhc
- hsufu1995_identifiable
- hsufu1995_tilt
- hsufu1995_noadapt
- hsufu1995_slope_bound
- hsufu1995_tuned_baselines
report: hsufu1995.md
notes: notes/hsufu1995.md
published:
  title: Hsu & Fu 1995 (ICRA), adaptive fuzzy hybrid force/position control, 5-DOF arm, circle, unknown k_e and surface
  by: controller
  metric: force_error_rms
  unit: N
  reference: afhc
  claims:
  - 'Fig. 3: during the first period (4 s) the force error is like a PD controller''s (Θ(0) = 0); after it the error is quickly
    driven towards zero (see force_rms_per_period).'
  - 'Fig. 4: the virtual force error e_p converges to zero fast (see ep_rms_per_period, ep_below_1N_after).'
  - 'Proposition 1 / Theorem 1: tracking errors converge to a neighbourhood of zero (see tangential_rms_per_period).'
presentation:
  signal_plots:
  - column: f_err
    label: force error f_n − f_d [N] (cf. HF95 Fig. 3)
    scale: linear
    where:
    - experiment: hsufu1995
      controller: afhc
    - experiment: hsufu1995_afhc
      controller.fuzzy: false
      controller.gravity_compensation: false
      controller.xd_rate_includes_adaptation: true
  - column: ctrl_e_p
    label: e_p = f_c1 − f̂_c1 [N] (cf. HF95 Fig. 4)
    scale: symlog
    where:
    - experiment: hsufu1995
      controller: afhc
    - experiment: hsufu1995_afhc
      controller.fuzzy: false
      controller.gravity_compensation: false
      controller.xd_rate_includes_adaptation: true
    - experiment: hsufu1995_identifiable
  - column: ctrl_ke_hat
    label: k̂_e [N/m]
    scale: linear
    where:
    - experiment: hsufu1995
      controller: afhc
    - experiment: hsufu1995_afhc
      controller.fuzzy: false
      controller.gravity_compensation: false
      controller.xd_rate_includes_adaptation: true
    - experiment: hsufu1995_identifiable
  - column: ctrl_xi_hat
    label: ξ̂ [N]
    scale: linear
    where:
    - experiment: hsufu1995
      controller: afhc
    - experiment: hsufu1995_afhc
      controller.fuzzy: false
      controller.gravity_compensation: false
      controller.xd_rate_includes_adaptation: true
    - experiment: hsufu1995_identifiable
  - column: ctrl_fs_0
    label: normal fuzzy output f_s1 [N]
    scale: linear
    where:
    - experiment: hsufu1995_afhc
  - column: ctrl_zoh_figure
    label: sampling figure max Re λ(T Ĥ⁻¹ D) (limit 2)
    scale: linear
    where:
    - experiment: hsufu1995_tilt
rows:
- claim: 'e_p converges fast (Fig. 4): |e_p| < 1 N after [s]'
  source: HF95 §5, Fig. 4
  published: fast
  label: 'target ours: 0.5 s, an eighth of the first period'
  check:
    metric: ep_below_1N_after
    where:
      experiment: hsufu1995
      controller: afhc
    op: <=
    value: 0.5
  control:
    off: 'adaptation off (γ1 = γ2 = 0), read as period-1 e_p RMS < 1 N'
    check:
      metric: ep_rms_per_period[0]
      where: {experiment: hsufu1995_noadapt, controller.fuzzy: true}
      op: <
      value: 1.0
  short: 'e_p below 1 N within 0.5 s'
- claim: e_p RMS in period 3 [N]
  source: HF95 §5, Fig. 4
  published: → 0
  check:
    metric: ep_rms_per_period[2]
    where:
      experiment: hsufu1995
      controller: afhc
    op: <
    value: 0.05
  control:
    off: environment adaptation off (γ1 = γ2 = 0)
    where: {experiment: hsufu1995_noadapt, controller.fuzzy: true}
  short: 'e_p → 0 by period 3'
- claim: 'e_p needs the environment adaptation (eqs. 9–10): with γ1 = γ2 = 0 the period-3 e_p RMS stays above 1 N'
  source: HF95 §3, eqs. (9)–(10)
  published: (the adaptation is the mechanism of Fig. 4)
  label: the ablation that must fail (hsufu1995_noadapt)
  check:
    metric: ep_rms_per_period[2]
    where:
      experiment: hsufu1995_noadapt
      controller.fuzzy: true
    op: '>'
    value: 1.0
  mechanism: the frozen estimates k̂_e(0) = 5000 N/m, k_e x̂_s = 0 still matched the force
  no_control: the row is itself the falsification control of the two e_p rows above (adaptation off)
  short: 'e_p needs the environment adaptation'
- claim: force error RMS in period 3 [N] (Fig. 3)
  source: HF95 §5, Fig. 3
  published: → 0 after the first period
  label: 'target ours: 2 % of F_d; not met by the baselines, the Optuna-tuned hybrid PI included ({{ force_rms_per_period[2]
    @ experiment=hsufu1995_tuned_baselines, controller=hybrid_pi | sig=3 }} N; default gains {{ force_rms_per_period[2] @ experiment=hsufu1995,
    controller=hybrid_pi | sig=3 }} N)'
  check:
    metric: force_rms_per_period[2]
    where:
      experiment: hsufu1995
      controller: afhc
    op: <=
    value: 0.2
  pass: reproduced with a deviation
  deviation: 'the error does not reach zero: it settles at {{ force_rms_per_period[2] @ experiment=hsufu1995, controller=afhc
    | sig=2 }} N, a quasi-static offset that jumps at every joint-velocity reversal (Coulomb friction of joints 2–3) and decays
    over 1–2 s; with the adaptation off (hsufu1995_noadapt) the tool presses on the nominal surface and the error is {{ force_rms_per_period[2]
    @ experiment=hsufu1995_noadapt, controller.fuzzy=true | sig=2 }} N'
  control:
    off: fuzzy term off (PD with the stiffness adaptation)
    where: {experiment: hsufu1995_afhc, controller.fuzzy: false, controller.gravity_compensation: false,
            controller.xd_rate_includes_adaptation: true}
  short: force error ≤ 0.2 N in period 3
- claim: force error RMS in period 3, with / without the fuzzy term
  source: HF95 §5, Fig. 3 (Θ(0) = 0, PD-like in the first period)
  published: PD-like without
  check:
    ratio:
      metric: force_rms_per_period[2]
      where:
        experiment: hsufu1995_afhc
        controller.fuzzy: true
        controller.gravity_compensation: false
        controller.xd_rate_includes_adaptation: true
      over:
        experiment: hsufu1995_afhc
        controller.fuzzy: false
        controller.gravity_compensation: false
        controller.xd_rate_includes_adaptation: true
    op: <=
    value: 0.3
  label: 'our default: learned slopes bounded from the sampling rate (controller.slope_bound=sampling)'
  no_control: 'the ratio''s denominator is the law with its fuzzy term off: the control is the check itself'
  short: fuzzy term cuts period-3 force error, bounded slopes
- claim: the same with HF95's unbounded update of the tables (controller.slope_bound=none)
  source: HF95 §4.2, eqs. (32)–(34), §5 Fig. 3
  published: PD-like without
  check:
    ratio:
      metric: force_rms_per_period[2]
      where:
        experiment: hsufu1995_slope_bound
        controller.slope_bound: none
      over:
        experiment: hsufu1995_afhc
        controller.fuzzy: false
        controller.gravity_compensation: false
        controller.xd_rate_includes_adaptation: true
    op: <=
    value: 0.3
  pass: reproduced with a deviation
  deviation: 'at the price of chattering HF95 does not mention: the learned slopes take the loop figure past the zero-order-hold
    limit and the torque oscillates at the Nyquist frequency (chattering index {{ chattering_index @ experiment=hsufu1995_slope_bound,
    controller.slope_bound=none | sig=3 }} N·m/s against {{ chattering_index @ experiment=hsufu1995_slope_bound, controller.slope_bound=sampling
    | sig=3 }} bounded)'
  mechanism: the unbounded tables reach {{ force_rms_per_period[2] @ experiment=hsufu1995_slope_bound, controller.slope_bound=none
    | sig=3 }} N in period 3
  no_control: 'the ratio''s denominator is the law with its fuzzy term off: the control is the check itself'
  short: fuzzy term cuts period-3 force error, unbounded tables
- claim: 'the first period is PD-like (Θ(0) = 0): period-1 force error RMS with / without the fuzzy term within 1 ± 0.3'
  source: HF95 §5 (Fig. 3 text)
  published: like a PD controller in the first period
  label: 'our default: the exact derivative of x̂_d1 (controller.xd_rate_includes_adaptation=true); HF95''s literal rate in the next row'
  check:
    ratio:
      metric: force_rms_per_period[0]
      where:
        experiment: hsufu1995_afhc
        controller.fuzzy: true
        controller.gravity_compensation: false
        controller.xd_rate_includes_adaptation: true
      over:
        experiment: hsufu1995_afhc
        controller.fuzzy: false
        controller.gravity_compensation: false
        controller.xd_rate_includes_adaptation: true
    op: within
    value:
    - 1.0
    - 0.3
  no_control: 'a likeness to the law''s own PD part, which is the ratio''s denominator (fuzzy term off): no term left to switch off'
  mechanism: with our exact derivative of x̂_d1 (controller.xd_rate_includes_adaptation=true, default) the first contact spike
    is small and the tables already halve period 1; with HF95's reading (false) the ratio is {{ force_rms_per_period[0] @
    experiment=hsufu1995_afhc, controller.fuzzy=true, controller.gravity_compensation=false, controller.xd_rate_includes_adaptation=false
    / force_rms_per_period[0] @ experiment=hsufu1995_afhc, controller.fuzzy=false, controller.gravity_compensation=false,
    controller.xd_rate_includes_adaptation=false | sig=2 }}
  short: first period PD-like, our x̂_d1 rate
- claim: 'the first period is PD-like with HF95''s literal x̂_d1 rate (controller.xd_rate_includes_adaptation=false): period-1
    force error RMS with / without the fuzzy term within 1 ± 0.3'
  source: HF95 §4.1 (x̂_d1 from the adaptive estimates), §5 (Fig. 3 text)
  published: like a PD controller in the first period
  label: 'the paper''s reading: x̂_d1''s rate without the adaptation terms, as HF95 writes it'
  check:
    ratio:
      metric: force_rms_per_period[0]
      where:
        experiment: hsufu1995_afhc
        controller.fuzzy: true
        controller.gravity_compensation: false
        controller.xd_rate_includes_adaptation: false
      over:
        experiment: hsufu1995_afhc
        controller.fuzzy: false
        controller.gravity_compensation: false
        controller.xd_rate_includes_adaptation: false
    op: within
    value: [1.0, 0.3]
  no_control: 'a likeness to the law''s own PD part, which is the ratio''s denominator (fuzzy term off): no term left to switch off'
  mechanism: the ratio is {{ force_rms_per_period[0] @ experiment=hsufu1995_afhc, controller.fuzzy=true, controller.gravity_compensation=false,
    controller.xd_rate_includes_adaptation=false / force_rms_per_period[0] @ experiment=hsufu1995_afhc, controller.fuzzy=false,
    controller.gravity_compensation=false, controller.xd_rate_includes_adaptation=false | sig=3 }}
  short: first period PD-like, HF95's literal x̂_d1 rate
- claim: 'tracking errors converge (Theorem 1): period-3 tangential error RMS with / without the fuzzy term <= 0.5'
  source: HF95 Proposition 1, Theorem 1
  published: to a neighbourhood of zero
  label: target ours
  check:
    ratio:
      metric: tangential_rms_per_period[2]
      where:
        experiment: hsufu1995_afhc
        controller.fuzzy: true
        controller.gravity_compensation: false
        controller.xd_rate_includes_adaptation: true
      over:
        experiment: hsufu1995_afhc
        controller.fuzzy: false
        controller.gravity_compensation: false
        controller.xd_rate_includes_adaptation: true
    op: <=
    value: 0.5
  no_control: 'the ratio''s denominator is the law with its fuzzy term off: the control is the check itself'
  short: fuzzy term halves period-3 tangential error
- claim: 'k̂_e identifies k_e = 10 000 N/m in the paper''s task (k̂_e(0) = 5000, x_s = 5 mm): within 10 % at 12 s'
  source: HF95 §3, eqs. (9)–(10), §5
  published: (HF95 claims only e_p → 0, not parameter convergence)
  check:
    metric: ke_hat_final
    where:
      experiment: hsufu1995
      controller: afhc
    op: within
    value:
    - 10000
    - 1000
  mechanism: 'the regressor [x_c1, −1] of f_c1 ≈ k̂_e x_c1 − ξ̂ barely moves (x_c1 between −5.0 and −4.0 mm in the time series, once, during
    the f_d ramp), so only the combination is determined: k̂_e sits on the projection floor σ = 1000 N/m ({{ ke_hat_final
    @ experiment=hsufu1995, controller=afhc | sig=4 }} N/m at 12 s) and ξ̂ at {{ xi_hat_final @ experiment=hsufu1995, controller=afhc
    | sig=3 }} N instead of k_e x_s = −50 N, while e_p → 0'
  control:
    off: environment adaptation off (γ1 = γ2 = 0)
    where: {experiment: hsufu1995_noadapt, controller.fuzzy: true}
  short: k̂_e identifies k_e in the paper's task
- claim: k̂_e at 12 s in the identifiable case (zero offset) [N/m], k_e = 10 000
  source: HF95 §3 (adaptive k̂_e)
  published: (not studied)
  label: a re-tuned zero-offset variant (hsufu1995_identifiable), not the paper's task
  check:
    metric: ke_hat_final
    where:
      experiment: hsufu1995_identifiable
      controller.fuzzy: true
    op: '>='
    value: 9500
  pass: reproduced with a deviation
  deviation: only with the surface offset removed and γ1 = 10⁸, γ2 = 2; in the paper's task k̂_e ends at {{ ke_hat_final @
    experiment=hsufu1995, controller=afhc | sig=3 }} N/m (row above)
  no_control: 'with the adaptation off k̂_e stays at its initial 5000 N/m by definition: no run can tell more'
  short: k̂_e identifies k_e without surface offset
- claim: 'tangential tracking converges: period-3 tangential error RMS < 0.1 mm (afhc)'
  source: HF95 Proposition 1, Theorem 1 ("to a neighbourhood of zero")
  published: to a neighbourhood of zero
  label: 'target ours, fixed before the run: M99''s precision ε = 0.1 mm (HF95 prints no figure)'
  check:
    metric: tangential_rms_per_period[2]
    where: {experiment: hsufu1995, controller: afhc}
    op: <
    value: 0.0001
  control:
    off: fuzzy term off (PD with the stiffness adaptation)
    where: {experiment: hsufu1995_afhc, controller.fuzzy: false, controller.gravity_compensation: false,
            controller.xd_rate_includes_adaptation: true}
  mechanism: '{{ tangential_rms_per_period[2] @ experiment=hsufu1995, controller=afhc | scale=1000, sig=3 }} mm in period 3
    ({{ tangential_rms_per_period[0] @ experiment=hsufu1995, controller=afhc | scale=1000, sig=3 }} mm in period 1)'
  short: tangential error below 0.1 mm in period 3
- claim: 'every signal stays bounded (Theorem 1)'
  source: HF95 Theorem 1 (boundedness of all signals)
  published: all signals bounded
  short: every signal bounded
  not_studied: 'an asymptotic property that a finite run cannot show; no afhc run diverges (every one is ok), and the demanded
    torque peaks at {{ max peak_torque_demanded @ controller=afhc | sig=3 }} N·m in the start transient, as high with the fuzzy
    term off ({{ max peak_torque_demanded @ experiment=hsufu1995_afhc, controller.fuzzy=false | sig=3 }} N·m) and with the
    adaptation off ({{ max peak_torque_demanded @ experiment=hsufu1995_noadapt | sig=3 }} N·m). A first check, demanded torque
    below 89.4 N·m, compared every joint with joint 3''s limit (joint 2''s is 186.4 N·m) and was removed as a wrong target'
- claim: 'Proposition 2: at most the corners of the current cell fire (2ⁿ rules for n inputs)'
  source: HF95 §4.1, Proposition 2
  published: fired rules ≤ corners of the cell
  not_studied: 'a property of the input partition, not of a run: with triangular sets that overlap only their neighbours each
    input lies in at most two sets, so at most 2 × 2 of the 21 × 21 rules of a table fire (fsmc_lab/core/fuzzy.py); the runs log
    no count of fired rules'
  short: 'Proposition 2: fired rules ≤ cell corners'
- claim: 'the robust terms of the full law (eqs. 29–34: the d(t) switching, f_rs with sgn(s), Θ_M‖ẍ_r‖)'
  source: HF95 §4.2, eqs. (29)–(34)
  published: part of Theorem 1
  not_studied: 'not implemented: afhc has the adaptive fuzzy compensator f_s with its deadzone (eqs. 24, 33, 35) and the stiffness
    adaptation, as HF95''s own simulation ("we will neglect the compensation function f_h"); the switching to f_rs and the
    Θ_M‖ẍ_r‖ term are left out'

  short: robust terms of the full law