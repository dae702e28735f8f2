"""Replay a session file's wristband stream as the wristband would send it (HELLO + IMU_BATCH messages).

The session's IMU samples become wire messages: raw int16 values (the session's own ``raw_acc`` /
``raw_gyro`` with its sensitivities, or the SI values quantised at +-16 g / +-2000 dps), device time in
1 us ticks from the session's timestamps, and a batch holding a sample recorded with ``haptic`` set
carries HAPTIC_ACTIVE as the live batch did. The pipeline decodes them exactly as it decodes a live
stream. ``wire_arrays`` gives the SI arrays and times the runtime will see, for offline comparisons.

``speed``: ``1.0`` real time, ``k`` k x real time, ``None`` as fast as the consumer takes them (the
producer then waits on the queue, so nothing is dropped). Host times of replayed messages are the
wall clock at delivery; the *stream timeline* is the session's clock (``stream_timeline = True``,
``stream_offset`` = session time at device tick 0).
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hoov_edge.transport.base import LinkEvent, Received, Transport
from hoov_edge.transport.codec import (
    ACCEL_SENS_NG,
    GYRO_SENS_UDPS,
    IMU_FLAG_CLIPPED,
    IMU_FLAG_HAPTIC_ACTIVE,
    IMU_FLAG_STREAM_START,
    DeviceHello,
    ImuBatch,
    Message,
    imu_batches_to_si,
)

G0 = 9.80665


def _sens_from_meta(session: Any) -> tuple[int, int] | None:
    dev = session.meta.get("device", {}) if isinstance(session.meta, dict) else {}
    a, w = dev.get("acc_sensitivity"), dev.get("gyro_sensitivity")
    if a is None or w is None:
        return None
    # meta sensitivities are SI per LSB; the wire carries ng/LSB and udps/LSB
    ng = round(float(a) / G0 * 1e9)
    udps = round(float(w) * 180.0 / np.pi * 1e6)
    return (ng, udps) if ng > 0 and udps > 0 else None


def wire_ranges(session: object) -> tuple[int, int]:
    """(accel_fs_g, gyro_fs_dps) of a session's replay HELLO: the smallest scales the wire has that hold
    the full scales the session states (``fusion.pipeline.imu_ranges_of``), +-16 g / +-2000 dps where it
    states none or more. Only the wire's encoding: the fusion's rails are the stated scales
    (``ReplayTransport.imu_ranges``), as offline."""
    from hoov_edge.fusion.pipeline import imu_ranges_of

    acc_g, gyro_dps = imu_ranges_of(getattr(session, "meta", None))
    a_max, w_max = max(ACCEL_SENS_NG), max(GYRO_SENS_UDPS)
    a = a_max if acc_g is None else min((v for v in ACCEL_SENS_NG if v >= acc_g), default=a_max)
    w = w_max if gyro_dps is None else min((v for v in GYRO_SENS_UDPS if v >= gyro_dps), default=w_max)
    return a, w


def session_to_wire(
    session: Any, samples_per_frame: int = 4, accel_fs_g: int | None = None, gyro_fs_dps: int | None = None
) -> tuple[DeviceHello, list[ImuBatch], float]:
    """-> (HELLO, IMU batches, stream_offset s). Device tick 0 = the session's first IMU time. The full
    scales: ``accel_fs_g`` / ``gyro_fs_dps`` where given, else :func:`wire_ranges`."""
    if accel_fs_g is None or gyro_fs_dps is None:
        a, w = wire_ranges(session)
        accel_fs_g = a if accel_fs_g is None else accel_fs_g
        gyro_fs_dps = w if gyro_fs_dps is None else gyro_fs_dps
    imu = session.imu
    t = np.asarray(imu.t, dtype=np.float64)
    n = t.shape[0]
    if n == 0:
        raise ValueError("session has no IMU samples")
    sens = _sens_from_meta(session)
    if imu.raw_acc is not None and imu.raw_gyro is not None and sens is not None:
        a_ng, w_udps = sens
        raw = np.concatenate([np.asarray(imu.raw_acc), np.asarray(imu.raw_gyro)], axis=1).astype(np.int64)
    else:
        a_ng, w_udps = ACCEL_SENS_NG[accel_fs_g], GYRO_SENS_UDPS[gyro_fs_dps]
        a_scale, w_scale = a_ng * 1e-9 * G0, w_udps * 1e-6 * np.pi / 180.0
        acc = np.nan_to_num(np.asarray(imu.acc, np.float64), nan=0.0, posinf=1e9, neginf=-1e9)
        gyr = np.nan_to_num(np.asarray(imu.gyro, np.float64), nan=0.0, posinf=1e9, neginf=-1e9)
        raw = np.concatenate([np.rint(acc / a_scale), np.rint(gyr / w_scale)], axis=1).astype(np.int64)
    clipped = np.any((raw <= -32768) | (raw >= 32767), axis=1)
    haptic = None if imu.haptic is None else np.asarray(imu.haptic, bool)
    raw = np.clip(raw, -32768, 32767).astype(np.int16)
    dt = np.diff(t)
    period_s = float(np.median(dt)) if n > 1 else 1.0 / 427.0
    rate_mhz = round(1e3 / period_s)
    t0 = float(t[0])
    ticks = np.rint((t - t0) * 1e6).astype(np.int64)
    hello = DeviceHello(
        protocol_version=1, fw_major=0, fw_minor=0, fw_patch=0, device_id=0xBEEF, accel_fs_g=accel_fs_g,
        gyro_fs_dps=gyro_fs_dps, accel_sens_ng=a_ng, gyro_sens_udps=w_udps, odr_code=6, freq_fine=0,
        sample_rate_mhz=rate_mhz, tick_ns=1000, samples_per_frame=samples_per_frame, link_flags=0x05,
    )  # fmt: skip
    batches = []
    for b, i in enumerate(range(0, n, samples_per_frame)):
        j = min(i + samples_per_frame, n)
        # the device's period estimate: its own sample spacing within the batch (or the median)
        per = (t[j - 1] - t[i]) / (j - 1 - i) if j - i > 1 else period_s
        flags = (IMU_FLAG_STREAM_START if b == 0 else 0) | (IMU_FLAG_CLIPPED if clipped[i:j].any() else 0)
        if haptic is not None and haptic[i:j].any():  # a recording's knock-shaken samples, as recorded
            flags |= IMU_FLAG_HAPTIC_ACTIVE
        batches.append(
            ImuBatch(
                flags=flags,
                seq=b & 0xFFFF,
                first_sample_index=i & 0xFFFFFFFF,
                t0=int(ticks[i]) & 0xFFFFFFFF,
                period_ns=max(1, round(per * 1e9)),
                samples=raw[i:j],
            )
        )
    return hello, batches, t0


def wire_arrays(
    hello: DeviceHello, batches: list[ImuBatch], stream_offset: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The (t, acc, gyro) the runtime decodes from these batches on the stream timeline (no losses)."""
    from hoov_edge.transport.clock import DeviceTimeline, IdentityClock

    tl = DeviceTimeline(tick_ns=hello.tick_ns, clock=IdentityClock(stream_offset))
    ts = []
    for b in batches:
        out = tl.add_batch(b.first_sample_index, b.n, b.t0, b.period_ns, 0.0, seq=b.seq)
        if out is not None:
            ts.append(out.host_t)
    _, acc, gyro = imu_batches_to_si(batches, hello)
    return np.concatenate(ts), acc, gyro


