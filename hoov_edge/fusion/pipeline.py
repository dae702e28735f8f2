"""The one fusion pipeline used by training, evaluation and the live runtime.

Per IMU sample ``i`` (time ``t_i``), in this order:

1. **Headset frames due**: every pushed head / hand frame with ``t_f + latency <= t_i`` that has not been
   applied yet is applied, in timestamp order (head before hand at equal stamps). A head frame enters the
   causal resampler. A hand frame sets the tracked flag; a *tracked* one is appended to the S history
   (paired with the latest applied head frame at or before it), feeds the mount estimator with the EKF
   orientation of the latest IMU sample at or before ``t_f``, and -- once the mount is calibrated --
   becomes an EKF orientation update ``q_hand * q_mount``, carried forward from ``t_f`` to the current
   state by the EKF's propagation since then, without the orientation updates applied in between.
2. **EKF step** with the IMU sample.
3. **Head pose** = the causal spline at ``t_i - delay`` over the applied head frames.
4. **Wrist orientation** = ``q_ekf * conj(q_mount)``; **pinch** detector step.
5. While out of view: the **X row** in the hand-off frame.

The streaming :class:`StreamingFusion` holds pushed frames in a queue and applies them by that rule, so the
order in which the caller pushes frames and samples does not matter as long as every frame is pushed
before the first IMU sample it is due for (a later frame is still applied, but counted as ``late_frames``).
:func:`fuse_session` (batch) runs the same steps over whole arrays; a test replays a stream with frames
pushed at random points inside their window and asserts identical arrays.
"""

from __future__ import annotations

import bisect
import heapq
import math
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge import geometry as g
from hoov_edge.fusion import acccal, gyrocal
from hoov_edge.fusion import features as F
from hoov_edge.fusion import native as _native
from hoov_edge.fusion.ekf import DEG, GRAVITY, EKFConfig, OrientationEKF
from hoov_edge.fusion.mount import NOMINAL_MOUNT, MountConfig, MountEstimator
from hoov_edge.fusion.pinch import PinchConfig, PinchDetector
from hoov_edge.fusion.resample import FLAG_NONE, CausalHeadResampler, ResampleConfig

# The version of what fuse_session / StreamingFusion compute for the same inputs and config: part of the
# fused-window cache key (hoov_edge.data.dataset), so a cache made by another version is not reused.
# 2: hand measurements are carried forward without the orientation updates made since their frame time.
# 3: until the strap calibration completes the wrist orientation uses the nominal mount (or an estimate
#    near it), not the estimator's unchecked first guess.
# 4: the mount's eigen solve is plain float arithmetic (fusion.mount.top_eigen_sym4), not LAPACK's eigh,
#    whose last bits differ between CPUs, and a mount the pairs leave undetermined is the one nearest the
#    nominal (MountConfig.prior_weight): the same inputs give the same features on every machine.
# 5: clipped accelerometer samples enter the EKF's gravity low-pass at their measured value
#    (EKFConfig.acc_clip_in) instead of being left out.
# 6: the EKF's rails (acc_range, gyro_range) follow the full scale a recording states in
#    meta.device (fuse_config_for) as they follow the band's HELLO live, instead of always +-8 g / 2000 dps.
# 7: the EKF's faster gravity correction at rest (rest_fast_t) counts on a second rest detector with
#    0.25 s low-passes (EKFConfig.rest_fast_tau) instead of the bias measurement's 0.5 s ones.
FUSION_VERSION = 7


@dataclass(frozen=True)
class FusionConfig:
    ekf: EKFConfig = field(default_factory=EKFConfig)
    resample: ResampleConfig = field(default_factory=ResampleConfig)
    mount: MountConfig = field(default_factory=MountConfig)
    pinch: PinchConfig = field(default_factory=PinchConfig)
    orientation_sigma: float = 2.0 * math.pi / 180.0  # rad, headset hand-orientation noise
    orientation_updates: bool = True
    fixed_mount: tuple[float, float, float, float] | None = None  # known q_mount (skips estimation)
    # until the mount is calibrated: the estimate when within mount_fallback_deg of nominal_mount (the
    # band's designed wearing), else nominal_mount; None: the estimate, unchecked
    nominal_mount: tuple[float, float, float, float] | None = NOMINAL_MOUNT
    mount_fallback_deg: float = 40.0
    history: int = 256  # IMU samples of EKF history kept for the latency compensation
    # the sensor's gyro calibration P (3x3 rows, symmetric, near identity; hoov_edge.fusion.gyrocal):
    # every gyro sample is read as P w before anything else; None: as measured
    gyro_correction: gyrocal.Matrix3 | None = None
    # the sensor's accelerometer calibration (P rows, offset m/s^2; hoov_edge.fusion.acccal): every
    # accelerometer sample is read as P (a - offset) before anything else; None: as measured
    acc_correction: acccal.AccCorrection | None = None

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    def with_corrections(
        self, gyro: gyrocal.Matrix3 | None, acc: acccal.AccCorrection | None
    ) -> FusionConfig:
        """This config with the sensor calibrations ``gyro`` / ``acc`` where it has none of its own (a
        calibration given for a run wins over the one a session or a band states; None adds nothing)."""
        out = self
        if gyro is not None and out.gyro_correction is None:
            out = replace(out, gyro_correction=gyro)
        if acc is not None and out.acc_correction is None:
            out = replace(out, acc_correction=acc)
        return out

    def with_imu_ranges(self, acc_fs_g: float | None, gyro_fs_dps: float | None) -> FusionConfig:
        """This config with the EKF's rails at a sensor's full scale (accelerometer +-g, gyro +-dps; None
        keeps that one): samples at 98 % of it are the clipped ones (``EKFConfig.acc_range``)."""
        ekf = self.ekf
        if acc_fs_g is not None:
            ekf = replace(ekf, acc_range=float(acc_fs_g) * GRAVITY)
        if gyro_fs_dps is not None:
            ekf = replace(ekf, gyro_range=float(gyro_fs_dps) * DEG)
        return self if ekf == self.ekf else replace(self, ekf=ekf)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> FusionConfig:
        d = dict(d)
        return cls(
            ekf=EKFConfig.from_dict(d.pop("ekf", {})),
            resample=ResampleConfig(**d.pop("resample", {})),
            mount=MountConfig(**d.pop("mount", {})),
            pinch=PinchConfig(**d.pop("pinch", {})),
            fixed_mount=None if d.get("fixed_mount") is None else tuple(d.pop("fixed_mount")),
            nominal_mount=None if d.get("nominal_mount") is None else tuple(d.pop("nominal_mount")),
            gyro_correction=_matrix_or_none(d.pop("gyro_correction", None)),
            acc_correction=_acc_or_none(d.pop("acc_correction", None)),
            **{k: v for k, v in d.items() if k not in ("fixed_mount", "nominal_mount")},
        )


