"""ReplayTransport's two ways of handing over messages (its queue, and a sink: paced, with backpressure) and
the full scales its HELLO announces."""

from __future__ import annotations

import asyncio
import time

import pytest

from hoov_edge.sim.generator import SimConfig, simulate_session
from hoov_edge.transport.base import LinkEvent, Received
from hoov_edge.transport.codec import DeviceHello, ImuBatch
from hoov_edge.transport.replay import ReplayTransport


def _kinds(got: list[Received]) -> list[str]:
    return [type(r.msg).__name__ for r in got]


def test_paced_sink_delivers_in_order_on_time_and_waits_for_room() -> None:
    session = simulate_session(3, SimConfig(duration=12.0))
    speed = 24.0

    async def body() -> tuple[ReplayTransport, list[Received], list[float], float]:
        tr = ReplayTransport(session, speed=speed)
        got: list[Received] = []
        gate = asyncio.Event()
        waits: list[float] = []

        def room():  # type: ignore[no-untyped-def]
            if sum(isinstance(r.msg, ImuBatch) for r in got) == 200 and not gate.is_set():
                waits.append(time.monotonic())
                asyncio.get_running_loop().call_later(0.3, gate.set)
                return gate.wait()
            return None

        tr.set_sink(got.append, room)
        t0 = time.monotonic()
        await tr.start()
        end = await tr.recv(timeout=10.0)  # only the end marker comes through the queue
        assert end is None
        return tr, got, waits, time.monotonic() - t0

    tr, got, waits, wall = asyncio.run(body())
    batches = [r.msg for r in got if isinstance(r.msg, ImuBatch)]
    assert batches == tr.batches  # every batch, in order, through the sink
    assert _kinds(got)[:2] == ["LinkEvent", "DeviceHello"] and isinstance(got[-1].msg, LinkEvent)
    assert not got[-1].msg.connected
    hellos = sum(isinstance(r.msg, DeviceHello) for r in got)
    assert hellos == 1 + int(session.duration // 5.0)  # one at the start, then every 5 s of stream
    assert len(waits) == 1
    # paced: the session's 12 s at 24x take ~0.5 s; after the 0.3 s hold the replay catches up (the
    # batches keep their times on the session clock, as with the queue)
    assert 0.45 < wall < 1.0
    # nothing was delivered while the consumer held the replay back
    held = [r for r in got if waits[0] < r.host_time < waits[0] + 0.29]
    assert held == []
    assert tr.stats.messages_in == 1 + len(batches) and tr.sent == len(batches)  # as the queue path counts


def test_sink_removed_mid_replay_falls_back_to_the_queue() -> None:
    session = simulate_session(4, SimConfig(duration=4.0))

    async def body() -> tuple[ReplayTransport, list[Received], list[Received]]:
        tr = ReplayTransport(session, speed=40.0)
        got: list[Received] = []

        def sink(r: Received) -> None:
            got.append(r)
            if sum(isinstance(x.msg, ImuBatch) for x in got) == 50:
                tr.set_sink(None)

        tr.set_sink(sink)
        await tr.start()
        queued = [r async for r in tr]
        return tr, got, queued

    tr, got, queued = asyncio.run(body())
    batches = [r.msg for r in got + queued if isinstance(r.msg, ImuBatch)]
    assert batches == tr.batches and sum(isinstance(r.msg, ImuBatch) for r in got) == 50


def test_the_replay_hello_announces_a_scale_that_holds_the_stated_one() -> None:
    """The replay's HELLO carries the smallest wire scales that hold the session's stated full scales
    (+-16 g / +-2000 dps where it states none), and the transport names the stated ones as the fusion's
    rails (``imu_ranges``: None each where unstated, i.e. the fusion's defaults, as offline). A damaged
    stated value is one clear error."""
    from types import SimpleNamespace

    from hoov_edge.transport.replay import wire_ranges

    def sess(**dev: object) -> SimpleNamespace:
        return SimpleNamespace(meta={"device": dev})

    assert wire_ranges(sess()) == (16, 2000)
    assert wire_ranges(SimpleNamespace(meta={})) == (16, 2000)
    assert wire_ranges(sess(acc_full_scale_g=4, gyro_full_scale_dps=500)) == (4, 500)
    assert wire_ranges(sess(acc_full_scale_g=2.0)) == (2, 2000)
    assert wire_ranges(sess(acc_full_scale_g=6, gyro_full_scale_dps=300)) == (8, 500)  # another IMU's
    assert wire_ranges(sess(acc_full_scale_g=24)) == (16, 2000)  # beyond the wire: its widest
    with pytest.raises(ValueError, match="positive number"):
        wire_ranges(sess(gyro_full_scale_dps=-1))
    s = simulate_session(3, SimConfig(duration=1.0))
    assert ReplayTransport(s).imu_ranges == (8.0, 2000.0) and ReplayTransport(s).hello.accel_fs_g == 8
    s.meta["device"] = {k: v for k, v in s.meta["device"].items() if "full_scale" not in k}
    assert ReplayTransport(s).imu_ranges == (None, None)
