"""One test per way the headset link behaved against its spec or was unsafe (issue list: spec gaps,
behaviour against the spec, security), over real WebSocket connections on localhost."""

from __future__ import annotations

import asyncio
import re
import ssl
import time
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from websockets.asyncio.client import connect
from websockets.exceptions import ConnectionClosed, InvalidStatus

from hoov_edge import geometry as g
from hoov_edge.headset import protocol as P
from hoov_edge.headset.client import HeadsetClient
from hoov_edge.headset.protocol import Frame, ProtocolError, make_pose, parse_message
from hoov_edge.headset.server import HeadsetServer, RateLimit
from hoov_edge.runtime.pipeline import Pipeline, PipelineConfig
from hoov_edge.transport.base import LinkEvent, Received

SPEC = (Path(P.__file__).with_name("PROTOCOL.md")).read_text()
HEAD = '"head":{"p":[0,1.6,0],"q":[1,0,0,0]}'


def _frame(t: float, tracked: bool = True) -> Frame:
    head = make_pose([0.0, 1.6, 0.0], [1.0, 0.0, 0.0, 0.0])
    hand = make_pose([0.2, 1.2, -0.3], g.quat_from_axis_angle([0, 1, 0], 0.3)) if tracked else None
    return Frame(t=t, head=head, hand_tracked=tracked, hand=hand)


class FakeLink:
    """A stand-in for a live wristband link that delivers nothing (thin fake: no hardware here); the
    pipeline's headset side is real."""

    stream_timeline = False
    speed = 1.0

    def describe(self) -> str:
        return "fake link (no wristband)"


async def _live_pipeline(**cfg: Any) -> tuple[Pipeline, HeadsetServer]:
    server = HeadsetServer(port=0)
    await server.start()
    pipe = Pipeline(FakeLink(), engine=None, server=server, config=PipelineConfig(**cfg))  # type: ignore[arg-type]
    return pipe, server


async def _until(cond: Any, timeout: float = 3.0) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if cond():
            return True
        await asyncio.sleep(0.01)
    return bool(cond())


# --------------------------------------------------------------------------- strict message types
def test_version_must_be_the_integer_one() -> None:
    for v in ("true", "1.0", '"1"'):
        with pytest.raises(ProtocolError, match="version"):
            parse_message('{"v":' + v + ',"type":"frame","t":1,' + HEAD + "}")
    assert parse_message('{"v":1,"type":"frame","t":1,' + HEAD + "}").t == 1.0


def test_huge_integer_and_huge_time_are_errors_not_tracebacks() -> None:
    big = "9" * 5001  # Python's int() refuses > 4300 digits with a ValueError json does not wrap
    with pytest.raises(ProtocolError, match="'t' is not finite"):
        parse_message('{"v":1,"type":"frame","t":' + big + "," + HEAD + "}")
    with pytest.raises(ProtocolError, match="out of range"):
        parse_message('{"v":1,"type":"frame","t":1e20,' + HEAD + "}")
    with pytest.raises(ProtocolError, match="out of range"):
        parse_message(P.encode_frame_binary(_frame(1e20)))

    async def body() -> None:
        server = HeadsetServer(port=0)
        await server.start()
        try:
            async with HeadsetClient(server.url) as c:
                await c.send_raw('{"v":1,"type":"frame","t":' + big + "," + HEAD + "}")
                assert await c.wait_for(lambda r: len(r.errors) == 1)
                await c.send(_frame(1.0))  # the connection stayed
                assert await c.wait_for(lambda r: server.stats.received == 2)
        finally:
            await server.stop()

    asyncio.run(body())


