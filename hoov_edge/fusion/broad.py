"""BROAD trials (Laidig et al., Data 2021, CC BY 4.0) and the BROAD orientation error measures.

BROAD's ``.npz`` (see ``data/broad/README.md``): ``imu_gyr`` (rad/s), ``imu_acc`` (m/s^2), ``opt_quat``
(w, x, y, z, IMU -> ENU world, **z up**, NaN where occluded), ``movement`` (bool), ``sampling_rate``.
Internally everything is converted to the project's **y-up** world: ``q_yup = Q_ZUP_TO_YUP * q_enu`` with
``hoov_edge.geometry.Q_ZUP_TO_YUP`` the -90 deg rotation about x (east stays x, up becomes +y, north
becomes -z). The sensor frame is untouched, so the IMU data are used as recorded.

Error measures (BROAD's): error quaternion in the world frame ``e = q_gt * conj(q_est)`` split into the
heading part (twist about up) and the inclination part: inclination = ``2 acos(sqrt(w^2 + y^2))``,
heading = ``2 atan2(|y|, |w|)``. With 6-axis data heading is unobservable, so one constant heading offset
(the least-squares / circular mean of the heading error) is removed per file first. Only samples in the
mask **with finite ground truth** are scored (occluded markers are NaN, never a rotation). Next to the
RMS, the worst ``window`` s (10 s by default) of mean inclination error shows a divergence that an RMS
over a whole file would average away.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as g

# A reader returns (t (N,), gyro (N, 3) rad/s, acc (N, 3) m/s^2, gt_quat (N, 4) y-up sensor->world with NaN
# where unknown, mask (N,) bool of samples that count).
Reader = Callable[[Path], tuple[NDArray, NDArray, NDArray, NDArray, NDArray]]


def read_broad(path: str | Path) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
    """Reader hook for BROAD ``.npz`` files; ground truth converted to the y-up world."""
    path = Path(path)
    try:
        d = np.load(path, allow_pickle=False)
        gyr = np.asarray(d["imu_gyr"], np.float64)
        acc = np.asarray(d["imu_acc"], np.float64)
        q = np.asarray(d["opt_quat"], np.float64)
        mov = np.asarray(d["movement"], bool).reshape(-1)
        fs = float(d["sampling_rate"])
    except (OSError, KeyError, ValueError) as exc:
        raise ValueError(f"{path}: not a BROAD .npz trial ({exc})") from exc
    n = gyr.shape[0]
    if gyr.shape != (n, 3) or acc.shape != (n, 3) or q.shape != (n, 4) or mov.shape != (n,):
        raise ValueError(f"{path}: inconsistent shapes {gyr.shape} {acc.shape} {q.shape} {mov.shape}")
    if not np.isfinite(fs) or fs <= 0:
        raise ValueError(f"{path}: bad sampling_rate {fs}")
    t = np.arange(n) / fs
    fin = np.all(np.isfinite(q), axis=1)
    gt = np.full((n, 4), np.nan)
    gt[fin] = g.quat_mul(g.Q_ZUP_TO_YUP, g.quat_normalize(q[fin]))
    return t, gyr, acc, gt, mov


def yup_to_enu(q_yup: NDArray) -> NDArray:
    return g.quat_mul(g.quat_conj(g.Q_ZUP_TO_YUP), q_yup)


def read_session_file(path: str | Path) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
    """A project session file (``hoov_edge.data.session``, MCAP): EKF input and the IMU's true orientation."""
    from hoov_edge.data.session import orientation_eval_file  # local: keeps fusion importable on its own

    return orientation_eval_file(path)


READERS: dict[str, Reader] = {".npz": read_broad, ".mcap": read_session_file}


def read_any(path: str | Path) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
    """Dispatch on the suffix (other helpers add session files to ``READERS``)."""
    path = Path(path)
    r = READERS.get(path.suffix.lower())
    if r is None:
        raise ValueError(f"{path}: no reader for suffix {path.suffix!r} (known: {sorted(READERS)})")
    return r(path)


