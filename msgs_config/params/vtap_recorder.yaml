# Parameters of the recorder node (vtap_recorder): rosbag2-layout bags (metadata.yaml + MCAP, ros2 profile, zstd chunks).
#   vtap node recorder --ros-args --params-file msgs_config/params/vtap_recorder.yaml
# `vtap up` / `vtap run` start it with autostart:=false and call vtap/recorder/start with the run id and scenario.
# Units are SI; ranges are enforced by the node's parameter descriptors.
vtap_recorder:
  ros__parameters:
    output_dir: runs               # bags go in <output_dir>/<bag name>/ (a start request may name another directory)
    bag_name: ""                   # bag of the autostart recording; "" = vtap_<yyyymmdd-hhmmss>
    autostart: true                # record from start-up; false = wait for vtap/recorder/start
    include_topics: ["/clock", "/diagnostics", "/rosout", "/vtap/.*"]   # regexes (full match); /vtap/.* includes
                                   # the action feedback/status topics (/vtap/run_taps/_action/feedback, ...)
    exclude_topics: [""]           # regexes never recorded ("" matches nothing)
    max_bag_size_bytes: 0          # split into a new MCAP file above this size [0, 2^50], 0 = no limit
    max_bag_duration_s: 0.0        # split after this long (receive time) [0, 1e7], 0 = no limit
    chunk_size_bytes: 1048576      # MCAP chunk size (uncompressed) [4096, 2^30]
    flush_period_s: 1.0            # the open chunk is written out this often [0.05, 60]: a SIGKILL loses at most this
    compression: zstd              # zstd | lz4 | none
    discovery_period_s: 0.2        # graph polling for new topics [0.02, 10]
    queue_depth: 1000              # history depth of each subscription [1, 100000]
    stop_drain_s: 0.3              # on stop, messages in flight are taken until none came for this long [0, 5]
    stop_drain_max_s: 10.0         # ... but the bag is closed after this long at the latest [0, 600]