def test_positions_beyond_the_range_and_integers_beyond_20_digits_are_rejected() -> None:
    """|p| coordinates above MAX_ABS_POS_M (1e4 m) are a bad message in JSON and binary frames (1e39 m is
    finite in float64 but overflows the network's float32 features); 20 digits is the integer limit."""
    hand = '"hand":{"tracked":true,"p":[%s,1.2,-0.3],"q":[1,0,0,0]}'
    ok = parse_message('{"v":1,"type":"frame","t":1,' + HEAD + "," + hand % "1e4" + "}")
    assert ok.hand is not None and ok.hand.p[0] == 1e4
    for big in ("1.0001e4", "1e39", "-1e300"):
        with pytest.raises(ProtocolError, match=r"'p' is out of range \(\|coordinate\| <= 10000 m\)"):
            parse_message('{"v":1,"type":"frame","t":1,' + HEAD + "," + hand % big + "}")
    far = Frame(t=1.0, head=make_pose([2e4, 1.6, 0.0], [1.0, 0.0, 0.0, 0.0]), hand_tracked=False, hand=None)
    with pytest.raises(ProtocolError, match="out of range"):
        parse_message(P.encode_frame_binary(far))
    assert parse_message('{"v":1,"type":"frame","t":' + "9" * 20 + "0e-20," + HEAD + "}").t > 0
    with pytest.raises(ProtocolError, match="not finite"):
        parse_message('{"v":1,"type":"frame","t":1' + "0" * 20 + "," + HEAD + "}")  # 21 digits
    with pytest.raises(ProtocolError, match="not finite"):
        parse_message('{"v":1,"type":"frame","t":-1' + "0" * 20 + "," + HEAD + "}")
    assert parse_message('{"v":1,"type":"frame","t":-' + "1" * 9 + "," + HEAD + "}").t == -111111111.0


# ---------------------------------------------------------------- limits, and errors naming the message
def test_oversized_text_gets_an_error_naming_it_and_the_connection_stays() -> None:
    async def body() -> None:
        server = HeadsetServer(
            port=0, rate_limit=RateLimit(rate=100.0, burst=100.0, bytes_rate=8e6, bytes_burst=4e6)
        )
        got: list[Any] = []
        server.on_message = lambda c, m, t: got.append(m)
        await server.start()
        try:
            async with HeadsetClient(server.url) as c:
                for n in (100_000, 300_000, 1_000_000):  # 64 KiB < size <= 1 MiB: an error, still open
                    await c.send_raw('{"v":1,"type":"frame","t":1,"pad":"' + "x" * n + '",' + HEAD + "}")
                await c.send(_frame(2.0))
                assert await c.wait_for(lambda r: len(r.errors) == 3)
                assert await _until(lambda: any(isinstance(m, Frame) and m.t == 2.0 for m in got))
                errs = c.received.errors
                assert [e["code"] for e in errs] == ["too_large"] * 3
                assert [e["msg"] for e in errs] == [2, 3, 4]  # 1 was the hello
                assert all("too large" in e["error"] for e in errs)
                # above 1 MiB the WebSocket layer closes with 1009 (PROTOCOL.md, Limits)
                assert c._ws is not None
                await c.send_raw("x" * (P.MAX_FRAME_BYTES + 10))
                await asyncio.wait_for(c._ws.wait_closed(), 3.0)
                assert c._ws.close_code == 1009
        finally:
            await server.stop()

    asyncio.run(body())


def test_error_replies_name_the_offending_message() -> None:
    async def body() -> None:
        server = HeadsetServer(port=0)
        await server.start()
        try:
            async with HeadsetClient(server.url) as c:
                await c.send(_frame(1.0))
                await c.send_raw('{"v":1,"type":"frame","t":2.5,"head":{"p":[0,0],"q":[1,0,0,0]}}')
                bad = bytearray(P.encode_frame_binary(_frame(3.25)))
                bad[12 + 3 * 8 : 12 + 7 * 8] = bytes(32)  # a zero head quaternion
                await c.send_raw(bytes(bad))
                assert await c.wait_for(lambda r: len(r.errors) == 2)
                e1, e2 = c.received.errors
                assert (e1["msg"], e1["msg_type"], e1["t"], e1["code"]) == (3, "frame", 2.5, "bad_message")
                assert "3 numbers" in e1["error"]
                assert (e2["msg"], e2["msg_type"], e2["t"]) == (4, "frame", 3.25)
        finally:
            await server.stop()

    asyncio.run(body())


