# hourglass/reversal_fast — the glass turned over part way through the discharge, fastly (0.1 s).
#
# What it shows: the flow rate before, during and after a 0.1 s flip: the bed in the upper bulb falls almost as a block onto the far end while the
# grains already below start to run back at once; compare with reversal_slow.yaml
# (docs/hourglass.md): how long the flow takes to restart and its steady rate after the turn (same orifice, so
# the same Beverloo rate is expected once the flow is steady again).
# The turn is a rotation of gravity about the y axis with a smooth start and stop (vtap_hourglass.reversal); the
# centrifugal and Euler forces of a real turning glass are not modelled. The glass is symmetric, so the lower bulb
# becomes the upper one. Scaling: 1200 grains (a bed ~0.8 cylinder diameters deep), D0/d = 5 (slow enough that
# about half the fill is still above the orifice when the turn starts at 0.5 s).
# Materials, grains and glass as in orifice_sweep.yaml (4 mm glass beads, E softened to 5 MPa for an ~8 us step;
# mu = 0.5, e = 0.5, Hertz-Mindlin; a 48 mm glass with 60 deg cones), whose header explains the choices.
name: reversal_fast
description: Hourglass turned over in 0.1 s after 0.5 s of discharge, D0/d = 5, 1200 grains of 4 mm glass.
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
  count: 1200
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
    orifice_diameter_m: 0.020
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
  reversal:
    at_time_s: 0.5
    rotation_time_s: 0.1
    run_after_s: 0.8
time_step:
  critical_fraction: 1.0