def _matrix_or_none(m: object, what: str = "gyro_correction") -> gyrocal.Matrix3 | None:
    """A gyro correction as three row tuples (checked: :func:`gyrocal.check_matrix`), or None."""
    return None if m is None else gyrocal.rows(gyrocal.check_matrix(m, what))


def _acc_or_none(c: object, what: str = "acc_correction") -> acccal.AccCorrection | None:
    """An accelerometer correction as (P rows, offset) (checked: :func:`acccal.check_correction`), or None."""
    return None if c is None else acccal.check_correction(c, what)


IMU_RANGE_KEYS = ("acc_full_scale_g", "gyro_full_scale_dps")  # meta.device: the sensor's +-g / +-dps


def imu_ranges_of(meta: object) -> tuple[float | None, float | None]:
    """The full scales a session states in ``meta.device`` (``acc_full_scale_g``, ``gyro_full_scale_dps``;
    None where it states none). ValueError for a stated value that is not a positive finite number."""
    dev = meta.get("device") if isinstance(meta, dict) else None
    out: list[float | None] = []
    for k in IMU_RANGE_KEYS:
        v = dev.get(k) if isinstance(dev, dict) else None
        if v is None:
            out.append(None)
            continue
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise ValueError(f"meta.device.{k} must be a positive number, got {v!r}")
        out.append(float(v))
    return out[0], out[1]


def fuse_config_for(meta: object, config: FusionConfig | None = None) -> FusionConfig:
    """``config`` (default: the defaults) for a session with ``meta``: the EKF's rails at the full scale
    the session states (the live runtime takes them from the band's HELLO), unchanged where it states
    none, and the gyro and accelerometer calibrations it states (``meta.device.gyro_correction``,
    ``meta.device.acc_correction``) where ``config`` has none of its own. Every offline path (training
    windows, evaluation, the replay reference) fuses with this."""
    cfg = (config or FusionConfig()).with_imu_ranges(*imu_ranges_of(meta))
    return cfg.with_corrections(gyro_correction_of(meta), acc_correction_of(meta))


def load_corrections(
    gyro_file: str | Path | None, acc_file: str | Path | None
) -> tuple[gyrocal.Matrix3 | None, acccal.AccCorrection | None]:
    """The corrections of a gyro and an accelerometer calibration file (``gyro-calibrate`` /
    ``acc-calibrate``; None for no file); ValueError naming the file for a damaged one."""
    gyro = None if gyro_file is None else gyrocal.load(gyro_file).matrix
    acc = None if acc_file is None else acccal.load(acc_file).correction
    return gyro, acc


GYRO_CORRECTION_KEY = "gyro_correction"  # meta.device: the sensor's gyro calibration P (3 rows of 3)
ACC_CORRECTION_KEY = "acc_correction"  # meta.device: {"matrix": P (3 rows of 3), "offset_m_s2": [3]}


def correction_meta(gyro: gyrocal.Matrix3 | None, acc: acccal.AccCorrection | None) -> dict[str, object]:
    """The ``meta.device`` entries that state these calibrations (none for None): what
    :func:`gyro_correction_of` / :func:`acc_correction_of` read back."""
    out: dict[str, object] = {}
    if gyro is not None:
        out[GYRO_CORRECTION_KEY] = [[float(v) for v in r] for r in gyro]
    if acc is not None:
        out[ACC_CORRECTION_KEY] = acccal.to_meta(acc)
    return out


def gyro_correction_of(meta: object) -> gyrocal.Matrix3 | None:
    """The gyro calibration a session states in ``meta.device.gyro_correction`` (None where it states
    none); ValueError for one that is not a plausible calibration (:func:`gyrocal.check_matrix`)."""
    dev = meta.get("device") if isinstance(meta, dict) else None
    m = dev.get(GYRO_CORRECTION_KEY) if isinstance(dev, dict) else None
    return _matrix_or_none(m, f"meta.device.{GYRO_CORRECTION_KEY}")


def acc_correction_of(meta: object) -> acccal.AccCorrection | None:
    """The accelerometer calibration a session states in ``meta.device.acc_correction`` (None where it
    states none); ValueError for one that is not plausible (:func:`acccal.check_correction`)."""
    dev = meta.get("device") if isinstance(meta, dict) else None
    c = dev.get(ACC_CORRECTION_KEY) if isinstance(dev, dict) else None
    return _acc_or_none(c, f"meta.device.{ACC_CORRECTION_KEY}")