# ------------------------------------------------------------------------------- the clock model
def test_rejected_frames_never_move_the_clock_model() -> None:
    async def body() -> None:
        pipe, server = await _live_pipeline()
        try:
            async with HeadsetClient(server.url) as c:
                await c.send(_frame(10.0))
                assert await _until(lambda: pipe.stats.headset_frames == 1)
                src = pipe._headsets[server.clients[0].id]
                assert src.clock is not None
                before = (src.clock.observations, src.clock.offset, src.clock.drift, src.last_t)
                for t in (5.0, 10.0, 1e20, 10.0 + 1000.0):  # older, a repeat, out of range, a jump ahead
                    if t < 1e19:
                        await c.send(_frame(t))
                    else:
                        await c.send_raw('{"v":1,"type":"frame","t":1e20,' + HEAD + "}")
                assert await c.wait_for(lambda r: len(r.errors) == 4)
                codes = [e["code"] for e in c.received.errors]
                assert codes == ["time_not_increasing", "time_not_increasing", "bad_message", "time_jump"]
                assert (src.clock.observations, src.clock.offset, src.clock.drift, src.last_t) == before
                await asyncio.sleep(0.05)
                await c.send(_frame(10.05))  # the stream goes on at once
                assert await _until(lambda: pipe.stats.headset_frames == 2)
                assert src.clock.observations == 2
        finally:
            await server.stop()

    asyncio.run(body())


def test_the_spec_says_what_a_client_writer_needs() -> None:
    """What PROTOCOL.md left out: head axes, the joint mappings, handedness, the instant and clock of t,
    the single streaming client, keepalive, the reset by hello, what end does live."""
    for needle in (
        "+x right, +y\n  up, -z forward",  # the head frame
        "## Hand-tracking joints",
        "rotated +90° about its x axis",
        "Unity XR Hands",
        "**Worked example.**",
        "**Handedness.**",
        "predictedDisplayTime",
        "monotonic",
        "## The streaming slot",
        "## Keepalive",
        "**A new `hello` resets the client's timeline**",
        "The client's stream has ended. **Live**",
    ):
        assert needle in SPEC, needle


def test_hello_resets_the_timeline() -> None:
    async def body() -> None:
        pipe, server = await _live_pipeline()
        try:
            async with HeadsetClient(server.url) as c:
                await c.send(_frame(500.0))
                await c.send(_frame(3.0))
                assert await c.wait_for(lambda r: len(r.errors) == 1)
                await c.send(P.Hello(client="restarted app"))  # a new timeline: any t next
                await c.send(_frame(3.0))
                assert await _until(lambda: pipe.stats.headset_frames == 2)
        finally:
            await server.stop()

    asyncio.run(body())


# ------------------------------------------------------------------------- the streaming slot
def test_a_silent_streamer_loses_the_slot_within_a_second_and_takeover_is_immediate() -> None:
    async def body() -> None:
        pipe, server = await _live_pipeline()
        try:
            async with HeadsetClient(server.url) as a, HeadsetClient(server.url) as b:
                await a.send(_frame(1.0))
                assert await _until(lambda: pipe._primary is not None)
                await b.send(_frame(1.0))
                assert await b.wait_for(lambda r: len(r.errors) == 1)
                assert b.received.errors[0]["code"] == "slot_taken"
                # a goes silent (a dead Wi-Fi link looks the same: no FIN, no frames)
                t_silent = time.monotonic()
                t_b = 2.0
                while pipe.stats.headset_frames < 2 and time.monotonic() - t_silent < 3.0:
                    await asyncio.sleep(0.05)
                    t_b += 0.05
                    await b.send(_frame(t_b))
                took = time.monotonic() - t_silent
                assert pipe.stats.headset_frames == 2 and took < 1.3, took
                assert pipe._primary == server.clients[1].id == server.slot_holder
                # a restarting headset app takes the slot at once with hello.takeover
                async with HeadsetClient(server.url, takeover=True) as c:
                    assert await _until(lambda: pipe._primary == server.clients[2].id)
                    await c.send(_frame(7.0))
                    assert await _until(lambda: pipe.stats.headset_frames == 3)
                    n_err = len(b.received.errors)
                    await b.send(_frame(t_b + 0.1))
                    assert await b.wait_for(lambda r: len(r.errors) == n_err + 1)
        finally:
            await server.stop()

    asyncio.run(body())


