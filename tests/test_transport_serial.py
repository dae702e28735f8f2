"""SerialTransport over a real pseudo-terminal pair with real pyserial (the 'device' writes the master)."""

from __future__ import annotations

import asyncio
import os
import select
import time
from pathlib import Path

import numpy as np
import pytest

from hoov_edge.transport.base import LinkEvent, Received
from hoov_edge.transport.codec import (
    IMU_FLAG_STREAM_START,
    DeviceHello,
    HapticCommand,
    ImuBatch,
    Ping,
    SerialFrameDecoder,
    frame_serial,
)
from hoov_edge.transport.serial import SerialTransport

pytestmark = pytest.mark.skipif(not hasattr(os, "openpty"), reason="needs POSIX pseudo-terminals")

HELLO = DeviceHello(
    protocol_version=1, fw_major=0, fw_minor=1, fw_patch=0, device_id=42, accel_fs_g=8, gyro_fs_dps=2000,
    accel_sens_ng=244000, gyro_sens_udps=70000, odr_code=6, freq_fine=0, sample_rate_mhz=427000,
    tick_ns=1000, samples_per_frame=4, link_flags=5,
)  # fmt: skip


def _batch(i: int, n: int = 4) -> ImuBatch:
    rng = np.random.default_rng(i)
    return ImuBatch(
        flags=IMU_FLAG_STREAM_START if i == 0 else 0,
        seq=i & 0xFFFF,
        first_sample_index=i * n,
        t0=(i * n * 2342) & 0xFFFFFFFF,
        period_ns=2341920,
        samples=rng.integers(-2000, 2000, size=(n, 6)).astype(np.int16),
    )


class PtyDevice:
    """The device end of a pty pair, reachable through a stable symlink that can vanish and return."""

    def __init__(self, link: Path) -> None:
        self.link = link
        self.master: int | None = None
        self.plug()

    def plug(self) -> None:
        m, s = os.openpty()
        self.master = m
        self._slave = s
        if self.link.is_symlink():
            self.link.unlink()
        self.link.symlink_to(os.ttyname(s))

    def unplug(self) -> None:
        assert self.master is not None
        self.link.unlink()
        os.close(self.master)
        os.close(self._slave)
        self.master = None

    def write(self, data: bytes) -> None:
        assert self.master is not None
        os.write(self.master, data)

    def read_available(self, timeout: float = 0.5) -> bytes:
        assert self.master is not None
        out = b""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            r, _, _ = select.select([self.master], [], [], 0.02)
            if r:
                out += os.read(self.master, 4096)
            elif out:
                break
        return out

    def close(self) -> None:
        if self.master is not None:
            self.unplug()


async def _collect(tr: SerialTransport, pred, timeout: float = 3.0) -> list[Received]:  # type: ignore[no-untyped-def]
    got: list[Received] = []
    end = time.monotonic() + timeout
    while time.monotonic() < end and not pred(got):
        r = await tr.recv(timeout=0.05)
        if r is not None:
            got.append(r)
    return got


def _batches(got: list[Received]) -> list[ImuBatch]:
    return [r.msg for r in got if isinstance(r.msg, ImuBatch)]


async def _connected(tr: SerialTransport) -> None:
    got = await _collect(tr, lambda g: any(isinstance(r.msg, LinkEvent) and r.msg.connected for r in g))
    assert any(isinstance(r.msg, LinkEvent) and r.msg.connected for r in got), "transport never connected"


@pytest.fixture(params=["loop", "thread"])
def reader(request: pytest.FixtureRequest) -> str:
    """Both ways of reading the port (event-loop descriptor watch, reader thread) behave the same."""
    return str(request.param)


