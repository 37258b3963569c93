"""A controller of your own for one robot, with standard messages only (sensor_msgs, geometry_msgs).

It reads the robot's proximity ring (sensor_msgs/LaserScan) and answers every scan with one
geometry_msgs/TwistStamped on cmd_vel, stamped with the scan's stamp: in lockstep that is how the simulator knows
which tick the command answers. It drives ahead, turns away from anything within reach, and stops on request.

    swarm-launch --external fb3 ...                                   # no agent is started for fb3
    ROS_DOMAIN_ID=<the run's> python examples/scan_follower.py --ros-args -r __ns:=/fb3
"""
import math

import rclpy
from geometry_msgs.msg import TwistStamped
from rclpy.node import Node
from sensor_msgs.msg import LaserScan


class ScanFollower(Node):
    def __init__(self):
        super().__init__("scan_follower")
        self.speed = self.declare_parameter("speed", 0.1).value          # [m/s]
        self.turn = self.declare_parameter("turn_rate", 1.0).value       # [rad/s]
        self.pub = self.create_publisher(TwistStamped, "cmd_vel", 10)
        self.create_subscription(LaserScan, "proximity", self.on_scan, 10)
        self.scans = 0

    def on_scan(self, scan: LaserScan):
        cmd = TwistStamped()
        cmd.header.stamp = scan.header.stamp                             # the tick this command answers
        cmd.header.frame_id = scan.header.frame_id
        near = [(r, scan.angle_min + i * scan.angle_increment) for i, r in enumerate(scan.ranges) if math.isfinite(r)]
        if near:                                                         # turn away from the closest obstacle
            _, angle = min(near)
            cmd.twist.angular.z = -math.copysign(self.turn, math.sin(angle))
        else:
            cmd.twist.linear.x = self.speed
        self.pub.publish(cmd)
        self.scans += 1


def main():
    rclpy.init()
    node = ScanFollower()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


if __name__ == "__main__":
    main()
