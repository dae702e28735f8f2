"""Orientation EKF for a 6-axis IMU: error-state (multiplicative) filter, quaternion + gyro bias.

Conventions: ``q`` (w, x, y, z) maps sensor to world, world **y up**. The accelerometer measures specific
force, so a level sensor at rest reads ``+g`` on its up axis: ``a = R(q)^T [0, g, 0]``.

State: nominal ``q`` and gyro bias ``b`` (rad/s, sensor frame); error state ``dx = [dtheta (world frame, rad),
db]`` with covariance ``P`` (6x6), ``q_true = exp(dtheta) * q``.

* Propagation with the actual ``dt`` between timestamps: ``q <- q * exp((w - b) dt)``;
  ``Phi = [[I, -R dt], [0, I]]``, ``Q = diag(N_g^2 dt + (k_s |w| dt)^2, N_b^2 dt)``. Products of such Phi
  are sums of ``-R dt``, so the covariance is brought forward exactly only when a measurement comes
  (every ``update_interval``; the bias walk's tiny cross terms are dropped).
* Gravity measurement: the specific force rotated into the world frame and low-passed there (``acc_tau``,
  as in VQF: linear acceleration averages out in the world frame, gravity does not); its direction
  ``u ~ e_y + e_y x dtheta`` gives ``u_x = dtheta_z``, ``u_z = -dtheta_x``, a constant-H 2-D measurement
  (yaw is not touched). Samples with ``| |a| - g | > acc_gate`` (impacts) or saturated ones stay out of
  the low-pass; the noise can grow with the low-passed ``| |a| - g |`` (``acc_dyn_gain``); a chi^2
  innovation gate rejects outliers and gives way after ``recovery_time`` s so the filter cannot lock
  itself out. The low-pass state is rotated with every attitude correction.
* Rest detection (VQF-style: gyro and accel close to their low-passed values for ``rest_min_t``): the
  low-passed gyro is a direct measurement of the bias (all three axes).
* ``update_orientation(q_meas, sigma)``: absolute orientation (the headset's hand orientation times the
  strap mount), makes yaw and every bias axis observable; residuals above ``reset_angle`` reset the
  attitude to the measurement.

``_step_scalar`` (Python floats, one stream: the streaming call) and ``_step_vector`` (numpy lanes, B
independent streams per call) share every arithmetic expression and differ only in how selections are
written; ``_measure`` / ``_ori_update`` are shared outright. Results are bit-identical (tested).
Bad samples (non-finite values, ``dt <= 0``) are skipped and counted; the filter never emits NaN.
"""

from __future__ import annotations

import math
import operator
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge import geometry as g
from hoov_edge.fusion import native as _native
from hoov_edge.fusion.lanes import SCALAR, VECTOR, Ops

GRAVITY = 9.80665  # m/s^2
DEG = math.pi / 180.0


@dataclass(frozen=True)
class EKFConfig:
    """Filter parameters (SI units). Defaults: one set for every recording (see docs/fusion.md)."""

    gyro_noise: float = 0.003  # rad/s/sqrt(Hz): gyro white noise plus unmodelled errors
    gyro_scale_noise: float = 0.005  # process noise proportional to |w| dt (scale/misalignment errors)
    acc_noise: float = 0.05  # gravity-direction noise (rad) of the low-passed measurement
    acc_dyn_gain: float = 0.0  # extra sigma per unit of low-passed | |a| - g | / g
    acc_gate: float = 4.0 * GRAVITY  # m/s^2: | |a| - g | above -> sample kept out of the gravity low-pass
    innov_gate: float = 25.0  # chi^2 (2 dof) innovation gate
    recovery_time: float = 1.0  # s of consecutive innovation rejections before forcing acceptance
    acc_tau: float = 3.0  # s, low-pass of the world-frame specific force (linear acceleration averages out)
    update_interval: float = 0.01  # s between measurement (covariance) updates
    rest_rate: float = 100.0  # Hz: rest_bias_sigma is per 1/rest_rate of rest
    bias_walk: float = 1e-5  # rad/s/sqrt(s) gyro-bias random walk
    bias_init_sigma: float = 0.5 * DEG  # rad/s
    bias_clip: float = 5.0 * DEG  # rad/s, |b_i| is clipped to this
    rest_gyro_th: float = 2.0 * DEG  # rad/s, |w - lp(w)| below -> rest candidate
    rest_acc_th: float = 0.5  # m/s^2, |a - lp(a)| below -> rest candidate
    rest_tau: float = 0.5  # s, low-pass time constant of the rest detector
    rest_min_t: float = 1.5  # s of rest before the bias is measured
    rest_bias_sigma: float = 0.02 * DEG  # rad/s, noise of the rest bias measurement (per sample)
    acc_range: float = 8.0 * GRAVITY  # m/s^2 full scale; |a_i| >= 0.98 * range is saturation
    gyro_range: float = 2000.0 * DEG  # rad/s full scale
    max_dt: float = 0.1  # s; longer gaps are not integrated (attitude uncertainty inflated instead)
    gap_rate_sigma: float = 1.0  # rad/s assumed unknown rate over a gap
    init_tilt_sigma: float = 5.0 * DEG
    init_yaw_sigma: float = 30.0 * DEG
    reset_angle: float = 25.0 * DEG  # orientation-update residual above this resets the attitude

    def to_dict(self) -> dict[str, float]:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> EKFConfig:
        names = {f.name for f in fields(cls)}
        unknown = set(d) - names
        if unknown:
            raise ValueError(f"EKFConfig: unknown keys {sorted(unknown)}")
        return cls(**{k: float(v) for k, v in d.items()})


