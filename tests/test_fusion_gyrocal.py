"""Gyro calibration (``hoov_edge.fusion.gyrocal``, ``hoov-edge gyro-calibrate``): the fit against a
reference orientation, its refusals, the files, and what it buys on simulated stress."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from hoov_edge import geometry as g
from hoov_edge.cli import main
from hoov_edge.fusion import gyrocal
from hoov_edge.sim.stress import StressConfig, simulate_gyro_calibration, simulate_stress, stress_device

BROAD = Path(__file__).resolve().parents[1] / "data" / "broad"


def test_the_fit_recovers_a_simulated_sensors_correction() -> None:
    """A simulated LSM6DSOX-class sensor (+-1 % scale and cross-axis) recorded for 120 s against an
    optical reference (0.1 deg noise, 10 ms latency, an unknown marker-body rotation): the fitted P is
    within 0.002 of the sensor's true symmetric factor in every entry, where uncalibrated it is 0.004 or
    more off, and the clock offset is found."""
    dev = stress_device(24, StressConfig(kind="oscillation"))
    rec = simulate_gyro_calibration(24 + 7919, dev, duration=120.0)
    off = float(np.max(np.abs(rec.true_correction - np.eye(3))))
    assert off > 0.004
    cal = gyrocal.fit(rec.imu_t, rec.gyro, rec.ref_t, rec.ref_quat)
    assert float(np.max(np.abs(cal.array - rec.true_correction))) < 0.002
    assert abs(cal.clock_offset_s - 0.01) < 0.002  # the reference reports the pose 10 ms late
    assert cal.intervals > 300 and cal.residual_deg < 0.3
    np.testing.assert_allclose(cal.array, cal.array.T)


def test_a_recording_with_too_little_rotation_is_refused() -> None:
    """A sensor turning slowly about one axis only determines one column of P: refused with the reason;
    a reference that never sees the sensor and one shorter than the intervals are refused too."""
    t = np.arange(0.0, 60.0, 1.0 / 427.0)
    w = np.zeros((len(t), 3))
    w[:, 2] = 0.5 * np.sin(0.5 * t)
    ang = np.concatenate(([0.0], np.cumsum(0.5 * (w[1:, 2] + w[:-1, 2]) * np.diff(t))))
    q = g.quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), ang[:, None])
    with pytest.raises(gyrocal.CalibrationFailed, match="all three axes"):
        gyrocal.fit(t, w, t, q, clock_offset=0.0)
    with pytest.raises(gyrocal.CalibrationFailed, match="no reference orientation"):
        gyrocal.fit(t, w, t, np.full((len(t), 4), np.nan))
    with pytest.raises(gyrocal.CalibrationFailed, match="usable intervals"):
        gyrocal.fit(t[:400], w[:400], t[:400], q[:400], clock_offset=0.0)
    with pytest.raises(gyrocal.CalibrationFailed, match="increasing"):
        gyrocal.fit(t[::-1], w, t, q, clock_offset=0.0)


def test_apply_gives_the_same_bits_per_sample_and_per_block() -> None:
    p = ((1.006, 0.004, -0.002), (0.004, 0.993, 0.001), (-0.002, 0.001, 0.991))
    w = np.random.default_rng(0).normal(0.0, 5.0, (1000, 3))
    w[7] = (np.nan, 1.0, np.inf)
    block = gyrocal.apply(p, w)
    one = np.array([gyrocal.apply_one(p, *r) for r in w.tolist()])
    assert block.tobytes() == one.tobytes()
    assert not np.any(np.isfinite(block[7]))  # a non-finite axis stays non-finite in every output
    assert np.all(np.isfinite(np.delete(block, 7, axis=0)))


def test_damaged_calibrations_are_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="symmetric"):
        gyrocal.check_matrix([[1.0, 0.01, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    with pytest.raises(ValueError, match="implausible"):
        gyrocal.check_matrix(np.diag([1.2, 1.0, 1.0]))
    with pytest.raises(ValueError, match="3x3"):
        gyrocal.check_matrix([[1.0, 0.0], [0.0, 1.0]])
    with pytest.raises(ValueError, match="finite"):
        gyrocal.check_matrix(np.diag([np.nan, 1.0, 1.0]))
    with pytest.raises(ValueError, match="not a 3x3 matrix of numbers"):
        gyrocal.check_matrix([["a", 0, 0], [0, 1, 0], [0, 0, 1]])
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(ValueError, match="not a gyro calibration file"):
        gyrocal.load(bad)
    bad.write_text(json.dumps({"format": "other", "matrix": np.eye(3).tolist()}))
    with pytest.raises(ValueError, match="format must be"):
        gyrocal.load(bad)
    with pytest.raises(ValueError, match="not a gyro calibration file"):
        gyrocal.load(tmp_path / "missing.json")
    good = gyrocal.GyroCalibration(matrix=((1.001, 0.0, 0.0), (0.0, 0.999, 0.0), (0.0, 0.0, 1.0)))
    gyrocal.save(good, tmp_path / "good.json")
    assert gyrocal.load(tmp_path / "good.json").matrix == good.matrix


def test_stress_device_is_the_sensor_of_that_session() -> None:
    """``simulate_stress(seed, device=stress_device(seed))`` is the session itself, bit for bit (so a
    calibration recording made with that device calibrates that session's sensor)."""
    cfg = StressConfig(kind="flick", duration=8.0)
    a = simulate_stress(5, cfg)
    b = simulate_stress(5, cfg, device=stress_device(5, cfg))
    assert a.imu.gyro.tobytes() == b.imu.gyro.tobytes() and a.imu.acc.tobytes() == b.imu.acc.tobytes()
    other = simulate_stress(6, cfg, device=stress_device(5, cfg))
    assert other.imu.gyro.shape != a.imu.gyro.shape or not np.array_equal(other.imu.gyro, a.imu.gyro)


def test_a_calibrated_gyro_takes_the_oscillation_error_down() -> None:
    """Oscillation seed 11 (its inclination error comes from the gyro's scale under fast rotation): read
    through the calibration of a separate recording of the same sensor, the p99 error in motion falls
    by more than half."""
    from hoov_edge.fusion.orient_eval import stress_eval

    plain = stress_eval([11], ("oscillation",), 30.0)[0]
    cal = stress_eval([11], ("oscillation",), 30.0, gyro_calibrated=True)[0]
    assert cal["gyro_cal_failed"] == "" and cal["gyro_cal_error"] < 0.002
    assert math.isnan(plain["gyro_cal_error"])
    assert cal["p99_motion_deg"] < 0.5 * plain["p99_motion_deg"]


def test_gyro_calibrate_cli_writes_a_file_the_evaluation_reads(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``gyro-calibrate`` on two shared BROAD rotation trials writes one combined calibration; a
    translation trial (too little rotation to fix every entry) is skipped with its reason;
    ``orientation-eval --gyro-calibration`` reads the file and reports other errors than without it;
    a damaged file is one clear error."""
    out = tmp_path / "band.json"
    files = [BROAD / "03_undisturbed_slow_rotation_C.npz", BROAD / "24_disturbed_tapping_A.npz"]
    little = str(BROAD / "14_undisturbed_slow_translation_with_breaks_B.npz")
    assert main(["gyro-calibrate", *map(str, files), little, "-o", str(out)]) == 0
    r = capsys.readouterr()
    assert "skipped:" in r.err and "14_undisturbed" in r.err and "known to" in r.err
    assert "combined (2 files)" in r.out
    cal = gyrocal.load(out)
    assert float(np.max(np.abs(cal.array - np.eye(3)))) < 0.01
    assert len(cal.sources) == 2
    trial = str(BROAD / "05_undisturbed_slow_rotation_with_breaks_B.npz")
    assert main(["orientation-eval", trial, "--json"]) == 0
    base = json.loads(capsys.readouterr().out)
    assert main(["orientation-eval", trial, "--json", "--gyro-calibration", str(out)]) == 0
    with_cal = json.loads(capsys.readouterr().out)
    assert base["mean"]["inclination_rms_deg"] != with_cal["mean"]["inclination_rms_deg"]
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "hoov-edge.gyro-calibration/1", "matrix": [[2, 0, 0], [0, 1, 0], [0, 0, 1]]}')
    assert main(["orientation-eval", trial, "--gyro-calibration", str(bad)]) == 2
    assert "implausible" in capsys.readouterr().err
    assert main(["gyro-calibrate", little]) == 1
    assert "no file gave a calibration" in capsys.readouterr().err
