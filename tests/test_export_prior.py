"""Export of networks with the kinematic prior: the fused reference step carries ``elbow`` and adds the
prior (== the model's step), and both variants export through ``run_export`` with fp32 parity, and run in
the runtime's StepEngine (state passed by name)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import onnx
import pytest
import tomllib
import torch
from helpers import FP32_PROFILE, fused_closed_loop

from hoov_edge.export.evalset import WindowSet, simulated_windows
from hoov_edge.export.graphs import FusedReferenceInit, FusedReferenceStep, to_model_state
from hoov_edge.export.profiles import parse_profile
from hoov_edge.export.report import ort_step_poses, run_export, torch_poses
from hoov_edge.model import HoovConfig, build_network
from hoov_edge.model.checkpoint import save_checkpoint

torch.set_num_threads(1)


def _net(variant: str = "reference", **changes: object) -> torch.nn.Module:
    torch.manual_seed(0)
    net = build_network(HoovConfig.tiny(variant, kinematic_prior=True, **changes)).eval()
    g = torch.Generator().manual_seed(5)
    net.set_normalisation(
        x_mean=0.2 * torch.randn(21, generator=g),
        x_std=torch.rand(21, generator=g) + 0.5,
        s_mean=0.2 * torch.randn(18, generator=g),
        s_std=torch.rand(18, generator=g) + 0.5,
        y_mean=0.1 * torch.randn(9, generator=g),
        y_std=0.3 * torch.rand(9, generator=g) + 0.2,
    )
    return net


@pytest.mark.parametrize("cache", ["fifo", "ring"])
@pytest.mark.parametrize("head_layers", [3, 1])
def test_fused_step_with_prior_equals_model_step(cache: str, head_layers: int) -> None:
    net = _net(head_layers=head_layers)
    fs, fi = FusedReferenceStep(net, cache), FusedReferenceInit(net)
    assert "elbow" in fs.names and fs.state_spec()["elbow"] == ((1, 3), torch.float32)
    g = torch.Generator().manual_seed(1)
    r = fused_closed_loop(net, fs, fi, 2 * net.cfg.window_tokens + 1, g)
    s, x, st, names, fst, worst = r["s"], r["x"], r["st"], r["names"], r["fst"], r["worst"]
    with torch.no_grad():
        mapped = to_model_state(net, dict(zip(names, fst, strict=True)), True, cache)
        # the prior really is in the fused output: the same weights without it give other poses
        bare = build_network(net.cfg.replace(kinematic_prior=False)).eval()
        bare.load_state_dict(net.state_dict())
        plain_init = FusedReferenceInit(bare)(s)
        plain = FusedReferenceStep(bare, cache)(x, *plain_init)[0]
        first = fs(x, *fi(s))[0]
        assert float((plain - first).abs().max()) > 1e-2
    assert worst < 1e-5
    assert torch.equal(mapped["elbow"], st["elbow"])
    for n in names:
        assert torch.allclose(mapped[n].float(), st[n].float(), atol=1e-5), n


@pytest.fixture(scope="module")
def windows() -> WindowSet:
    return simulated_windows(1, 3, duration=14.0, max_tokens=40)


@pytest.mark.parametrize("variant", ["reference", "rmt"])
def test_prior_networks_export_with_parity_and_run_in_the_engine(
    variant: str,
    windows: WindowSet,
    tmp_path: Path,
) -> None:
    from hoov_edge.runtime.engine import StepEngine, offline_step_poses

    net = _net(variant)
    ckpt = tmp_path / f"{variant}.safetensors"
    save_checkpoint(ckpt, net, provenance={"trained": False, "note": "UNTRAINED test network"}, scores={})
    text = FP32_PROFILE if variant == "reference" else FP32_PROFILE.replace(', "full"]', "]")
    prof = parse_profile(tomllib.loads(text), "prior.toml")
    out = tmp_path / "out"
    run_export(ckpt, prof, out, quiet=True, windows=windows, latency=False)
    rep = json.loads((out / "report.json").read_text())
    assert rep["passed"] is True
    for key, val in rep["parity_fp32"].items():
        if key.endswith("_vs_torch") or key == "step_vs_full":
            assert val <= 1e-4, key
    md = {p.key: p.value for p in onnx.load(str(out / "step.onnx"), load_external_data=False).metadata_props}
    state = [e["name"] for e in json.loads(md["hoov.state"])]
    assert state[-1] == "elbow" and json.loads(md["hoov.config"])["kinematic_prior"] is True
    eng = StepEngine.from_dir(out)
    for w in windows.windows:
        poses = offline_step_poses(eng, w.x, w.s)
        sp, _ = ort_step_poses(out / "init.onnx", out / "step.onnx", w)
        window = net.cfg.window_tokens if variant == "reference" else None
        tp = torch_poses(net, w, window)
        assert np.abs(poses - sp).max() < 1e-6
        assert np.abs(sp - tp).max() <= 1e-4


def test_prior_step_graph_runs_on_qnn_htp(windows: WindowSet, tmp_path: Path) -> None:
    """The prior's extra ops (Gram-Schmidt: ReduceSum, Sqrt, Clip/Max, Div; Slice/Concat) quantise and run
    whole on the QNN HTP backend (the simulator on x86), matching the CPU graph."""
    pytest.importorskip("onnxruntime_qnn")
    from hoov_edge.export.qnn import check_qnn_step
    from hoov_edge.export.quantize import collect_step_feeds, quantize_qdq

    ckpt = tmp_path / "ref.safetensors"
    save_checkpoint(ckpt, _net(), provenance={"trained": False}, scores={})
    prof = parse_profile(tomllib.loads(FP32_PROFILE.replace(', "full"]', "]")), "prior.toml")
    out = tmp_path / "out"
    run_export(ckpt, prof, out, quiet=True, windows=windows, latency=False)
    cal = simulated_windows(1, 11, duration=20.0, max_tokens=40)
    feeds, _ = collect_step_feeds(out / "init.onnx", out / "step.onnx", cal.windows, 60, seed=1)
    assert "state_in.elbow" in feeds[0]
    dst = tmp_path / "step_qnn.onnx"
    quantize_qdq(
        out / "step.onnx",
        dst,
        feeds,
        activation="u16",
        weight="u8",
        scheme="qnn",
        per_channel=False,
        output_range=(-2.0, 2.0),
    )
    res = check_qnn_step(dst, feeds[:3], tolerance=0.02, fp32_step=out / "step.onnx")
    assert res.accepted, res.error
    assert res.providers[0] == "QNNExecutionProvider"
    assert res.passed and res.max_abs_pose_vs_cpu <= 0.02 and res.closed_loop_max_abs_pose_vs_cpu <= 0.02
    assert res.max_abs_pose_vs_fp32 < 0.05
