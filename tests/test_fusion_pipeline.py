"""Pipeline: streaming == batch sample for sample, hand-off features, mount calibration."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hoov_edge import geometry as g
from hoov_edge.bench.fusion import synthetic_head
from hoov_edge.fusion import features as F
from hoov_edge.fusion.mount import MountEstimator, estimate_mount
from hoov_edge.fusion.pipeline import FusionConfig, StreamingFusion, fuse_session, segment_features

FS = 427.0
GRAV = 9.80665
MOUNT = g.quat_normalize(np.array([0.8, 0.3, -0.4, 0.2]))  # strap rotation, IMU = wrist * mount


def synth_session(
    dur: float = 20.0, seed: int = 0, lost: tuple[float, float] = (9.0, 14.0), mount: np.ndarray = MOUNT
) -> dict:
    """Tiny synthetic session: wrist orientation from smooth rates, IMU = wrist * MOUNT with noise and a
    gyro bias, head from bench.synthetic_head, hand frames with the head frames, untracked in ``lost``."""
    rng = np.random.default_rng(seed)
    n = int(dur * FS)
    t = np.arange(n) / FS + 100.0  # host clock does not start at 0
    tt = t - t[0]
    w = np.stack(
        [1.5 * np.sin(2 * np.pi * 0.3 * tt), 1.2 * np.sin(2 * np.pi * 0.21 * tt + 1),
         1.0 * np.sin(2 * np.pi * 0.4 * tt + 2)], 1,
    )  # fmt: skip
    dq = g.quat_from_rotvec(w[:-1] / FS)
    qi = np.empty((n, 4))
    cur = g.quat_mul(g.quat_from_yaw(2.0), g.quat_from_rotvec([0.3, 0.0, -0.2]))
    qi[0] = cur
    for i in range(n - 1):
        cur = g.quat_mul(cur, dq[i])
        qi[i + 1] = cur
    qi = g.quat_normalize(qi)
    qw = g.quat_mul(qi, g.quat_conj(mount))
    bias = np.radians([0.4, -0.3, 0.5])
    gyro = np.vstack([bias[None], w[:-1] + bias]) + 0.0055 * rng.standard_normal((n, 3))
    a_lin = 0.8 * np.stack(
        [np.sin(2 * np.pi * 0.5 * tt), np.sin(2 * np.pi * 0.8 * tt), np.cos(2 * np.pi * 0.6 * tt)], 1
    )
    acc = g.quat_rotate(g.quat_conj(qi), a_lin + np.array([0.0, GRAV, 0.0])) + 0.016 * rng.standard_normal(
        (n, 3)
    )
    _, hf_t, hp, hq = synthetic_head(dur=dur + 0.5, seed=seed, drop=0.0)
    hf_t = hf_t + 100.0
    k = np.clip(np.searchsorted(t, hf_t), 1, n - 1)  # wrist orientation at the frame time (slerp)
    qw_f = g.slerp(qw[k - 1], qw[k], np.clip((hf_t - t[k - 1]) * FS, 0.0, 1.0))
    wq_f = g.quat_mul(g.quat_from_rotvec(rng.normal(0, math.radians(0.5), (len(k), 3))), qw_f)
    wp_f = hp + np.array([0.25, -0.45, -0.3]) + 0.1 * np.sin(hf_t - 100.0)[:, None]
    tracked = ~((hf_t - 100.0 >= lost[0]) & (hf_t - 100.0 < lost[1]))
    return dict(
        imu_t=t, acc=acc, gyro=gyro, head_t=hf_t, head_pos=hp, head_quat=hq,
        hand_t=hf_t, hand_pos=wp_f, hand_quat=wq_f, hand_tracked=tracked, q_wrist=qw,
    )  # fmt: skip


ARRAYS = ("ekf_quat", "wrist_quat", "mount_quat", "mount_calibrated", "head_pos", "head_quat", "head_flag",
          "hand_tracked", "n_hist", "pinch_score", "pinch_event")  # fmt: skip


def _batch(s: dict, cfg: FusionConfig):  # type: ignore[no-untyped-def]
    keys = ("imu_t", "acc", "gyro", "head_t", "head_pos", "head_quat", "hand_t", "hand_pos", "hand_quat")
    return fuse_session(*(s[k] for k in keys), s["hand_tracked"], cfg)


def test_streaming_replay_equals_batch_sample_for_sample() -> None:
    s = synth_session(dur=16.0, seed=1, lost=(8.0, 12.0))
    s["hand_quat"][40] = np.nan  # a corrupt hand frame: dropped and counted, in both forms
    cfg = FusionConfig()
    fused = _batch(s, cfg)
    lat = cfg.resample.latency
    rng = np.random.default_rng(7)
    # each headset message "arrives" at a random time inside [t_f, t_f + latency): pushed just before
    # the first IMU sample at or after that arrival time; head and hand of one message together
    arrive = s["head_t"] + rng.uniform(0.0, lat * 0.99, len(s["head_t"]))
    order = np.argsort(arrive, kind="stable")
    sf = StreamingFusion(cfg)
    out = {k: [] for k in ARRAYS}
    j = 0
    start = int(np.flatnonzero(~fused.hand_tracked & (np.arange(len(fused)) > 100))[0])
    end = min(start + 900, len(fused))
    xs = []
    for i, ti in enumerate(s["imu_t"]):
        while j < len(order) and arrive[order[j]] <= ti:
            f = order[j]
            sf.push_hand(s["hand_t"][f], s["hand_pos"][f], s["hand_quat"][f], s["hand_tracked"][f])
            sf.push_head(s["head_t"][f], s["head_pos"][f], s["head_quat"][f])
            j += 1
        r = sf.push_imu(ti, s["acc"][i], s["gyro"][i])
        for k, v in (
            ("ekf_quat", r.ekf_quat), ("wrist_quat", r.wrist_quat), ("mount_quat", sf.q_mount),
            ("mount_calibrated", sf.mount_calibrated), ("head_pos", r.head_pos), ("head_quat", r.head_quat),
            ("head_flag", r.head_flag), ("hand_tracked", r.hand_tracked), ("n_hist", len(sf.history)),
            ("pinch_score", r.pinch_score), ("pinch_event", r.pinch_event),
        ):  # fmt: skip
            out[k].append(v)
        if i == start:
            frame_s, s_s = sf.begin_out_of_view()
            xs.append(sf.current_x())
        elif start < i < end:
            assert r.x is not None
            xs.append(r.x)
        elif i == end:
            sf.end_out_of_view()
            assert r.x is not None  # the row of sample `end` was computed before ending
        else:
            assert r.x is None
    for k in ARRAYS:
        np.testing.assert_array_equal(np.asarray(out[k]), getattr(fused, k), err_msg=k)
    assert sf.stats["late_frames"] == 0
    assert fused.stats["hand_frames_dropped"] == 1 == sf.all_stats()["hand_frames_dropped"]
    frame_b, x_b, s_b = segment_features(fused, start, end)
    np.testing.assert_array_equal(frame_b.origin, frame_s.origin)
    np.testing.assert_array_equal(frame_b.q, frame_s.q)
    np.testing.assert_array_equal(s_b, s_s)
    np.testing.assert_array_equal(np.asarray(xs), x_b)
    assert x_b.shape == (end - start, F.X_DIM) and s_b.shape == (F.S_LEN, F.S_DIM)


def test_late_frames_are_counted() -> None:
    sf = StreamingFusion()
    for i in range(100):
        sf.push_imu(i / FS, [0.0, GRAV, 0.0], [0.0, 0.0, 0.0])
    sf.push_head(0.01, [0, 1.6, 0], [1, 0, 0, 0])  # long overdue
    assert sf.stats["late_frames"] == 1
    with pytest.raises(RuntimeError, match="tracked"):
        sf.begin_out_of_view()


@pytest.mark.parametrize("seed", [2, 3, 4, 5])
def test_mount_calibration_and_wrist_accuracy(seed: int) -> None:
    s = synth_session(dur=20.0, seed=seed)
    fused = _batch(s, FusionConfig())
    assert fused.mount_calibrated[-1]
    assert math.degrees(g.quat_angle(fused.mount_quat[-1], MOUNT)) < 1.5
    tt = fused.t - fused.t[0]
    err = np.degrees(g.quat_angle(fused.wrist_quat, s["q_wrist"]))
    tracked = (tt > 4.0) & (tt < 9.0)
    lost = (tt >= 9.0) & (tt < 14.0)  # out of view: gyro + gravity only, bias learnt while tracked
    assert np.sqrt(np.mean(err[tracked] ** 2)) < 1.2
    assert np.max(err[lost]) < 3.0
    # one reset when the first update meets the start-up attitude, then none: a hand measurement carried
    # forward with the corrections made while it was in flight re-applied them and bounced the attitude
    # (100-209 resets on these seeds)
    assert fused.stats["orientation_updates"] > 300 and 1 <= fused.stats["ekf_ori_resets"] <= 3


def test_uncalibrated_mount_falls_back_to_the_nominal_wearing() -> None:
    """Until the strap calibration completes, the wrist orientation uses the band's nominal mount (or an
    estimate near it) and the hand frames align only the heading: a band worn 20 deg rotated about the
    forearm reads within ~20 deg of the truth from the first frames on, not with the estimator's
    unchecked first guess and an unaligned heading (tens of degrees off)."""
    from hoov_edge.fusion.mount import NOMINAL_MOUNT, MountConfig

    m = g.quat_mul(g.quat_from_axis_angle(np.array([0.0, 1.0, 0.0]), math.radians(20.0)), NOMINAL_MOUNT)
    s = synth_session(dur=20.0, seed=2, mount=m)
    never = MountConfig(min_gap=2.0)  # a calibration that never completes (too little rotation)
    new = _batch(s, FusionConfig(mount=never))
    old = _batch(s, FusionConfig(mount=never, nominal_mount=None))
    tt = new.t - new.t[0]
    assert not new.mount_calibrated.any()
    err_new = np.degrees(g.quat_angle(new.wrist_quat, s["q_wrist"]))[tt > 1.0]
    err_old = np.degrees(g.quat_angle(old.wrist_quat, s["q_wrist"]))[tt > 1.0]
    assert np.percentile(err_new, 95) < 25.0 and np.median(err_old) > 40.0
    assert new.stats["heading_updates"] > 300 and new.stats["orientation_updates"] == 0
    assert old.stats["heading_updates"] == 0
    # with the default calibration it completes, finds the true mount and the wrist is as accurate as ever
    cal = _batch(s, FusionConfig())
    assert cal.mount_calibrated[-1] and math.degrees(g.quat_angle(cal.mount_quat[-1], m)) < 1.5
    lost = (tt >= 9.0) & (tt < 14.0)
    # (2.77 deg with the eigen solver's own pick of the early undetermined mount, 3.04 with the nominal's)
    assert np.max(np.degrees(g.quat_angle(cal.wrist_quat, s["q_wrist"]))[lost]) < 3.5


def test_heading_only_keeps_the_tilt() -> None:
    from hoov_edge.fusion.pipeline import _heading_only

    rng = np.random.default_rng(4)
    up = np.array([0.0, 1.0, 0.0])
    for _ in range(50):
        qm, qn = (tuple(g.quat_normalize(rng.normal(size=4))) for _ in range(2))
        out = np.array(_heading_only(qm, qn))
        # the tilt (world up seen in the body frame) is q_now's, and the change is a turn about world up
        assert np.allclose(g.quat_rotate(g.quat_conj(out), up), g.quat_rotate(g.quat_conj(np.array(qn)), up))
        d = g.quat_mul(out, g.quat_conj(np.array(qn)))
        assert abs(d[1]) < 1e-9 and abs(d[3]) < 1e-9
        # a measurement that differs from q_now only in heading is taken whole
        yaw = g.quat_from_axis_angle(up, float(rng.uniform(-3, 3)))
        qy = tuple(g.quat_mul(yaw, np.array(qn)))
        assert g.quat_angle(np.array(_heading_only(qy, qn)), np.array(qy)) < 1e-6


def test_mount_estimator_batch_equals_streaming_and_is_robust() -> None:
    rng = np.random.default_rng(4)
    qw = g.quat_normalize(rng.normal(size=(200, 4)))
    qi = g.quat_mul(g.quat_mul(g.quat_from_yaw(0.7), qw), MOUNT)  # unknown yaw offset between worlds
    qi = g.quat_mul(qi, g.quat_from_rotvec(rng.normal(0, 0.01, (200, 3))))
    qi[::17] = g.quat_normalize(rng.normal(size=(len(qi[::17]), 4)))  # 6 % outliers
    qm_b, cal = estimate_mount(qw, qi)
    est = MountEstimator()
    qm_s = np.array([est.update(tuple(a), tuple(b)) for a, b in zip(qw, qi, strict=True)])
    np.testing.assert_array_equal(qm_s, qm_b)
    assert cal[-1] and not cal[0]
    assert math.degrees(g.quat_angle(qm_b[-1], MOUNT)) < 1.5


def test_horn_eigen_solver_matches_lapack_and_uses_no_lapack(monkeypatch: pytest.MonkeyPatch) -> None:
    """The mount's 4x4 eigen solve is plain float arithmetic (the same bits on every machine; LAPACK's
    eigh differs between CPUs, which an early near-degenerate Horn matrix turned into different mounts and
    features): eigenvalues and eigenvector as accurate as eigh's, on random, near-degenerate, diagonal
    and badly scaled matrices, and the estimator never calls numpy.linalg."""
    from hoov_edge.fusion.mount import top_eigen_sym4

    rng = np.random.default_rng(11)
    for i in range(300):
        if i % 3 == 0:  # near-degenerate pairs of eigenvalues, as in a Horn matrix with few pairs
            q, _ = np.linalg.qr(rng.normal(size=(4, 4)))
            d = np.array([1.0, 1.0 + 1e-10, 2.0, 2.0 + 1e-13]) * rng.uniform(0.1, 10)
            a = q @ np.diag(d) @ q.T
            a = (a + a.T) / 2
        elif i % 3 == 1:
            a = np.diag(rng.normal(size=4)) * 10.0 ** rng.uniform(-8, 8)  # already diagonal
        else:
            a = rng.normal(size=(4, 4)) * 10.0 ** rng.uniform(-8, 8)
            a = a + a.T
        w, _ = np.linalg.eigh(a)
        (l1, l2), x = top_eigen_sym4(a.tolist())
        norm = np.linalg.norm(a)
        assert abs(l1 - w[3]) <= 1e-13 * norm and abs(l2 - w[2]) <= 1e-13 * norm
        assert abs(np.linalg.norm(x) - 1.0) < 1e-14
        assert np.linalg.norm(a @ np.array(x) - l1 * np.array(x)) <= 1e-13 * norm
    import hoov_edge.fusion.mount as mount_mod

    def no_lapack(*_: object) -> None:
        raise AssertionError("numpy.linalg on the fusion path")

    monkeypatch.setattr(mount_mod.np.linalg, "eigh", no_lapack)
    qw = g.quat_normalize(rng.normal(size=(60, 4)))
    qm, cal = estimate_mount(qw, g.quat_mul(qw, MOUNT), prior=None)
    assert cal[-1] and math.degrees(g.quat_angle(qm[-1], MOUNT)) < 1e-6
    qm, cal = estimate_mount(qw, g.quat_mul(qw, MOUNT))  # the tie-break prior hardly moves a determined one
    assert cal[-1] and math.degrees(g.quat_angle(qm[-1], MOUNT)) < 0.01


def test_an_undetermined_mount_is_the_one_nearest_the_prior_and_stable() -> None:
    """Turns about one wrist axis only (pronation) leave the turn about that axis undetermined: every
    eigen solver returns some member of that family, chosen by its rounding. With the tie-break prior
    (``MountConfig.prior_weight``) the estimate is the member nearest the nominal mount, and inputs that
    differ by rounding (1e-13) give the same estimate; it does not count as calibrated."""
    from hoov_edge.fusion.mount import NOMINAL_MOUNT

    axis = np.array([0.0, 1.0, 0.0])  # the forearm, wrist frame
    true = g.quat_mul(g.quat_from_axis_angle(axis, math.radians(20.0)), NOMINAL_MOUNT)  # strap turned 20 deg
    ang = np.radians(np.linspace(0.0, 300.0, 60))
    qw = g.quat_from_axis_angle(np.broadcast_to(axis, (60, 3)), ang)
    qi = g.quat_mul(qw, true)
    qm, cal = estimate_mount(qw, qi)
    assert not cal[-1]
    up_i = g.quat_rotate(g.quat_conj(true), axis)  # the pairs determine where the axis lands in the IMU frame
    assert np.allclose(g.quat_rotate(g.quat_conj(qm[-1]), axis), up_i, atol=1e-9)
    # ... and nothing else: the nominal mount fits too (the strap's 20 deg about the forearm is not seen), so
    # the estimate is the nominal (the eigen solver's own pick here: 97 deg from it)
    assert math.degrees(g.quat_angle(qm[-1], NOMINAL_MOUNT)) < 1e-6
    qm2, _ = estimate_mount(qw + 1e-13 * np.random.default_rng(5).normal(size=(60, 4)), qi)
    assert math.degrees(g.quat_angle(qm2[-1], qm[-1])) < 1e-6


def test_fuse_session_input_errors() -> None:
    s = synth_session(dur=2.0)
    with pytest.raises(ValueError, match="lengths"):
        fuse_session(s["imu_t"][:-1], s["acc"], s["gyro"], s["head_t"], s["head_pos"], s["head_quat"],
                     s["hand_t"], s["hand_pos"], s["hand_quat"], s["hand_tracked"])  # fmt: skip
    with pytest.raises(ValueError, match="shape"):
        fuse_session(s["imu_t"], s["acc"][:, :2], s["gyro"], s["head_t"], s["head_pos"], s["head_quat"],
                     s["hand_t"], s["hand_pos"], s["hand_quat"], s["hand_tracked"])  # fmt: skip
    fused = _batch(s, FusionConfig())
    with pytest.raises(ValueError, match="start"):
        segment_features(fused, 10, 5)
    with pytest.raises(ValueError, match="no head pose"):
        segment_features(fused, 0, 5)


def test_config_round_trip() -> None:
    cfg = FusionConfig(fixed_mount=(1.0, 0.0, 0.0, 0.0), orientation_sigma=0.05)
    assert FusionConfig.from_dict(cfg.to_dict()) == cfg


def test_bounded_history_gives_the_same_s() -> None:
    s = synth_session(dur=4.0, seed=3)
    runs = []
    for mh in (None, 6):
        sf = StreamingFusion(max_history=mh)
        for i in range(len(s["head_t"])):
            sf.push_head(s["head_t"][i], s["head_pos"][i], s["head_quat"][i])
            sf.push_hand(s["hand_t"][i], s["hand_pos"][i], s["hand_quat"][i], s["hand_tracked"][i])
        for i in range(len(s["imu_t"])):
            sf.push_imu(s["imu_t"][i], s["acc"][i], s["gyro"][i])
        runs.append((len(sf.history), sf.begin_out_of_view()[1]))
    assert runs[0][0] > 200 and runs[1][0] <= 12
    np.testing.assert_array_equal(runs[0][1], runs[1][1])
    with pytest.raises(ValueError, match="max_history"):
        StreamingFusion(max_history=2)


def test_the_rails_follow_the_stated_full_scale_and_keep_the_filter_state() -> None:
    """``set_imu_ranges`` before the first sample gives what a config with those rails gives; mid-stream
    it moves the rails and nothing else (the EKF's state carries over); unchanged scales are a no-op.
    ``imu_ranges_of`` / ``fuse_config_for`` read a session's meta and refuse a damaged value."""
    from hoov_edge.fusion.ekf import DEG, GRAVITY
    from hoov_edge.fusion.pipeline import fuse_config_for, imu_ranges_of

    s = synth_session(dur=6.0, seed=4)
    s["acc"] = np.clip(s["acc"] * 1.6, -1.02 * GRAVITY, 1.02 * GRAVITY)  # a +-1 g sensor at its rails
    cfg = FusionConfig().with_imu_ranges(1.0, 500.0)
    assert (cfg.ekf.acc_range, cfg.ekf.gyro_range) == (GRAVITY, 500.0 * DEG)
    assert FusionConfig().with_imu_ranges(8, 2000) == FusionConfig()  # the defaults, the same floats
    ref = _batch(s, cfg)
    assert ref.stats["ekf_acc_saturated"] > 100
    sf, sf_cfg = StreamingFusion(), StreamingFusion(cfg)
    assert sf.set_imu_ranges(1.0, 500.0) and not sf.set_imu_ranges(1.0, None)
    assert sf.config == cfg
    imu = list(zip(s["imu_t"], s["acc"], s["gyro"], strict=True))
    q = np.array([sf.push_imu(t, a, w).ekf_quat for t, a, w in imu])
    np.testing.assert_array_equal(q, np.array([sf_cfg.push_imu(t, a, w).ekf_quat for t, a, w in imu]))
    half = len(q) // 2
    sf2 = StreamingFusion()
    for i in range(half):
        sf2.push_imu(s["imu_t"][i], s["acc"][i], s["gyro"][i])
    before = sf2.ekf.state
    assert sf2.set_imu_ranges(1.0, 500.0)
    after = sf2.ekf.state
    assert (after.q, after.b, after.p, after.awl, after.stats) == (
        before.q,
        before.b,
        before.p,
        before.awl,
        before.stats,
    )
    assert sf2.ekf.config.acc_range == GRAVITY
    n0 = sf2.ekf.stats["acc_saturated"]
    for i in range(half, len(q)):
        sf2.push_imu(s["imu_t"][i], s["acc"][i], s["gyro"][i])
    assert sf2.ekf.stats["acc_saturated"] > n0
    meta = {"device": {"acc_full_scale_g": 4, "gyro_full_scale_dps": 1000}}
    assert imu_ranges_of(meta) == (4.0, 1000.0) and imu_ranges_of({}) == (None, None)
    assert fuse_config_for(meta).ekf.acc_range == 4 * GRAVITY
    assert fuse_config_for({"device": {}}) == FusionConfig()
    for bad in (-8, 0, float("nan"), "8", True):
        with pytest.raises(ValueError, match="acc_full_scale_g must be a positive number"):
            imu_ranges_of({"device": {"acc_full_scale_g": bad}})