# --------------------------------------------------------------------------------------- states
def test_every_state_is_in_the_spec_and_no_wristband_follows_the_link() -> None:
    from hoov_edge.runtime import tracker

    section = SPEC.split("## States", 1)[1].split("\n## ", 1)[0]
    for s in P.STATES:
        assert f"`{s}`" in section, s
    tracker_states = {
        tracker.NO_HEADSET,
        tracker.IN_VIEW,
        tracker.OUT_OF_VIEW,
        tracker.LOST,
        tracker.HEADSET_GONE,
    }
    assert tracker_states <= set(P.STATES)

    async def body() -> None:
        pipe, server = await _live_pipeline()
        try:
            assert pipe.status().state == "NO_WRISTBAND"
            pipe.device_hello = SimpleNamespace(tick_ns=1000)  # type: ignore[assignment]
            assert pipe.status().state == "NO_HEADSET"
            pipe._on_received(Received(LinkEvent(connected=False, detail="unplugged"), time.monotonic()))
            assert pipe.status().state == "NO_WRISTBAND"  # it was NO_HEADSET before: the link is down
            pipe._on_received(Received(LinkEvent(connected=True), time.monotonic()))
            assert pipe.status().state == "NO_HEADSET"
            async with HeadsetClient(server.url) as c:
                await c.send(_frame(1.0))
                assert await _until(lambda: pipe.stats.headset_frames == 1)
            assert await _until(lambda: pipe.tracker.state == "HEADSET_GONE")
            assert pipe.status().state == "HEADSET_GONE"
        finally:
            await server.stop()

    asyncio.run(body())


def test_the_headset_leaving_out_of_view_stops_hoov_poses(tmp_path: Path) -> None:
    """Live: a real pty wristband, the headset on its own clock; after a hand-off the headset goes
    away: the viewer gets HEADSET_GONE and no more poses (they used to keep flowing)."""
    from headset_live import LiveRuntime

    from hoov_edge.headset.client import frames_from_session
    from hoov_edge.runtime.engine import StepEngine
    from hoov_edge.sim.generator import SimConfig, simulate_session
    from hoov_edge.testing.testmodel import build_test_model

    session = simulate_session(31, SimConfig(duration=12.0))
    engine = StepEngine.from_dir(build_test_model(tmp_path / "m"))
    frames = frames_from_session(session)
    with LiveRuntime(engine, session) as rt:
        assert rt.loop is not None and rt.server is not None and rt.pipe is not None
        srv, pipe = rt.server, rt.pipe
        t_start = time.monotonic() + 0.2 - float(session.imu.t[0])  # the wristband thread's origin

        async def headset() -> int:
            async with HeadsetClient(srv.url, keep=False) as h:
                live = [
                    Frame(t=f.t + t_start, head=f.head, hand_tracked=f.hand_tracked, hand=f.hand)
                    for f in frames
                ]
                live = [f for f in live if f.t > time.monotonic()]
                sent = 0
                for f in live:
                    await asyncio.sleep(max(0.0, f.t - time.monotonic()))
                    await h.send(f)
                    sent += 1
                    if pipe.tracker.state == "OUT_OF_VIEW" and pipe.tracker.stats.steps > 5:
                        break
                return sent  # closing: the headset leaves while the hand is out of view

        async def viewer() -> HeadsetClient:
            v = HeadsetClient(srv.url, name="viewer")
            await v.connect()
            return v

        v = asyncio.run_coroutine_threadsafe(viewer(), rt.loop).result(5)
        asyncio.run_coroutine_threadsafe(headset(), rt.loop).result(15)
        deadline = time.monotonic() + 3
        while pipe.tracker.state != "HEADSET_GONE" and time.monotonic() < deadline:
            time.sleep(0.02)
        assert pipe.tracker.state == "HEADSET_GONE"
        n_hoov = sum(p["source"] == "hoov" for p in v.received.poses)
        assert n_hoov > 5
        time.sleep(1.5)
        assert sum(p["source"] == "hoov" for p in v.received.poses) == n_hoov
        deadline = time.monotonic() + 2
        while v.received.statuses[-1]["state"] != "HEADSET_GONE" and time.monotonic() < deadline:
            time.sleep(0.05)
        assert v.received.statuses[-1]["state"] == "HEADSET_GONE"
        assert not rt.wristband_done or pipe.health.lost_samples == 0
        asyncio.run_coroutine_threadsafe(v.close(), rt.loop).result(5)


