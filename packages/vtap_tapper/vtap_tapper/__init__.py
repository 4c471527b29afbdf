"""The virtual tapper: the machine's kinematics and its tap program, in pure Python (the ROS node builds on these).

    tap_profiles   presets / custom cam cycles -> container-motion knots (t_s, z_m, vz_mps) in sim time
    hermite        the engine's knot interpolation, in numpy (tests, plots)
    tap_program    schedule of readings + pharmacopoeia extension rule, as a state machine
"""
