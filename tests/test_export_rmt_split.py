"""The RMT step as two graphs (token step + segment boundary), run by the runtime's engine."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import torch

from hoov_edge.export.onnx_export import count_macs, export_graph, read_metadata
from hoov_edge.export.profiles import ProfileError, resolve_profile, validate
from hoov_edge.model import HoovConfig, HoovRMT
from hoov_edge.runtime.engine import ModelError, StepEngine


@pytest.fixture(scope="module")
def rmt(tmp_path_factory: pytest.TempPathFactory) -> tuple[HoovRMT, Path, Path, Path]:
    torch.set_num_threads(1)
    torch.manual_seed(3)
    net = HoovRMT(HoovConfig.tiny("rmt", rmt_segment=4, rmt_memory=3)).eval()
    split = tmp_path_factory.mktemp("split")
    unfused = tmp_path_factory.mktemp("unfused")
    one = tmp_path_factory.mktemp("one")
    for g in ("init", "step", "segment"):
        export_graph(net, g, split / f"{g}.onnx", split_segment=True)
        export_graph(net, g, unfused / f"{g}.onnx", split_segment=True, fused=False)
    for g in ("init", "step"):
        export_graph(net, g, one / f"{g}.onnx")
    return net, split, one, unfused


def test_split_engine_equals_torch_over_several_segments(rmt: tuple[HoovRMT, Path, Path, Path]) -> None:
    net, split, one, unfused = rmt
    n_tok = 4 * 4 + 3
    x, s = torch.randn(1, 8 * n_tok, 21), torch.randn(1, 5, 18)
    with torch.no_grad():
        ref = net(x, s)[0].double().numpy()
    for d in (split, one, unfused):  # fused token step, one-graph step, the model's own token step
        eng = StepEngine.from_dir(d)
        eng.reset(s.numpy()[0])
        poses = np.stack([eng.step(x[0, 8 * i : 8 * i + 8].numpy()) for i in range(n_tok)])
        assert np.abs(poses - ref).max() < 1e-4, d
    eng = StepEngine.from_dir(split)
    assert eng.segment_tokens == 4
    eng.reset(s.numpy()[0])
    for i in range(4):
        eng.step(x[0, 8 * i : 8 * i + 8].numpy())
    assert eng.pending and eng.segments == 0  # boundary due after the 4th token, not yet run
    st = eng.state()  # applies it
    assert not eng.pending and eng.segments == 1 and int(st["p"][0]) == 0


def test_split_step_is_the_token_half(rmt: tuple[HoovRMT, Path, Path, Path]) -> None:
    _, split, one, _ = rmt
    meta = read_metadata(split / "step.onnx")
    assert meta["hoov.step_impl"] == "fused-split-convgemm"
    assert meta["hoov.segment_graph"] == "segment.onnx" and meta["hoov.segment_tokens"] == "4"
    assert "hoov.segment_graph" not in read_metadata(one / "step.onnx")
    token, whole = count_macs(split / "step.onnx")["total"], count_macs(one / "step.onnx")["total"]
    seg = count_macs(split / "segment.onnx")["total"]
    assert token < 0.5 * whole  # the one-graph step pays the boundary in every step
    assert token + seg / 4 < whole


def test_scatter_cache_token_step_runs_in_place(
    rmt: tuple[HoovRMT, Path, Path, Path], tmp_path: Path
) -> None:
    """cache='scatter': token p of a segment goes to slot M + p by ScatterND; the engine binds the KV
    caches in place (the segment graph via a scratch copy) and the poses and states equal the FIFO step's
    over several segments, the state mapped back to the model's layout by ``to_model_state``."""
    from hoov_edge.export.graphs import FusedRMTStep, to_model_state

    net, split, _, _ = rmt
    sc = tmp_path / "scatter"
    sc.mkdir()
    for g in ("init", "step", "segment"):
        export_graph(net, g, sc / f"{g}.onnx", split_segment=True, cache="scatter")
    assert read_metadata(sc / "step.onnx")["hoov.step_impl"] == "fused-split-scatter-convgemm"
    kv = {f"{kv}{i}" for i in range(net.cfg.n_layers) for kv in "kv"}
    n_tok = 3 * 4 + 2
    x, s = torch.randn(1, 8 * n_tok, 21), torch.randn(1, 5, 18)
    engines = {d: StepEngine.from_dir(d) for d in (split, sc)}
    assert engines[sc].inplace == kv and not engines[split].inplace
    for e in engines.values():
        e.reset(s.numpy()[0])
    for i in range(n_tok):
        poses = [e.step(x[0, 8 * i : 8 * i + 8].numpy()) for e in engines.values()]
        assert np.abs(poses[0] - poses[1]).max() < 1e-5, i
        if i in (1, 3, 4, 9):  # mid-segment, at a boundary (pending), just after one
            fifo, scat = (
                to_model_state(net, {k: torch.from_numpy(v) for k, v in e.state().items()}, True, c)
                for e, c in ((engines[split], "fifo"), (engines[sc], "scatter"))
            )
            for k in fifo:
                assert torch.allclose(fifo[k].float(), scat[k].float(), atol=1e-5), (i, k)
    assert engines[sc].segments == engines[split].segments == 3
    with pytest.raises(ValueError, match="split RMT step"):
        FusedRMTStep(net, one_graph=True, cache="scatter")
    # L = 6: the load check (12 steps, one boundary run) ends on the other ping-pong buffer set
    torch.manual_seed(5)
    net6 = HoovRMT(HoovConfig.tiny("rmt", rmt_segment=6, rmt_memory=2)).eval()
    d6 = tmp_path / "scatter6"
    d6.mkdir()
    for g in ("init", "step", "segment"):
        export_graph(net6, g, d6 / f"{g}.onnx", split_segment=True, cache="scatter")
    assert StepEngine.from_dir(d6).inplace == kv


