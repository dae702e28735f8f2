"""Offline evaluation of an exported step graph on a session, on exactly what the runtime receives.

The runtime sees the session through the wire (``transport.replay``: int16 samples, device ticks) and
the headset protocol (JSON frames). ``runtime_inputs`` reproduces those values; ``offline_evaluate``
runs the batch fusion (``fusion.pipeline.fuse_session``), the tracker's segmentation rule and the
step graph over them - the reference the live runtime must equal (tests/test_runtime_pipeline.py).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from hoov_edge.fusion.pipeline import FusedStream, FusionConfig, fuse_config_for, fuse_session
from hoov_edge.headset.client import frames_from_session
from hoov_edge.headset.protocol import Frame, encode, parse_message
from hoov_edge.runtime.resample_imu import resample_imu
from hoov_edge.runtime.tracker import offline_poses
from hoov_edge.transport.replay import session_to_wire, wire_arrays


def runtime_inputs(session: Any) -> tuple[Any, Any, Any, tuple[Any, Any, Any], tuple[Any, Any, Any, Any]]:
    """(imu_t, acc, gyro, (head_t, head_pos, head_quat), (hand_t, hand_pos, hand_quat, tracked))."""
    hello, batches, off = session_to_wire(session)
    t, acc, gyro = wire_arrays(hello, batches, off)
    frames = [
        m for m in (parse_message(encode(f)) for f in frames_from_session(session)) if isinstance(m, Frame)
    ]
    heads = [(f.t, f.head) for f in frames if f.head is not None]
    ht = np.array([t for t, _ in heads], np.float64)
    hp = np.array([h.p for _, h in heads], np.float64).reshape(-1, 3)
    hq = np.array([h.q for _, h in heads], np.float64).reshape(-1, 4)
    wt = np.array([f.t for f in frames], np.float64)
    wp = np.array([f.hand.p if f.hand_tracked and f.hand else (0.0, 0.0, 0.0) for f in frames]).reshape(-1, 3)
    wq = np.array([f.hand.q if f.hand_tracked and f.hand else (1.0, 0.0, 0.0, 0.0) for f in frames]).reshape(
        -1, 4
    )
    tr = np.array([f.hand_tracked for f in frames], np.bool_)
    return t, acc, gyro, (ht, hp, hq), (wt, wp, wq, tr)


def offline_fused(
    session: Any, resample_to: float | None = None, config: FusionConfig | None = None
) -> FusedStream:
    t, acc, gyro, head, hand = runtime_inputs(session)
    if resample_to is not None:
        t, acc, gyro = resample_imu(t, acc, gyro, resample_to)
    return fuse_session(t, acc, gyro, *head, *hand, config=fuse_config_for(session.meta, config))


def offline_evaluate(
    engine: Any, session: Any, resample_to: float | None = None
) -> list[NDArray[np.float64]]:
    """Per out-of-view segment, the step graph's outputs (T_seg // 8, 9)."""
    return offline_poses(engine, offline_fused(session, resample_to))
