"""The fusion subcommands, run through the real ``hoov-edge`` entry point."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hoov_edge.cli import main

BROAD = Path(__file__).resolve().parents[1] / "data" / "broad"
TRIAL = BROAD / "10_undisturbed_slow_translation_A.npz"

pytestmark = pytest.mark.skipif(not TRIAL.exists(), reason="BROAD data missing")


def test_orientation_eval_json_and_save(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["orientation-eval", str(TRIAL), "--json", "--save", str(tmp_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    row = out["files"][0]
    assert out["filter"] == "ekf" and row["file"] == TRIAL.name
    assert 0.0 < row["inclination_rms_deg"] < 0.5 and row["heading_rms_deg"] < 1.5
    saved = np.load(tmp_path / f"{TRIAL.stem}.npz")
    n = len(np.load(TRIAL)["imu_gyr"])
    assert saved["quat"].shape == (n, 4)
    np.testing.assert_allclose(np.linalg.norm(saved["quat"], axis=1), 1.0, atol=1e-9)
    # saved in BROAD's ENU frame: close to the ENU ground truth up to a constant heading offset
    gt = np.load(TRIAL)["opt_quat"].astype(float)
    ok = np.all(np.isfinite(gt), axis=1)
    up_est = _z_axis(saved["quat"][ok])
    up_gt = _z_axis(gt[ok])
    ang = np.degrees(np.arccos(np.clip(np.sum(up_est * up_gt, axis=1), -1, 1)))
    assert np.median(ang) < 1.0


def _z_axis(q: np.ndarray) -> np.ndarray:
    """World z of the sensor's inverse: the world up direction expressed in the sensor frame."""
    from hoov_edge import geometry as g

    return g.quat_rotate(g.quat_conj(q), np.array([0.0, 0.0, 1.0]))


def test_orientation_eval_with_updates_and_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["orientation-eval", str(TRIAL), "--orientation-updates", "72"]) == 0
    out = capsys.readouterr().out
    assert "72 Hz" in out and "mean of per-file RMS" in out
    head = float(out.strip().splitlines()[-1].split()[-2])
    assert head < 1.0


def test_orientation_eval_bad_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "broken.npz"
    bad.write_bytes(b"not a zip file")
    assert main(["orientation-eval", str(bad)]) == 1
    assert "not a BROAD" in capsys.readouterr().err
    other = tmp_path / "x.csv"
    other.write_text("1,2,3")
    assert main(["orientation-eval", str(other)]) == 1


def test_pinch_eval_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["pinch-eval", str(TRIAL), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"reference", "gated", "transient"}
    assert out["gated"]["motion_false_events"] <= out["reference"]["motion_false_events"]
    assert out["transient"]["motion_false_events"] <= out["reference"]["motion_false_events"]
    assert out["reference"]["motion_minutes"] > 1.5


def test_pinch_eval_overrides_and_bad_values(capsys: pytest.CaptureFixture[str]) -> None:
    # a threshold no transient reaches: no event; a stage count the detector cannot run: one clear error
    assert main(["pinch-eval", str(TRIAL), "--mode", "transient", "--tr-threshold", "1e9", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {"transient"} and out["transient"]["motion_false_events"] == 0
    assert main(["pinch-eval", str(TRIAL), "--mode", "transient", "--tr-stages", "9"]) == 1
    assert "tr_stages" in capsys.readouterr().err
    assert main(["pinch-eval", str(TRIAL), str(TRIAL), "--loo", "--mode", "reference"]) == 1
    assert "no settings" in capsys.readouterr().err
    assert main(["pinch-eval", "--simulate", "1", "--sim-duration", "5", "--sim-pinch-hz", "40,20"]) == 1
    assert "pinch_hz" in capsys.readouterr().err


def test_bench_fusion_prints_figures(capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        main(["bench", "fusion", "--samples", "500", "--batch", "64", "--batch-steps", "20", "--json"]) == 0
    )
    out = json.loads(capsys.readouterr().out)
    for k in ("stream_ekf_us_per_sample", "stream_features_us_per_sample", "stream_pinch_us_per_sample",
              "stream_total_pipeline_us_per_sample", "stream_block_us_per_sample",
              "stream_block_calibrated_us_per_sample", "batch_ekf_samples_per_s"):  # fmt: skip
        assert out[k] > 0
        if k.startswith("stream_"):  # the Python kernels are timed too, for comparison
            assert out[f"python_{k}"] > 0
    assert out["kernels"].startswith("compiled kernels in use")


def test_pinch_eval_on_simulated_sessions(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["pinch-eval", "--simulate", "2", "--sim-seed", "30", "--sim-duration", "20", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for mode in ("reference", "gated"):
        r = out[mode]["simulated"]
        assert r["sessions"] == 2 and r["pinches"] > 0
        assert 0 <= r["hits"] <= min(r["pinches"], r["events"])
        assert 0.0 <= r["recall"] <= 1.0
    # the reference score fires on motion the gated one rejects: more events for no more hits
    assert out["reference"]["simulated"]["events"] > out["gated"]["simulated"]["events"]
    assert main(["pinch-eval"]) == 1


def test_ekf_overrides_change_the_filter_and_bad_ones_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["orientation-eval", str(TRIAL), "--json"]) == 0
    base = json.loads(capsys.readouterr().out)["files"][0]["inclination_rms_deg"]
    assert (
        main(["orientation-eval", str(TRIAL), "--json", "--ekf", "acc_noise=2.0", "--ekf", "acc_tau=30"]) == 0
    )
    slow = json.loads(capsys.readouterr().out)["files"][0]["inclination_rms_deg"]
    assert slow != base  # the overrides reached the filter
    assert main(["orientation-eval", str(TRIAL), "--ekf", "bias_rate_max=1"]) == 0
    assert "EKF overrides bias_rate_max=1" in capsys.readouterr().out
    for bad, why in (("nope=1", "EKFConfig fields"), ("acc_tau", "KEY=VALUE"), ("acc_tau=x", "not a number")):
        assert main(["orientation-eval", str(TRIAL), "--ekf", bad]) == 2
        assert why in capsys.readouterr().err
    assert main(["orientation-eval", str(TRIAL), "--filter", "vqf", "--ekf", "acc_tau=2"]) == 2
    assert "EKF only" in capsys.readouterr().err
    assert main(["orientation-eval", str(TRIAL), "--loo", "--ekf", "acc_tau=2"]) == 2
    assert "no --ekf with it" in capsys.readouterr().err
    argv = ["stress-eval", "--kinds", "flick", "--seeds", "3", "--duration", "10"]
    assert main([*argv, "--ekf", "bias_rate_max=1"]) == 0
    assert "EKF overrides bias_rate_max=1" in capsys.readouterr().out
    assert main([*argv, "--ekf", "nope=1"]) == 2
