"""Out-of-view windows for calibration, parity and accuracy checks, built from simulated sessions through the
REAL feature pipeline (``hoov_edge.sim`` -> ``hoov_edge.fusion.pipeline.fuse_session`` ->
``segment_features``), with ground truth poses in the hand-off frame (``features.encode_target``).

numpy only (no torch). The accuracy function here is a small stand-in that the evaluation package can
replace: mean wrist position error (cm) and mean rotation error (deg) per token over all windows.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as g
from hoov_edge.data.dataset import Window
from hoov_edge.data.segments import out_of_view_segments
from hoov_edge.fusion import features as F
from hoov_edge.fusion.pipeline import fuse_config_for, fuse_session, segment_features

if TYPE_CHECKING:
    from types import SimpleNamespace

    from hoov_edge.data.session import Session

STEP = 8


@dataclass
class WindowSet:
    windows: list[Window]
    skipped: dict[str, int] = field(default_factory=dict)
    sessions: int = 0

    def __len__(self) -> int:
        return len(self.windows)

    @property
    def tokens(self) -> int:
        return sum(w.tokens for w in self.windows)


def windows_from_session(
    session: Session | SimpleNamespace, seed: int, min_tokens: int, max_tokens: int, skipped: dict[str, int]
) -> list[Window]:
    imu, head, hand, gt = session.imu, session.head, session.hand, session.gt
    fused = fuse_session(
        imu.t, imu.acc, imu.gyro, head.t, head.pos, head.quat, hand.t, hand.pos, hand.quat, hand.tracked,
        fuse_config_for(getattr(session, "meta", None)),
    )  # fmt: skip
    out: list[Window] = []
    for start, end in out_of_view_segments(fused):  # the runtime tracker's hand-off rule
        tokens = min((end - start) // STEP, max_tokens)
        if tokens < min_tokens:
            skipped["too_short"] = skipped.get("too_short", 0) + 1
            continue
        stop = start + tokens * STEP
        try:
            frame, x, s = segment_features(fused, start, stop)
        except ValueError:
            skipped["no_handoff_state"] = skipped.get("no_handoff_state", 0) + 1
            continue
        idx = start + STEP * np.arange(tokens) + (STEP - 1)  # pose of a token = its last sample
        assert gt is not None  # windows need ground truth (both callers' sessions have it)
        target = F.encode_target(frame, gt.wrist_pos[idx], gt.wrist_quat[idx])
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(s)) and np.all(np.isfinite(target))):
            skipped["non_finite"] = skipped.get("non_finite", 0) + 1
            continue
        out.append(
            Window(x=x.astype(np.float32), s=s.astype(np.float32), target=target, seed=seed, start=start)
        )
    return out


def simulated_windows(
    sessions: int,
    seed: int,
    *,
    duration: float = 30.0,
    fov: str = "full",
    min_tokens: int = 8,
    max_tokens: int = 256,
) -> WindowSet:
    """Out-of-view windows of ``sessions`` simulated sessions (seeds ``seed * 1000003 + i``)."""
    from hoov_edge.sim import SimConfig, simulate_session

    if sessions < 1:
        raise ValueError("need at least one simulated session")
    skipped: dict[str, int] = {}
    windows: list[Window] = []
    for i in range(sessions):
        sd = seed * 1000003 + i
        sess = simulate_session(seed=sd, config=SimConfig(duration=duration, fov=fov))
        windows.extend(windows_from_session(sess, sd, min_tokens, max_tokens, skipped))
    return WindowSet(windows=windows, skipped=skipped, sessions=sessions)


def pose_errors(pred: NDArray, target: NDArray) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per-token position error (m) and rotation error (rad) of (N, 9) predictions vs (N, 9) targets."""
    pred = np.asarray(pred, np.float64).reshape(-1, 9)
    target = np.asarray(target, np.float64).reshape(-1, 9)
    pos = np.linalg.norm(pred[:, :3] - target[:, :3], axis=1)
    qp = g.sixd_to_quat(pred[:, 3:9])
    qt = g.sixd_to_quat(target[:, 3:9])
    rot = g.quat_angle(qp, qt)
    return pos, np.asarray(rot, np.float64)


