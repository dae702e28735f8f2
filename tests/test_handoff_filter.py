"""The hand-off filter (``hoov_edge.fusion.handoff_filter``): its gains, what it does with a still and a
moving hand, and its refusals. The runtime twin is in ``test_runtime_pipeline.py``."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hoov_edge.fusion.features import S_LEN, X_DIM
from hoov_edge.fusion.handoff_filter import STEP, HandoffFilter, HandoffFilterConfig

RATE = 427.0


def _s_at(p: np.ndarray, v: np.ndarray, rate: float = 72.0) -> np.ndarray:
    """S rows of a hand moving at constant velocity ``v`` that reaches ``p`` at the last tracked frame."""
    s = np.zeros((S_LEN, 18))
    t = (np.arange(S_LEN) - (S_LEN - 1)) / rate
    s[:, 0:3] = p + t[:, None] * v
    return s


def _x(acc: np.ndarray) -> np.ndarray:
    x = np.zeros((acc.shape[0], X_DIM), np.float32)
    x[:, 0:3] = acc
    return x


def test_the_gains_start_on_the_imu_and_settle_on_the_network() -> None:
    hf = HandoffFilter()
    k = hf.gains[:, 0]  # the position's gain on the network's innovation
    assert k[:3].max() < 0.15  # at hand-off mostly the tracked pose and the IMU
    assert k[-1] > 1.5 * k[:8].max()  # later mostly the network, as the double integration ages
    assert abs(k[-1] - k[-2]) < 1e-9 and k[-1] < 1.0  # the table reaches the steady state


def test_a_still_hand_moves_from_the_tracked_pose_to_a_constant_network_output() -> None:
    hold = np.array([0.1, -0.2, 0.4])
    z = hold + np.array([0.06, 0.0, -0.08])  # the network says 10 cm elsewhere
    n = int(20 * RATE) // STEP
    x = _x(np.zeros((n * STEP, 3)))
    poses = np.zeros((n, 9))
    poses[:, :3] = z
    poses[:, 3:] = 0.5
    out = HandoffFilter().run(x, _s_at(hold, np.zeros(3)), poses)
    d = np.linalg.norm(out[:, :3] - hold, axis=1)
    assert d[0] < 0.15 * 0.1  # the first step takes a small part of the network's jump
    np.testing.assert_allclose(out[-1, :3], z, atol=1e-3)  # and ends on the network
    np.testing.assert_array_equal(out[:, 3:], poses[:, 3:])  # rotations are the network's


def test_a_moving_hand_follows_the_imu_where_the_network_is_off() -> None:
    """A hand leaving the view at 0.5 m/s and braking at 1 m/s^2; the network 5 cm off all along. In the
    first half second the filter is much closer to the truth than the network, and it never ends up worse
    than it by more than a little."""
    v0, a = np.array([0.5, 0.0, 0.1]), np.array([-1.0, 0.0, -0.2])
    n = int(3 * RATE) // STEP
    t = (np.arange(n * STEP) + 1) / RATE
    truth = v0 * t[:, None] + 0.5 * a * t[:, None] ** 2
    emit = truth[STEP - 1 :: STEP]
    poses = np.zeros((n, 9))
    poses[:, :3] = emit + np.array([0.05, 0.0, 0.0])
    out = HandoffFilter().run(_x(np.tile(a, (n * STEP, 1))), _s_at(np.zeros(3), v0), poses)
    err = np.linalg.norm(out[:, :3] - emit, axis=1)
    first = int(0.5 * RATE) // STEP
    assert err[:first].mean() < 0.6 * 0.05  # the network is 5 cm off
    assert err.max() < 0.05 + 1e-6


def test_streaming_steps_equal_run() -> None:
    rng = np.random.default_rng(3)
    n = 40
    x = _x(rng.normal(0, 2.0, (n * STEP, 3)))
    s = rng.normal(0, 0.2, (S_LEN, 18))
    poses = rng.normal(0, 0.3, (n, 9))
    hf = HandoffFilter()
    ref = hf.run(x, s, poses)
    hf.start(s)
    for j in range(n):
        np.testing.assert_array_equal(hf.step(x[STEP * j : STEP * j + STEP, 0:3], poses[j, :3]), ref[j, :3])


@pytest.mark.parametrize(
    "change",
    [{"acc_noise": 0.0}, {"net_error_tau": -1.0}, {"pos0": float("nan")}, {"v0_frames": 1}, {"v0_frames": 6}],
)
def test_bad_configurations_are_refused(change: dict) -> None:
    cfg = dataclasses.replace(HandoffFilterConfig(), **change)
    with pytest.raises(ValueError, match="hand-off filter"):
        HandoffFilter(cfg)
    with pytest.raises(ValueError, match="hand-off filter"):
        HandoffFilter(sample_rate=0.0)
