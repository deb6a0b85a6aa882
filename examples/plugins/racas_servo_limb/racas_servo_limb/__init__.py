"""racas plugin example: a servo-driven 4-DOF limb (the paper's Alhakami et al. limb) on a servo bus."""

from racas_servo_limb.adapter import AXES, LimbSettings, ServoLimb
from racas_servo_limb.bus import BusCommand, FakeServoBus, ServoBusError

__all__ = ["AXES", "BusCommand", "FakeServoBus", "LimbSettings", "ServoBusError", "ServoLimb"]
