"""Device clock -> host clock, and stream health (losses from sequence numbers / sample indices).

``ClockModel`` fits ``host = offset + (1 + drift) * device`` online from (device time, host receive
time) pairs. Receive times are the true send times plus a delay that is never negative and jitters
upwards (USB polling, BLE connection events, the OS scheduler), so the fit follows the **lower
envelope**: observations are grouped into blocks of ``block_s`` device seconds, the minimum of
``host - device`` is kept per block, the drift is a robust slope through the block minima of the
last ``window_blocks`` blocks (Theil-Sen: the median of pairwise slopes, recomputed when a block
completes), and the offset puts the line under every kept minimum (the supporting
line of the envelope). A single late packet therefore never moves the model; an early-arriving packet
(impossible physically, but a backwards host clock step) lowers it at once.

``DeviceTimeline`` turns IMU_BATCH headers (first sample index, device ``t0`` ticks, ``period_ns``)
into per-sample host times, unwraps the 32-bit device time and sample index, and counts losses: lost
samples from index gaps (exact), lost frames from ``seq`` gaps, duplicates/out-of-order batches (dropped).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

U32 = 1 << 32
U16 = 1 << 16


class ClockModel:
    """Online lower-envelope linear fit of host time against device time (both seconds)."""

    def __init__(self, block_s: float = 0.5, window_blocks: int = 120, max_drift: float = 2e-3) -> None:
        if block_s <= 0 or window_blocks < 2:
            raise ValueError("block_s must be > 0 and window_blocks >= 2")
        self.block_s = float(block_s)
        self.window_blocks = int(window_blocks)
        self.max_drift = float(max_drift)
        self.reset()

    def reset(self) -> None:
        self._ref: float | None = None  # device time origin (keeps the numbers small)
        self._blocks: deque[tuple[float, float]] = deque(maxlen=self.window_blocks)
        self._cur_block: int | None = None
        self._cur_min: tuple[float, float] | None = None  # (device - ref, host - device) at block min
        self.offset = 0.0  # host time at device time ``ref``
        self.drift = 0.0  # host seconds per device second - 1
        self.observations = 0

    @property
    def ready(self) -> bool:
        return self.observations > 0

    def observe(self, device_t: float, host_t: float) -> None:
        """One (device time, host receive time) pair; ``host_t >= true host time`` of ``device_t``."""
        if not (math.isfinite(device_t) and math.isfinite(host_t)):
            return
        if self._ref is None:
            self._ref = device_t
        d = device_t - self._ref
        r = host_t - device_t
        blk = math.floor(d / self.block_s)
        self.observations += 1
        if self._cur_block is None or blk != self._cur_block:
            if self._cur_min is not None:
                self._blocks.append(self._cur_min)
                self._refit()
            self._cur_block = blk
            self._cur_min = (d, r)
        elif r < self._cur_min[1]:  # type: ignore[index]
            self._cur_min = (d, r)
        # the supporting line may only move down between refits (a late packet never raises it)
        if self.observations == 1:
            self.offset = r
        else:
            self.offset = min(self.offset, r - self.drift * d)

    def _refit(self) -> None:
        """On block completion: robust slope (Theil-Sen over block minima), then the supporting line."""
        pts = self._blocks
        if len(pts) >= 3:
            d = np.fromiter((p[0] for p in pts), float, len(pts))
            r = np.fromiter((p[1] for p in pts), float, len(pts))
            i, j = np.triu_indices(len(pts), k=1)
            dd = d[j] - d[i]
            ok = dd > 0.5 * self.block_s
            slope = float(np.median((r[j] - r[i])[ok] / dd[ok])) if np.any(ok) else 0.0
            slope = min(max(slope, -self.max_drift), self.max_drift)
            self.drift = slope
            cands = r - slope * d
            if self._cur_min is not None:
                cands = np.append(cands, self._cur_min[1] - slope * self._cur_min[0])
            self.offset = float(np.min(cands))

    def to_host(self, device_t: float | NDArray[np.float64]) -> float | NDArray[np.float64]:
        """Host time of a device time (vectorised)."""
        if self._ref is None:
            raise RuntimeError("ClockModel has no observations yet")
        d = np.asarray(device_t, dtype=np.float64) - self._ref
        out = d + self._ref + self.offset + self.drift * d
        return float(out) if out.ndim == 0 else out

    def to_host_list(self, device_t: list[float]) -> list[float]:
        """:meth:`to_host` of a few device times as Python floats (the same operations, no numpy: a
        wristband batch has <= 8 samples, where numpy's per-call cost is most of the work)."""
        ref = self._ref
        if ref is None:
            raise RuntimeError("ClockModel has no observations yet")
        off, dr = self.offset, self.drift
        return [(t - ref) + ref + off + dr * (t - ref) for t in device_t]


class IdentityClock(ClockModel):
    """``host = device + offset`` exactly (replays: the device clock *is* the stream timeline)."""

    def __init__(self, offset: float = 0.0) -> None:
        self._fixed = float(offset)
        super().__init__()

    def reset(self) -> None:
        super().reset()
        self.offset = self._fixed

    def observe(self, device_t: float, host_t: float) -> None:
        self.observations += 1

    def to_host(self, device_t: float | NDArray[np.float64]) -> float | NDArray[np.float64]:
        out = np.asarray(device_t, dtype=np.float64) + self._fixed
        return float(out) if out.ndim == 0 else out

    def to_host_list(self, device_t: list[float]) -> list[float]:
        f = self._fixed
        return [t + f for t in device_t]


@dataclass
class StreamHealth:
    """Counters for one wristband stream (all since the transport was opened)."""

    frames: int = 0  # IMU batches accepted
    samples: int = 0  # IMU samples accepted
    lost_samples: int = 0  # index gaps (exact)
    lost_frames: int = 0  # seq gaps
    duplicates: int = 0  # batches with an index already seen (dropped)
    restarts: int = 0  # STREAM_START or a large jump: timeline reset
    decode_errors: int = 0  # frames the codec rejected (CRC, COBS, length, ...)

    @property
    def loss(self) -> float:
        tot = self.samples + self.lost_samples
        return self.lost_samples / tot if tot else 0.0


@dataclass
class TimedBatch:
    """An IMU batch placed on the host timeline. The times are Python lists (the pipeline walks them
    sample by sample); ``index`` / ``device_t`` / ``host_t`` are the same as arrays."""

    first_index: int  # unwrapped index of the first sample
    device_s: list[float]  # unwrapped device seconds (n)
    host_s: list[float]  # host seconds (n), increasing
    gap: int  # samples lost just before this batch

    @property
    def n(self) -> int:
        return len(self.host_s)

    @property
    def index(self) -> NDArray[np.int64]:
        return np.arange(self.first_index, self.first_index + len(self.host_s), dtype=np.int64)

    @property
    def device_t(self) -> NDArray[np.float64]:
        return np.array(self.device_s, dtype=np.float64)

    @property
    def host_t(self) -> NDArray[np.float64]:
        return np.array(self.host_s, dtype=np.float64)


class DeviceTimeline:
    """Per-sample host times and loss accounting for IMU_BATCH frames (see PROTOCOL.md section 2)."""

    def __init__(
        self,
        tick_ns: int = 1000,
        max_gap_s: float = 5.0,
        clock: ClockModel | None = None,
        health: StreamHealth | None = None,
    ) -> None:
        self.tick_s = tick_ns * 1e-9
        self.max_gap_s = max_gap_s
        self.clock = clock or ClockModel()
        self.health = health or StreamHealth()
        self._reset_state()

    def _reset_state(self) -> None:
        self._last_index: int | None = None  # unwrapped index of the last accepted sample
        self._last_ticks: int | None = None  # unwrapped device ticks of the last batch's t0
        self._last_seq: int | None = None
        self._last_host_out = -math.inf
        self._period_est: float | None = None

    def set_tick_ns(self, tick_ns: int) -> None:
        if tick_ns <= 0:
            raise ValueError("tick_ns must be positive")
        self.tick_s = tick_ns * 1e-9

    def restart(self) -> None:
        """Stream restarted (STREAM_START, reconnect): forget indices and the clock fit."""
        self._reset_state()
        self.clock.reset()
        self.health.restarts += 1

    @property
    def sample_rate_host(self) -> float | None:
        """True sample rate in host seconds (Hz) from the device's period and the clock drift."""
        if self._period_est is None:
            return None
        return 1.0 / (self._period_est * (1.0 + self.clock.drift))

    @staticmethod
    def _signed_delta(raw: int, ref: int, mod: int) -> int:
        """``raw - ref`` modulo ``mod``, as the signed value nearest zero."""
        return ((raw - ref + mod // 2) % mod) - mod // 2

    def add_batch(
        self,
        first_sample_index: int,
        n: int,
        t0_ticks: int,
        period_ns: int,
        host_recv: float,
        seq: int | None = None,
        stream_start: bool = False,
    ) -> TimedBatch | None:
        """Place one batch on the host timeline; ``None`` for a duplicate / out-of-order batch."""
        if n <= 0 or period_ns <= 0:
            raise ValueError("batch needs n >= 1 and period_ns > 0")
        if stream_start and self._last_index is not None:
            self.restart()
        # unwrap the 32-bit index and device time against the last accepted values
        expected = None if self._last_index is None else self._last_index + 1
        idx0 = (
            first_sample_index
            if expected is None
            else expected + self._signed_delta(first_sample_index, expected, U32)
        )
        if expected is not None and idx0 + n - 1 <= self._last_index:  # type: ignore[operator]
            self.health.duplicates += 1
            return None
        # unwrap device time
        if self._last_ticks is None:
            ticks = t0_ticks
        else:
            ticks = self._last_ticks + self._signed_delta(t0_ticks, self._last_ticks % U32, U32)
        period_s = period_ns * 1e-9
        gap = 0
        if expected is not None:
            gap = idx0 - expected
            if gap < 0:  # overlap: keep only the new samples
                skip = -gap
                idx0 += skip
                ticks += round(skip * period_ns * 1e-9 / self.tick_s)
                n -= skip
                gap = 0
            if gap * period_s > self.max_gap_s:  # treat as a new stream
                self.restart()
                return self.add_batch(first_sample_index, n, t0_ticks, period_ns, host_recv, seq, False)
        if seq is not None:
            if self._last_seq is not None:
                ds = (seq - self._last_seq) % U16
                if 1 < ds < U16 // 2:
                    self.health.lost_frames += ds - 1
            self._last_seq = seq
        self._last_index = idx0 + n - 1
        self._last_ticks = ticks
        self._period_est = period_s if self._period_est is None else 0.99 * self._period_est + 0.01 * period_s
        # plain floats, the same operations as the array form (device = t0 + k period; host = clock,
        # capped at the receive time, strictly increasing): numpy costs more than the math for n <= 8
        t0 = ticks * self.tick_s
        dev = [t0 + float(k) * period_s for k in range(n)]
        # the last sample of the batch was complete when the batch was sent: host_recv >= its host time
        self.clock.observe(dev[-1], host_recv)
        host = self.clock.to_host_list(dev)
        last = self._last_host_out
        # never in the future of the receive time, never backwards
        if not isinstance(self.clock, IdentityClock):
            host = [h if h < host_recv or h != h else host_recv for h in host]
        for k, h in enumerate(host):
            lo = last + 1e-6 * (k + 1.0)
            if not (h >= lo or h != h):  # np.maximum(h, lo), NaN-propagating like it
                host[k] = lo
        self._last_host_out = host[-1]
        self.health.frames += 1
        self.health.samples += n
        self.health.lost_samples += gap
        return TimedBatch(first_index=idx0, device_s=dev, host_s=host, gap=int(gap))