@dataclass(slots=True)
class ImuResult:
    """Per-sample output of :meth:`StreamingFusion.push_imu` (tuples of floats; cheap)."""

    t: float
    ekf_quat: tuple
    wrist_quat: tuple
    head_pos: tuple
    head_quat: tuple
    head_flag: int
    hand_tracked: bool
    pinch_score: float
    pinch_event: bool
    x: NDArray[np.float32] | None  # X row (21,) while out of view, else None


class ImuBlock:
    """Consecutive IMU samples in one object (a wristband frame, or what the resampler made of one).

    ``t``: host times (s), a list of floats; ``imu``: float64 (n, 6), C-contiguous, acc
    (m/s^2) then gyro (rad/s) in the sensor frame; ``recv_wall``: when the frame arrived (host monotonic
    s); ``start``: the first sample not yet processed (the runtime's merge advances it); ``finite``:
    per-sample all-six-finite flags, None when every sample is finite; ``haptic``: the wristband's
    actuator ran during these samples (its IMU batch flag ``HAPTIC_ACTIVE``): no pinch event fires on
    them (:attr:`PinchDetector.inhibit <hoov_edge.fusion.pinch.PinchDetector.inhibit>`); ``corrected``:
    the sensor calibrations (``FusionConfig.gyro_correction``, ``acc_correction``) the columns have been
    read through by :meth:`StreamingFusion.push_block` (None: as measured)."""

    __slots__ = ("corrected", "finite", "haptic", "imu", "recv_wall", "start", "t")

    def __init__(
        self, t: list[float], imu: NDArray[np.float64], recv_wall: float = 0.0, all_finite: bool = False
    ) -> None:
        """``all_finite``: the caller knows every value is finite (int16 samples times finite scales)."""
        if imu.dtype != np.float64 or not imu.flags.c_contiguous:
            imu = np.ascontiguousarray(imu, np.float64)
        if imu.shape != (len(t), 6):
            raise ValueError(f"ImuBlock: imu must have shape ({len(t)}, 6), got {imu.shape}")
        self.t = t
        self.imu = imu
        self.recv_wall = recv_wall
        self.start = 0
        self.haptic = False
        self.corrected: object = None  # the calibrations imu's columns were read through
        self.finite: list[bool] | None = None
        if not all_finite:
            fin = np.isfinite(imu).all(axis=1)
            self.finite = None if fin.all() else fin.tolist()

    @classmethod
    def of(cls, t: ArrayLike, acc: ArrayLike, gyro: ArrayLike, recv_wall: float = 0.0) -> ImuBlock:
        """From host times (n,) and acc / gyro (n, 3)."""
        tl = np.asarray(t, np.float64).reshape(-1).tolist()
        a = np.asarray(acc, np.float64).reshape(-1, 3)
        g = np.asarray(gyro, np.float64).reshape(-1, 3)
        return cls(tl, np.concatenate([a, g], axis=1), recv_wall)

    def __len__(self) -> int:
        return len(self.t)

    @property
    def acc(self) -> NDArray[np.float64]:
        return self.imu[:, :3]

    @property
    def gyro(self) -> NDArray[np.float64]:
        return self.imu[:, 3:]


# columns of a fused block (StreamingFusion.push_block), one row per sample
FUSED_COLS = 18
COL_EKF_Q, COL_WRIST_Q, COL_HEAD_P, COL_HEAD_Q = slice(0, 4), slice(4, 8), slice(8, 11), slice(11, 15)
COL_PINCH_SCORE, COL_HEAD_FLAG, COL_PINCH_EVENT = 15, 16, 17


@dataclass
class FusedStream:
    """Batch output of :func:`fuse_session`, one row per IMU sample unless noted."""

    t: NDArray
    acc: NDArray  # (N, 3) raw, sensor frame
    gyro: NDArray  # (N, 3)
    ekf_quat: NDArray  # (N, 4) IMU sensor->world
    wrist_quat: NDArray  # (N, 4) mount-corrected wrist orientation estimate
    mount_quat: NDArray  # (N, 4) q_mount estimate in use at each sample
    mount_calibrated: NDArray  # (N,) bool
    head_pos: NDArray  # (N, 3) causally resampled
    head_quat: NDArray  # (N, 4)
    head_flag: NDArray  # (N,) int8, resample.FLAG_*
    hand_tracked: NDArray  # (N,) bool: tracked flag of the latest applied hand frame
    n_hist: NDArray  # (N,) int: tracked hand frames in the history as of each sample
    hist_t: NDArray  # (M,) tracked hand frames (history), oldest first
    hist_wrist_pos: NDArray  # (M, 3)
    hist_wrist_quat: NDArray  # (M, 4)
    hist_head_pos: NDArray  # (M, 3) head frame paired with each tracked hand frame
    hist_head_quat: NDArray  # (M, 4)
    pinch_score: NDArray  # (N,)
    pinch_event: NDArray  # (N,) bool
    stats: dict[str, int]

    def __len__(self) -> int:
        return len(self.t)


def _heading_only(q_meas: tuple, q_now: tuple) -> tuple:
    """``q_now`` turned about world up (y) by the heading part of ``q_meas * conj(q_now)`` (its twist about
    y): a measurement that moves only the heading, whatever tilt ``q_meas`` has."""
    d = g.lq_mul(q_meas, g.lq_conj(q_now))
    n = math.hypot(d[0], d[2])
    if n < 1e-9:  # a half turn about a horizontal axis: no defined heading part
        return q_now
    return g.lq_mul((d[0] / n, 0.0, d[2] / n, 0.0), q_now)


def _t4(q: Any) -> tuple:
    return tuple(float(v) for v in q)


def _flat(v: Any) -> tuple:
    """``_t4(np.ravel(v))`` without numpy for the common flat tuple / list (the headset path calls this
    twice per frame); the same floats either way."""
    if type(v) is tuple or type(v) is list:
        try:
            return tuple([float(x) for x in v])
        except TypeError:  # nested: let numpy flatten it
            pass
    return _t4(np.ravel(v))


