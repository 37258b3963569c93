"""Unit conversions at the ARGoS boundary. The project works in SI (m, rad, s); ARGoS quotes wheel speeds in cm/s."""


def cm_s_to_m_s(speed_cm_s: float) -> float:
    """ARGoS wheel speed [cm/s] -> SI [m/s]."""
    return speed_cm_s * 0.01


def m_s_to_cm_s(speed_m_s: float) -> float:
    """SI wheel speed [m/s] -> ARGoS [cm/s]."""
    return speed_m_s * 100.0


def stamp_to_s(sec: int, nanosec: int) -> float:
    """builtin_interfaces/Time fields -> seconds."""
    return sec + nanosec * 1e-9


def s_to_stamp(t: float) -> tuple[int, int]:
    """Seconds -> (sec, nanosec), rounded to the nanosecond so ticks map to exact stamps."""
    ns = int(round(t * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000
