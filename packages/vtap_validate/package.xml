<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>vtap_validate</name>
  <version>0.1.0</version>
  <description>Scientific validation of vtap: checks of headless runs of the validation scenarios against published results, with plots and docs/validation.md.</description>
  <maintainer email="vtap@example.org">vtap developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>vtap_bringup</exec_depend>
  <exec_depend>vtap_report</exec_depend>
  <exec_depend>vtap_scenario</exec_depend>
  <exec_depend>vtap_sim</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
