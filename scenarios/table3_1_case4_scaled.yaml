# table3_1_case4_scaled — the paper's Table 3-1 case 4, scaled down to minutes: 4 mm spheres.
#
# Source: Ferrez, Pournin, Liebling, Mathieu, Folly, Bircher, 'Simulation of grain behaviour for explosive
# formulations' (EPFL / Swiss Defence Procurement Agency), Table 3-1: case 4 (62.70 %). Scaled: the same grains,
# machine and material as table3_1_case4, but a 40 mm cylinder (D/d = 10 instead of 25) holding 340 grains (a bed
# about 8 mean diameters deep) and readings after 1, 2 and 4 taps (1 s of tapping) instead of 4, 8 and 12.
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5) with Young's modulus softened to 5e6 Pa
# for a usable time step (as scenarios/tiny.yaml). The engine stops a run whose overlap exceeds 10 % of the smaller
# radius; vtap validate records the largest overlap of the settled bed (1.0-2.4 % in the scaled runs,
# docs/validation.md).
#
# What to expect: a few minutes here. Measured by make validate (docs/validation.md): a bulk packing fraction of
# 0.6411 after 4 taps against the paper's 62.70 %; the narrower cylinder, the shallow bed (its bulk region is the
# whole height when it is 4 diameters deep or less) and the few taps make it a different run from the paper's, so
# the comparison is informational.
name: table3_1_case4_scaled
description: >-
  Table 3-1 case 4 (scaled): 4 mm spheres; paper: 62.70 %.
seed: 34
materials:
  glass_soft:          # glass density and friction; E softened to 5e6 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.04
  height_m: 0.08
  material: glass_soft
psd:
  kind: normal
  mean_m: 4.0e-3
  std_m: 0.02e-3
  min_m: 3.96e-3
  max_m: 4.04e-3
fill:
  material: glass_soft
  count: 340
  settle:
    kinetic_energy_per_grain_j: 1.0e-9
    min_time_s: 0.1
    max_time_s: 2.0
tap:
  profile: paper_3mm_4hz
  schedule: [1, 2, 4]
  extension_taps: 0
  max_taps: 4
time_step:
  critical_fraction: 1.0
outputs:
  particle_publish_period_s: 0.05
  metrics_period_s: 0.1
