"""Strap (mount) calibration: the fixed rotation ``q_mount`` with ``q_imu = q_wrist * q_mount``.

While the hand is tracked the headset gives ``q_wrist`` (world) and the EKF gives ``q_imu`` (its own world,
which shares *up* with the headset's but may differ in yaw by an unknown, slowly drifting offset). Two kinds
of vector pairs relate the two body frames through ``A = R(q_mount)^T`` only, independent of that yaw offset:

* the up direction in both body frames: ``R_imu^T e_y = A R_wrist^T e_y`` (every tracked frame);
* the axis of the relative rotation between two tracked frames at least ``axis_min_angle`` apart:
  ``vec(q_imu,a^-1 q_imu,b) = A vec(q_wrist,a^-1 q_wrist,b)`` (gyro-accurate, independent of the EKF tilt).

``A`` is the robust Wahba solution over the pairs: each pair's weight is Cauchy-down-weighted by its
residual under the current estimate; the accumulated profile matrix gives Horn's 4x4 quaternion matrix
whose dominant eigenvector is found by a few warm-started power iterations per frame (plain float
arithmetic, so the streaming form and :func:`estimate_mount` agree exactly).

Default: axis pairs only (``up_weight = 0``). Up pairs depend on the EKF tilt, which early on carries the
start-up error and later is pulled towards ``q_wrist * q_mount`` by the orientation updates that use this
very estimate (a feedback loop that freezes the first error in): on the synthetic session test the mount
error was 2.4 deg with up pairs and 0.36 deg without.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge import geometry as g


@dataclass(frozen=True)
class MountConfig:
    cauchy_scale: float = 0.1  # residual (|v_imu - A v_wrist|, ~rad) where a pair's weight halves
    axis_min_angle: float = 20.0 * math.pi / 180.0  # rad between frames for a relative-rotation pair
    axis_weight: float = 4.0  # weight of an axis pair
    up_weight: float = 0.0  # weight of an up-vector pair (0: off, see the module docstring)
    iterations: int = 3  # power iterations per frame once warm
    warm_iterations: int = 30  # power iterations per frame for the first ``min_pairs`` frames
    min_pairs: int = 30  # up pairs before the estimate counts as calibrated
    min_axis_pairs: int = 2  # axis pairs before the estimate counts as calibrated


def _rot_l(q: tuple, v: tuple) -> tuple:
    return g.lm_apply(g.lq_matrix(q), v)


class MountEstimator:
    """Streaming estimator; :func:`estimate_mount` is the batch form over arrays of pairs."""

    def __init__(self, config: MountConfig | None = None) -> None:
        self.config = config or MountConfig()
        self.s = [0.0] * 9  # profile S = sum w r b^T (r = wrist-frame vector, b = imu-frame vector)
        self.qa: tuple = (1.0, 0.0, 0.0, 0.0)  # A = R(qa): wrist-frame -> imu-frame vectors
        self.wsum = 0.0
        self.n_up = 0
        self.n_axis = 0
        self.anchor: tuple[tuple, tuple] | None = None

    @property
    def q_mount(self) -> NDArray[np.float64]:
        return np.array(g.lq_conj(self.qa))

    def q_mount_lanes(self) -> tuple:
        return g.lq_conj(self.qa)

    @property
    def calibrated(self) -> bool:
        c = self.config
        return self.n_up >= c.min_pairs and self.n_axis >= c.min_axis_pairs

    def _add(self, r: tuple, b: tuple, w: float) -> None:
        ar = _rot_l(self.qa, r)
        dx, dy, dz = b[0] - ar[0], b[1] - ar[1], b[2] - ar[2]
        nr = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
        res = math.sqrt(dx * dx + dy * dy + dz * dz) / (nr if nr > 1e-9 else 1e-9)
        c = self.config.cauchy_scale
        wt = w / (1.0 + (res / c) * (res / c)) if self.n_up >= self.config.min_pairs else w
        s = self.s
        for i in range(3):
            for j in range(3):
                s[i * 3 + j] += wt * r[i] * b[j]
        self.wsum += wt * nr * math.sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2])

    def _solve(self, iters: int) -> None:
        sxx, sxy, sxz, syx, syy, syz, szx, szy, szz = self.s
        sh = self.wsum  # |eigenvalues| <= sum of |r||b| weights: N + sh I is positive semidefinite
        n = (
            (sxx + syy + szz + sh, syz - szy, szx - sxz, sxy - syx),
            (syz - szy, sxx - syy - szz + sh, sxy + syx, szx + sxz),
            (szx - sxz, sxy + syx, -sxx + syy - szz + sh, syz + szy),
            (sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz + sh),
        )
        x = self.qa
        for _ in range(iters):
            x0, x1, x2, x3 = x
            y = [r[0] * x0 + r[1] * x1 + r[2] * x2 + r[3] * x3 for r in n]
            ny = y[0] * y[0] + y[1] * y[1] + y[2] * y[2] + y[3] * y[3]
            if not ny > 1e-30:
                return
            x = g.lq_normalize(y)
        self.qa = x if x[0] >= 0.0 else (-x[0], -x[1], -x[2], -x[3])

    def update(self, q_wrist: tuple, q_imu: tuple, weight: float = 1.0) -> tuple:
        """Add one tracked pair (unit quaternions as tuples); returns the current ``q_mount`` tuple."""
        if not (all(math.isfinite(v) for v in q_wrist) and all(math.isfinite(v) for v in q_imu)):
            return self.q_mount_lanes()
        if not weight > 0.0:
            return self.q_mount_lanes()
        qw = g.lq_normalize(q_wrist)
        qi = g.lq_normalize(q_imu)
        up_w = g.lm_apply_t(g.lq_matrix(qw), (0.0, 1.0, 0.0))
        up_i = g.lm_apply_t(g.lq_matrix(qi), (0.0, 1.0, 0.0))
        if self.config.up_weight > 0.0:
            self._add(up_w, up_i, self.config.up_weight * weight)
        self.n_up += 1
        if self.anchor is None:
            self.anchor = (qw, qi)
        else:
            aw, ai = self.anchor
            rw = g.lq_mul(g.lq_conj(aw), qw)
            if rw[0] < 0.0:
                rw = (-rw[0], -rw[1], -rw[2], -rw[3])
            if rw[0] < math.cos(0.5 * self.config.axis_min_angle):
                ri = g.lq_mul(g.lq_conj(ai), qi)
                if ri[0] < 0.0:
                    ri = (-ri[0], -ri[1], -ri[2], -ri[3])
                self._add(rw[1:], ri[1:], self.config.axis_weight * weight)
                self.n_axis += 1
                self.anchor = (qw, qi)
        warm = self.n_up <= self.config.min_pairs
        self._solve(self.config.warm_iterations if warm else self.config.iterations)
        return self.q_mount_lanes()


def estimate_mount(
    q_wrist: ArrayLike, q_imu: ArrayLike, weight: ArrayLike | None = None, config: MountConfig | None = None
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Batch form over M pairs: (q_mount after each pair (M, 4), calibrated flag (M,)); equals streaming."""
    qw = np.asarray(q_wrist, np.float64).reshape(-1, 4)
    qi = np.asarray(q_imu, np.float64).reshape(-1, 4)
    if qw.shape != qi.shape:
        raise ValueError(f"estimate_mount: shapes {qw.shape} and {qi.shape} differ")
    w = np.ones(len(qw)) if weight is None else np.asarray(weight, np.float64).reshape(-1)
    est = MountEstimator(config)
    out = np.empty((len(qw), 4))
    cal = np.zeros(len(qw), bool)
    for i, (a, b, c) in enumerate(zip(qw.tolist(), qi.tolist(), w.tolist(), strict=True)):
        out[i] = est.update(tuple(a), tuple(b), c)
        cal[i] = est.calibrated
    return out, cal
