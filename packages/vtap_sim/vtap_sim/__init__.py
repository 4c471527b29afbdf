"""The simulation: one vtap_engine World built from a scenario, stepped in sim time, and its ROS 2 node.

    world_builder    scenario -> World (materials, cylinder, sampled and placed fill, dt)
    plate_commands   the simulation's side of the plate command protocol (PlateTrajectory chunks), no ROS
    experiment       headless pour / settle / tap / measure on top of both, no ROS
    ros_conversions  BedState -> PackingMetrics, particles -> PointCloud2, ... (the node's message mapping)
    simulation_node  the vtap_sim node
"""
