"""Features X / S, the hand-off frame, targets and the pinch point."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hoov_edge import geometry as g
from hoov_edge.fusion import features as F

finite = st.floats(-5.0, 5.0, allow_nan=False)
vec3 = st.lists(finite, min_size=3, max_size=3).map(np.array)
quat = (
    st.lists(st.floats(-1, 1), min_size=4, max_size=4)
    .filter(lambda v: np.linalg.norm(v) > 0.1)
    .map(lambda v: g.quat_normalize(np.array(v)))
)


def test_layout_constants() -> None:
    assert (F.X_DIM, F.S_DIM, F.S_LEN) == (21, 18, 5)
    assert isinstance(F.FEATURE_LAYOUT_VERSION, int)
    assert sum(s.stop - s.start for s in F.X_SLICES.values()) == F.X_DIM
    assert sum(s.stop - s.start for s in F.S_SLICES.values()) == F.S_DIM


@settings(max_examples=50, deadline=None)
@given(vec3, quat, vec3, quat)
def test_frame_round_trips(origin: np.ndarray, qh: np.ndarray, p: np.ndarray, q: np.ndarray) -> None:
    fr = F.handoff_frame(origin, qh)
    # yaw-only frame: its y axis is world up
    np.testing.assert_allclose(g.quat_rotate(fr.q, [0, 1, 0]), [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(fr.pos_to_world(fr.pos_to_local(p)), p, atol=1e-12)
    assert g.quat_angle(fr.quat_to_world(fr.quat_to_local(q)), q) < 1e-6
    fr2 = F.HandoffFrame.from_dict(fr.to_dict())
    np.testing.assert_array_equal(fr2.origin, fr.origin)
    np.testing.assert_allclose(fr2.q, fr.q, atol=0)
    enc = F.encode_target(fr, p, q)
    pos, qq = F.decode_pose(fr, enc)
    np.testing.assert_allclose(pos, p, atol=1e-12)
    assert g.quat_angle(qq, q) < 1e-6


def test_frame_bad_input() -> None:
    with pytest.raises(ValueError):
        F.HandoffFrame(origin=np.array([np.nan, 0, 0]), q=np.array([1.0, 0, 0, 0]))
    with pytest.raises(ValueError):
        F.HandoffFrame.from_dict({"origin": [0, 0, 0]})
    with pytest.raises(ValueError, match="last dimension"):
        F.handoff_frame([0, 0], [1, 0, 0, 0])


def _random_inputs(n: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    acc = rng.normal(0, 3, (n, 3)) + np.array([0, 9.8, 0])
    gyro = rng.normal(0, 1, (n, 3))
    hp = rng.normal(0, 0.3, (n, 3)) + np.array([0, 1.6, 0])
    hq = g.quat_normalize(rng.normal(size=(n, 4)))
    iq = g.quat_normalize(rng.normal(size=(n, 4)))
    wq = g.quat_normalize(rng.normal(size=(n, 4)))
    return [acc, gyro, hp, hq, iq, wq]


def test_build_x_matches_definition() -> None:
    acc, gyro, hp, hq, iq, wq = _random_inputs(50)
    fr = F.handoff_frame(hp[0] + 0.1, hq[0])
    x = F.build_x(fr, acc, gyro, hp, hq, iq, wq)
    assert x.shape == (50, 21) and x.dtype == np.float32
    ri = g.quat_to_matrix(iq)
    a_world = np.einsum("nij,nj->ni", ri, acc) - [0, F.GRAVITY, 0]
    np.testing.assert_allclose(x[:, F.X_SLICES["acc"]], fr.vec_to_local(a_world), atol=2e-5)
    np.testing.assert_allclose(
        x[:, F.X_SLICES["gyro"]], fr.vec_to_local(np.einsum("nij,nj->ni", ri, gyro)), atol=2e-5
    )
    np.testing.assert_allclose(x[:, F.X_SLICES["head_pos"]], fr.pos_to_local(hp), atol=2e-6)
    np.testing.assert_allclose(x[:, F.X_SLICES["head_rot"]], g.quat_to_6d(fr.quat_to_local(hq)), atol=2e-6)
    np.testing.assert_allclose(x[:, F.X_SLICES["wrist_rot"]], g.quat_to_6d(fr.quat_to_local(wq)), atol=2e-6)


@settings(max_examples=20, deadline=None)
@given(st.floats(-3.1, 3.1), vec3)
def test_x_and_s_heading_and_translation_invariant(yaw: float, shift: np.ndarray) -> None:
    """Rotating the whole world about up and translating it leaves X and S unchanged."""
    acc, gyro, hp, hq, iq, wq = _random_inputs(20, seed=1)
    wp = hp + np.array([0.3, -0.5, -0.2])
    y = g.quat_from_yaw(yaw)
    fr = F.handoff_frame(hp[0], hq[0])
    x0 = F.build_x(fr, acc, gyro, hp, hq, iq, wq)
    s0 = F.build_s(fr, wp[:5], wq[:5], hp[:5], hq[:5])
    hp2 = g.quat_rotate(y, hp) + shift
    hq2, iq2, wq2 = (g.quat_mul(y, v) for v in (hq, iq, wq))
    fr2 = F.handoff_frame(hp2[0], hq2[0])
    x1 = F.build_x(fr2, acc, gyro, hp2, hq2, iq2, wq2)
    s1 = F.build_s(fr2, g.quat_rotate(y, wp[:5]) + shift, wq2[:5], hp2[:5], hq2[:5])
    np.testing.assert_allclose(x1, x0, atol=5e-5)
    np.testing.assert_allclose(s1, s0, atol=5e-5)


def test_x_row_lanes_floats_equal_build_x() -> None:
    acc, gyro, hp, hq, iq, wq = _random_inputs(30, seed=2)
    fr = F.handoff_frame(hp[3], hq[3])
    x = F.build_x(fr, acc, gyro, hp, hq, iq, wq)
    o, rl = fr.lanes()
    for i in range(30):
        row = F.x_row_lanes(o, rl, *(tuple(float(v) for v in a[i]) for a in (acc, gyro, hp, hq, iq, wq)))
        np.testing.assert_array_equal(np.array(row, np.float32), x[i])


def test_build_s_padding_and_errors() -> None:
    _, _, hp, hq, _, wq = _random_inputs(8)
    fr = F.handoff_frame(hp[0], hq[0])
    s2 = F.build_s(fr, hp[:2], wq[:2], hp[:2], hq[:2])
    assert s2.shape == (5, 18)
    for i in range(4):
        np.testing.assert_array_equal(s2[i], s2[0])  # the oldest is repeated in front
    assert not np.array_equal(s2[4], s2[0])
    s8 = F.build_s(fr, hp, wq, hp, hq)
    np.testing.assert_array_equal(s8, F.build_s(fr, hp[3:], wq[3:], hp[3:], hq[3:]))
    with pytest.raises(ValueError, match="at least one"):
        F.build_s(fr, hp[:0], wq[:0], hp[:0], hq[:0])
    with pytest.raises(ValueError, match="inconsistent"):
        F.build_s(fr, hp[:3], wq[:2], hp[:3], hq[:3])
    with pytest.raises(ValueError, match="inconsistent"):
        F.build_x(fr, hp[:3], hp[:3], hp[:3], hq[:3], hq[:3], hq[:2])


def test_pinch_point() -> None:
    # wrist frame y along the forearm towards the shoulder: with identity orientation the pinch point
    # is 15 cm below along -y; rotated 90 deg about z, -y maps to +x
    np.testing.assert_allclose(F.pinch_point([0, 1, 0], [1, 0, 0, 0]), [0, 0.85, 0], atol=1e-12)
    q = g.quat_from_axis_angle([0, 0, 1], np.pi / 2)
    np.testing.assert_allclose(F.pinch_point([0, 1, 0], q), [0.15, 1.0, 0], atol=1e-12)
    np.testing.assert_allclose(
        F.pinch_point(np.zeros((2, 3)), np.tile(q, (2, 1)), (0, 0, 0.1))[1], [0, 0, 0.1]
    )
