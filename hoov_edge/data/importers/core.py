"""Recordings -> session files: the part every importer shares (numpy only).

An importer hands :func:`write_recording` up to four time-stamped **streams** as iterators of blocks
(``t`` (n,) s on that stream's own clock, ``values`` (n, k)), in the input frame:

* ``imu``  (required): acc (3, m/s^2), gyro (3, rad/s), sensor frame;
* ``gt``   (optional): wrist position (3) and rotation (4, w x y z) [, movement flag]; NaN = not seen;
* ``head`` (optional): head position (3), rotation (4);
* ``hand`` (optional): tracked flag, wrist position (3), rotation (4).

What happens, block by block (memory stays bounded by the block size, whatever the file size):

1. **Cleaning** per stream: a row whose timestamp is not after every earlier one (duplicate or going
   backwards) is skipped and counted; a row with a non-finite value is skipped and counted (IMU, head),
   kept as "not seen" (gt: every gt column NaN), or marked untracked (hand). A stream whose iterator
   raises :class:`InputDamaged` ends there, and so does the session (``meta['import']['stopped']``).
2. **Clock alignment**: the IMU clock is moved onto the ground-truth clock by the lag that maximises the
   normalised cross-correlation of the angular-rate magnitude (|gyro| against the rate of the ground-truth
   rotation; independent of the mount), estimated on the first ``align_s`` seconds, searched within
   ``max_lag_s``; reported with its correlation peak, refused below :data:`MIN_PEAK` or on the edge of
   the search range (unseen rows are left out of it). Or a given offset, or none. Head/hand and ground
   truth are taken as one clock (give ``gt_offset_s`` otherwise).
3. **Frames**: :mod:`hoov_edge.data.importers.frames` (the one place that states them).
4. **Resampling**: the IMU goes onto a uniform grid at the model's rate (427 Hz) with the runtime's own
   resampler (:class:`hoov_edge.runtime.resample_imu.ImuResampler`, linear, restarted after gaps); the
   ground truth is interpolated at the grid times (linear position, slerp rotation; NaN across a gap
   longer than ``gt_max_gap_s`` or next to an unseen sample).
5. **Headset**: recorded head/hand rows are written as they are (their own times); without them a
   *synthetic* headset can be made from the ground truth (:class:`SyntheticHeadset`): a static head
   behind and above the hand looking at it, a 72 Hz hand stream tracked except inside an imposed
   out-of-view schedule (:class:`Schedule`).

The session is written as it goes (one chunk per block), so damage late in an input leaves a valid
session up to it; the counts are in ``meta['import']``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as g
from hoov_edge.data.importers import frames as fr
from hoov_edge.data.session import SessionWriter

if TYPE_CHECKING:
    from hoov_edge.fusion.acccal import AccCorrection
    from hoov_edge.fusion.gyrocal import Matrix3

F64 = NDArray[np.float64]
MODEL_RATE = 427.0  # Hz, the networks' IMU rate (hoov_edge.model.config.ModelConfig.sample_rate)
Block = tuple[F64, F64]  # t (n,), values (n, k)

WIDTH = {"imu": 6, "gt": 7, "head": 7, "hand": 8}


class ImportFailed(ValueError):
    """An input that cannot be imported at all (missing columns, no IMU rows, unknown format...)."""


class InputDamaged(ImportFailed):
    """Raised by a stream's iterator after its last good block: the input is damaged there (unreadable
    bytes, an over-long line, a cut file). The import stops at it: ``meta.import.stopped``, exit 1."""


IMU_RATE_RANGE = (20.0, 20_000.0)  # Hz: an input IMU rate outside it is refused (wrong --time-unit?)
MIN_PEAK = 0.7  # automatic clock alignment: a correlation peak below it is refused (docs/session-format.md)
ALIGN_GRID_HZ = 200.0  # the clock alignment's lag grid (estimate_clock_offset; its search-range edge)


@dataclass
class ImportOptions:
    out: str
    user: str
    split: str = "test"
    world: str = "yup"  # input world frame (frames.WORLDS)
    length_unit: str = "m"
    mount: str | None = None  # known wrist -> sensor mount: box / forearm / w,x,y,z
    gt_frame: str = (
        "sensor"  # the ground-truth rotation is the sensor's (rigid body on the IMU) or the wrist's
    )
    align: str = "auto"  # auto (gt angular rate) / check (estimate, report, not apply) / none / seconds
    align_s: float = 60.0
    max_lag_s: float = 2.0
    gt_offset_s: float = 0.0
    gt_max_gap_s: float = 0.1
    rate: float = MODEL_RATE
    imu_max_gap_s: float = 0.05
    headset: str = "auto"  # auto (recorded if given, else synthetic) / recorded / synthetic / none
    head_offset: tuple[float, float, float] = (0.0, 0.35, 0.45)  # m from the mean hand: right, up, behind
    head_facing: str = "forearm"  # "behind" is along the mean forearm (wrist +y, horizontal), or "world" +z
    headset_rate: float = 72.0
    # synthetic headset's hand tracking: the pose it reports at a frame is the ground truth this many
    # seconds earlier, with white noise (m, deg); 0, 0, 0: ideal tracking
    hand_latency_s: float = 0.0
    hand_noise: tuple[float, float] = (0.0, 0.0)
    schedule_seed: int = 0
    schedule_out_s: tuple[float, float] = (1.0, 5.0)
    schedule_in_s: tuple[float, float] = (2.0, 4.0)
    foxglove_rate: float = 30.0  # Hz of the Foxglove pose channels (0: none)
    # the IMU's full scales (+-g, +-dps): meta.device.acc_full_scale_g / gyro_full_scale_dps, the EKF's
    # rails (fusion.pipeline.fuse_config_for); None states none (the fusion assumes +-8 g / +-2000 dps)
    imu_full_scale: tuple[float, float] | None = None
    # the IMU's gyro calibration P (3 rows of 3; hoov_edge.fusion.gyrocal): meta.device.gyro_correction
    gyro_correction: Matrix3 | None = None
    # its accelerometer calibration (P rows, offset m/s^2; hoov_edge.fusion.acccal):
    # meta.device.acc_correction
    acc_correction: AccCorrection | None = None
    extra_meta: dict[str, object] = field(default_factory=dict)


@dataclass
class ImportReport:
    out: str
    rows_in: dict[str, int] = field(default_factory=dict)
    skipped: dict[str, dict[str, int]] = field(default_factory=dict)
    imu_rate_in_hz: float | None = None
    imu_samples_out: int = 0
    clock: dict[str, object] = field(default_factory=dict)
    headset: str = "none"
    out_of_view_intervals: int = 0
    stopped: str | None = None
    warnings: list[str] = field(default_factory=list)  # imported, but probably not what was meant

    def to_json(self) -> dict[str, object]:
        return {
            "rows_in": self.rows_in,
            "skipped": self.skipped,
            "imu_rate_in_hz": self.imu_rate_in_hz,
            "imu_samples_out": self.imu_samples_out,
            "clock": self.clock,
            "headset": self.headset,
            "out_of_view_intervals": self.out_of_view_intervals,
            "stopped": self.stopped,
            "warnings": self.warnings,
        }

    def summary(self) -> str:
        kept = "nonfinite_kept_untracked"  # counted with the skipped rows, but kept (untracked)
        sk = ", ".join(
            f"{s} " + " ".join(f"{k} {v}" for k, v in d.items() if v and k != kept)
            for s, d in self.skipped.items()
            if any(v for k, v in d.items() if k != kept)
        )
        untracked = ", ".join(f"{s} {d[kept]}" for s, d in self.skipped.items() if d.get(kept))
        c = self.clock
        clock = (
            f"IMU clock {c['imu_offset_s']:+.4f} s ({c['method']}"
            + (f", estimated {c['estimated_s']:+.4f} s" if c.get("estimated_s") is not None else "")
            + (f", correlation {c['peak']:.3f}" if c.get("peak") is not None else "")
            + ")"
        )
        rate = f"{self.imu_rate_in_hz:.1f}" if self.imu_rate_in_hz else "?"
        return (
            f"import: {self.out}: {self.imu_samples_out} IMU samples at {MODEL_RATE:g} Hz (input {rate} Hz), "
            f"{clock}, headset {self.headset}, {self.out_of_view_intervals} imposed out-of-view intervals; "
            f"rows in {self.rows_in}; skipped {sk or 'none'}"
            + (f"; kept as untracked (non-finite pose): {untracked}" if untracked else "")
            + (f"; WARNING: {c['warning']}" if c.get("warning") else "")
            + "".join(f"; WARNING: {w}" for w in self.warnings)
            + (f"; STOPPED: {self.stopped}" if self.stopped else "")
        )


# ---------------------------------------------------------------------------------------------- cleaning
class Cursor:
    """Buffered, cleaned rows of one stream; pulls blocks from the importer's iterator on demand."""

    def __init__(self, name: str, blocks: Iterator[Block], nan_policy: str, report: ImportReport) -> None:
        self.name = name
        self._it = blocks
        self.nan_policy = nan_policy  # skip / keep / untrack
        self.t = np.zeros(0)
        self.v = np.zeros((0, WIDTH[name]))
        self.done = False
        self._last = -math.inf
        self.counts = report.skipped.setdefault(
            name, {"duplicate_t": 0, "backwards_t": 0, "nonfinite": 0, "bad_lines": 0}
        )
        self.stop_t: float | None = None  # the last good row's time when the input is damaged after it
        self._report = report
        report.rows_in.setdefault(name, 0)

    def _clean(self, t: F64, v: F64) -> Block:
        t = np.asarray(t, np.float64).reshape(-1)
        v = np.asarray(v, np.float64).reshape(len(t), -1)
        self._report.rows_in[self.name] += len(t)
        bad_t = ~np.isfinite(t)
        self.counts["nonfinite"] += int(bad_t.sum())
        t, v = t[~bad_t], v[~bad_t]
        if self.nan_policy == "skip":
            ok = np.all(np.isfinite(v), axis=1)
            self.counts["nonfinite"] += int((~ok).sum())
            t, v = t[ok], v[ok]
        elif self.nan_policy == "untrack":
            ok = np.all(np.isfinite(v[:, 1:]), axis=1) & np.isfinite(v[:, 0])
            v = v.copy()
            tracked = (v[:, 0] > 0.5) & ok
            # kept, as untracked frames (not skipped): their own count
            n_bad = int(((v[:, 0] > 0.5) & ~ok).sum())
            self.counts["nonfinite_kept_untracked"] = self.counts.get("nonfinite_kept_untracked", 0) + n_bad
            v[:, 0] = tracked
            v[~tracked, 1:] = np.nan
        if len(t) == 0:
            return t, v
        cm = np.maximum.accumulate(np.concatenate(([self._last], t)))[:-1]
        keep = t > cm
        self.counts["duplicate_t"] += int((t == cm).sum())
        self.counts["backwards_t"] += int((t < cm).sum())
        t, v = t[keep], v[keep]
        if len(t):
            self._last = float(t[-1])
        return t, v

    def pull(self) -> bool:
        """One more block into the buffer; False at the end of the stream."""
        if self.done:
            return False
        try:
            t, v = next(self._it)
        except StopIteration:
            self.done = True
            return False
        except InputDamaged as exc:  # the rows before the damage are in; the stream ends there
            self.done = True
            self.stop_t = self._last
            at = f"t = {self._last:.3f} s" if math.isfinite(self._last) else "its start"
            msg = f"{exc}; the {self.name} stream ends at {at} (its own clock)"
            self._report.stopped = msg if self._report.stopped is None else f"{self._report.stopped}; {msg}"
            return False
        finally:
            self.counts["bad_lines"] = int(getattr(self._it, "bad_lines", 0))
        t, v = self._clean(t, v)
        if len(t):
            if len(self.t) == 0:
                self.t, self.v = t, v
            else:
                self.t = np.concatenate((self.t, t))
                self.v = np.concatenate((self.v, v))
        return True

    def fill_until(self, t_end: float) -> None:
        while (len(self.t) == 0 or self.t[-1] < t_end) and self.pull():
            pass

    def fill_span(self, span: float) -> None:
        while (len(self.t) == 0 or self.t[-1] - self.t[0] < span) and self.pull():
            pass

    def take_until(self, t_end: float) -> Block:
        """Remove and return the rows with ``t <= t_end``."""
        k = int(np.searchsorted(self.t, t_end, side="right"))
        out = (self.t[:k], self.v[:k])
        self.t, self.v = self.t[k:], self.v[k:]
        return out

    def drop_before(self, t0: float) -> None:
        """Forget rows before ``t0`` but keep the last one at or before it (for interpolation)."""
        k = int(np.searchsorted(self.t, t0, side="right")) - 1
        if k > 0:
            self.t, self.v = self.t[k:], self.v[k:]


