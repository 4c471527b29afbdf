# QoS choices of the vtap topics (loaded by the nodes; documented here so that subscribers can match them).
# reliability: reliable | best_effort; durability: volatile | transient_local; history depth = keep-last N.
clock:                 # /clock — compatible with the best-effort clock subscriptions of rclpy/rclcpp time sources
  reliability: best_effort
  durability: volatile
  depth: 1
particles:             # /vtap/particles (sensor_msgs/PointCloud2) — large; a late sample is worth less than the next
  reliability: reliable
  durability: volatile
  depth: 2
packing_metrics:       # /vtap/packing_metrics — every sample counts (recorded, plotted per tap)
  reliability: reliable
  durability: volatile
  depth: 100
tap_report:            # /vtap/tap_report — the latest report stays available to late joiners (dashboards)
  reliability: reliable
  durability: transient_local
  depth: 1
container_pose:        # /vtap/container_pose — the plate height, follows /clock
  reliability: reliable
  durability: volatile
  depth: 10
plate_command:         # /vtap/plate_trajectory — commands sent ahead of time: none may be lost; volatile, so a restarted
  reliability: reliable  # simulation never replays an old program (the tapper waits for a matched subscriber)
  durability: volatile
  depth: 100
diagnostics:           # /diagnostics — the ROS convention
  reliability: reliable
  durability: volatile
  depth: 10
