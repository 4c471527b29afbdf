# usp616_method2 — USP <616> method 2 (3 +/- 0.2 mm drop, 250 taps/min), full size: 2 mm glass spheres in a 100 mL cylinder.
#
# Source: USP <616> 'Bulk density and tapped density of powders' (harmonised with Ph. Eur. 2.9.34 and JP 3.01): the
# volume is read untapped, after 10, 500 and 1250 taps; while two successive readings differ by more than 2 %, 1250
# more taps are added (the extension rule).
#
# Cylinder: a 100 mL graduated cylinder; USP fixes the volume, not the bore, so an inner diameter of 28 mm (a common
# glass cylinder) is assumed. Sample: 100 g of 2 mm spheres (9549 grains).
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5) with Young's modulus softened to 5e6 Pa
# for a usable time step (as scenarios/tiny.yaml). The engine stops a run whose overlap exceeds 10 % of the smaller
# radius; vtap validate records the largest overlap of the settled bed (1.0-2.4 % in the scaled runs,
# docs/validation.md).
#
# What to expect: days of computing on a 2-core machine; the scaled variant runs in minutes. Cohesionless spheres
# flow 'excellent': a Hausner ratio below 1.11 (Carr index below 10 %).
name: usp616_method2
description: >-
  USP <616> method2 full size: 3 +/- 0.2 mm drop at 250 taps/min, 100 g of 2 mm spheres in a 100 mL (28 mm) cylinder.
seed: 41
materials:
  glass_soft:          # glass density and friction; E softened to 5e6 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.028
  height_m: 0.25
  material: glass_soft
psd:
  kind: normal
  mean_m: 2.0e-3
  std_m: 0.02e-3
  min_m: 1.96e-3
  max_m: 2.04e-3
fill:
  material: glass_soft
  count: 9549
  column:
    packing_fraction: 0.4   # a denser insertion column: it must fit inside the cylinder
  settle:
    kinetic_energy_per_grain_j: 1.0e-9
    min_time_s: 0.1
    max_time_s: 3.0
tap:
  profile: usp616_method2_low_drop
  schedule: [10, 500, 1250]
  extension_taps: 1250
  extension_tolerance_percent: 2.0
  max_taps: 10000
time_step:
  critical_fraction: 1.0
outputs:
  particle_publish_period_s: 0.05
  metrics_period_s: 0.1
