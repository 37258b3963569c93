<?xml version="1.0"?>
<package format="3">
  <name>swarm_agent</name>
  <version>0.1.0</version>
  <description>Decentralized artificial-potential controller of one foot-bot, with its ROS 2 node</description>
  <maintainer email="maintainers@swarm.invalid">swarm maintainers</maintainer>
  <license>Apache-2.0</license>
  <depend>rclpy</depend>
  <depend>swarm_msgs</depend>
  <depend>swarm_core</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>nav_msgs</depend>
  <exec_depend>python3-numpy</exec_depend>
  <export><build_type>ament_python</build_type></export>
</package>