STAT_NAMES = (
    "samples",  # samples offered
    "skipped_nonfinite",  # NaN/inf in t, gyro or acc: sample skipped
    "skipped_dt",  # dt <= 0 (duplicate / non-monotonic timestamp): sample skipped
    "gaps",  # dt > max_dt: not integrated, attitude uncertainty inflated
    "gyro_saturated",  # a gyro axis at full scale: integrated clipped, uncertainty inflated
    "acc_saturated",  # an accel axis at full scale: accel update skipped
    "acc_gated_dyn",  # | |a| - g | > acc_gate: accel update skipped
    "acc_gated_innov",  # chi^2 innovation gate: accel update skipped
    "acc_recovered",  # accepted after recovery_time of rejections
    "rest",  # samples with rest detected (bias measured)
    "ori_updates",  # absolute orientation updates applied
    "ori_resets",  # ... of which reset the attitude (residual > reset_angle)
    "ori_rejected",  # non-finite orientation measurements ignored
)


class EKFState:
    """Filter state; each field is a lane value (float, or (B,) array)."""

    __slots__ = (
        "alp", "awl", "b", "dlp", "glp", "init", "p", "q", "qa", "r", "rej_t", "rest_t", "sa", "sdt", "stats",
        "t", "t_upd",
    )  # fmt: skip

    def __init__(self) -> None:
        self.q: tuple = (1.0, 0.0, 0.0, 0.0)
        self.b: tuple = (0.0, 0.0, 0.0)
        self.p: tuple = tuple([0.0] * 36)  # row-major 6x6, at time t_upd
        self.sa: tuple = tuple([0.0] * 9)  # accumulated -R dt since t_upd (Phi = [[I, sa], [0, I]])
        self.qa: Any = 0.0  # accumulated attitude process noise since t_upd (rad^2)
        self.sdt: Any = 0.0  # time since t_upd
        self.glp: tuple = (0.0, 0.0, 0.0)  # rest detector: low-passed gyro (sensor frame)
        self.alp: tuple = (0.0, GRAVITY, 0.0)  # rest detector: low-passed accel (sensor frame)
        self.awl: tuple = (0.0, GRAVITY, 0.0)  # low-passed specific force in the world frame
        self.r: tuple = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)  # R(q), row-major
        self.dlp: Any = 0.0  # low-passed | |a| - g | (m/s^2): scales the gravity-measurement noise
        self.t: Any = 0.0
        self.t_upd: Any = 0.0
        self.init: Any = False
        self.rest_t: Any = 0.0
        self.rej_t: Any = 0.0
        self.stats: dict[str, Any] = dict.fromkeys(STAT_NAMES, 0)

    def copy(self) -> EKFState:
        s = EKFState.__new__(EKFState)
        for k in _COPY_SLOTS:
            setattr(s, k, getattr(self, k))
        s.stats = dict(self.stats)
        return s

    # the compiled kernel's layout (``_ckernels.Ekf.export`` / ``load``); scalar states only
    def to_native(self) -> tuple:
        floats = (*self.q, *self.b, *self.p, *self.sa, self.qa, self.sdt, *self.glp, *self.alp, *self.awl)
        floats = (*floats, *self.r, self.dlp, self.t, self.t_upd)
        return floats, bool(self.init), self.rest_t, self.rej_t, tuple(int(self.stats[n]) for n in STAT_NAMES)

    @classmethod
    def from_native(cls, packed: tuple) -> EKFState:
        f, init, rest_t, rej_t, stats = packed
        s = cls()
        s.q, s.b, s.p, s.sa = f[0:4], f[4:7], f[7:43], f[43:52]
        s.qa, s.sdt = f[52], f[53]
        s.glp, s.alp, s.awl, s.r = f[54:57], f[57:60], f[60:63], f[63:72]
        s.dlp, s.t, s.t_upd = f[72], f[73], f[74]
        s.init, s.rest_t, s.rej_t = init, rest_t, rej_t
        s.stats = dict(zip(STAT_NAMES, stats, strict=True))
        return s


_COPY_SLOTS = tuple(k for k in EKFState.__slots__ if k != "stats")


def _init_p(cfg: EKFConfig, z: Any) -> tuple:
    tv = cfg.init_tilt_sigma * cfg.init_tilt_sigma + z
    yv = cfg.init_yaw_sigma * cfg.init_yaw_sigma + z
    bv = cfg.bias_init_sigma * cfg.bias_init_sigma + z
    return (
        tv, z, z, z, z, z,
        z, yv, z, z, z, z,
        z, z, tv, z, z, z,
        z, z, z, bv, z, z,
        z, z, z, z, bv, z,
        z, z, z, z, z, bv,
    )  # fmt: skip


def _tilt_quat(ops: Ops, ax: Any, ay: Any, az: Any) -> tuple:
    """Sensor->world rotation taking the measured up direction onto +y (yaw 0)."""
    n = ops.maximum(ops.sqrt(ax * ax + ay * ay + az * az), 1e-9)
    ux, uy, uz = ax / n, ay / n, az / n
    # shortest rotation u -> e_y: normalize(1 + u.e_y, u x e_y), u x e_y = (-uz, 0, ux)
    w = 1.0 + uy
    flip = w < 1e-6  # upside down: 180 deg about x
    z0 = 0.0 * w
    return g.lq_normalize(ops.selt(flip, (z0, z0 + 1.0, z0, z0), (w, -uz, z0, ux)))


def _sym(p: list) -> list:
    for i in range(6):
        for j in range(i + 1, 6):
            p[j * 6 + i] = p[i * 6 + j]
    return p


# Symmetric 6x6 results are computed on the upper triangle only (flat index, i, j for j >= i) and then
# spread to the full row-major 36-tuple: the lower entries are the very same floats ``_sym`` would copy.
_UPPER6 = tuple((i * 6 + j, i, j) for i in range(6) for j in range(i, 6))
_sym_from_upper = operator.itemgetter(
    *(_UPPER6.index((min(i, j) * 6 + max(i, j), min(i, j), max(i, j))) for i in range(6) for j in range(6))
)


