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
  (yaw is not touched). **Every** sample enters the low-pass, however large ``| |a| - g |``: leaving
  the strong ones out (an impact gate) biases the average of the rest, and on sustained fast
  translation that bias grows into a divergence. Clipped samples (an axis at 98 % of the full scale:
  their true value is unknown) enter at their measured value (``acc_clip_in``; leaving the clipped peaks
  out biases the average far more than their shortfall does) and are remembered (``clp``, low-passed
  over ``acc_tau``). The measurement noise grows with the low-passed ``| |a| - g |`` (``acc_dyn_gain``), rate
  (``acc_rate_gain``) and clipped share (``acc_clip_gain``). An innovation beyond the chi^2 gate
  (``innov_gate``, 2 dof) scales the innovation covariance until it sits on the gate: a partial
  correction, never a refusal, so no gate can lock the correction out. While the sensor is still
  (the fast rest detector: the rest test below on low-passes of ``rest_fast_tau``, for ``rest_fast_t``)
  the low-pass runs with ``acc_tau_rest`` and the noise is ``acc_noise_rest``. The low-pass state is
  rotated with every attitude correction.
* Bias learning only where the motion allows it: at rest (below) and from gravity updates while the
  low-passed ``| |a| - g |`` and ``|w|`` stay below ``bias_dyn_max`` / ``bias_rate_max``; otherwise the
  gain's bias rows are zero (the covariance update is then the Joseph form's).
* Rest detection (VQF-style: gyro and accel close to their low-passed values, over ``rest_tau``, for
  ``rest_min_t``): the low-passed gyro is a direct measurement of the bias (all three axes).
* ``update_orientation(q_meas, sigma)``: absolute orientation (the headset's hand orientation times the
  strap mount), makes yaw and every bias axis observable; residuals above ``reset_angle`` reset the
  attitude to the measurement.

``_step`` / ``_measure`` / ``_ori_update`` here are the one Python reference; ``_ckernels.c`` is the one
compiled fast path (same IEEE operations in the same order; ``tests/test_fusion_native.py`` compares the
two bit for bit). ``OrientationEKF(native=...)`` chooses between them. Bad samples (non-finite values,
``dt <= 0``) are skipped and counted; the filter never emits NaN.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, fields
from types import ModuleType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge import geometry as g
from hoov_edge._types import Lane
from hoov_edge.fusion import native as _native
from hoov_edge.fusion.lanes import SCALAR, Ops

GRAVITY = 9.80665  # m/s^2
DEG = math.pi / 180.0


@dataclass(frozen=True)
class EKFConfig:
    """Filter parameters (SI units). Defaults: one set for every recording (see docs/fusion.md)."""

    gyro_noise: float = 0.003  # rad/s/sqrt(Hz): gyro white noise plus unmodelled errors
    gyro_scale_noise: float = 0.005  # process noise proportional to |w| dt (scale/misalignment errors)
    acc_noise: float = 0.05  # gravity-direction noise (rad) of the low-passed measurement
    acc_dyn_gain: float = 0.0  # extra sigma (rad) per unit of low-passed | |a| - g | / g
    acc_rate_gain: float = 0.0  # extra sigma (rad) per rad/s of low-passed |w|
    acc_clip_gain: float = 3.0  # extra sigma (rad) per unit of the low-passed clipped-sample share
    clip_hold: float = 0.0  # s after a clipped sample in which unclipped ones stay out of the low-pass too
    acc_clip_in: float = 1.0  # 1: clipped samples enter the gravity low-pass as measured; 0: left out
    dyn_tau: float = 0.5  # s, low-pass of | |a| - g | and |w| (noise adaptation, bias gating)
    innov_gate: float = 25.0  # chi^2 (2 dof): beyond it the correction is scaled down (never refused)
    acc_tau: float = 3.0  # s, low-pass of the world-frame specific force (linear acceleration averages out)
    acc_tau_rest: float = 0.3  # s, the same while the sensor is still (rest detector for rest_fast_t)
    rest_fast_t: float = 0.3  # s of stillness before acc_tau_rest and acc_noise_rest apply
    acc_noise_rest: float = 0.01  # gravity-direction noise (rad) while still
    bias_dyn_max: float = 1e9  # m/s^2: gravity updates learn the bias only below this low-passed | |a| - g |
    bias_rate_max: float = 1e9  # rad/s: ... and below this low-passed |w|
    update_interval: float = 0.01  # s between measurement (covariance) updates
    rest_rate: float = 100.0  # Hz: rest_bias_sigma is per 1/rest_rate of rest
    bias_walk: float = 1e-5  # rad/s/sqrt(s) gyro-bias random walk
    bias_init_sigma: float = 0.5 * DEG  # rad/s
    bias_clip: float = 5.0 * DEG  # rad/s, |b_i| is clipped to this
    rest_gyro_th: float = 2.0 * DEG  # rad/s, |w - lp(w)| below -> rest candidate
    rest_acc_th: float = 0.5  # m/s^2, |a - lp(a)| below -> rest candidate
    rest_tau: float = 0.5  # s, low-pass time constant of the rest detector
    # s, the same of the fast rest detector: the one rest_fast_t counts on (the bias measurement keeps
    # rest_tau's); with rest_tau's value both detectors are one
    rest_fast_tau: float = 0.25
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
    def from_dict(cls, d: dict[str, float]) -> EKFConfig:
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
    "acc_saturated",  # an accel axis at full scale: enters the gravity low-pass as measured, raises its noise
    "acc_innov_scaled",  # gravity updates beyond the innovation gate (correction scaled down)
    "bias_frozen",  # gravity updates that did not learn the bias (motion too strong)
    "acc_held",  # unclipped samples kept out of the gravity low-pass within clip_hold of a clipped one
    "rest",  # samples with rest detected (bias measured)
    "ori_updates",  # absolute orientation updates applied
    "ori_resets",  # ... of which reset the attitude (residual > reset_angle)
    "ori_rejected",  # non-finite orientation measurements ignored
)


