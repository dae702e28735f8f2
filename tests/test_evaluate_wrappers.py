"""Predictor wrappers of ``evaluate``: input ablation (``--ablate``), hand-off guards (``--guard``) and the
hand-off filter (``--handoff-filter``)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pytest
import torch

from hoov_edge.data.dataset import session_windows
from hoov_edge.evaluate.ablate import InputAblation, ablate_x, parse_ablation
from hoov_edge.evaluate.baselines import HoldLast
from hoov_edge.evaluate.guard import HandoffGuard, parse_guard
from hoov_edge.evaluate.runner import TorchPredictor, predict_all
from hoov_edge.fusion.features import S_SLICES, X_DIM, X_SLICES
from hoov_edge.model import HoovConfig, build_network
from hoov_edge.model.checkpoint import save_checkpoint
from hoov_edge.sim import SimConfig, simulate_session


@pytest.fixture(scope="module")
def windows():  # type: ignore[no-untyped-def]
    s = simulate_session(21, SimConfig(duration=20.0))
    ws = session_windows(s, source="abl")
    assert len(ws) >= 2
    return ws


class _ReadsX:
    """A fake predictor (no network): position = the cumulative mean of each X group's first column, so
    every group it reads shows in its output."""

    name = "reads-x"

    def __call__(self, x: np.ndarray, s: np.ndarray) -> np.ndarray:
        k = x.shape[0] // 8
        cols = [X_SLICES[g].start for g in ("acc", "gyro", "wrist_rot")]
        c = np.cumsum(np.asarray(x, np.float64)[:, cols], axis=0) / np.arange(1, len(x) + 1)[:, None]
        out = np.zeros((k, 9))
        out[:, :3] = c[7::8][:k]
        return out


def test_parse_ablation_and_its_errors() -> None:
    assert parse_ablation("acc:zero,wrist_rot:freeze") == (("acc", "zero"), ("wrist_rot", "freeze"))
    for bad in ("acc", "acc:drop", "elbow:zero", "acc:zero,,gyro:zero"):
        with pytest.raises(ValueError, match="GROUP:MODE"):
            parse_ablation(bad)


def test_ablate_x_zeroes_and_freezes_per_window() -> None:
    rng = np.random.default_rng(0)
    x = rng.normal(size=(40, X_DIM)).astype(np.float32)
    off = np.array([0, 16, 40], np.int64)
    out = ablate_x(x, off, parse_ablation("acc:zero,wrist_rot:freeze"))
    assert not np.shares_memory(out, x) and out.dtype == np.float32
    assert np.all(out[:, X_SLICES["acc"]] == 0.0)
    for a, b in ((0, 16), (16, 40)):  # each window holds its own hand-off value
        assert np.all(out[a:b, X_SLICES["wrist_rot"]] == x[a, X_SLICES["wrist_rot"]])
    untouched = np.r_[3:15]  # gyro, head_pos, head_rot
    assert np.array_equal(out[:, untouched], x[:, untouched])
    assert np.array_equal(ablate_x(x, off, ()), x)


def test_input_ablation_changes_only_what_the_predictor_reads(windows) -> None:  # type: ignore[no-untyped-def]
    ws = windows
    x_before = ws.x.copy()
    base = predict_all(_ReadsX(), ws)
    for spec, changed in (("acc:zero", 0), ("gyro:freeze", 1), ("head_pos:zero", None)):
        ab = InputAblation(_ReadsX(), spec)
        many = ab.predict_many(ws)
        for i, p in enumerate(many):
            x = ws.x[int(ws.x_off[i]) : int(ws.x_off[i + 1])]
            np.testing.assert_array_equal(p, ab(x, ws.s[i]))  # per window == all at once
            for j in range(3):
                same = np.array_equal(p[:, j], base[i][:, j])
                assert same == (j != changed)
    assert np.array_equal(ws.x, x_before)  # the window set is not modified
    # a real network: freezing the wrist rotation changes its positions
    torch.manual_seed(0)
    net = TorchPredictor(build_network(HoovConfig.tiny("reference")))
    a = predict_all(net, ws)
    b = InputAblation(net, "wrist_rot:freeze").predict_many(ws)
    assert max(float(np.abs(u - v).max()) for u, v in zip(a, b, strict=True)) > 1e-6


def test_guards_keep_still_imu_at_the_hand_off_pose(windows) -> None:  # type: ignore[no-untyped-def]
    """``energy``: no motion energy -> hold-last exactly; ``clamp``: the departure never exceeds its bound."""
    ws = windows
    for bad in ("energy", "energy:0", "clamp:1", "clamp:-1,0", "box:1"):
        with pytest.raises(ValueError):
            parse_guard(bad)
    i = 0
    x = ws.x[int(ws.x_off[i]) : int(ws.x_off[i + 1])].copy()
    s = ws.s[i]
    k = x.shape[0] // 8
    far = np.zeros((k, 9))
    far[:, :3] = s[-1, S_SLICES["wrist_pos"]] + np.array([1.0, 0.0, 0.0])  # 1 m off the hand-off pose
    hold = HoldLast()(x, s)[:, :3]
    still = x.copy()
    still[:, X_SLICES["acc"]] = 0.0
    g = HandoffGuard(lambda x_, s_: far, "energy:2")
    np.testing.assert_allclose(g(still, s)[:, :3], hold, atol=1e-12)
    moving = g(x, s)[:, :3]
    w = np.linalg.norm(moving - hold, axis=1)  # = min(1, rms|a| / 2) x 1 m
    assert np.all((w >= 0.0) & (w <= 1.0 + 1e-9)) and w.max() > 0.0
    c = HandoffGuard(lambda x_, s_: far, "clamp:1,0.05")
    d = np.linalg.norm(c(x, s)[:, :3] - hold, axis=1)
    assert np.all(d <= 1.0 + 1e-9) and d.min() >= 0.05 - 1e-9


# ----------------------------------------------------------------------------------------------- CLI
def _run(argv: list[str]) -> int:
    from hoov_edge.model import cli

    parser = argparse.ArgumentParser(prog="hoov-edge")
    cli.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(argv)
    return int(args.func(args))


def test_cli_ablate(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    torch.manual_seed(2)
    ck = tmp_path / "tiny.safetensors"
    save_checkpoint(ck, build_network(HoovConfig.tiny("reference")), provenance={}, scores={})
    common = ["--simulate", "1", "--sim-seed", "9", "--sim-duration", "10", "--fov", "full", "--no-baselines"]
    argv = ["evaluate", "--checkpoint", str(ck), *common, "--json", "--ablate", "wrist_rot:freeze"]
    assert _run([*argv, "--ablate", "acc:zero,gyro:zero"]) == 0
    res = json.loads(capsys.readouterr().out)["fovs"]["full"]["results"]
    names = sorted(res)
    assert len(names) == 3 and any(n.endswith(", wrist_rot:freeze") for n in names)
    assert any(n.endswith(", acc:zero,gyro:zero") for n in names)
    assert len({round(r["pos_mean_cm"], 6) for r in res.values()}) == 3
    assert _run([*argv[:-1], "elbow:zero"]) == 2
    assert "GROUP:MODE" in capsys.readouterr().err
    assert _run(["evaluate", "--baselines-only", *common[:-1], "--ablate", "acc:zero"]) == 2
    assert "--ablate needs" in capsys.readouterr().err


def test_cli_handoff_filter_scores_what_the_runtime_publishes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """``--handoff-filter on`` (the default) scores each model behind the hand-off filter under its own
    name, ``off`` its raw output, ``both`` both."""
    torch.manual_seed(2)
    ck = tmp_path / "tiny.safetensors"
    save_checkpoint(ck, build_network(HoovConfig.tiny("reference")), provenance={}, scores={})
    common = ["--simulate", "1", "--sim-seed", "9", "--sim-duration", "10", "--fov", "full", "--no-baselines"]
    got = {}
    for mode in ("on", "off", "both"):
        assert _run(["evaluate", "--checkpoint", str(ck), *common, "--json", "--handoff-filter", mode]) == 0
        rep = json.loads(capsys.readouterr().out)
        got[mode] = rep["fovs"]["full"]["results"]
        assert rep["handoff_filter"]["mode"] == mode  # the report says which outputs it scored
        assert (rep["handoff_filter"]["config"] is None) == (mode == "off")
    (name,) = got["on"]
    assert list(got["off"]) == [name] and sorted(got["both"]) == sorted([name, f"{name} + filter"])
    on, off = got["on"][name]["pos_mean_cm"], got["off"][name]["pos_mean_cm"]
    assert on != off
    assert got["both"][name]["pos_mean_cm"] == off and got["both"][f"{name} + filter"]["pos_mean_cm"] == on
    with pytest.raises(SystemExit):
        _run(["evaluate", "--checkpoint", str(ck), *common, "--handoff-filter", "maybe"])
    assert "invalid choice: 'maybe'" in capsys.readouterr().err


def test_filtered_wrapper_keeps_rotations_and_moves_positions(windows) -> None:  # type: ignore[no-untyped-def]
    from hoov_edge.evaluate.runner import Filtered

    inner = _ReadsX()
    raw, filt = predict_all(inner, windows), predict_all(Filtered(inner), windows)
    assert len(raw) == len(filt) == len(windows)
    for r, f in zip(raw, filt, strict=True):
        assert r.shape == f.shape
        np.testing.assert_array_equal(r[:, 3:], f[:, 3:])
    assert max(float(np.abs(r[:, :3] - f[:, :3]).max()) for r, f in zip(raw, filt, strict=True)) > 1e-3