def test_clean_stream_and_commands(tmp_path: Path, reader: str) -> None:
    dev = PtyDevice(tmp_path / "ttyHOOV")

    async def body() -> None:
        tr = SerialTransport(str(dev.link), reader=reader)
        await tr.start()
        await _connected(tr)
        assert tr.reader == reader and (tr._thread is None) == (reader == "loop")
        # the transport asks for a HELLO on connect
        dec = SerialFrameDecoder()
        cmds = dec.feed(dev.read_available())
        assert any(isinstance(c, Ping) and c.flags & 1 for c in cmds)
        t_write = time.monotonic()
        dev.write(b"\x00" + frame_serial(HELLO) + b"".join(frame_serial(_batch(i)) for i in range(50)))
        got = await _collect(tr, lambda g: len(_batches(g)) >= 50)
        bs = _batches(got)
        assert bs == [_batch(i) for i in range(50)]
        assert any(isinstance(r.msg, DeviceHello) for r in got)
        assert all(r.host_time >= t_write for r in got)
        assert await tr.send(HapticCommand(id=7))
        cmds = dec.feed(dev.read_available())
        assert cmds == [HapticCommand(id=7)]
        assert tr.stats.errors == 0 and tr.stats.commands_sent == 2
        await tr.close()

    try:
        asyncio.run(body())
    finally:
        dev.close()


def test_corruption_costs_only_the_damaged_frames(tmp_path: Path, reader: str) -> None:
    dev = PtyDevice(tmp_path / "ttyHOOV")
    rng = np.random.default_rng(1)
    n_frames = 300
    stream = bytearray()
    damaged: set[int] = set()
    for i in range(n_frames):
        fr = bytearray(frame_serial(_batch(i)))
        r = rng.random()
        if r < 0.08:  # flip one byte inside the frame (not the delimiter)
            k = int(rng.integers(0, len(fr) - 1))
            fr[k] ^= int(rng.integers(1, 256))
            if fr[k] == 0:
                fr[k] = 0x55
            damaged.add(i)
        elif r < 0.12:  # truncated: the tail is lost, the delimiter arrives
            fr = fr[: int(rng.integers(1, len(fr) - 2))] + b"\x00"
            damaged.add(i)
        elif r < 0.15:  # garbage between frames (ends with a delimiter, so it is its own bad chunk)
            stream += bytes(rng.integers(1, 256, size=int(rng.integers(1, 40))).astype(np.uint8)) + b"\x00"
        elif r < 0.17:  # oversized run without a delimiter right before a good frame
            stream += bytes(rng.integers(1, 256, size=400).astype(np.uint8)) + b"\x00"
        stream += fr
    expected = [_batch(i) for i in range(n_frames) if i not in damaged]

    async def body() -> None:
        tr = SerialTransport(str(dev.link), reader=reader)
        await tr.start()
        await _connected(tr)

        def device() -> None:  # the wristband is another process: it writes while the loop reads
            for k in range(0, len(stream), 997):  # arbitrary chunking across frame boundaries
                dev.write(bytes(stream[k : k + 997]))

        writer = asyncio.create_task(asyncio.to_thread(device))
        got = await _collect(tr, lambda g: len(_batches(g)) >= len(expected), timeout=5.0)
        await writer
        bs = _batches(got)
        # Every intact frame arrives, in order; a damaged one may survive only if the flip kept it valid
        # (impossible here: the CRC catches any single-byte change), so exactly the intact ones.
        assert bs == expected
        assert tr.stats.errors >= len(damaged)
        assert set(tr.stats.decode_errors) <= {"crc", "cobs", "length", "oversized", "unknown_type", "value"}
        await tr.close()

    try:
        asyncio.run(body())
    finally:
        dev.close()


def test_port_vanishes_and_returns(tmp_path: Path, reader: str) -> None:
    dev = PtyDevice(tmp_path / "ttyHOOV")

    async def body() -> None:
        tr = SerialTransport(str(dev.link), reconnect_s=0.05, reader=reader)
        await tr.start()
        await _connected(tr)
        dev.write(b"".join(frame_serial(_batch(i)) for i in range(10)))
        got = await _collect(tr, lambda g: len(_batches(g)) >= 10)
        assert len(_batches(got)) == 10
        dev.unplug()
        got = await _collect(
            tr, lambda g: any(isinstance(r.msg, LinkEvent) and not r.msg.connected for r in g)
        )
        assert any(isinstance(r.msg, LinkEvent) and not r.msg.connected for r in got)
        assert not tr.stats.connected
        assert not await tr.send(HapticCommand(id=1))  # link down: a clear False, counted
        await asyncio.sleep(0.2)  # absent for a while: retries fail quietly
        dev.plug()
        await _connected(tr)
        dev.write(b"\x00" + b"".join(frame_serial(_batch(i)) for i in range(10, 20)))
        got = await _collect(tr, lambda g: len(_batches(g)) >= 10)
        assert [b.seq for b in _batches(got)] == list(range(10, 20))
        assert tr.stats.connects == 2 and tr.stats.disconnects == 1 and tr.stats.send_errors == 1
        await tr.close()

    try:
        asyncio.run(body())
    finally:
        dev.close()


