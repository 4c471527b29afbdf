# tiny — the fastest complete tap test, for the default (fast) system tests: seconds on 2 cores.
#
# What it is: 120 spheres of 2 +/- 0.2 mm in a 12 mm cylinder (D/d = 6), poured and tapped on a custom 1 mm / 10 Hz
# profile, readings after 2 and 4 taps, the extension rule on (2 more taps while the volume still changes by more
# than 5 %, at most 6 taps). The grains are softened to E = 5e6 Pa (overlaps stay a few % of a radius at these
# speeds) so the stable time step is ~2.5x that of smoke.yaml; 10 Hz makes a tap 0.1 s of sim time.
#
# What to expect: numbers that mean nothing physically (the bed is 2-3 grains deep) but are reproducible to the
# last bit: same seed, same program, same tap curve, whatever the machine's load.
name: tiny
description: Fast test scenario, 120 grains in a 12 mm cylinder, 1 mm / 10 Hz custom taps, readings at 2 and 4 taps.
seed: 3
materials:
  glass_softer:
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.012
  height_m: 0.05
  material: glass_softer
psd:
  kind: normal
  mean_m: 2.0e-3
  std_m: 0.2e-3
  min_m: 1.6e-3
  max_m: 2.4e-3
fill:
  material: glass_softer
  count: 120
  settle:
    kinetic_energy_per_grain_j: 1.0e-9
    min_time_s: 0.08
    max_time_s: 0.6
tap:
  profile: custom
  amplitude_m: 1.0e-3
  frequency_hz: 10.0
  schedule: [2, 4]
  extension_taps: 2
  extension_tolerance_percent: 5.0
  max_taps: 6
  # at rest 0.15 s before each reading (the default 0.5 s would triple this scenario's tap time): measured, this
  # bed's read height comes within 1e-3 grain diameters of its final level 61 ms after the end of the cycle, but a
  # few grains may still creep after 0.1 s (kinetic energy at the tap-2 reading 7.5e-10 J or 1.5e-8 J after 0.1 s,
  # depending on the build's rounding; 1.6e-11 / 3.7e-11 J after 0.15 s, against 5e-7 J at the end of the cycle)
  rest_before_reading_s: 0.15
outputs:
  particle_publish_period_s: 0.05
  metrics_period_s: 0.1