def wire_schedule(
    hello: DeviceHello, batches: list[ImuBatch], hello_every_s: float = 5.0
) -> list[tuple[float, bool, ImuBatch]]:
    """(device s of the batch's last sample, is a HELLO due before it, batch) in order: when a wristband
    sends each batch, and where it repeats its HELLO (the serial firmware: every 5 s of stream)."""
    tick_s = hello.tick_ns * 1e-9
    out = []
    last_hello = 0.0
    for b in batches:
        t_last = b.t0 * tick_s + (b.n - 1) * b.period_ns * 1e-9
        due = t_last - last_hello >= hello_every_s
        if due:
            last_hello = t_last
        out.append((t_last, due, b))
    return out


class ReplayTransport(Transport):
    """Wristband messages from a session (object or file path)."""

    name = "replay"
    stream_timeline = True

    def __init__(
        self,
        session: Any,
        speed: float | None = None,
        samples_per_frame: int = 4,
        max_queue: int = 1024,
        hello_every_s: float = 5.0,
    ) -> None:
        super().__init__(max_queue=max_queue)
        if isinstance(session, (str, os.PathLike)):
            from hoov_edge.data.session import read_session

            self.source = str(session)
            session = read_session(session)
        else:
            self.source = "session"
        self.session = session
        self.speed = speed
        from hoov_edge.fusion.pipeline import acc_correction_of, gyro_correction_of, imu_ranges_of

        self.imu_ranges = imu_ranges_of(getattr(session, "meta", None))
        self.gyro_correction = gyro_correction_of(getattr(session, "meta", None))
        self.acc_correction = acc_correction_of(getattr(session, "meta", None))
        self.hello, self.batches, self.stream_offset = session_to_wire(session, samples_per_frame)
        self.hello_every_s = hello_every_s
        self._task: asyncio.Task[None] | None = None
        self.sent = 0
        self.commands: list[Message] = []  # what the pipeline sent to the "wristband"
        self.done = asyncio.Event()
        self.schedule = wire_schedule(self.hello, self.batches, hello_every_s)

    def describe(self) -> str:
        sp = "max" if self.speed is None else f"{self.speed:g}x"
        return f"replay {self.source} ({sp})"

    async def start(self) -> None:
        self._bind_loop()
        self._task = asyncio.create_task(self._run())

    async def close(self) -> None:
        if self._task is not None and not self._task.done():
            self._task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._task
        await super().close()

    async def send(self, msg: Message) -> bool:
        self.commands.append(msg)
        self.stats.commands_sent += 1
        return True

    async def _put_wait(self, item: Received | None) -> None:
        # paced: straight to the consumer; as fast as possible: through the queue, which the consumer
        # empties in bulk and merges once (~3 % faster replay than merging after every batch)
        if self._sink is not None and item is not None and self.speed is not None:
            wait = self._room() if self._room is not None else None
            if wait is not None:
                await wait  # the consumer holds the replay back (lockstep backpressure)
            if self._sink is not None:
                self._sink(item)
                return
        await self._queue.put(item)

    def _emit(self, k: int) -> Received:
        """Batch ``k`` as delivered to the sink (its HELLO first when one is due)."""
        _, hello_due, b = self.schedule[k]
        if hello_due:
            self._sink(Received(self.hello, time.monotonic()))  # type: ignore[misc]
        self.stats.messages_in += 1
        self.sent += 1
        return Received(b, time.monotonic())

    async def _paced_into_sink(self, k: int, wall0: float) -> int:
        """Paced replay into a sink: each batch is handed over from a loop timer callback at its time, one
        event-loop pass per batch as the serial loop reader's readiness callback (a task sleeping until
        each batch costs two). Returns the next batch index (all of them, or where the sink went away)."""
        loop = asyncio.get_running_loop()
        speed = float(self.speed)  # type: ignore[arg-type]
        sched = self.schedule
        n = len(sched)
        handle: asyncio.TimerHandle | None = None
        while k < n and self._sink is not None:
            fut: asyncio.Future[Any] = loop.create_future()

            def fire(fut: asyncio.Future[Any] = fut) -> None:
                nonlocal k, handle
                handle = None
                while k < n:
                    sink = self._sink
                    if sink is None or fut.done():
                        break
                    due = wall0 + sched[k][0] / speed
                    if due > loop.time():
                        handle = loop.call_at(due, fire)
                        return
                    sink(self._emit(k))
                    k += 1
                    wait = self._room() if self._room is not None else None
                    if wait is not None:  # backpressure: the task waits, then a new chain starts
                        fut.set_result(wait)
                        return
                if not fut.done():
                    fut.set_result(None)

            fire()
            try:
                wait = await fut
            finally:
                if handle is not None:
                    handle.cancel()
            if wait is not None:
                await wait
        return k

    async def _run(self) -> None:
        self.stats.connected = True
        self.stats.connects += 1
        await self._put_wait(Received(LinkEvent(True, self.describe()), time.monotonic()))
        await self._put_wait(Received(self.hello, time.monotonic()))
        self.stats.messages_in += 1
        wall0 = time.monotonic()
        k0 = 0
        if self.speed is not None and self._sink is not None:
            k0 = await self._paced_into_sink(0, wall0)
        for k in range(k0, len(self.schedule)):  # the queue (as fast as possible, or no sink)
            t_last, hello_due, b = self.schedule[k]
            if self.speed is not None:
                delay = wall0 + t_last / self.speed - time.monotonic()
                if delay > 0:
                    await asyncio.sleep(delay)
            elif k % 64 == 0:
                await asyncio.sleep(0)
            if hello_due:
                await self._put_wait(Received(self.hello, time.monotonic()))
            await self._put_wait(Received(b, time.monotonic()))
            self.stats.messages_in += 1
            self.sent += 1
        self.stats.connected = False
        self.done.set()
        await self._put_wait(Received(LinkEvent(False, "replay finished"), time.monotonic()))
        self._closed = True
        await self._put_wait(None)
