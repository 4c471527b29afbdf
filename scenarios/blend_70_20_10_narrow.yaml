# blend_70_20_10_narrow — the paper's optimal tri-modal mass ratio 70:20:10, narrow (nearly discrete) fractions, poured and tapped (scaled).
#
# Source: the paper, section 1: 'tri-modal distributions with a size ratio of approximately 35:5:1 and a weight
# ratio of 70:20:10 have to be used to get high tap densities'; 'quite broad distributions [of each fraction] lead
# to much more favourable results' than nearly discrete ones; Farris's theory predicts 58:28:14.
#
# Scaled: 35:5:1 cannot be simulated in minutes (a 35 mm coarse grain needs hundreds of thousands of 1 mm fines
# around it), so the size ratio is compressed to 7:2.5:1 (7, 2.5, 1 mm: the ratios of the paper's case 5 family) in
# a 36 mm cylinder; this keeps the order of the fractions and the mass ratios, not the size ratio.
#
# Mass 30 g of glass spheres, poured, then 4 taps on the paper's 3 mm / 4 Hz machine (readings after 1, 2, 4).
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5) with Young's modulus softened to 2e7 Pa,
# and the engine's blow-up guard (time_step.max_overlap_ratio) at 35 % of the smaller radius instead of the default
# 10 %. Until session 5 these files used E = 5e6 Pa (as scenarios/tiny.yaml) and the default guard: the engine then
# stopped every tri-modal pour within 13-25 ms (BlowUpError: a 7 mm grain landing on a 1 mm one overlaps it by more
# than 10 % of the smaller radius, measured by vtap validate, docs/validation.md); with these two settings the
# tri-modal pours of scenarios/sweeps/blend_ternary.yaml ran to the end (two of eight gave up settling at 3 s,
# docs/sweeps.md). What changes for you: the grains
# are 4x stiffer (overlaps ~0.4-0.6x as deep: Hertz, E^-2/3 under a static load, E^-2/5 on impact), and the time
# step is 4^-0.4 = 0.57x as long (2.53 -> 1.45 us here, critical_fraction 1.0), so a run takes ~1.7x the steps
# and the wall time of before. The blend_* scenarios all use this material, so they stay comparable.
#
# What to expect: the current figures are in docs/validation.md (the blends check). Measured 2026-12-23 before
# fill.sampling: per_class and settle.speed_quantile: 0.99 came in (one thread, beside other runs): 2723 grains
# sampled as 0.682:0.215:0.103 by mass; bulk packing 0.7037 poured, 0.7079 after 4 taps; 68 min. The pour stopped at
# settle.max_time_s (3 s), not settled. Followed grain by grain for the narrow 70:20:10 bed: 1 mm fines wedged
# between a coarse grain and the wall roll to and fro undamped (no rolling resistance), while the packing is final
# by ~0.4 s (apparent 0.6130, bulk 0.7037 at 0.4 s and at 3 s). The paper expects 70:20:10 above 58:28:14, broad
# above narrow fractions and every blend above the monomodal reference blend_monomodal (vtap validate's blends check
# compares them; docs/validation.md); a 30 g bed holds its modes' mass fractions only to about +-0.1 (~50 coarse
# grains), so each comparison was also one of two draws: hence sampling: per_class. With speed_quantile 0.99 the
# pour ends once all but the fastest 1 % of the grains are below 0.05 m/s.
# Found at this scaled size ratio (six paired pour draws, 2026-12-23, docs/validation.md): 58:28:14 pours denser
# than 70:20:10 (apparent packing -0.016 +- 0.001 for 70:20:10 minus 58:28:14), likely because 2.5 mm grains do not
# pass the windows between 7 mm ones (the paper's 35:5:1 medium grains pass); broad minus narrow is not resolved.
name: blend_70_20_10_narrow
description: >-
  Blend (scaled): the paper's optimal tri-modal mass ratio 70:20:10, narrow (nearly discrete) fractions; sizes 7 / 2.5 / 1 mm in a 36 mm cylinder, 4 taps at 3 mm / 4 Hz.
seed: 51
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
  kind: multimodal
  diameters_m: [7.0e-3, 2.5e-3, 1.0e-3]
  mass_fractions: [0.70, 0.20, 0.10]
  relative_std: 0.02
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