class _LoopWithoutReaders(asyncio.SelectorEventLoop):
    """An event loop that cannot watch descriptors (as a Windows proactor loop cannot)."""

    def add_reader(self, fd, callback, *args):  # type: ignore[no-untyped-def, override]
        raise NotImplementedError("this loop does not watch descriptors")


def test_loop_reader_falls_back_to_the_thread_once(tmp_path: Path) -> None:
    """A loop that cannot watch the port: the thread reads it, and the opening is counted and announced
    once (the loop reader's own opening, closed again before it was used, is neither)."""
    dev = PtyDevice(tmp_path / "ttyHOOV")

    async def body() -> None:
        tr = SerialTransport(str(dev.link), reader="loop")
        await tr.start()
        await _connected(tr)
        dev.write(b"\x00" + frame_serial(HELLO) + b"".join(frame_serial(_batch(i)) for i in range(20)))
        got = await _collect(tr, lambda g: len(_batches(g)) >= 20)
        assert tr.reader == "thread" and tr._thread is not None
        assert _batches(got) == [_batch(i) for i in range(20)]
        assert tr.stats.connects == 1 and tr.stats.disconnects == 0 and tr.stats.connected
        ups = [r for r in got if isinstance(r.msg, LinkEvent) and r.msg.connected]
        assert ups == []  # the one link-up event was taken by _connected
        # one HELLO request reached the device (the thread's opening), none from the abandoned one
        pings = [c for c in SerialFrameDecoder().feed(dev.read_available()) if isinstance(c, Ping)]
        assert len(pings) == 1
        await tr.close()

    try:
        with asyncio.Runner(loop_factory=_LoopWithoutReaders) as runner:
            runner.run(body())
    finally:
        dev.close()


def test_a_band_streaming_before_its_hello_is_asked_again_and_counted(tmp_path: Path) -> None:
    """The band's answer to the PING on open is lost (it streams, no HELLO): the pipeline drops the
    samples it cannot scale, counts them, asks for a HELLO again at most every ``hello_retry_s``, and
    takes the stream from the HELLO on; the end-of-run line and ``link_counts`` say so."""
    from hoov_edge.runtime.cli import format_link_counts
    from hoov_edge.runtime.pipeline import Pipeline, PipelineConfig

    dev = PtyDevice(tmp_path / "ttyHOOV")

    async def body() -> None:
        tr = SerialTransport(str(dev.link))
        pipe = Pipeline(tr, engine=None, server=None, config=PipelineConfig(hello_retry_s=0.3))
        stop = asyncio.Event()
        run = asyncio.create_task(pipe.run(stop=stop))
        dec = SerialFrameDecoder()
        pings: list[float] = []
        i = 0
        t0 = time.monotonic()
        while time.monotonic() - t0 < 1.0:  # 1 s of batches, every HELLO request ignored
            dev.write(frame_serial(_batch(i)))
            i += 1
            pings += [time.monotonic() for c in dec.feed(dev.read_available(0.01)) if isinstance(c, Ping)]
            await asyncio.sleep(0.01)
        n_before = 4 * i
        assert len(pings) >= 3  # asked again while the band streams without its HELLO
        assert np.diff(pings[-3:]).min() > 0.25  # ... never more often than hello_retry_s
        dev.write(frame_serial(HELLO))
        for _ in range(40):
            dev.write(frame_serial(_batch(i)))
            i += 1
            await asyncio.sleep(0.005)
        await asyncio.sleep(0.3)
        stop.set()
        await run
        c = pipe.link_counts()
        assert pipe.stats.samples_before_hello == c["samples_before_hello"]
        assert n_before - 8 <= c["samples_before_hello"] <= n_before  # (batches still in the pty)
        assert 2 <= c["hello_requests"] <= len(pings) + 1  # (the last may still be in the pty)
        assert pipe.stats.imu_samples == 4 * 40  # every sample after the HELLO
        line = format_link_counts(c)
        assert f"{c['samples_before_hello']} samples dropped before the first HELLO" in line
        await tr.close()

    try:
        asyncio.run(body())
    finally:
        dev.close()
