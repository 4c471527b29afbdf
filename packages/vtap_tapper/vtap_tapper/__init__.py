"""The virtual tapper: the machine's kinematics and its tap program, in pure Python, and the ROS node on top.

    tap_profiles   presets / custom cam cycles -> container-motion knots (t_s, z_m, vz_mps) in sim time
    hermite        the engine's knot interpolation, in numpy (tests, plots)
    tap_program    schedule of readings + pharmacopoeia extension rule, as a state machine
    plate_plan     a program step as PlateTrajectory chunks (whole taps, a reading after every tap, the rest
                   before the step's own reading)
    goal           a RunTaps goal validated (errors name the goal field)
    tap_report     bulk / tapped density, Hausner ratio, Carr index, USP <1174> flow character
    tapper_node    the vtap_tapper node: the RunTaps action (see vtap_sim's README for the plate protocol)
"""
