# One-input fuzzy sliding mode (M99 §3, §4.2, Table 1): sat(s/phi) replaced by F1(s/phi).
defaults:
  - smc
  - _self_
name: fsmc1
cores: [-1.0, -0.6, -0.3, 0.0, 0.3, 0.6, 1.0]            # NH NM NL ZE PL PM PH, on s/phi
outputs: [-1.0, -0.666667, -0.333333, 0.0, 0.333333, 0.666667, 1.0]   # singletons
