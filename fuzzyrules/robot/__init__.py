"""Khepera II robot model: unicycle kinematics, obstacle worlds with ray casting, and the IR sensor ring.

Stands on numpy and `_jit` (the ray casting and sensor kernels are jitted when numba is there)."""

from fuzzyrules.robot.kinematics import (
    RobotParams, f, saturate_wheels, step_exact, unicycle_to_wheels, wheel_to_unicycle, wrap,
)
from fuzzyrules.robot.sensors import (
    BACK, LEFT, RIGHT, SENSOR_MOUNT, SENSOR_POINTING, Readings, SensorModel, read,
)
from fuzzyrules.robot.world import MAX_ELEMENTS, World, Worlds, clearance, ray_cast

__all__ = [
    "BACK", "LEFT", "MAX_ELEMENTS", "RIGHT", "SENSOR_MOUNT", "SENSOR_POINTING", "Readings", "RobotParams",
    "SensorModel", "World", "Worlds", "clearance", "f", "ray_cast", "read", "saturate_wheels", "step_exact",
    "unicycle_to_wheels", "wheel_to_unicycle", "wrap",
]
