# sweeps/drop_height — how does tapped density depend on the drop height? `vtap sweep scenarios/sweeps/drop_height.yaml`
#
# What it asks: the tap intensity question of USP <616> (method 2 drops 3 mm, method 1 drops 14 mm): the same
# poured bed tapped with drops of 1, 3, 6 and 14 mm, 3 seeds each. Knight et al. (1995) and Philippe & Bideau (2002)
# found the compaction faster, and the density reached in a given number of taps higher, for stronger taps (up to
# the intensities where the taps start to dilate the bed). Plot: plots/density_vs_amplitude_m.png.
#
# Scaled: the base is scenarios/tiny.yaml (2 +/- 0.2 mm soft glass spheres, E = 5e6 Pa) with 300 grains in a 16 mm
# cylinder (D/d = 8, a bed ~5 grains deep: the wall and the free surface are a large part of it), 10 taps at 3 Hz
# with the lift in the first 30 % of the cycle, so that even after the 14 mm drop (53 ms of free fall) the bed rests
# ~180 ms before it is read and lifted again. (Measured: at 4 Hz with the default 75 % lift the 14 mm drop leaves
# 8 ms of rest, and the reading catches the bed still bouncing: Hausner ratios below 1, docs/sweeps.md.) Since
# session 5 the program's readings (2, 5, 10 taps) also come after the base's tap.rest_before_reading_s (0.1 s);
# the figures in docs/sweeps.md were measured before that.
# 12 points. Measured: 38m53s with one worker while two other sweeps and the test suite shared the 2 cores, 21 min
# of CPU (so about 11 minutes on 2 idle cores). Result and plot: docs/sweeps.md.
# --full: 3000 grains in a 28 mm cylinder (D/d = 14), 100 taps, 5 drops x 5 seeds (hours).
name: drop_height
description: Tapped density vs drop height (1-14 mm), monodisperse 2 mm soft glass, 3 seeds.
base: ../tiny.yaml
set:
  fill.count: 300
  container.diameter_m: 0.016
  container.height_m: 0.06
  tap.frequency_hz: 3.0
  tap.lift_fraction: 0.3
  tap.schedule: [2, 5, 10]
  tap.extension_taps: 0
  tap.max_taps: 10
parameters:
  - path: tap.amplitude_m
    values: [1.0e-3, 3.0e-3, 6.0e-3, 14.0e-3]
seeds: {count: 3, first: 1}
collect: [bulk_density_kgpm3, tapped_density_kgpm3, hausner_ratio, compressibility_index_percent,
          bulk_packing_fraction, tapped_packing_fraction]
full:
  set:
    fill.count: 3000
    container.diameter_m: 0.028
    container.height_m: 0.12
    tap.frequency_hz: 3.0
    tap.lift_fraction: 0.3
    tap.schedule: [10, 50, 100]
    tap.extension_taps: 0
    tap.max_taps: 100
  parameters:
    - path: tap.amplitude_m
      values: [1.0e-3, 3.0e-3, 6.0e-3, 10.0e-3, 14.0e-3]
  seeds: {count: 5, first: 1}
