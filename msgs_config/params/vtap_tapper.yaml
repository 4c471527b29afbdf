# Parameters of the virtual tapper node (vtap_tapper), the machine's drive.
#   vtap node tapper --ros-args --params-file msgs_config/params/vtap_tapper.yaml
vtap_tapper:
  ros__parameters:
    use_sim_time: true             # tap programs are stamped in sim time from /clock
    default_profile: paper_3mm_4hz # paper_3mm_4hz | usp616_method2_low_drop | usp616_method1_high_drop | custom
    command_horizon_s: 0.5         # how far ahead of the last reading plate motion is sent, also the chunk size [0.05, 10]
    reading_timeout_s: 120.0       # wall time to wait for the next reading before a program is aborted, per tap period of sim time between readings [1, 3600]
    clock_stable_s: 0.3            # the sim clock must stand still this long (wall) before a program starts [0.05, 10]
    gravity_mps2: 9.81             # free fall of the drop [0.1, 100]
