<?xml version="1.0"?>
<package format="3">
  <name>swarm_core</name>
  <version>0.1.0</version>
  <description>Pure shared code: payload shapes, support-polygon metrics, load shares, foot-bot constants, units</description>
  <maintainer email="maintainers@swarm.invalid">swarm maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>python3-numpy</exec_depend>
  <export><build_type>ament_python</build_type></export>
</package>
