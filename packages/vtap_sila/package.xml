<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>vtap_sila</name>
  <version>0.1.0</version>
  <description>The virtual tester as a SiLA 2 instrument: feature TappedDensityTester (RunTapTest, CancelTapTest, TesterState, LastReport) over the node set's public ROS interfaces.</description>
  <maintainer email="vtap@example.org">vtap developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>vtap_bringup</exec_depend>
  <exec_depend>vtap_scenario</exec_depend>
  <exec_depend>vtap_interfaces</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