def _m3_mul(a: tuple, b: tuple) -> tuple:
    """``A B`` for row-major 3x3 9-tuples (each entry summed left to right over k)."""
    return (
        a[0] * b[0] + a[1] * b[3] + a[2] * b[6], a[0] * b[1] + a[1] * b[4] + a[2] * b[7],
        a[0] * b[2] + a[1] * b[5] + a[2] * b[8],
        a[3] * b[0] + a[4] * b[3] + a[5] * b[6], a[3] * b[1] + a[4] * b[4] + a[5] * b[7],
        a[3] * b[2] + a[4] * b[5] + a[5] * b[8],
        a[6] * b[0] + a[7] * b[3] + a[8] * b[6], a[6] * b[1] + a[7] * b[4] + a[8] * b[7],
        a[6] * b[2] + a[7] * b[5] + a[8] * b[8],
    )  # fmt: skip


def _m3_mul_t(a: tuple, b: tuple) -> tuple:
    """``A B^T`` for row-major 3x3 9-tuples (each entry summed left to right over k)."""
    return (
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2], a[0] * b[3] + a[1] * b[4] + a[2] * b[5],
        a[0] * b[6] + a[1] * b[7] + a[2] * b[8],
        a[3] * b[0] + a[4] * b[1] + a[5] * b[2], a[3] * b[3] + a[4] * b[4] + a[5] * b[5],
        a[3] * b[6] + a[4] * b[7] + a[5] * b[8],
        a[6] * b[0] + a[7] * b[1] + a[8] * b[2], a[6] * b[3] + a[7] * b[4] + a[8] * b[5],
        a[6] * b[6] + a[7] * b[7] + a[8] * b[8],
    )  # fmt: skip


def _flush(s: EKFState, cfg: EKFConfig) -> tuple:
    """Covariance at the current time: apply the accumulated Phi and Q since t_upd (exact for the attitude
    noise; the bias random walk is added on the bias block only, its cross terms are O(N_b^2 dt^2)).

    With ``Phi = [[I, A], [0, I]]`` (``A`` = accumulated ``-R dt``): ``P_aa += A P_ab^T + P_ab A^T +
    A P_bb A^T + Q_a I``, ``P_ab += A P_bb``, ``P_bb += Q_b I``; returned symmetric (row-major 36-tuple)."""
    p = s.p
    a = s.sa
    pbb = (p[21], p[22], p[23], p[27], p[28], p[29], p[33], p[34], p[35])
    pab = (p[3], p[4], p[5], p[9], p[10], p[11], p[15], p[16], p[17])
    tm = _m3_mul(a, pbb)  # A P_bb
    u = _m3_mul_t(a, pab)  # A P_ab^T
    w = _m3_mul_t(tm, a)  # A P_bb A^T
    qa = s.qa
    qb = cfg.bias_walk * cfg.bias_walk * s.sdt
    a00 = p[0] + u[0] + u[0] + w[0] + qa
    a01 = p[1] + u[1] + u[3] + w[1]
    a02 = p[2] + u[2] + u[6] + w[2]
    a11 = p[7] + u[4] + u[4] + w[4] + qa
    a12 = p[8] + u[5] + u[7] + w[5]
    a22 = p[14] + u[8] + u[8] + w[8] + qa
    b0 = (p[3] + tm[0], p[4] + tm[1], p[5] + tm[2])
    b1 = (p[9] + tm[3], p[10] + tm[4], p[11] + tm[5])
    b2 = (p[15] + tm[6], p[16] + tm[7], p[17] + tm[8])
    c00, c01, c02, c11, c12, c22 = p[21] + qb, p[22], p[23], p[28] + qb, p[29], p[35] + qb
    return (
        a00, a01, a02, *b0,
        a01, a11, a12, *b1,
        a02, a12, a22, *b2,
        b0[0], b1[0], b2[0], c00, c01, c02,
        b0[1], b1[1], b2[1], c01, c11, c12,
        b0[2], b1[2], b2[2], c02, c12, c22,
    )  # fmt: skip


def _init_lanes(s: EKFState, t: Any, gyr: tuple, acc: tuple, cfg: EKFConfig, ops: Ops, first: Any) -> None:
    """Initialise lanes where ``first``: tilt from gravity (yaw 0), initial covariance, filter states."""
    ax, ay, az = acc
    q0 = _tilt_quat(ops, ax, ay, az)
    r0 = g.lq_matrix(q0)
    aw0 = g.lm_apply(r0, acc)
    sel = ops.selt
    s.q = sel(first, q0, s.q)
    s.r = sel(first, r0, s.r)
    s.p = sel(first, _init_p(cfg, 0.0 * t), s.p)
    s.glp = sel(first, gyr, s.glp)
    s.alp = sel(first, acc, s.alp)
    s.awl = sel(first, aw0, s.awl)
    s.t_upd = ops.where(first, t, s.t_upd)
    s.t = ops.where(first, t, s.t)


