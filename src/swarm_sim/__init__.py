"""pymunk simulator of ARGoS-style foot-bots around a payload.

Pure core (no rclpy): :mod:`.world` (physics and ground truth), :mod:`.sensors` (proximity and range-and-bearing),
:mod:`.placement` (initial poses). The ROS 2 adapter is :mod:`.node`.
"""