def _nlerp_at(rows: list[list[float]], tf: float) -> tuple:
    """The quaternion of history rows ``[t, w, x, y, z]`` (one, or two around ``tf``) at ``tf``:
    normalised lerp between the neighbours."""
    q = tuple(rows[0][1:])
    if len(rows) > 1:
        t0, t1 = rows[0][0], rows[1][0]
        u = (tf - t0) / (t1 - t0)
        qa, qb = q, tuple(rows[1][1:])
        if qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3] < 0.0:
            qb = (-qb[0], -qb[1], -qb[2], -qb[3])
        q = g.lq_normalize(tuple(a + u * (b - a) for a, b in zip(qa, qb, strict=True)))
    return q


class StreamingFusion:
    """Live form of the pipeline (see the module docstring for the event ordering rule)."""

    def __init__(
        self, config: FusionConfig | None = None, max_history: int | None = None, native: bool = True
    ) -> None:
        """``max_history``: keep at most about that many tracked frames in :attr:`history` (live use; at
        least ``S_LEN``); None keeps all (needed by :func:`fuse_session`). ``native``: the compiled
        per-sample kernels where available (:mod:`hoov_edge.fusion.native`; the same floats), False: the
        Python kernels throughout."""
        self.config = cfg = config or FusionConfig()
        if max_history is not None and max_history < F.S_LEN:
            raise ValueError(f"max_history must be >= {F.S_LEN}")
        self._max_history = max_history
        self.ekf = OrientationEKF(cfg.ekf, native=native)
        self.head = CausalHeadResampler(cfg.resample, native=native)
        self.mount = MountEstimator(cfg.mount, prior=cfg.nominal_mount)
        self.pinch = PinchDetector(cfg.pinch, native=native)
        mod = _native.kernels() if native else None
        self._x_row = _x_row_py if mod is None else mod.x_row
        self._mul_conj = _mul_conj_py if mod is None else mod.q_mul_conj
        self._fuse_block = None if mod is None else mod.fuse_block
        self.block_events = 0  # pinch events in the last push_block call
        self._x_rows_c = None if mod is None else mod.x_rows
        self._delay = cfg.resample.delay
        self._gyro_p = _matrix_or_none(cfg.gyro_correction)
        self._acc_c = _acc_or_none(cfg.acc_correction)
        # what a block read through both is marked with (ImuBlock.corrected); None: nothing to read through
        self._calib = None if self._gyro_p is None and self._acc_c is None else (self._gyro_p, self._acc_c)
        # the compiled form of _correct (the same floats) and its flat arguments
        self._read_through = None if mod is None else getattr(mod, "read_through", None)
        self._gyro_flat = None if self._gyro_p is None else tuple(v for r in self._gyro_p for v in r)
        c = self._acc_c
        self._acc_flat = None if c is None else (*(v for r in c[0] for v in r), *c[1])
        self._fixed = None if cfg.fixed_mount is None else g.lq_normalize(_t4(cfg.fixed_mount))
        self._nominal = None if cfg.nominal_mount is None else g.lq_normalize(_t4(cfg.nominal_mount))
        self._q_mount: tuple = self._fixed or self._nominal or (1.0, 0.0, 0.0, 0.0)
        self._pending: list[tuple] = []
        self._seq = 0
        # the EKF history (t, q) of the last ``cfg.history`` samples, oldest first: rows [hn - history, hn)
        # of a buffer twice as long, moved to the front when full
        self._hist = np.zeros((2 * max(cfg.history, 1) + 16, 5))
        self._hn = 0
        # the orientation updates applied so far as (IMU time it was applied at, D = every update up to and
        # including it as one world-frame rotation, q_after = D * q_before), oldest first: the history's q
        # with conj(D) taken off is the uncorrected propagation, so a carried-forward hand measurement does
        # not re-apply corrections made between its frame time and now
        self._corr: list[tuple[float, tuple]] = []
        self.hand_tracked = False
        self.history: list[tuple] = []  # tracked frames (t, wrist_pos, wrist_quat, head_pos, head_quat)
        self._frame: F.HandoffFrame | None = None
        self._frame_lanes: tuple | None = None
        self._last: ImuResult | None = None
        self._last_block: tuple[ImuBlock, NDArray[np.float64]] | None = None  # push_block: block, last row
        self._last_k = 0
        self._last_imu_t = -math.inf
        self._last_acc: tuple = (0.0, 0.0, 0.0)
        self._last_gyro: tuple = (0.0, 0.0, 0.0)
        self.stats: dict[str, int] = {
            "imu_samples": 0,
            "head_frames": 0,
            "hand_frames": 0,
            "hand_frames_dropped": 0,
            "late_frames": 0,
            "orientation_updates": 0,
            "heading_updates": 0,
            "mount_pairs": 0,
        }

    def set_imu_ranges(self, acc_fs_g: float | None, gyro_fs_dps: float | None) -> bool:
        """The sensor's full scale (+-g, +-dps; None keeps that one), e.g. from the band's HELLO: the EKF's
        rails follow it from the next sample on, its state carries over. True if the rails changed."""
        cfg = self.config.with_imu_ranges(acc_fs_g, gyro_fs_dps)
        if cfg == self.config:
            return False
        self.config = cfg
        self.ekf.reconfigure(cfg.ekf)
        return True

    # ------------------------------------------------------------------------------------ headset input
    def _queue(self, t: float, kind: int, payload: tuple) -> None:
        if t + self.config.resample.latency <= self._last_imu_t:
            self.stats["late_frames"] += 1
        heapq.heappush(self._pending, (t, kind, self._seq, payload))
        self._seq += 1

    def push_head(self, t: float, pos: ArrayLike, quat: ArrayLike) -> None:
        """Head pose (world, y up) stamped ``t`` on the host clock."""
        self._queue(float(t), 0, (_flat(pos), _flat(quat)))

    def push_hand(self, t: float, pos: ArrayLike, quat: ArrayLike, tracked: bool) -> None:
        """Headset hand (wrist) pose stamped ``t``; ``tracked`` False when the hand is not tracked."""
        self._queue(float(t), 1, (_flat(pos), _flat(quat), bool(tracked)))

    def _apply_due(self, t_imu: float) -> None:
        lat = self.config.resample.latency
        pend = self._pending
        while pend and pend[0][0] + lat <= t_imu:
            tf, kind, _, pl = heapq.heappop(pend)
            if kind == 0:
                self.stats["head_frames"] += 1
                self.head.push(tf, pl[0], pl[1])
            else:
                self._apply_hand(tf, *pl, t_imu)

    def _apply_hand(self, tf: float, pos: tuple, quat: tuple, tracked: bool, t_imu: float) -> None:
        self.stats["hand_frames"] += 1
        self.hand_tracked = tracked
        if not tracked:
            return
        nq = quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]
        if not (all(math.isfinite(v) for v in (*pos, *quat, tf)) and nq > 1e-12):
            self.stats["hand_frames_dropped"] += 1
            self.hand_tracked = False
            return
        qh = g.lq_normalize(quat)
        ht = self.head.t
        j = bisect.bisect_right(ht, tf) - 1
        if j >= 0:
            self.history.append((tf, pos, qh, self.head.p[j], self.head.q[j]))
            mh = self._max_history
            if mh is not None and len(self.history) > 2 * mh:
                del self.history[: len(self.history) - mh]
        hn = self._hn
        hist = self._hist[max(0, hn - self.config.history) : hn]
        # bisect_right on the increasing, finite history times (tf is finite here)
        k = int(np.searchsorted(hist[:, 0], tf, side="right")) - 1 if len(hist) else -1
        if k < 0 or not self.ekf.initialized:
            return
        rows = hist[k : k + 2].tolist()
        q_then = _nlerp_at(rows, tf)  # EKF orientation at t_f
        if self._fixed is None:
            # the estimator's axis pairs want gyro-only relative rotations: the orientation (and
            # heading) updates accumulated up to t_f are taken off
            q_prop = g.lq_mul(g.lq_conj(self._corr_at(tf)), q_then) if self._corr else q_then
            est = self.mount.update(qh, q_prop)
            self.stats["mount_pairs"] += 1
            nom = self._nominal
            near = nom is None or math.degrees(g.lq_angle(est, nom)) <= self.config.mount_fallback_deg
            self._q_mount = est if (self.mount.calibrated or near) else nom
        calibrated = self._fixed is not None or self.mount.calibrated
        if self.config.orientation_updates and (calibrated or self._nominal is not None):
            q_now = self.ekf.q_lanes
            # the rotation since t_f by propagation only: the history rows with the corrections applied
            # up to their times taken off (the orientation updates since t_f are already in q_now)
            if self._corr:
                d_now = self._corr[-1][1]
                rows = [[r[0], *g.lq_mul(g.lq_conj(self._corr_at(r[0])), tuple(r[1:]))] for r in rows]
                u_then, u_now = _nlerp_at(rows, tf), g.lq_mul(g.lq_conj(d_now), q_now)
            else:
                d_now, u_then, u_now = (1.0, 0.0, 0.0, 0.0), q_then, q_now
            qm = g.lq_mul(g.lq_mul(qh, self._q_mount), g.lq_mul(g.lq_conj(u_then), u_now))
            if calibrated:
                self.stats["orientation_updates"] += 1
            else:  # the fallback mount: align the heading to the headset's, leave the tilt to the EKF
                qm = _heading_only(qm, q_now)
                self.stats["heading_updates"] += 1
            self.ekf.ori_update_lanes(qm, self.config.orientation_sigma)
            d = g.lq_mul(self.ekf.q_lanes, g.lq_conj(q_now))
            self._corr.append((t_imu, g.lq_normalize(g.lq_mul(d, d_now))))  # in the rows from t_imu on
            t_old = float(hist[0, 0])
            while len(self._corr) > 1 and self._corr[1][0] <= t_old:
                del self._corr[0]  # only the newest update at or before the oldest history row matters

    def _corr_at(self, t: float) -> tuple:
        """The accumulated correction D in effect at history time ``t`` (identity before the first)."""
        d: tuple = (1.0, 0.0, 0.0, 0.0)
        for tc, dc in self._corr:
            if tc > t:
                break
            d = dc
        return d

    # ----------------------------------------------------------------------------------------- IMU input
    def push_imu(self, t: float, acc: ArrayLike, gyro: ArrayLike) -> ImuResult:
        """One IMU sample (host time s, acc m/s^2, gyro rad/s, sensor frame) -> per-sample result."""
        t = float(t)
        acc_t = (float(acc[0]), float(acc[1]), float(acc[2]))  # type: ignore[index]
        gyro_t = (float(gyro[0]), float(gyro[1]), float(gyro[2]))  # type: ignore[index]
        if self._gyro_p is not None:
            gyro_t = gyrocal.apply_one(self._gyro_p, *gyro_t)
        if self._acc_c is not None:
            acc_t = acccal.apply_one(self._acc_c, *acc_t)
        self.stats["imu_samples"] += 1
        if self._pending:
            self._apply_due(t)
        q, wq, hp, hq, hflag, score, ev = self._sample(t, acc_t, gyro_t)
        x = None
        if self._frame is not None:
            x = self._x(acc_t, gyro_t, hp, hq, q, wq)
        self._last_acc, self._last_gyro = acc_t, gyro_t
        self._last_block = None
        res = ImuResult(t, q, wq, hp, hq, hflag, self.hand_tracked, score, ev, x)
        self.last = res
        return res

    def _sample(
        self, t: float, acc_t: tuple, gyro_t: tuple
    ) -> tuple[tuple, tuple, tuple, tuple, int, float, bool]:
        """One sample through the per-sample kernels, the Python orchestration of :meth:`push_imu` and of
        :meth:`push_block` without the compiled ``fuse_block``: EKF step, EKF history, head pose at
        ``t - delay``, wrist orientation, pinch step -> (q, wrist q, head pos, head q, head flag, pinch
        score, pinch event)."""
        q = self.ekf.step_lanes(t, gyro_t, acc_t)
        if t > self._last_imu_t and t != math.inf:  # (a NaN t compares false)
            self._last_imu_t = t
            self._hist_room(1)
            self._hist[self._hn] = (t, *q)
            self._hn += 1
        hp, hq, hflag = self.head.query(t - self._delay)
        wq = self._mul_conj(q, self._q_mount)
        score, ev = self.pinch.push_acc(t, acc_t)
        return q, wq, hp, hq, hflag, score, ev

    def push_block(self, blk: ImuBlock, i0: int, i1: int, out: NDArray[np.float64]) -> int:
        """Samples ``i0``, ``i0 + 1``, ... (before ``i1``) of ``blk``, as :meth:`push_imu` of each would,
        each result into row k of ``out`` (float64 (len(blk), FUSED_COLS): EKF quaternion, wrist
        quaternion, head position, head quaternion, pinch score, head flag, pinch event). It stops before
        a sample that a pushed headset frame becomes due for, so the hand-tracked flag and the history
        hold for every sample of one call; returns how many samples it took (>= 1 when i0 < i1).
        Afterwards :attr:`last` is the last sample's result (with ``x`` None)."""
        if i0 >= i1:
            return 0
        if self._calib is not None and blk.corrected is not self._calib:
            self._correct(blk)
        t = blk.t
        if self._pending:
            self._apply_due(t[i0])
        self.pinch.inhibit = blk.haptic
        pend = self._pending
        due = pend[0][0] + self.config.resample.latency if pend else math.inf
        fuse = self._fuse_block
        i1 = self._hist_room(i1 - i0) + i0
        if (
            fuse is not None
            and self.ekf._c is not None
            and self.head._c is not None
            and self.pinch._c is not None
        ):
            n, hn, self.block_events = fuse(
                self.ekf._c, self.head._c, self.pinch._c, t, blk.imu, out, i0, i1, self._q_mount, self._delay,
                due, self._hist, self._hn,
            )  # fmt: skip
        else:
            ev = self.pinch.events
            n, hn = self._push_block_py(blk, i0, i1, out, due)
            self.block_events = self.pinch.events - ev
        self.stats["imu_samples"] += n
        k1 = i0 + n
        if hn != self._hn:
            self._hn = hn
            self._last_imu_t = float(self._hist[hn - 1, 0])
        self._last_block = (blk, out[k1 - 1].copy())  # ``last`` on demand
        self._last_k = k1 - 1
        return n

    def _correct(self, blk: ImuBlock) -> None:
        """The block read through the calibrations, once: a new array (a recorder keeping the old one
        keeps the measured values), the same floats as :meth:`push_imu` gives each sample."""
        if self._read_through is not None:
            imu = np.empty_like(blk.imu, order="C")
            self._read_through(blk.imu, imu, self._gyro_flat, self._acc_flat)
        else:
            imu = blk.imu.copy()
            if self._gyro_p is not None:
                imu[:, 3:6] = gyrocal.apply(self._gyro_p, imu[:, 3:6])
            if self._acc_c is not None:
                imu[:, 0:3] = acccal.apply(self._acc_c, imu[:, 0:3])
        blk.imu = imu
        blk.corrected = self._calib

    @property
    def last(self) -> ImuResult | None:
        """The result of the latest IMU sample (``x``: None after :meth:`push_block`)."""
        lb = self._last_block
        if lb is not None:
            blk, row = lb
            f = row.tolist()
            k = self._last_k
            a = blk.imu[k].tolist()
            self._last_acc, self._last_gyro = (a[0], a[1], a[2]), (a[3], a[4], a[5])
            self._last = ImuResult(
                blk.t[k], tuple(f[0:4]), tuple(f[4:8]), tuple(f[8:11]), tuple(f[11:15]), int(f[16]),
                self.hand_tracked, f[15], f[17] != 0.0, None,
            )  # fmt: skip
            self._last_block = None
        return self._last

    @last.setter
    def last(self, r: ImuResult | None) -> None:
        self._last = r
        self._last_block = None

    def _hist_room(self, n: int) -> int:
        """Room for ``n`` more history rows (moves the last ``history`` to the front); how many fit."""
        hist, keep = self._hist, max(self.config.history, 1)
        if self._hn + n > len(hist) and self._hn > keep:
            hist[:keep] = hist[self._hn - keep : self._hn]
            self._hn = keep
        return max(1, min(n, len(hist) - self._hn))

    def _push_block_py(
        self, blk: ImuBlock, i0: int, i1: int, out: NDArray[np.float64], due: float
    ) -> tuple[int, int]:
        t, imu = blk.t, blk.imu[i0:i1].tolist()
        k = i0
        while k < i1:
            tk = t[k]
            if k > i0 and due <= tk:
                break
            r = imu[k - i0]
            q, wq, hp, hq, hflag, score, ev = self._sample(tk, (r[0], r[1], r[2]), (r[3], r[4], r[5]))
            out[k] = (*q, *wq, *hp, *hq, score, float(hflag), 1.0 if ev else 0.0)
            k += 1
        return k - i0, self._hn

    def x_rows(
        self,
        blk: ImuBlock,
        fused: NDArray[np.float64],
        i0: int,
        i1: int,
        x: NDArray[np.float32] | None = None,
    ) -> NDArray[np.float32]:
        """X rows (i1 - i0, 21) in the active hand-off frame of samples ``i0..i1-1`` of ``blk`` from their
        :meth:`push_block` rows ``fused``: the rows :meth:`push_imu` would have given them (into ``x``, a
        C-contiguous float32 array of that shape, where given)."""
        if self._frame_lanes is None:
            raise RuntimeError("x_rows: not out of view")
        o, rl = self._frame_lanes
        if x is None:
            x = np.empty((i1 - i0, F.X_DIM), np.float32)
        rows = self._x_rows_c
        if rows is not None:
            rows(o, rl, blk.imu, fused, i0, i1, x)
            return x
        imu, fu = blk.imu[i0:i1].tolist(), fused[i0:i1].tolist()
        for j in range(i1 - i0):
            a, f = imu[j], fu[j]
            x[j] = self._x_row(o, rl, (a[0], a[1], a[2]), (a[3], a[4], a[5]), tuple(f[8:11]), tuple(f[11:15]),
                               tuple(f[0:4]), tuple(f[4:8]))  # fmt: skip
        return x

    def _x(self, acc: tuple, gyro: tuple, hp: tuple, hq: tuple, q: tuple, wq: tuple) -> NDArray[np.float32]:
        o, rl = self._frame_lanes  # type: ignore[misc]
        return np.array(self._x_row(o, rl, acc, gyro, hp, hq, q, wq), dtype=np.float32)

    # ------------------------------------------------------------------------------------------ hand-off
    def begin_out_of_view(self) -> tuple[F.HandoffFrame, NDArray[np.float32]]:
        """Start an out-of-view segment at the latest IMU sample: returns (frame, S (5, 18)).

        From now on every :meth:`push_imu` result carries its X row; :meth:`current_x` gives the row of the
        hand-off sample itself (the first row of the segment).
        """
        if self.last is None:
            raise RuntimeError("begin_out_of_view: no IMU sample yet")
        return self.begin_out_of_view_at(self.last.head_pos, self.last.head_quat)

    def begin_out_of_view_at(
        self, head_pos: tuple, head_quat: tuple
    ) -> tuple[F.HandoffFrame, NDArray[np.float32]]:
        """:meth:`begin_out_of_view` at a sample of the last :meth:`push_block` call (its head pose): the
        history is the same for every sample of one call."""
        if not self.history:
            raise RuntimeError("begin_out_of_view: no tracked hand frame yet (S needs at least one)")
        frame = F.handoff_frame(head_pos, head_quat)
        self._frame = frame
        self._frame_lanes = frame.lanes()
        s = _build_s_from(frame, self.history[-F.S_LEN :])
        return frame, s

    def current_x(self) -> NDArray[np.float32]:
        """X row of the latest IMU sample in the active hand-off frame."""
        r = self.last
        if self._frame is None or r is None:
            raise RuntimeError("current_x: not out of view")
        return self._x(self._last_acc, self._last_gyro, r.head_pos, r.head_quat, r.ekf_quat, r.wrist_quat)

    def end_out_of_view(self) -> None:
        self._frame = None
        self._frame_lanes = None

    @property
    def out_of_view(self) -> bool:
        return self._frame is not None

    @property
    def q_mount(self) -> NDArray[np.float64]:
        return np.array(self._q_mount)

    @property
    def mount_calibrated(self) -> bool:
        return self._fixed is not None or self.mount.calibrated

    def all_stats(self) -> dict[str, int]:
        out = dict(self.stats)
        out.update({f"ekf_{k}": v for k, v in self.ekf.stats.items()})
        out["head_frames_dropped"] = self.head.dropped
        out["pinch_events"] = self.pinch.events
        return out