def _step_scalar(s: EKFState, t: float, gyr: tuple, acc: tuple, cfg: EKFConfig) -> EKFState:
    """One sample, one stream, Python floats. Same arithmetic as :func:`_step_vector` (tests assert
    bit-identical results); only the selection logic is written with ``if`` instead of ``where``."""
    st = s.stats
    st["samples"] += 1
    gx, gy, gz = gyr
    ax, ay, az = acc
    isf = math.isfinite
    if not (isf(t) and isf(gx) and isf(gy) and isf(gz) and isf(ax) and isf(ay) and isf(az)):
        st["skipped_nonfinite"] += 1
        return s
    was_init = s.init
    if was_init:
        if not t > s.t:
            st["skipped_dt"] += 1
            return s
    else:
        _init_lanes(s, t, gyr, acc, cfg, SCALAR, True)
    dt = t - s.t
    gl = 0.98 * cfg.gyro_range
    al = 0.98 * cfg.acc_range
    gsat = abs(gx) >= gl or abs(gy) >= gl or abs(gz) >= gl
    asat = abs(ax) >= al or abs(ay) >= al or abs(az) >= al
    gap = dt > cfg.max_dt
    if gsat:
        st["gyro_saturated"] += 1
    if asat:
        st["acc_saturated"] += 1
    if gap:
        st["gaps"] += 1
    dti = 0.0 if gap else dt
    # ---- propagation of the nominal state; Phi and Q accumulated for the next covariance update
    b = s.b
    wx, wy, wz = gx - b[0], gy - b[1], gz - b[2]
    r = s.r
    q = g.lq_normalize(g.lq_mul(s.q, g.lq_from_rotvec_small(wx * dti, wy * dti, wz * dti)))
    sa = s.sa
    s.sa = (
        sa[0] - r[0] * dti, sa[1] - r[1] * dti, sa[2] - r[2] * dti,
        sa[3] - r[3] * dti, sa[4] - r[4] * dti, sa[5] - r[5] * dti,
        sa[6] - r[6] * dti, sa[7] - r[7] * dti, sa[8] - r[8] * dti,
    )  # fmt: skip
    wn2 = wx * wx + wy * wy + wz * wz
    qa = (
        cfg.gyro_noise * cfg.gyro_noise * dti
        + (cfg.gyro_scale_noise * cfg.gyro_scale_noise) * wn2 * dti * dti
    )
    if gap:
        qa = qa + (cfg.gap_rate_sigma * cfg.gap_rate_sigma) * dt * dt
    if gsat:
        qa = qa + (0.1 * cfg.gyro_range * dti) * (0.1 * cfg.gyro_range * dti)
    s.qa = s.qa + qa
    s.sdt = s.sdt + dt
    # ---- rest detector (sensor-frame low-passes)
    alpha = dt / (cfg.rest_tau + dt)
    glp = s.glp
    alp = s.alp
    glp = (glp[0] + alpha * (gx - glp[0]), glp[1] + alpha * (gy - glp[1]), glp[2] + alpha * (gz - glp[2]))
    alp = (alp[0] + alpha * (ax - alp[0]), alp[1] + alpha * (ay - alp[1]), alp[2] + alpha * (az - alp[2]))
    dgx, dgy, dgz = gx - glp[0], gy - glp[1], gz - glp[2]
    dax, day, daz = ax - alp[0], ay - alp[1], az - alp[2]
    bc = cfg.bias_clip
    still = (
        was_init
        and dgx * dgx + dgy * dgy + dgz * dgz < cfg.rest_gyro_th * cfg.rest_gyro_th
        and dax * dax + day * day + daz * daz < cfg.rest_acc_th * cfg.rest_acc_th
        and abs(glp[0]) < bc and abs(glp[1]) < bc and abs(glp[2]) < bc
        and not (gsat or asat or gap)
    )  # fmt: skip
    s.rest_t = s.rest_t + dt if still else 0.0
    # ---- world-frame low-passed specific force (gravity direction measurement)
    an = math.sqrt(ax * ax + ay * ay + az * az)
    dyn = abs(an - GRAVITY)
    acc_ok = not asat and dyn <= cfg.acc_gate
    if not asat and not acc_ok:
        st["acc_gated_dyn"] += 1
    r = g.lq_matrix(q)
    aw = g.lm_apply(r, acc)
    beta = dt / (cfg.acc_tau + dt) if acc_ok else 0.0
    awl = s.awl
    s.awl = (
        awl[0] + beta * (aw[0] - awl[0]),
        awl[1] + beta * (aw[1] - awl[1]),
        awl[2] + beta * (aw[2] - awl[2]),
    )
    s.dlp = s.dlp + beta * (dyn - s.dlp)
    s.q, s.r, s.glp, s.alp = q, r, glp, alp
    s.t = t
    s.init = True
    if was_init and t - s.t_upd >= cfg.update_interval:
        _measure(s, True, cfg, SCALAR)
    return s


