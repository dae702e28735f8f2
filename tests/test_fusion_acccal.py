"""Accelerometer calibration (``hoov_edge.fusion.acccal``, ``hoov-edge acc-calibrate``): the fit from
rests in many poses, its refusals, the files, and what it buys on simulated stress."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hoov_edge.cli import main
from hoov_edge.data.session import write_session
from hoov_edge.fusion import acccal
from hoov_edge.sim.stress import StressConfig, simulate_acc_calibration, simulate_stress, stress_device

G = acccal.G


def test_the_fit_recovers_a_simulated_sensors_offsets_and_matrix() -> None:
    """A simulated LSM6DSOX-class accelerometer (+-20 mg offsets, +-1 % scale and cross-axis) set down in
    24 poses: every offset within 0.5 mg and every entry of P within 0.001 of the truth, where the
    offsets are several mg and P several per mille off the identity."""
    dev = stress_device(24, StressConfig())
    rec = simulate_acc_calibration(24 + 7919, dev)
    s = rec.session
    assert float(np.max(np.abs(rec.true_offset))) > 0.005 * G
    assert float(np.max(np.abs(rec.true_matrix - np.eye(3)))) > 0.003
    means, durs = acccal.find_rests(s.imu.t, s.imu.acc, s.imu.gyro)
    assert len(means) >= 20 and np.all(durs >= 1.0)
    cal = acccal.fit_rests(means)
    assert float(np.max(np.abs(np.array(cal.offset) - rec.true_offset))) < 0.0005 * G
    assert float(np.max(np.abs(np.array(cal.matrix) - rec.true_matrix))) < 0.001
    assert cal.spread > 0.15 and cal.residual < 0.001 * G
    # the corrected rests have magnitude g
    c = acccal.apply(cal.correction, means)
    np.testing.assert_allclose(np.linalg.norm(c, axis=1), G, atol=0.002 * G)


def test_rests_in_too_few_poses_are_refused() -> None:
    """A stress session (its rests face one or two directions), too few rests, rests about one axis
    only: each refused with its reason; motion is no rest."""
    s = simulate_stress(3, StressConfig(kind="reach", duration=60.0))
    means, _ = acccal.find_rests(s.imu.t, s.imu.acc, s.imu.gyro)
    assert len(means) >= 1
    with pytest.raises(acccal.CalibrationFailed, match="rests"):
        acccal.fit_rests(means)
    rec = simulate_acc_calibration(5, stress_device(5, StressConfig()), poses=6)
    means6, _ = acccal.find_rests(rec.session.imu.t, rec.session.imu.acc, rec.session.imu.gyro)
    with pytest.raises(acccal.CalibrationFailed, match="12 needed"):
        acccal.fit_rests(means6)
    ang = np.linspace(0.0, 2.0 * np.pi, 20, endpoint=False)  # turned about z only: up stays in one plane
    ring = G * np.stack([np.cos(ang), np.sin(ang), np.zeros_like(ang)], axis=1)
    with pytest.raises(acccal.CalibrationFailed, match="too few directions"):
        acccal.fit_rests(ring)
    t = np.arange(0.0, 10.0, 1.0 / 427.0)
    shaking = np.stack([np.zeros_like(t), -G + 3.0 * np.sin(40.0 * t), np.zeros_like(t)], axis=1)
    assert len(acccal.find_rests(t, shaking, np.zeros((len(t), 3)))[0]) == 0
    with pytest.raises(ValueError, match="non-decreasing"):
        acccal.find_rests(t[::-1], shaking, np.zeros((len(t), 3)))


def test_clipped_and_non_finite_samples_are_no_rest() -> None:
    t = np.arange(0.0, 6.0, 1.0 / 427.0)
    acc = np.tile([0.0, 0.0, G], (len(t), 1))
    gyro = np.zeros((len(t), 3))
    assert len(acccal.find_rests(t, acc, gyro)[0]) == 1
    bad = acc.copy()
    bad[::200, 0] = np.nan  # one NaN in every window
    assert len(acccal.find_rests(t, bad, gyro)[0]) == 0
    rail = np.tile([8.0 * G, 0.0, 0.0], (len(t), 1))  # pinned at +8 g: clipped, not a rest
    assert len(acccal.find_rests(t, rail, gyro)[0]) == 0


def test_apply_gives_the_same_bits_per_sample_and_per_block() -> None:
    c = (((1.006, 0.004, -0.002), (0.004, 0.993, 0.001), (-0.002, 0.001, 0.991)), (0.1, -0.2, 0.05))
    a = np.random.default_rng(0).normal(0.0, 20.0, (1000, 3))
    a[7] = (np.nan, 1.0, np.inf)
    block = acccal.apply(c, a)
    one = np.array([acccal.apply_one(c, *r) for r in a.tolist()])
    assert block.tobytes() == one.tobytes()
    assert np.all(np.isfinite(np.delete(block, 7, axis=0)))


def test_damaged_calibrations_are_refused(tmp_path: Path) -> None:
    eye = np.eye(3).tolist()
    with pytest.raises(ValueError, match="implausible"):
        acccal.check_correction((eye, [2.0, 0.0, 0.0]))
    with pytest.raises(ValueError, match="finite"):
        acccal.check_correction((eye, [np.nan, 0.0, 0.0]))
    with pytest.raises(ValueError, match="three finite"):
        acccal.check_correction((eye, [0.0, 0.0]))
    with pytest.raises(ValueError, match="symmetric"):
        acccal.check_correction(([[1.0, 0.01, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], [0.0, 0.0, 0.0]))
    with pytest.raises(ValueError, match="a matrix and an offset"):
        acccal.check_correction(eye)
    bad = tmp_path / "bad.json"
    bad.write_text("[1, 2")
    with pytest.raises(ValueError, match="not an accelerometer calibration file"):
        acccal.load(bad)
    bad.write_text(json.dumps({"format": "hoov-edge.gyro-calibration/1", "matrix": eye}))
    with pytest.raises(ValueError, match="format must be"):
        acccal.load(bad)
    good = acccal.AccCalibration(
        matrix=((1.001, 0.0, 0.0), (0.0, 0.999, 0.0), (0.0, 0.0, 1.0)), offset=(0.1, 0, 0)
    )
    acccal.save(good, tmp_path / "good.json")
    assert acccal.load(tmp_path / "good.json").correction == good.correction


def test_a_calibrated_accelerometer_takes_the_error_at_rest_down() -> None:
    """Mixed stress seed 12: with the gyro calibrated, the largest inclination error 2 s or more after a
    bout is bounded by the accelerometer's offsets; read through the calibration of a separate
    recording of the same sensor (rests in 24 poses), it falls below 1 deg and by a third or more."""
    from hoov_edge.fusion.orient_eval import stress_eval

    gyro_only = stress_eval([12], ("mixed",), 60.0, gyro_calibrated=True)[0]
    both = stress_eval([12], ("mixed",), 60.0, gyro_calibrated=True, acc_calibrated=True)[0]
    assert both["acc_cal_failed"] == "" and both["acc_cal_offset_error_mg"] < 0.5
    assert np.isnan(gyro_only["acc_cal_offset_error_mg"])
    assert both["max_after_deg"] < 1.0 and both["max_after_deg"] < 0.67 * gyro_only["max_after_deg"]
    assert both["acc_floor_deg"] < gyro_only["acc_floor_deg"]


def test_acc_calibrate_cli_writes_a_file_the_evaluation_reads(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``acc-calibrate`` on a session file of the band rested in 24 poses writes the calibration (the
    sensor's offsets to 0.5 mg); a stress session (rests in one or two poses) alone is refused with the
    reason (exit 1), and alongside it only adds its rests; ``orientation-eval --acc-calibration`` reads
    the file and gives other errors than without it; a damaged file is one clear error (exit 2)."""
    scfg = StressConfig(kind="mixed", duration=30.0)
    dev = stress_device(7, scfg)  # the sensor of the stress session below
    rec = simulate_acc_calibration(7 + 7919, dev)
    poses = tmp_path / "poses.mcap"
    write_session(poses, rec.session)
    stress = tmp_path / "stress.mcap"
    write_session(stress, simulate_stress(7, scfg))
    out = tmp_path / "acc.json"
    assert main(["acc-calibrate", str(poses), str(stress), "-o", str(out)]) == 0
    r = capsys.readouterr()
    assert "offset o:" in r.out and "poses.mcap" in r.out
    cal = acccal.load(out)
    assert float(np.max(np.abs(np.array(cal.offset) - rec.true_offset))) < 0.0005 * G
    assert main(["acc-calibrate", str(stress)]) == 1
    err = capsys.readouterr().err
    assert "error: accelerometer calibration:" in err and "rests" in err
    assert main(["orientation-eval", str(stress), "--json"]) == 0
    base = json.loads(capsys.readouterr().out)
    assert main(["orientation-eval", str(stress), "--json", "--acc-calibration", str(out)]) == 0
    with_cal = json.loads(capsys.readouterr().out)
    assert base["mean"]["inclination_rms_deg"] != with_cal["mean"]["inclination_rms_deg"]
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "hoov-edge.acc-calibration/1", "matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}')
    assert main(["orientation-eval", str(stress), "--acc-calibration", str(bad)]) == 2
    assert "offset" in capsys.readouterr().err
    assert main(["acc-calibrate", str(tmp_path / "missing.mcap")]) == 1
    assert "skipped:" in capsys.readouterr().err