# --------------------------------------------------------------------------- timeline and rates
@pytest.fixture(scope="module")
def replayed(tmp_path_factory: pytest.TempPathFactory) -> Any:
    from hoov_edge.runtime.demo import replay_through_runtime
    from hoov_edge.runtime.engine import StepEngine
    from hoov_edge.sim.generator import SimConfig, simulate_session
    from hoov_edge.testing.testmodel import build_test_model

    engine = StepEngine.from_dir(build_test_model(tmp_path_factory.mktemp("m")))
    session = simulate_session(11, SimConfig(duration=12.0))
    cfg = PipelineConfig(keep_outputs=True, status_period_s=0.2)
    return asyncio.run(replay_through_runtime(session, engine, speed=4.0, config=cfg))


def test_status_t_and_pose_t_share_one_timeline_in_a_replay(replayed: Any) -> None:
    poses = np.array([p["t"] for p in replayed.client.poses])
    status = np.array([s["t"] for s in replayed.client.statuses])
    assert len(status) >= 5 and len(poses)
    assert abs(time.monotonic() - poses.max()) > 100  # the host clock is far from the session timeline
    assert status.min() >= poses.min() - 1.0 and status.max() <= poses.max() + 1.0
    # each status is stamped with the latest IMU time processed: no later than the poses that followed
    assert np.all(np.diff(status) >= 0)


def test_out_of_view_pose_rate_is_what_the_spec_says(replayed: Any) -> None:
    p = replayed.pipeline
    every = p.config.tracker.pose_every
    assert re.search(rf"one every {every} IMU samples", SPEC)
    rates = []
    for k in {o.segment for o in p.poses if o.source == "hoov"}:
        ts = np.array([o.t for o in p.poses if o.source == "hoov" and o.segment == k])
        if len(ts) > 50:
            rates.append((len(ts) - 1) / (ts[-1] - ts[0]))
    assert rates
    rate = p.device_hello.sample_rate_hz if p.resampler is None else p.engine.info.sample_rate
    for r in rates:
        assert r == pytest.approx(rate / every, rel=0.03)


# ------------------------------------------------------------------------------------- security
def test_a_client_without_the_token_or_from_another_origin_is_refused() -> None:
    async def body() -> None:
        server = HeadsetServer(port=0)
        await server.start()
        base = f"ws://127.0.0.1:{server.port}/"
        try:
            for url, origin, status in (
                (base, None, 401),
                (base + "?token=wrong", None, 401),
                (server.url, "https://evil.example", 403),
                (server.url, f"http://127.0.0.1:{server.port + 1}", 403),
            ):
                with pytest.raises(InvalidStatus) as ei:
                    kw = {"origin": origin} if origin else {}
                    async with connect(url, proxy=None, **kw):
                        pass
                assert ei.value.response.status_code == status
            assert server.stats.refused == 4 and server.stats.connections == 0
            # the runtime's own page origin (every name of this host) is let in
            for own in (f"http://127.0.0.1:{server.port}", f"http://localhost:{server.port}"):
                async with HeadsetClient(server.url, origin=own) as c:
                    server.publish(P.PinchEvent(t=1.0, point=(0, 0, 0), source="hoov", score=5.0))
                    assert await c.wait_for(lambda r: len(r.pinches) == 1)
        finally:
            await server.stop()

    asyncio.run(body())


