"""MAVLink robots (ArduSub / BlueROV2): MANUAL_CONTROL actions, telemetry proprioception, video cameras."""

from racas.robots.mavlink.adapter import MavlinkRobot
from racas.robots.mavlink.settings import ControlMapping, MavlinkSettings

__all__ = ["ControlMapping", "MavlinkRobot", "MavlinkSettings"]
