# table3_1_case5 — the paper's Table 3-1 case 5 at full size: a tri-modal 1/4/7 mm pour, no tapping.
#
# Source: Ferrez, Pournin, Liebling, Mathieu, Folly, Bircher, 'Simulation of grain behaviour for explosive
# formulations' (EPFL / Swiss Defence Procurement Agency), Table 3-1: case 5, 1, 4 and 7 mm spheres in a 36 mm
# cylinder, 8597 grains, no vibration, final density 65.25 %. The paper does not give the proportions; we assume its
# recommended mass ratio 70:20:10 (coarse:medium:fine, section 1), which makes 95 % of the grains the 1 mm fines.
#
# Pour only: tap.schedule is empty (the experiment ends with the poured bed).
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5) with Young's modulus softened to 5e8 Pa,
# a hundred times stiffer than the other scaled scenarios' 5e6 Pa. Why, measured: with 5e6 Pa and with 5e7 Pa the
# engine stopped the scaled pour 17 ms and 28 ms in (BlowUpError: a 1 mm grain pinched by a 7 mm one overlapped it by
# more than the guard, 10 % of its radius). Hertz says as much: a 7 mm grain (0.45 g) landing at 0.3 m/s on a 1 mm one
# held by the floor compresses it by (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) = 85 um = 17 % of its radius at 5e7 Pa,
# and 7 % at 5e8 Pa (the overlap scales as E^(-2/5)). At 5e8 Pa the scaled pour settles, with 0.17 % as its largest
# overlap; the time step is 10x smaller than at 5e6 Pa. The blow-up guard (time_step.max_overlap_ratio) is 35 % of
# the smaller radius, as the blends' (the default is 10 %): the full-size pour falls from higher (its loose column is
# ~17 cm tall), and with the 10 % guard and the per-class draw the engine stopped it at 0.126 s (a 1 mm grain
# overlapped by 10.02 % of its radius; Hertz gives 18 % for a 7 mm grain landing on a held 1 mm one at 1 m/s).
#
# Sampling and settle test (measured 2026-12-23 on the scaled variant): fill.sampling per_class gives each size its
# share of the count (drawn from the mix, seed 35 held 0.721:0.190:0.089 by mass in the scaled bed, 0.708:0.191:0.101
# in this one); settle.speed_quantile 0.99 ends the pour once all but the fastest 1 % of the grains are still: 1 mm
# fines wedged in grooves roll undamped (no rolling resistance; see scenarios/blend_70_20_10_narrow.yaml) and held
# the fastest-grain test for 0.56 s (scaled) and past 0.76 s (full size, killed after 85 min).
#
# What to expect: about 90 minutes on one thread (2026-12-23: 5223 s beside other runs; settled after 1.05 s of sim
# time, bulk packing 0.6497 against the paper's 0.6525, apparent 0.5943, bed 70.8 mm deep, largest overlap 2.4 % of
# the smaller radius; docs/validation.md). With the mixture draw and the fastest-grain test it had been killed at
# 0.76 s of sim time after 85 min, not settled. Seed 36 (the table_3_1 check's seed variant; 5047 s beside other
# runs): settled after 1.075 s, bulk 0.6505, apparent 0.5930. Seed 37 (2026-12-24, 5851 s beside another run):
# settled after 1.147 s, bulk 0.6471, apparent 0.5927. Mean of the three beds 0.6491 +/- 0.0018 (sd), -0.0034
# against the paper. Made again 2026-12-24 with main 2328411 (`vtap validate --run scenarios/table3_1_case5.yaml
# --threads 2`, the machine otherwise idle): 1435 s, the same figures to the last digit printed; the lenses of
# overlapping grains count 1.3e-07 of the bulk packing twice (mean overlap 0.017 % of the smaller radius).
# The paper reports 65.25 % for the poured bed. `vtap validate --quick` lists this case's run when the run cache
# holds it (`vtap validate --full` runs it).
name: table3_1_case5
description: >-
  Table 3-1 case 5 (full): 1/4/7 mm spheres (mass 10:20:70) poured into a 36 mm cylinder, no taps; paper: 65.25 %.
seed: 35
materials:
  glass_soft:          # glass density and friction; E softened to 5e8 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+8
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.036
  height_m: 0.3
  material: glass_soft
psd:
  kind: multimodal
  diameters_m: [7.0e-3, 4.0e-3, 1.0e-3]
  mass_fractions: [0.70, 0.20, 0.10]
fill:
  material: glass_soft
  sampling: per_class      # each size to its share of the count (drawn from the mix: see the header)
  count: 8597
  settle:
    kinetic_energy_per_grain_j: 1.0e-9
    speed_quantile: 0.99   # the fastest 1 % may move: fines wedged in grooves roll undamped (see the header)
    min_time_s: 0.1
    max_time_s: 3.0
tap:
  schedule: []
  extension_taps: 0
time_step:
  critical_fraction: 1.0
  max_overlap_ratio: 0.35   # as the blends': a 7 mm grain landing on a 1 mm one (see the header)
outputs:
  particle_publish_period_s: 0.05
  metrics_period_s: 0.1
