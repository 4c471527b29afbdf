# sweeps/hourglass_clogging — how often does the hourglass clog, by orifice? `vtap sweep scenarios/sweeps/hourglass_clogging.yaml`
#
# What it asks: the clogging probability over seeds at each orifice / grain diameter ratio D0/d, with its 95 %
# Wilson interval (plots/clogging_vs_orifice.png, summary.csv). Expected: clogs are the rule at D0/d = 3, rare at
# D0/d = 5 (Zuriguel et al. 2005: the mean avalanche size diverges near D0/d = 4.9 in 3-D). A run counts as
# clogged when its orifice jams for good (see the criteria below).
#
# Base: scenarios/hourglass/clogging.yaml (4 mm soft glass beads, E = 5 MPa, mu = 0.5, e = 0.5, a 48 mm glass with
# 60 deg cones), whose header explains the choices. Scaled: 300 grains per run (half the base's fill), 4 orifices
# x 6 seeds = 24 runs; a clog is 0.1 s without a grain crossing (3.5 times the 29 ms a grain takes to fall its own
# diameter from rest) not resumed within 0.3 s, watched for up to 1 s of flow. (Measured: with the base's 0.2 s / 0.4 s
# criteria and 0.4 s of flow, half the runs at D0/d = 2.5 still trickled at the end and counted as not clogged:
# the window was shorter than the criterion; docs/sweeps.md.) The probability depends on how much
# is allowed to pass: a longer run or a deeper fill clogs more often, so compare probabilities only at equal fills.
# --full: the base's 600 grains, up to 2 s of flow, D0/d = 2.5-8 in 8 steps, 20 seeds (160 runs: hours here,
# minutes on a cluster: --scheduler).
name: hourglass_clogging
description: Clogging probability vs D0/d (2.5-5) over 6 seeds, 300 grains of 4 mm glass, up to 1 s of flow.
base: ../hourglass/clogging.yaml
set:
  fill.count: 300
  hourglass.discharge.duration_s: 1.0
  hourglass.clog.no_flow_time_s: 0.1
  hourglass.clog.give_up_after_s: 0.3
parameters:
  - path: hourglass.orifice_sweep
    values: [[2.5], [3], [4], [5]]
seeds: {count: 6, first: 1}
full:
  set:
    fill.count: 600
    hourglass.discharge.duration_s: 2.0
    hourglass.clog.no_flow_time_s: 0.1
    hourglass.clog.give_up_after_s: 0.3
  parameters:
    - path: hourglass.orifice_sweep
      values: [[2.5], [3], [3.5], [4], [4.5], [5], [6], [8]]
  seeds: {count: 20, first: 1}