def test_split_engine_needs_its_segment_graph(rmt: tuple[HoovRMT, Path, Path, Path], tmp_path: Path) -> None:
    _, split, _, _ = rmt
    for g in ("init", "step"):
        (tmp_path / f"{g}.onnx").write_bytes((split / f"{g}.onnx").read_bytes())
    with pytest.raises(ModelError, match=r"segment\.onnx"):
        StepEngine.from_dir(tmp_path)


def test_profiles_split_rmt_only() -> None:
    p = resolve_profile("cpu-int8")
    assert p.export.rmt_split
    assert p.graphs_for("reference") == ("init", "step", "full")
    assert p.graphs_for("rmt") == ("init", "step", "segment", "full")
    assert "segment" in p.converted_graphs("rmt") and "segment" not in p.converted_graphs("reference")
    q = resolve_profile("cpu-qdq")
    bad = dataclasses.replace(q, export=dataclasses.replace(q.export, rmt_split=True))
    with pytest.raises(ProfileError, match="rmt_split"):
        validate(bad)


def test_zoo_table_lists_every_export(tmp_path: Path) -> None:
    import json

    from hoov_edge.export.cli import zoo_table

    rep = {
        "profile": {"name": "cpu-int8", "precision": "int8-dynamic"},
        "graphs": {"step": {"size_mb": 5.7}, "segment": {"size_mb": 7.1}},
        "latency": {
            "step": {"median_ms": 0.7, "p99_ms": 1.2, "segment_median_ms": 2.3, "amortised_mean_ms": 0.9}
        },
        "accuracy": {"target": {"mean_pos_cm": 16.5}, "mean_pos_delta_cm": 0.08, "rot_delta_deg": 0.06},
    }
    d = tmp_path / "hoov-rmt" / "cpu-int8"
    d.mkdir(parents=True)
    (d / "report.json").write_text(json.dumps(rep))
    bad = dict(
        rep, passed=False, thresholds=[{"name": "step graph size (MB)", "passed": False, "gate": True}]
    )
    f = tmp_path / "hoov-rmt" / "cpu-qdq.failed"
    f.mkdir()
    (f / "report.json").write_text(json.dumps(bad))
    h = tmp_path / "hoov-rmt" / "qnn-htp"
    h.mkdir()
    (h / "report.json").write_text(
        json.dumps(dict(rep, qnn={"accepted": True, "max_abs_pose_vs_cpu": 0.0123}))
    )
    table = zoo_table(tmp_path).splitlines()
    assert len(table) == 5
    assert "**FAILED**: step graph size (MB)" in table[3]
    assert "HTP: whole graph accepted, max \\|HTP - CPU QDQ\\| 0.012" in table[4]
    assert "| hoov-rmt | cpu-int8 (int8-dynamic) | step 5.70, segment 7.10 |" in table[2]
    assert "segment 2.30 every L; mean 0.900" in table[2] and "16.50 cm (+0.080)" in table[2]


