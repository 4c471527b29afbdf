<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>vtap_ros_util</name>
  <version>0.1.0</version>
  <description>ROS plumbing the vtap nodes share: parameter descriptors with ranges, a node's process from init to shutdown.</description>
  <maintainer email="vtap@example.org">vtap developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
