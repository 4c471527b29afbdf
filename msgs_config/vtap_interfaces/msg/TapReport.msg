# The report a tapped-density tester prints at the end of a test (USP <616> / Ph. Eur. 2.9.34 quantities).
# Volumes are in m^3 (1 mL = 1e-6 m^3); densities in kg/m^3 (1 g/mL = 1000 kg/m^3).

# header.stamp is the sim time at which the test ended.
std_msgs/Header header

# Tap program: preset name (e.g. usp616_method2_low_drop), drop height [m] and set speed [taps/min].
string method
float64 drop_height_m
float64 set_speed_taps_per_min

# Taps applied in total, including any extension by the pharmacopoeia rule.
uint32 total_taps

# Sample mass [kg].
float64 sample_mass_kg

# Unsettled apparent volume V0 before the first tap and final tapped volume Vf [m^3].
float64 initial_volume_m3
float64 final_volume_m3

# Bulk density m/V0 and tapped density m/Vf [kg/m^3].
float64 bulk_density_kgpm3
float64 tapped_density_kgpm3

# Hausner ratio V0/Vf [1] and compressibility (Carr) index 100 (V0 - Vf)/V0 [%].
float64 hausner_ratio
float64 compressibility_index_percent

# Flow character from the USP <1174> scale: excellent, good, fair, passable, poor, very poor, very, very poor.
string flowability_class

# Volume readings [m^3] after the cumulative tap counts of the schedule (e.g. 10, 500, 1250).
uint32[] reading_taps
float64[] reading_volumes_m3

# The same state as solid fractions [1], which only a simulation can report.
float64 bulk_packing_fraction
float64 tapped_packing_fraction
