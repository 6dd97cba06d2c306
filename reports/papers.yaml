# What `fsmc-lab reproduce-papers` regenerates: per paper, the experiments it sweeps (files in experiments/),
# the report it writes (in reports/), the hand-written notes appended to it, and the published claims the
# index (reports/README.md) checks against our numbers. A check takes the median of `metric` (an index
# like [2] picks one period of a list metric) over the ok runs matching `where`, and compares it with `op value`
# (`within` takes [centre, tolerance]).
marques1999:
  title: "Marques & Sá da Costa 1999 — SMC vs FSMC1 vs FSMC2, PUMA 560 3-link, plane"
  experiments: [marques1999, marques1999_dgain, marques1999_friction]
  report: marques1999.md
  notes: notes/marques1999.md
  published_experiment: marques1999
  checks:
    - claim: "FSMC1/SMC force SSE ratio"
      published: "0.81"
      ratio: {metric: force_sse, where: {controller: fsmc1, experiment: marques1999}, over: {controller: smc, experiment: marques1999}}
      op: within
      value: [0.81, 0.03]
    - claim: "FSMC2/SMC force SSE ratio at G_d = 2 (the paper leaves G_d open; ours defaults to 1)"
      published: "0.43"
      ratio: {metric: force_sse, where: {controller: fsmc2, controller.d_gain: 2.0}, over: {controller: smc, experiment: marques1999}}
      op: within
      value: [0.43, 0.06]
robustness:
  title: "Monte Carlo robustness of the M99 ordering over 50 perturbation draws"
  experiments: [robustness]
  report: robustness.md
  notes: notes/robustness.md
  published_experiment: marques1999
