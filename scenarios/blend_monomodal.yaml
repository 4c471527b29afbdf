# blend_monomodal — the monomodal reference for the blends: 4 mm spheres, poured and tapped (scaled).
#
# Source: the paper, section 1: 'tri-modal distributions with a size ratio of approximately 35:5:1 and a weight
# ratio of 70:20:10 have to be used to get high tap densities'; 'quite broad distributions [of each fraction] lead
# to much more favourable results' than nearly discrete ones; Farris's theory predicts 58:28:14.
#
# The reference: one size (4 mm, a 1 % spread), same mass (30 g), cylinder and taps as the blend_* scenarios.
#
# Material: glass-like spheres (2500 kg/m^3, restitution 0.5, friction 0.5) with Young's modulus softened to 5e6 Pa
# for a usable time step (as scenarios/tiny.yaml). The engine stops a run whose overlap exceeds 10 % of the smaller
# radius; vtap validate records the largest overlap of the settled bed (1.0-2.4 % in the scaled runs,
# docs/validation.md).
#
# What to expect: a minute or two here; the lowest packing of the blend family, since one size cannot fill its own
# voids (measured by make validate: bulk packing 0.557 poured, 0.584 after 4 taps).
name: blend_monomodal
description: >-
  Blend reference (scaled): 4 mm spheres only, 30 g in a 36 mm cylinder, 4 taps at 3 mm / 4 Hz.
seed: 54
materials:
  glass_soft:          # glass density and friction; E softened to 5e6 Pa (see the header)
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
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
  settle:
    kinetic_energy_per_grain_j: 1.0e-9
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