class EKFState:
    """Filter state (Python floats and tuples; ``to_native`` / ``from_native``: the compiled layout)."""

    __slots__ = (
        "afl", "alp", "awl", "b", "clp", "dlp", "gfl", "glp", "init", "p", "q", "qa", "r", "rest_ft",
        "rest_t", "sa", "sdt", "stats", "t", "t_clip", "t_upd", "wlp",
    )  # fmt: skip

    def __init__(self) -> None:
        self.q: tuple = (1.0, 0.0, 0.0, 0.0)
        self.b: tuple = (0.0, 0.0, 0.0)
        self.p: tuple = tuple([0.0] * 36)  # row-major 6x6, at time t_upd
        self.sa: tuple = tuple([0.0] * 9)  # accumulated -R dt since t_upd (Phi = [[I, sa], [0, I]])
        self.qa: float = 0.0  # accumulated attitude process noise since t_upd (rad^2)
        self.sdt: float = 0.0  # time since t_upd
        self.glp: tuple = (0.0, 0.0, 0.0)  # rest detector: low-passed gyro (sensor frame)
        self.alp: tuple = (0.0, GRAVITY, 0.0)  # rest detector: low-passed accel (sensor frame)
        self.awl: tuple = (0.0, GRAVITY, 0.0)  # low-passed specific force in the world frame
        self.r: tuple = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)  # R(q), row-major
        self.dlp: float = 0.0  # low-passed | |a| - g | (m/s^2, clipped samples count as the full scale)
        self.wlp: float = 0.0  # low-passed |w - b| (rad/s)
        self.clp: float = 0.0  # low-passed share of clipped accelerometer samples
        self.t_clip: float = -1e9  # time of the last clipped accelerometer sample
        self.t: float = 0.0
        self.t_upd: float = 0.0
        self.init: bool = False
        self.rest_t: float = 0.0  # s of stillness (rest detector: the bias measurement)
        self.gfl: tuple = (0.0, 0.0, 0.0)  # fast rest detector: low-passed gyro (sensor frame)
        self.afl: tuple = (0.0, GRAVITY, 0.0)  # fast rest detector: low-passed accel (sensor frame)
        self.rest_ft: float = 0.0  # s of stillness by the fast rest detector (rest_fast_t)
        self.stats: dict[str, int] = dict.fromkeys(STAT_NAMES, 0)

    def copy(self) -> EKFState:
        s = EKFState.__new__(EKFState)
        for k in _COPY_SLOTS:
            setattr(s, k, getattr(self, k))
        s.stats = dict(self.stats)
        return s

    # the compiled kernel's layout (``_ckernels.Ekf.export`` / ``load``); scalar states only
    def to_native(self) -> tuple:
        floats = (*self.q, *self.b, *self.p, *self.sa, self.qa, self.sdt, *self.glp, *self.alp, *self.awl)
        floats = (*floats, *self.r, self.dlp, self.t, self.t_upd, self.wlp, self.clp, self.rest_t)
        floats = (*floats, self.t_clip, *self.gfl, *self.afl, self.rest_ft)
        return floats, bool(self.init), tuple(int(self.stats[n]) for n in STAT_NAMES)

    @classmethod
    def from_native(cls, packed: tuple) -> EKFState:
        f, init, stats = packed
        s = cls()
        s.q, s.b, s.p, s.sa = f[0:4], f[4:7], f[7:43], f[43:52]
        s.qa, s.sdt = f[52], f[53]
        s.glp, s.alp, s.awl, s.r = f[54:57], f[57:60], f[60:63], f[63:72]
        s.dlp, s.t, s.t_upd, s.wlp, s.clp, s.rest_t = f[72], f[73], f[74], f[75], f[76], f[77]
        s.t_clip = f[78]
        s.gfl, s.afl, s.rest_ft = f[79:82], f[82:85], f[85]
        s.init = init
        s.stats = dict(zip(STAT_NAMES, stats, strict=True))
        return s


