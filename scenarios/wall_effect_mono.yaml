# wall_effect_mono — poured monodisperse spheres at D/d = 10: the base of the wall-effect sweep (Figure 3-1).
#
# Source: the paper's Figure 3-1 (density of a packing of equal spheres against the cylinder diameter) and the
# Benyahia & O'Neill (2005) correlation for randomly packed beds of spheres, eps = 0.390 + 1.740 / (D/d + 1.140)^2
# (packing fraction 1 - eps).
#
# 2 mm spheres (a 1 % spread keeps them from crystallising) poured into a 20 mm cylinder, a bed 8 diameters deep, no
# taps. vtap validate sweeps D/d by changing container.diameter_m and fill.count (same bed depth); this file is one
# point of it and runs on its own with vtap run.
#
# Measured as the correlation defines porosity: over the whole cross-section, wall region included
# (measurement.wall_exclusion_m: 0), but 2 diameters away from the floor and the free surface, whose layering the
# correlation (long beds) does not contain.
#
# Material: glass beads, the material of the packed-bed experiments the correlation was fitted to: friction 0.092, the
# value Foerster, Louge, Chang & Allia (1994, Phys. Fluids 6, 1108) measured for glass spheres (0.092 +/- 0.006);
# density 2500 kg/m^3. Young's modulus softened to 5e6 Pa for a usable time step (as scenarios/tiny.yaml), and so the
# restitution stays at 0.5 (the scenarios' value) instead of glass's 0.97: at 5e6 Pa a nearly elastic impact at the
# end of the fall overlaps more than the engine allows (a 16 d bed stopped at 10 % overlap). Restitution moves the
# poured packing little (D/d = 10: 0.594 at 0.5, 0.601 at 0.9); friction moves it much (0.559 at 0.5, the other
# scenarios' friction), which vtap validate shows beside the sweep. The engine stops a run whose overlap exceeds 10 %
# of the smaller radius; vtap validate records the largest overlap of the settled bed (docs/validation.md).
#
# What to expect: seconds here. Measured (2026-12-20, seed 21, 8 d deep): a whole-section packing fraction of 0.594
# where the correlation puts 0.596 for D/d = 10 (D/d = 7: 0.578 vs 0.584; 13: 0.598 vs 0.601). The core of the bed
# (2 d off the wall) packs at 0.628, denser than the correlation's long-bed limit (0.610), and the wall zone looser
# than the correlation's: the whole-section agreement is of the mean, not of the radial profile.
name: wall_effect_mono
description: >-
  Poured 2 mm spheres in a 20 mm cylinder (D/d = 10), bed 8 d deep, no taps; packing over the whole cross-section.
seed: 21
materials:
  glass_soft:          # glass density and friction (Foerster et al. 1994); E softened to 5e6 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.092
container:
  diameter_m: 0.02
  height_m: 0.08
  material: glass_soft
psd:
  kind: normal
  mean_m: 2.0e-3
  std_m: 0.02e-3
  min_m: 1.96e-3
  max_m: 2.04e-3
fill:
  material: glass_soft
  count: 720
  settle:
    kinetic_energy_per_grain_j: 1.0e-9
    min_time_s: 0.1
    max_time_s: 2.0
tap:
  schedule: []
  extension_taps: 0
measurement:
  wall_exclusion_m: 0.0
  bottom_exclusion_m: 4.0e-3
  surface_exclusion_m: 4.0e-3
time_step:
  critical_fraction: 1.0
outputs:
  particle_publish_period_s: 0.05
  metrics_period_s: 0.1
