"""The world's settings (pure, no physics engine): every physical and sensor setting of the simulator, each a ROS
parameter of the simulator node of the same name (swarm_sim.parameters)."""
from __future__ import annotations

from dataclasses import dataclass, field, make_dataclass

from swarm_core import footbot
from swarm_core import sensors as sensor_units
from swarm_core.parameters import P


class ConfigError(ValueError):
    """A world configuration that cannot be simulated."""


GRAVITY = 9.81               # [m/s^2]
PAYLOAD_DENSITY = 40.0       # [kg/m^2] default payload mass per area (the cross: 0.51 m^2, 20.4 kg)
GROUND_FRICTION = 1.0        # default Coulomb coefficient payload-ground (the cross: 200 N > 10 foot-bots x 15 N)


@dataclass
class PhysicsConfig:
    """The physical settings; :class:`WorldConfig` adds every sensor unit's settings (:mod:`swarm_core.sensors`)."""
    period: float = 0.1                  # control period [s]: one tick (10 Hz, like the ARGoS examples)
    substeps: int = P(10, "physics steps per tick")
    payload_mass: float = P(float("nan"), "payload mass [kg]; NaN = its area times payload_density")
    payload_density: float = P(PAYLOAD_DENSITY, "payload mass per area [kg/m^2] when payload_mass is NaN (40: the "
                                                "presets weigh 20-31 kg)")
    ground_friction: float = P(GROUND_FRICTION, "Coulomb friction coefficient between the payload and the ground")
    payload_friction_force: float = P(float("nan"), "ground friction bound on the payload [N]; NaN = "
                                                    "ground_friction x mass x g")
    payload_friction_torque: float = P(float("nan"), "ground friction torque bound on the payload [N m]; NaN = "
                                                     "ground_friction x mass x g x the mean distance of its area "
                                                     "from the CoM (a plate pressing evenly on the ground)")
    friction_points: int = P(0, "0: the payload's ground friction is one pivot and one gear joint at the CoM (static "
                                "bounds, force and torque apart); N > 0: the payload's area as about N points, each "
                                "resisting its own sliding with its share of the friction bound (a plate's Coulomb "
                                "friction, translation and rotation coupled; transport runs)")
    robot_surface_friction: float = P(0.2, "pymunk friction coefficient of robot shapes (pairs multiply)")
    payload_surface_friction: float = P(0.2, "pymunk friction coefficient of the payload's shapes")
    max_force: float = P(footbot.MAX_FORCE, "largest force a foot-bot's drive exerts [N]")
    max_torque: float = P(footbot.MAX_TORQUE, "largest torque a foot-bot's drive exerts [N m]")
    max_wheel_speed: float = P(footbot.MAX_WHEEL_SPEED, "wheel speed limit [m/s]")
    contact_tolerance: float = P(footbot.CONTACT_TOLERANCE,
                                 "rim-to-payload distance that still counts as carrying (gripper reach) [m]")
    collision_slop: float = P(0.001, "pymunk collision slop [m] (its default 0.1 is 10 cm in metre units)")
    seed: int = 0


# Every physical and sensor setting; the simulator node exposes each as a ROS parameter of the same name.
WorldConfig = make_dataclass(
    "WorldConfig", [(k, type(d), field(default=d, metadata={"description": doc}))
                    for k, (d, doc) in sensor_units.settings().items()], bases=(PhysicsConfig,))
WorldConfig.__module__ = __name__
WorldConfig.__doc__ = "Every physical (PhysicsConfig) and sensor (swarm_core.sensors units) setting of the world."
