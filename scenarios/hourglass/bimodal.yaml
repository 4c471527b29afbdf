# hourglass/bimodal — discharge of a bimodal mix (3 mm and 5 mm, 50:50 by mass) through a 24 mm orifice.
#
# What it shows: the flow rate of a mix (82 % of the grains are the 3 mm ones by number, number-mean diameter
# 3.4 mm, D0/<d> = 7.1); Beverloo for mixtures uses an effective d, so expect W between the rates of 3 mm and
# 5 mm beads through the same orifice, steady, no clog; the species column of the grains tells the sizes apart.
# Materials, grains and glass as in orifice_sweep.yaml (4 mm glass beads, E softened to 5 MPa for an ~8 us step;
# mu = 0.5, e = 0.5, Hertz-Mindlin; a 48 mm glass with 60 deg cones), whose header explains the choices.
# The stable step is set by the 3 mm grains (~7 us). Scaling: 1800 grains, as in uniform.yaml.
name: bimodal
description: Bimodal 3 + 5 mm glass beads (50:50 by mass, E softened to 5 MPa) through a 24 mm orifice, 1800 grains.
seed: 1
materials:
  glass_soft:
    density_kgpm3: 2500.0
    youngs_modulus_pa: 5.0e+6
    poisson_ratio: 0.3
    restitution: 0.5
    friction: 0.5
psd:
  kind: multimodal
  diameters_m: [3.0e-3, 5.0e-3]
  mass_fractions: [50, 50]
  relative_std: 0.03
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
