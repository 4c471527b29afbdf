# hourglass/orifice_sweep_full — the Beverloo sweep at a size closer to the lab (hours here: not run by the tests).
#
# Same grains and materials as orifice_sweep.yaml (see its header for the softened E and the other choices), in a
# 100 mm glass (D = 25 d, so D > 2.5 D0 up to D0/d = 10) filled ~1.1 diameters deep (14000 grains), with D0/d from
# 3 to 10 and up to 3 s of flow per orifice. Expect C ~ 0.58, k ~ 1.5, and a longer steady window than the scaled
# sweep. Run: nice vtap hourglass scenarios/hourglass/orifice_sweep_full.yaml -o hourglass-full
name: orifice_sweep_full
description: Beverloo sweep D0/d = 3-10, 4 mm glass beads (E softened to 5 MPa), 14000 grains in a 100 mm glass.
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
  count: 14000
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
    cylinder_diameter_m: 0.1
    cone_half_angle_deg: 60.0
    orifice_diameter_m: 0.024
    material: glass_soft
  discharge:
    duration_s: 3.0
    sample_period_s: 0.005
    rate_bin_s: 0.05
    steady_from_fraction: 0.1
    steady_to_fraction: 0.6
  clog:
    no_flow_time_s: 0.2
    give_up_after_s: 0.4
  orifice_sweep: [3, 4, 5, 6, 7, 8, 10]
time_step:
  critical_fraction: 1.0
