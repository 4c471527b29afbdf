<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>vtap_hourglass</name>
  <version>0.1.0</version>
  <description>Hourglass flow: fill, open, discharge and turn over a glass of engine cones; mass flow rate, clog events, Beverloo fit and clogging probability (no ROS).</description>
  <maintainer email="vtap@example.org">vtap developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>vtap_scenario</exec_depend>
  <exec_depend>vtap_sim</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- vtap_hourglass.validation (the hourglass checks of `vtap validate`) imports vtap_validate, which loads it only
       when both are installed: an optional plugin, so vtap_validate is not a dependency of the hourglass workflow -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
