"""The event loop the runtime runs on: uvloop where it is installed, else asyncio's own.

The live runtime wakes up ~180 times a second (wristband reads, headset frames, step timers) and does a
little work each time, so the loop's own cost per wake-up is a visible part of its CPU share. uvloop
(libuv, a dependency on Linux and macOS) runs the same asyncio programs with a cheaper loop: over the
live serial link it took 0.6 points of one core off the 427 Hz stream (docs/runtime.md, *Figures*). The
results do not depend on the loop (the pipeline orders events by their timestamps, not by arrival).

``HOOV_EDGE_LOOP=asyncio`` forces the standard loop, ``uvloop`` requires uvloop, ``auto`` (the default)
takes uvloop if it imports.
"""

from __future__ import annotations

import asyncio
import os
import sys
from collections.abc import Callable, Coroutine
from typing import Any, TypeVar

T = TypeVar("T")

CHOICES = ("auto", "uvloop", "asyncio")


def _factory() -> tuple[str, Callable[[], asyncio.AbstractEventLoop]]:
    want = os.environ.get("HOOV_EDGE_LOOP", "auto").strip().lower() or "auto"
    if want not in CHOICES:
        raise ValueError(f"HOOV_EDGE_LOOP={want!r}: expected one of {', '.join(CHOICES)}")
    if want != "asyncio":
        try:
            import uvloop
        except ImportError:
            if want == "uvloop":
                msg = "HOOV_EDGE_LOOP=uvloop but uvloop is not installed (pip install uvloop)"
                raise RuntimeError(msg) from None
        else:
            return f"uvloop {uvloop.__version__}", uvloop.new_event_loop
    return "asyncio", asyncio.new_event_loop


def loop_name() -> str:
    """The loop :func:`run` uses, e.g. ``'uvloop 0.24.0'`` or ``'asyncio'``."""
    return _factory()[0]


def run(coro: Coroutine[Any, Any, T]) -> T:
    """``asyncio.run(coro)`` on the chosen loop."""
    try:
        name, factory = _factory()
    except (ValueError, RuntimeError):
        coro.close()  # never started: no "was never awaited" warning on top of the error
        raise
    if sys.version_info >= (3, 11):
        with asyncio.Runner(loop_factory=factory) as runner:
            return runner.run(coro)
    if name == "asyncio":  # Python 3.10: asyncio.run takes no loop factory, uvloop.run does the same job
        return asyncio.run(coro)
    import uvloop

    return uvloop.run(coro)
