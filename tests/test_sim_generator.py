"""The session generator: determinism, labels, sensor model, FOV, pinches, bad parameters."""

from __future__ import annotations

import numpy as np
import pytest

from hoov_edge import geometry as geo
from hoov_edge.sim import (
    SimConfig,
    fov_spec,
    imu,
    pinch,
    sample_body,
    session_for_fov,
    simulate_session,
    target_grid,
)
from hoov_edge.sim.tasks import TASKS


@pytest.fixture(scope="module")
def s30():
    return simulate_session(4, SimConfig(duration=30.0))


def test_deterministic_per_seed() -> None:
    cfg = SimConfig(duration=6.0)
    a, b, c = simulate_session(9, cfg), simulate_session(9, cfg), simulate_session(10, cfg)
    np.testing.assert_array_equal(a.imu.acc, b.imu.acc)
    np.testing.assert_array_equal(a.hand.tracked, b.hand.tracked)
    np.testing.assert_array_equal(a.gt.wrist_pos, b.gt.wrist_pos)
    assert [lab.to_json() for lab in a.labels] == [lab.to_json() for lab in b.labels]
    assert a.meta["body"] != c.meta["body"]
    assert len(a.imu) != len(c.imu) or not np.array_equal(a.imu.acc, c.imu.acc)


def test_body_seed_shares_the_body() -> None:
    a = simulate_session(1, SimConfig(duration=3.0, body_seed=77))
    b = simulate_session(2, SimConfig(duration=3.0, body_seed=77))
    assert a.meta["body"] == b.meta["body"] and a.meta["body"]["id"] == "body-77"
    assert not np.array_equal(a.gt.wrist_pos[:100], b.gt.wrist_pos[:100])


def test_bodies_follow_the_anthropometric_model() -> None:
    hs = np.array([sample_body(i).height for i in range(400)])
    assert abs(hs.mean() - 1.72) < 0.015 and abs(hs.std() - 0.09) < 0.015
    assert hs.min() >= 1.5 and hs.max() <= 1.95
    b = sample_body(5)
    assert 0.176 < b.upper_arm / b.height < 0.196 and 0.138 < b.forearm / b.height < 0.154
    grid = target_grid(b)
    assert grid.shape == (17, 3) and np.all(grid[:, 0] > b.shoulder_half_width)  # all to the right
    assert abs(np.mean(grid[:, 1]) - b.shoulder_height) < 0.02  # centred at shoulder height


def test_streams_are_well_formed(s30) -> None:
    s = s30
    s.validate()
    assert np.all(np.diff(s.imu.t) >= 0) and np.all(np.diff(s.head.t) > 0)
    rate = (len(s.imu) - 1) / (s.gt.t[-1] - s.gt.t[0])
    assert abs(rate / 427.0 - 1) <= 0.026 and rate == pytest.approx(s.meta["device"]["odr_true_hz"], rel=1e-9)
    assert abs(len(s.head) / 30.0 - 72.0) < 2.0
    dev = s.meta["device"]
    np.testing.assert_array_equal(s.imu.acc, s.imu.raw_acc * dev["acc_sensitivity"])
    np.testing.assert_array_equal(s.imu.gyro, s.imu.raw_gyro * dev["gyro_sensitivity"])
    np.testing.assert_allclose(np.linalg.norm(s.gt.wrist_quat, axis=1), 1.0, atol=1e-12)
    # a device timestamp never differs from the true instant by more than jitter + one RTC tick
    assert np.abs(s.imu.t - s.gt.t).max() < 1e-4
    # pinch point (wrist + R (0,-0.15,0)) is further from the shoulder than the wrist when reaching
    tracked = s.hand.tracked.mean()
    assert 0.2 < tracked < 0.95


def test_every_task_appears_with_labels() -> None:
    for task in TASKS:
        s = simulate_session(31, SimConfig(duration=25.0, tasks=(task,)))
        kinds = {lab.kind for lab in s.labels}
        tasks = {lab.data["task"] for lab in s.labels if lab.kind == "task"}
        assert tasks == {task}, (task, tasks)
        assert "reach" in kinds
        if task in ("grab", "drop", "compound"):
            phases = [lab.data["phase"] for lab in s.labels if lab.kind == "pinch"]
            assert "grab" in phases and "release" in phases
        if task == "hold":
            holds = [lab for lab in s.labels if lab.kind == "hold"]
            assert holds and all(lab.t1 - lab.t0 <= 30.0 + 1e-6 for lab in holds)


