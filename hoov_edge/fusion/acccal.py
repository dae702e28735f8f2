"""Accelerometer calibration from rests in many poses: the zero-g offset, scale and cross-axis error.

A MEMS accelerometer measures ``a_m = M f + o`` (``f`` the specific force, ``M = I + E`` with per-mille to
1 % of scale and cross-axis error, ``o`` the zero-g offset: +-20 mg typical for the LSM6DSOX class;
``hoov_edge.sim.imu``). At rest the EKF's tilt is the direction of ``a_m``, so 20 mg of offset is up to
~1.1 deg of inclination error that no filter can take out: it is the floor the simulated stress shows
after each bout (docs/fusion.md). The correction is ``f_c = P (a_m - o)``.

The fit (:func:`fit_rests`) needs no reference: at rest ``|f| = g``, so the mean specific force of each
rest lies on an ellipsoid. Gauss-Newton over the six entries of a symmetric ``P`` and the three of ``o``
on the residuals ``|P (a_k - o)| - g``, started from ``P = I``, ``o = 0``. As for the gyro
(:mod:`hoov_edge.fusion.gyrocal`), only the symmetric (polar) factor of ``M^-1`` can be observed; the
rest is a rotation of the accelerometer's axes (<= ~0.6 deg for 1 % cross-axis error). The rests must
face many directions: the six faces of the band and some poses between them (a table and 2-3 minutes,
docs/fusion.md "Accelerometer calibration"); the fit refuses rests that do not determine every unknown
(the standard errors from the residuals and the Jacobian).

Rests (:func:`find_rests`): 0.5 s windows whose gyro and accelerometer vary less than a hand-held band
at rest does, none clipped or non-finite, merged where consecutive; each rest of >= ``min_rest`` s gives
its mean specific force. numpy only.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hoov_edge.fusion import gyrocal
from hoov_edge.fusion.gyrocal import CalibrationFailed, Matrix3, Row3

F64 = NDArray[np.float64]

FORMAT = "hoov-edge.acc-calibration/1"
G = 9.80665  # m/s^2, standard gravity (the fit's |f| at rest; a local g 0.3 % off changes no tilt)
MAX_OFFSET = 0.1 * G  # m/s^2, largest plausible zero-g offset per axis (the LSM6DSOX: +-20 mg typical)

AccCorrection = tuple[Matrix3, Row3]  # (P rows, offset o in m/s^2): f_c = P (a_m - o)


@dataclass(frozen=True)
class AccCalibration:
    """``matrix``: the 3x3 correction ``P`` (row-major), symmetric, near identity; ``offset``: ``o`` (m/s^2);
    ``f_c = P (a_m - o)``."""

    matrix: Matrix3
    offset: Row3
    # fit statistics (informative)
    std_matrix: float = math.nan  # largest standard error of an entry of P (1 sigma)
    std_offset: float = math.nan  # largest standard error of an offset (1 sigma), m/s^2
    residual: float = math.nan  # RMS of |P (a_k - o)| - g over the rests, m/s^2
    rests: int = 0
    spread: float = math.nan  # smallest eigenvalue of the rests' mean up-direction outer product (max 1/3)
    sources: tuple[str, ...] = ()

    @property
    def correction(self) -> AccCorrection:
        return (self.matrix, self.offset)

    def to_dict(self) -> dict[str, object]:
        return {
            "format": FORMAT,
            "matrix": [list(r) for r in self.matrix],
            "offset_m_s2": list(self.offset),
            "offset_mg": [1000.0 * v / G for v in self.offset],
            "std_matrix": self.std_matrix,
            "std_offset_m_s2": self.std_offset,
            "residual_m_s2": self.residual,
            "rests": self.rests,
            "spread": self.spread,
            "sources": list(self.sources),
        }


def check_correction(c: object, what: str = "acc correction") -> AccCorrection:
    """``c`` as ``(P rows, offset)``: ``P`` as :func:`gyrocal.check_matrix` wants it, the offset three finite
    numbers each within ``MAX_OFFSET``. Accepts the pair or a dict ``{"matrix": ..., "offset_m_s2": ...}``
    (the form metadata carry). ValueError naming ``what`` otherwise."""
    if isinstance(c, dict):
        c = (c.get("matrix"), c.get("offset_m_s2"))
    if not isinstance(c, (tuple, list)) or len(c) != 2:
        raise ValueError(f"{what}: must be a matrix and an offset ({{'matrix': 3x3, 'offset_m_s2': [3]}})")
    p = gyrocal.check_matrix(c[0], f"{what}: matrix")
    try:
        o = np.array(c[1], np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what}: offset is not three numbers ({exc})") from None
    if o.shape != (3,) or not np.all(np.isfinite(o)):
        raise ValueError(f"{what}: offset must be three finite numbers (m/s^2)")
    if float(np.max(np.abs(o))) > MAX_OFFSET:
        raise ValueError(f"{what}: an offset is {np.max(np.abs(o)):.3f} m/s^2 (> 0.1 g): implausible")
    return gyrocal.rows(p), (float(o[0]), float(o[1]), float(o[2]))


def to_meta(c: AccCorrection) -> dict[str, object]:
    """The form ``meta.device.acc_correction`` carries."""
    return {"matrix": [list(r) for r in c[0]], "offset_m_s2": list(c[1])}


def load(path: str | Path) -> AccCalibration:
    """A calibration file written by :func:`save` (``hoov-edge acc-calibrate``); ValueError if damaged."""
    p = Path(path)
    d = gyrocal.read_file(p, FORMAT, "an accelerometer calibration file")
    m, o = check_correction(d, str(p))
    return AccCalibration(matrix=m, offset=o, sources=tuple(str(s) for s in d.get("sources", [])))


def save(cal: AccCalibration, path: str | Path) -> None:
    Path(path).write_text(json.dumps(cal.to_dict(), indent=2) + "\n")


def apply(c: AccCorrection, acc: F64) -> F64:
    """``P (a - o)`` for each row of ``acc`` (N, 3), in the fixed order :func:`apply_one` uses (one sample
    gives the same bits alone or in any block)."""
    o = np.asarray(c[1], np.float64)
    return gyrocal.apply(c[0], np.asarray(acc, np.float64) - o)


def apply_one(c: AccCorrection, x: float, y: float, z: float) -> tuple[float, float, float]:
    """:func:`apply` for one sample in Python floats."""
    o = c[1]
    return gyrocal.apply_one(c[0], x - o[0], y - o[1], z - o[2])


# ---------------------------------------------------------------------------------------------- rests
def find_rests(
    t: F64,
    acc: F64,
    gyro: F64,
    window: float = 0.5,
    min_rest: float = 1.0,
    acc_std_max: float = 0.2,
    gyro_std_max: float = 0.02,
    gyro_max: float = 0.1,
    acc_range: float = 8.0 * G,
) -> tuple[F64, F64]:
    """The rests of a stream: (mean specific force (R, 3) m/s^2, duration (R,) s). A window of ``window`` s
    is still when each axis of the accelerometer varies by at most ``acc_std_max`` m/s^2 (1 sigma; the
    LSM6DSOX's noise is ~0.015, BROAD's sensor's ~0.065 at rest) and of the gyro by ``gyro_std_max`` rad/s
    (both ~0.002 at rest, >= 0.01 in a hand held still), its
    mean rate is below ``gyro_max`` rad/s (bias included), and it holds no sample that is non-finite or
    at 98 % of ``acc_range``; consecutive still windows form one rest, kept when at least ``min_rest`` s
    long."""
    t = np.asarray(t, np.float64)
    acc = np.asarray(acc, np.float64)
    gyro = np.asarray(gyro, np.float64)
    if t.ndim != 1 or acc.shape != (len(t), 3) or gyro.shape != (len(t), 3):
        raise ValueError("t (N,), acc (N, 3) and gyro (N, 3) must have matching lengths")
    if len(t) < 2:
        return np.zeros((0, 3)), np.zeros(0)
    bad = ~(np.all(np.isfinite(acc), axis=1) & np.all(np.isfinite(gyro), axis=1) & np.isfinite(t))
    bad |= np.any(np.abs(np.nan_to_num(acc)) >= 0.98 * acc_range, axis=1)
    tt = np.nan_to_num(t - t[0])
    w = np.floor(tt / window).astype(np.int64)
    nw = int(w[-1]) + 1 if np.all(np.diff(w) >= 0) else 0
    if nw <= 0:
        raise ValueError("times must be non-decreasing")
    a0, g0 = np.nan_to_num(acc), np.nan_to_num(gyro)
    cnt = np.bincount(w, minlength=nw).astype(np.float64)
    nbad = np.bincount(w, weights=bad.astype(np.float64), minlength=nw)
    sa = np.stack([np.bincount(w, weights=a0[:, k], minlength=nw) for k in range(3)], axis=1)
    sa2 = np.stack([np.bincount(w, weights=a0[:, k] ** 2, minlength=nw) for k in range(3)], axis=1)
    sg = np.stack([np.bincount(w, weights=g0[:, k], minlength=nw) for k in range(3)], axis=1)
    sg2 = np.stack([np.bincount(w, weights=g0[:, k] ** 2, minlength=nw) for k in range(3)], axis=1)
    c = np.maximum(cnt, 1.0)[:, None]
    ma, mg = sa / c, sg / c
    va = np.maximum(sa2 / c - ma**2, 0.0)
    vg = np.maximum(sg2 / c - mg**2, 0.0)
    still = (
        (cnt >= 8)
        & (nbad == 0)
        & np.all(va <= acc_std_max**2, axis=1)
        & np.all(vg <= gyro_std_max**2, axis=1)
        & (np.linalg.norm(mg, axis=1) <= gyro_max)
    )
    means: list[F64] = []
    durs: list[float] = []
    k = 0
    while k < nw:
        if not still[k]:
            k += 1
            continue
        j = k
        while j + 1 < nw and still[j + 1]:
            j += 1
        # the first and last window of a rest may hold the end of the turn into it: drop them when the
        # rest is long enough to spare them
        lo, hi = (k + 1, j - 1) if j - k + 1 >= 4 else (k, j)
        dur = (hi - lo + 1) * window
        if dur >= min_rest:
            n = cnt[lo : hi + 1].sum()
            means.append(sa[lo : hi + 1].sum(axis=0) / n)
            durs.append(dur)
        k = j + 1
    if not means:
        return np.zeros((0, 3)), np.zeros(0)
    return np.array(means), np.array(durs)


# ------------------------------------------------------------------------------------------------ fit
def _sym(d6: NDArray[np.floating]) -> F64:
    return np.array([[d6[0], d6[3], d6[4]], [d6[3], d6[1], d6[5]], [d6[4], d6[5], d6[2]]])


def _design(a: F64, p: F64, o: F64) -> tuple[F64, F64]:
    """Residuals ``|P (a_k - o)| - g`` (R,) and their Jacobian (R, 9) in (P00, P11, P22, P01, P02, P12, o)."""
    v = a - o
    f = v @ p.T
    nf = np.linalg.norm(f, axis=1)
    n = f / nf[:, None]
    jac = np.empty((len(a), 9))
    for c, (i, j) in enumerate(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))):
        jac[:, c] = n[:, i] * v[:, j] + (n[:, j] * v[:, i] if i != j else 0.0)
    jac[:, 6:9] = -(n @ p)
    return nf - G, jac


def fit_rests(
    means: F64,
    min_rests: int = 12,
    min_spread: float = 0.05,
    max_std: float = 0.002,
    max_std_offset: float = 0.002 * G,
    noise_floor: float = 0.001 * G,
    sources: tuple[str, ...] = (),
) -> AccCalibration:
    """:class:`AccCalibration` from the mean specific forces of rests (R, 3) in m/s^2 (module docstring).

    Refuses (``CalibrationFailed``) fewer than ``min_rests`` rests; rests whose up-directions do not
    spread (the smallest eigenvalue of their mean outer product below ``min_spread``: a band rested in one
    or two poses); a fit whose largest standard error exceeds ``max_std`` for ``P`` or ``max_std_offset``
    (m/s^2) for the offset (1 sigma, from the residuals, at least ``noise_floor`` each: the rests' own
    noise and a hand's tremor); an entry of ``P`` > 0.05 from the identity or an offset > 0.1 g."""
    a = np.asarray(means, np.float64).reshape(-1, 3)
    a = a[np.all(np.isfinite(a), axis=1)]
    if len(a) < min_rests:
        raise CalibrationFailed(
            f"accelerometer calibration: {len(a)} rests, {min_rests} needed (rest the band for >= 2 s on "
            "each of its six faces and in poses between them)"
        )
    u = a / np.linalg.norm(a, axis=1, keepdims=True)
    spread = float(np.linalg.eigvalsh(u.T @ u / len(u))[0])
    if spread < min_spread:
        raise CalibrationFailed(
            f"accelerometer calibration: the rests face too few directions (spread {spread:.3f} < "
            f"{min_spread:g}; 1/3 when they face all ways alike): rest the band on each of its faces"
        )
    p, o = np.eye(3), np.zeros(3)
    for _ in range(30):
        r, jac = _design(a, p, o)
        step, *_ = np.linalg.lstsq(jac, -r, rcond=None)
        p = p + _sym(step[:6])
        o = o + step[6:]
        if float(np.max(np.abs(step[:6]))) < 1e-12 and float(np.max(np.abs(step[6:]))) < 1e-10:
            break
    r, jac = _design(a, p, o)
    dof = max(len(a) - 9, 1)
    sigma = max(float(np.sqrt(np.sum(r**2) / dof)), noise_floor)
    try:
        cov = sigma**2 * np.linalg.inv(jac.T @ jac)
    except np.linalg.LinAlgError:
        raise CalibrationFailed("accelerometer calibration: the rests do not determine P and o") from None
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    std_p, std_o = float(np.max(sd[:6])), float(np.max(sd[6:]))
    if not (std_p <= max_std and std_o <= max_std_offset):
        raise CalibrationFailed(
            f"accelerometer calibration: poorly determined (standard error {std_p:.4f} of P, "
            f"{1000 * std_o / G:.2f} mg of offset; at most {max_std:g} and "
            f"{1000 * max_std_offset / G:.2f} mg): "
            "rest the band in more poses, between its faces too"
        )
    dev = float(np.max(np.abs(p - np.eye(3))))
    if dev > 0.05:
        raise CalibrationFailed(f"accelerometer calibration: an entry of P is {dev:.3f} from the identity")
    if float(np.max(np.abs(o))) > MAX_OFFSET:
        mg = 1000 * float(np.max(np.abs(o))) / G
        raise CalibrationFailed(f"accelerometer calibration: an offset is {mg:.0f} mg (> 100 mg)")
    return AccCalibration(
        matrix=gyrocal.rows(p),
        offset=(float(o[0]), float(o[1]), float(o[2])),
        std_matrix=std_p,
        std_offset=std_o,
        residual=float(np.sqrt(np.mean(r**2))),
        rests=len(a),
        spread=spread,
        sources=sources,
    )


def file_rests(path: str | Path) -> F64:
    """The rests' mean specific forces (:func:`find_rests`) of a session (``.mcap``: its IMU stream, no
    ground truth needed; its stated accelerometer full scale) or a BROAD-style ``.npz`` / ``.mat`` trial."""
    p = Path(path)
    rng = 8.0 * G
    if p.suffix.lower() == ".mcap":
        from hoov_edge.data.session import read_session
        from hoov_edge.fusion.pipeline import imu_ranges_of

        session = read_session(p)
        t, acc, gyro = session.imu.t, session.imu.acc, session.imu.gyro
        fs = imu_ranges_of(session.meta)[0]
        if fs is not None:
            rng = fs * G
    else:
        from hoov_edge.fusion import broad

        t, gyro, acc, _gt, _mask = broad.read_any(p)
    try:
        return find_rests(t, acc, gyro, acc_range=rng)[0]
    except ValueError as exc:
        raise CalibrationFailed(f"{p}: {exc}") from None