def test_host_names_and_the_page_origin_on_a_wildcard_bind() -> None:
    """Bound to 0.0.0.0: any address of this machine is served (a DNS name only if it is this host's),
    and the page's origin is the address the browser reached it under."""

    async def body() -> None:
        server = HeadsetServer(host="0.0.0.0", port=0)
        await server.start()
        try:

            async def handshake(host: str, origin: str | None) -> bytes:
                r, w = await asyncio.open_connection("127.0.0.1", server.port)
                o = f"Origin: {origin}\r\n" if origin else ""
                w.write(
                    (
                        f"GET /?token={server.token} HTTP/1.1\r\nHost: {host}\r\n{o}Upgrade: websocket\r\n"
                        "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                        "Sec-WebSocket-Version: 13\r\n\r\n"
                    ).encode()
                )
                await w.drain()
                head = await r.readuntil(b"\r\n\r\n")
                w.close()
                return head.split(b"\r\n", 1)[0]

            p = server.port
            assert b"101" in await handshake(f"10.1.2.3:{p}", f"http://10.1.2.3:{p}")
            assert b"101" in await handshake(f"[fe80::1]:{p}", f"http://[fe80::1]:{p}")
            assert b"403" in await handshake(f"10.1.2.3:{p}", f"http://10.9.9.9:{p}")
            assert b"403" in await handshake(f"10.1.2.3:{p}", f"https://10.1.2.3:{p}")  # not our scheme
            assert b"421" in await handshake(f"rebind.example:{p}", f"http://rebind.example:{p}")
        finally:
            await server.stop()

    asyncio.run(body())


