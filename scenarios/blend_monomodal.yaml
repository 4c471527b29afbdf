# blend_monomodal — the monomodal reference for the blends: 4 mm spheres, poured and tapped (scaled).
#
# Source: the paper, section 1: 'tri-modal distributions with a size ratio of approximately 35:5:1 and a weight
# ratio of 70:20:10 have to be used to get high tap densities'; 'quite broad distributions [of each fraction] lead
# to much more favourable results' than nearly discrete ones; Farris's theory predicts 58:28:14.
#
# The reference: one size (4 mm, a 1 % spread), same mass (30 g), cylinder and taps as the blend_* scenarios.
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5) with Young's modulus softened to 2e7 Pa,
# and the engine's blow-up guard (time_step.max_overlap_ratio) at 35 % of the smaller radius instead of the default
# 10 %. Until session 5 these files used E = 5e6 Pa (as scenarios/tiny.yaml) and the default guard: the engine then
# stopped every tri-modal pour within 13-25 ms (BlowUpError: a 7 mm grain landing on a 1 mm one overlaps it by more
# than 10 % of the smaller radius, measured by vtap validate, docs/validation.md); with these two settings the
# tri-modal pours of scenarios/sweeps/blend_ternary.yaml ran to the end (two of eight gave up settling at 3 s,
# docs/sweeps.md). What changes for you: the grains
# are 4x stiffer (overlaps ~0.4-0.6x as deep: Hertz, E^-2/3 under a static load, E^-2/5 on impact), and the time
# step is 4^-0.4 = 0.57x as long (10.7 -> 6.1 us here, critical_fraction 1.0), so a run takes ~1.7x the steps
# and the wall time of before. The blend_* scenarios all use this material, so they stay comparable.
#
# What to expect: a minute here; the lowest packing of the blend family, since one size cannot fill its own voids
# (measured 2026-12-23 with the fastest-grain settle test: bulk packing 0.5710 poured, 0.6010 after 4 taps; the
# current figures are in docs/validation.md). Sampling and settle test as the tri-modal blends' (per_class: one
# class here, the same draw; speed_quantile 0.99), so that the four are read alike.
name: blend_monomodal
description: >-
  Blend reference (scaled): 4 mm spheres only, 30 g in a 36 mm cylinder, 4 taps at 3 mm / 4 Hz.
seed: 54
materials:
  glass_soft:          # glass density and friction; E softened to 2e7 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 2.0e+7
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
container:
  diameter_m: 0.036
  height_m: 0.12
  material: glass_soft
psd:
  kind: normal
  mean_m: 4.0e-3
  std_m: 0.02e-3
  min_m: 3.96e-3
  max_m: 4.04e-3
fill:
  material: glass_soft
  mass_kg: 0.03
  sampling: per_class      # each mode to its share of the 30 g (drawn from the mix: +-0.1 on the coarse fraction)
  settle:
    kinetic_energy_per_grain_j: 1.0e-9
    speed_quantile: 0.99   # the fastest 1 % may move: fines wedged in grooves roll undamped (see the header)
    min_time_s: 0.1
    max_time_s: 3.0
tap:
  profile: paper_3mm_4hz
  schedule: [1, 2, 4]
  extension_taps: 0
  max_taps: 4
measurement:
  wall_exclusion_m: 4.0e-3
  bottom_exclusion_m: 7.0e-3
  surface_exclusion_m: 7.0e-3
time_step:
  critical_fraction: 1.0
  max_overlap_ratio: 0.35   # a 7 mm grain pressing on a 1 mm one overlaps it by a large fraction of its radius
