# smoke — the smallest complete tap test, for the system tests (seconds, not minutes).
#
# What it is: 300 spheres of 2 +/- 0.2 mm in a 16 mm cylinder (D/d = 8), poured and tapped 4 times on the paper's
# 3 mm / 4 Hz machine, with readings after 2 and 4 taps and the extension rule on (2 more taps while the volume
# still changes by more than 5 %, at most 8 taps), so every branch of a tap program is exercised.
#
# What to expect: it runs end to end in well under a minute; the numbers themselves mean little (the bed is only
# 3-4 grains deep, walls dominate), but they are reproducible: same seed, same tap curve.
name: smoke
description: Test scenario, 300 grains in a 16 mm cylinder, 4 taps with 2 readings (plus up to 4 extension taps).
seed: 7
materials:
  glass_soft:
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+7
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.016
  height_m: 0.06
  material: glass_soft
psd:
  kind: normal
  mean_m: 2.0e-3
  std_m: 0.2e-3
  min_m: 1.6e-3
  max_m: 2.4e-3
fill:
  material: glass_soft
  count: 300
  settle:
    max_time_s: 1.0
tap:
  profile: paper_3mm_4hz
  schedule: [2, 4]
  extension_taps: 2
  extension_tolerance_percent: 5.0
  max_taps: 8
  # at rest 0.15 s before each reading, not the default 0.5 s (a fast test): measured on this bed, the read height
  # comes within 1e-3 grain diameters of its final level 0.11 s after the end of a 3 mm / 4 Hz cycle
  rest_before_reading_s: 0.15
outputs:
  particle_publish_period_s: 0.05
  metrics_period_s: 0.1
