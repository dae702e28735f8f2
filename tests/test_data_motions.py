"""Training motions (hoov_edge.sim.motions): continuous oscillations, random smooth trajectories and
in-hand rotations, with head poses, placements and other IMU rates; physically consistent IMU signals
(gyro = the rate of the ground-truth sensor rotation) and out-of-view intervals to train on."""

from __future__ import annotations

import numpy as np
import pytest

from hoov_edge import geometry as g
from hoov_edge.data.dataset import session_windows
from hoov_edge.sim import SimConfig, simulate_session
from hoov_edge.sim.motions import MOTIONS


def _rate_from_quats(t: np.ndarray, q: np.ndarray) -> np.ndarray:
    d = g.quat_mul(g.quat_conj(q[:-1]), q[1:])
    return 2.0 * np.arccos(np.clip(np.abs(d[:, 0]), 0, 1)) / np.diff(t)


@pytest.mark.parametrize("kind", [m for m in MOTIONS if m != "tasks"])
def test_motion_is_physical_and_leaves_the_view(kind: str) -> None:
    s = simulate_session(7, SimConfig(duration=30.0, motion=kind, ideal=True, imu_rate=300.0))
    assert s.labels == [] and s.meta["config"]["motion"] == kind
    assert abs(1.0 / np.median(np.diff(s.imu.t)) - 300.0) < 5.0
    # gyro magnitude = the rate of the ground-truth sensor rotation (ideal sensor)
    w_gt = _rate_from_quats(s.gt.t, s.gt.imu_quat)
    w_imu = 0.5 * (np.linalg.norm(s.imu.gyro[1:], axis=1) + np.linalg.norm(s.imu.gyro[:-1], axis=1))
    assert np.max(np.abs(w_gt - w_imu)) < 0.05 * max(1.0, float(np.max(w_imu)))
    assert np.mean(w_imu) > 0.2  # it does move
    # the head moves too (head poses)
    assert np.degrees(np.max(g.quat_angle(s.head.quat, s.head.quat[:1]))) > 10.0
    ws = session_windows(s, fov="90", source=kind)
    assert len(ws) >= 1  # there is something out of view to learn from


def test_in_hand_rotates_more_than_it_translates() -> None:
    a = simulate_session(3, SimConfig(duration=30.0, motion="in_hand", ideal=True))
    b = simulate_session(3, SimConfig(duration=30.0, motion="oscillation", ideal=True))

    def spread(s):  # type: ignore[no-untyped-def]
        return float(np.mean(np.linalg.norm(s.gt.imu_pos - s.gt.imu_pos.mean(0), axis=1)))

    rate_a = float(np.mean(np.linalg.norm(a.imu.gyro, axis=1)))
    assert rate_a > 0.5 and spread(a) < 0.5 * spread(b)


def test_held_turns_the_sensors_long_axis_in_place() -> None:
    """``held``: the sensor (and the tracked wrist frame) is the hand frame. Its long axis swings through
    tens of degrees, which a strapped band's forearm axis only does when the wrist moves, while the
    wrist moves less than in the oscillation."""
    a = simulate_session(3, SimConfig(duration=30.0, motion="held", ideal=True))
    b = simulate_session(3, SimConfig(duration=30.0, motion="in_hand", ideal=True))
    c = simulate_session(3, SimConfig(duration=30.0, motion="oscillation", ideal=True))

    def spread(s):  # type: ignore[no-untyped-def]
        return float(np.mean(np.linalg.norm(s.gt.wrist_pos - s.gt.wrist_pos.mean(0), axis=1)))

    def axis_swing(s):  # type: ignore[no-untyped-def]  # p95 angle of the wrist frame's y axis from its mean
        y = g.quat_to_matrix(s.gt.wrist_quat)[:, :, 1]
        m = y.mean(0) / np.linalg.norm(y.mean(0))
        return float(np.percentile(np.degrees(np.arccos(np.clip(y @ m, -1, 1))), 95))

    assert axis_swing(a) > 2.0 * axis_swing(b) and axis_swing(a) > 20.0
    assert spread(a) < 0.5 * spread(c)
    assert "hand frame" in a.meta["frames"]["wrist"] and "distal forearm" in b.meta["frames"]["wrist"]


def test_default_is_the_task_planner_and_bad_motion_is_refused() -> None:
    assert "motion" not in SimConfig().to_meta()
    with pytest.raises(ValueError, match="motion"):
        SimConfig(motion="dance").validate()
    s1 = simulate_session(4, SimConfig(duration=10.0, motion="smooth"))
    s2 = simulate_session(4, SimConfig(duration=10.0, motion="smooth"))
    assert np.array_equal(s1.imu.acc, s2.imu.acc)  # deterministic in the seed
