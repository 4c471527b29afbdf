# Parameters of the Foxglove WebSocket bridge (vtap_bridge). Start it with `vtap bridge` (options override these) or
#   vtap node bridge --ros-args --params-file msgs_config/params/vtap_bridge.yaml
# Units are SI; ranges are enforced by the node's parameter descriptors. All are read-only (set at start).
vtap_bridge:
  ros__parameters:
    host: 127.0.0.1                # this machine only; another address exposes the experiment, unauthenticated
    port: 8765                     # TCP port [0, 65535], 0 = any free port (the node logs the one it got)
    topics: ["/clock", "/diagnostics", "/vtap/particles", "/vtap/packing_metrics", "/vtap/tap_report",
             "/vtap/container_pose", "/vtap/run_taps/_action/feedback"]   # offered once each has a publisher
    large_topics: ["/vtap/particles"]  # rate-limited per client, newest message wins
    large_topic_max_rate_hz: 5.0   # per client [0.1, 100]
    clock_max_rate_hz: 20.0        # /clock per client [0.1, 1000]
    client_backlog_messages: 256   # buffered per client by the server, oldest dropped [4, 100000]
    queue_depth: 10                # ROS subscription depth of the small topics (large ones keep 1) [1, 10000]
    discovery_period_s: 0.2        # graph polling [0.02, 10]
    diagnostics_period_s: 1.0      # the bridge's status on /diagnostics [0.1, 60]
