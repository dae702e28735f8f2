"""The runtime's event-loop choice (``hoov_edge.runtime.loop``)."""

from __future__ import annotations

import asyncio

import pytest

from hoov_edge.runtime import loop as event_loop


async def _loop_module() -> str:
    await asyncio.sleep(0)
    return type(asyncio.get_running_loop()).__module__


def test_auto_takes_uvloop_where_installed(monkeypatch: pytest.MonkeyPatch) -> None:
    pytest.importorskip("uvloop")  # a dependency on Linux and macOS: installed in CI
    monkeypatch.delenv("HOOV_EDGE_LOOP", raising=False)
    assert event_loop.loop_name().startswith("uvloop ")
    assert event_loop.run(_loop_module()).startswith("uvloop")


def test_asyncio_on_request(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HOOV_EDGE_LOOP", "asyncio")
    assert event_loop.loop_name() == "asyncio"
    assert event_loop.run(_loop_module()).startswith("asyncio")


def test_bad_choice_and_missing_uvloop_are_clear_errors(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HOOV_EDGE_LOOP", "trio")
    with pytest.raises(ValueError, match="HOOV_EDGE_LOOP='trio'"):
        event_loop.loop_name()
    import sys

    monkeypatch.setitem(sys.modules, "uvloop", None)  # as if not installed
    monkeypatch.setenv("HOOV_EDGE_LOOP", "uvloop")
    with pytest.raises(RuntimeError, match="uvloop is not installed"):
        event_loop.run(_loop_module())
    monkeypatch.setenv("HOOV_EDGE_LOOP", "auto")
    assert event_loop.loop_name() == "asyncio"


def test_errors_raised_in_the_coroutine_come_out() -> None:
    async def boom() -> None:
        raise KeyError("x")

    with pytest.raises(KeyError):
        event_loop.run(boom())
