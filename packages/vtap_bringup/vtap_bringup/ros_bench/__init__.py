"""Pieces of the ROS overhead benchmark (python -m vtap_bringup.bench_ros_overhead): the shared tap phase, the bare
engine run, the node run and the subscriber process that consumes what the node publishes."""
