"""ONNX predictors score exported graphs with the same evaluation code (real onnxruntime), and the
``hoov-edge train`` / ``evaluate`` commands, including their errors for bad input."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pytest
import torch
from helpers import rewrite_checkpoint

from hoov_edge.data.dataset import session_windows
from hoov_edge.evaluate.runner import OnnxFullPredictor, OnnxStepPredictor, TorchPredictor, predict_all
from hoov_edge.model import HoovConfig, build_network
from hoov_edge.model.checkpoint import save_checkpoint
from hoov_edge.sim import SimConfig, simulate_session

torch.set_num_threads(1)
T_FULL = 128


def _meta(net, graph: str) -> dict[str, str]:  # type: ignore[no-untyped-def]
    cfg = net.cfg
    return {
        "hoov.graph": graph,
        "hoov.variant": net.variant,
        "hoov.precision": "fp32",
        "hoov.feature_layout": str(cfg.feature_layout),
        "hoov.sample_rate": str(cfg.sample_rate),
        "hoov.step_samples": "8",
        "hoov.state": json.dumps(net.state_spec_json()),
        "hoov.config": json.dumps(cfg.to_dict()),
        "hoov.checkpoint_sha256": "test",
    }


def _export(net, out: Path) -> Path:  # type: ignore[no-untyped-def]
    """A minimal export in the documented step-graph contract (docs/model.md), for this test only."""
    import onnx

    net.eval()
    names = list(net.state_spec())
    s = torch.randn(1, 5, 18)
    x8 = torch.randn(1, 8, 21)
    state = net.init_state(s)

    class Init(torch.nn.Module):
        def forward(self, s):  # type: ignore[no-untyped-def]
            st = net.init_state(s)
            return tuple(st[n] for n in names)

    class Step(torch.nn.Module):
        def forward(self, x, *states):  # type: ignore[no-untyped-def]
            pose, new = net.step(x, dict(zip(names, states, strict=True)))
            return (pose, *[new[n] for n in names])

    class Full(torch.nn.Module):
        def forward(self, x, s):  # type: ignore[no-untyped-def]
            return net(x, s)

    out.mkdir(parents=True, exist_ok=True)
    jobs = (
        ("init", Init(), (s,), ["s"], [f"state_out.{n}" for n in names]),
        ("step", Step(), (x8, *[state[n] for n in names]), ["x"] + [f"state_in.{n}" for n in names],
         ["pose"] + [f"state_out.{n}" for n in names]),
        ("full", Full(), (torch.randn(1, T_FULL, 21), s), ["x", "s"], ["poses"]),
    )  # fmt: skip
    with torch.no_grad():
        for graph, mod, args, ins, outs in jobs:
            p = out / f"{graph}.onnx"
            torch.onnx.export(
                mod.eval(), args, str(p), dynamo=True, opset_version=18, input_names=ins, output_names=outs,
                external_data=False, optimize=True,
            )  # fmt: skip
            m = onnx.load(str(p))
            for k, v in _meta(net, graph).items():
                m.metadata_props.add(key=k, value=v)
            onnx.save(m, str(p))
    return out


@pytest.fixture(scope="module")
def rmt_export(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    torch.manual_seed(0)
    net = build_network(HoovConfig.tiny("rmt"))
    d = _export(net, tmp_path_factory.mktemp("onnx") / "rmt")
    return net, d


@pytest.fixture(scope="module")
def windows():  # type: ignore[no-untyped-def]
    return session_windows(simulate_session(41, SimConfig(duration=12.0)), source="s41")


def test_onnx_step_and_full_predictors_match_torch(rmt_export, windows) -> None:  # type: ignore[no-untyped-def]
    net, d = rmt_export
    ws = windows
    ref = predict_all(TorchPredictor(net), ws)
    step = predict_all(OnnxStepPredictor(d), ws)
    for a, b in zip(ref, step, strict=True):
        np.testing.assert_allclose(b, a, atol=2e-4)
    # the static-T full graph: shorter inputs are padded at the end (exact for the causal networks)
    full = OnnxFullPredictor(d)
    assert full.static_t == T_FULL
    tp = TorchPredictor(net)
    for w in ws:
        for n in (T_FULL, T_FULL - 40, 8):
            np.testing.assert_allclose(full(w.x[:n], w.s), tp(w.x[:n], w.s), atol=2e-4)
    w = ws.window(int(np.argmax(ws.n_tokens)))
    assert w.x.shape[0] > T_FULL
    with pytest.raises(ValueError, match="static T"):
        full(w.x, w.s)


def test_torch_predictor_batches_equal_single(windows) -> None:  # type: ignore[no-untyped-def]
    torch.manual_seed(1)
    net = build_network(HoovConfig.tiny("reference"))
    ws = windows
    p = TorchPredictor(net, max_batch_tokens=64)
    many = p.predict_many(ws)
    for i, w in enumerate(ws):
        np.testing.assert_allclose(many[i], p(w.x, w.s), atol=1e-5)


# ----------------------------------------------------------------------------------------------- CLI
def _run(argv: list[str]) -> int:
    from hoov_edge.model import cli

    parser = argparse.ArgumentParser(prog="hoov-edge")
    cli.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(argv)
    return int(args.func(args))


def test_cli_evaluate_onnx_and_checkpoint(
    rmt_export, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:  # type: ignore[no-untyped-def]
    net, d = rmt_export
    ck = tmp_path / "rmt.safetensors"
    save_checkpoint(ck, net, provenance={}, scores={})
    common = ["--simulate", "1", "--sim-seed", "9", "--sim-duration", "10", "--fov", "full"]
    assert _run(["evaluate", "--onnx", str(d), *common, "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    res = rep["fovs"]["full"]["results"]
    onnx_name = next(n for n in res if "onnx" in n)
    assert _run(["evaluate", "--checkpoint", str(ck), *common, "--json", "--no-baselines"]) == 0
    rep2 = json.loads(capsys.readouterr().out)
    (ck_name,) = rep2["fovs"]["full"]["results"]
    # the same model through onnxruntime and torch: the same table
    assert rep2["fovs"]["full"]["results"][ck_name]["pos_mean_cm"] == pytest.approx(
        res[onnx_name]["pos_mean_cm"], abs=0.01
    )
    png = tmp_path / "e.png"
    assert (
        _run(
            [
                "evaluate",
                "--baselines-only",
                *common,
                "--plot",
                str(png),
                "--report",
                str(tmp_path / "r.json"),
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "| hold-last |" in out and png.is_file() and json.loads((tmp_path / "r.json").read_text())["fovs"]


def test_cli_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    empty = tmp_path / "empty"
    empty.mkdir()
    assert _run(["evaluate", "--baselines-only", "--data", str(empty)]) == 2
    assert "no session files" in capsys.readouterr().err
    bad = tmp_path / "bad.safetensors"
    bad.write_bytes(b"\x00" * 64)
    assert _run(["evaluate", "--checkpoint", str(bad), "--simulate", "1", "--sim-duration", "5"]) == 2
    assert "bad.safetensors" in capsys.readouterr().err
    # a checkpoint whose config comes from another version (a field this build does not know)
    net = build_network(HoovConfig.tiny())
    ck = tmp_path / "v.safetensors"
    save_checkpoint(ck, net, provenance={}, scores={})
    rewrite_checkpoint(ck, ck, meta_fn=lambda m: {**m, "config": {**m["config"], "future_field": 1}})
    assert _run(["evaluate", "--checkpoint", str(ck), "--simulate", "1", "--sim-duration", "5"]) == 2
    assert "unknown HoovConfig fields" in capsys.readouterr().err
    assert _run(["evaluate", "--onnx", str(tmp_path / "none"), "--simulate", "1"]) == 2
    assert "not found" in capsys.readouterr().err
    assert _run(["evaluate", "--baselines-only", "--simulate", "1", "--fov", "10"]) == 2
    assert "FOV" in capsys.readouterr().err
    assert (
        _run(["train", "--data", str(empty), "--out", str(tmp_path / "o.safetensors"), "--steps", "1"]) == 2
    )
    assert "no session files" in capsys.readouterr().err


def test_cli_train_tiny_simulated(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "t.safetensors"
    argv = ["train", "--simulate", "3", "--sim-seed", "4", "--sim-duration", "10", "--config", "tiny",
            "--steps", "3", "--out", str(out), "--no-progress", "--max-tokens", "32", "--batch-tokens", "128",
            "--threads", "1", "--fov-aug", "0"]  # fmt: skip
    rc = _run(argv)
    cap = capsys.readouterr()
    if rc == 2 and "no training windows" in cap.err:
        pytest.fail("the simulated train split had no windows; pick another seed")
    assert rc == 0, cap.err
    assert out.is_file() and "3 steps" in cap.out
