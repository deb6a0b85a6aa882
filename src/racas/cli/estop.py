"""The e-stop latch across processes: running episodes register here; ``racas stop`` halts them.

Each ``racas run`` writes ``<state dir>/<pid>`` while it runs (state dir: ``$RACAS_STATE_DIR``
or ``~/.racas/active``). ``racas stop`` sends SIGINT to each, which stops the robot first and
then closes the run record, exactly as Ctrl-C does. SIGTERM is treated the same way.
"""

from __future__ import annotations

import contextlib
import os
import signal
from collections.abc import Iterator
from pathlib import Path


def state_dir() -> Path:
    return Path(os.environ.get("RACAS_STATE_DIR") or Path.home() / ".racas" / "active")


@contextlib.contextmanager
def registered(label: str) -> Iterator[Path]:
    """Register this process as a running episode; SIGTERM behaves like Ctrl-C."""
    folder = state_dir()
    folder.mkdir(parents=True, exist_ok=True)
    marker = folder / str(os.getpid())
    marker.write_text(label + "\n", encoding="utf-8")
    previous = signal.signal(signal.SIGTERM, lambda *_: signal.raise_signal(signal.SIGINT))
    try:
        yield marker
    finally:
        signal.signal(signal.SIGTERM, previous)
        marker.unlink(missing_ok=True)


def stop_all() -> list[tuple[int, str]]:
    """Send SIGINT to every registered run; returns (pid, label) of those signalled."""
    stopped = []
    folder = state_dir()
    for marker in sorted(folder.glob("*")) if folder.is_dir() else []:
        if not marker.name.isdigit():
            continue
        pid = int(marker.name)
        try:
            os.kill(pid, signal.SIGINT)
            stopped.append((pid, marker.read_text(encoding="utf-8").strip()))
        except ProcessLookupError:  # a run that died without cleaning up
            marker.unlink(missing_ok=True)
    return stopped
