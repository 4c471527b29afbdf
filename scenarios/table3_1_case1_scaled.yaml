# table3_1_case1_scaled — the paper's Table 3-1 case 1, scaled down to minutes: 2 +/- 0.4 mm spheres (uniform 1.6-2.4 mm).
#
# Source: Ferrez, Pournin, Liebling, Mathieu, Folly, Bircher, 'Simulation of grain behaviour for explosive
# formulations' (EPFL / Swiss Defence Procurement Agency), Table 3-1: case 1 (64.02 %). Scaled: the same grains,
# machine and material as table3_1_case1, but a 20 mm cylinder (D/d = 10 instead of 50) holding 650 grains (a bed
# about 8 mean diameters deep) and readings after 1, 2 and 4 taps (1 s of tapping) instead of 4, 8 and 12.
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5) with Young's modulus softened to 5e6 Pa
# for a usable time step (as scenarios/tiny.yaml). The engine stops a run whose overlap exceeds 10 % of the smaller
# radius; vtap validate records the largest overlap of the settled bed (1.0-2.4 % in the scaled runs,
# docs/validation.md).
#
# What to expect: a few minutes here. Measured by make validate (docs/validation.md): a bulk packing fraction of
# 0.6097 after 4 taps against the paper's 64.02 %; the narrower cylinder, the shallow bed (its bulk region is the
# whole height when it is 4 diameters deep or less) and the few taps make it a different run from the paper's, so
# the comparison is informational.
name: table3_1_case1_scaled
description: >-
  Table 3-1 case 1 (scaled): 2 +/- 0.4 mm spheres (uniform 1.6-2.4 mm); paper: 64.02 %.
seed: 31
materials:
  glass_soft:          # glass density and friction; E softened to 5e6 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.02
  height_m: 0.06
  material: glass_soft
psd:
  kind: uniform
  min_m: 1.6e-3
  max_m: 2.4e-3
fill:
  material: glass_soft
  count: 650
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
