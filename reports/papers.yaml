# What `fsmc-lab reproduce-papers` regenerates: per paper, the experiments it sweeps (files in experiments/),
# the report it writes (in reports/), the hand-written notes appended to it, and the published claims the
# index (reports/README.md) checks against our numbers. A check takes the median of `metric` (an index
# like [2] picks one period of a list metric) over the ok runs matching `where`, and compares it with `op value`.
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
      op: "<="
      value: 0.85
robustness:
  title: "Monte Carlo robustness of the M99 ordering over 50 perturbation draws"
  experiments: [robustness]
  report: robustness.md
  notes: notes/robustness.md
  published_experiment: marques1999
