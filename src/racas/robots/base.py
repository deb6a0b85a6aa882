"""The adapter contract every robot implements, and the data it exchanges with the loop."""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

from pydantic import BaseModel, ConfigDict

if TYPE_CHECKING:
    from PIL import Image

    from racas.config.profile import ActionDef, CameraDef, RobotProfile


@dataclass
class Frame:
    """One camera image. ``meta`` carries adapter extras, e.g. simulator ground truth for the
    oracle monitor (``meta["ground_truth"]``); it never reaches a real model."""

    camera: str
    image: Image.Image
    timestamp: float = field(default_factory=time.time)
    meta: dict[str, Any] = field(default_factory=dict)


@dataclass
class ActionCall:
    """An action by name with its parameters (validated against the definitions)."""

    name: str
    parameters: dict[str, Any] = field(default_factory=dict)

    def text(self) -> str:
        if not self.parameters:
            return self.name
        args = ", ".join(f"{k}={v}" for k, v in self.parameters.items())
        return f"{self.name}({args})"


@dataclass
class ActionResult:
    """What the adapter really did: the action as sent after clipping, and how it went."""

    sent: ActionCall
    success: bool
    duration_s: float = 0.0
    error: str | None = None
    note: str = ""  # human-readable detail, e.g. "moved 0.97 m" or "refused: joint at limit"

    def text(self) -> str:
        status = "ok" if self.success else f"FAILED: {self.error or 'unknown error'}"
        extra = f" - {self.note}" if self.note else ""
        return f"{self.sent.text()} -> {status}{extra} ({self.duration_s:.2f} s)"


class NoSettings(BaseModel):
    model_config = ConfigDict(extra="forbid")


class RobotAdapter(ABC):
    """A robot (real or simulated) as racas sees it.

    Every subclass sets:
      - ``Settings``: a pydantic model for the ``adapter:`` block of profile.yaml
        (minus ``type``/``real_hardware``); racas validates it and names the field on error.

    Life cycle: ``__init__`` (no I/O) -> ``connect()`` -> ``reset(seed)`` -> per step
    ``capture()``, ``proprioception()``, ``execute(action)``, ``check_success(check)`` ->
    ``stop()`` -> ``close()``. ``with adapter:`` connects and always stops and closes.

    Threading: ``execute`` runs in a worker thread while the Memory Curator works; the loop
    never calls two adapter methods at once, except ``stop``, which must be safe to call
    from any thread at any time (it is the e-stop).
    """

    Settings: ClassVar[type[BaseModel]] = NoSettings

    def __init__(self, profile: RobotProfile, settings: BaseModel):
        self.profile = profile
        self.settings = settings

    # -- what it can observe and do (known before connecting) --
    @property
    def cameras(self) -> list[CameraDef]:
        return self.profile.cameras

    @property
    def actions(self) -> list[ActionDef]:
        return self.profile.actions

    # -- life cycle --
    def connect(self) -> None:  # noqa: B027
        """Open links / load worlds. Raise AdapterError with the fix on failure."""

    def reset(self, seed: int) -> None:  # noqa: B027
        """Start a new episode (simulators re-randomise from ``seed``)."""

    @abstractmethod
    def capture(self) -> dict[str, Frame]:
        """One raw frame per camera name, at the camera's native resolution."""

    @abstractmethod
    def proprioception(self) -> str:
        """The proprioceptive state as text for the Controller (pose, joints, depth...)."""

    @abstractmethod
    def execute(self, action: ActionCall) -> ActionResult:
        """Carry out one validated action; return what was really sent and how it went.

        Must not raise for an action the robot refuses (e.g. past a joint limit): return
        ``success=False`` with the reason. Raise AdapterError only for link/hardware faults.
        """

    def preview(self, action: ActionCall) -> list[str]:
        """The exact messages ``execute(action)`` would send, one per line, without any I/O.

        Used by dry-run and approval modes. Adapters that speak a protocol should list the
        real messages (topic + payload, MAVLink message + fields, rate and duration).
        """
        return [action.text()]

    def check_success(self, check: dict[str, Any] | None) -> bool:
        """Whether the task's machine check holds now. Default: no automatic check."""
        return False

    def finished(self) -> str | None:
        """The environment itself ended the episode (e.g. a game is over): a text outcome."""
        return None

    @abstractmethod
    def stop(self) -> None:
        """Halt all motion now (zero velocity / neutral). Idempotent, thread-safe."""

    def close(self) -> None:  # noqa: B027
        """Release links. Idempotent."""

    def __enter__(self) -> RobotAdapter:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        try:
            self.stop()
        finally:
            self.close()
