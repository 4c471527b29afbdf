# sweeps/blend_ternary — which blend of coarse, medium and fine grains taps densest? `vtap sweep scenarios/sweeps/blend_ternary.yaml`
#
# What it asks: the paper's blend question (section 1). Empirically a size ratio ~35:5:1 with mass fractions
# 70:20:10 gives the highest tapped density; Farris's theory predicts 58:28:14; broad fractions do better than
# nearly discrete ones. Here: four blends along the line from 80:10:10 to 58:28:14 (80:10:10, 70:20:10, 60:30:10,
# 58:28:14), each with narrow (2 % relative spread) and broad (15 %) fractions. Plots: plots/ternary_tapped_density.png (tapped
# density over the blend diagram, one panel per spread), plots/hausner_vs_blend.png, and
# plots/density_vs_relative_std.png (broad vs narrow, one line per blend).
#
# Scaled, and what that changes:
# - sizes 7 / 2.5 / 1 mm (the base, scenarios/blend_70_20_10_narrow.yaml): 35:5:1 would need hundreds of thousands
#   of fines around each coarse grain; the order of the fractions and the mass ratios are kept, not the size ratio;
# - 20 g in a 30 mm cylinder (~1600-2300 grains; the bed is ~2.5 coarse diameters deep and D/d_coarse = 4.3, so
#   walls and the free surface weigh heavily: compare blends with each other, not with the paper's percentages);
# - E = 2e7 Pa (4x the 5e6 the blend scenarios had until session 5: with 5e6 a 7 mm grain landing on a 1 mm one
#   overlaps it by more than 10 % of its radius and the engine stops the pour, measured), and the blow-up guard at
#   35 % of the smaller radius; the base has both now too (kept here so the sweep states its material);
# - 4 taps of 3 mm at 8 Hz (lift 40 % of the cycle, ~49 ms at rest before each reading) instead of 4 Hz: half the
#   simulated time, the same drop;
# - one seed per setting: differences below the seed-to-seed scatter of drop_height.yaml's beds (~0.5 % of the
#   density) are not resolved. Measured: 8 points, 7-51 minutes each on one core (a pour that does not settle runs
#   its full 3 s), 69m48s with two workers on the shared 2 cores. Results: docs/sweeps.md.
# --full: the whole simplex at 10 % steps (every part >= 10 %: 36 blends) x both spreads x 3 seeds (216 points),
# 30 g in the base's 36 mm cylinder on the paper's 3 mm / 4 Hz machine: a cluster job (--scheduler).
name: blend_ternary
description: Tapped density over tri-modal blends (7/2.5/1 mm) around 70:20:10 and 58:28:14, narrow vs broad fractions.
base: ../blend_70_20_10_narrow.yaml
set:
  materials.glass_soft.youngs_modulus_pa: 2.0e+7
  time_step.max_overlap_ratio: 0.35
  fill.mass_kg: 0.02
  container.diameter_m: 0.030
  tap.profile: custom
  tap.amplitude_m: 3.0e-3
  tap.frequency_hz: 8.0
  tap.lift_fraction: 0.4
parameters:
  - path: psd.mass_fractions
    values: [[0.8, 0.1, 0.1], [0.7, 0.2, 0.1], [0.6, 0.3, 0.1], [0.58, 0.28, 0.14]]
  - path: psd.relative_std
    values: [0.02, 0.15]
seeds: [1]
collect: [bulk_density_kgpm3, tapped_density_kgpm3, hausner_ratio, compressibility_index_percent,
          bulk_packing_fraction, tapped_packing_fraction]
full:
  set:
    materials.glass_soft.youngs_modulus_pa: 2.0e+7
    time_step.max_overlap_ratio: 0.35
  parameters:
    - path: psd.mass_fractions
      simplex: {components: 3, step: 0.1, min: 0.1}
    - path: psd.relative_std
      values: [0.02, 0.15]
  seeds: {count: 3, first: 1}
