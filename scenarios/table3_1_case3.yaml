# table3_1_case3 — the paper's Table 3-1 case 3 at full size: 4 mm spheres in a 100 mm cylinder, about 14k grains, tapped.
#
# Source: Ferrez, Pournin, Liebling, Mathieu, Folly, Bircher, 'Simulation of grain behaviour for explosive
# formulations' (EPFL / Swiss Defence Procurement Agency), Table 3-1: case 3, final density 60.91 % (vibration:
# yes). a 0.5 % spread (+/- 1 % cut) keeps the bed from crystallising; the paper's material parameters are not
# given. The paper does not give the number of taps; its snapshots of cases 2-4 at t = 1.30 s and 1.95 s of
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
# What to expect: about 35 min on one thread here (vtap validate --full runs it; --quick uses table3_1_case3_scaled and
# lists this case when the run cache holds it). Measured 2026-12-23 (seed 33, 2007 s on one thread beside another
# run): settled after 0.56 s of sim time, bed 104 mm deep, bulk packing 0.6011 poured, 0.6159 / 0.6214 / 0.6245 after
# 4 / 8 / 12 taps (apparent 0.5749 -> 0.5987), against the paper's 60.91 %: +0.0154, inside the 0.02 band. Largest
# overlap of the tapped bed 5.0 % of the radius (the soft modulus under a 104 mm column). Seeds 34 and 35 (the
# table_3_1 check's seed variants): 0.6234 and 0.6248; mean of the three beds 0.6242 +/- 0.0007 (sd), +0.0151. The
# paper's case 3 is 1.8 points looser than its shallower case 4; ours are equal (case 4: 0.6249): not explained.
# Made again 2026-12-24 with main 2328411 (`vtap validate --run scenarios/table3_1_case3.yaml --threads 2`, the
# machine otherwise idle): 503 s, the same figures to the last digit printed. The lenses of overlapping grains count
# 7.1e-05 of the tapped bulk packing twice (mean overlap 0.89 % of the smaller radius; vtap_validate.overlap).
name: table3_1_case3
description: >-
  Table 3-1 case 3 (full size): 4 mm spheres in a 100 mm cylinder, about 14k grains, tapped; paper: 60.91 %.
seed: 33
materials:
  glass_soft:          # glass density and friction; E softened to 5e6 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.1
  height_m: 0.4
  material: glass_soft
psd:
  kind: normal
  mean_m: 4.0e-3
  std_m: 0.02e-3
  min_m: 3.96e-3
  max_m: 4.04e-3
fill:
  material: glass_soft
  count: 14000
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
