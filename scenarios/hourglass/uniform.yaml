# hourglass/uniform — discharge of uniform grains through D0/d = 6 (the sweep's widest point, as one run).
#
# What it shows: the mass flow rate over time (flow.png), steady while the fill height falls, and the bulk density
# of the bed it is scaled by. Expect a steady W near the Beverloo value C rho_b sqrt(g) (D0 - k d)^(5/2) with
# C ~ 0.58, k ~ 1.5 (~110 g/s here; the sweep measured 105.5 g/s at this orifice, docs/hourglass.md) and no clog.
# Materials, grains and glass as in orifice_sweep.yaml (4 mm glass beads, E softened to 5 MPa for an ~8 us step;
# mu = 0.5, e = 0.5, Hertz-Mindlin; a 48 mm glass with 60 deg cones), whose header explains the choices.
# Scaling: 1800 grains, bed ~1.15 cylinder diameters deep, D/D0 = 2 (a lab hourglass has D/D0 > 2.5 and far more
# grains): the steady window is short and the walls may slow the flow a little.
name: uniform
description: Uniform 4 mm glass beads (E softened to 5 MPa) discharging through D0/d = 6, 1800 grains, 48 mm glass.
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
time_step:
  critical_fraction: 1.0
