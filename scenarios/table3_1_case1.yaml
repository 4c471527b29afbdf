# table3_1_case1 — the paper's Table 3-1 case 1 at full size: 2 +/- 0.4 mm spheres (uniform 1.6-2.4 mm) in a 100 mm cylinder, about 90k grains, tapped.
#
# Source: Ferrez, Pournin, Liebling, Mathieu, Folly, Bircher, 'Simulation of grain behaviour for explosive
# formulations' (EPFL / Swiss Defence Procurement Agency), Table 3-1: case 1, final density 64.02 % (vibration:
# yes). '2 +/- 0.4 mm' is read as a uniform spread over 1.6-2.4 mm; the paper's material parameters are not given.
# The paper does not give the number of taps; its snapshots of cases 2-4 at t = 1.30 s and 1.95 s of simulated time
# suggest a few seconds of tapping on the 3 mm / 4 Hz machine, so the full case reads after 4, 8 and 12 taps (3 s).
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5) with Young's modulus softened to 5e6 Pa
# for a usable time step (as scenarios/tiny.yaml). The engine stops a run whose overlap exceeds
# time_step.max_overlap_ratio of the smaller radius: 35 % here (10 % in the scaled variants). At full size the
# insertion column is ~0.2 m tall and its upper grains land on the bed at up to ~2 m/s; two 4 mm grains at 5e6 Pa
# overlap 9 % of the radius at 1 m/s and 16 % at 2 m/s (Hertz), and a 10 % guard stopped the pours of cases 3 and 4
# 0.14 s in (measured 2026-12-23). vtap validate records the largest overlap of the settled bed (1.0-2.4 % in the
# scaled runs, docs/validation.md).
#
# The pour, in 3 batches (fill.stages, as case 2): from one column (~0.2 m tall) a 2.4 mm grain landing at 2 m/s on a
# 1.6 mm one held by the bed would overlap it by ~33 % of its radius at 5e6 Pa (Hertz), next to the 35 % guard (case
# 2, with 6 mm on 2 mm grains from a 0.73 m column, stopped at 35.3 %). Batches of 30000 grains, each in a column of
# its own (~0.07 m) placed 5 mm above the bed once the one before has landed (at most 0.25 s after it), land at
# ~1.2 m/s: ~22 % by the same estimate. The paper does not describe its pour.
# What to expect: many hours here. From case 2's measured rate (34k grains of 2-6 mm: ~7 min per 0.25 s of sim time
# on two threads) scaled by the grains (2.65x) and the time step (the smallest radius 0.8 mm against 1 mm): ~23 min
# per 0.25 s, ~1.2 h for the pour and ~7 h for the 4.5 s of taps and rests. A run is kept every ten minutes, so
# `vtap validate --run scenarios/table3_1_case1.yaml --threads 2` makes it over several sittings. vtap validate --full
# runs it; --quick uses table3_1_case1_scaled. The paper reports 64.02 %; our figure is the bulk packing fraction
# after the last tap (away from the wall, floor and surface), compared in docs/validation.md.
name: table3_1_case1
description: >-
  Table 3-1 case 1 (full size): 2 +/- 0.4 mm spheres (uniform 1.6-2.4 mm) in a 100 mm cylinder, about 90k grains, tapped; paper: 64.02 %.
seed: 31
materials:
  glass_soft:          # glass density and friction; E softened to 5e6 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.1
  height_m: 0.3
  material: glass_soft
psd:
  kind: uniform
  min_m: 1.6e-3
  max_m: 2.4e-3
fill:
  material: glass_soft
  count: 90000
  stages:              # poured in batches, each dropped onto the bed from a short height (see the header)
    count: 3
    max_interval_s: 0.25
  settle:
    kinetic_energy_per_grain_j: 1.0e-9
    min_time_s: 0.1
    max_time_s: 3.0
tap:
  profile: paper_3mm_4hz
  schedule: [4, 8, 12]
  extension_taps: 0
  max_taps: 12
time_step:
  critical_fraction: 1.0
  max_overlap_ratio: 0.35   # grains landing from the tall insertion column (see the header)
outputs:
  particle_publish_period_s: 0.05
  metrics_period_s: 0.1
