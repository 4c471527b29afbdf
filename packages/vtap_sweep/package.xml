<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>vtap_sweep</name>
  <version>0.1.0</version>
  <description>Experiment sweeps (blends, seeds, tap intensity) run as independent headless tap tests on Dask distributed, resumable, collected into one tidy table with plots.</description>
  <maintainer email="vtap@example.org">vtap developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>vtap_scenario</exec_depend>
  <exec_depend>vtap_bringup</exec_depend>
  <exec_depend>vtap_hourglass</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