def _step_vector(s: EKFState, t: Any, gyr: tuple, acc: tuple, cfg: EKFConfig) -> EKFState:
    """One sample for B streams (numpy lanes); see :func:`_step_scalar`."""
    st = s.stats
    st["samples"] = st["samples"] + 1
    gx, gy, gz = gyr
    ax, ay, az = acc
    where = np.where
    finite = np.isfinite(t) & np.isfinite(gx) & np.isfinite(gy) & np.isfinite(gz)
    finite &= np.isfinite(ax) & np.isfinite(ay) & np.isfinite(az)
    was_init = s.init
    good_dt = ~was_init | (where(finite, t, s.t) > s.t)
    valid = finite & good_dt
    st["skipped_nonfinite"] = st["skipped_nonfinite"] + ~finite
    st["skipped_dt"] = st["skipped_dt"] + (finite & ~good_dt)
    old = None
    if not np.all(valid):
        old = s.copy()
        gx, gy, gz = (where(finite, v, 0.0) for v in (gx, gy, gz))
        ax, az = where(finite, ax, 0.0), where(finite, az, 0.0)
        ay = where(finite, ay, GRAVITY)
        t = where(valid, t, s.t + 1.0)
        gyr, acc = (gx, gy, gz), (ax, ay, az)
    first = ~was_init
    if np.any(first):
        _init_lanes(s, t, gyr, acc, cfg, VECTOR, first)
    dt = t - s.t
    gl = 0.98 * cfg.gyro_range
    al = 0.98 * cfg.acc_range
    gsat = (np.abs(gx) >= gl) | (np.abs(gy) >= gl) | (np.abs(gz) >= gl)
    asat = (np.abs(ax) >= al) | (np.abs(ay) >= al) | (np.abs(az) >= al)
    gap = dt > cfg.max_dt
    st["gyro_saturated"] = st["gyro_saturated"] + (valid & gsat)
    st["acc_saturated"] = st["acc_saturated"] + (valid & asat)
    st["gaps"] = st["gaps"] + (valid & gap)
    dti = where(gap, 0.0, dt)
    b = s.b
    wx, wy, wz = gx - b[0], gy - b[1], gz - b[2]
    r = s.r
    q = g.lq_normalize(g.lq_mul(s.q, g.lq_from_rotvec_small(wx * dti, wy * dti, wz * dti)))
    sa = s.sa
    s.sa = (
        sa[0] - r[0] * dti, sa[1] - r[1] * dti, sa[2] - r[2] * dti,
        sa[3] - r[3] * dti, sa[4] - r[4] * dti, sa[5] - r[5] * dti,
        sa[6] - r[6] * dti, sa[7] - r[7] * dti, sa[8] - r[8] * dti,
    )  # fmt: skip
    wn2 = wx * wx + wy * wy + wz * wz
    qa = (
        cfg.gyro_noise * cfg.gyro_noise * dti
        + (cfg.gyro_scale_noise * cfg.gyro_scale_noise) * wn2 * dti * dti
    )
    if np.any(gap):
        qa = where(gap, qa + (cfg.gap_rate_sigma * cfg.gap_rate_sigma) * dt * dt, qa)
    if np.any(gsat):
        qa = where(gsat, qa + (0.1 * cfg.gyro_range * dti) * (0.1 * cfg.gyro_range * dti), qa)
    s.qa = s.qa + qa
    s.sdt = s.sdt + dt
    alpha = dt / (cfg.rest_tau + dt)
    glp = s.glp
    alp = s.alp
    glp = (glp[0] + alpha * (gx - glp[0]), glp[1] + alpha * (gy - glp[1]), glp[2] + alpha * (gz - glp[2]))
    alp = (alp[0] + alpha * (ax - alp[0]), alp[1] + alpha * (ay - alp[1]), alp[2] + alpha * (az - alp[2]))
    dgx, dgy, dgz = gx - glp[0], gy - glp[1], gz - glp[2]
    dax, day, daz = ax - alp[0], ay - alp[1], az - alp[2]
    bc = cfg.bias_clip
    still = (
        was_init
        & (dgx * dgx + dgy * dgy + dgz * dgz < cfg.rest_gyro_th * cfg.rest_gyro_th)
        & (dax * dax + day * day + daz * daz < cfg.rest_acc_th * cfg.rest_acc_th)
        & (np.abs(glp[0]) < bc) & (np.abs(glp[1]) < bc) & (np.abs(glp[2]) < bc)
        & ~(gsat | asat | gap)
    )  # fmt: skip
    s.rest_t = where(still, s.rest_t + dt, 0.0)
    an = np.sqrt(ax * ax + ay * ay + az * az)
    dyn = np.abs(an - GRAVITY)
    acc_ok = ~asat & (dyn <= cfg.acc_gate)
    st["acc_gated_dyn"] = st["acc_gated_dyn"] + (valid & ~asat & ~acc_ok)
    r = g.lq_matrix(q)
    aw = g.lm_apply(r, acc)
    beta = where(acc_ok, dt / (cfg.acc_tau + dt), 0.0)
    awl = s.awl
    s.awl = (
        awl[0] + beta * (aw[0] - awl[0]),
        awl[1] + beta * (aw[1] - awl[1]),
        awl[2] + beta * (aw[2] - awl[2]),
    )
    s.dlp = s.dlp + beta * (dyn - s.dlp)
    s.q, s.r, s.glp, s.alp = q, r, glp, alp
    s.t = t
    s.init = np.ones_like(was_init)
    due = was_init & (t - s.t_upd >= cfg.update_interval)
    if np.any(due):
        _measure(s, due, cfg, VECTOR)
    if old is not None:
        return _select_state(valid, s, old, keep_stats=True)
    return s


def _step(s: EKFState, t: Any, gyr: tuple, acc: tuple, cfg: EKFConfig, ops: Ops) -> EKFState:
    """Advance by one sample (lanes); ``s`` is updated in place (vector: possibly a new object)."""
    if ops.vector:
        return _step_vector(s, t, gyr, acc, cfg)
    return _step_scalar(s, t, gyr, acc, cfg)


