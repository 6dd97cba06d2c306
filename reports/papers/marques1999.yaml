# One paper of the registry read by fsmc_lab/report/registry.py; format and verdict rules: reports/papers/README.md.
title: Marques & Sá da Costa 1999 — SMC vs FSMC1 vs FSMC2, PUMA 560 3-link, plane
order: 10
experiments:
- marques1999
- marques1999_dgain
- marques1999_friction
- marques1999_baselines
- marques1999_sampling
- marques1999_tables
- marques1999_dgain_literal
- marques1999_boundary_layer
- marques1999_narrow_friction
report: marques1999.md
notes: notes/marques1999.md
published:
  title: Marques & Sá da Costa 1999 (IFAC), PUMA 560 3-link, plane, 30 % mass/inertia error
  by: controller
  metric: force_sse
  unit: N²
  reference: smc
  values:
    smc: 143.8
    fsmc1: 116.5
    fsmc2: 61.32
  where:
    experiment:
    - marques1999
rows:
- claim: force SSE ordering smc > fsmc1 > fsmc2 (medians, and on every perturbation draw)
  source: M99 §5, Figs. 4–6
  published: 143.8 / 116.5 / 61.32
  label: 'our default sampling: RK4 0.5 ms, controller at 2 kHz with zero-order hold (M99: 1 ms, rows below); the ordering
    is that of the laws'' effective boundary layers: smc with FSMC1''s gives {{ force_sse @ experiment=marques1999_boundary_layer,
    controller.phi=[0.0045, 0.0045, 0.0045] | sig=4 }} N², with FSMC2''s loop figure {{ force_sse @ experiment=marques1999_boundary_layer,
    controller.phi=[0.00334, 0.00334, 0.00334] | sig=3 }} N² (rows below)'
  check:
    ordering:
      metric: force_sse
      by: controller
      order:
      - smc
      - fsmc1
      - fsmc2
      where:
        experiment: marques1999
      per_draw: uncertainty.seed
    op: '>='
    value: 1.0
  control:
    off: fuzzy terms off (FSMC1 and FSMC2 become SMC)
    check:
      ordering:
        metric: force_sse
        by: controller
        order: [smc, smc, smc]
        where: {experiment: marques1999}
  alternative:
    off: 'fuzzy laws replaced by SMC with their boundary layers (φ = 5 / 4.5 / 3.34 mm/s)'
    check:
      ordering:
        metric: force_sse
        by: controller.phi
        order: ['[0.005, 0.005, 0.005]', '[0.0045, 0.0045, 0.0045]', '[0.00334, 0.00334, 0.00334]']
        where: {experiment: marques1999_boundary_layer}
        per_draw: uncertainty.seed
  short: SSE ordering SMC > FSMC1 > FSMC2, our sampling
- claim: force SSE ordering at M99's literal 1 ms, law evaluated at every RK4 stage
  source: M99 §5 ("time step of 1 ms", RK4 in Simulink)
  published: 143.8 / 116.5 / 61.32
  label: SSEs {{ force_sse @ experiment=marques1999_sampling, sim.control_mode=per_stage, controller=smc | sig=4 }} / {{ force_sse
    @ experiment=marques1999_sampling, sim.control_mode=per_stage, controller=fsmc1 | sig=4 }} / {{ force_sse @ experiment=marques1999_sampling,
    sim.control_mode=per_stage, controller=fsmc2 | sig=4 }} N² (draw 0)
  check:
    ordering:
      metric: force_sse
      by: controller
      order:
      - smc
      - fsmc1
      - fsmc2
      where:
        experiment: marques1999_sampling
        sim.control_mode: per_stage
    op: '>='
    value: 1.0
  control:
    off: fuzzy terms off (FSMC1 and FSMC2 become SMC)
    check:
      ordering:
        metric: force_sse
        by: controller
        order: [smc, smc, smc]
        where: {experiment: marques1999_sampling, sim.control_mode: per_stage}
  short: SSE ordering at 1 ms, law per RK4 stage
