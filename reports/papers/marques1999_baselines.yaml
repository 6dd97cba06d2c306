# A report defined by data alone (no engine code names it): the practitioners' baselines hybrid_pi and
# impedance on the M99 task beside SMC, FSMC1 and FSMC2. Format: reports/papers/README.md.
title: Practitioners' baselines on the M99 task — hybrid PI and impedance control beside SMC, FSMC1, FSMC2
order: 15
ours: true                 # a statement about our baselines, not a claim of M99: counted apart
experiments: [marques1999, marques1999_baselines]
report: marques1999_baselines.md
published:
  from: marques1999
  where: {experiment: [marques1999, marques1999_baselines]}
  pool: [experiment]
presentation:
  summary_metrics: [force_sse, force_error_rms, force_error_max, tangential_error_rms, time_out_of_contact,
                    chattering_index, peak_torque]
  ratio_plots: false
  selected_plots:
  - name: force_error_baselines
    caption: force error f_n − f_d of the baselines and of SMC on the same draw (uncertainty.seed = 0)
    columns: [f_err]
    labels: ['f_n − f_d [N]']
    where: {uncertainty.seed: [0], controller: [smc, hybrid_pi, impedance]}
    label: [controller]
rows:
- claim: the baselines leave a force SSE at least 100 × SMC's on this task (not a claim of M99)
  source: ours (reference rows; M99 compares SMC and its fuzzy variants only)
  published: (not in the paper)
  check:
    ratio:
      metric: force_sse
      where: {controller: hybrid_pi, experiment: marques1999_baselines}
      over: {controller: smc, experiment: marques1999}
    op: '>='
    value: 100
  by_construction: >-
    one default gain set on every task and no friction model; a statement about our baselines' tuning, not
    about M99's controllers

  short: baselines' SSE at least 100 × SMC's