_COPY_SLOTS = tuple(k for k in EKFState.__slots__ if k != "stats")


def native_config(cfg: EKFConfig) -> tuple[float, ...]:
    """``EKFConfig`` as the flat tuple ``_ckernels.Ekf`` takes: its fields in order, then
    ``cos(reset_angle / 2)`` (``math.cos``, as ``_ori_update`` computes it)."""
    vals = [float(getattr(cfg, f.name)) for f in fields(cfg)]
    return (*vals, math.cos(0.5 * cfg.reset_angle))


def _init_p(cfg: EKFConfig, z: Lane) -> tuple:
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


def _tilt_quat(ops: Ops, ax: Lane, ay: Lane, az: Lane) -> tuple:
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


def _init_state(s: EKFState, t: float, gyr: tuple, acc: tuple, cfg: EKFConfig) -> None:
    """First sample: tilt from gravity (yaw 0), initial covariance, filter states."""
    q0 = _tilt_quat(SCALAR, acc[0], acc[1], acc[2])
    s.q = q0
    s.r = g.lq_matrix(q0)
    s.p = _init_p(cfg, 0.0)
    s.glp = gyr
    s.alp = acc
    s.gfl = gyr
    s.afl = acc
    s.awl = g.lm_apply(s.r, acc)
    s.t_upd = t
    s.t = t


def _rest_test(
    glp: tuple, alp: tuple, gyr: tuple, acc: tuple, alpha: float, ok: bool, cfg: EKFConfig
) -> tuple[tuple, tuple, bool]:
    """One rest detector's step: its gyro / accel low-passes moved by ``alpha`` towards the sample, and
    whether the sample is still (gyro and accel within ``rest_gyro_th`` / ``rest_acc_th`` of them, the
    low-passed rate within ``bias_clip``, and ``ok``: initialised, nothing clipped, no gap)."""
    gx, gy, gz = gyr
    ax, ay, az = acc
    glp = (glp[0] + alpha * (gx - glp[0]), glp[1] + alpha * (gy - glp[1]), glp[2] + alpha * (gz - glp[2]))
    alp = (alp[0] + alpha * (ax - alp[0]), alp[1] + alpha * (ay - alp[1]), alp[2] + alpha * (az - alp[2]))
    dgx, dgy, dgz = gx - glp[0], gy - glp[1], gz - glp[2]
    dax, day, daz = ax - alp[0], ay - alp[1], az - alp[2]
    bc = cfg.bias_clip
    still = (
        ok
        and dgx * dgx + dgy * dgy + dgz * dgz < cfg.rest_gyro_th * cfg.rest_gyro_th
        and dax * dax + day * day + daz * daz < cfg.rest_acc_th * cfg.rest_acc_th
        and abs(glp[0]) < bc and abs(glp[1]) < bc and abs(glp[2]) < bc
    )  # fmt: skip
    return glp, alp, still


