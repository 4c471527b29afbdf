# default — the demo experiment (`make demo`, `vtap run scenarios/default.yaml`).
#
# What it is: a tapped-density test of about 1700 glass-like spheres of 2 +/- 0.2 mm (18 g) in a 24 mm graduated
# cylinder (D/d = 12), on the paper's machine: the eccentric-plate tapper of Ferrez et al., 3 mm drop at 4 Hz.
# The grains are poured from a loose column, settle, are read once (bulk volume), then tapped with readings after
# 5, 10 and 20 taps; the pharmacopoeia rule adds 10 taps at a time while successive volumes still differ by more
# than 1 %, at most 30 taps in all.
#
# Why these numbers: it must finish (pour + taps) in about two minutes on 2 cores. Young's modulus is softened to
# 5e7 Pa (real glass: ~6e10 Pa), which gives a stable time step near 1e-5 s; the packing hardly depends on E at
# this softness (overlaps stay far below 1 % of a diameter). A 20-30 tap program is 5-7.5 s of sim time.
#
# What to expect: a poured (bulk) packing fraction near 0.58-0.60 in the core, an apparent (instrument) packing
# lower than that (the wall and the rough free surface cost volume at D/d = 12), and a few percent of compaction
# over the taps; a Hausner ratio around 1.02-1.06 (spheres flow "excellent"). Numbers vary with the seed.
name: default
description: >-
  Demo: ~1700 spheres of 2 +/- 0.2 mm (18 g) poured into a 24 mm cylinder and tapped on the paper's
  3 mm / 4 Hz eccentric-plate machine, readings after 5, 10 and 20 taps.
seed: 1
contact_model: hertz_mindlin
materials:
  glass_soft:        # glass density and friction, softened stiffness (see above)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+7
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
    rolling_friction: 0.0
  steel_soft:        # the cylinder; softened like the grains so the wall does not set the time step
    density_kgpm3: 7800.0
    youngs_modulus_pa: 5.0e+7
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.3
container:
  diameter_m: 0.024
  height_m: 0.12
  material: steel_soft
psd:
  kind: normal
  mean_m: 2.0e-3
  std_m: 0.2e-3
  min_m: 1.6e-3
  max_m: 2.4e-3
fill:
  material: glass_soft
  mass_kg: 0.018     # ~1700 grains
  column:
    packing_fraction: 0.25   # a loose cloud ~70 mm tall, inside the 120 mm wall
  settle:
    kinetic_energy_per_grain_j: 1.0e-10   # ~1e-4 of m g d for a 2 mm grain: nothing visibly moves any more
    min_time_s: 0.1
    max_time_s: 2.0
tap:
  profile: paper_3mm_4hz
  schedule: [5, 10, 20]
  extension_taps: 10
  extension_tolerance_percent: 1.0
  max_taps: 30
measurement:
  layer_thickness_m: 2.0e-3
  wall_exclusion_m: 4.0e-3
  bottom_exclusion_m: 4.0e-3
  surface_exclusion_m: 4.0e-3
outputs:
  particle_publish_period_s: 0.02
  metrics_period_s: 0.1
time_step:
  critical_fraction: 0.5
