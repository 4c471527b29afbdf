# The packing state of the bed at one instant, as the simulation measures it.
# Volumes come from exact sphere-slab / sphere-cylinder intersections, not from sampling.

# header.stamp is sim time (the /clock the simulation publishes); frame_id names the container frame.
std_msgs/Header header

# Taps completed when this was measured (0 = the poured, untapped bed).
uint32 tap_index

# Grains in the container and their total mass [kg].
uint32 particle_count
float64 total_mass_kg

# Solid volume fraction [1] in the bulk region: the bed minus a gap at the wall, the bottom and the free surface.
float64 bulk_packing_fraction

# Level of the free surface above the container base [m], as a person reads it on a graduated cylinder.
float64 bed_height_m

# What the instrument reports: total mass / (pi R^2 bed_height_m) [kg/m^3], and the same as a solid fraction [1].
float64 apparent_density_kgpm3
float64 apparent_packing_fraction

# Per-layer solid fraction [1] in horizontal slabs; layer_edges_m has one element more than the profile [m, container frame].
float64[] layer_edges_m
float64[] layer_packing_fraction

# Translational + rotational kinetic energy of all grains [J] and the largest grain speed [m/s].
float64 kinetic_energy_j
float64 max_speed_mps

# Mean number of sphere-sphere contacts per grain [1].
float64 mean_coordination_number
