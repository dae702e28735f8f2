"""Physical consistency of the simulator: the IMU signals are the exact derivatives of the motion."""

from __future__ import annotations

import numpy as np
import pytest

from hoov_edge import geometry as geo
from hoov_edge.sim import SimConfig, arm, imu, simulate_motion, simulate_session
from hoov_edge.sim.body import sample_body
from hoov_edge.sim.headset import HAND_CENTRE, fov_spec, hand_angles, tracked_for_fov

G_UP = np.array([0.0, imu.G, 0.0])
CFG = SimConfig(duration=12.0, ideal=True, pinch_transients=False)


@pytest.fixture(scope="module")
def ideal_session():
    return simulate_session(5, CFG)


def _integrate_gyro(t, w, q0):
    """Quaternion integration with the trapezoidal rate and a coning correction (3rd order)."""
    q = np.array(q0, dtype=float)
    out = [q]
    for k in range(len(t) - 1):
        dt = t[k + 1] - t[k]
        rv = 0.5 * (w[k] + w[k + 1]) * dt + np.cross(w[k], w[k + 1]) * dt * dt / 12.0
        q = geo.quat_mul(q, geo.quat_from_rotvec(rv))
        out.append(q)
    return np.array(out)


def test_noise_free_gyro_integrates_to_ground_truth_orientation(ideal_session):
    s = ideal_session
    n = int(np.searchsorted(s.imu.t, 10.0))
    q = _integrate_gyro(s.imu.t[: n + 1], s.imu.gyro[: n + 1], s.gt.imu_quat[0])
    err = np.degrees(geo.quat_angle(q, s.gt.imu_quat[: n + 1]))
    assert np.abs(s.imu.gyro).max() > 2.0  # the arm really moved (rad/s)
    assert err.max() < 0.1, f"gyro integration drifted {err.max():.4f} deg in 10 s"
    # integrating the same rates with a wrong sign convention must fail the same check
    bad = _integrate_gyro(s.imu.t[: n + 1], -s.imu.gyro[: n + 1], s.gt.imu_quat[0])
    assert np.degrees(geo.quat_angle(bad[-1], s.gt.imu_quat[n])) > 1.0


@pytest.mark.parametrize("t0", [0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5, 9.5])
def test_noise_free_specific_force_double_integrates_to_position(ideal_session, t0):
    s = ideal_session
    _, motion, _ = simulate_motion(5, CFG)
    t = s.imu.t
    i0, i1 = int(np.searchsorted(t, t0)), int(np.searchsorted(t, t0 + 1.0))
    kin = motion.kinematics(t[i0 : i0 + 1])
    r = np.array(s.meta["device"]["mount_offset_forearm_m"])
    v0 = kin.forearm.v[0] + np.cross(kin.forearm.w[0], kin.forearm.R[0] @ r)
    Rs = geo.quat_to_matrix(s.gt.imu_quat[i0 : i1 + 1])
    aw = np.einsum("nij,nj->ni", Rs, s.imu.acc[i0 : i1 + 1]) - G_UP  # world accel = R f + g
    dt = np.diff(t[i0 : i1 + 1])[:, None]
    v = np.vstack([v0, v0 + np.cumsum(0.5 * (aw[1:] + aw[:-1]) * dt, axis=0)])
    dp = 0.5 * (v[1:] + v[:-1]) * dt - (aw[1:] - aw[:-1]) * dt**2 / 12.0
    p = s.gt.imu_pos[i0] + np.vstack([np.zeros(3), np.cumsum(dp, axis=0)])
    err = np.linalg.norm(p - s.gt.imu_pos[i0 : i1 + 1], axis=1)
    assert err.max() < 1e-3, f"position error {err.max() * 1e3:.3f} mm after 1 s"
    # without the gravity term the same integration is off by metres
    aw_bad = aw + G_UP
    assert 0.5 * imu.G * 1.0**2 > 1.0 and np.abs(aw_bad - aw).max() > 9.0


