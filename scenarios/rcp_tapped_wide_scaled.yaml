# rcp_tapped_wide_scaled — equal spheres tapped 150 times in a cylinder wide enough to have a bulk (D/d = 16): does the
# bed approach random close packing (0.63-0.65) and stay below it?
#
# Source: random close packing of equal spheres, 0.63-0.64 (Scott & Kilgour 1969, J. Phys. D 2, 863; Berryman 1983,
# Phys. Rev. A 27, 1053) with 0.65 as the bound a random packing does not pass without crystallising; tapped beds
# approach it slowly (Knight et al. 1995, Phys. Rev. E 51, 3957). The issue's check: tapped monodisperse beds
# approach 0.63-0.65 and never exceed it.
#
# The bed: the scaled USP method 2 program's grains, material and 3 mm drop at 8 Hz (usp616_method2_scaled), in a
# cylinder twice as wide (64 mm: D/d = 16, 1840 grains, a bed about 8 diameters deep), tapped 150 times instead of
# 40 and read at rest at 18 counts spaced in log n. Why wider: the interior that RCP refers to (2 d off the wall,
# floor and surface, the scenarios' default measurement) holds about 600 grains here against about 75 in the USP
# beds' 32 mm (D/d = 8), whose readings are samples that scatter by about +/- 0.01 (single readings pass 0.65 at
# times: a D/d = 8 bed tapped 400 times read 0.659 at its largest and 0.648 at the end with seed 43, 0.648 and
# 0.643 with seed 44); and a wall orders the grains next to it into shells over a few diameters (Mueller 1992,
# Powder Technol. 72, 269), which a D/d = 8 interior lies within. vtap validate shows the same program on the USP
# cylinder beside this bed, and the radial profiles.
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5), Young's modulus softened to 5e6 Pa for
# a usable time step (as scenarios/tiny.yaml).
#
# What to expect: 17-18 minutes here on one thread beside another run. Measured (2026-12-23, seed 43): bulk packing
# 0.594 poured, 0.640 after 150 taps, largest 0.643; the stretched exponential's asymptote 0.642 +/- 0.001; 3.5 % of
# the interior's 605 grains crystal-like (q6, ten Wolde's criterion). The same program at D/d = 8: 0.588 poured,
# 0.647 after 150 taps (its largest), asymptote 0.638 +/- 0.004.
name: rcp_tapped_wide_scaled
description: >-
  Equal 4 mm spheres in a 64 mm cylinder (D/d = 16, 1840 grains), 150 taps of a 3 mm drop at 8 Hz, read at rest at
  18 counts spaced in log n: the bulk packing against random close packing.
seed: 43
materials:
  glass_soft:          # glass density and friction; E softened to 5e6 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.064
  height_m: 0.14
  material: glass_soft
psd:
  kind: normal
  mean_m: 4.0e-3
  std_m: 0.02e-3
  min_m: 3.96e-3
  max_m: 4.04e-3
fill:
  material: glass_soft
  count: 1840
  settle:
    kinetic_energy_per_grain_j: 1.0e-9
    min_time_s: 0.1
    max_time_s: 2.0
tap:
  profile: custom
  amplitude_m: 0.003
  frequency_hz: 8.0
  lift_shape: cosine
  lift_fraction: 0.5
  schedule: [1, 2, 3, 4, 5, 6, 8, 11, 14, 18, 24, 31, 40, 52, 68, 89, 115, 150]
  extension_taps: 0
  max_taps: 150
time_step:
  critical_fraction: 1.0
outputs:
  particle_publish_period_s: 0.05
  metrics_period_s: 0.1