def test_one_graph_rmt_step_runs_wholly_on_qnn_htp(rmt: tuple[HoovRMT, Path, Path, Path]) -> None:
    """The one-graph RMT step (fused, the NPU build) is accepted whole by the HTP backend with CPU fallback
    disabled, across a segment boundary, and agrees with the CPU provider on the same QDQ model."""
    pytest.importorskip("onnxruntime_qnn")
    from hoov_edge.export.qnn import check_qnn_step
    from hoov_edge.export.quantize import collect_step_feeds, quantize_qdq

    net, _, one, _ = rmt
    assert read_metadata(one / "step.onnx")["hoov.step_impl"] == "fused-onegraph-convgemm"

    class W:  # a window: raw X and S
        def __init__(self, seed: int) -> None:
            g = torch.Generator().manual_seed(seed)
            self.x = torch.randn(8 * 10, 21, generator=g).numpy()
            self.s = torch.randn(5, 18, generator=g).numpy()

    feeds, _ = collect_step_feeds(one / "init.onnx", one / "step.onnx", [W(1), W(2)], 12)
    q = one / "step_qnn.onnx"
    quantize_qdq(one / "step.onnx", q, feeds, activation="u16", weight="u8", scheme="qnn", per_channel=False)
    boundary = [f for f in feeds if int(f["state_in.p"][0]) == net.cfg.rmt_segment - 1][:1]
    res = check_qnn_step(q, feeds[:2] + boundary, tolerance=0.05, fp32_step=one / "step.onnx")
    assert res.accepted, res.error
    assert res.providers[0] == "QNNExecutionProvider"
    assert res.steps == 3 and res.max_abs_pose_vs_cpu <= 0.05


def test_kinematic_prior_rmt_exports_match_torch(tmp_path: Path) -> None:
    """With the kinematic prior (state ``elbow``), the fused split and one-graph RMT exports still equal
    the PyTorch network over several segments."""
    torch.manual_seed(9)
    net = HoovRMT(HoovConfig.tiny("rmt", rmt_segment=4, rmt_memory=3, kinematic_prior=True)).eval()
    n_tok = 11
    x, s = torch.randn(1, 8 * n_tok, 21), torch.randn(1, 5, 18)
    with torch.no_grad():
        ref = net(x, s)[0].double().numpy()
    for split in (True, False):
        d = tmp_path / ("split" if split else "one")
        d.mkdir()
        for g in ("init", "step", "segment") if split else ("init", "step"):
            export_graph(net, g, d / f"{g}.onnx", split_segment=split)
        eng = StepEngine.from_dir(d)
        eng.reset(s.numpy()[0])
        poses = np.stack([eng.step(x[0, 8 * i : 8 * i + 8].numpy()) for i in range(n_tok)])
        assert np.abs(poses - ref).max() < 1e-4, split
        assert "elbow" in eng.state()