@pytest.mark.parametrize("kind", ["oscillation", "smooth", "in_hand", "held"])
def test_training_motion_imu_is_consistent_with_ground_truth(kind: str) -> None:
    """The training motions' noise-free IMU against their ground truth, full vectors (the magnitude-only
    check is in test_data_motions.py): integrated gyro = gt.imu_quat, specific force = R^T (a - g) with
    ``a`` the finite-difference acceleration of gt.imu_pos's motion, a constant strap mount, no clipping."""
    cfg = SimConfig(duration=8.0, motion=kind, ideal=True)
    s = simulate_session(2, cfg)
    assert s.gt is not None and s.gt.imu_quat is not None and s.gt.imu_pos is not None
    q = _integrate_gyro(s.imu.t, s.imu.gyro, s.gt.imu_quat[0])
    err = np.degrees(geo.quat_angle(q, s.gt.imu_quat))
    assert np.degrees(np.abs(s.imu.gyro).max()) > 50.0  # it rotates
    assert err.max() < 0.1, f"{kind}: gyro integration drifted {err.max():.4f} deg in 8 s"
    _, motion, _ = simulate_motion(2, cfg)
    r = np.array(s.meta["device"]["mount_offset_forearm_m"])
    idx = np.linspace(50, len(s.imu.t) - 50, 200).astype(int)
    t, h = s.gt.t[idx], 1e-4

    def pos(tt: np.ndarray) -> np.ndarray:
        k = motion.kinematics(tt)
        f = k.wrist if kind == "held" else k.forearm  # a held sensor is rigid with the hand
        return f.p + np.einsum("nij,j->ni", f.R, r)

    np.testing.assert_allclose(pos(t), s.gt.imu_pos[idx], atol=1e-9)
    a = (pos(t + h) - 2 * pos(t) + pos(t - h)) / h**2
    f = np.einsum("nji,nj->ni", geo.quat_to_matrix(s.gt.imu_quat[idx]), a + G_UP)
    np.testing.assert_allclose(s.imu.acc[idx], f, atol=0.05)
    mount = geo.quat_mul(geo.quat_conj(s.gt.wrist_quat), s.gt.imu_quat)
    m_meta = np.asarray(s.meta["device"]["mount_quat_forearm"], dtype=np.float64)
    assert np.degrees(geo.quat_angle(mount, np.broadcast_to(m_meta, mount.shape))).max() < 1e-4
    assert np.abs(s.imu.acc).max() < 0.9 * 8 * imu.G and np.abs(s.imu.gyro).max() < np.radians(0.9 * 2000)


def test_kinematic_derivatives_match_finite_differences():
    body = sample_body(3)
    rng = np.random.default_rng(0)
    k, d = 6, len(arm.JOINTS)
    tr = arm.Track(
        np.linspace(0, 3, k), rng.normal(0, 0.5, (k, d)), rng.normal(0, 1, (k, d)), rng.uniform(0, 2, k - 1)
    )
    motion = arm.Motion(body, [(slice(0, d), tr)])
    t = np.linspace(0.1, 2.9, 50)
    h = 1e-5
    k0, kp, km = motion.kinematics(t), motion.kinematics(t + h), motion.kinematics(t - h)
    for name in ("wrist", "forearm", "head"):
        f0, fp, fm = getattr(k0, name), getattr(kp, name), getattr(km, name)
        np.testing.assert_allclose((fp.p - fm.p) / (2 * h), f0.v, atol=1e-6)
        np.testing.assert_allclose((fp.p - 2 * f0.p + fm.p) / h**2, f0.a, atol=5e-3 * np.abs(f0.a).max())
        W = ((fp.R - fm.R) / (2 * h)) @ np.transpose(f0.R, (0, 2, 1))
        np.testing.assert_allclose(np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], 1), f0.w, atol=1e-6)
        np.testing.assert_allclose((fp.w - fm.w) / (2 * h), f0.al, atol=1e-5 * np.abs(f0.al).max())


