<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>vtap_bringup</name>
  <version>0.1.0</version>
  <description>The vtap command line: start the node set, run and inspect experiments, check the installation.</description>
  <maintainer email="vtap@example.org">vtap developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>vtap_interfaces</exec_depend>
  <!-- headless_run drives these directly; vtap_validate and vtap_sweep (the validate and sweep commands) depend on this package -->
  <exec_depend>vtap_scenario</exec_depend>
  <exec_depend>vtap_sim</exec_depend>
  <exec_depend>vtap_tapper</exec_depend>
  <exec_depend>vtap_hourglass</exec_depend>
  <exec_depend>vtap_ros_util</exec_depend>  <!-- doctor reports the nodes' Fast DDS profiles file -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
