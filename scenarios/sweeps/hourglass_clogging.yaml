# sweeps/hourglass_clogging — how often does the hourglass clog, by orifice? `vtap sweep scenarios/sweeps/hourglass_clogging.yaml`
#
# What it asks: the clogging probability over seeds at each orifice / grain diameter ratio D0/d, with its 95 %
# Wilson interval (plots/clogging_vs_orifice.png, summary.csv). Expected: clogs are the rule at D0/d = 3, rare at
# D0/d = 6 (Zuriguel et al. 2005: the mean avalanche size diverges near D0/d = 4.9 in 3-D). A run counts as
# clogged when its orifice jams for good (no grain for 0.2 s while grains remain above, not resumed within 0.4 s).
#
# Base: scenarios/hourglass/clogging.yaml (4 mm soft glass beads, E = 5 MPa, mu = 0.5, e = 0.5, a 48 mm glass with
# 60 deg cones), whose header explains the choices. Scaled: 300 grains per run (half the base's fill) and at most
# 0.4 s of flow, 3 orifices x 4 seeds = 12 runs, about 15 minutes on 2 cores. The probability depends on how much
# is allowed to pass: a longer run or a deeper fill clogs more often, so compare probabilities only at equal fills.
# --full: the base's 600 grains and 0.5 s, D0/d = 2.5-8 in 8 steps, 20 seeds (160 runs: a day here, minutes on a
# cluster: --scheduler).
name: hourglass_clogging
description: Clogging probability vs D0/d (3, 4, 6) over 4 seeds, 300 grains of 4 mm glass, at most 0.4 s of flow.
base: ../hourglass/clogging.yaml
set:
  fill.count: 300
  hourglass.discharge.duration_s: 0.4
parameters:
  - path: hourglass.orifice_sweep
    values: [[3], [4], [6]]
seeds: {count: 4, first: 1}
full:
  set:
    fill.count: 600
    hourglass.discharge.duration_s: 0.5
  parameters:
    - path: hourglass.orifice_sweep
      values: [[2.5], [3], [3.5], [4], [4.5], [5], [6], [8]]
  seeds: {count: 20, first: 1}