- claim: force SSE ordering at 1 ms read as a sampled controller (1 kHz, zero-order hold)
  source: M99 §5 ("time step of 1 ms")
  published: 143.8 / 116.5 / 61.32
  label: SSEs {{ force_sse @ experiment=marques1999_sampling, sim.control_mode=zoh, controller=smc | sig=4 }} / {{ force_sse
    @ experiment=marques1999_sampling, sim.control_mode=zoh, controller=fsmc1 | sig=4 }} / {{ force_sse @ experiment=marques1999_sampling,
    sim.control_mode=zoh, controller=fsmc2 | sig=4 }} N² (draw 0)
  check:
    ordering:
      metric: force_sse
      by: controller
      order:
      - smc
      - fsmc1
      - fsmc2
      where:
        experiment: marques1999_sampling
        sim.control_mode: zoh
    op: '>='
    value: 1.0
  mechanism: 'at 1 kHz the boundary-layer loops of SMC, FSMC1 and FSMC2 have K_d T ≈ G(λ + slope·k/φ)T = 2.2, 2.5 and 3.3,
    past the zero-order-hold limit 2: they oscillate at the Nyquist frequency (chattering index {{ chattering_index @ experiment=marques1999_sampling,
    sim.control_mode=zoh, controller=smc | sig=2 }} N·m/s against {{ chattering_index @ experiment=marques1999_sampling, sim.control_mode=per_stage,
    controller=smc | sig=3 }} per stage), so this reading cannot be the paper''s'
  control:
    off: fuzzy terms off (FSMC1 and FSMC2 become SMC)
    check:
      ordering:
        metric: force_sse
        by: controller
        order: [smc, smc, smc]
        where: {experiment: marques1999_sampling, sim.control_mode: zoh}
  short: SSE ordering at 1 ms, sampled 1 kHz controller
- claim: FSMC1/SMC force SSE ratio
  short: FSMC1/SMC SSE ratio 0.81
  source: M99 §5 (SSE 143.8 → 116.5, Figs. 4–5)
  published: '0.81'
  check:
    ratio:
      metric: force_sse
      where:
        controller: fsmc1
        experiment: marques1999
      over:
        controller: smc
        experiment: marques1999
    op: within
    value:
    - 0.81
    - 0.03
  by_construction: 'FSMC1 is boundary-layer SMC with a 0.9 times narrower layer: F1 has slope 1/0.9 at the origin, and smc
    with phi = 0.0045 m/s (marques1999_boundary_layer) gives {{ force_sse @ experiment=marques1999_boundary_layer, controller.phi=[0.0045,
    0.0045, 0.0045] | sig=4 }} N² against FSMC1''s {{ force_sse @ experiment=marques1999, controller=fsmc1 | sig=4 }} N²
    (medians of the same five draws), so the ratio is 0.9² whatever the plant; the fuzzy rules add nothing measurable'
