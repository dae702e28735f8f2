"""Example headset integration in Python: connect to ``hoov-edge run``, send headset frames, collect poses.

It is what a headset app does, in ~100 lines: send a ``hello``, then one ``frame`` per headset frame
(head pose, hand pose + tracked flag), and read ``pose`` / ``pinch`` / ``status`` messages. Tests and
``hoov-edge demo`` use it to replay a session's headset stream.

    python -m hoov_edge.headset.client --session FILE --url 'ws://127.0.0.1:8765/?token=TOKEN' [--speed 1]

(the URL with its pairing token is what ``hoov-edge run`` prints; ``wss://`` with ``--cafile`` for a
runtime bound off loopback, which serves TLS only)
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from websockets.asyncio.client import ClientConnection, connect
from websockets.exceptions import ConnectionClosed

if TYPE_CHECKING:
    from ssl import SSLContext

    from hoov_edge.data.session import Session

from hoov_edge.headset.protocol import (
    End,
    Frame,
    Hello,
    Inbound,
    encode,
    encode_frame_binary,
    make_pose,
    parse_outbound,
)


@dataclass
class Received:
    """Everything the server sent, in arrival order per type, with local (monotonic) receive times."""

    poses: list[dict[str, object]] = field(default_factory=list)
    pinches: list[dict[str, object]] = field(default_factory=list)
    statuses: list[dict[str, object]] = field(default_factory=list)
    errors: list[dict[str, object]] = field(default_factory=list)
    truths: list[dict[str, object]] = field(default_factory=list)
    heads: list[dict[str, object]] = field(default_factory=list)
    recv_times: dict[str, list[float]] = field(default_factory=dict)
    bad: int = 0  # server messages this client could not parse


class HeadsetClient:
    """``async with HeadsetClient(url) as c: await c.replay(frames)``; results in ``c.received``."""

    def __init__(
        self,
        url: str,
        name: str = "hoov-edge-example",
        clock: str = "headset",
        keep: bool = True,
        binary: bool = False,
        ssl: SSLContext | None = None,
        origin: str | None = None,
        takeover: bool = False,
    ) -> None:
        self.url = url
        self.ssl = ssl  # an ssl.SSLContext for wss:// (e.g. trusting the runtime's self-signed certificate)
        self.origin = origin  # an Origin header, as a browser page would send (tests)
        self.takeover = takeover
        self.name = name
        self.clock = clock
        self.binary = binary  # frames out and poses in as binary messages (PROTOCOL.md)
        self.keep = keep  # False: only count what arrives (long runs)
        self.counts: dict[str, int] = {}
        self.received = Received()
        self._ws: ClientConnection | None = None
        self._reader: asyncio.Task[None] | None = None
        self._listeners: list[Callable[[dict[str, object]], None]] = []

    async def __aenter__(self) -> HeadsetClient:
        await self.connect()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    async def connect(self, timeout: float = 5.0) -> None:
        kw: dict[str, Any] = {}
        if self.ssl is not None:
            kw["ssl"] = self.ssl
        if self.origin is not None:
            kw["origin"] = self.origin
        self._ws = await connect(self.url, compression=None, proxy=None, open_timeout=timeout, **kw)
        self._reader = asyncio.create_task(self._read())
        await self.send(Hello(client=self.name, clock=self.clock, binary=self.binary, takeover=self.takeover))

    async def close(self) -> None:
        if self._ws is not None:
            await self._ws.close()
        if self._reader is not None:
            with contextlib.suppress(asyncio.CancelledError):
                await self._reader
        self._ws = None
        self._reader = None

    def add_listener(self, fn: Callable[[dict[str, object]], None]) -> None:
        self._listeners.append(fn)

    async def send(self, msg: Inbound) -> None:
        assert self._ws is not None, "connect() first"
        if self.binary and isinstance(msg, Frame):
            await self._ws.send(encode_frame_binary(msg))
        else:
            await self._ws.send(encode(msg))

    async def send_raw(self, text: str | bytes) -> None:
        """Send anything (tests use it to send junk)."""
        assert self._ws is not None, "connect() first"
        await self._ws.send(text)

    async def replay(
        self,
        frames: Iterable[Frame],
        speed: float | None = 1.0,
        progress: Callable[[int], None] | None = None,
        end: bool = True,
        at_frame_times: bool = False,
    ) -> int:
        """Send frames paced by their timestamps (``speed`` x real time; ``None`` = as fast as possible).

        Returns the number of frames sent; sends ``end`` afterwards unless ``end=False``.
        ``at_frame_times``: the frame times are ``time.monotonic()`` values; each goes out at its time.
        """
        n = 0
        t0_wall = time.monotonic()
        t0: float | None = None
        for fr in frames:
            if at_frame_times:  # frame times are this machine's monotonic clock: send each at its time
                delay = fr.t - time.monotonic()
                if delay > 0:
                    await asyncio.sleep(delay)
            elif speed is not None:
                if t0 is None:
                    t0 = fr.t
                due = t0_wall + (fr.t - t0) / speed
                delay = due - time.monotonic()
                if delay > 0:
                    await asyncio.sleep(delay)
            await self.send(fr)
            n += 1
            if n % 256 == 0:
                await asyncio.sleep(0)  # let the reader run when replaying as fast as possible
                if progress is not None:
                    progress(n)
        if end:
            await self.send(End())
        return n

    async def wait_closed(self, timeout: float) -> bool:
        """Stay connected until the server closes the connection or ``timeout`` s pass (True: it closed)."""
        if self._reader is None:
            return True
        done, _ = await asyncio.wait({self._reader}, timeout=timeout)
        return bool(done)

    async def wait_for(self, predicate: Callable[[Received], bool], timeout: float = 5.0) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate(self.received):
                return True
            await asyncio.sleep(0.01)
        return predicate(self.received)

    async def _read(self) -> None:
        assert self._ws is not None
        try:
            async for raw in self._ws:
                now = time.monotonic()
                try:
                    obj = parse_outbound(raw)
                except ValueError:
                    self.received.bad += 1
                    continue
                kind = obj["type"]
                assert isinstance(kind, str)  # parse_outbound checked it
                self.counts[kind] = self.counts.get(kind, 0) + 1
                if not self.keep:
                    continue
                {
                    "pose": self.received.poses,
                    "pinch": self.received.pinches,
                    "status": self.received.statuses,
                    "error": self.received.errors,
                    "truth": self.received.truths,
                    "head": self.received.heads,
                }[kind].append(obj)
                self.received.recv_times.setdefault(kind, []).append(now)
                for fn in self._listeners:
                    fn(obj)
        except ConnectionClosed:
            pass


# ---------------------------------------------------------------------------------------- sessions
def frames_from_session(session: Session, t_end: float | None = None) -> list[Frame]:
    """The headset stream of a recorded/simulated session as protocol frames (session timeline).

    Head rows and hand rows with the same timestamp become one frame (the usual case: one row of each
    per headset frame); a row without a partner becomes a head-only / hand-only frame. Hand rows are
    sent as tracked only where ``tracked`` is set and the pose is finite.
    """
    head, hand = session.head, session.hand
    ht, wt = np.asarray(head.t, np.float64), np.asarray(hand.t, np.float64)
    times = np.union1d(ht, wt)
    if t_end is not None:
        times = times[times <= t_end]
    hi = {float(t): i for i, t in enumerate(ht)}
    wi = {float(t): i for i, t in enumerate(wt)}
    out: list[Frame] = []
    for t in times.tolist():
        head_pose = None
        i = hi.get(t)
        if i is not None and np.all(np.isfinite(head.pos[i])) and np.all(np.isfinite(head.quat[i])):
            head_pose = make_pose(head.pos[i], head.quat[i])
        j = wi.get(t)
        tracked = False
        hand_pose = None
        if j is not None and bool(hand.tracked[j]):
            if np.all(np.isfinite(hand.pos[j])) and np.all(np.isfinite(hand.quat[j])):
                tracked = True
                hand_pose = make_pose(hand.pos[j], hand.quat[j])
        if head_pose is None and j is None:
            continue
        out.append(Frame(t=t, head=head_pose, hand_tracked=tracked, hand=hand_pose))
    return out


async def _main(args: argparse.Namespace) -> int:
    from hoov_edge.data.session import read_session

    session = read_session(args.session)
    frames = frames_from_session(session)
    clock = "stream"
    if args.t0 is not None:  # a headset with its own clock: frame times = this machine's monotonic time
        from hoov_edge.transport.replay import session_to_wire

        _, _, origin = session_to_wire(session)
        k = 1.0 / max(args.speed, 1e-9)
        frames = [replace(f, t=args.t0 + (f.t - origin) * k) for f in frames]
        clock = "headset"
    ctx = None
    if args.cafile:
        import ssl

        ctx = ssl.create_default_context(cafile=args.cafile)
    async with HeadsetClient(args.url, clock=clock, keep=False, binary=args.binary, ssl=ctx) as client:
        if args.t0 is not None:
            n = await client.replay(frames, at_frame_times=True)
        else:
            n = await client.replay(frames, speed=None if args.speed <= 0 else args.speed)
        await client.wait_closed(args.linger)
    c = client.counts
    print(
        f"sent {n} frames; received {c.get('pose', 0)} poses, {c.get('pinch', 0)} pinch events, "
        f"{c.get('status', 0)} status, {c.get('error', 0)} errors",
        flush=True,
    )
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Replay a session's headset stream to a hoov-edge runtime.")
    ap.add_argument("--session", required=True)
    ap.add_argument(
        "--url", required=True, help="the headset WebSocket URL hoov-edge run prints (with ?token=)"
    )
    ap.add_argument("--cafile", default=None, help="wss://: trust this certificate (the runtime's cert.pem)")
    ap.add_argument("--speed", type=float, default=1.0, help="x real time; <= 0 = as fast as possible")
    ap.add_argument(
        "--linger",
        type=float,
        default=0.5,
        help="seconds to stay connected after the end (less if the server closes)",
    )
    ap.add_argument("--binary", action="store_true", help="binary frames and poses instead of JSON")
    ap.add_argument(
        "--t0",
        type=float,
        default=None,
        help="send on this machine's clock: the first IMU sample's time is monotonic T0 (clock 'headset'; "
        "with hoov_edge.bench.ptyfeed for a live-link run)",
    )
    return asyncio.run(_main(ap.parse_args(argv)))


if __name__ == "__main__":
    raise SystemExit(main())