def _step(s: EKFState, t: float, gyr: tuple, acc: tuple, cfg: EKFConfig) -> EKFState:
    """One sample (the Python reference of ``_ckernels.c``'s ``ekf_step``; ``s`` is updated in place)."""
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
        _init_state(s, t, gyr, acc, cfg)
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
    # ---- rest detectors (sensor-frame low-passes): the bias measurement's over rest_tau, and the fast
    # one over rest_fast_tau (the faster gravity correction after motion stops)
    ok = was_init and not (gsat or asat or gap)
    glp, alp, still = _rest_test(s.glp, s.alp, gyr, acc, dt / (cfg.rest_tau + dt), ok, cfg)
    s.rest_t = s.rest_t + dt if still else 0.0
    gfl, afl, still = _rest_test(s.gfl, s.afl, gyr, acc, dt / (cfg.rest_fast_tau + dt), ok, cfg)
    s.rest_ft = s.rest_ft + dt if still else 0.0
    # ---- motion measures for the noise adaptation and the bias gating (low-passed over dyn_tau)
    an = math.sqrt(ax * ax + ay * ay + az * az)
    dyn = cfg.acc_range if asat else abs(an - GRAVITY)  # a clipped sample: its true | |a| - g | is unknown
    gamma = dt / (cfg.dyn_tau + dt)
    s.dlp = s.dlp + gamma * (dyn - s.dlp)
    s.wlp = s.wlp + gamma * (math.sqrt(wn2) - s.wlp)
    # ---- world-frame low-passed specific force (gravity direction measurement); every sample enters
    # (linear acceleration averages out only if none is left out), a clipped one at its measured value
    # (acc_clip_in): leaving the clipped peaks out biases the average far more than their shortfall
    # does. With clip_hold the unclipped samples near a clipped one stay out.
    tau = cfg.acc_tau_rest if s.rest_ft >= cfg.rest_fast_t else cfg.acc_tau
    beta = dt / (tau + dt)
    s.clp = s.clp + beta * ((1.0 if asat else 0.0) - s.clp)
    if asat:
        s.t_clip = t
    held = not asat and t - s.t_clip < cfg.clip_hold
    if held:
        st["acc_held"] += 1
    r = g.lq_matrix(q)
    if not held and (not asat or cfg.acc_clip_in != 0.0):
        aw = g.lm_apply(r, acc)
        awl = s.awl
        s.awl = (
            awl[0] + beta * (aw[0] - awl[0]),
            awl[1] + beta * (aw[1] - awl[1]),
            awl[2] + beta * (aw[2] - awl[2]),
        )
    s.q, s.r, s.glp, s.alp, s.gfl, s.afl = q, r, glp, alp, gfl, afl
    s.t = t
    s.init = True
    if was_init and t - s.t_upd >= cfg.update_interval:
        _measure(s, cfg)
    return s


