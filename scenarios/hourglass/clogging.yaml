# hourglass/clogging — clogging probability vs D0/d over seeds: `vtap hourglass scenarios/hourglass/clogging.yaml --seeds 8`.
#
# What it shows: the fraction of runs whose orifice jams for good (no grain for 0.1 s while grains remain above, not
# resumed within 0.3 s; without vibration a jammed arch stays) within 1 s of opening, with its 95 % Wilson
# interval per D0/d. Expected: high below D0/d ~ 4-5, rare above (Zuriguel et al. 2005: the mean avalanche size
# diverges near D0/d = 4.9 in 3-D). The probability depends on how much is allowed to pass (here at most 1 s
# of flow, at most the 600-grain fill): a longer run clogs more often.
# The criteria: 0.1 s is 3.5 times the 29 ms a grain takes to fall its own diameter from rest, so a pause that long
# is no gap between grains; the 1 s window is more than three times the 0.3 s a clog needs to count, so a jam that
# forms in the first ~0.7 s is seen to last. (Until session 5 this file watched 0.5 s with 0.2 s / 0.4 s criteria:
# a jam forming after ~0.1 s could not be confirmed; scenarios/sweeps/hourglass_clogging.yaml measured the effect
# with such a window: half its D0/d = 2.5 runs still trickled at the end and counted as not clogged, docs/sweeps.md.)
# Materials, grains and glass as in orifice_sweep.yaml (4 mm glass beads, E softened to 5 MPa for an ~8 us step;
# mu = 0.5, e = 0.5, Hertz-Mindlin; a 48 mm glass with 60 deg cones), whose header explains the choices.
# Scaling: 600 grains per run (a bed ~0.4 cylinder diameters deep: Janssen screening is incomplete, which matters
# little for whether an arch forms at the orifice). Measured 2026-12-23 (2 shared cores, one thread per run, two
# runs side by side): 17-65 s per run beside two single-thread pours, 103-329 s beside a tapping batch; D0/d = 3
# jams early, 4 and 5 run about 1 s, 6 empties in 0.6 s. `vtap validate` runs 8 seeds (quick; fewer cannot resolve
# the check while D0/d = 4 keeps flowing, see vtap_hourglass.validation) or 20 (full). Results: docs/hourglass.md.
name: clogging
description: Clogging probability over seeds, D0/d = 3-6, 600 grains of 4 mm glass, at most 1 s of flow per run.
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
  count: 600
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
    no_flow_time_s: 0.1
    give_up_after_s: 0.3
  orifice_sweep: [3, 4, 5, 6]
time_step:
  critical_fraction: 1.0
