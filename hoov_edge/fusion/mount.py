"""Strap (mount) calibration: the fixed rotation ``q_mount`` with ``q_imu = q_wrist * q_mount``.

While the hand is tracked the headset gives ``q_wrist`` (world) and the EKF gives ``q_imu`` (its own world,
which shares *up* with the headset's but may differ in yaw by an unknown, slowly drifting offset). Two kinds
of vector pairs relate the two body frames through ``A = R(q_mount)^T`` only, independent of that yaw offset:

* the up direction in both body frames: ``R_imu^T e_y = A R_wrist^T e_y`` (every tracked frame);
* the axis of the relative rotation between two tracked frames at least ``axis_min_angle`` apart:
  ``vec(q_imu,a^-1 q_imu,b) = A vec(q_wrist,a^-1 q_wrist,b)`` (gyro-accurate, independent of the EKF tilt).

``A`` is the robust Wahba solution over the pairs: each pair's weight is Cauchy-down-weighted by its
residual under the current estimate; the accumulated profile matrix gives Horn's 4x4 quaternion matrix
whose dominant eigenvector is solved exactly (:func:`top_eigen_sym4`, cyclic Jacobi in plain float
arithmetic) whenever an axis pair is added, so the streaming form and :func:`estimate_mount` run the same
operations on the same inputs and agree exactly, on every machine: LAPACK's ``eigh`` (numpy's OpenBLAS picks
its kernels by CPU) differs in the last bits between machines, which an early, near-degenerate Horn matrix
turns into a different mount estimate and so into different features.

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


def _nominal() -> tuple[float, float, float, float]:
    # columns: the sensor's x, y, z in the wrist frame (x towards the hand = -wrist y, y = -wrist x, z out
    # of the back of the wrist = -wrist z); the wrist frame is the headset's (y along the forearm to the
    # elbow). The simulator's devices are this mount with a strap rotation and a small misalignment.
    q = g.matrix_to_quat(np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]).T)
    w, x, y, z = (float(v) for v in g.quat_normalize(q))
    return (w, x, y, z)


#: The wristband's nominal wearing (wrist -> sensor rotation ``q_mount``, ``q_imu = q_wrist * q_mount``):
#: the mount the fusion uses until the strap calibration completes, and ``--mount forearm``.
NOMINAL_MOUNT: tuple[float, float, float, float] = _nominal()


@dataclass(frozen=True)
class MountConfig:
    cauchy_scale: float = 0.1  # residual (|v_imu - A v_wrist|, ~rad) where a pair's weight halves
    axis_min_angle: float = 20.0 * math.pi / 180.0  # rad between frames for a relative-rotation pair
    axis_weight: float = 4.0  # weight of an axis pair
    up_weight: float = 0.0  # weight of an up-vector pair (0: off, see the module docstring)
    min_pairs: int = 30  # up pairs before the estimate counts as calibrated
    min_axis_pairs: int = 6  # axis pairs before the estimate counts as calibrated
    min_gap: float = 0.2  # relative eigen-gap of Horn's matrix (a well-determined rotation) to calibrate
    # weight (x the pairs' total weight) of the prior mount in Horn's matrix: where the pairs leave the
    # rotation undetermined (one axis pair: any turn about it fits) the solution is the one nearest the
    # prior instead of whatever the eigen solver's rounding picks; 1e-5 of the pairs' weight moves a
    # determined solution by ~1e-3 deg and the eigen-gap by 1e-5 (min_gap 0.2)
    prior_weight: float = 1e-5


def _sumsq(m: list[list[float]], diagonal: bool) -> float:
    # a plain left-to-right sum: the built-in sum() of floats is compensated from Python 3.12 on, which
    # would make the bits depend on the Python version
    acc = 0.0
    for i in range(4):
        for j in range(4):
            if diagonal or i != j:
                acc += m[i][j] * m[i][j]
    return acc


def top_eigen_sym4(a: list[list[float]], max_sweeps: int = 50) -> tuple[tuple[float, float], tuple]:
    """The two largest eigenvalues (largest first) of a symmetric 4x4 matrix and the unit eigenvector of the
    largest, by cyclic Jacobi rotations in plain float arithmetic (+ - * / and sqrt, each correctly rounded,
    in a fixed order: the same bits on every machine and Python). As accurate as LAPACK's ``eigh`` (a few
    ulps of the matrix norm)."""
    m = [[float(a[i][j]) for j in range(4)] for i in range(4)]
    v = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
    scale = _sumsq(m, True)
    for _ in range(max_sweeps):
        if not _sumsq(m, False) > 1e-32 * scale:
            break
        for p in range(3):
            for q in range(p + 1, 4):
                apq = m[p][q]
                if apq == 0.0:
                    continue
                theta = (m[q][q] - m[p][p]) / (2.0 * apq)
                if abs(theta) > 1e150:  # theta^2 would overflow: t ~ 1 / (2 theta)
                    t = 0.5 / theta
                else:
                    t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
                    t = t if theta >= 0.0 else -t
                c = 1.0 / math.sqrt(t * t + 1.0)
                s = t * c
                for k in range(4):  # columns p, q of m (m <- m J)
                    mkp, mkq = m[k][p], m[k][q]
                    m[k][p] = c * mkp - s * mkq
                    m[k][q] = s * mkp + c * mkq
                for k in range(4):  # rows p, q (m <- J^T m)
                    mpk, mqk = m[p][k], m[q][k]
                    m[p][k] = c * mpk - s * mqk
                    m[q][k] = s * mpk + c * mqk
                m[p][q] = m[q][p] = 0.0
                for k in range(4):  # eigenvectors (v <- v J)
                    vkp, vkq = v[k][p], v[k][q]
                    v[k][p] = c * vkp - s * vkq
                    v[k][q] = s * vkp + c * vkq
    order = sorted(range(4), key=lambda i: (-m[i][i], i))
    top, second = order[0], order[1]
    x = tuple(v[k][top] for k in range(4))
    nx = math.sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3])
    return (m[top][top], m[second][second]), tuple(c / nx for c in x)


def _rot_l(q: tuple, v: tuple) -> tuple:
    return g.lm_apply(g.lq_matrix(q), v)


class MountEstimator:
    """Streaming estimator; :func:`estimate_mount` is the batch form over arrays of pairs."""

    def __init__(self, config: MountConfig | None = None, prior: tuple | None = NOMINAL_MOUNT) -> None:
        """``prior``: the mount (``q_mount``) preferred where the pairs leave it undetermined; None: none."""
        self.config = config or MountConfig()
        self._prior = None if prior is None else g.lq_conj(g.lq_normalize(tuple(float(v) for v in prior)))
        self.s = [0.0] * 9  # profile S = sum w r b^T (r = wrist-frame vector, b = imu-frame vector)
        self.qa: tuple = (1.0, 0.0, 0.0, 0.0)  # A = R(qa): wrist-frame -> imu-frame vectors
        self.wsum = 0.0
        self.n_up = 0
        self.n_axis = 0
        self.anchor: tuple[tuple, tuple] | None = None
        self.gap = 0.0

    @property
    def q_mount(self) -> NDArray[np.float64]:
        return np.array(g.lq_conj(self.qa))

    def q_mount_lanes(self) -> tuple:
        return g.lq_conj(self.qa)

    @property
    def calibrated(self) -> bool:
        c = self.config
        return self.n_up >= c.min_pairs and self.n_axis >= c.min_axis_pairs and self.gap >= c.min_gap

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

    def _solve(self) -> None:
        """Exact Wahba/Horn solution: the eigenvector of the largest eigenvalue of Horn's 4x4 matrix.

        (Power iterations warm-started from the previous estimate converged far too slowly when the true
        mount is near 180 deg from the start value; see docs/fusion.md.)
        """
        sxx, sxy, sxz, syx, syy, syz, szx, szy, szz = self.s
        n = [
            [sxx + syy + szz, syz - szy, szx - sxz, sxy - syx],
            [syz - szy, sxx - syy - szz, sxy + syx, szx + sxz],
            [szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy],
            [sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz],
        ]
        if not all(math.isfinite(v) for row in n for v in row) or not any(v != 0.0 for row in n for v in row):
            return
        if self._prior is not None and self.config.prior_weight > 0.0:
            lam = self.config.prior_weight * self.wsum
            p = self._prior
            n = [[n[i][j] + lam * (p[i] * p[j]) for j in range(4)] for i in range(4)]
        w, x = top_eigen_sym4(n)
        self.gap = (w[0] - w[1]) / max(self.wsum, 1e-12)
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
                self._solve()
        return self.q_mount_lanes()


def estimate_mount(
    q_wrist: ArrayLike,
    q_imu: ArrayLike,
    weight: ArrayLike | None = None,
    config: MountConfig | None = None,
    prior: tuple | None = NOMINAL_MOUNT,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Batch form over M pairs: (q_mount after each pair (M, 4), calibrated flag (M,)); equals streaming."""
    qw = np.asarray(q_wrist, np.float64).reshape(-1, 4)
    qi = np.asarray(q_imu, np.float64).reshape(-1, 4)
    if qw.shape != qi.shape:
        raise ValueError(f"estimate_mount: shapes {qw.shape} and {qi.shape} differ")
    w = np.ones(len(qw)) if weight is None else np.asarray(weight, np.float64).reshape(-1)
    est = MountEstimator(config, prior)
    out = np.empty((len(qw), 4))
    cal = np.zeros(len(qw), bool)
    for i, (a, b, c) in enumerate(zip(qw.tolist(), qi.tolist(), w.tolist(), strict=True)):
        out[i] = est.update(tuple(a), tuple(b), c)
        cal[i] = est.calibrated
    return out, cal
