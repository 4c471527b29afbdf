# table3_1_case5_scaled — the paper's Table 3-1 case 5 scaled down: a tri-modal 1/4/7 mm pour, no tapping.
#
# Source: Ferrez, Pournin, Liebling, Mathieu, Folly, Bircher, 'Simulation of grain behaviour for explosive
# formulations' (EPFL / Swiss Defence Procurement Agency), Table 3-1: case 5, 1, 4 and 7 mm spheres in a 36 mm
# cylinder, 8597 grains, no vibration, final density 65.25 %. The paper does not give the proportions; we assume its
# recommended mass ratio 70:20:10 (coarse:medium:fine, section 1), which makes 95 % of the grains the 1 mm fines.
#
# Scaled: the same sizes, mass ratio and 36 mm cylinder, but 1075 grains instead of 8597 (an eighth). Pour only:
# tap.schedule is empty.
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5) with Young's modulus softened to 5e6 Pa
# for a usable time step (as scenarios/tiny.yaml). The engine stops a run whose overlap exceeds 10 % of the smaller
# radius; vtap validate records the largest overlap of the settled bed (1.0-2.4 % in the scaled runs,
# docs/validation.md).
#
# Known limit, measured: with this softened material the engine stops the scaled pour 17 ms in (BlowUpError: a 7 mm
# grain on a 1 mm one overlaps it by more than the guard, 10 % of the smaller radius; with the guard raised to 30 %
# it still stopped at 49 ms). A 1 mm grain pinned under a 7 mm one needs a much stiffer material, at a much smaller
# time step; vtap validate reports the failed run.
#
# What to expect: the pour stops within 20 ms (BlowUpError, see above); vtap validate records the failed run in the
# Table 3-1 comparison. The paper reports 65.25 %.
name: table3_1_case5_scaled
description: >-
  Table 3-1 case 5 (scaled): 1/4/7 mm spheres (mass 10:20:70) poured into a 36 mm cylinder, no taps; paper: 65.25 %.
seed: 35
materials:
  glass_soft:          # glass density and friction; E softened to 5e6 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.036
  height_m: 0.1
  material: glass_soft
psd:
  kind: multimodal
  diameters_m: [7.0e-3, 4.0e-3, 1.0e-3]
  mass_fractions: [0.70, 0.20, 0.10]
fill:
  material: glass_soft
  count: 1075
  settle:
    kinetic_energy_per_grain_j: 1.0e-9
    min_time_s: 0.1
    max_time_s: 3.0
tap:
  schedule: []
  extension_taps: 0
time_step:
  critical_fraction: 1.0
outputs:
  particle_publish_period_s: 0.05
  metrics_period_s: 0.1