def accuracy(preds: list[NDArray], windows: list[Window]) -> dict[str, float]:
    """Mean / median wrist position error (cm) and mean rotation error (deg) over all tokens."""
    if len(preds) != len(windows) or not windows:
        raise ValueError("accuracy needs one prediction array per window (and at least one window)")
    pe, re = [], []
    for p, w in zip(preds, windows, strict=True):
        a, b = pose_errors(p, w.target)
        pe.append(a)
        re.append(b)
    pos = np.concatenate(pe)
    rot = np.concatenate(re)
    return {
        "mean_pos_cm": float(100.0 * pos.mean()),
        "median_pos_cm": float(100.0 * np.median(pos)),
        "mean_rot_deg": float(np.degrees(rot.mean())),
        "tokens": len(pos),
    }


def broad_windows(
    paths: list[str] | list[object],
    *,
    sample_rate: float = 427.0,
    tracked_s: float = 2.0,
    out_of_view_s: float = 4.0,
    min_tokens: int = 8,
    max_tokens: int = 256,
) -> WindowSet:
    """Out-of-view windows of REAL motion: BROAD trials (``data/broad/*.npz``, CC BY 4.0: IMU + optical
    wrist pose) through the same fusion pipeline as :func:`simulated_windows`.

    The IMU (and the optical pose) is linearly resampled to ``sample_rate`` (BROAD records at 285.7 Hz, the
    network takes 427 Hz samples); the optical pose stands in for the headset's hand tracking, which is
    "tracked" for ``tracked_s`` and then "out of view" for ``out_of_view_s`` in turn; the headset sits
    still 0.4 m behind and 0.3 m above the mean wrist position, looking at it. BROAD has no head motion,
    so these windows exercise real wrist motion and real IMU noise, not head motion."""
    from types import SimpleNamespace

    from hoov_edge.fusion.broad import read_broad

    skipped: dict[str, int] = {}
    windows: list[Window] = []
    for k, path in enumerate(paths):
        t0, gyr0, acc0, q0, _ = read_broad(str(path))
        pos_enu = np.asarray(np.load(str(path))["opt_pos"], np.float64)
        t = np.arange(0.0, t0[-1], 1.0 / sample_rate)
        gyr = np.stack([np.interp(t, t0, gyr0[:, i]) for i in range(3)], axis=1)
        acc = np.stack([np.interp(t, t0, acc0[:, i]) for i in range(3)], axis=1)
        fin = np.all(np.isfinite(q0), axis=1) & np.all(np.isfinite(pos_enu), axis=1)
        # nearest earlier optical sample (no interpolation across gaps), y-up world
        j = np.clip(np.searchsorted(t0, t, side="right") - 1, 0, len(t0) - 1)
        ok = fin[j]
        pos = g.quat_rotate(g.Q_ZUP_TO_YUP, np.where(fin[:, None], pos_enu, 0.0))[j]
        quat = np.where(ok[:, None], np.nan_to_num(q0)[j], np.array([1.0, 0.0, 0.0, 0.0]))
        phase = np.mod(t, tracked_s + out_of_view_s) < tracked_s
        tracked = phase & ok
        centre = pos[ok].mean(axis=0)
        head_pos = np.tile(centre + np.array([0.0, 0.3, 0.4]), (len(t), 1))
        head_quat = np.tile(np.array([1.0, 0.0, 0.0, 0.0]), (len(t), 1))
        gt_pos = np.where(ok[:, None], pos, np.nan)
        gt_quat = np.where(ok[:, None], quat, np.nan)
        sess = SimpleNamespace(
            imu=SimpleNamespace(t=t, acc=acc, gyro=gyr),
            head=SimpleNamespace(t=t, pos=head_pos, quat=head_quat),
            hand=SimpleNamespace(t=t, pos=pos, quat=quat, tracked=tracked),
            gt=SimpleNamespace(wrist_pos=gt_pos, wrist_quat=gt_quat),
        )
        windows.extend(windows_from_session(sess, k, min_tokens, max_tokens, skipped))
    return WindowSet(windows=windows, skipped=skipped, sessions=len(paths))
