# Parameters of the recorder node (vtap_recorder): rosbag2-layout bags (metadata.yaml + MCAP, zstd chunks).
#   vtap node recorder --ros-args --params-file msgs_config/params/vtap_recorder.yaml
vtap_recorder:
  ros__parameters:
    output_dir: runs               # one bag per run, named by run id
    include_topics: [".*"]         # regular expressions on topic names
    exclude_topics: []
    max_bag_size_bytes: 0          # 0 = no limit; above it the bag is split
    max_bag_duration_s: 0.0        # 0 = no limit
    chunk_size_bytes: 4194304      # MCAP chunk size; a killed recorder loses at most the open chunk
