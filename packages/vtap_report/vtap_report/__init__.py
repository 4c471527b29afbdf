"""vtap_report: replay a recorded experiment into rerun and write the report a person reads.

    bag_reader      a rosbag2 MCAP bag (directory or .mcap) -> decoded messages in log-time order (no rclpy)
    pointcloud      sensor_msgs/PointCloud2 -> numpy arrays by field name
    scenario_info   the scenario text stored in the bag (metadata/attachment) -> the container's dimensions
    colouring       grain colours by species, speed or mobility (the paper's moving-among-immobile grains)
    rerun_export    bag -> rerun recording (.rrd, viewer): grains, moving container, series, layer profile
"""
