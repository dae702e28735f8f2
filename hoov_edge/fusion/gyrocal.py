"""Gyro calibration against a reference orientation: the scale and non-orthogonality of the three axes.

A MEMS gyro measures ``w_m = M w + b`` with ``M = I + E``, ``E`` a few per mille to 1 % of scale error
per axis and cross-axis coupling (the LSM6DSOX class; ``hoov_edge.sim.imu``). Under fast rotation that
error integrates straight into the orientation: at 770 dps, 1 % is 7.7 deg/s, faster than any
gravity-based tilt correction can take out under linear acceleration. Gravity observes ``M`` poorly
(docs/fusion.md); a reference orientation (optical motion capture of a rigid body carrying the sensor)
observes it well.

The fit (:func:`fit`). Over intervals ``[a, b]`` of about ``span`` s between reference samples, the
rotation the gyro integrates, read through ``P`` and less a constant bias, is compared with the
reference's relative rotation seen through the sensor-to-reference rotation. Gauss-Newton over the six
entries of a symmetric ``P``, the bias and that rotation, started from ``P = I`` and the rotation that
best maps the gyro's relative rotation vectors onto the reference's (Kabsch). Its linearisation is exact
in the motion: a rate error ``d(tau)`` moves the rotation at ``b`` by ``D(b)^T int_a^b D(tau) d(tau)
dtau`` (``D`` the integrated rotation), from cumulative sums over the whole stream. Intervals whose
residual exceeds 5x the median are dropped once the rotation has converged (occlusion glitches).

Why symmetric: ``M^-1 = U P`` (polar decomposition, ``U`` a rotation). Against a reference whose frame on
the sensor is unknown, ``U`` (with the antisymmetric part of ``E``) cannot be told from that frame; ``P``
(the scales and the symmetric cross-axis part) can. The correction is ``w_c = P w_m``. What is left is a
rotation of the gyro's axes against the accelerometer's by at most ~0.5 deg, which the simulated stress
shows to be harmless.

The reference must move rigidly with the sensor. The clock offset is estimated by cross-correlating the
rates (``hoov_edge.data.importers.core.estimate_clock_offset``); intervals holding an IMU gap, a clipped
or a non-finite gyro sample are left out. numpy only.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as g

F64 = NDArray[np.float64]

FORMAT = "hoov-edge.gyro-calibration/1"

Row3 = tuple[float, float, float]
Matrix3 = tuple[Row3, Row3, Row3]  # a correction P as three rows of Python floats


class CalibrationFailed(ValueError):
    """The data do not determine the calibration (too little rotation, no reference, a bad file)."""


@dataclass(frozen=True)
class GyroCalibration:
    """``matrix``: the 3x3 correction ``P`` (row-major; ``w_c = P w_m``), symmetric, near identity."""

    matrix: Matrix3
    # fit statistics (informative; the correction is ``matrix`` alone)
    std_max: float = math.nan  # largest standard error of an entry of P (1 sigma, intervals overlap)
    residual_deg: float = math.nan  # RMS residual per interval and axis, deg
    intervals: int = 0
    span_s: float = math.nan
    clock_offset_s: float = math.nan  # reference clock - IMU clock used by the fit
    bias_dps: tuple[float, float, float] = (math.nan, math.nan, math.nan)
    sources: tuple[str, ...] = ()

    @property
    def array(self) -> F64:
        return np.array(self.matrix, np.float64)

    def scale_percent(self) -> tuple[float, float, float]:
        """How much each axis reads too high (the correction's diagonal as 1 / (1 + s)), %."""
        d = np.diag(self.array)
        return (float(100 * (1 / d[0] - 1)), float(100 * (1 / d[1] - 1)), float(100 * (1 / d[2] - 1)))

    def to_dict(self) -> dict[str, object]:
        return {
            "format": FORMAT,
            "matrix": [list(r) for r in self.matrix],
            "std_max": self.std_max,
            "residual_deg": self.residual_deg,
            "intervals": self.intervals,
            "span_s": self.span_s,
            "clock_offset_s": self.clock_offset_s,
            "bias_dps": list(self.bias_dps),
            "sources": list(self.sources),
        }


def check_matrix(m: object, what: str = "gyro correction", max_dev: float = 0.05) -> F64:
    """``m`` as a 3x3 float array: finite, symmetric (to 1e-9) and within ``max_dev`` of the identity in
    every entry (a MEMS gyro's scale and cross-axis errors are a few per cent at most). ValueError
    naming ``what`` otherwise."""
    try:
        a = np.array(m, np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what}: not a 3x3 matrix of numbers ({exc})") from None
    if a.shape != (3, 3) or not np.all(np.isfinite(a)):
        raise ValueError(f"{what}: must be a 3x3 matrix of finite numbers, got shape {a.shape}")
    if np.max(np.abs(a - a.T)) > 1e-9:
        raise ValueError(f"{what}: must be symmetric (the fit's polar factor)")
    dev = float(np.max(np.abs(a - np.eye(3))))
    if dev > max_dev:
        raise ValueError(f"{what}: an entry is {dev:.3f} from the identity (> {max_dev:g}): implausible")
    return a


def load(path: str | Path) -> GyroCalibration:
    """A calibration file written by :func:`save` (``hoov-edge gyro-calibrate``); ValueError if damaged."""
    p = Path(path)
    d = read_file(p, FORMAT, "a gyro calibration file")
    a = check_matrix(d.get("matrix"), f"{p}: matrix")
    return GyroCalibration(matrix=rows(a), sources=tuple(str(s) for s in d.get("sources", [])))


def read_file(path: Path, fmt: str, what: str) -> dict:
    """The JSON object of a calibration file whose ``format`` is ``fmt`` (this module's and
    :mod:`hoov_edge.fusion.acccal`'s); ValueError "PATH: not WHAT (why)" otherwise."""
    try:
        d = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: not {what} ({exc})") from None
    if not isinstance(d, dict) or d.get("format") != fmt:
        raise ValueError(f"{path}: not {what} (format must be {fmt!r})")
    return d


def save(cal: GyroCalibration, path: str | Path) -> None:
    Path(path).write_text(json.dumps(cal.to_dict(), indent=2) + "\n")


def rows(a: F64) -> Matrix3:
    """A 3x3 array as three row tuples of Python floats (the form configs and metadata carry)."""
    r0, r1, r2 = ((float(a[i, 0]), float(a[i, 1]), float(a[i, 2])) for i in range(3))
    return (r0, r1, r2)


def apply(matrix: object, gyro: F64) -> F64:
    """``P w`` for each row of ``gyro`` (N, 3), written out per entry in one fixed order so that one
    sample gives the same bits alone or in any block (the streaming and batch fusion agree)."""
    p = np.asarray(matrix, np.float64)
    m = np.asarray(gyro, np.float64)[..., None, :] * p  # m[..., i, j] = p_ij w_j
    out: F64 = m[..., 0]
    out += m[..., 1]
    out += m[..., 2]
    return out


def apply_one(matrix: Matrix3, x: float, y: float, z: float) -> tuple[float, float, float]:
    """:func:`apply` for one sample in Python floats (the same operations in the same order)."""
    r0, r1, r2 = matrix
    return (
        (r0[0] * x + r0[1] * y) + r0[2] * z,
        (r1[0] * x + r1[1] * y) + r1[2] * z,
        (r2[0] * x + r2[1] * y) + r2[2] * z,
    )


# ------------------------------------------------------------------------------------------------ fit
def _integrate(t: F64, w: F64) -> F64:
    """Cumulative rotation (N, 4), sensor at ``t[i]`` -> sensor at ``t[0]``, the rate held at the mean of
    its two ends over each step (no half-step lag against the reference; a vectorised prefix product)."""
    dt = np.diff(t)
    inc = g.quat_from_rotvec(0.5 * (w[1:] + w[:-1]) * dt[:, None])
    q = np.concatenate((g.quat_identity((1,)), inc), axis=0)
    s = 1
    while s < len(q):  # Hillis-Steele scan: q[i] = inc[0] * ... * inc[i - 1]
        q = np.concatenate((q[:s], g.quat_mul(q[:-s], q[s:])), axis=0)
        s *= 2
    return g.quat_normalize(q)


@dataclass
class _Intervals:
    """Reference intervals [a, b] on the IMU clock: sample index k of the step holding each end and the
    fraction h (s) into it, the reference's relative rotation (quaternions, reference frame)."""

    ka: NDArray[np.int64]
    ha: F64
    kb: NDArray[np.int64]
    hb: F64
    q_ref: F64  # (n, 4) R_ref(a)^T R_ref(b)
    dt: F64


def _ends(t: F64, w: F64, iv: _Intervals) -> tuple[F64, F64, F64, F64]:
    """Rates ``w`` integrated (:func:`_integrate`) and read at the intervals' ends: (cumulative rotation
    (N, 4), the rate of each step (N - 1, 3), the rotation at each a, at each b)."""
    q = _integrate(t, w)
    wstep = 0.5 * (w[1:] + w[:-1])  # the rate of each step, as _integrate holds it
    qa = g.quat_mul(q[iv.ka], g.quat_from_rotvec(wstep[iv.ka] * iv.ha[:, None]))
    qb = g.quat_mul(q[iv.kb], g.quat_from_rotvec(wstep[iv.kb] * iv.hb[:, None]))
    return q, wstep, qa, qb


def _cum_at(c: F64, k: NDArray[np.int64], h: F64, rate: F64) -> F64:
    """A cumulative integral ``c`` (N, ...) with integrand ``rate`` (N - 1, ...) per step, at step k + h."""
    return c[k] + rate[k] * h.reshape((-1,) + (1,) * (rate.ndim - 1))


def _residuals_and_design(t: F64, wm: F64, p: F64, bias: F64, mount: F64, iv: _Intervals) -> tuple[F64, F64]:
    """Residual rotation vectors (n, 3) of the gyro integrated with ``P wm - bias`` against the reference
    seen through ``mount`` (sensor -> reference, quaternion), and their derivatives (n, 3, 12) with
    respect to the six symmetric entries of a correction dP (``P <- (I + dP) P``), the bias and the mount
    (right-multiplied, sensor frame). First order in the corrections, exact in the motion: a rate error
    d(tau) changes the rotation at b by ``D(b)^T int_a^b D(tau) d(tau) dtau`` (D: sensor -> start)."""
    q, wstep, qa, qb = _ends(t, apply(p, wm) - bias, iv)
    dt = np.diff(t)
    q_g = g.quat_mul(g.quat_conj(qa), qb)  # sensor frame
    q_r = g.quat_mul(g.quat_mul(g.quat_conj(mount), iv.q_ref), mount)  # the reference's, sensor frame
    err = g.quat_to_rotvec(g.quat_mul(g.quat_conj(q_g), q_r))  # = the rotation the gyro lacks at b
    dmat = g.quat_to_matrix(q)  # (N, 3, 3)
    dstep = 0.5 * (dmat[1:] + dmat[:-1])
    # G[:, :, i, j] = int D[:, :, i] w_j, H = int D: per-step integrands, then their cumulative sums
    rgs = dstep[:, :, :, None] * (wstep + bias)[:, None, None, :]
    rhs = dstep
    cg = np.concatenate((np.zeros((1, 3, 3, 3)), np.cumsum(rgs * dt[:, None, None, None], axis=0)), axis=0)
    ch = np.concatenate((np.zeros((1, 3, 3)), np.cumsum(rhs * dt[:, None, None], axis=0)), axis=0)
    ga = _cum_at(cg, iv.ka, iv.ha, rgs)
    gb = _cum_at(cg, iv.kb, iv.hb, rgs)
    ha = _cum_at(ch, iv.ka, iv.ha, rhs)
    hb = _cum_at(ch, iv.kb, iv.hb, rhs)
    dbt = np.swapaxes(g.quat_to_matrix(qb), 1, 2)  # D(b)^T
    dg = np.einsum("nkl,nlij->nkij", dbt, gb - ga)  # (n, 3, 3, 3): d phi / d dP_ij
    dh = np.einsum("nkl,nlj->nkj", dbt, hb - ha)  # (n, 3, 3): d phi / d(-bias)
    cols = [dg[:, :, 0, 0], dg[:, :, 1, 1], dg[:, :, 2, 2]]
    cols += [dg[:, :, i, j] + dg[:, :, j, i] for i, j in ((0, 1), (0, 2), (1, 2))]
    design = np.concatenate((np.stack(cols, axis=2), -dh), axis=2)
    # a mount change exp(dm) (sensor frame) turns the reference's rotation X into X exp(dm - X^T dm)
    x = g.quat_to_matrix(q_r)
    dm = np.eye(3)[None] - np.swapaxes(x, 1, 2)
    return err, np.concatenate((design, -dm), axis=2)


def _sym(d6: NDArray) -> F64:
    return np.array([[d6[0], d6[3], d6[4]], [d6[3], d6[1], d6[5]], [d6[4], d6[5], d6[2]]])


def fit(
    imu_t: F64,
    gyro: F64,
    ref_t: F64,
    ref_quat: F64,
    span: float = 1.0,
    gyro_range: float = 2000.0 * math.pi / 180.0,
    clock_offset: float | None = None,
    min_intervals: int = 100,
    max_std: float = 0.002,
    iterations: int = 4,
    source: str = "",
) -> GyroCalibration:
    """The correction ``P`` from a raw gyro stream (host times (N,), rad/s (N, 3)) and a reference
    orientation of a rigid body carrying it (times (K,), quaternions (K, 4) body -> any fixed world,
    NaN where unseen). ``clock_offset``: the reference clock minus the IMU clock (None: estimated by
    cross-correlation). Gauss-Newton over P's six symmetric entries, a constant bias and the mount
    between the sensor and the reference body, started from identity P and the mount that best maps the
    gyro's relative rotations onto the reference's. :class:`CalibrationFailed` when the intervals do not
    determine every entry of P to ``max_std`` (one standard error)."""
    t = np.asarray(imu_t, np.float64).reshape(-1)
    w = np.asarray(gyro, np.float64).reshape(-1, 3)
    tr = np.asarray(ref_t, np.float64).reshape(-1)
    qr = np.asarray(ref_quat, np.float64).reshape(-1, 4)
    if len(t) != len(w) or len(tr) != len(qr):
        raise CalibrationFailed("gyro calibration: times and samples differ in length")
    t_ok = np.isfinite(t)
    t, w = t[t_ok], w[t_ok]
    bad_w = ~np.all(np.isfinite(w), axis=1) | np.any(np.abs(w) >= 0.98 * gyro_range, axis=1)
    w = np.where(np.isfinite(w), w, 0.0)
    if len(t) < 3 or np.any(np.diff(t) <= 0):
        raise CalibrationFailed("gyro calibration: IMU times must be increasing (at least 3 samples)")
    seen = np.isfinite(tr) & np.all(np.isfinite(qr), axis=1)
    if seen.sum() < 2:
        raise CalibrationFailed("gyro calibration: no reference orientation")
    tr, qr = tr[seen], g.quat_normalize(qr[seen])
    if clock_offset is None:
        from hoov_edge.data.importers.core import estimate_clock_offset

        try:
            clock_offset, _ = estimate_clock_offset(t, w, tr, qr, max_lag_s=0.5)
        except ValueError as exc:
            raise CalibrationFailed(f"gyro calibration: {exc}") from None
    tau = tr - clock_offset  # reference samples on the IMU clock
    inside = (tau > t[0]) & (tau < t[-1])
    qr, tau = qr[inside], tau[inside]
    if len(tau) < 2:
        raise CalibrationFailed("gyro calibration: the reference does not overlap the IMU stream")
    # intervals: every reference sample a with b the first one at least ``span`` later (stride: a
    # quarter span), no longer than 1.5 span, holding no IMU gap and no clipped / non-finite gyro sample
    ref_step = float(np.median(np.diff(tau)))
    stride = max(1, round(0.25 * span / max(ref_step, 1e-9)))
    a = np.arange(0, len(tau), stride)
    b = np.searchsorted(tau, tau[a] + span, side="left")
    keep = b < len(tau)
    a, b = a[keep], b[keep]
    keep = (tau[b] - tau[a]) < 1.5 * span
    a, b = a[keep], b[keep]
    step = float(np.median(np.diff(t)))
    badc = np.concatenate(([0], np.cumsum((np.diff(t) > 2.5 * step) | bad_w[1:] | bad_w[:-1])))
    ka = np.clip(np.searchsorted(t, tau[a], side="right") - 1, 0, len(t) - 2)
    kb = np.clip(np.searchsorted(t, tau[b], side="right") - 1, 0, len(t) - 2)
    keep = badc[kb + 1] == badc[ka]
    a, b, ka, kb = a[keep], b[keep], ka[keep], kb[keep]
    if len(a) < min_intervals:
        raise CalibrationFailed(
            f"gyro calibration: {len(a)} usable intervals of {span:g} s, need {min_intervals} "
            "(a longer recording with the reference seeing the sensor)"
        )
    iv = _Intervals(
        ka=ka, ha=tau[a] - t[ka], kb=kb, hb=tau[b] - t[kb],
        q_ref=g.quat_mul(g.quat_conj(qr[a]), qr[b]), dt=tau[b] - tau[a],
    )  # fmt: skip
    p = np.eye(3)
    bias = np.zeros(3)
    mount = _initial_mount(t, w, iv)
    keep_rows = np.ones(len(a), bool)
    x: NDArray = np.zeros(12)
    design = np.zeros((0, 12))
    res = np.zeros((0, 3))
    for it in range(iterations):
        err, jac = _residuals_and_design(t, w, p, bias, mount, iv)
        if it == 1:  # outliers (occlusion glitches, a jump of the reference) once the mount is close
            nrm = np.linalg.norm(err, axis=1)
            keep_rows = nrm <= 5.0 * max(float(np.median(nrm)), 1e-12)
        design = jac[keep_rows].reshape(-1, 12)
        y = err[keep_rows].reshape(-1)
        x, *_ = np.linalg.lstsq(design, y, rcond=None)
        res = (y - design @ x).reshape(-1, 3)
        p = (np.eye(3) + _sym(x[:6])) @ p
        p = 0.5 * (p + p.T)
        bias = bias + x[6:9]
        mount = g.quat_normalize(g.quat_mul(mount, g.quat_from_rotvec(x[9:12])))
    n = int(keep_rows.sum())
    if n < min_intervals:
        raise CalibrationFailed(f"gyro calibration: {n} intervals after outliers, need {min_intervals}")
    overlap = max(1.0, span / (stride * ref_step))  # each sample is in ~overlap intervals
    sigma2 = float(np.sum(res * res)) / max(res.size - 12, 1)
    try:
        cov = np.linalg.inv(design.T @ design) * sigma2 * overlap
    except np.linalg.LinAlgError:
        raise CalibrationFailed("gyro calibration: the rotation does not excite all three axes") from None
    std_max = float(np.sqrt(np.max(np.diag(cov)[:6])))
    if not math.isfinite(std_max) or std_max > max_std or not np.all(np.isfinite(p)):
        raise CalibrationFailed(
            f"gyro calibration: an entry is known to {std_max:.4f} only (need {max_std:g}): rotate the "
            "sensor faster or longer about all three axes while the reference sees it"
        )
    try:
        check_matrix(p, "gyro calibration")
    except ValueError as exc:
        raise CalibrationFailed(f"{exc} (is the reference rigid with the sensor?)") from None
    return GyroCalibration(
        matrix=rows(p),
        std_max=std_max,
        residual_deg=float(np.degrees(np.sqrt(np.mean(res * res)))),
        intervals=n,
        span_s=float(span),
        clock_offset_s=float(clock_offset),
        bias_dps=(float(np.degrees(bias[0])), float(np.degrees(bias[1])), float(np.degrees(bias[2]))),
        sources=(source,) if source else (),
    )


def _initial_mount(t: F64, w: F64, iv: _Intervals) -> F64:
    """The sensor -> reference rotation that best maps the gyro's relative rotation vectors onto the
    reference's (Kabsch; the intervals' rotation vectors below 0.8 pi)."""
    _, _, qa, qb = _ends(t, w, iv)
    gs = g.quat_to_rotvec(g.quat_mul(g.quat_conj(qa), qb))
    rs = g.quat_to_rotvec(iv.q_ref)
    ok = (np.linalg.norm(gs, axis=1) < 0.8 * math.pi) & (np.linalg.norm(rs, axis=1) < 0.8 * math.pi)
    if ok.sum() < 3:
        raise CalibrationFailed("gyro calibration: too little rotation to relate the reference to the gyro")
    h = rs[ok].T @ gs[ok]  # sum r g^T: R maps g -> r
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(u @ vt))
    r = u @ np.diag([1.0, 1.0, d]) @ vt  # reference <- sensor
    # the quaternion of sensor -> reference as conj(mount) X mount expects: X_sensor = R^T X_ref R
    return g.quat_normalize(g.matrix_to_quat(r))