def _measure(s: EKFState, due: Any, cfg: EKFConfig, ops: Ops) -> None:
    """Covariance propagation to now, then rest-bias and gravity updates (lanes where ``due``)."""
    st = s.stats
    vec = ops.vector
    where = ops.where
    selt = ops.selt
    dt = s.sdt
    z = 0.0 * dt
    p = _flush(s, cfg)
    q = s.q
    b = s.b
    # rest: low-passed gyro measures the bias directly
    rest = ops.land(s.rest_t >= cfg.rest_min_t, due)
    if vec:
        st["rest"] = st["rest"] + rest
    else:
        st["rest"] += rest
    if ops.any(rest):
        glp = s.glp
        var = cfg.rest_bias_sigma * cfg.rest_bias_sigma / ops.maximum(dt * cfg.rest_rate, 1.0)
        pr, dx = _update3(p, 3, (glp[0] - b[0], glp[1] - b[1], glp[2] - b[2]), var, ops)
        qr, br = _inject(q, b, dx, cfg, ops)
        p = selt(rest, pr, p)
        q = selt(rest, qr, q)
        b = selt(rest, br, b)
        s.awl = selt(rest, _rot_small(s.awl, dx), s.awl)
    # gravity direction from the world-frame low-pass
    awl = s.awl
    an = ops.maximum(ops.sqrt(awl[0] * awl[0] + awl[1] * awl[1] + awl[2] * awl[2]), 1e-6)
    r1 = awl[0] / an  # = dtheta_z
    r2 = awl[2] / an  # = -dtheta_x
    sig = cfg.acc_noise + cfg.acc_dyn_gain * s.dlp / GRAVITY
    var = sig * sig
    s11 = p[14] + var
    s22 = p[0] + var
    s12 = -p[12]
    det = s11 * s22 - s12 * s12
    i11 = s22 / det
    i12 = -s12 / det
    i22 = s11 / det
    d2 = r1 * (i11 * r1 + i12 * r2) + r2 * (i12 * r1 + i22 * r2)
    innov_ok = d2 <= cfg.innov_gate
    rec = ops.land(ops.lnot(innov_ok), s.rej_t + dt >= cfg.recovery_time)
    accept = ops.land(due, ops.lor(innov_ok, rec))
    s.rej_t = where(due, where(accept, z, s.rej_t + dt), s.rej_t)
    if vec:
        st["acc_gated_innov"] = st["acc_gated_innov"] + (due & ~accept)
        st["acc_recovered"] = st["acc_recovered"] + (accept & rec)
    else:
        st["acc_gated_innov"] += due and not accept
        st["acc_recovered"] += accept and rec
    if ops.any(accept):
        k1 = [0.0] * 6
        k2 = [0.0] * 6
        dx = [0.0] * 6
        for i in range(6):
            c1 = p[i * 6 + 2]
            c2 = -p[i * 6]
            k1[i] = c1 * i11 + c2 * i12
            k2[i] = c1 * i12 + c2 * i22
            dx[i] = k1[i] * r1 + k2[i] * r2
        pn = _sym_from_upper([p[ij] - k1[i] * p[12 + j] + k2[i] * p[j] for ij, i, j in _UPPER6])
        qn, bn = _inject(q, b, tuple(dx), cfg, ops)
        p = selt(accept, pn, p)
        q = selt(accept, qn, q)
        b = selt(accept, bn, b)
        s.awl = selt(accept, _rot_small(awl, dx), awl)
    # commit (lanes not due keep everything, including their accumulators)
    s.p = selt(due, tuple(p), s.p)
    s.q = selt(due, q, s.q)
    s.r = g.lq_matrix(s.q)
    s.b = selt(due, b, s.b)
    s.sa = selt(due, tuple([z] * 9), s.sa)
    s.qa = where(due, z, s.qa)
    s.sdt = where(due, z, s.sdt)
    s.t_upd = where(due, s.t, s.t_upd)


def _rot_small(v: tuple, dx: Any) -> tuple:
    """Rotate a world vector by the injected attitude correction exp(dtheta) (dtheta = dx[0:3])."""
    return g.lm_apply(g.lq_matrix(g.lq_from_rotvec_small(dx[0], dx[1], dx[2])), v)


def _inv3(m: tuple) -> tuple:
    a, b, c, d, e, f, gg, h, i = m
    c00 = e * i - f * h
    c01 = c * h - b * i
    c02 = b * f - c * e
    c10 = f * gg - d * i
    c11 = a * i - c * gg
    c12 = c * d - a * f
    c20 = d * h - e * gg
    c21 = b * gg - a * h
    c22 = a * e - b * d
    det = a * c00 + b * c10 + c * c20
    return (c00 / det, c01 / det, c02 / det, c10 / det, c11 / det, c12 / det, c20 / det, c21 / det, c22 / det)


def _update3(p: Any, o: int, res: tuple, var: Any, ops: Ops) -> tuple[tuple, tuple]:
    """Kalman update with H selecting the 3 states at offset ``o``: returns (P, dx)."""
    d = o * 6 + o
    sm = (
        p[d] + var, p[d + 1], p[d + 2],
        p[d + 6], p[d + 7] + var, p[d + 8],
        p[d + 12], p[d + 13], p[d + 14] + var,
    )  # fmt: skip
    s0, s1, s2, s3, s4, s5, s6, s7, s8 = _inv3(sm)
    # K = P H^T S^-1: row i of K from row i of the 6x3 column block P[:, o:o+3]
    k = [
        (p0 * s0 + p1 * s3 + p2 * s6, p0 * s1 + p1 * s4 + p2 * s7, p0 * s2 + p1 * s5 + p2 * s8)
        for p0, p1, p2 in [(p[i * 6 + o], p[i * 6 + o + 1], p[i * 6 + o + 2]) for i in range(6)]
    ]
    r0, r1, r2 = res
    dx = tuple([k0 * r0 + k1 * r1 + k2 * r2 for k0, k1, k2 in k])
    o0, o1, o2 = o * 6, (o + 1) * 6, (o + 2) * 6
    pn = _sym_from_upper(
        [p[ij] - k[i][0] * p[o0 + j] - k[i][1] * p[o1 + j] - k[i][2] * p[o2 + j] for ij, i, j in _UPPER6]
    )
    return pn, dx


def _inject(q: tuple, b: tuple, dx: tuple, cfg: EKFConfig, ops: Ops) -> tuple[tuple, tuple]:
    qn = g.lq_normalize(g.lq_mul(g.lq_from_rotvec_small(dx[0], dx[1], dx[2]), q))
    c = cfg.bias_clip
    mx, mn = ops.maximum, ops.minimum
    return qn, (mx(-c, mn(c, b[0] + dx[3])), mx(-c, mn(c, b[1] + dx[4])), mx(-c, mn(c, b[2] + dx[5])))