def _x_row_py(
    o: tuple, rl: tuple, acc: tuple, gyro: tuple, hp: tuple, hq: tuple, q: tuple, wq: tuple
) -> tuple:
    """X row with non-finite acc / gyro components read as 0 (the Python form of ``_ckernels.x_row``)."""
    isf = math.isfinite
    if not (isf(acc[0]) and isf(acc[1]) and isf(acc[2])):
        acc = tuple(v if isf(v) else 0.0 for v in acc)
    if not (isf(gyro[0]) and isf(gyro[1]) and isf(gyro[2])):
        gyro = tuple(v if isf(v) else 0.0 for v in gyro)
    return F.x_row_lanes(o, rl, acc, gyro, hp, hq, q, wq)


def _mul_conj_py(a: tuple, b: tuple) -> tuple:
    return g.lq_mul(a, g.lq_conj(b))


def _build_s_from(frame: F.HandoffFrame, hist: list[tuple]) -> NDArray[np.float32]:
    return F.build_s(
        frame,
        np.array([h[1] for h in hist]),
        np.array([h[2] for h in hist]),
        np.array([h[3] for h in hist]),
        np.array([h[4] for h in hist]),
    )


# ------------------------------------------------------------------------------------------------ batch
def _as(a: ArrayLike, shape_tail: tuple[int, ...], name: str) -> NDArray[np.float64]:
    a = np.asarray(a, np.float64)
    if a.shape[1:] != shape_tail or a.ndim != 1 + len(shape_tail):
        raise ValueError(
            f"fuse_session: {name} must have shape (N, {', '.join(map(str, shape_tail))}), got {a.shape}"
        )
    return a


