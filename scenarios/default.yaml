# default — the demo experiment (`make demo` runs `vtap run scenarios/default.yaml`).
#
# What it is: a tapped-density test of 400 glass-like spheres of 2 +/- 0.2 mm in an 18 mm graduated cylinder
# (D/d = 9), on the paper's machine: the eccentric-plate tapper of Ferrez et al., 3 mm drop at 4 Hz. The grains are
# poured from a loose column, settle, are read once (bulk volume), then tapped with readings after 2, 5 and 10 taps
# (the machine stops 0.15 s before each, as a person reads the cylinder once it has stopped); the pharmacopoeia rule
# adds 5 taps at a time while successive volumes still differ by more than 1 %, at most 15 taps in all.
#
# Why these numbers: pour + taps must finish in about two minutes on 2 cores. Young's modulus is softened to 5e7 Pa
# (real glass: ~6e10 Pa); the engine's accepted time step for it is ~1.7 us (it resolves every impact with enough
# steps for the restitution to be right within 1 %), so a 10-15 tap program (2.5-3.75 s of sim time) is 1.5-2.2
# million steps. The step is used at the accepted limit (critical_fraction 1.0).
#
# What to expect: a poured (bulk) packing fraction near 0.57-0.60 in the core, an apparent (instrument) packing
# lower than that (the wall and the rough free surface cost volume at D/d = 9), and a few percent of compaction over
# the taps; a Hausner ratio of a few percent above 1 (spheres flow "excellent"). A bed only ~5 grains deep is a demo,
# not a measurement: see scenarios documented as validation cases for numbers to compare with the literature.
name: default
description: >-
  Demo: 400 spheres of 2 +/- 0.2 mm poured into an 18 mm cylinder and tapped on the paper's 3 mm / 4 Hz
  eccentric-plate machine, readings after 2, 5 and 10 taps.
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
  diameter_m: 0.018
  height_m: 0.08
  material: steel_soft
psd:
  kind: normal
  mean_m: 2.0e-3
  std_m: 0.2e-3
  min_m: 1.6e-3
  max_m: 2.4e-3
fill:
  material: glass_soft
  count: 400
  column:
    packing_fraction: 0.25   # a loose cloud ~30 mm tall, inside the 80 mm wall
  settle:
    kinetic_energy_per_grain_j: 1.0e-10   # ~1e-4 of m g d for a 2 mm grain: nothing visibly moves any more
    min_time_s: 0.1
    max_time_s: 1.5
tap:
  profile: paper_3mm_4hz
  schedule: [2, 5, 10]
  extension_taps: 5
  extension_tolerance_percent: 1.0
  max_taps: 15
  # at rest 0.15 s before each reading, not the default 0.5 s, to keep the demo short: measured on smoke.yaml's
  # 300-grain bed, the read height comes within 1e-3 grain diameters of its final level 0.11 s after the end of a
  # 3 mm / 4 Hz cycle (the default covers the 14 mm drop of USP <616> method 1, which needs 0.26 s)
  rest_before_reading_s: 0.15
measurement:
  layer_thickness_m: 2.0e-3
  wall_exclusion_m: 4.0e-3
  bottom_exclusion_m: 4.0e-3
  surface_exclusion_m: 4.0e-3
outputs:
  particle_publish_period_s: 0.02
  metrics_period_s: 0.1
time_step:
  critical_fraction: 1.0