def test_half_open_handshakes_are_closed() -> None:
    async def body() -> None:
        server = HeadsetServer(port=0, handshake_timeout=0.5)
        await server.start()
        try:
            conns = []
            for _ in range(20):
                r, w = await asyncio.open_connection("127.0.0.1", server.port)
                w.write(b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n")  # and never the end of the request
                conns.append((r, w))
            await asyncio.sleep(1.0)
            assert server.stats.handshake_timeouts == 20 and not server._all
            for r, w in conns:
                assert await asyncio.wait_for(r.read(), 1.0) == b""  # closed by the server
                w.close()
        finally:
            await server.stop()

    asyncio.run(body())


def test_a_flooding_client_is_cut_off_and_the_headset_is_not() -> None:
    async def body() -> None:
        pipe, server = await _live_pipeline()
        try:
            async with HeadsetClient(server.url) as head, HeadsetClient(server.url) as flood:
                await head.send(_frame(1.0))
                assert await _until(lambda: pipe._primary is not None)
                junk = _ws_text(P.encode(P.Hello(client="flood")))
                lat = []
                assert flood._ws is not None
                tr = flood._ws.transport
                for i in range(60):  # ~10k messages in bursts while the headset streams at ~100 Hz
                    if not tr.is_closing():
                        tr.write(junk * 170)
                    t_send = time.monotonic()
                    n = pipe.stats.headset_frames
                    await head.send(_frame(1.0 + 0.01 * (i + 1)))
                    assert await _until(lambda n=n: pipe.stats.headset_frames > n, 1.0)
                    lat.append(time.monotonic() - t_send)
                    await asyncio.sleep(0.01)
                assert pipe.stats.headset_frames == 61 and head.received.errors == []
                assert max(lat) < 0.1, max(lat)  # the headset's frames are taken within 100 ms
                # the flooder was closed for it (1008) after at most a burst of its messages was read
                await asyncio.wait_for(flood._ws.wait_closed(), 2.0)
                assert flood._ws.close_code == 1008 and server.stats.rate_closed == 1
                # of its ~10k messages the server parsed at most its byte budget's worth (32 KiB)
                assert (
                    server.stats.received + server.stats.rate_limited < 61 + 2 + 32 * 1024 / len(junk) + 100
                )
                assert len(server.clients) == 1
        finally:
            await server.stop()

    asyncio.run(body())


def test_a_client_over_its_message_rate_is_paused_not_dropped_from_the_slot() -> None:
    """Below the cut-off, a chatty client's extra messages are dropped and counted, with one error."""

    async def body() -> None:
        server = HeadsetServer(
            port=0, rate_limit=RateLimit(rate=20.0, burst=20.0, bytes_rate=1e6, bytes_burst=1e6)
        )
        await server.start()
        try:
            async with HeadsetClient(server.url) as c:
                assert c._ws is not None
                c._ws.transport.write(_ws_text(P.encode(P.Hello(client="chatty"))) * 35)
                assert await c.wait_for(lambda r: any(e["code"] == "rate_limited" for e in r.errors))
                assert server.stats.rate_limited >= 10 and server.stats.rate_closed == 0
                await asyncio.sleep(1.2)  # the budget refills: it is heard again
                n = server.stats.received
                await c.send(P.Hello(client="calm"))
                assert await _until(lambda: server.stats.received == n + 1)
        finally:
            await server.stop()

    asyncio.run(body())


def _ws_text(payload: str) -> bytes:
    from websockets.frames import Frame as WsFrame
    from websockets.frames import Opcode

    return WsFrame(Opcode.TEXT, payload.encode()).serialize(mask=True)


def test_off_loopback_the_cli_serves_tls_only(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from hoov_edge.headset.tls import fingerprint
    from hoov_edge.runtime.cli import make_server

    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    said: list[str] = []
    args = SimpleNamespace(host="0.0.0.0", port=0, token=None, tls=False, tls_cert=None, tls_key=None)
    server = make_server(args, say=said.append)
    assert server.ssl_context is not None and server.url.startswith("wss://")
    assert server.page_url.startswith("https://") and "#token=" in server.page_url
    cert = tmp_path / "hoov-edge" / "tls" / "cert.pem"
    assert cert.is_file() and (cert.parent / "key.pem").stat().st_mode & 0o077 == 0
    fp = fingerprint(cert)
    assert re.fullmatch(r"([0-9A-F]{2}:){31}[0-9A-F]{2}", fp) and any(fp in s for s in said)
    # the second run reuses the certificate
    assert fingerprint(cert) == fingerprint(make_server(args, say=said.append).cert_file)
    # loopback stays plain (a headset reaches it over adb reverse as localhost: a secure context)
    plain = make_server(
        SimpleNamespace(host="127.0.0.1", port=0, token="t", tls=False, tls_cert=None, tls_key=None)
    )
    assert plain.ssl_context is None and plain.url.endswith("/?token=t")

    async def body() -> None:
        server.host = "127.0.0.1"
        await server.start()
        try:
            ctx = ssl.create_default_context(cafile=str(cert))
            url = f"wss://127.0.0.1:{server.port}/?token={server.token}"
            async with HeadsetClient(url, ssl=ctx) as c:
                server.publish(P.PinchEvent(t=1.0, point=(0, 0, 0), source="hoov", score=5.0))
                assert await c.wait_for(lambda r: len(r.pinches) == 1)
            with pytest.raises((ConnectionClosed, OSError, asyncio.TimeoutError, InvalidStatus, Exception)):
                async with connect(
                    f"ws://127.0.0.1:{server.port}/?token={server.token}", proxy=None, open_timeout=2
                ):
                    pass
        finally:
            await server.stop()

    asyncio.run(body())
