"""Causal head-pose resampling: headset poses (~72 Hz, jittery, gaps) onto IMU sample times.

Rule (the same for training and the live runtime):

* A headset frame stamped ``t_f`` becomes *visible* to IMU sample ``t_i`` when ``t_f + latency <= t_i``
  (``latency`` covers the transport delay of headset frames; frames must arrive before that).
* The pose for IMU sample ``t_i`` is the spline evaluated at ``tau = t_i - delay`` from the visible frames.
* Positions: cubic Hermite on the segment ``[t_k, t_k+1]`` containing ``tau``, with non-uniform
  Catmull-Rom tangents ``m_k = (p_k+1 - p_k-1) / (t_k+1 - t_k-1)`` (one-sided where a neighbour is not
  visible / not there).
* Rotations: the same Hermite on the four quaternion components (signs aligned along the chain), then
  normalised: a C1 quaternion spline that needs no transcendental functions (so float and array
  evaluation agree bit for bit); at headset rates it differs from SQUAD by far less than tracking noise.
* ``tau`` after the last visible frame: extrapolation from the last segment's end tangent for at most
  ``max_extrapolation`` s, then hold (flagged). A segment longer than ``max_gap``: hold the frame before
  the gap (flagged). ``tau`` before the first frame: hold the first (flagged).

:class:`CausalHeadResampler` is the streaming form (push frames, query per IMU sample);
:func:`resample_causal` is the batch form over whole arrays and produces the same values sample for
sample (a test asserts equality).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from types import ModuleType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge import geometry as g
from hoov_edge._types import Lane, Mask
from hoov_edge.fusion import native as _native
from hoov_edge.fusion.lanes import SCALAR, VECTOR, Ops


@dataclass(frozen=True)
class ResampleConfig:
    delay: float = 0.055  # s: pose for IMU time t is the spline at t - delay (>= latency + 2 frames + jitter)
    latency: float = 0.020  # s: frame t_f is visible to IMU samples with t >= t_f + latency
    max_gap: float = 0.1  # s: longer frame gaps are held, not interpolated
    max_extrapolation: float = 0.05  # s beyond the last visible frame
    buffer: int = 32  # frames kept by the streaming form (enough for delay <= buffer - 3 frame periods)


FLAG_OK = 0
FLAG_EXTRAPOLATED = 1  # tau after the last visible frame (within max_extrapolation)
FLAG_HELD = 2  # held: gap, too far past the last frame, or before the first frame
FLAG_NONE = 3  # no frame visible at all (identity pose, zeros)


def _hermite_coeffs(
    ops: Ops, h: Lane, dm: Lane, d2: Lane, has_m: Mask, has_2: Mask, a: Lane, b: Lane, am: Lane, b2: Lane
) -> tuple:
    """Cubic Hermite on [tk, tk1] with Catmull-Rom tangents as a polynomial in s = (tau - tk) / h:
    returns (c0, c1, c2, c3) with value ((c3 s + c2) s + c1) s + c0. ``dm`` / ``d2``: the tangents'
    time spans (``tk1 - tk-1`` / ``tk2 - tk``, or ``h`` where that neighbour is missing)."""
    d0 = h * ((b - ops.where(has_m, am, a)) / dm)
    d1 = h * ((ops.where(has_2, b2, b) - a) / d2)
    return (a, d0, 3.0 * (b - a) - 2.0 * d0 - d1, 2.0 * (a - b) + d0 + d1)


def _align(ops: Ops, ref: tuple, q: tuple) -> tuple:
    d = ref[0] * q[0] + ref[1] * q[1] + ref[2] * q[2] + ref[3] * q[3]
    sgn = ops.where(d < 0.0, -1.0, 1.0)
    return (q[0] * sgn, q[1] * sgn, q[2] * sgn, q[3] * sgn)


def _segment(
    ops: Ops, tk: Lane, tk1: Lane, tkm: Lane, tk2: Lane, has_m: Mask, has_2: Mask,
    pk: tuple, pk1: tuple, pkm: tuple, pk2: tuple, qk: tuple, qk1: tuple, qkm: tuple, qk2: tuple,
) -> tuple:  # fmt: skip
    """Polynomial coefficients of the 3 position and 4 quaternion components on one segment."""
    qk1 = _align(ops, qk, qk1)
    qkm = _align(ops, qk, qkm)
    qk2 = _align(ops, qk1, qk2)
    h = tk1 - tk
    dm = ops.where(has_m, tk1 - tkm, h)  # the same for every component
    d2 = ops.where(has_2, tk2 - tk, h)
    cs = tuple(
        [
            _hermite_coeffs(ops, h, dm, d2, has_m, has_2, a, b, am, b2)
            for a, b, am, b2 in zip((*pk, *qk), (*pk1, *qk1), (*pkm, *qkm), (*pk2, *qk2), strict=True)
        ]
    )
    return tk, h, cs


def _eval_segment(tau: Lane, seg: tuple) -> tuple[tuple, tuple]:
    tk, h, cs = seg
    s = (tau - tk) / h
    p0, p1, p2, q0, q1, q2, q3 = [((c[3] * s + c[2]) * s + c[1]) * s + c[0] for c in cs]
    return (p0, p1, p2), g.lq_normalize((q0, q1, q2, q3))


def _extrap_lanes(
    ops: Ops, tau: Lane, tk: Lane, tk1: Lane, pk: tuple, pk1: tuple, qk: tuple, qk1: tuple
) -> tuple[tuple, tuple]:
    """Linear continuation of the last segment beyond ``tk1`` (positions and quaternion components)."""
    s = (tau - tk) / (tk1 - tk)
    qk1 = _align(ops, qk, qk1)
    p = tuple(a + s * (b - a) for a, b in zip(pk, pk1, strict=True))
    q = tuple(a + s * (b - a) for a, b in zip(qk, qk1, strict=True))
    return p, g.lq_normalize(q)


class CausalHeadResampler(_native.CompiledBacked):
    """Streaming form: ``push(t, pos, quat)`` visible frames in time order, ``query(tau)`` per IMU sample.

    ``native`` (default): queries run on the compiled spline where :func:`hoov_edge.fusion.native.kernels`
    offers it (the same floats; the frames stay readable in ``t`` / ``p`` / ``q``); False keeps Python."""

    def __init__(self, config: ResampleConfig | None = None, native: bool = True) -> None:
        self.config = config or ResampleConfig()
        self.t: list[float] = []
        self.p: list[tuple] = []
        self.q: list[tuple] = []
        self.dropped = 0  # frames refused (non-finite or not after the previous frame)
        self._seg_key: tuple | None = None
        self._seg: tuple = ()
        self._attach_default(native)

    _transient = ("query",)  # the compiled spline's bound query (frames travel in the lists)

    def _can_attach(self, mod: ModuleType) -> bool:
        return self.config.buffer <= mod.HEAD_MAX

    def attach(self, mod: ModuleType) -> None:
        """Answer queries with the compiled spline of ``mod`` from now on (the frames carry over)."""
        c = mod.HeadSpline(self.config.max_gap, self.config.max_extrapolation, self.config.buffer)
        for t, p, q in zip(self.t, self.p, self.q, strict=True):
            c.push(t, p, q)
        self._c = c
        self.query = c.query  # type: ignore[method-assign]

    def push(self, t: float, pos: tuple, quat: tuple) -> bool:
        isf = math.isfinite
        if not (isf(t) and all(isf(v) for v in pos) and all(isf(v) for v in quat)) or (
            self.t and t <= self.t[-1]
        ):
            self.dropped += 1
            return False
        nq = quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]
        if nq < 1e-12:
            self.dropped += 1
            return False
        self.t.append(float(t))
        self.p.append(tuple(float(v) for v in pos))
        self.q.append(g.lq_normalize(tuple(float(v) for v in quat)))
        if len(self.t) > self.config.buffer:
            del self.t[0], self.p[0], self.q[0]
        if self._c is not None:
            self._c.push(self.t[-1], self.p[-1], self.q[-1])
        return True

    def query(self, tau: float) -> tuple[tuple, tuple, int]:
        """(pos 3-tuple, quat 4-tuple, flag) at time ``tau`` from the pushed frames."""
        cfg = self.config
        n = len(self.t)
        if n == 0:
            return (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), FLAG_NONE
        k = bisect.bisect_right(self.t, tau) - 1
        if k < 0:
            return self.p[0], self.q[0], FLAG_HELD
        if k >= n - 1:
            if (
                n >= 2
                and tau - self.t[-1] <= cfg.max_extrapolation
                and self.t[-1] - self.t[-2] <= cfg.max_gap
            ):
                p, q = _extrap_lanes(
                    SCALAR, tau, self.t[-2], self.t[-1], self.p[-2], self.p[-1], self.q[-2], self.q[-1]
                )
                return p, q, FLAG_EXTRAPOLATED
            return self.p[-1], self.q[-1], FLAG_HELD
        tk, tk1 = self.t[k], self.t[k + 1]
        if tk1 - tk > cfg.max_gap:
            return self.p[k], self.q[k], FLAG_HELD
        has_m = k >= 1 and tk - self.t[k - 1] <= cfg.max_gap
        has_2 = k + 2 < n and self.t[k + 2] - tk1 <= cfg.max_gap
        key = (tk, has_m, has_2)
        if key != self._seg_key:  # coefficients change only when the segment or its neighbours do
            km = k - 1 if has_m else k
            k2 = k + 2 if has_2 else k + 1
            sp, sq = self.p, self.q
            self._seg = _segment(
                SCALAR, tk, tk1, self.t[km], self.t[k2], has_m, has_2,
                sp[k], sp[k + 1], sp[km], sp[k2], sq[k], sq[k + 1], sq[km], sq[k2],
            )  # fmt: skip
            self._seg_key = key
        p, q = _eval_segment(tau, self._seg)
        return p, q, FLAG_OK


def clean_frames(t: ArrayLike, pos: ArrayLike, quat: ArrayLike) -> tuple[NDArray, NDArray, NDArray, int]:
    """Drop the frames the streaming form refuses (non-finite, zero quaternion, not strictly after the
    previously accepted frame); quaternions normalised exactly as the streaming form does."""
    t = np.asarray(t, np.float64).reshape(-1)
    pos = np.asarray(pos, np.float64).reshape(-1, 3)
    quat = np.asarray(quat, np.float64).reshape(-1, 4)
    if not (len(t) == len(pos) == len(quat)):
        raise ValueError(f"frames: inconsistent lengths {len(t)}, {len(pos)}, {len(quat)}")
    keep = np.zeros(len(t), bool)
    last = -np.inf
    fin = np.isfinite(t) & np.all(np.isfinite(pos), 1) & np.all(np.isfinite(quat), 1)
    nq = quat[:, 0] * quat[:, 0] + quat[:, 1] * quat[:, 1] + quat[:, 2] * quat[:, 2] + quat[:, 3] * quat[:, 3]
    for i in range(len(t)):
        if fin[i] and nq[i] >= 1e-12 and t[i] > last:
            keep[i] = True
            last = t[i]
    q = quat[keep]
    qn = np.stack(g.lq_normalize(tuple(q[:, j] for j in range(4))), axis=1) if len(q) else q
    return t[keep], pos[keep], qn, int((~keep).sum())


def resample_causal(
    head_t: ArrayLike,
    head_pos: ArrayLike,
    head_quat: ArrayLike,
    imu_t: ArrayLike,
    config: ResampleConfig | None = None,
) -> tuple[NDArray, NDArray, NDArray]:
    """Batch form: (pos (N, 3), quat (N, 4), flag (N,) int8) for every IMU time, equal to streaming.

    Frames are cleaned like the streaming form (see :func:`clean_frames`); the buffer limit of the
    streaming form is reproduced (only the last ``buffer`` visible frames count).
    """
    cfg = config or ResampleConfig()
    ft, fp, fq, _ = clean_frames(head_t, head_pos, head_quat)
    ti = np.asarray(imu_t, np.float64).reshape(-1)
    n = len(ti)
    pos = np.zeros((n, 3))
    quat = np.zeros((n, 4))
    quat[:, 0] = 1.0
    flag = np.full(n, FLAG_NONE, np.int8)
    if len(ft) == 0 or n == 0:
        return pos, quat, flag
    tau = ti - cfg.delay
    nvis = np.searchsorted(ft + cfg.latency, ti, side="right")  # frames visible to each sample
    first = np.maximum(nvis - cfg.buffer, 0)  # first frame still in the streaming buffer
    k = np.searchsorted(ft, tau, side="right") - 1
    k = np.minimum(k, nvis - 1)
    have = nvis > 0
    before = have & (k < first)
    after = have & ~before & (k >= nvis - 1)
    inner = have & ~before & ~after
    # held before the first buffered frame
    idx = first[before]
    pos[before], quat[before], flag[before] = fp[idx], fq[idx], FLAG_HELD
    # after the last visible frame
    if np.any(after):
        last = nvis[after] - 1
        prev = np.maximum(last - 1, 0)
        ok = (
            (last - 1 >= first[after])
            & (tau[after] - ft[last] <= cfg.max_extrapolation)
            & (ft[last] - ft[prev] <= cfg.max_gap)
        )
        ia = np.flatnonzero(after)
        pos[ia[~ok]], quat[ia[~ok]], flag[ia[~ok]] = fp[last[~ok]], fq[last[~ok]], FLAG_HELD
        if np.any(ok):
            a, b = prev[ok], last[ok]
            p, q = _extrap_lanes(
                VECTOR,
                tau[ia[ok]],
                ft[a],
                ft[b],
                tuple(fp[a].T),
                tuple(fp[b].T),
                tuple(fq[a].T),
                tuple(fq[b].T),
            )
            pos[ia[ok]] = np.stack(p, 1)
            quat[ia[ok]] = np.stack(q, 1)
            flag[ia[ok]] = FLAG_EXTRAPOLATED
    if np.any(inner):
        ii = np.flatnonzero(inner)
        kk = k[ii]
        gap = ft[kk + 1] - ft[kk] > cfg.max_gap
        pos[ii[gap]], quat[ii[gap]], flag[ii[gap]] = fp[kk[gap]], fq[kk[gap]], FLAG_HELD
        ii, kk = ii[~gap], kk[~gap]
        if len(ii):
            fi, nv = first[ii], nvis[ii]
            has_m = (kk - 1 >= fi) & (ft[kk] - ft[np.maximum(kk - 1, 0)] <= cfg.max_gap)
            k2c = np.minimum(kk + 2, len(ft) - 1)
            has_2 = (kk + 2 < nv) & (ft[k2c] - ft[kk + 1] <= cfg.max_gap)
            km = np.where(has_m, kk - 1, kk)
            k2 = np.where(has_2, kk + 2, kk + 1)
            seg = _segment(
                VECTOR, ft[kk], ft[kk + 1], ft[km], ft[k2], has_m, has_2,
                tuple(fp[kk].T), tuple(fp[kk + 1].T), tuple(fp[km].T), tuple(fp[k2].T),
                tuple(fq[kk].T), tuple(fq[kk + 1].T), tuple(fq[km].T), tuple(fq[k2].T),
            )  # fmt: skip
            p, q = _eval_segment(tau[ii], seg)
            pos[ii] = np.stack(p, 1)
            quat[ii] = np.stack(q, 1)
            flag[ii] = FLAG_OK
    return pos, quat, flag


def head_pose_at(resampler: CausalHeadResampler, t_imu: float) -> tuple[tuple, tuple, int]:
    """Streaming helper: pose for IMU time ``t_imu`` (spline at ``t_imu - delay``)."""
    return resampler.query(t_imu - resampler.config.delay)


def ground_truth_quat_slerp(t: ArrayLike, q: ArrayLike, tq: ArrayLike) -> NDArray:
    """Reference (non-causal) slerp interpolation, for evaluation only."""
    t = np.asarray(t, np.float64)
    q = np.asarray(q, np.float64)
    tq = np.asarray(tq, np.float64)
    k = np.clip(np.searchsorted(t, tq, side="right") - 1, 0, len(t) - 2)
    s = np.clip((tq - t[k]) / (t[k + 1] - t[k]), 0.0, 1.0)
    return g.slerp(q[k], q[k + 1], s)
