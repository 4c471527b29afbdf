<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>simulation_interfaces</name>
  <version>1.5.1</version>
  <description>The standard ROS 2 simulator interfaces (messages, services and actions), built here from the field lists of the ros-simulation/simulation_interfaces release for Jazzy (1.5.1), because the Jazzy wheels do not ship it. Names, fields, types, defaults and constants are upstream's; the comments are vtap's.</description>
  <maintainer email="vtap@example.org">vtap developers</maintainer>
  <license>Apache License 2.0</license>
  <url type="repository">https://github.com/ros-simulation/simulation_interfaces</url>
  <author email="adam.dabrowski@robotec.ai">Adam Dabrowski</author>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>

  <depend>builtin_interfaces</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>action_msgs</depend>

  <exec_depend>rosidl_default_runtime</exec_depend>

  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
