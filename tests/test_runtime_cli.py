"""The runtime's CLI commands end to end in-process: record (simulated wristband + headset), run on
that recording, a corrupt model directory, and demo/bench argument wiring."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hoov_edge.cli import main
from hoov_edge.data.session import read_session
from hoov_edge.testing.testmodel import build_test_model


@pytest.fixture(scope="module")
def model_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_test_model(tmp_path_factory.mktemp("model"))


def test_record_then_run_on_the_recording(
    tmp_path: Path, model_dir: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``record`` (with gyro and accelerometer calibrations, which it states in the meta), then ``run
    --replay`` on it."""
    from hoov_edge.fusion import acccal, gyrocal
    from hoov_edge.fusion.pipeline import acc_correction_of, gyro_correction_of

    cal = gyrocal.GyroCalibration(matrix=((1.004, 0.001, 0.0), (0.001, 0.997, 0.0), (0.0, 0.0, 1.002)))
    gyrocal.save(cal, tmp_path / "band.json")
    out = tmp_path / "rec.mcap"
    argv = ["record", "--out", str(out), "--simulate", "--duration", "4", "--port", "0", "--seed", "3"]
    acal = acccal.AccCalibration(matrix=((1.002, 0.0, 0.0), (0.0, 0.998, 0.0), (0.0, 0.0, 1.0)),
                                 offset=(0.12, -0.05, 0.2))  # fmt: skip
    acccal.save(acal, tmp_path / "acc.json")
    rc = main([*argv, "--gyro-calibration", str(tmp_path / "band.json"), "--acc-calibration",
               str(tmp_path / "acc.json")])  # fmt: skip
    assert rc == 0
    s = read_session(out)
    assert gyro_correction_of(s.meta) == cal.matrix
    assert acc_correction_of(s.meta) == acal.correction
    assert len(s.imu) > 0.9 * 4 * 427 and s.imu.raw_acc is not None and s.imu.t_host is not None
    assert len(s.head) > 0.9 * 4 * 70 and len(s.hand) == len(s.head)
    assert np.all(np.diff(s.imu.t) > 0)
    assert s.meta["device"]["acc_sensitivity"] > 0
    untracked = ~s.hand.tracked
    assert np.all(np.isnan(s.hand.pos[untracked]))  # live-recording convention
    capsys.readouterr()
    rc = main(
        ["run", "--model", str(model_dir), "--replay", str(out), "--speed", "0", "--port", "0", "--quiet"]
    )
    assert rc == 0
    err = capsys.readouterr().err
    assert f"{len(s.imu)} IMU samples, 0 lost" in err


def test_run_with_a_damaged_model_is_one_clear_error(tmp_path: Path, model_dir: Path) -> None:
    d = tmp_path / "bad"
    d.mkdir()
    (d / "init.onnx").write_bytes((model_dir / "init.onnx").read_bytes())
    (d / "step.onnx").write_bytes(b"\x08\x07garbage")
    with pytest.raises(SystemExit, match="cannot load"):
        main(["run", "--model", str(d), "--simulate", "--duration", "2", "--port", "0"])


def test_run_on_a_damaged_recording_is_one_clear_error(tmp_path: Path, model_dir: Path) -> None:
    """A file that is no session, a session whose stated full scale is not a number or whose gyro
    calibration is not one, a missing file: ``run --replay`` names the file and the reason, no
    traceback; so does a damaged ``--gyro-calibration`` or ``--acc-calibration`` file."""
    from hoov_edge.data.session import write_session
    from hoov_edge.sim.generator import SimConfig, simulate_session

    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not a session")
    s = simulate_session(3, SimConfig(duration=1.0))
    s.meta["device"]["acc_full_scale_g"] = "sixteen"
    bad_fs = tmp_path / "fs.mcap"
    write_session(bad_fs, s)
    s.meta["device"]["acc_full_scale_g"] = 8
    s.meta["device"]["gyro_correction"] = [[1.0, 0.01, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    bad_cal = tmp_path / "cal.mcap"
    write_session(bad_cal, s)
    for path, why in ((junk, "bad magic"), (bad_fs, "acc_full_scale_g must be a positive number"),
                      (bad_cal, "gyro_correction: must be symmetric"),
                      (tmp_path / "none.mcap", "No such file")):  # fmt: skip
        with pytest.raises(SystemExit, match=f"cannot replay {path}: .*{why}"):
            main(["run", "--model", str(model_dir), "--replay", str(path), "--port", "0", "--quiet"])
    (tmp_path / "band.json").write_text("{}")
    with pytest.raises(SystemExit, match=r"band\.json: not a gyro calibration file"):
        main(["run", "--model", str(model_dir), "--replay", str(bad_fs), "--gyro-calibration",
              str(tmp_path / "band.json"), "--port", "0", "--quiet"])  # fmt: skip
    (tmp_path / "acc.json").write_text(
        '{"format": "hoov-edge.acc-calibration/1", "matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], '
        '"offset_m_s2": [3.0, 0, 0]}'
    )
    with pytest.raises(SystemExit, match=r"acc\.json: an offset is 3\.000 m/s\^2 .*implausible"):
        main(["run", "--model", str(model_dir), "--replay", str(bad_fs), "--acc-calibration",
              str(tmp_path / "acc.json"), "--port", "0", "--quiet"])  # fmt: skip


def test_help_lists_runtime_commands(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["--help"])
    text = capsys.readouterr().out
    for cmd in ("run", "demo", "record", "bench"):
        assert cmd in text


def test_runtime_packages_never_import_torch() -> None:
    import subprocess
    import sys

    code = (
        "import sys\n"
        "import hoov_edge.runtime.engine, hoov_edge.runtime.tracker, hoov_edge.runtime.pipeline\n"
        "import hoov_edge.runtime.demo, hoov_edge.bench.runtime, hoov_edge.runtime.cli\n"
        "import hoov_edge.runtime.offline, hoov_edge.runtime.recorder\n"
        "import hoov_edge.transport.serial, hoov_edge.transport.ble, hoov_edge.transport.replay\n"
        "import hoov_edge.transport.simulator, hoov_edge.headset.server, hoov_edge.headset.client\n"
        "import hoov_edge.models\n"
        "print('torch' in sys.modules or 'onnx' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"


def test_model_argument_resolves_shipped_names_and_directories(model_dir: Path) -> None:
    from hoov_edge import models

    assert models.resolve_model(str(model_dir)) == model_dir
    for name in models.names():
        d = models.resolve_model(name)
        assert (d / "step.onnx").is_file() and d.parent.name == name
    assert models.resolve_model(None) == models.export_dir(models.DEFAULT)
    with pytest.raises(FileNotFoundError, match="not a directory and not a shipped model"):
        models.resolve_model("no-such-model")
    with pytest.raises(FileNotFoundError, match="no shipped export"):
        models.export_dir(models.DEFAULT, "qnn-htp")
    with pytest.raises(SystemExit, match="not a shipped model"):
        main(["run", "--model", "no-such-model", "--simulate", "--duration", "1", "--port", "0"])