def _ori_update(s: EKFState, qm: tuple, sigma: Any, cfg: EKFConfig, ops: Ops) -> EKFState:
    """Absolute orientation measurement ``qm`` (sensor->world, lanes) with isotropic noise ``sigma`` rad.

    Returns a new state (``s`` is not modified)."""
    vec = ops.vector
    out = s.copy()
    st = out.stats
    ok = ops.land(
        ops.land(
            ops.land(ops.isfinite(qm[0]), ops.isfinite(qm[1])),
            ops.land(ops.isfinite(qm[2]), ops.isfinite(qm[3])),
        ),
        ops.land(ops.isfinite(sigma), sigma > 0.0),
    )
    nq = qm[0] * qm[0] + qm[1] * qm[1] + qm[2] * qm[2] + qm[3] * qm[3] if (vec or ok) else 0.0
    ok = ops.land(ok, ops.land(nq > 1e-12, s.init))
    if not vec:
        if not ok:
            st["ori_rejected"] += 1
            return out
    else:
        st["ori_rejected"] = st["ori_rejected"] + ~ok
        one = 1.0 + 0.0 * nq
        qm = (np.where(ok, qm[0], one), *(np.where(ok, v, 0.0 * one) for v in qm[1:]))
        sigma = np.where(ok, sigma, one)
    qm = g.lq_normalize(qm)
    p = _flush(s, cfg)
    e = g.lq_mul(qm, g.lq_conj(s.q))  # world-frame error rotation
    sgn = ops.where(e[0] < 0.0, -1.0, 1.0)
    ew = e[0] * sgn
    res = (2.0 * e[1] * sgn, 2.0 * e[2] * sgn, 2.0 * e[3] * sgn)
    reset = ew < math.cos(0.5 * cfg.reset_angle)
    var = sigma * sigma
    pu, dx = _update3(p, 0, res, var, ops)
    q_u, b_u = _inject(s.q, s.b, dx, cfg, ops)
    awl_u = _rot_small(s.awl, dx)
    if vec or reset:
        # reset: attitude := measurement, attitude covariance := var I, cross terms cleared
        pr = list(p)
        z = 0.0 * var
        for i in range(3):
            for j in range(6):
                pr[i * 6 + j] = z
                pr[j * 6 + i] = z
            pr[i * 6 + i] = var
        awl_r = g.lm_apply(g.lq_matrix(qm), g.lm_apply_t(g.lq_matrix(s.q), s.awl))
        q_u = ops.selt(reset, qm, q_u)
        b_u = ops.selt(reset, s.b, b_u)
        pu = ops.selt(reset, tuple(pr), pu)
        awl_u = ops.selt(reset, awl_r, awl_u)
    z = 0.0 * var
    out.q = ops.selt(ok, q_u, s.q)
    out.r = g.lq_matrix(out.q)
    out.b = ops.selt(ok, b_u, s.b)
    out.p = ops.selt(ok, pu, s.p)
    out.awl = ops.selt(ok, awl_u, s.awl)
    out.sa = ops.selt(ok, tuple([z] * 9), s.sa)
    out.qa = ops.where(ok, z, s.qa)
    out.sdt = ops.where(ok, z, s.sdt)
    out.t_upd = ops.where(ok, s.t, s.t_upd)
    if vec:
        st["ori_updates"] = st["ori_updates"] + ok
        st["ori_resets"] = st["ori_resets"] + (ok & reset)
    else:
        st["ori_updates"] += 1
        st["ori_resets"] += reset
    return out


def _select_state(c: Any, a: EKFState, b: EKFState, keep_stats: bool = False) -> EKFState:
    out = EKFState()
    for k in EKFState.__slots__:
        va, vb = getattr(a, k), getattr(b, k)
        if k == "stats":
            out.stats = va if keep_stats else {n: np.where(c, va[n], vb[n]) for n in va}
        elif isinstance(va, tuple):
            setattr(out, k, tuple(np.where(c, x, y) for x, y in zip(va, vb, strict=True)))
        else:
            setattr(out, k, np.where(c, va, vb))
    return out


# ------------------------------------------------------------------------------------------------ public
class OrientationEKF(_native.CompiledBacked):
    """Streaming filter for one IMU (Python-float lanes; the B=1 case of :func:`run_batch`).

    ``native`` (default): run on the compiled kernels where :func:`hoov_edge.fusion.native.kernels` offers
    them (the same floats; see that module); False keeps the Python kernels. ``state`` reads and writes
    the full :class:`EKFState` either way (compiled: reading gives a copy; assign it back to change the
    filter)."""

    def __init__(self, config: EKFConfig | None = None, native: bool = True) -> None:
        self.config = config or EKFConfig()
        self._state = EKFState()
        self._attach_default(native)

    def attach(self, mod: Any) -> None:
        """Continue on the compiled kernels of ``mod`` (the current state carries over)."""
        c = mod.Ekf(_native.ekf_config(self.config))
        c.load(*self._state.to_native())
        self._c = c

    def _python_state(self) -> dict[str, Any]:
        return {"_state": self.state}

    @property
    def state(self) -> EKFState:
        return self._state if self._c is None else EKFState.from_native(self._c.export())

    @state.setter
    def state(self, s: EKFState) -> None:
        if self._c is None:
            self._state = s
        else:
            self._c.load(*s.to_native())

    def step(self, t: float, gyro: ArrayLike, acc: ArrayLike) -> NDArray[np.float64]:
        """One sample: host time ``t`` (s), ``gyro`` (rad/s), ``acc`` (m/s^2), sensor frame -> q (4,)."""
        gx, gy, gz = (float(v) for v in gyro)  # type: ignore[union-attr]
        ax, ay, az = (float(v) for v in acc)  # type: ignore[union-attr]
        return np.array(self.step_lanes(float(t), (gx, gy, gz), (ax, ay, az)))

    def step_lanes(self, t: float, gyro: tuple, acc: tuple) -> tuple:
        """As :meth:`step` with float tuples in and the quaternion tuple out (no numpy overhead)."""
        if self._c is not None:
            return self._c.step(t, gyro, acc)  # type: ignore[no-any-return]
        self._state = _step(self._state, t, gyro, acc, self.config, SCALAR)
        return self._state.q

    def ori_update_lanes(self, q_meas: tuple, sigma_rad: float) -> None:
        """Absolute orientation update from a float 4-tuple (sensor->world) with noise ``sigma_rad``."""
        if self._c is not None:
            self._c.ori_update(q_meas, sigma_rad)
        else:
            self._state = _ori_update(self._state, q_meas, sigma_rad, self.config, SCALAR)

    def update_orientation(self, q_meas: ArrayLike, sigma_rad: float) -> NDArray[np.float64]:
        """Absolute orientation update (sensor->world quaternion, noise sigma in rad)."""
        qm = tuple(float(v) for v in np.asarray(q_meas, dtype=np.float64).reshape(4))
        self.ori_update_lanes(qm, float(sigma_rad))
        return np.array(self.q_lanes)

    @property
    def q_lanes(self) -> tuple:
        """The nominal quaternion as a float 4-tuple."""
        return self._state.q if self._c is None else self._c.q

    @property
    def q(self) -> NDArray[np.float64]:
        return np.array(self.q_lanes)

    @property
    def bias(self) -> NDArray[np.float64]:
        return np.array(self.state.b)

    @property
    def initialized(self) -> bool:
        return bool(self._state.init if self._c is None else self._c.initialized)

    @property
    def covariance(self) -> NDArray[np.float64]:
        return np.array(self.state.p).reshape(6, 6)

    @property
    def stats(self) -> dict[str, int]:
        return {k: int(v) for k, v in self.state.stats.items()}