# ------------------------------------------------------------------------------------------- alignment
def _rate_of_quats(t: F64, q: F64) -> tuple[F64, F64]:
    """Angular-rate magnitude (rad/s) at the mid-points of consecutive rotations (NaN where unseen)."""
    d = g.quat_mul(g.quat_conj(q[:-1]), q[1:])
    ang = 2.0 * np.arccos(np.clip(np.abs(d[:, 0]), 0.0, 1.0))
    dt = np.diff(t)
    return 0.5 * (t[1:] + t[:-1]), ang / np.where(dt > 0, dt, np.nan)


def _interp_seen(tg: F64, t: F64, y: F64) -> F64:
    """``y(t)`` linearly at ``tg``, NaN outside and inside gaps (non-finite ``y`` or missing samples longer
    than 2.5 typical steps): nothing is bridged across what was not seen."""
    fin = np.isfinite(y)
    step = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
    t, y = t[fin], y[fin]
    if len(t) < 2:
        return np.full(len(tg), np.nan)
    out = np.interp(tg, t, y, left=np.nan, right=np.nan)
    k = np.clip(np.searchsorted(t, tg), 1, len(t) - 1)
    out[(t[k] - t[k - 1]) > 2.5 * step] = np.nan
    return out


def estimate_clock_offset(
    t_imu: F64, gyro: F64, t_ref: F64, q_ref: F64, max_lag_s: float = 2.0, grid_hz: float = ALIGN_GRID_HZ
) -> tuple[float, float]:
    """Offset ``d`` (s) that puts the IMU clock on the reference clock (``t_imu + d``), and the normalised
    cross-correlation at it, from |gyro| against the angular rate of the reference rotations."""
    tr, wr = _rate_of_quats(t_ref, q_ref)
    wi = np.linalg.norm(gyro, axis=1)
    lo = max(t_imu[0], tr[0] - max_lag_s)
    hi = min(t_imu[-1], tr[-1] + max_lag_s)
    if hi - lo < 4 * max_lag_s:
        raise ImportFailed(
            f"clock alignment: IMU and ground truth overlap {max(hi - lo, 0):.1f} s, "
            f"need > {4 * max_lag_s:g} s (4 x --max-lag); give the offset (--align SECONDS) or --align none"
        )
    tg = np.arange(lo - max_lag_s, hi + max_lag_s, 1.0 / grid_hz)
    a = _interp_seen(tg, t_imu, wi)
    b = _interp_seen(tg, tr, wr)  # masked where the truth is not seen: left out of the correlation
    ma, mb = np.isfinite(a), np.isfinite(b)
    a = np.where(ma, a - np.nanmean(a), 0.0)
    b = np.where(mb, b - np.nanmean(b), 0.0)
    n = len(tg)
    nfft = 1 << math.ceil(math.log2(2 * n))
    fa, fb = np.fft.rfft(a, nfft), np.fft.rfft(b, nfft)
    cc = np.fft.irfft(fb * np.conj(fa), nfft)  # cc[k] = sum_i b[i + k] a[i]
    ea = np.fft.irfft(np.fft.rfft(mb.astype(float), nfft) * np.conj(np.fft.rfft(a * a, nfft)), nfft)
    eb = np.fft.irfft(np.fft.rfft(b * b, nfft) * np.conj(np.fft.rfft(ma.astype(float), nfft)), nfft)
    m = round(max_lag_s * grid_hz)
    lags = np.arange(-m, m + 1)
    num = cc[lags % nfft]
    den = np.sqrt(np.maximum(ea[lags % nfft], 1e-12) * np.maximum(eb[lags % nfft], 1e-12))
    r = num / den
    k = int(np.argmax(r))
    frac = 0.0
    if 0 < k < len(r) - 1:
        y0, y1, y2 = r[k - 1], r[k], r[k + 1]
        den2 = y0 - 2 * y1 + y2
        frac = 0.5 * (y0 - y2) / den2 if abs(den2) > 1e-12 else 0.0
    return float((lags[k] + frac) / grid_hz), float(r[k])


