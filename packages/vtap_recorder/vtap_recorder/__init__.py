"""vtap_recorder: rosbag2-format recording (metadata.yaml + MCAP) and playback of vtap experiments."""