def fuse_session(
    imu_t: ArrayLike,
    acc: ArrayLike,
    gyro: ArrayLike,
    head_t: ArrayLike,
    head_pos: ArrayLike,
    head_quat: ArrayLike,
    hand_t: ArrayLike,
    hand_pos: ArrayLike,
    hand_quat: ArrayLike,
    hand_tracked: ArrayLike,
    config: FusionConfig | None = None,
) -> FusedStream:
    """Batch form over one recorded / simulated session (arrays as the streaming pushes would see them)."""
    cfg = config or FusionConfig()
    ti = np.asarray(imu_t, np.float64).reshape(-1)
    n = len(ti)
    acc = _as(acc, (3,), "acc")
    gyro = _as(gyro, (3,), "gyro")
    if len(acc) != n or len(gyro) != n:
        raise ValueError(f"fuse_session: imu_t ({n}), acc ({len(acc)}), gyro ({len(gyro)}) lengths differ")
    ht = np.asarray(head_t, np.float64).reshape(-1)
    hp = _as(head_pos, (3,), "head_pos")
    hq = _as(head_quat, (4,), "head_quat")
    wt = np.asarray(hand_t, np.float64).reshape(-1)
    wp = _as(hand_pos, (3,), "hand_pos")
    wq = _as(hand_quat, (4,), "hand_quat")
    tr = np.asarray(hand_tracked, bool).reshape(-1)
    if not (len(ht) == len(hp) == len(hq)) or not (len(wt) == len(wp) == len(wq) == len(tr)):
        raise ValueError("fuse_session: head or hand arrays have inconsistent lengths")
    sf = StreamingFusion(cfg)
    for i in range(len(ht)):
        sf.push_head(ht[i], hp[i], hq[i])
    for i in range(len(wt)):
        sf.push_hand(wt[i], wp[i], wq[i], tr[i])
    o_q = np.empty((n, 4))
    o_w = np.empty((n, 4))
    o_m = np.empty((n, 4))
    o_cal = np.zeros(n, bool)
    o_hp = np.empty((n, 3))
    o_hq = np.empty((n, 4))
    o_hf = np.empty(n, np.int8)
    o_tr = np.zeros(n, bool)
    o_nh = np.zeros(n, np.int64)
    o_ps = np.empty(n)
    o_pe = np.zeros(n, bool)
    tl, al, gl = ti.tolist(), acc.tolist(), gyro.tolist()
    for i in range(n):
        r = sf.push_imu(tl[i], al[i], gl[i])
        o_q[i] = r.ekf_quat
        o_w[i] = r.wrist_quat
        o_m[i] = sf._q_mount
        o_cal[i] = sf.mount_calibrated
        o_hp[i] = r.head_pos
        o_hq[i] = r.head_quat
        o_hf[i] = r.head_flag
        o_tr[i] = r.hand_tracked
        o_nh[i] = len(sf.history)
        o_ps[i] = r.pinch_score
        o_pe[i] = r.pinch_event
    h = sf.history
    return FusedStream(
        t=ti,
        acc=acc if sf._acc_c is None else acccal.apply(sf._acc_c, acc),  # the accelerometer the fusion read
        gyro=gyro if sf._gyro_p is None else gyrocal.apply(sf._gyro_p, gyro),  # the gyro the fusion read
        ekf_quat=o_q,
        wrist_quat=o_w,
        mount_quat=o_m,
        mount_calibrated=o_cal,
        head_pos=o_hp,
        head_quat=o_hq,
        head_flag=o_hf,
        hand_tracked=o_tr,
        n_hist=o_nh,
        hist_t=np.array([x[0] for x in h], np.float64),
        hist_wrist_pos=np.array([x[1] for x in h], np.float64).reshape(-1, 3),
        hist_wrist_quat=np.array([x[2] for x in h], np.float64).reshape(-1, 4),
        hist_head_pos=np.array([x[3] for x in h], np.float64).reshape(-1, 3),
        hist_head_quat=np.array([x[4] for x in h], np.float64).reshape(-1, 4),
        pinch_score=o_ps,
        pinch_event=o_pe,
        stats=sf.all_stats(),
    )


