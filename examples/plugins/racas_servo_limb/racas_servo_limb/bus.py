"""A fake servo-board bus with the shape of a lab's own SDK: boards by id, positions, a command log."""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field

from racas_servo_limb.scene import LimbScene


class ServoBusError(Exception):
    """The bus refused a command (unknown board or channel, position out of the servo's range)."""


@dataclass
class BusCommand:
    """One ``set_position`` as the bus received it."""

    t: float
    board: int
    channel: int
    position: int


@dataclass
class FakeServoBus:
    """Servo boards addressed by id, each with ``channels`` servos taking pulse widths in
    [``min_pulse``, ``max_pulse``] microseconds; every command is logged.

    A real SDK would talk to hardware (serial, I2C, CAN); the adapter only needs
    ``boards()``, ``set_position``, ``read_position`` and ``close``. The fake also carries a
    ``scene`` that draws the limb's camera images from the servo positions.
    """

    board_ids: tuple[int, ...] = (1, 2)
    channels: int = 16
    min_pulse: int = 500
    max_pulse: int = 2500
    centre: int = 1500
    scene: LimbScene = field(default_factory=LimbScene)
    log: list[BusCommand] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._positions = {(b, c): self.centre for b in self.board_ids for c in range(self.channels)}
        self._lock = threading.Lock()
        self.closed = False

    def boards(self) -> list[int]:
        return list(self.board_ids)

    def _key(self, board: int, channel: int) -> tuple[int, int]:
        if self.closed:
            raise ServoBusError("the bus is closed")
        if board not in self.board_ids:
            raise ServoBusError(f"no servo board with id {board}; boards on the bus: {list(self.board_ids)}")
        if not 0 <= channel < self.channels:
            raise ServoBusError(f"board {board} has channels 0..{self.channels - 1}, not {channel}")
        return board, channel

    def set_position(self, board: int, channel: int, position: int) -> None:
        key = self._key(board, channel)
        if not self.min_pulse <= position <= self.max_pulse:
            raise ServoBusError(f"position {position} outside {self.min_pulse}..{self.max_pulse}")
        with self._lock:
            self._positions[key] = int(position)
            self.log.append(BusCommand(time.monotonic(), board, channel, int(position)))

    def read_position(self, board: int, channel: int) -> int:
        key = self._key(board, channel)
        with self._lock:
            return self._positions[key]

    def close(self) -> None:
        self.closed = True