@dataclass
class OrientationErrors:
    inclination_rms_deg: float
    heading_rms_deg: float
    total_rms_deg: float
    heading_offset_deg: float
    n: int
    worst_window_inclination_deg: float = float("nan")  # mean inclination error of the worst window
    worst_window_heading_deg: float = float("nan")  # mean heading error in that window
    worst_window_start_s: float = float("nan")  # its start (time of the first scored sample in it)

    def to_dict(self) -> dict[str, float]:
        return dict(self.__dict__)


def _heading_signed(e: NDArray) -> NDArray:
    e = g.quat_canonical(e)
    return 2.0 * np.arctan2(e[:, 2], e[:, 0])


def orientation_errors(
    q_est: NDArray, q_gt: NDArray, mask: NDArray, t: NDArray | None = None, window: float = 10.0
) -> OrientationErrors:
    """BROAD inclination / heading / total RMS (deg) over ``mask`` & finite ground truth, y-up world.

    With sample times ``t``: also the ``window``-second span (windows start every second) whose scored
    samples have the largest mean inclination error (spans with fewer than a quarter of a full window's
    samples are not considered)."""
    fin = np.all(np.isfinite(q_gt), axis=1) & np.all(np.isfinite(q_est), axis=1)
    sel = np.asarray(mask, bool) & fin
    n = int(sel.sum())
    if n == 0:
        raise ValueError("orientation_errors: no samples with finite ground truth in the mask")
    qe = g.quat_normalize(q_est[sel])
    qg = g.quat_normalize(q_gt[sel])
    off = 0.0
    for _ in range(3):  # circular mean of the heading error; converges in one or two rounds
        e = g.quat_mul(qg, g.quat_conj(g.quat_mul(g.quat_from_yaw(off), qe)))
        h = _heading_signed(e)
        off = off + float(np.arctan2(np.mean(np.sin(h)), np.mean(np.cos(h))))
    e = g.quat_canonical(g.quat_mul(qg, g.quat_conj(g.quat_mul(g.quat_from_yaw(off), qe))))
    w, y = e[:, 0], e[:, 2]
    incl = 2.0 * np.arccos(np.clip(np.sqrt(w * w + y * y), 0.0, 1.0))
    head = 2.0 * np.arctan2(np.abs(y), np.abs(w))
    tot = g.quat_angle(e, g.quat_identity())
    rms = lambda a: float(np.degrees(np.sqrt(np.mean(a * a))))  # noqa: E731
    out = OrientationErrors(rms(incl), rms(head), rms(tot), float(np.degrees(off)), n)
    if t is not None:
        out.worst_window_inclination_deg, out.worst_window_heading_deg, out.worst_window_start_s = (
            worst_window(np.asarray(t, np.float64)[sel], np.degrees(incl), np.degrees(head), window)
        )
    return out


def worst_window(
    t: NDArray, incl: NDArray, head: NDArray, window: float = 10.0
) -> tuple[float, float, float]:
    """(mean inclination, mean heading, start time) of the ``window``-s span with the largest mean
    inclination; spans start every second at the scored samples' times."""
    if len(t) == 0:
        return float("nan"), float("nan"), float("nan")
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    need = max(1, int(0.25 * window / max(dt, 1e-9)))
    ci = np.concatenate([[0.0], np.cumsum(incl)])
    ch = np.concatenate([[0.0], np.cumsum(head)])
    starts = np.arange(t[0], max(t[0], t[-1] - window) + 1.0, 1.0)
    i0 = np.searchsorted(t, starts, side="left")
    i1 = np.searchsorted(t, starts + window, side="left")
    cnt = i1 - i0
    ok = cnt >= min(need, len(t))
    if not np.any(ok):
        return float(np.mean(incl)), float(np.mean(head)), float(t[0])
    mi = np.where(ok, (ci[i1] - ci[i0]) / np.maximum(cnt, 1), -np.inf)
    k = int(np.argmax(mi))
    return float(mi[k]), float((ch[i1[k]] - ch[i0[k]]) / cnt[k]), float(t[i0[k]])