- claim: FSMC2 beats boundary-layer SMC at the same sampling figure (smc with phi = 0.00334 m/s, K_d T = 1.67 as FSMC2's;
    force SSE ratio < 1)
  source: M99 §5–6 (the fuzzy surface as the reason for the lower SSE)
  published: 'FSMC2 more accurate than SMC'
  label: 'test ours, written after the ablation had run (phi set from FSMC2''s K_d T before the run, not from the SSE):
    M99 compares with one boundary layer only; a narrower one also lowers the SSE. smc at K_d T = 1.67
    moves its torque {{ chattering_index @ experiment=marques1999_boundary_layer, controller.phi=[0.00334, 0.00334, 0.00334]
    | sig=3 }} N·m/s against FSMC2''s {{ chattering_index @ experiment=marques1999, controller=fsmc2 | sig=3 }}'
  check:
    ratio:
      metric: force_sse
      where:
        controller: fsmc2
        experiment: marques1999
      over:
        experiment: marques1999_boundary_layer
        controller.phi: '[0.00334, 0.00334, 0.00334]'
    op: <
    value: 1.0
  mechanism: 'measured, cause not isolated: at the same loop gain smc''s saturation is both more accurate and smoother than
    FSMC2''s two-input surface, so what FSMC2 gains over the default smc (ratio {{ force_sse @ experiment=marques1999, controller=fsmc2
    / force_sse @ experiment=marques1999, controller=smc | sig=3 }}) is its narrower effective boundary layer; candidates
    are the surface''s slope away from s_p = 0 and the rows that cross s_p = 0 through PS|NS (docs/sampling.md)'
  control:
    off: fuzzy term off (FSMC2 as SMC at FSMC2's loop figure)
    where: {experiment: marques1999_boundary_layer, controller: smc, controller.phi: '[0.00334, 0.00334, 0.00334]'}
  short: FSMC2 beats SMC at the same loop figure
- claim: FSMC2/SMC force SSE ratio on our default G_d = 1 (the literal normalization of d to [0, √2])
  source: M99 §5 (SSE 143.8 → 61.32, Figs. 4 and 6), §4.2
  published: '0.43'
  check:
    ratio:
      metric: force_sse
      where:
        controller: fsmc2
        experiment: marques1999
      over:
        controller: smc
        experiment: marques1999
    op: within
    value:
    - 0.43
    - 0.06
  mechanism: M99 leaves the normalization gain G_d of the distance input d to "a correlation process"; the ratio moves from
    {{ force_sse @ experiment=marques1999_dgain, controller.d_gain=0.5 / force_sse @ controller=smc, experiment=marques1999
    | sig=3 }} at G_d = 0.5 to {{ force_sse @ experiment=marques1999_dgain, controller.d_gain=3.0 / force_sse @ controller=smc,
    experiment=marques1999 | sig=2 }} at G_d = 3, and the literal reading does not give 0.43; at the literal 1 ms per-stage
    sampling it is {{ force_sse @ experiment=marques1999_sampling, sim.control_mode=per_stage, controller=fsmc2 / force_sse
    @ experiment=marques1999_sampling, sim.control_mode=per_stage, controller=smc | sig=2 }}
  control:
    off: fuzzy term off (FSMC2 as SMC)
    where: {controller: smc}
  short: FSMC2/SMC SSE ratio 0.43, G_d = 1
- claim: FSMC2/SMC force SSE ratio with the literal Table 2 (controller fsmc2_literal)
  source: M99 §5 (SSE 143.8 → 61.32, Figs. 4 and 6), Table 2
  published: '0.43'
  label: 'chosen after a sweep: G_d = 2 (the paper leaves G_d to "a correlation process"; ours defaults to 1)'
  check:
    ratio:
      metric: force_sse
      where:
        experiment: marques1999_dgain_literal
        controller.d_gain: 2.0
      over:
        controller: smc
        experiment: marques1999
    op: within
    value:
    - 0.43
    - 0.06
  pass: reproduced with a deviation
  deviation: 'only at the G_d picked from the sweep 0.5–3 (there any target between {{ force_sse @ experiment=marques1999_dgain_literal,
    controller.d_gain=3.0 / force_sse @ controller=smc, experiment=marques1999 | sig=2 }} and {{ force_sse @ experiment=marques1999_dgain_literal,
    controller.d_gain=0.5 / force_sse @ controller=smc, experiment=marques1999 | sig=3 }} would have been hit) and with the
    literal table, which chatters there ({{ chattering_index @ experiment=marques1999_dgain_literal, controller.d_gain=2.0
    / chattering_index @ controller=smc, experiment=marques1999 | sig=2 }} × SMC''s chattering index); with the default table
    the ratio is {{ force_sse @ experiment=marques1999_dgain, controller.d_gain=2.0 / force_sse @ controller=smc, experiment=marques1999
    | sig=2 }} at G_d = 2 and no G_d up to 3 reaches 0.43 ({{ force_sse @ experiment=marques1999_dgain, controller.d_gain=3.0
    / force_sse @ controller=smc, experiment=marques1999 | sig=2 }} at G_d = 3): no reconstruction gives M99''s 0.43 and its
    free chattering together'
  mechanism: with the literal table at G_d = 2 the ratio is {{ force_sse @ experiment=marques1999_dgain_literal, controller.d_gain=2.0
    / force_sse @ controller=smc, experiment=marques1999 | sig=2 }}
  control:
    off: fuzzy term off (FSMC2 as SMC)
    where: {experiment: marques1999, controller: smc, controller.d_gain: null}
  alternative:
    off: 'SMC with FSMC2''s loop figure (φ = 3.34 mm/s)'
    where: {experiment: marques1999_boundary_layer, controller: smc, controller.d_gain: null,
            controller.phi: '[0.00334, 0.00334, 0.00334]'}
  short: FSMC2/SMC SSE ratio 0.43, literal Table 2, G_d = 2
