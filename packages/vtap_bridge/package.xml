<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>vtap_bridge</name>
  <version>0.1.0</version>
  <description>Live dashboards: the vtap topics on the Foxglove WebSocket protocol (foxglove-sdk), CDR with ros2msg schemas, large topics rate-limited per client.</description>
  <maintainer email="vtap@example.org">vtap developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>vtap_ros_util</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>vtap_recorder</exec_depend>
  <exec_depend>vtap_interfaces</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