def _measure(s: EKFState, cfg: EKFConfig) -> None:
    """Covariance propagation to now, then the rest-bias and the gravity updates."""
    st = s.stats
    mx = SCALAR.maximum  # a >= b ? a : b, as in C (the builtin max differs for NaN)
    dt = s.sdt
    p = _flush(s, cfg)
    q = s.q
    b = s.b
    # rest: low-passed gyro measures the bias directly
    if s.rest_t >= cfg.rest_min_t:
        st["rest"] += 1
        glp = s.glp
        var = cfg.rest_bias_sigma * cfg.rest_bias_sigma / mx(dt * cfg.rest_rate, 1.0)
        p, dx = _update3(p, 3, (glp[0] - b[0], glp[1] - b[1], glp[2] - b[2]), var, SCALAR)
        q, b = _inject(q, b, dx, cfg, SCALAR)
        s.awl = _rot_small(s.awl, dx)
    # gravity direction from the world-frame low-pass; noise adapted to the motion and to clipping
    awl = s.awl
    an = mx(math.sqrt(awl[0] * awl[0] + awl[1] * awl[1] + awl[2] * awl[2]), 1e-6)
    r1 = awl[0] / an  # = dtheta_z
    r2 = awl[2] / an  # = -dtheta_x
    sig = cfg.acc_noise_rest if s.rest_ft >= cfg.rest_fast_t else cfg.acc_noise
    sig = sig + cfg.acc_dyn_gain * (s.dlp / GRAVITY) + cfg.acc_rate_gain * s.wlp + cfg.acc_clip_gain * s.clp
    var = sig * sig
    s11 = p[14] + var
    s22 = p[0] + var
    s12 = -p[12]
    det = s11 * s22 - s12 * s12
    i11 = s22 / det
    i12 = -s12 / det
    i22 = s11 / det
    d2 = r1 * (i11 * r1 + i12 * r2) + r2 * (i12 * r1 + i22 * r2)
    if d2 > cfg.innov_gate and s.rest_ft < cfg.rest_fast_t:
        # an outlier for the model: the innovation covariance is scaled up until it sits on the gate, so
        # the correction is partial but never refused (no lock-out, bounded recovery); while still the
        # accelerometer is trusted as it is (a large innovation at rest is an attitude error)
        st["acc_innov_scaled"] += 1
        f = cfg.innov_gate / d2
        i11 = i11 * f
        i12 = i12 * f
        i22 = i22 * f
    learn = s.dlp <= cfg.bias_dyn_max and s.wlp <= cfg.bias_rate_max
    if not learn:
        st["bias_frozen"] += 1
    n = 6 if learn else 3  # bias rows of the gain zero: the bias is not learnt from this update
    k1 = [0.0] * 6
    k2 = [0.0] * 6
    dg = [0.0] * 6
    for i in range(n):
        c1 = p[i * 6 + 2]
        c2 = -p[i * 6]
        k1[i] = c1 * i11 + c2 * i12
        k2[i] = c1 * i12 + c2 * i22
        dg[i] = k1[i] * r1 + k2[i] * r2
    # upper triangle of P - K H P (with the bias rows of K zero this is the Joseph form's result)
    p = _sym_from_upper([p[ij] - k1[i] * p[12 + j] + k2[i] * p[j] for ij, i, j in _UPPER6])
    q, b = _inject(q, b, tuple(dg), cfg, SCALAR)
    s.awl = _rot_small(awl, dg)
    s.p = tuple(p)
    s.q = q
    s.r = g.lq_matrix(q)
    s.b = b
    s.sa = (0.0,) * 9
    s.qa = 0.0
    s.sdt = 0.0
    s.t_upd = s.t


def _rot_small(v: tuple, dx: Sequence[float]) -> tuple:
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


def _update3(p: Sequence[float], o: int, res: tuple, var: Lane, ops: Ops) -> tuple[tuple, tuple]:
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