- claim: absolute force SSE of SMC within 10 % of 143.8 N²
  short: SMC SSE level 143.8 N²
  source: M99 §5, Fig. 4
  published: '143.8'
  check:
    metric: force_sse
    where:
      controller: smc
      experiment: marques1999
    op: within
    value:
    - 143.8
    - 14.38
  no_control: an absolute level of the published set-up, no term to switch off
  mechanism: 'the level ({{ force_sse @ controller=smc, experiment=marques1999 | sig=4 }} N², median of {{ count force_sse @ controller=smc, experiment=marques1999 }} draws) is set by
    the plant''s joint Coulomb friction through the width ω_ε of its smooth sign: at ω_ε = 0.001 rad/s it is {{ force_sse
    @ experiment=marques1999_narrow_friction, controller=smc | sig=4 }} N² (median of the same {{ count force_sse @ experiment=marques1999_narrow_friction, controller=smc }} draws; rows below); the path (M99 Fig. 3 is
    unreadable) and the perturbation pattern are reconstructions too; the ratios above do not depend on it'
- claim: absolute force SSE of FSMC1 within 10 % of 116.5 N²
  short: FSMC1 SSE level 116.5 N²
  source: M99 §5, Fig. 5
  published: '116.5'
  check:
    metric: force_sse
    where:
      controller: fsmc1
      experiment: marques1999
    op: within
    value:
    - 116.5
    - 11.65
  no_control: an absolute level of the published set-up, no term to switch off
  mechanism: '{{ force_sse @ controller=fsmc1, experiment=marques1999 | sig=4 }} N² on our default friction width,  {{ force_sse
    @ experiment=marques1999_narrow_friction, controller=fsmc1 | sig=4 }} N² at ω_ε = 0.001 rad/s
    (see the SMC row)'
- claim: absolute force SSE of FSMC2 within 10 % of 61.32 N²
  short: FSMC2 SSE level 61.32 N²
  source: M99 §5, Fig. 6
  published: '61.32'
  check:
    metric: force_sse
    where:
      controller: fsmc2
      experiment: marques1999
    op: within
    value:
    - 61.32
    - 6.132
  pass: reproduced with a deviation
  no_control: an absolute level of the published set-up, no term to switch off
  mechanism: at ω_ε = 0.001 rad/s FSMC2 gives {{ force_sse @ experiment=marques1999_narrow_friction, controller=fsmc2 | sig=4 }} N² (row below)
  deviation: '{{ force_sse @ controller=fsmc2, experiment=marques1999 | sig=4 }} N² with G_d = 1 falls within 10 %, but the
    level is set by the joint-friction width that leaves SMC and FSMC1 far below the paper (see the SMC row; at ω_ε =
    0.001 rad/s FSMC2 gives {{ force_sse @ experiment=marques1999_narrow_friction, controller=fsmc2
    | sig=4 }} N²): a meeting of two reconstructions, not evidence about the level'
- claim: 'FSMC2 is chattering free: its torque moves no more than boundary-layer SMC''s (chattering index <= 1.1 × SMC''s)'
  source: M99 §5 ("allowing a free chattering"), §6, Figs. 4 and 6 (torque panels)
  published: chattering free
  label: default Table 2 (rows M and P cross s_p = 0 through PS|NS; docs/sampling.md)
  check:
    ratio:
      metric: chattering_index
      where:
        controller: fsmc2
        experiment: marques1999
      over:
        controller: smc
        experiment: marques1999
    op: <=
    value: 1.1
  fail: not reproduced
  mechanism: '{{ chattering_index @ controller=fsmc2, experiment=marques1999 / chattering_index @ controller=smc, experiment=marques1999
    | sig=2 }} × SMC''s ({{ chattering_index @ controller=fsmc2, experiment=marques1999 | sig=3 }} against {{ chattering_index
    @ controller=smc, experiment=marques1999 | sig=3 }} N·m/s): the default table, softened to respect the sampling limit,
    still crosses s_p = 0 with slope 1.5 against SMC''s 1, so FSMC2 works its torque harder; at the literal 1 ms per stage
    it is {{ chattering_index @ experiment=marques1999_sampling, sim.control_mode=per_stage, controller=fsmc2 / chattering_index
    @ experiment=marques1999_sampling, sim.control_mode=per_stage, controller=smc | sig=2 }} ×'
  control:
    off: fuzzy term off (FSMC2 as SMC)
    where: {controller: smc}
  short: FSMC2 chattering free (default table)
