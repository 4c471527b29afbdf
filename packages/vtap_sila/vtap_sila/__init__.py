"""vtap_sila: the virtual tester as a SiLA 2 instrument (feature TappedDensityTester) over its ROS interfaces."""