def test_sensor_errors_match_the_model() -> None:
    cfg = SimConfig(duration=10.0, pinch_transients=False)
    s = simulate_session(12, cfg)
    ideal = simulate_session(12, SimConfig(duration=10.0, pinch_transients=False, ideal=True))
    dev = s.meta["device"]
    # the ideal and the real run share the motion; residual = bias + scale/cross + noise + quantisation
    n = min(len(s.imu), len(ideal.imu))
    assert len(s.imu) == len(ideal.imu)
    res = s.imu.gyro[:n] - ideal.imu.gyro[:n]
    bias = np.array(dev["gyro_bias0_rad_s"])
    assert np.all(np.abs(bias) <= np.radians(1.0))
    still = np.linalg.norm(ideal.imu.gyro[:n], axis=1) < 0.05
    assert still.sum() > 100
    np.testing.assert_allclose(np.median(res[still], axis=0), bias, atol=np.radians(0.15))
    sigma = np.std(np.diff(res[still], axis=0), axis=0) / np.sqrt(2)
    assert np.all(sigma < 3 * dev["gyro_noise_sigma_rad_s"] + imu.GYRO_SENS_2000)


def test_saturation_and_quantisation() -> None:
    rng = np.random.default_rng(0)
    dev = imu.sample_device(rng, sample_body(1))
    t = np.arange(100) / 427.0
    acc = np.zeros((100, 3))
    acc[:, 0] = np.linspace(-120.0, 120.0, 100)  # beyond +-8 g
    gyro = np.zeros((100, 3))
    gyro[:, 2] = np.linspace(-60.0, 60.0, 100)  # beyond 2000 dps (34.9 rad/s)
    a, g, ra, rg = imu.apply_errors(rng, t, acc, gyro, dev)
    assert ra.dtype == np.int16 and ra[:, 0].min() == -32768 and ra[:, 0].max() == 32767
    assert np.abs(a[:, 0]).max() <= 32768 * dev.acc_sens + 1e-9
    assert rg[:, 2].min() == -32768 and rg[:, 2].max() == 32767
    assert np.all(np.isfinite(a)) and np.all(np.isfinite(g))


def test_fov_versions_nest(s30) -> None:
    fr = {f: session_for_fov(s30, f).hand.tracked.mean() for f in (40, 90, 120, "full")}
    assert fr[40] < fr[90] < fr[120] < fr["full"]
    s90 = session_for_fov(s30, 90)
    assert s90.meta["fov"]["horizontal_deg"] == 90 and s30.meta["fov"]["horizontal_deg"] == 140