- claim: FSMC2 with the literal Table 2 is chattering free (chattering index <= 1.1 × SMC's)
  source: M99 §5 ("allowing a free chattering"), Table 2, Figs. 4 and 6
  published: chattering free
  label: literal reconstruction of Table 2 (controller fsmc2_literal, marques1999_tables)
  check:
    ratio:
      metric: chattering_index
      where:
        controller: fsmc2_literal
        experiment: marques1999_tables
      over:
        controller: smc
        experiment: marques1999_tables
    op: <=
    value: 1.1
  mechanism: 'rows M and P of the table step from PB to NB (PM to NM) straight across s_p = 0: slope 3.5 (2.5) of the normalized
    output, K_d T = 3.87 (2.76) at 2 kHz with M99''s gains, past the zero-order-hold limit 2, so the torque oscillates at
    the controller''s Nyquist frequency ({{ chattering_index @ controller=fsmc2_literal, experiment=marques1999_tables | sig=3
    }} against {{ chattering_index @ controller=smc, experiment=marques1999_tables | sig=3 }} N·m/s; docs/sampling.md)'
  control:
    off: fuzzy term off (FSMC2 as SMC)
    where: {controller: smc}
  short: FSMC2 chattering free (literal Table 2)
- claim: FSMC1 is chattering free (chattering index <= 1.1 × SMC's)
  source: M99 §6 ("an improvement in performance and chattering free")
  published: chattering free
  check:
    ratio:
      metric: chattering_index
      where:
        controller: fsmc1
        experiment: marques1999
      over:
        controller: smc
        experiment: marques1999
    op: <=
    value: 1.1
  by_construction: FSMC1 differs from SMC only by the slope of its switching curve (1/0.9 at the origin, both within the
    zero-order-hold limit), so SMC itself — the fuzzy term switched off — passes this check with ratio 1; the row cannot
    tell a chattering-free fuzzy law from SMC (the FSMC2 rows above, which can fail, do fail)
  short: FSMC1 chattering free
- claim: 'position tracking is good: tangential error RMS < 1 mm (smc, fsmc1, fsmc2, worst run)'
  source: M99 abstract, Figs. 4–6 (position error panels)
  published: good force/position tracking
  label: 'target ours: the panels'' scale is unreadable in the seed'
  check:
    metric: tangential_error_rms
    where:
      experiment: marques1999
    stat: max
    op: <
    value: 0.001
  by_construction: SMC, the method with the fuzzy term switched off, passes it as well as FSMC1 and FSMC2 (the worst run is
    the maximum over all three); it shows the tangential loops work, not anything about the fuzzy laws
  short: position tracking good, RMS < 1 mm
- claim: contact is kept throughout (M99's standing assumption), worst run [s out of contact]
  source: M99 §5 ("the end-effector always maintains contact")
  published: contact kept
  check:
    metric: time_out_of_contact
    where:
      experiment: marques1999
    stat: max
    op: <=
    value: 0.0
  by_construction: the task starts in contact and every controller here that holds the force keeps it (SMC with the fuzzy
    term off too); a guarantee of the set-up, not evidence about the fuzzy laws
  short: contact kept throughout
- claim: absolute force SSE of SMC within 10 % of 143.8 N² at joint-friction width ω_ε = 0.001 rad/s
  source: M99 §5, Fig. 4 (the plant "including ... joint friction")
  published: '143.8'
  label: 'the nearer reading of plain Coulomb friction: ω_ε = 0.001 rad/s, the narrowest width of the decade sweep 0.001–0.1
    (marques1999_friction), registered after that sweep had been read (marques1999_narrow_friction, five draws)'
  check:
    metric: force_sse
    where: {controller: smc, experiment: marques1999_narrow_friction}
    op: within
    value: [143.8, 14.38]
  pass: reproduced with a deviation
  deviation: 'only at the narrow width; at our default ω_ε = 0.01 rad/s SMC gives {{ force_sse @ controller=smc, experiment=marques1999
    | sig=4 }} N² (row above)'
  no_control: an absolute level of the published set-up, no term to switch off
  mechanism: '{{ force_sse @ controller=smc, experiment=marques1999_narrow_friction | sig=4 }} N²'
  short: SMC SSE level 143.8 N², ω_ε = 0.001
- claim: absolute force SSE of FSMC1 within 10 % of 116.5 N² at ω_ε = 0.001 rad/s
  source: M99 §5, Fig. 5
  published: '116.5'
  label: 'ω_ε read from the friction sweep (SMC row above)'
  check:
    metric: force_sse
    where: {controller: fsmc1, experiment: marques1999_narrow_friction}
    op: within
    value: [116.5, 11.65]
  pass: reproduced with a deviation
  deviation: 'only at the narrow width; {{ force_sse @ controller=fsmc1, experiment=marques1999 | sig=4 }} N² at our default
    width'
  no_control: an absolute level of the published set-up, no term to switch off
  mechanism: '{{ force_sse @ controller=fsmc1, experiment=marques1999_narrow_friction | sig=4 }} N²'
  short: FSMC1 SSE level 116.5 N², ω_ε = 0.001
- claim: absolute force SSE of FSMC2 within 10 % of 61.32 N² at ω_ε = 0.001 rad/s
  source: M99 §5, Fig. 6
  published: '61.32'
  label: 'ω_ε read from the friction sweep (SMC row above)'
  check:
    metric: force_sse
    where: {controller: fsmc2, experiment: marques1999_narrow_friction}
    op: within
    value: [61.32, 6.132]
  no_control: an absolute level of the published set-up, no term to switch off
  mechanism: 'the width that brings SMC and FSMC1 to the paper''s levels leaves FSMC2 at {{ force_sse @ controller=fsmc2, experiment=marques1999_narrow_friction
    | sig=4 }} N²: its ratio to SMC stays near 0.6 (next rows), so no friction width gives all three published levels'
  short: FSMC2 SSE level 61.32 N², ω_ε = 0.001
