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
