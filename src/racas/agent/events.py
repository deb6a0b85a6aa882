"""Hooks the loop calls as a step unfolds; the CLI's live display is one listener."""

from __future__ import annotations

from typing import Any


class EpisodeListener:
    """Override any method; each receives plain data. Listeners must not raise."""

    def on_start(self, info: dict[str, Any]) -> None: ...
    def on_phase(self, step: int, phase: str) -> None: ...
    def on_query(self, step: int, query: str) -> None: ...
    def on_observations(self, step: int, observations: list) -> None: ...
    def on_decision(self, step: int, decision: Any) -> None: ...
    def on_result(self, step: int, result: Any) -> None: ...
    def on_step(self, record: Any) -> None: ...
    def on_end(self, summary: Any) -> None: ...


class Broadcast(EpisodeListener):
    """Fans every call out to several listeners; a failing listener never stops the robot."""

    def __init__(self, listeners: list[EpisodeListener]):
        self.listeners = list(listeners)

    def __getattribute__(self, name: str) -> Any:
        if not name.startswith("on_"):
            return object.__getattribute__(self, name)

        def fan_out(*args: Any) -> None:
            for listener in object.__getattribute__(self, "listeners"):
                try:
                    getattr(listener, name)(*args)
                except Exception:  # noqa: BLE001 - a display bug must not end a run
                    pass
        return fan_out