def _ori_update(s: EKFState, qm: tuple, sigma: float, cfg: EKFConfig) -> EKFState:
    """Absolute orientation measurement ``qm`` (sensor->world) with isotropic noise ``sigma`` rad.

    Returns a new state (``s`` is not modified)."""
    out = s.copy()
    st = out.stats
    isf = math.isfinite
    ok = isf(qm[0]) and isf(qm[1]) and isf(qm[2]) and isf(qm[3]) and isf(sigma) and sigma > 0.0
    nq = qm[0] * qm[0] + qm[1] * qm[1] + qm[2] * qm[2] + qm[3] * qm[3] if ok else 0.0
    if not (ok and nq > 1e-12 and s.init):
        st["ori_rejected"] += 1
        return out
    qm = g.lq_normalize(qm)
    p = _flush(s, cfg)
    e = g.lq_mul(qm, g.lq_conj(s.q))  # world-frame error rotation
    sgn = -1.0 if e[0] < 0.0 else 1.0
    ew = e[0] * sgn
    res = (2.0 * e[1] * sgn, 2.0 * e[2] * sgn, 2.0 * e[3] * sgn)
    reset = ew < math.cos(0.5 * cfg.reset_angle)
    var = sigma * sigma
    if reset:
        # attitude := measurement, attitude covariance := var I, cross terms cleared
        pr = list(p)
        for i in range(3):
            for j in range(6):
                pr[i * 6 + j] = 0.0
                pr[j * 6 + i] = 0.0
            pr[i * 6 + i] = var
        out.awl = g.lm_apply(g.lq_matrix(qm), g.lm_apply_t(g.lq_matrix(s.q), s.awl))
        out.q, out.b, out.p = qm, s.b, tuple(pr)
        st["ori_resets"] += 1
    else:
        out.p, dx = _update3(p, 0, res, var, SCALAR)
        out.q, out.b = _inject(s.q, s.b, dx, cfg, SCALAR)
        out.awl = _rot_small(s.awl, dx)
    out.r = g.lq_matrix(out.q)
    out.sa = (0.0,) * 9
    out.qa = 0.0
    out.sdt = 0.0
    out.t_upd = s.t
    st["ori_updates"] += 1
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

    def reconfigure(self, config: EKFConfig) -> None:
        """Continue with ``config`` (e.g. the rails of a band that changed its full scale); the state,
        statistics included, carries over."""
        s = self.state
        native = self._c is not None
        self.config = config
        self._state = s
        self._attach_default(native)

    def attach(self, mod: ModuleType) -> None:
        """Continue on the compiled kernels of ``mod`` (the current state carries over)."""
        c = mod.Ekf(native_config(self.config))
        c.load(*self._state.to_native())
        self._c = c

    def _python_state(self) -> dict[str, object]:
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

    def step(self, t: float, gyro: Iterable[float], acc: Iterable[float]) -> NDArray[np.float64]:
        """One sample: host time ``t`` (s), ``gyro`` (rad/s), ``acc`` (m/s^2), sensor frame -> q (4,)."""
        gx, gy, gz = (float(v) for v in gyro)
        ax, ay, az = (float(v) for v in acc)
        return np.array(self.step_lanes(float(t), (gx, gy, gz), (ax, ay, az)))

    def step_lanes(self, t: float, gyro: tuple, acc: tuple) -> tuple:
        """As :meth:`step` with float tuples in and the quaternion tuple out (no numpy overhead)."""
        if self._c is not None:
            return self._c.step(t, gyro, acc)
        self._state = _step(self._state, t, gyro, acc, self.config)
        return self._state.q

    def ori_update_lanes(self, q_meas: tuple, sigma_rad: float) -> None:
        """Absolute orientation update from a float 4-tuple (sensor->world) with noise ``sigma_rad``."""
        if self._c is not None:
            self._c.ori_update(q_meas, sigma_rad)
        else:
            self._state = _ori_update(self._state, q_meas, sigma_rad, self.config)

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
    def bias_lanes(self) -> tuple:
        """The gyro bias estimate (rad/s, sensor frame) as a float 3-tuple."""
        return self._state.b if self._c is None else self._c.b

    @property
    def bias(self) -> NDArray[np.float64]:
        return np.array(self.bias_lanes)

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


def run_batch(
    t: ArrayLike,
    gyro: ArrayLike,
    acc: ArrayLike,
    config: EKFConfig | None = None,
    q_meas: ArrayLike | None = None,
    q_meas_sigma: ArrayLike | float = 0.02,
    native: bool = True,
) -> EKFBatchResult:
    """Run the filter over B independent streams of N samples: ``t`` (B, N) or (N,), ``gyro``/``acc``
    (B, N, 3) or (N, 3). Optional absolute orientation measurements ``q_meas`` (B, N, 4) with NaN where
    absent are applied *before* sample n (the measurement refers to the state after sample n-1).

    Each stream runs through :class:`OrientationEKF` (``native`` as there: the compiled kernel where
    built, else the Python reference; both give the same floats)."""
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
    stats = []
    for k in range(bsz):
        ekf = OrientationEKF(cfg, native=native)
        step, upd = ekf.step_lanes, ekf.ori_update_lanes
        tl, gl, al = t[k].tolist(), gyro[k].tolist(), acc[k].tolist()
        has = [False] * n if qm is None else np.isfinite(qm[k, :, 0]).tolist()
        ql = [] if qm is None else qm[k].tolist()
        sl = sig[k].tolist()
        qo, bo = [], []
        for i in range(n):
            if has[i]:
                upd(tuple(ql[i]), sl[i])
            qo.append(step(tl[i], tuple(gl[i]), tuple(al[i])))
            bo.append(ekf.bias_lanes)
        quat[k] = qo
        bias[k] = bo
        stats.append(ekf.stats)
    return EKFBatchResult(quat, bias, stats)


def quat_seq(t: ArrayLike, gyro: ArrayLike, acc: ArrayLike, config: EKFConfig | None = None) -> NDArray:
    """Convenience: one stream (N,) -> quaternions (N, 4)."""
    return run_batch(t, gyro, acc, config).quat[0]
