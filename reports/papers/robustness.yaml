# One paper of the registry read by fsmc_lab/report/registry.py; format and verdict rules: reports/papers/README.md.
title: Monte Carlo robustness of the M99 ordering over 50 perturbation draws
order: 20
experiments: [robustness]
report: robustness.md
notes: notes/robustness.md
published:
  from: marques1999
  where: {experiment: [robustness]}
rows:
- claim: force SSE ordering smc > fsmc1 > fsmc2 over 50 perturbation draws (medians, and on every draw)
  source: M99 §5, Figs. 4–6
  published: 143.8 / 116.5 / 61.32
  check:
    ordering:
      metric: force_sse
      by: controller
      order: [smc, fsmc1, fsmc2]
      where: {experiment: robustness}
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
        where: {experiment: robustness}

  short: SSE ordering on 50 perturbation draws