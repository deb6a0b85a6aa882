"""The generic MuJoCo adapter (``type: mujoco``): any MJCF world, robot declared in files."""

from racas.robots.mujoco.adapter import MujocoRobot
from racas.robots.mujoco.settings import MujocoSettings

__all__ = ["MujocoRobot", "MujocoSettings"]
