"""Robot adapters: the contract, the registry and camera preprocessing."""

from __future__ import annotations

from racas.config.loading import parse
from racas.config.profile import RobotProfile
from racas.registry import Registry
from racas.robots.base import ActionCall, ActionResult, Frame, RobotAdapter

adapters = Registry(
    "Adapter",
    "racas.robots",
    {
        "fake": "racas.robots.fake:FakeRobot",
        "mujoco": "racas.robots.mujoco:MujocoRobot",
        "gymnasium": "racas.robots.gymnasium_adapter:GymnasiumRobot",
        "ros2": "racas.robots.ros2:Ros2Robot",
        "mavlink": "racas.robots.mavlink:MavlinkRobot",
    },
)


def create_adapter(profile: RobotProfile) -> RobotAdapter:
    """Build the adapter the profile names, with its settings validated."""
    where = str(profile.root / "profile.yaml")
    cls = adapters.get(profile.adapter.type, where)
    settings = parse(cls.Settings, profile.adapter.options, where, prefix="adapter")
    return cls(profile, settings)


__all__ = ["ActionCall", "ActionResult", "Frame", "RobotAdapter", "adapters", "create_adapter"]
