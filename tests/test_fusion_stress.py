"""The inclination update under fast motion and saturation: simulated stress (exact ground truth) and a
clipped real BROAD trial. Each threshold here fails for the gated filter this update replaced."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from hoov_edge import geometry as g
from hoov_edge.cli import main
from hoov_edge.fusion import broad
from hoov_edge.fusion.ekf import GRAVITY, EKFConfig, run_batch
from hoov_edge.fusion.orient_eval import stress_eval
from hoov_edge.sim import stress as S

TRIAL15 = Path(__file__).resolve().parents[1] / "data" / "broad" / "15_undisturbed_fast_translation_A.npz"


def test_stress_signals_are_the_derivatives_of_the_pose() -> None:
    rng = np.random.default_rng(3)
    pos, ang, labels = S._plan(rng, S.StressConfig(kind="mixed", duration=40.0))
    assert labels and all(lab.kind == "stress" for lab in labels)
    t = np.linspace(2.0, 38.0, 400001)
    rm, w, f = S.stress_kinematics(pos, ang, np.eye(3), t)
    dt = t[1] - t[0]
    dr = (rm[2:] - rm[:-2]) / (2 * dt)
    wm = np.einsum("nji,njk->nik", rm[1:-1], dr)  # R^T dR/dt = [w]x
    w_num = np.stack([wm[:, 2, 1], wm[:, 0, 2], wm[:, 1, 0]], axis=1)
    assert np.max(np.abs(w_num - w[1:-1])) < 1e-3 * max(1.0, float(np.max(np.abs(w))))
    # specific force = R^T (p'' - g): recover p'' and compare with the numeric second derivative of p
    p = np.stack([c.eval(t)[0] for c in pos], axis=1)
    acc_w = np.einsum("nij,nj->ni", rm, f) + np.array([0.0, -GRAVITY, 0.0])
    a_num = (p[2:] - 2 * p[1:-1] + p[:-2]) / (dt * dt)
    assert np.max(np.abs(a_num - acc_w[1:-1])) < 0.5  # m/s^2 (finite-difference error at 100+ m/s^2)


def test_stress_sessions_saturate_and_are_deterministic() -> None:
    a = S.simulate_stress(5, S.StressConfig(kind="shake", duration=30.0))
    b = S.simulate_stress(5, S.StressConfig(kind="shake", duration=30.0))
    np.testing.assert_array_equal(a.imu.acc, b.imu.acc)
    assert a.meta["peak_true"]["acc_m_s2"] > 8 * GRAVITY  # beyond the +-8 g full scale ...
    assert np.max(np.abs(a.imu.acc)) <= 8 * GRAVITY  # ... so the sensor clips
    assert a.meta["clipped_samples"]["acc"] > 0
    f = S.simulate_stress(2, S.StressConfig(kind="flick", duration=30.0))
    assert f.meta["peak_true"]["gyro_dps"] > 1500.0
    with pytest.raises(ValueError, match="unknown stress kind"):
        S.simulate_stress(0, S.StressConfig(kind="juggle"))


def test_ekf_on_stress_stays_bounded_and_recovers() -> None:
    rows = stress_eval([100], ("reach", "shake", "flick"), duration=40.0)
    for r in rows:
        assert r["finite"], r
        assert r["p99_motion_deg"] < 6.0, r
        # at rest after a bout: within 1.5 deg of what the accelerometer itself allows (its offset)
        assert r["max_after_deg"] < r["acc_floor_deg"] + 1.5, r


def test_long_shaking_does_not_diverge() -> None:
    """Five minutes of shaking with clipping: every minute, the error at rest (4 s after a bout) is back
    at the accelerometer floor, and the per-minute mean stays bounded (no growth through the session)."""
    s = S.simulate_stress(100, S.StressConfig(kind="shake", duration=300.0))
    assert s.meta["clipped_samples"]["acc"] > 1000
    q = run_batch(s.imu.t, s.imu.gyro, s.imu.acc).quat[0]
    assert np.all(np.isfinite(q))
    e = g.quat_canonical(g.quat_mul(s.gt.imu_quat, g.quat_conj(q)))
    incl = np.degrees(2.0 * np.arccos(np.clip(np.sqrt(e[:, 0] ** 2 + e[:, 2] ** 2), 0.0, 1.0)))
    t = s.imu.t
    _, rest = S.motion_masks(s, 4.0)
    up = g.quat_rotate(g.quat_conj(s.gt.imu_quat[rest]), np.array([0.0, 1.0, 0.0]))
    an = s.imu.acc[rest] / np.linalg.norm(s.imu.acc[rest], axis=1, keepdims=True)
    floor = float(np.median(np.degrees(np.arccos(np.clip(np.sum(up * an, axis=1), -1.0, 1.0)))))
    for a in range(0, 300, 60):
        m = (t >= a) & (t < a + 60)
        assert incl[m].mean() < 4.0, a
        assert incl[m & rest].max() < floor + 0.5, a


@pytest.mark.skipif(not TRIAL15.exists(), reason="BROAD data missing")
def test_clipped_fast_translation_keeps_inclination() -> None:
    """Trial 15 clipped to +-3 g (852 clipped samples): the gated filter reached 2.55 deg RMS here, and
    leaving the clipped samples out of the gravity low-pass 0.86 (worst 10 s 1.68)."""
    t, gyro, acc, gt, mask = broad.read_broad(TRIAL15)
    rng = 3.0 * GRAVITY
    cfg = EKFConfig(acc_range=rng)
    q = run_batch(t, gyro, np.clip(acc, -rng, rng), cfg).quat[0]
    e = broad.orientation_errors(q, gt, mask, t)
    assert e.inclination_rms_deg < 0.75
    assert e.worst_window_inclination_deg < 1.2
    # and unclipped, the worst 10 s stays at the RMS level (no slow divergence through the trial)
    e0 = broad.orientation_errors(run_batch(t, gyro, acc).quat[0], gt, mask, t)
    assert e0.inclination_rms_deg < 0.6 and e0.worst_window_inclination_deg < 1.0


def test_a_large_tilt_error_is_corrected_at_rest() -> None:
    """Bounded recovery: start 40 deg off (a wrong first sample), then rest: the tilt converges."""
    n = 427 * 6
    t = np.arange(n) / 427.0
    q_true = g.quat_from_rotvec(np.array([0.3, 0.0, -0.2]))
    acc = np.tile(g.quat_rotate(g.quat_conj(q_true), np.array([0.0, GRAVITY, 0.0])), (n, 1))
    acc[0] = g.quat_rotate(g.quat_from_rotvec(np.array([math.radians(40), 0.0, 0.0])), acc[0])
    q = run_batch(t, np.zeros((n, 3)), acc).quat[0]
    e = g.quat_canonical(g.quat_mul(q_true[None], g.quat_conj(q[-1:])))
    incl = math.degrees(2.0 * math.acos(min(1.0, math.sqrt(e[0, 0] ** 2 + e[0, 2] ** 2))))
    assert incl < 0.2


def test_the_fast_rest_detector_corrects_the_tilt_within_2_s_of_a_long_bout() -> None:
    """Oscillation seed 27 (a 38 s bout that ends 2.8 deg off), both sensors calibrated: with the fast rest
    detector (rest_fast_tau 0.25 s) the largest error from 2 s after the bout is below 1 deg; with both
    detectors on the bias measurement's 0.5 s low-passes (the filter before it) it is above 2 deg. The p99
    in motion is the same either way (the detector acts at rest only)."""
    from dataclasses import replace

    fast = stress_eval([27], ("oscillation",), 60.0, gyro_calibrated=True, acc_calibrated=True)[0]
    slow_cfg = replace(EKFConfig(), rest_fast_tau=EKFConfig().rest_tau)
    slow = stress_eval(
        [27], ("oscillation",), 60.0, config=slow_cfg, gyro_calibrated=True, acc_calibrated=True
    )[0]
    assert fast["max_after_deg"] < 1.0 < 2.0 < slow["max_after_deg"]
    assert abs(fast["p99_motion_deg"] - slow["p99_motion_deg"]) < 0.01


def test_stress_eval_command(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["stress-eval", "--kinds", "flick", "--seeds", "3", "--duration", "20", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    (row,) = out["sessions"]
    assert row["kind"] == "flick" and row["finite"] and 0.0 < row["p99_motion_deg"] < 10.0
    assert main(["stress-eval", "--kinds", "juggle", "--seeds", "1", "--duration", "20"]) == 1


@pytest.mark.skipif(not TRIAL15.exists(), reason="BROAD data missing")
def test_a_wider_range_sensor_is_not_tilted_by_its_flagged_samples() -> None:
    """A recording from a sensor whose range exceeds the assumed one: trial 15, not clipped, with
    acc_range 2.5 g (1835 valid samples flagged as clipped). Left out, those samples tilted the estimate
    to 1.99 deg RMS (worst 10 s 3.79); entered as measured it stays near the unflagged 0.49."""
    t, gyro, acc, gt, mask = broad.read_any(TRIAL15)
    rng = 2.5 * GRAVITY
    assert np.any(np.abs(acc) >= 0.98 * rng, axis=1).sum() > 1000
    res = run_batch(t, gyro, acc, EKFConfig(acc_range=rng))
    e = broad.orientation_errors(res.quat[0], gt, mask, t)
    assert res.stats[0]["acc_saturated"] > 1000
    assert e.inclination_rms_deg < 0.7 and e.worst_window_inclination_deg < 0.9


def test_clipped_samples_enter_the_gravity_low_pass() -> None:
    """Oscillation seed 10 on a perfect IMU: its second bout has ~1 % of the samples above 98 % of +-8 g.
    Left out of the low-pass (acc_clip_in 0) they remove one side's peaks and tilt the estimate (p99
    7.17 deg in motion); entered at their value the p99 is 2.82."""
    (inside,) = stress_eval([10], ("oscillation",), ideal=True)
    (outside,) = stress_eval([10], ("oscillation",), ideal=True, config=EKFConfig(acc_clip_in=0.0))
    assert inside["clipped_acc"] == 0 and inside["finite"]
    assert inside["p99_motion_deg"] < 4.0 < 6.0 < outside["p99_motion_deg"]


def test_stress_eval_ideal_sensor_leaves_only_the_filters_error(capsys: pytest.CaptureFixture[str]) -> None:
    """--ideal: the same motion without the error model (seed 10's second oscillation bout saturates with
    it): nothing clips, the accelerometer floor is 0, and the gyro alone (gravity updates switched off
    by a huge measurement noise) stays within a couple of degrees, so what the default filter adds on
    top of that is its own."""
    argv = ["stress-eval", "--kinds", "oscillation", "--seeds", "10", "--json"]
    off = ["--ekf", "acc_noise=1000", "--ekf", "acc_noise_rest=1000"]
    assert main([*argv, "--ideal", *off]) == 0
    out = json.loads(capsys.readouterr().out)
    (gyro_only,) = out["sessions"]
    assert out["ideal"] is True
    assert gyro_only["clipped_acc"] == 0 and gyro_only["clipped_gyro"] == 0
    assert gyro_only["acc_floor_deg"] < 0.05 and gyro_only["p99_motion_deg"] < 2.5
    assert main([*argv, *off]) == 0
    (real,) = json.loads(capsys.readouterr().out)["sessions"]
    assert real["clipped_acc"] > 0 and real["acc_floor_deg"] > 0.1


def _continuous_motion(duration: float = 40.0, rate: float = 427.0) -> tuple[np.ndarray, ...]:
    """A noise-free IMU turning and moving continuously (no rest anywhere): the orientation a sum of
    sinusoidal rotation vectors (|w| ~1-2 rad/s), the position sinusoids of ~2 m/s^2 RMS acceleration.
    Returns t, gyro (rad/s, sensor), specific force (m/s^2, sensor) and the true orientation."""
    t = np.arange(int(duration * rate)) / rate
    amp = np.array([[0.6, 0.4, 0.5], [0.25, 0.3, 0.2]])
    freq = np.array([[0.27, 0.19, 0.35], [0.83, 0.97, 0.77]])
    phase = np.array([[0.3, 1.9, 4.0], [2.2, 5.1, 0.7]])
    base = g.quat_from_rotvec(np.array([math.pi / 2, 0.0, 0.0]))

    def quat(tt: np.ndarray) -> np.ndarray:
        rv = (amp * np.sin(2 * np.pi * freq * tt[:, None, None] + phase)).sum(1)
        return g.quat_mul(np.broadcast_to(base, (len(tt), 4)), g.quat_from_rotvec(rv))

    h = 1e-5
    q = quat(t)
    dq = (quat(t + h) - quat(t - h)) / (2 * h)
    gyro = 2.0 * g.quat_mul(g.quat_conj(q), dq)[:, 1:]  # body rates
    pa = np.array([[0.12, 0.08, 0.05], [0.06, 0.05, 0.04], [0.03, 0.02, 0.03]])
    pf = np.array([[0.31, 0.23, 0.17], [0.71, 0.53, 0.61], [1.37, 1.11, 1.29]])
    w = 2 * np.pi * pf
    a_world = (-pa * w**2 * np.sin(w * t[:, None, None] + 1.0)).sum(1)
    acc = g.quat_rotate(g.quat_conj(q), a_world - np.array([0.0, -GRAVITY, 0.0]))
    return t, gyro, acc, q


def test_continuous_fast_rotation_with_a_rate_limit_keeps_the_gyro_bias() -> None:
    """Gravity updates learn the gyro bias at any rotation rate by default (``bias_rate_max`` off). Under
    fast continuous rotation with linear acceleration (no rest anywhere, a perfect gyro) that bias goes
    wrong: inclination ~8 deg RMS over 60 s. A limit of 1 rad/s (measured, not the default yet: the
    shipped networks were trained on the default's features, docs/fusion.md) keeps the orientation error
    well below it (inclination and heading together)."""
    from hoov_edge.fusion.orient_eval import run_filter

    t, gyro, acc, q_true = _continuous_motion(60.0)
    assert np.median(np.linalg.norm(gyro, axis=1)) > 1.0  # fast: above the learning limit most of the time

    def errors(cfg: EKFConfig) -> tuple[float, float]:
        q = run_filter("ekf", t, gyro, acc, config=cfg)
        e = g.quat_canonical(g.quat_mul(q_true, g.quat_conj(q)))
        incl = np.degrees(2.0 * np.arccos(np.clip(np.sqrt(e[:, 0] ** 2 + e[:, 2] ** 2), 0.0, 1.0)))
        yaw = np.degrees(2.0 * np.arctan2(e[:, 2], e[:, 0]))
        return float(np.sqrt(np.mean(incl**2))), float(np.sqrt(np.mean((yaw - np.median(yaw)) ** 2)))

    (ni, nh), (oi, oh) = errors(EKFConfig(bias_rate_max=1.0)), errors(EKFConfig())
    assert ni < 0.75 * oi, (ni, oi)
    assert math.hypot(ni, nh) < 0.8 * math.hypot(oi, oh), (ni, nh, oi, oh)
