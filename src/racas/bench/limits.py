"""A cap on concurrent model calls across a bench's worker processes.

Local executor: one ``multiprocessing`` semaphore, created by the driver and inherited by
every worker, so ``--max-model-calls N`` bounds the calls in flight on the whole machine.
Ray executor: the semaphore cannot cross machines, so the cap applies per worker process
(each episode's own concurrent Monitors); bound the cluster-wide total with ``--jobs``.
Oracle perception makes no model call and is never counted.
"""

from __future__ import annotations

import asyncio
import contextlib
import ctypes
import signal
import sys
from typing import Any

from racas.models.base import ModelProvider, ModelReply

_SEMAPHORE: Any = None  # a multiprocessing semaphore or an int (per-process cap), set per worker
_LOCAL: asyncio.Semaphore | None = None


def init_worker(semaphore: Any = None) -> None:
    """Process-pool initializer: keep the shared semaphore; die with the driver (Linux)."""
    global _SEMAPHORE
    _SEMAPHORE = semaphore
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the driver's to handle
    signal.signal(signal.SIGTERM, _interrupt)  # the driver went: stop the robot, close the record


def _interrupt(signum, frame) -> None:
    signal.alarm(5)  # SIGALRM's default action ends the process if the unwinding gets stuck
    raise KeyboardInterrupt


def set_limit(limit: Any) -> None:
    """Per-process cap (Ray workers): an int, or None for no cap."""
    global _SEMAPHORE, _LOCAL
    _SEMAPHORE, _LOCAL = limit, None


class LimitedProvider(ModelProvider):
    """Wraps a provider so each ``complete`` holds one slot of the bench's call cap."""

    def __init__(self, inner: ModelProvider):
        super().__init__(inner.spec)
        self.inner = inner

    async def complete(self, messages, *, schema=None, schema_name="reply") -> ModelReply:
        global _LOCAL
        if isinstance(_SEMAPHORE, int):
            _LOCAL = _LOCAL or asyncio.Semaphore(_SEMAPHORE)
            async with _LOCAL:
                return await self.inner.complete(messages, schema=schema, schema_name=schema_name)
        await asyncio.to_thread(_SEMAPHORE.acquire)
        try:
            return await self.inner.complete(messages, schema=schema, schema_name=schema_name)
        finally:
            _SEMAPHORE.release()

    async def aclose(self) -> None:
        await self.inner.aclose()

    def __getattr__(self, name: str) -> Any:  # e.g. a provider's own attributes read by the loop
        return getattr(self.inner, name)


def limit_providers(providers: dict[str, ModelProvider]) -> dict[str, ModelProvider]:
    """The same providers, wrapped when a cap is set (shared instances stay shared)."""
    global _LOCAL
    if _SEMAPHORE is None:
        return providers
    _LOCAL = None  # an asyncio semaphore belongs to one event loop: one per episode
    wrapped: dict[int, ModelProvider] = {}
    out = {}
    for role, provider in providers.items():
        if provider.spec.provider == "oracle":
            out[role] = provider
            continue
        out[role] = wrapped.setdefault(id(provider), LimitedProvider(provider))
    return out
