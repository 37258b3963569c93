"""The ARGoS foot-bot's numbers (SI). Shared by the simulator (body, sensors) and the controller (kinematics)."""
import math

RADIUS = 0.085036758          # body radius [m] (ARGoS foot-bot)
WHEEL_SEPARATION = 0.14       # distance between the wheels [m]
MASS = 1.6                    # [kg]
MAX_FORCE = 15.0              # dynamics2d: bound of the linear velocity constraint [N]
MAX_TORQUE = 150.0            # dynamics2d: bound of the angular velocity constraint [N m]
MAX_WHEEL_SPEED = 0.30        # wheel speed limit [m/s] (30 cm/s)

PROXIMITY_COUNT = 24
PROXIMITY_RANGE = 0.1         # from the body rim [m]
CONTACT_TOLERANCE = 0.02      # rim-to-payload distance that still counts as carrying (gripper reach) [m]
# ray i points at PROXIMITY_ANGLES[i] in base_link (0 = front, counter-clockwise positive)
PROXIMITY_ANGLES = tuple(math.pi / 24 + i * math.pi / 12 for i in range(PROXIMITY_COUNT))

RAB_RANGE = 3.0               # range-and-bearing sensor range [m]
RAB_DATA_SIZE = 64            # bytes a robot may broadcast per tick


def proximity_reading(distance: float) -> float:
    """ARGoS foot-bot proximity reading for an obstacle ``distance`` m from the rim (scalar form)."""
    if distance < 0.009889556:
        return 1.0
    return 0.0100527 / (distance + 0.000163144)


def proximity_distance(reading: float) -> float:
    """Inverse of :func:`proximity_reading` on (0, 1): the distance [m] that gives ``reading``."""
    if reading >= 1.0:
        return 0.0
    if reading <= 0.0:
        return math.inf
    return 0.0100527 / reading - 0.000163144


def wheels_to_twist(left: float, right: float) -> tuple[float, float]:
    """Wheel speeds [m/s] -> (linear [m/s], angular [rad/s]) of a differential drive."""
    return 0.5 * (left + right), (right - left) / WHEEL_SEPARATION


def twist_to_wheels(linear: float, angular: float) -> tuple[float, float]:
    """(linear [m/s], angular [rad/s]) -> wheel speeds (left, right) [m/s]."""
    half = 0.5 * angular * WHEEL_SEPARATION
    return linear - half, linear + half


def clamp_wheels(left: float, right: float, limit: float = MAX_WHEEL_SPEED) -> tuple[float, float]:
    """Scale both wheel speeds down together so neither exceeds ``limit`` (keeps the turning radius)."""
    m = max(abs(left), abs(right))
    if m > limit > 0:
        k = limit / m
        return left * k, right * k
    return left, right