@dataclass
class EKFBatchResult:
    quat: NDArray[np.float64]  # (B, N, 4) sensor->world after each sample
    bias: NDArray[np.float64]  # (B, N, 3) rad/s
    stats: list[dict[str, int]]  # per stream


def _batch_state(bsz: int) -> EKFState:
    s = EKFState()
    z = np.zeros(bsz)
    for k in EKFState.__slots__:
        v = getattr(s, k)
        if k == "stats":
            s.stats = {n: np.zeros(bsz, np.int64) for n in STAT_NAMES}
        elif k == "init":
            s.init = np.zeros(bsz, bool)
        elif isinstance(v, tuple):
            setattr(s, k, tuple(z + e for e in v))
        else:
            setattr(s, k, z + v)
    return s


def run_batch(
    t: ArrayLike,
    gyro: ArrayLike,
    acc: ArrayLike,
    config: EKFConfig | None = None,
    q_meas: ArrayLike | None = None,
    q_meas_sigma: ArrayLike | float = 0.02,
    vector: bool | None = None,
) -> EKFBatchResult:
    """Run the filter over B independent streams of N samples: ``t`` (B, N) or (N,), ``gyro``/``acc``
    (B, N, 3) or (N, 3). Optional absolute orientation measurements ``q_meas`` (B, N, 4) with NaN where
    absent are applied *before* sample n (the measurement refers to the state after sample n-1).

    ``vector`` picks the evaluation: numpy lanes over B (default for B > 1) or a Python-float loop per
    stream (default for B = 1); both give identical results.
    """
    cfg = config or EKFConfig()
    t = np.asarray(t, dtype=np.float64)
    gyro = np.asarray(gyro, dtype=np.float64)
    acc = np.asarray(acc, dtype=np.float64)
    if t.ndim == 1:
        t, gyro, acc = t[None], gyro[None], acc[None]
        if q_meas is not None:
            q_meas = np.asarray(q_meas, dtype=np.float64)[None]
    if gyro.shape != (*t.shape, 3) or acc.shape != (*t.shape, 3):
        raise ValueError(f"run_batch: shapes t {t.shape}, gyro {gyro.shape}, acc {acc.shape} do not match")
    bsz, n = t.shape
    qm = None
    if q_meas is not None:
        qm = np.asarray(q_meas, dtype=np.float64)
        if qm.shape != (bsz, n, 4):
            raise ValueError(f"run_batch: q_meas shape {qm.shape}, expected {(bsz, n, 4)}")
    sig = np.broadcast_to(np.asarray(q_meas_sigma, dtype=np.float64), (bsz, n))
    quat = np.empty((bsz, n, 4))
    bias = np.empty((bsz, n, 3))
    if vector is None:
        vector = bsz > 1
    if not vector:
        stats = []
        for k in range(bsz):
            s = EKFState()
            tl, gl, al = t[k].tolist(), gyro[k].tolist(), acc[k].tolist()
            has = None if qm is None else np.isfinite(qm[k, :, 0])
            qo, bo = [], []
            for i in range(n):
                if has is not None and has[i]:
                    s = _ori_update(s, tuple(qm[k, i].tolist()), float(sig[k, i]), cfg, SCALAR)
                s = _step(s, tl[i], tuple(gl[i]), tuple(al[i]), cfg, SCALAR)
                qo.append(s.q)
                bo.append(s.b)
            quat[k] = qo
            bias[k] = bo
            stats.append({kk: int(v) for kk, v in s.stats.items()})
        return EKFBatchResult(quat, bias, stats)
    s = _batch_state(bsz)
    for i in range(n):
        if qm is not None:
            has = np.isfinite(qm[:, i, 0])
            if has.any():
                upd = _ori_update(s, tuple(qm[:, i, j] for j in range(4)), sig[:, i], cfg, VECTOR)
                # lanes without a measurement keep their state and counters
                s = _select_state(has, upd, s)
        s = _step(
            s,
            t[:, i],
            tuple(gyro[:, i, j] for j in range(3)),
            tuple(acc[:, i, j] for j in range(3)),
            cfg,
            VECTOR,
        )
        quat[:, i] = np.stack(s.q, axis=-1)
        bias[:, i] = np.stack(s.b, axis=-1)
    stats = [{k: int(v[j]) for k, v in s.stats.items()} for j in range(bsz)]
    return EKFBatchResult(quat, bias, stats)


def quat_seq(t: ArrayLike, gyro: ArrayLike, acc: ArrayLike, config: EKFConfig | None = None) -> NDArray:
    """Convenience: one stream (N,) -> quaternions (N, 4)."""
    return run_batch(t, gyro, acc, config).quat[0]
