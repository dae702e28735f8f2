"""Property and convention tests for hoov_edge.geometry."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from hoov_edge import geometry as g

finite = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)
vec4 = arrays(np.float64, (4,), elements=finite).filter(lambda q: np.linalg.norm(q) > 1e-3)
vec3 = arrays(np.float64, (3,), elements=finite)


def random_quats(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return g.quat_normalize(rng.normal(size=(n, 4)))


def test_known_roll_matches_reference_convention() -> None:
    # +30 deg about x -> (0.9659, 0.2588, 0, 0) (the convention every reference filter shares)
    q = g.quat_from_axis_angle([1.0, 0.0, 0.0], np.deg2rad(30.0))
    np.testing.assert_allclose(q, [0.96592583, 0.25881905, 0.0, 0.0], atol=1e-8)
    # body y axis rotated 30 deg about x points up and towards +z
    np.testing.assert_allclose(g.quat_rotate(q, [0.0, 1.0, 0.0]), [0.0, np.cos(np.pi / 6), np.sin(np.pi / 6)])


@given(vec4, vec3)
def test_rotate_matches_matrix(q: np.ndarray, v: np.ndarray) -> None:
    np.testing.assert_allclose(g.quat_rotate(g.quat_normalize(q), v), g.quat_to_matrix(q) @ v, atol=1e-9)


@given(vec4)
def test_matrix_round_trip_and_orthonormality(q: np.ndarray) -> None:
    m = g.quat_to_matrix(q)
    np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(m) == pytest.approx(1.0, abs=1e-12)
    q2 = g.matrix_to_quat(m)
    assert g.quat_angle(q, q2) < 1e-6
    assert q2[0] >= 0.0


@given(vec4)
def test_double_cover(q: np.ndarray) -> None:
    np.testing.assert_allclose(g.quat_to_matrix(q), g.quat_to_matrix(-q), atol=1e-12)
    assert g.quat_angle(q, -q) < 1e-6
    np.testing.assert_allclose(g.quat_to_6d(q), g.quat_to_6d(-q), atol=1e-12)


def test_sixd_round_trip_batch() -> None:
    q = random_quats(1000)
    d6 = g.quat_to_6d(q)
    assert d6.shape == (1000, 6)
    assert np.all(g.quat_angle(q, g.sixd_to_quat(d6)) < 1e-6)
    # 6D layout: first two columns
    m = g.quat_to_matrix(q)
    np.testing.assert_allclose(d6[:, :3], m[:, :, 0])
    np.testing.assert_allclose(d6[:, 3:], m[:, :, 1])


def test_gram_schmidt_repairs_noisy_6d() -> None:
    rng = np.random.default_rng(1)
    q = random_quats(500, seed=2)
    noisy = g.quat_to_6d(q) + 0.01 * rng.normal(size=(500, 6))
    m = g.sixd_to_matrix(noisy)
    np.testing.assert_allclose(
        np.einsum("nij,nkj->nik", m, m), np.broadcast_to(np.eye(3), m.shape), atol=1e-12
    )
    np.testing.assert_allclose(np.linalg.det(m), 1.0, atol=1e-12)
    assert np.max(np.rad2deg(g.quat_angle(q, g.matrix_to_quat(m)))) < 3.0


@given(vec3)
def test_rotvec_round_trip(rv: np.ndarray) -> None:
    # keep the angle inside (0, pi) where the rotation vector is unique
    n = np.linalg.norm(rv)
    if n > 3.1:
        rv = rv / n * 3.1
    np.testing.assert_allclose(g.quat_to_rotvec(g.quat_from_rotvec(rv)), rv, atol=1e-8)


def test_rotvec_tiny_angles_are_exact() -> None:
    rv = np.array([1e-9, -2e-9, 3e-10])
    q = g.quat_from_rotvec(rv)
    np.testing.assert_allclose(q, [1.0, 5e-10, -1e-9, 1.5e-10], atol=1e-15)
    np.testing.assert_allclose(g.quat_to_rotvec(q), rv, atol=1e-15)


def test_mul_composes_rotations() -> None:
    a, b = random_quats(2, seed=3)
    v = np.array([0.3, -1.2, 0.5])
    np.testing.assert_allclose(g.quat_rotate(g.quat_mul(a, b), v), g.quat_rotate(a, g.quat_rotate(b, v)))
    np.testing.assert_allclose(g.quat_mul(a, g.quat_conj(a)), [1.0, 0.0, 0.0, 0.0], atol=1e-12)


def test_slerp_endpoints_midpoint_and_short_arc() -> None:
    q0 = g.quat_from_axis_angle([0, 0, 1], 0.0)
    q1 = g.quat_from_axis_angle([0, 0, 1], np.deg2rad(90.0))
    np.testing.assert_allclose(g.slerp(q0, q1, 0.0), q0, atol=1e-12)
    np.testing.assert_allclose(g.slerp(q0, q1, 1.0), q1, atol=1e-12)
    mid = g.slerp(q0, q1, 0.5)
    assert np.rad2deg(g.quat_angle(mid, q0)) == pytest.approx(45.0, abs=1e-9)
    # -q1 is the same rotation: slerp must take the short arc anyway
    assert np.rad2deg(g.quat_angle(g.slerp(q0, -q1, 0.5), q0)) == pytest.approx(45.0, abs=1e-9)
    ts = np.linspace(0.0, 1.0, 11)
    path = g.slerp(np.broadcast_to(q0, (11, 4)), np.broadcast_to(q1, (11, 4)), ts)
    np.testing.assert_allclose(np.rad2deg(g.quat_angle(path, q0)), 90.0 * ts, atol=1e-9)


def test_quat_angle_is_the_paper_mad() -> None:
    q = random_quats(100, seed=4)
    r = g.quat_from_rotvec(np.random.default_rng(5).normal(size=(100, 3)) * 0.5)
    ang = g.quat_angle(q, g.quat_mul(q, r))
    np.testing.assert_allclose(ang, np.linalg.norm(g.quat_to_rotvec(r), axis=-1), atol=1e-7)


def test_heading_is_yaw_about_y_and_invariant_to_pitch() -> None:
    yaw = np.deg2rad(np.array([-170.0, -45.0, 0.0, 30.0, 120.0]))
    pitch = g.quat_from_axis_angle([1.0, 0.0, 0.0], np.deg2rad(25.0))
    q = g.quat_mul(g.quat_from_yaw(yaw), np.broadcast_to(pitch, (5, 4)))
    np.testing.assert_allclose(g.yaw_of_quat(q), yaw, atol=1e-9)
    h = g.heading_quat(q)
    np.testing.assert_allclose(g.quat_angle(h, g.quat_from_yaw(yaw)), 0.0, atol=1e-7)
    # heading frame keeps up as up
    np.testing.assert_allclose(g.quat_rotate(h, np.broadcast_to(g.UP, (5, 3))), np.broadcast_to(g.UP, (5, 3)))


def test_quat_from_vectors_including_antiparallel() -> None:
    u = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [0.3, 0.4, 0.5]])
    v = np.array([[0, 1.0, 0], [0, -1.0, 0], [0, 0, 1.0], [-0.3, -0.4, -0.5]])
    q = g.quat_from_vectors(u, v)
    out = g.quat_rotate(q, u / np.linalg.norm(u, axis=-1, keepdims=True))
    np.testing.assert_allclose(out, v / np.linalg.norm(v, axis=-1, keepdims=True), atol=1e-9)


def test_zero_and_nonfinite_quaternions_do_not_produce_nan() -> None:
    q = g.quat_normalize(np.array([[0.0, 0, 0, 0], [np.nan, 0, 0, 0], [2.0, 0, 0, 0]]))
    assert np.all(np.isfinite(q))
    np.testing.assert_allclose(q, [[1, 0, 0, 0], [1, 0, 0, 0], [1, 0, 0, 0]])


@settings(max_examples=50)
@given(arrays(np.float64, (3, 4), elements=finite).filter(lambda a: np.all(np.linalg.norm(a, axis=1) > 1e-3)))
def test_batch_equals_elementwise(qs: np.ndarray) -> None:
    batch = g.quat_to_6d(qs)
    single = np.stack([g.quat_to_6d(q) for q in qs])
    np.testing.assert_allclose(batch, single, atol=1e-14)
