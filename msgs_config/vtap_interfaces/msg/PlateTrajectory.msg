# One chunk of container (plate) motion, the tapper's command to the simulation. Everything is in SIM time, so the
# physics never depends on when a message arrives (see vtap_sim's README, "The plate command protocol").
#
# The simulation never steps past horizon_s while a program is active: it waits there for the next chunk (or for
# final). It installs a chunk's knots only when its own time reaches the previous chunk's horizon (the first chunk:
# at once, at the idle time the program starts from), so the same chunks give the same physics whatever the load.

# header.stamp: the sim time when the chunk was sent (informational only); frame_id: the container frame.
std_msgs/Header header

# One RunTaps program; every chunk of it carries the same id.
string program_id

# 0, 1, 2, ... in order; chunk k + 1 starts exactly where chunk k ends (t_s[0] == the previous horizon_s).
uint32 chunk_index

# Cubic Hermite knots of the container's offset along z above its rest level: time [s, sim time], position [m] and
# velocity [m/s]; t_s strictly increasing, the first and the last knot at rest. Empty only in a final-only message.
float64[] t_s
float64[] z_m
float64[] vz_mps

# The simulation may step up to here [s, sim time]; equal to t_s[-1] for a chunk with knots.
float64 horizon_s

# The readings to take in this chunk: cumulative tap counts (0 = the untapped bed) and the sim times [s] at which
# the bed is measured; the simulation publishes a PackingMetrics with header.stamp = that time and tap_index = that
# count when its time reaches it.
uint32[] reading_tap_index
float64[] reading_t_s

# True: no chunk follows. After reaching horizon_s the container holds at rest and the program ends. A final message
# without knots ends the program at the horizon already commanded (that is how a cancelled program stops).
bool final
