"""ROS plumbing the vtap nodes share (no physics, no experiment logic): parameters.py declares parameters with their
allowed ranges, node_process.py runs a node's process from rclpy.init to shutdown, service_profile.py makes the
responses of its services wait for the client's side of discovery."""
