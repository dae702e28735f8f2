"""`hoov-edge orientation-eval` on the project's own session files (EKF vs. ground-truth IMU orientation)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hoov_edge.cli import main
from hoov_edge.data.session import write_session
from hoov_edge.sim import SimConfig, simulate_session


def test_orientation_eval_reads_session_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.mcap"
    write_session(path, simulate_session(7, SimConfig(duration=20.0)))
    assert main(["orientation-eval", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [f["file"] for f in out["files"]] == ["s.mcap"]
    assert out["files"][0]["n"] > 1000
    # the EKF on a simulated wristband: inclination within a few degrees (finite, so never NaN)
    assert 0.0 < out["mean"]["inclination_rms_deg"] < 5.0
    assert 0.0 < out["mean"]["heading_rms_deg"] < 10.0


def test_the_rails_of_a_recording_come_from_its_meta_updates_too(tmp_path: Path) -> None:
    """``record`` states the band's full scales in a meta *update* (the HELLO comes after the file is
    opened), not in the initial record: ``orientation-eval`` fuses such a file with those rails, as
    when the initial meta states them, and not with the defaults."""
    import dataclasses

    import numpy as np

    from hoov_edge.data.session import SessionWriter
    from hoov_edge.fusion.ekf import GRAVITY
    from hoov_edge.fusion.orient_eval import evaluate_file

    s = simulate_session(5, SimConfig(duration=4.0))
    acc = np.clip(s.imu.acc, -1.02 * GRAVITY, 1.02 * GRAVITY)  # a +-1 g sensor at its rails
    s = dataclasses.replace(s, imu=dataclasses.replace(s.imu, acc=acc, raw_acc=None, raw_gyro=None))
    fs = {"acc_full_scale_g": 1, "gyro_full_scale_dps": 2000}
    plain = {k: v for k, v in s.meta["device"].items() if "full_scale" not in k}
    stated = tmp_path / "stated.mcap"
    write_session(stated, dataclasses.replace(s, meta=dict(s.meta, device=dict(plain, **fs))))
    none = tmp_path / "none.mcap"
    write_session(none, dataclasses.replace(s, meta=dict(s.meta, device=plain)))
    updated = tmp_path / "updated.mcap"
    with SessionWriter(updated, dict(s.meta, device=plain)) as w:
        w.update_meta({"device": dict(plain, **fs)})
        assert s.gt is not None
        w.write_imu(s.imu.t, s.imu.acc, s.imu.gyro)
        w.write_gt(s.gt.t, s.gt.wrist_pos, s.gt.wrist_quat, s.gt.imu_pos, s.gt.imu_quat)
    q_stated, q_updated, q_none = (evaluate_file(p)[1] for p in (stated, updated, none))
    np.testing.assert_array_equal(q_updated, q_stated)
    assert not np.array_equal(q_updated, q_none)
