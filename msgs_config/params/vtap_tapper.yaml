# Parameters of the virtual tapper node (vtap_tapper), the machine's drive.
#   vtap node tapper --ros-args --params-file msgs_config/params/vtap_tapper.yaml
vtap_tapper:
  ros__parameters:
    use_sim_time: true             # tap programs are stamped in sim time from /clock
    default_profile: paper_3mm_4hz # paper_3mm_4hz | usp616_method2_low_drop | usp616_method1_high_drop | custom
    command_horizon_s: 0.5         # how far ahead of sim time the plate trajectory is sent [0.05, 10]
    settle_after_tap_s: 0.0        # extra rest after each tap's impact before the reading, 0 = the profile's dwell