# ------------------------------------------------------------------------------------ synthetic headset
@dataclass
class Schedule:
    """Imposed out-of-view intervals: out for U(out_s) s, then tracked for U(in_s) s, repeated, starting
    only at a sample where the ground truth is seen (and in the movement phase, where the input marks
    one). Deterministic in ``seed``; generated lazily in time order."""

    seed: int = 0
    out_s: tuple[float, float] = (1.0, 5.0)
    in_s: tuple[float, float] = (2.0, 4.0)
    intervals: list[tuple[float, float]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._rng = np.random.default_rng(self.seed)
        self._next_start: float | None = None
        self._cur: tuple[float, float] | None = None

    def tracked(self, t: F64, may_start: NDArray[np.bool_]) -> NDArray[np.bool_]:
        """Tracked flags for frame times ``t`` (increasing, after all earlier calls)."""
        out = np.ones(len(t), bool)
        for i in range(len(t)):
            ti = float(t[i])
            if self._next_start is None:
                self._next_start = ti + float(self._rng.uniform(*self.in_s))
            if self._cur is not None:
                if ti < self._cur[1]:
                    out[i] = False
                    continue
                self._cur = None
                self._next_start = ti + float(self._rng.uniform(*self.in_s))
            if ti >= self._next_start and may_start[i]:
                self._cur = (ti, ti + float(self._rng.uniform(*self.out_s)))
                self.intervals.append(self._cur)
                out[i] = False
        return out


@dataclass
class SyntheticHeadset:
    """A static head ``offset`` (m: right, up, behind) from the mean hand position, looking at it, and a
    hand stream at ``rate`` Hz that reports the ground-truth wrist pose except inside the imposed
    :class:`Schedule`: by default ideal (no latency, no noise); with ``latency`` (s) the pose of each frame
    is the ground truth that long before its time stamp, and ``noise`` (m, deg) adds white position and
    rotation noise (the simulator's headset: 20-45 ms, 3 mm, 1.5 deg; ``hoov_edge.sim.headset``).

    ``behind`` is the horizontal unit vector the offset's third component runs along (world +z, or the
    mean forearm direction: see :func:`forearm_direction`); "right" is ``up x behind``."""

    centre: F64
    offset: tuple[float, float, float]
    rate: float
    schedule: Schedule
    behind: F64 = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    facing: str = "world"
    latency: float = 0.0
    noise: tuple[float, float] = (0.0, 0.0)

    @property
    def head_pos(self) -> F64:
        b = np.asarray(self.behind, np.float64)
        right = np.cross(np.array([0.0, 1.0, 0.0]), b)
        up = np.array([0.0, self.offset[1], 0.0])
        return self.centre + self.offset[0] * right + up + self.offset[2] * b

    @property
    def head_quat(self) -> F64:
        d = self.centre - self.head_pos  # look direction (head -z)
        pitch = math.atan2(d[1], math.hypot(d[0], d[2]))
        yaw = math.atan2(-d[0], -d[2])
        q_yaw = g.quat_from_axis_angle(np.array([0.0, 1.0, 0.0]), yaw)
        q_pitch = g.quat_from_axis_angle(np.array([1.0, 0.0, 0.0]), pitch)
        return g.quat_mul(q_yaw, q_pitch)

    def meta(self) -> dict[str, object]:
        return {
            "kind": "synthetic",
            "head_pos": self.head_pos.tolist(),
            "head_quat": self.head_quat.tolist(),
            "offset_right_up_behind_m": list(self.offset),
            "facing": self.facing,
            "behind_axis": [float(v) for v in self.behind],
            "rate_hz": self.rate,
            "hand": (
                "ground-truth wrist pose at frame times, no latency or noise"
                if self.latency == 0.0 and self.noise == (0.0, 0.0)
                else "ground-truth wrist pose at frame time - latency, plus white noise"
            ),
            "hand_latency_s": self.latency,
            "hand_noise_m_deg": list(self.noise),
            "schedule": {
                "seed": self.schedule.seed,
                "out_s": list(self.schedule.out_s),
                "in_s": list(self.schedule.in_s),
            },
        }


# ------------------------------------------------------------------------------------------ the writer
def _interp_gt(tg: F64, t: F64, v: F64, max_gap: float) -> F64:
    """Ground truth (pos 3, quat 4, [movement]) at times ``tg``; NaN where not bracketed closely."""
    out = np.full((len(tg), v.shape[1]), np.nan)
    if len(t) < 2:
        return out
    k = np.searchsorted(t, tg, side="right") - 1
    ok = (k >= 0) & (k < len(t) - 1)
    k = np.clip(k, 0, len(t) - 2)
    t0, t1 = t[k], t[k + 1]
    ok &= (t1 - t0) <= max_gap
    w = np.clip((tg - t0) / np.where(t1 > t0, t1 - t0, 1.0), 0.0, 1.0)
    a, b = v[k], v[k + 1]
    ok &= np.all(np.isfinite(a[:, :7]), axis=1) & np.all(np.isfinite(b[:, :7]), axis=1)
    pos = a[:, :3] + w[:, None] * (b[:, :3] - a[:, :3])
    qa = np.where(ok[:, None], a[:, 3:7], [1.0, 0, 0, 0])
    qb = np.where(ok[:, None], b[:, 3:7], [1.0, 0, 0, 0])
    quat = g.slerp(qa, qb, w)
    out[ok, :3] = pos[ok]
    out[ok, 3:7] = quat[ok]
    if v.shape[1] > 7:
        near = np.where(w < 0.5, a[:, 7], b[:, 7])
        out[:, 7] = np.where(ok, near, np.nan)
    return out


def _noisy(rng: np.random.Generator, p: F64, q: F64, noise: tuple[float, float]) -> tuple[F64, F64]:
    """White position (m) and rotation (deg, a random rotation vector per frame) noise on poses."""
    n = len(p)
    pn = p + rng.normal(0.0, noise[0], (n, 3))
    dq = g.quat_from_rotvec(rng.normal(0.0, math.radians(noise[1]), (n, 3)))
    return pn, g.quat_normalize(g.quat_mul(q, dq))


def forearm_direction(q_wrist: F64) -> F64 | None:
    """The mean horizontal direction of the wrist's +y axis (along the forearm, towards the elbow and the
    body) over the finite rows of ``q_wrist`` (n, 4), y-up world; None when it is not defined (no rows,
    or a forearm that points up or down on average)."""
    q = np.asarray(q_wrist, np.float64)
    q = q[np.all(np.isfinite(q), axis=1)]
    if len(q) == 0:
        return None
    y = g.quat_rotate(g.quat_normalize(q), np.array([0.0, 1.0, 0.0])).mean(axis=0)
    h = np.array([y[0], 0.0, y[2]])
    n = float(np.linalg.norm(h))
    return h / n if n > 0.1 else None


def _wrist_and_sensor(q: F64, mount: F64 | None, gt_frame: str) -> tuple[F64, F64 | None]:
    """(wrist rotation, sensor rotation or None) from the ground-truth rotation ``q`` (y-up world)."""
    if gt_frame == "wrist":
        return q, None if mount is None else g.quat_mul(q, mount)
    return (q if mount is None else fr.wrist_from_sensor(q, mount)), q


def write_recording(
    streams: dict[str, Iterator[Block]],
    opts: ImportOptions,
    meta: dict[str, object],
    block_rows: int = 1 << 16,
) -> ImportReport:
    """Write one session file from importer streams (see the module docstring); returns the report."""
    from hoov_edge.runtime.resample_imu import ImuResampler

    if "imu" not in streams:
        raise ImportFailed("no IMU stream")
    if opts.split not in ("train", "val", "test"):
        raise ImportFailed(f"split {opts.split!r} is not train, val or test")
    if not opts.user:
        raise ImportFailed("a user id is required (it decides the split key of the session)")
    rep = ImportReport(out=opts.out)
    imu = Cursor("imu", streams["imu"], "skip", rep)
    gt = Cursor("gt", streams["gt"], "keep", rep) if "gt" in streams else None
    head = Cursor("head", streams["head"], "skip", rep) if "head" in streams else None
    hand = Cursor("hand", streams["hand"], "untrack", rep) if "hand" in streams else None
    mount = None if opts.mount is None else fr.parse_mount(opts.mount)
    fr.world_rotation(opts.world)
    fr.unit(fr.LENGTH_UNITS, opts.length_unit, "length")
    if opts.gt_frame not in ("sensor", "wrist"):
        raise ImportFailed(f"gt frame {opts.gt_frame!r} is not sensor or wrist")

    def world_pose(v: F64) -> tuple[F64, F64]:
        p, q = fr.to_world(v[:, 0:3], v[:, 3:7], opts.world, opts.length_unit)
        return p, q

    # --- prefix: clock offset, input rate, synthetic headset centre -------------------------------
    imu.fill_span(opts.align_s)
    if len(imu.t) < 2:
        raise ImportFailed("fewer than 2 usable IMU rows")
    dts = np.diff(imu.t)
    rep.imu_rate_in_hz = float(1.0 / np.median(dts))
    if not IMU_RATE_RANGE[0] <= rep.imu_rate_in_hz <= IMU_RATE_RANGE[1]:
        raise ImportFailed(
            f"the IMU timestamps give {rep.imu_rate_in_hz:.3g} Hz (median step {np.median(dts):.3g} s), "
            f"not an IMU's {IMU_RATE_RANGE[0]:g} Hz - {IMU_RATE_RANGE[1] / 1000:g} kHz: are they in another "
            "unit? (csv: --time-unit s|ms|us|ns, default s)"
        )
    gt_off = float(opts.gt_offset_s)
    if gt is not None:
        gt.fill_span(opts.align_s)
    imu_off = 0.0
    if opts.align in ("auto", "check") and gt is not None:
        fin = np.all(np.isfinite(gt.v[:, 3:7]), axis=1)
        if fin.sum() < 10:
            raise ImportFailed("clock alignment: no ground-truth rotation in the first part of the recording")
        qg = np.full((len(gt.t), 4), np.nan)  # quat_normalize would make an unseen row the identity
        qg[fin] = g.quat_normalize(gt.v[fin, 3:7])
        imu_off, peak = estimate_clock_offset(imu.t, imu.v[:, 3:6] * 1.0, gt.t, qg, opts.max_lag_s)
        m = round(opts.max_lag_s * ALIGN_GRID_HZ)  # the estimator's last lag step
        edge = abs(imu_off) >= (m - 0.5) / ALIGN_GRID_HZ
        doubt = None
        if edge or not peak >= MIN_PEAK:
            doubt = (
                f"clock alignment: correlation peak {peak:.3f} at {imu_off:+.3f} s"
                + (f", on the edge of the search range (--max-lag {opts.max_lag_s:g})" if edge else "")
                + (f", below {MIN_PEAK:g}" if not peak >= MIN_PEAK else "")
                + ": not trusted. Check --time-unit / --gyro-unit, widen --max-lag, or give the offset "
                "(--align SECONDS) or --align none"
            )
        if doubt is not None and opts.align == "auto":
            raise ImportFailed(doubt)
        if opts.align == "check":
            rep.clock = {
                "method": "none (one clock); check by cross-correlation",
                "imu_offset_s": gt_off,
                "estimated_s": imu_off,
                "peak": peak,
            }
            if doubt is not None:
                rep.clock["warning"] = doubt
            imu_off = gt_off
        else:
            imu_off += gt_off
            rep.clock = {"method": "cross-correlation of angular rate", "imu_offset_s": imu_off, "peak": peak}
    elif opts.align not in ("auto", "check", "none"):
        try:
            imu_off = float(opts.align)
        except ValueError as exc:
            raise ImportFailed(f"--align {opts.align!r}: auto, none or an offset in seconds") from exc
        rep.clock = {"method": "given", "imu_offset_s": imu_off, "peak": None}
    else:
        rep.clock = {"method": "none (one clock assumed)", "imu_offset_s": 0.0, "peak": None}
    rep.clock["gt_offset_s"] = gt_off

    mode = opts.headset
    if mode == "auto":
        mode = (
            "recorded"
            if (head is not None or hand is not None)
            else ("synthetic" if gt is not None else "none")
        )
    if mode == "recorded" and head is None and hand is None:
        raise ImportFailed("--headset recorded: the input has no head or hand stream")
    if mode == "recorded" and hand is None:
        rep.warnings.append(
            "a recorded head stream but no hand stream: nothing is ever tracked, so nothing hands off "
            "(evaluate finds no out-of-view interval); give the hand stream or --headset synthetic"
        )
    elif mode == "recorded" and head is None:
        rep.warnings.append(
            "a recorded hand stream but no head stream: the networks need the head pose (no hand-off is "
            "made without it); give the head stream or --headset synthetic"
        )
    if mode == "synthetic" and gt is None:
        raise ImportFailed("--headset synthetic needs ground truth")
    synth: SyntheticHeadset | None = None
    noise_rng = np.random.default_rng([int(opts.schedule_seed), 7])  # the synthetic hand's noise
    if mode == "synthetic":
        assert gt is not None
        p, qw = world_pose(gt.v)
        fin = np.all(np.isfinite(p), axis=1)
        if not fin.any():
            raise ImportFailed(
                "synthetic headset: no ground-truth position in the first part of the recording"
            )
        if opts.head_facing not in ("forearm", "world"):
            raise ImportFailed(f"--head-facing {opts.head_facing!r}: forearm or world")
        behind = np.array([0.0, 0.0, 1.0])
        facing = "world"
        if opts.head_facing == "forearm":
            d = forearm_direction(_wrist_and_sensor(qw, mount, opts.gt_frame)[0])
            if d is not None:
                behind, facing = d, "forearm"
        synth = SyntheticHeadset(
            np.mean(p[fin], axis=0),
            opts.head_offset,
            opts.headset_rate,
            Schedule(opts.schedule_seed, opts.schedule_out_s, opts.schedule_in_s),
            behind,
            facing,
            float(opts.hand_latency_s),
            (float(opts.hand_noise[0]), float(opts.hand_noise[1])),
        )
        if not (0.0 <= synth.latency <= 1.0 and all(0.0 <= v < 1e3 for v in synth.noise)):
            raise ImportFailed("synthetic headset: hand latency must be 0-1 s and the noise >= 0")
    rep.headset = mode

    session_meta = {
        "source": "import",
        "user": opts.user,
        "split": opts.split,
        "import": {},
        "device": {"odr_nominal_hz": opts.rate},
        **opts.extra_meta,
        **meta,
    }
    if mount is not None:
        device = session_meta["device"]
        assert isinstance(device, dict)
        device["mount_quat_wrist"] = mount.tolist()
    if opts.imu_full_scale is not None:
        from hoov_edge.fusion.pipeline import IMU_RANGE_KEYS, imu_ranges_of

        device = session_meta["device"]
        assert isinstance(device, dict)
        device.update((k, float(v)) for k, v in zip(IMU_RANGE_KEYS, opts.imu_full_scale, strict=True))
        try:
            imu_ranges_of(session_meta)  # the fusion's own check of a stated full scale
        except ValueError as exc:
            raise ImportFailed(f"IMU full scale {opts.imu_full_scale}: {exc}") from None
    if opts.gyro_correction is not None or opts.acc_correction is not None:
        from hoov_edge.fusion.pipeline import acc_correction_of, correction_meta, gyro_correction_of

        device = session_meta["device"]
        assert isinstance(device, dict)
        device.update(correction_meta(opts.gyro_correction, opts.acc_correction))
        try:  # the fusion's own checks of what it will read back
            gyro_correction_of(session_meta)
            acc_correction_of(session_meta)
        except ValueError as exc:
            raise ImportFailed(str(exc)) from None
    if synth is not None:
        session_meta["headset"] = synth.meta()
    resampler = ImuResampler(opts.rate, opts.imu_max_gap_s)
    next_frame = None
    stopped = None
    with SessionWriter(opts.out, session_meta) as w:
        fox = None
        if opts.foxglove_rate > 0:
            from hoov_edge.data.foxglove import FoxgloveWriter

            fox = FoxgloveWriter(w, opts.foxglove_rate)
        try:
            while True:
                while len(imu.t) < block_rows and imu.pull():
                    pass
                if len(imu.t) == 0:
                    break
                t_in, v_in = imu.take_until(imu.t[min(block_rows, len(imu.t)) - 1])
                rows: list[tuple[float, ...]] = []
                tt = (t_in + imu_off).tolist()
                vv = v_in.tolist()
                for i in range(len(tt)):
                    rows += resampler.push((tt[i], *vv[i]))
                arr = np.asarray(rows, np.float64).reshape(-1, 7)
                arr = arr[np.all(np.isfinite(arr), axis=1)]
                if len(arr) == 0:
                    continue
                t_hi = float(arr[-1, 0])
                if gt is not None:
                    gt.fill_until(t_hi - gt_off + opts.gt_max_gap_s)
                for c in (head, hand):
                    if c is not None:
                        c.fill_until(t_hi)
                # a damaged gt / head / hand input ends the session at its last good row (grid clock)
                stop = min(
                    (
                        c.stop_t + off
                        for c, off in ((gt, gt_off), (head, 0.0), (hand, 0.0))
                        if c is not None and c.stop_t is not None
                    ),
                    default=math.inf,
                )
                last_block = t_hi > stop
                if last_block:
                    arr = arr[arr[:, 0] <= stop]
                    if len(arr) == 0:
                        break
                tg = arr[:, 0]
                t_hi = float(tg[-1])
                gt_rows = None
                if gt is not None:
                    gtv = _interp_gt(tg - gt_off, gt.t, gt.v, opts.gt_max_gap_s)
                    p, q = world_pose(gtv)
                    unseen = ~(np.all(np.isfinite(p), axis=1) & np.all(np.isfinite(q), axis=1))
                    p[unseen], q[unseen], gtv[unseen] = np.nan, np.nan, np.nan  # not seen: NaN, all columns
                    gt_rows = (p, q, gtv)
                    gt.drop_before(t_hi - gt_off)
                w.write_imu(tg, arr[:, 1:4], arr[:, 4:7])
                if gt_rows is not None:
                    p, q, gtv = gt_rows
                    qwr, qse = _wrist_and_sensor(q, mount, opts.gt_frame)
                    w.write_gt(tg, p, qwr, imu_pos=None if qse is None else p, imu_quat=qse)
                    if fox is not None:
                        fox.poses("wrist_gt", tg, p, qwr)
                rep.imu_samples_out += len(tg)
                if head is not None:
                    ht, hv = head.take_until(t_hi)
                    if len(ht):
                        p, q = world_pose(hv)
                        w.write_head(ht, p, q)
                        if fox is not None:
                            fox.poses("head", ht, p, q)
                if hand is not None:
                    ht, hv = hand.take_until(t_hi)
                    if len(ht):
                        p, q = world_pose(hv[:, 1:8])
                        w.write_hand(ht, p, q, hv[:, 0] > 0.5)
                        if fox is not None:
                            fox.poses("wrist_tracked", ht, p, q)
                if synth is not None and gt_rows is not None:
                    if next_frame is None:
                        next_frame = float(tg[0])
                    ft = np.arange(next_frame, t_hi, 1.0 / synth.rate)
                    if len(ft):
                        next_frame = float(ft[-1] + 1.0 / synth.rate)
                        p, q, gtv = gt_rows
                        j = np.clip(np.searchsorted(tg, ft), 0, len(tg) - 1)
                        seen = np.all(np.isfinite(p[j]), axis=1) & np.all(np.isfinite(q[j]), axis=1)
                        may = seen & ((gtv[j, 7] > 0.5) if gtv.shape[1] > 7 else True)
                        tracked = synth.schedule.tracked(ft, may) & seen  # the schedule: frame times
                        if synth.latency > 0.0:  # the reported pose: the truth `latency` earlier
                            j = np.clip(np.searchsorted(tg, ft - synth.latency), 0, len(tg) - 1)
                        pj, qj = p[j], _wrist_and_sensor(q[j], mount, opts.gt_frame)[0]
                        if synth.noise != (0.0, 0.0):
                            pj, qj = _noisy(noise_rng, pj, qj, synth.noise)
                        tracked &= np.all(np.isfinite(pj), axis=1) & np.all(np.isfinite(qj), axis=1)
                        pj = np.where(tracked[:, None], pj, np.nan)
                        qj = np.where(tracked[:, None], qj, np.nan)
                        hp = np.repeat(synth.head_pos[None], len(ft), 0)
                        hq = np.repeat(synth.head_quat[None], len(ft), 0)
                        w.write_head(ft, hp, hq)
                        w.write_hand(ft, pj, qj, tracked)
                        if fox is not None:
                            fox.poses("head", ft, hp, hq)
                            fox.poses("wrist_tracked", ft, pj, qj)
                w.flush()
                if last_block:
                    break
        except (OSError, ValueError) as exc:  # damaged input part-way: keep what was written
            stopped = f"{type(exc).__name__}: {exc}"
        if stopped is not None:
            rep.stopped = stopped if rep.stopped is None else f"{rep.stopped}; {stopped}"
        if synth is not None:
            rep.out_of_view_intervals = len(synth.schedule.intervals)
            for a, b in synth.schedule.intervals:
                w.write_label("out_of_view", a, b, imposed=True)
        w.update_meta({"import": rep.to_json(), "duration_s": rep.imu_samples_out / opts.rate})
    return rep


def out_path(path: str | Path) -> str:
    p = Path(path)
    if p.suffix != ".mcap":
        raise ImportFailed(f"{p}: the output must be a .mcap session file")
    p.parent.mkdir(parents=True, exist_ok=True)
    return str(p)