def test_pinch_transients_trigger_the_hoov_score() -> None:
    s = simulate_session(17, SimConfig(duration=40.0, tasks=("grab", "drop", "compound")))
    score = pinch.hoov_score(s.imu.acc)
    pinches = [lab for lab in s.labels if lab.kind == "pinch"]
    assert len(pinches) >= 6
    hits = [
        score[np.searchsorted(s.imu.t, p.t0) : np.searchsorted(s.imu.t, p.t0 + 0.06)].max() for p in pinches
    ]
    assert np.mean(np.array(hits) > pinch.HOOV_THRESHOLD) >= 0.75
    # without transients the same motion scores far lower at the pinch times
    quiet = simulate_session(
        17, SimConfig(duration=40.0, tasks=("grab", "drop", "compound"), pinch_transients=False)
    )
    qs = pinch.hoov_score(quiet.imu.acc)
    qhits = [
        qs[np.searchsorted(quiet.imu.t, p.t0) : np.searchsorted(quiet.imu.t, p.t0 + 0.06)].max()
        for p in pinches
    ]
    assert np.median(qhits) < 0.5 * np.median(hits)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"duration": 0.5}, "duration"),
        ({"duration": float("nan")}, "duration"),
        ({"tasks": ()}, "tasks"),
        ({"tasks": ("grab", "juggle")}, "unknown task"),
        ({"fov": 10}, "FOV"),
        ({"fov": "wide"}, "FOV"),
        ({"condition": "blind"}, "condition"),
        ({"visual_fraction": 1.5}, "visual_fraction"),
        ({"imu_rate": 5.0}, "imu_rate"),
    ],
)
def test_impossible_parameters_are_rejected(kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        simulate_session(1, SimConfig(**kwargs))


def test_negative_seed_rejected() -> None:
    with pytest.raises(ValueError, match="seed"):
        simulate_session(-1, SimConfig(duration=2.0))
    assert fov_spec("full").horizontal_deg > 120


def test_pinch_point_and_wrist_frame(s30) -> None:
    """The pinch point is 15 cm along the hand (-y of the wrist frame) and the wrist frame's y points
    back along the forearm towards the elbow."""
    from hoov_edge.sim import simulate_motion

    _, motion, _ = simulate_motion(4, SimConfig(duration=30.0))
    t = s30.gt.t[::500]
    k = motion.kinematics(t)
    fore = k.forearm.p - k.elbow
    fore /= np.linalg.norm(fore, axis=1, keepdims=True)
    y_fore = k.forearm.R[:, :, 1]
    np.testing.assert_allclose(np.sum(y_fore * -fore, axis=1), 1.0, atol=1e-9)
    pinch_pt = s30.gt.wrist_pos[::500] + geo.quat_rotate(s30.gt.wrist_quat[::500], [0.0, -0.15, 0.0])
    np.testing.assert_allclose(np.linalg.norm(pinch_pt - s30.gt.wrist_pos[::500], axis=1), 0.15, atol=1e-9)


def test_config_stored_in_meta_rebuilds_the_session() -> None:
    s = simulate_session(6, SimConfig(duration=3.0, tasks=("drop",), fov=120))
    again = simulate_session(s.meta["seed"], SimConfig.from_meta(s.meta["config"]))
    np.testing.assert_array_equal(s.imu.acc, again.imu.acc)
    np.testing.assert_array_equal(s.hand.tracked, again.hand.tracked)


def test_labels_cut_by_the_session_end_are_marked() -> None:
    s = simulate_session(2, SimConfig(duration=4.0))
    end = s.meta["duration_s"]
    assert all(lab.t0 < end for lab in s.labels)
    assert all(lab.data.get("clipped_at") == end for lab in s.labels if lab.t1 > end)


def test_shoulder_stays_in_its_chart_without_detours() -> None:
    from hoov_edge.sim import arm, simulate_motion

    for seed in (3, 8, 13):
        _, motion, _ = simulate_motion(seed, SimConfig(duration=60.0))
        tr = motion.tracks[0][1]
        phi = tr.q[:, arm.J["sh_x"] : arm.J["sh_z"] + 1]
        assert np.degrees(np.linalg.norm(phi, axis=1)).max() <= 150.0 + 1e-6
        q = geo.quat_from_rotvec(phi)
        step = np.linalg.norm(np.diff(phi, axis=0), axis=1)
        geod = geo.quat_angle(q[1:], q[:-1])
        assert np.all(step <= 1.5 * geod + np.radians(10))


def test_tracked_for_fov_needs_simulated_angles() -> None:
    from hoov_edge.data import ImuStream, Session
    from hoov_edge.sim import tracked_for_fov

    live = Session(imu=ImuStream(np.zeros(2), np.zeros((2, 3)), np.zeros((2, 3))))
    with pytest.raises(ValueError, match="not a simulated session"):
        tracked_for_fov(live, 90)


def test_pinch_band_moves_only_the_pinch_frequencies() -> None:
    """``SimConfig(pinch_hz=...)`` (sensitivity studies): the pinches ring in that band, the same draws
    otherwise (every other label and the IMU away from the transients equal); the default leaves the
    session's meta as it was; a band outside 1..1000 Hz or reversed is refused."""
    a = simulate_session(31, SimConfig(duration=20.0))
    b = simulate_session(31, SimConfig(duration=20.0, pinch_hz=(20.0, 40.0)))
    fa = [lab.data["freq"] for lab in a.labels if lab.kind == "pinch"]
    fb = [lab.data["freq"] for lab in b.labels if lab.kind == "pinch"]
    assert fa and all(30.0 <= f <= 80.0 for f in fa) and all(20.0 <= f <= 40.0 for f in fb)
    assert [(lab.kind, lab.t0) for lab in a.labels] == [(lab.kind, lab.t0) for lab in b.labels]
    np.testing.assert_array_equal(a.imu.gyro, b.imu.gyro)
    assert "pinch_hz" not in SimConfig().to_meta() and SimConfig(pinch_hz=(20, 40)).to_meta()["pinch_hz"] == [
        20.0,
        40.0,
    ]
    for bad in ((40.0, 20.0), (0.5, 10.0), (30.0, 3000.0)):
        with pytest.raises(ValueError, match="pinch_hz"):
            SimConfig(pinch_hz=bad).validate()