def segment_features(
    fused: FusedStream, start: int, end: int
) -> tuple[F.HandoffFrame, NDArray[np.float32], NDArray[np.float32]]:
    """Out-of-view segment ``[start, end)`` of IMU samples: (frame, X (end-start, 21), S (5, 18)).

    The frame is the head pose at sample ``start``; S comes from the last five tracked hand frames applied
    up to sample ``start`` -- exactly what :meth:`StreamingFusion.begin_out_of_view` returns after
    ``push_imu`` of sample ``start``, and X equals the streaming rows (``current_x`` then each push).
    """
    n = len(fused)
    if not (0 <= start < end <= n):
        raise ValueError(f"segment_features: need 0 <= start < end <= {n}, got {start}, {end}")
    if fused.head_flag[start] == FLAG_NONE:
        raise ValueError(f"segment_features: no head pose at sample {start}")
    k = int(fused.n_hist[start])
    if k == 0:
        raise ValueError(f"segment_features: no tracked hand frame before sample {start}")
    frame = F.handoff_frame(fused.head_pos[start], fused.head_quat[start])
    sl = slice(start, end)
    acc = np.where(np.isfinite(fused.acc[sl]), fused.acc[sl], 0.0)
    gyro = np.where(np.isfinite(fused.gyro[sl]), fused.gyro[sl], 0.0)
    x = F.build_x(
        frame, acc, gyro, fused.head_pos[sl], fused.head_quat[sl], fused.ekf_quat[sl], fused.wrist_quat[sl]
    )
    h = slice(max(0, k - F.S_LEN), k)
    s = F.build_s(
        frame,
        fused.hist_wrist_pos[h],
        fused.hist_wrist_quat[h],
        fused.hist_head_pos[h],
        fused.hist_head_quat[h],
    )
    return frame, x, s