def test_still_imu_reads_plus_g_on_its_up_axis():
    body = sample_body(11)
    rng = np.random.default_rng(1)
    dev = imu.sample_device(rng, body, ideal=True)
    for trial in range(5):
        q0 = np.zeros(len(arm.JOINTS))
        vals, _ = arm.solve_arm(
            body, q0[:3], arm.ArmPose(np.array([0.3, 1.1 + 0.1 * trial, -0.3]), pronation=0.3 * trial)
        )
        q0[arm.ARM] = vals
        tr = arm.Track(np.array([0.0, 5.0]), np.stack([q0, q0]), np.zeros((2, len(q0))))
        kin = arm.Motion(body, [(slice(0, len(q0)), tr)]).kinematics(np.linspace(0, 5, 20))
        ideal = imu.ideal_signals(kin.forearm, dev)
        Rs = geo.quat_to_matrix(ideal.quat)
        np.testing.assert_allclose(np.einsum("nij,nj->ni", Rs, ideal.acc), np.tile(G_UP, (20, 1)), atol=1e-9)
        np.testing.assert_allclose(np.linalg.norm(ideal.acc, axis=1), imu.G, atol=1e-9)
        np.testing.assert_allclose(ideal.gyro, 0.0, atol=1e-12)
        # in the wrist frame (hand rigid on the forearm here): R_wrist^T (0, +g, 0)
        Rw = kin.wrist.R
        f_wrist = np.einsum("nji,nj->ni", Rw, np.einsum("nij,nj->ni", Rs, ideal.acc))
        np.testing.assert_allclose(f_wrist, np.einsum("nji,j->ni", Rw, G_UP), atol=1e-9)


def test_sensor_axes_level_forearm_palm_down():
    """Forearm forward and level, palm down: the sensor's z (out of the back of the wrist) is up."""
    body = sample_body(2)
    q0 = np.zeros(len(arm.JOINTS))
    target = np.array([body.shoulder_half_width, body.shoulder_height - body.upper_arm, -body.forearm])
    vals, _ = arm.solve_arm(body, q0[:3], arm.ArmPose(target, swivel=0.0, pronation=np.radians(90)))
    q0[arm.ARM] = vals
    kin = arm.forward(body, np.zeros(1), q0[None], np.zeros((1, len(q0))), np.zeros((1, len(q0))))
    dev = imu.sample_device(np.random.default_rng(0), body, ideal=True)
    dev.mount_quat = geo.matrix_to_quat(np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]))
    ideal = imu.ideal_signals(kin.forearm, dev)
    # sensor z within ~18 deg of up (the IK's humeral rotation tilts the palm a little)
    assert ideal.acc[0][2] > 0.95 * imu.G
    # the wrist frame's z (through the palm) points down there
    assert kin.wrist.R[0][:, 2] @ np.array([0.0, -1.0, 0.0]) > 0.95


def test_handoff_happens_where_the_fov_says():
    s = simulate_session(8, SimConfig(duration=20.0, ideal=True))
    h = s.hand
    # ideal headset: no latency, so the stored angles are those of the true wrist at the frame times
    centre = h.pos + geo.quat_rotate(h.quat, np.broadcast_to(HAND_CENTRE, h.pos.shape))
    az, el, _ = hand_angles(s.head.pos, s.head.quat, centre)
    np.testing.assert_allclose(az, h.azimuth, atol=1e-9)
    np.testing.assert_allclose(el, h.elevation, atol=1e-9)
    for fov in ("full", 120, 90, 60):
        spec = fov_spec(fov)
        tr = tracked_for_fov(s, fov)
        a, e = np.degrees(az), np.degrees(el)
        inside = (np.abs(a) <= spec.horizontal_deg / 2) & (e <= spec.up_deg) & (e >= -spec.down_deg)
        assert not np.any(tr & ~inside), f"tracked outside the {fov} FOV"
        deep = (np.abs(a) < spec.horizontal_deg / 2 - spec.edge_deg) & (e < spec.up_deg - spec.edge_deg)
        deep &= e > -spec.down_deg + spec.edge_deg
        # deep inside for longer than the re-acquisition time -> tracked
        run = np.convolve(deep.astype(int), np.ones(8, int), mode="full")[: len(deep)] == 8
        assert np.all(tr[run]), f"hand deep inside the {fov} FOV was not tracked"
        assert tr.any() and (~tr).any()
    np.testing.assert_array_equal(tracked_for_fov(s, s.meta["fov"]["horizontal_deg"]), h.tracked)
    t90, t120, tfull = (tracked_for_fov(s, f) for f in (90, 120, "full"))
    assert np.all(t90 <= t120) and np.all(t120 <= tfull)
    assert t90.sum() < tfull.sum()
