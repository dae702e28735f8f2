"""Poses in Foxglove's well-known schemas, so a session opens in Foxglove's 3D panel (numpy only).

Session files may also carry JSON-encoded channels with the published JSON Schemas of
``foxglove.FrameTransform`` and ``foxglove.PoseInFrame`` (``hoov_edge/data/schemas/``, MIT licence, see
``NOTICE-foxglove-schemas.txt`` there). :func:`hoov_edge.data.read_session` and the runtime's replay skip
these channels; they are for looking at a recording.

* ``/foxglove/tf``: ``foxglove.FrameTransform`` -- ``map`` (z up, what Foxglove's 3D panel shows
  upright) -> ``world`` (the session's y-up world, +90 deg about x), and ``world`` -> ``head``,
  ``wrist_tracked`` (the headset's wrist while tracked), ``wrist_gt`` (ground truth), ``wrist_hoov``
  (HOOV's prediction while out of view);
* ``/foxglove/pose/<name>``: ``foxglove.PoseInFrame`` in frame ``world`` for the same four.

Poses are decimated to ``rate`` Hz (default 30). ``hoov-edge import`` writes head, tracked wrist and
ground truth; ``hoov-edge foxglove SESSION -o OUT`` writes a copy of any session (simulated, imported or
recorded live) with them and, given a model, HOOV's prediction over every out-of-view interval.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as g
from hoov_edge._types import F64

if TYPE_CHECKING:
    from hoov_edge.data.session import Session, SessionWriter
    from hoov_edge.evaluate.runner import Predictor

SCHEMA_DIR = Path(__file__).parent / "schemas"
FRAME_TRANSFORM = "foxglove.FrameTransform"
POSE_IN_FRAME = "foxglove.PoseInFrame"
TF_TOPIC = "/foxglove/tf"
POSE_TOPIC = "/foxglove/pose/"
NAMES = ("head", "wrist_tracked", "wrist_gt", "wrist_hoov")
WORLD_IN_MAP = g.quat_conj(g.Q_ZUP_TO_YUP)  # world (y up) -> map (z up)


@cache
def schema_text(name: str) -> str:
    """The JSON Schema (text) of a Foxglove schema name."""
    return (SCHEMA_DIR / f"{name}.json").read_text(encoding="utf-8")


def schema(name: str) -> dict[str, object]:
    return dict(json.loads(schema_text(name)))


def _stamp(t: float) -> dict[str, int]:
    ns = max(0, round(t * 1e9))
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def frame_transform(
    t: float, parent: str, child: str, pos: Iterable[float], quat: Iterable[float]
) -> dict[str, object]:
    """A ``foxglove.FrameTransform`` message (quat w, x, y, z -> Foxglove's x, y, z, w)."""
    p = [float(v) for v in pos]
    q = [float(v) for v in quat]
    return {
        "timestamp": _stamp(t),
        "parent_frame_id": parent,
        "child_frame_id": child,
        "translation": {"x": p[0], "y": p[1], "z": p[2]},
        "rotation": {"x": q[1], "y": q[2], "z": q[3], "w": q[0]},
    }


def pose_in_frame(t: float, frame: str, pos: Iterable[float], quat: Iterable[float]) -> dict[str, object]:
    p = [float(v) for v in pos]
    q = [float(v) for v in quat]
    return {
        "timestamp": _stamp(t),
        "frame_id": frame,
        "pose": {
            "position": {"x": p[0], "y": p[1], "z": p[2]},
            "orientation": {"x": q[1], "y": q[2], "z": q[3], "w": q[0]},
        },
    }


def decimate(t: NDArray[np.float64], rate: float, start: float | None = None) -> NDArray[np.int64]:
    """Indices of ``t`` at most one per ``1/rate`` s (the first sample of each slot)."""
    if len(t) == 0:
        return np.zeros(0, np.int64)
    t0 = float(t[0]) if start is None else float(start)
    slot = np.floor((np.asarray(t) - t0) * rate).astype(np.int64)
    keep = np.r_[True, slot[1:] != slot[:-1]]
    return np.flatnonzero(keep)


class FoxgloveWriter:
    """Writes the Foxglove channels of one session through a :class:`~hoov_edge.data.SessionWriter`."""

    def __init__(self, writer: SessionWriter, rate: float = 30.0) -> None:
        if not (math.isfinite(rate) and rate > 0):
            raise ValueError("foxglove rate must be > 0")
        self.w = writer
        self.rate = float(rate)
        self._last: dict[str, float] = {}
        self._root = False
        self.messages = 0

    def poses(self, name: str, t: F64, pos: F64, quat: F64) -> None:
        """Poses of ``name`` (one of :data:`NAMES`) in the world; non-finite rows are skipped."""
        if name not in NAMES:
            raise ValueError(f"foxglove pose name {name!r} is not one of {NAMES}")
        t = np.asarray(t, np.float64).reshape(-1)
        pos = np.asarray(pos, np.float64).reshape(-1, 3)
        quat = np.asarray(quat, np.float64).reshape(-1, 4)
        ok = np.isfinite(t) & np.all(np.isfinite(pos), axis=1) & np.all(np.isfinite(quat), axis=1)
        last = self._last.get(name, -math.inf)
        ok &= t > last
        t, pos, quat = t[ok], pos[ok], g.quat_normalize(quat[ok]) if ok.any() else quat[ok]
        if len(t) == 0:
            return
        slot = np.floor(t * self.rate)
        prev = math.floor(last * self.rate) if math.isfinite(last) else -math.inf
        keep = np.r_[slot[0] != prev, slot[1:] != slot[:-1]]
        if not self._root:
            self.w.write_json(
                TF_TOPIC,
                FRAME_TRANSFORM,
                schema_text(FRAME_TRANSFORM),
                float(t[0]),
                frame_transform(float(t[0]), "map", "world", (0, 0, 0), WORLD_IN_MAP),
            )
            self._root = True
        for i in np.flatnonzero(keep).tolist():
            ti = float(t[i])
            self.w.write_json(
                TF_TOPIC, FRAME_TRANSFORM, schema_text(FRAME_TRANSFORM), ti,
                frame_transform(ti, "world", name, pos[i], quat[i]),
            )  # fmt: skip
            self.w.write_json(
                POSE_TOPIC + name, POSE_IN_FRAME, schema_text(POSE_IN_FRAME), ti,
                pose_in_frame(ti, "world", pos[i], quat[i]),
            )  # fmt: skip
            self.messages += 2
        self._last[name] = float(t[-1])


def hoov_poses(
    session: Session, predictor: Predictor
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """HOOV's predicted wrist poses (t, pos, quat in the world) over the session's out-of-view intervals
    as recorded (one per token, at the token's last IMU sample)."""
    from hoov_edge.data.dataset import STEP, session_windows
    from hoov_edge.evaluate.runner import predict_all
    from hoov_edge.fusion import features as F

    ws = session_windows(session, fov=None, source="session")
    preds = predict_all(predictor, ws)
    ts, ps, qs = [], [], []
    t_imu = np.asarray(session.imu.t, np.float64)
    for i, pred in enumerate(preds):
        fr = F.HandoffFrame(origin=ws.frames[i, :3], q=ws.frames[i, 3:7])
        pos, quat = F.decode_pose(fr, pred)
        start = int(ws.info[i]["start"])
        emit = start + STEP * np.arange(len(pred)) + STEP - 1
        ts.append(t_imu[emit])
        ps.append(pos)
        qs.append(quat)
    if not ts:
        return np.zeros(0), np.zeros((0, 3)), np.zeros((0, 4))
    return np.concatenate(ts), np.concatenate(ps), np.concatenate(qs)


def write_foxglove_copy(
    session: Session, out: str | Path, predictor: Predictor | None = None, rate: float = 30.0
) -> int:
    """Write ``session`` to ``out`` with the Foxglove channels (and HOOV's prediction with a predictor);
    returns the number of Foxglove messages."""
    from hoov_edge.data.session import write_session

    extra: dict[str, tuple[F64, F64, F64]] = {}
    if len(session.head):
        extra["head"] = (session.head.t, session.head.pos, session.head.quat)
    if len(session.hand):
        tr = np.asarray(session.hand.tracked, bool)
        extra["wrist_tracked"] = (session.hand.t[tr], session.hand.pos[tr], session.hand.quat[tr])
    if session.gt is not None:
        extra["wrist_gt"] = (session.imu.t, session.gt.wrist_pos, session.gt.wrist_quat)  # IMU timeline
    if predictor is not None:
        extra["wrist_hoov"] = hoov_poses(session, predictor)
    return write_session(out, session, foxglove=extra, foxglove_rate=rate)