- claim: FSMC1/SMC force SSE ratio at ω_ε = 0.001 rad/s
  source: M99 §5 (SSE 143.8 → 116.5)
  published: '0.81'
  check:
    ratio:
      metric: force_sse
      where: {controller: fsmc1, experiment: marques1999_narrow_friction}
      over: {controller: smc, experiment: marques1999_narrow_friction}
    op: within
    value: [0.81, 0.03]
  by_construction: FSMC1 is boundary-layer SMC with a 0.9 times narrower layer at any friction width (the FSMC1/SMC row above),
    so the ratio is 0.9² whatever the plant
  short: FSMC1/SMC SSE ratio 0.81, ω_ε = 0.001
- claim: FSMC2/SMC force SSE ratio at ω_ε = 0.001 rad/s (G_d = 1)
  source: M99 §5 (SSE 143.8 → 61.32)
  published: '0.43'
  check:
    ratio:
      metric: force_sse
      where: {controller: fsmc2, experiment: marques1999_narrow_friction}
      over: {controller: smc, experiment: marques1999_narrow_friction}
    op: within
    value: [0.43, 0.06]
  control:
    off: fuzzy term off (FSMC2 as SMC)
    where: {controller: smc}
  mechanism: 'the narrow friction width raises every level but not the gap: {{ force_sse @ controller=fsmc2, experiment=marques1999_narrow_friction
    / force_sse @ controller=smc, experiment=marques1999_narrow_friction | sig=3 }} against {{ force_sse @ experiment=marques1999,
    controller=fsmc2 / force_sse @ experiment=marques1999, controller=smc | sig=3 }} at the default width; the ratio is set by
    G_d (rows above), not by the friction'
  short: FSMC2/SMC SSE ratio 0.43, ω_ε = 0.001
