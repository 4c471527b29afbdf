# Parameters of the simulation node (vtap_sim). Start it with:
#   vtap node sim --ros-args --params-file msgs_config/params/vtap_sim.yaml
# Units are SI; ranges are enforced by the node's parameter descriptors.
vtap_sim:
  ros__parameters:
    use_sim_time: false            # the simulation is the clock: it publishes /clock itself
    scenario_path: ""              # scenario YAML to load at start-up ("" = wait for LoadScenario)
    threads: 1                     # engine threads, 0 = all cores; results do not depend on it (1: robust on a shared machine)
    batch_steps: 200               # engine steps per batch between ROS callbacks [1, 100000]
    real_time_factor: 0.0          # 0 = as fast as the machine allows; > 0 paces sim time to wall time
    clock_publish_period_s: 0.001  # sim-time period of /clock [1e-5, 1]
    particles_publish_period_s: 0.05   # sim-time period of the PointCloud2 of grains [1e-3, 10]
    metrics_publish_period_s: 0.05     # sim-time period of PackingMetrics (also sent after every tap) [1e-3, 10]
    diagnostics_period_s: 1.0          # wall-time period of /diagnostics [0.1, 60]
    program_timeout_s: 60.0            # wall time a tap program may leave the world waiting at its horizon [1, 3600]
    # particles/metrics periods are defaults: a loaded scenario's outputs section overrides them
