# table3_1_case2 — the paper's Table 3-1 case 2 at full size: random sizes between 2 and 6 mm in a 100 mm cylinder, about 34k grains, tapped.
#
# Source: Ferrez, Pournin, Liebling, Mathieu, Folly, Bircher, 'Simulation of grain behaviour for explosive
# formulations' (EPFL / Swiss Defence Procurement Agency), Table 3-1: case 2, final density 64.34 % (vibration:
# yes). 'random sizes between 2 and 6 mm' is read as diameters uniform on [2, 6) mm; the paper's material parameters
# are not given. The paper does not give the number of taps; its snapshots of cases 2-4 at t = 1.30 s and 1.95 s of
# simulated time suggest a few seconds of tapping on the 3 mm / 4 Hz machine, so the full case reads after 4, 8 and
# 12 taps (3 s).
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5) with Young's modulus softened to 5e6 Pa
# for a usable time step (as scenarios/tiny.yaml). The engine stops a run whose overlap exceeds
# time_step.max_overlap_ratio of the smaller radius: 35 % here (10 % in the scaled variants). At full size the
# insertion column is ~0.2 m tall and its upper grains land on the bed at up to ~2 m/s; two 4 mm grains at 5e6 Pa
# overlap 9 % of the radius at 1 m/s and 16 % at 2 m/s (Hertz), and a 10 % guard stopped the pours of cases 3 and 4
# 0.14 s in (measured 2026-12-23). vtap validate records the largest overlap of the settled bed (1.0-2.4 % in the
# scaled runs, docs/validation.md).
#
# The pour, in batches (fill.stages): poured from one column (fill.column.packing_fraction 0.25: 0.73 m tall, against
# 0.17-0.24 m for cases 1 and 3-5) the run did not get far. Measured 2026-12-23 (seed 32, two threads): the pour
# stopped at 0.25 s of sim time, after 17.5 min (BlowUpError: an overlap of 35.3 % of the smaller grain's radius;
# grains reached 2.8 m/s). At 5e6 Pa the wide PSD is what breaks it: a 6 mm grain landing at 1 m/s on a 2 mm one held
# by the bed overlaps it by ~40 % of its radius (Hertz, with the large grain's mass), against 9 % for two 4 mm grains;
# a stiffer modulus shrinks the overlap as E^(-2/5) and the time step with it (5e7 Pa: ~17 %, 2.5x the steps, ~12 h
# here). The fill is therefore poured in 10 batches of 3400 grains, each placed in a column of its own (0.08 m tall)
# 5 mm above the bed once the one before has landed (at most 0.25 s after it), so that no grain falls more than
# ~0.09 m onto the bed (~1.3 m/s) instead of up to 0.5 m. The paper does not describe its pour.
# Measured 2026-12-24 (seed 32, one thread beside other runs): every batch came at the 0.25 s cap, the last at 2.25 s
# of sim time; settled after 2.766 s (0.52 s after the last batch), 4180 s; poured bulk packing 0.6209, apparent
# 0.6009, bed 0.30 m deep; the largest overlap of the settled bed 9.0 % of the smaller radius. With the guard at 25 %
# a trial ran through 7 of the 10 batches without a stop.
# Those figures are of the engine before commit 30e95d9, which dropped the grains' wall-contact springs for one step
# at each batch placement (fixed there); that run's taps, stopped after 3 of 12 (two threads, ~7 min per tap), read
# apparent packing 0.6101 / 0.6122 / 0.6138 after 1 / 2 / 3 taps.
# Measured 2026-12-24 with the fixed engine (build 0.1.0+a5a00df00c599bef, code of commit 08b821e, seed 32, two
# threads, in two sittings: resumed once after tap 2): settled after 2.691 s of sim time (0.439 s after the last
# batch), 4628 s; poured bulk packing 0.6208, apparent 0.6017, largest overlap 9.2 %. Apparent packing 0.6110 / 0.6147
# / 0.6172 / 0.6200 / 0.6225 after 1 / 3 / 5 / 8 / 12 taps; bulk packing after the 12 taps 0.6415 (paper 0.6434:
# -0.0019); the largest overlap of the tapped bed 16.7 % of the smaller radius (the softened modulus: small grains
# deep in the 0.3 m bed); 11116 s of wall time in all (the taps 3-7 min each beside other work).
# Made again 2026-12-24 with main 2328411 (`vtap validate --run scenarios/table3_1_case2.yaml --threads 2`, the
# machine otherwise idle): 3284 s in one sitting (pour 1051 s, taps ~2.5 min each), the same figures to the last digit
# printed. The lenses of overlapping grains count 4.3e-04 of the tapped bulk packing twice (mean overlap 2.1 % of the
# smaller radius; vtap_validate.overlap): the largest share of the five cases, still far inside the 0.02 band.
# What to expect: about 1 hour here on two threads with the machine to itself, 3 beside other work (above). A run is kept every ten minutes, so `vtap validate --run
# scenarios/table3_1_case2.yaml --threads 2` makes it over several sittings.
# vtap validate --full runs it; --quick uses table3_1_case2_scaled. The paper reports 64.34 %; our figure is the bulk
# packing fraction after the last tap (away from the wall, floor and surface), compared in docs/validation.md.
name: table3_1_case2
description: >-
  Table 3-1 case 2 (full size): random sizes between 2 and 6 mm in a 100 mm cylinder, about 34k grains, tapped; paper: 64.34 %.
seed: 32
materials:
  glass_soft:          # glass density and friction; E softened to 5e6 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.1
  height_m: 0.8
  material: glass_soft
psd:
  kind: uniform
  min_m: 2.0e-3
  max_m: 6.0e-3
fill:
  material: glass_soft
  count: 34000
  stages:              # poured in batches, each dropped onto the bed from a short height (see the header)
    count: 10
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
  max_overlap_ratio: 0.35   # as cases 1, 3-5 (see the header: a pour from one column stopped at 35 %)
outputs:
  particle_publish_period_s: 0.05
  metrics_period_s: 0.1