- claim: 'position tracking within M99''s design precision ε = 0.1 mm: tangential error max < 0.1 mm (FSMC2, worst run)'
  source: M99 §5 (φ_i = λ_i ε_i with ε_i = 0.1 mm)
  published: ε = 0.1 mm
  check:
    metric: tangential_error_max
    where: {controller: fsmc2, experiment: marques1999}
    stat: max
    op: <
    value: 0.0001
  control:
    off: fuzzy term off (SMC)
    where: {controller: smc}
  mechanism: '{{ max tangential_error_max @ controller=fsmc2, experiment=marques1999 | scale=1000, sig=3 }} mm'
  short: position error within ε = 0.1 mm
- claim: the distance input d of FSMC2 "improves the speed" of the approach to the sliding line
  source: M99 abstract, §4.2 (Fig. 2)
  published: faster approach
  not_studied: 'no reaching phase in M99''s task: the tool starts in contact on the desired trajectory (M99 §5, "the manipulator
    is already in contact"), so s(0) = 0 and there is no approach to time; a start off the sliding line is a set-up M99 does
    not describe'
  short: the d input speeds up the approach
- claim: the printed G and K follow the design rule of eqs. (22)–(25) from the 30 % model error
  source: M99 §3, eqs. (22)–(25), §5 (G = diag(0.485, 0.439, 0.389), K = diag(22.67, 25.21, 28.32))
  published: G 0.39–0.49
  not_studied: 'a computation on the model, not a run: on our PUMA model the rule gives G ≈ 0.87–1.18 (b near 1, the rotor
    inertia dominates) against the printed 0.39–0.49, and with G ≈ 1 the printed K and φ are unstable at 1–2 kHz
    (docs/controllers.md#smc, `controller.gains=design`); every row runs the printed gains'
  short: printed G, K follow the design rule
presentation:
  summary_metrics: [force_sse, force_error_rms, force_error_max, tangential_error_rms, chattering_index, torque_hf_rms,
                    torque_period2_share, zoh_visited_above_limit_share, peak_torque, time_out_of_contact]
  selected_plots:
  - name: torques
    caption: joint torques of SMC, FSMC1 and FSMC2 (cf. M99 Figs. 4–6, torque panels), draw 0
    columns:
    - tau_0
    - tau_1
    - tau_2
    labels:
    - τ_1 [N·m]
    - τ_2 [N·m]
    - τ_3 [N·m]
    where:
      experiment:
      - marques1999
      uncertainty.seed:
      - 0
    label:
    - controller
  - name: torques_zoom
    caption: joint torques over 50 ms of the circle, SMC, FSMC2 (default table) and FSMC2 with the literal Table 2, draw 0
      — the chattering claim in a picture
    columns:
    - tau_0
    - tau_1
    - tau_2
    labels:
    - τ_1 [N·m]
    - τ_2 [N·m]
    - τ_3 [N·m]
    t_range:
    - 1.5
    - 1.55
    where:
      experiment:
      - marques1999_tables
      uncertainty.seed:
      - 0
    label:
    - controller
  - name: position_error
    caption: position error per task axis (cf. M99 Figs. 4–6, position error panels), draw 0
    columns:
    - e_0
    - e_1
    - e_2
    labels:
    - e_1 (normal) [m]
    - e_2 [m]
    - e_3 [m]
    where:
      experiment:
      - marques1999
      uncertainty.seed:
      - 0
    label:
    - controller
  - name: sliding_variable
    caption: sliding variable s = ė + λe per axis (M99 eq. 19; the velocity-error panels of Figs. 4–6 plus λe), draw 0
    columns:
    - ctrl_s_0
    - ctrl_s_1
    - ctrl_s_2
    labels:
    - s_1 [m/s]
    - s_2 [m/s]
    - s_3 [m/s]
    where:
      experiment:
      - marques1999
      uncertainty.seed:
      - 0
    label:
    - controller
