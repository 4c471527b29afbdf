# hourglass/orifice_sweep — the Beverloo sweep, scaled to finish in minutes per orifice on 2 shared cores.
#
# What it reproduces: the discharge rate of a silo/hourglass vs orifice diameter, W = C rho_b sqrt(g) (D0 - k d)^(5/2)
# (Beverloo, Leniger & van de Velde 1961; C = 0.55-0.65, k = 1-3, Nedderman 1992 ch. 10), the steadiness of W while
# the fill height falls (Janssen), and the clogs of narrow orifices (D0/d < ~5, Zuriguel et al. 2005).
#
# Grains: glass beads of 4 mm (normal, std 5 %, cut at +/- 10 %: a little polydispersity keeps the bed from
# crystallising against the flat lid and plate), density 2500 kg/m^3, mu = 0.5 (glass on glass), e = 0.5,
# Hertz-Mindlin. E is softened from ~60 GPa to 5 MPa: the stable step (50 steps per contact at the 2 m/s impacts
# in the lower bulb) becomes 8.4 us instead of ~0.2 us; Hertz estimates put the overlaps below ~1 % of a radius in
# the settled bed and near 15 % in the hardest impacts (the engine's blow-up limit is set to 20 %; no run here hit
# it), and the contact time (~0.4 ms) stays far below the flow's time scale sqrt(d/g) ~ 20 ms, the regime in which
# DEM studies of silos find the discharge rate insensitive to stiffness.
#
# The scaling (what it changes against a lab hourglass): 1800 grains in a 12 d (48 mm) glass, filled about 1.15
# cylinder diameters deep, so D/D0 is only 2 at the widest orifice (D0/d = 6; Beverloo asks D > 2.5 D0 for no wall
# influence) and the window of steady flow is short (10-60 % discharged). Each orifice runs at most 1.0 s of flow
# after the fill; the narrow ones (D0/d 3-4) pass only part of the fill in that time, so their window ends early.
# Cone half-angle 60 deg from the axis: flatter than the stagnant-zone angle of mu = 0.5 grains, so the glass
# behaves as a flat-bottomed silo (Beverloo's case) rather than a mass-flow hopper. Bigger: orifice_sweep_full.yaml.
#
# What to expect: W growing as (D0 - k d)^(5/2); C and k from `vtap hourglass` compared in docs/hourglass.md.
name: orifice_sweep
description: Beverloo sweep D0/d = 3-6, 4 mm glass beads (E softened to 5 MPa), 1800 grains in a 48 mm glass.
seed: 1
materials:
  glass_soft:
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
psd:
  kind: normal
  mean_m: 4.0e-3
  std_m: 0.2e-3
  min_m: 3.6e-3
  max_m: 4.4e-3
fill:
  material: glass_soft
  count: 1800
  column:
    packing_fraction: 0.3
  settle:
    kinetic_energy_per_grain_j: 1.0e-8
    max_speed_mps: 0.05
    hold_time_s: 0.02
    min_time_s: 0.15
    max_time_s: 1.0
hourglass:
  glass:
    cylinder_diameter_m: 0.048
    cone_half_angle_deg: 60.0
    orifice_diameter_m: 0.024
    material: glass_soft
  discharge:
    duration_s: 1.0
    sample_period_s: 0.005
    rate_bin_s: 0.05
    steady_from_fraction: 0.1
    steady_to_fraction: 0.6
  clog:
    no_flow_time_s: 0.2
    give_up_after_s: 0.4
  orifice_sweep: [3, 4, 5, 6]
time_step:
  critical_fraction: 1.0