def combine(cals: list[GyroCalibration]) -> GyroCalibration:
    """One calibration from several fits of the same sensor: the mean of their matrices weighted by
    ``1 / std_max^2`` (each fit has its own bias, mount and clock offset)."""
    if not cals:
        raise CalibrationFailed("gyro calibration: no fit to combine")
    w = np.array([1.0 / max(c.std_max, 1e-12) ** 2 for c in cals])
    m = sum(wi * c.array for wi, c in zip(w, cals, strict=True)) / w.sum()
    m = 0.5 * (m + m.T)
    return GyroCalibration(
        matrix=rows(m),
        std_max=float(1.0 / math.sqrt(w.sum())),
        residual_deg=float(np.sqrt(np.mean([c.residual_deg**2 for c in cals]))),
        intervals=sum(c.intervals for c in cals),
        span_s=cals[0].span_s,
        sources=tuple(s for c in cals for s in c.sources),
    )


def fit_file(path: str | Path, span: float = 1.0, max_std: float = 0.002) -> GyroCalibration:
    """:func:`fit` on a file with a reference orientation: a session (``.mcap``, its ground-truth sensor
    orientation, e.g. an imported motion-capture recording; its stated gyro full scale) or a BROAD-style
    ``.npz`` / ``.mat`` trial (``hoov_edge.fusion.broad.read_any``)."""
    p = Path(path)
    rng = 2000.0 * math.pi / 180.0
    if p.suffix.lower() == ".mcap":
        from hoov_edge.data.session import orientation_eval_arrays, read_session
        from hoov_edge.fusion.pipeline import imu_ranges_of

        session = read_session(p)
        try:
            t, gyro, _acc, gt, _mask = orientation_eval_arrays(session)
        except ValueError as exc:
            raise CalibrationFailed(f"{p}: {exc}") from None
        dps = imu_ranges_of(session.meta)[1]
        if dps is not None:
            rng = dps * math.pi / 180.0
    else:
        from hoov_edge.fusion import broad

        t, gyro, _acc, gt, _mask = broad.read_any(p)
    try:
        return fit(t, gyro, t, gt, span=span, gyro_range=rng, max_std=max_std, source=p.name)
    except CalibrationFailed as exc:
        raise CalibrationFailed(f"{p}: {exc}") from None
