"""Fine-tuning a shipped network on recordings' own ground truth: ``hoov-edge train --init-from
models/... --data <imported recordings>`` (a few steps on a tiny recording: the weights change, the loss is
finite, the recordings' explicit splits decide train / validation)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from hoov_edge.cli import main
from hoov_edge.data import write_session
from hoov_edge.data.dataset import FileSource, find_sessions, training_windows
from hoov_edge.model.checkpoint import load_checkpoint, read_checkpoint_meta
from hoov_edge.model.train import TrainConfig, train
from hoov_edge.sim import SimConfig, simulate_session

torch.set_num_threads(1)
REF = Path(__file__).parent.parent / "hoov_edge" / "models" / "hoov-reference.safetensors"


def _recording(tmp: Path, seed: int, split: str) -> Path:
    """A simulated session exported in the csv layout and imported like a lab's recording."""
    s = simulate_session(seed, SimConfig(duration=20.0, imu_rate=400.0))
    d = tmp / f"rec{seed}"
    d.mkdir()
    np.savetxt(d / "imu.csv", np.column_stack([s.imu.t, s.imu.acc, s.imu.gyro]), delimiter=",",
               header="t,ax,ay,az,gx,gy,gz", comments="")  # fmt: skip
    np.savetxt(d / "gt.csv", np.column_stack([s.gt.t, s.gt.wrist_pos, s.gt.wrist_quat]), delimiter=",",
               header="t,px,py,pz,qw,qx,qy,qz", comments="")  # fmt: skip
    hp = np.where(s.hand.tracked[:, None], s.hand.pos, np.nan)
    np.savetxt(d / "hand.csv", np.column_stack([s.hand.t, s.hand.tracked, hp, s.hand.quat]), delimiter=",",
               header="t,tracked,px,py,pz,qw,qx,qy,qz", comments="")  # fmt: skip
    np.savetxt(d / "head.csv", np.column_stack([s.head.t, s.head.pos, s.head.quat]), delimiter=",",
               header="t,px,py,pz,qw,qx,qy,qz", comments="")  # fmt: skip
    out = tmp / "data" / f"r{seed}.mcap"
    args = ["import", "csv", str(d), "-o", str(out), "--user", f"lab-{seed}", "--split", split]
    assert main([*args, "--gt-frame", "wrist", "--align", "none", "--foxglove-rate", "0"]) == 0
    return out


@pytest.fixture(scope="module")
def data_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tmp = tmp_path_factory.mktemp("ft")
    _recording(tmp, 31, "train")
    _recording(tmp, 32, "val")
    write_session(tmp / "data" / "not-a-session.txt", simulate_session(1, SimConfig(duration=5.0)))
    return tmp / "data"


def test_cli_fine_tunes_from_a_shipped_network(data_dir: Path, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "ft.safetensors"
    rc = main([
        "train", "--init-from", str(REF), "--data", str(data_dir), "--steps", "3", "--lr", "1e-4",
        "--warmup", "1", "--batch-tokens", "512", "--max-tokens", "64", "--out", str(out), "--no-progress",
        "--threads", "1",
    ])  # fmt: skip
    assert rc == 0, capsys.readouterr().err
    assert "validation position error" in capsys.readouterr().out  # the --split val recording validated
    a, _ = load_checkpoint(REF)
    b, _ = load_checkpoint(out)
    pairs = zip(a.named_parameters(), b.named_parameters(), strict=True)
    diff = [float((pa.detach() - pb.detach()).abs().max()) for (_, pa), (_, pb) in pairs]
    assert max(diff) > 0.0  # the weights moved
    prov = read_checkpoint_meta(out)["provenance"]
    assert prov["init_from"] == str(REF) and prov["data"] == str(data_dir) and prov["sessions"] == 2
    assert np.isfinite(prov["history"][-1]["loss"])


def test_loss_is_finite_and_splits_are_the_recordings(data_dir: Path, tmp_path: Path) -> None:
    srcs = find_sessions(data_dir)
    assert len(srcs) == 2 and all(isinstance(s, FileSource) for s in srcs)
    tr, va = training_windows(srcs, cache_dir=tmp_path / "cache")
    assert len(tr) > 0 and len(va) > 0
    assert {d["source"] for d in tr.info} == {"r31.mcap"} and {d["source"] for d in va.info} == {"r32.mcap"}
    assert {d["fov"] for d in tr.info} == {"recorded"}  # a recording is used as recorded: no FOV augmentation
    cfg = TrainConfig(
        steps=3, lr=1e-4, warmup_steps=1, batch_tokens=512, max_tokens=64, progress=False, threads=1
    )
    res = train(cfg, tr, va, tmp_path / "ft2.safetensors", init_from=str(REF))
    assert res.steps == 3
    last = res.history[-1]
    assert np.isfinite(last["loss"]) and np.isfinite(last["val_pos_cm"])


def test_val_data_is_validated_beside_the_val_split_and_chooses_best(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """``--val-data DIR``: simulated training with real-motion validation (here: a folder holding one
    imported recording). Both validations are in every record, and ``.best`` is the record with the lowest
    mean of the two."""
    from hoov_edge.model.train import best_criterion

    rec = _recording(tmp_path, 33, "test")  # its own split does not matter: every split of DIR validates
    out = tmp_path / "sv.safetensors"
    rc = main([
        "train", "--init-from", str(REF), "--simulate", "24", "--sessions-per-body", "1",
        "--sim-duration", "15", "--steps", "4", "--val-every-steps", "2", "--keep-best", "--lr", "1e-3",
        "--warmup", "1", "--batch-tokens", "512", "--max-tokens", "64", "--val-data", str(rec.parent),
        "--cache", str(tmp_path / "c"), "--out", str(out), "--no-progress", "--threads", "1",
    ])  # fmt: skip
    assert rc == 0, capsys.readouterr().err
    prov = read_checkpoint_meta(out)["provenance"]
    assert prov["extra_val_windows"] > 0 and prov["val_windows"] > 0
    hist = [h for h in prov["history"] if "extra_pos_cm" in h]
    assert len(hist) >= 3 and all(np.isfinite(h["extra_pos_cm"]) and "val_pos_cm" in h for h in hist)
    assert best_criterion(hist[0]) == pytest.approx((hist[0]["val_pos_cm"] + hist[0]["extra_pos_cm"]) / 2)
    best = min(hist, key=lambda h: best_criterion(h))  # type: ignore[arg-type,return-value]
    assert read_checkpoint_meta(out.with_name("sv.best.safetensors"))["provenance"]["steps"] == best["step"]
    assert best_criterion({"val_pos_cm": 3.0}) == 3.0 and best_criterion({}) is None


def test_val_data_without_intervals_is_an_error(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    empty = tmp_path / "empty"
    empty.mkdir()
    write_session(empty / "still.mcap", simulate_session(2, SimConfig(duration=3.0, fov=180.0)))
    rc = main([
        "train", "--simulate", "4", "--sim-duration", "10", "--steps", "1", "--config", "tiny",
        "--val-data", str(empty), "--out", str(tmp_path / "x.safetensors"), "--no-progress",
    ])  # fmt: skip
    assert rc == 2
    assert "--val-data" in capsys.readouterr().err
