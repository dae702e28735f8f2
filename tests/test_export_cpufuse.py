"""onnxruntime's fused CPU operators in the step (``hoov_edge.bench.cpufuse``): the rewrites find every
attention block and residual norm of the fused reference step, and the rewritten graph computes what the
profile's graph computes (fp32 and INT8 dynamic). Measured side by side by ``bench export --fused``."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import onnx
import pytest
import torch

from hoov_edge.bench.cpufuse import MS_DOMAIN, fuse_step, fuse_step_file
from hoov_edge.export.onnx_export import export_graph, inplace_states, read_metadata
from hoov_edge.export.quantize import quantize_int8_dynamic
from hoov_edge.model import HoovConfig, HoovReference
from hoov_edge.runtime.engine import StepEngine


@pytest.fixture(scope="module")
def scatter(tmp_path_factory: pytest.TempPathFactory) -> Path:
    torch.set_num_threads(1)
    torch.manual_seed(11)
    net = HoovReference(HoovConfig.tiny(window_tokens=12)).eval()
    d = tmp_path_factory.mktemp("scatter")
    for g in ("init", "step"):
        export_graph(net, g, d / f"{g}.onnx", cache="scatter")
    export_graph(net, "full", d / "full.onnx", opset=18, full_window=None)
    return d


def _poses(init: Path, step: Path, n: int = 40) -> np.ndarray:
    rng = np.random.default_rng(2)
    eng = StepEngine(init, step)
    eng.reset(rng.normal(size=(5, 18)))
    return np.stack([eng.step(rng.normal(size=(8, 21))) for _ in range(n)])  # 40 > window: slots wrap


def test_fusion_rewrites_every_attention_and_residual_norm(scatter: Path) -> None:
    m = onnx.load(str(scatter / "step.onnx"))
    before = Counter(n.op_type for n in m.graph.node)
    counts = fuse_step(m)
    after = Counter(n.op_type for n in m.graph.node)
    layers = HoovConfig.tiny().n_layers
    assert counts == {"MultiHeadAttention": layers, "SkipLayerNormalization": 2 * layers}
    assert after["MultiHeadAttention"] == layers and after["Softmax"] == 0 and after["Transpose"] == 0
    assert after["SkipLayerNormalization"] == 2 * layers and after["LayerNormalization"] == 0
    # per layer: Reshape, Transpose, MatMul, Add, Softmax, MatMul -> Reshape + MHA; 2 x (Add + LN) -> 2 SLN
    assert sum(before.values()) - sum(after.values()) == layers * (4 + 2)
    assert any(o.domain == MS_DOMAIN for o in m.opset_import)
    onnx.checker.check_model(m)
    assert inplace_states(m) == ["k0", "v0", "k1", "v1"]  # the caches stay updated in place
    assert fuse_step(m) == {"MultiHeadAttention": 0, "SkipLayerNormalization": 0}  # nothing left to match


def test_fused_step_equals_the_profile_step(scatter: Path, tmp_path: Path) -> None:
    fused = tmp_path / "step.onnx"
    fuse_step_file(scatter / "step.onnx", fused)
    assert read_metadata(fused) == read_metadata(scatter / "step.onnx")
    ref = _poses(scatter / "init.onnx", scatter / "step.onnx")
    np.testing.assert_allclose(_poses(scatter / "init.onnx", fused), ref, rtol=0, atol=1e-5)
    eng = StepEngine(scatter / "init.onnx", fused)
    assert eng.inplace == frozenset({"k0", "v0", "k1", "v1"})
    # INT8 dynamic of the fused fp32 graph: the same quantised products, so within INT8's own spread
    q_ref, q_fused = tmp_path / "q_ref.onnx", tmp_path / "q_fused.onnx"
    quantize_int8_dynamic(scatter / "step.onnx", q_ref)
    quantize_int8_dynamic(fused, q_fused)
    ops = Counter(n.op_type for n in onnx.load(str(q_fused)).graph.node)
    assert ops["MultiHeadAttention"] == 2 and ops["MatMulInteger"] > 0
    a, b = _poses(scatter / "init.onnx", q_ref), _poses(scatter / "init.onnx", q_fused)
    assert np.abs(a - b).max() < 0.02 * max(1.0, float(np.abs(a).max()))


def test_elementwise_attention_is_not_matched(tmp_path: Path) -> None:
    """The NPU form of the attention (fifo cache, Mul + ReduceSum: the qnn-htp profile's) is no
    MultiHeadAttention pattern: the rewrite needs the two MatMuls over the caches."""
    torch.manual_seed(12)
    net = HoovReference(HoovConfig.tiny(window_tokens=12)).eval()
    for g in ("init", "step"):
        export_graph(net, g, tmp_path / f"{g}.onnx", cache="fifo", attention="elementwise")
    m = onnx.load(str(tmp_path / "step.onnx"))
    assert fuse_step(m)["MultiHeadAttention"] == 0  # Mul + ReduceSum attention: not the MatMul pattern


def test_side_by_side_times_every_graph_and_floor_per_round(scatter: Path, tmp_path: Path) -> None:
    from hoov_edge.bench.floors import format_side_by_side, side_by_side

    fused = tmp_path / "step.onnx"
    fuse_step_file(scatter / "step.onnx", fused)
    init, step = scatter / "init.onnx", scatter / "step.onnx"
    sbs = side_by_side(
        {"plain": (init, step), "fused": (init, fused)},
        step,
        rounds=3,
        block=4,
        marks_s=(0.1, 1.0),
        marked=("plain",),
        full=(scatter / "full.onnx", (0.1, 2.0)),
    )
    floors = {"floor_fp32", "floor_int8", "floor_fp32+attn", "floor_int8+attn"}  # the step has KV caches
    fulls = {"full@0.1s", "full@2s"}
    assert set(sbs.ms) == {"plain", "plain@0.1s", "plain@1s", "fused"} | floors | fulls
    # the full graph over 2 s of tokens costs more than over 0.1 s, in every round's ratio taken together
    assert sbs.ratio("full@2s", "full@0.1s")[0] > 1.0
    assert all(len(v) == 3 and min(v) > 0 for v in sbs.ms.values())
    m, lo, hi = sbs.ratio("fused", "plain")
    assert 0 < lo <= m <= hi
    text = format_side_by_side(sbs, [("fused", "plain"), ("plain", "floor_int8+attn"), ("plain", "nothing")])
    assert "fused / plain" in text and "plain / floor_int8+attn" in text
    assert "nothing" not in text  # a pair whose graph was not timed is left out, not an error


def test_optimized_ops_count_the_graph_onnxruntime_runs(scatter: Path, tmp_path: Path) -> None:
    from hoov_edge.bench.floors import format_ops, optimized_ops, weight_shapes

    q = tmp_path / "q.onnx"
    quantize_int8_dynamic(scatter / "step.onnx", q)
    ops = optimized_ops(q)
    # onnxruntime's own fusion: every DynamicQuantizeLinear + MatMulInteger (+ scale, bias) -> one op
    assert ops["DynamicQuantizeMatMul"] == len(weight_shapes(scatter / "step.onnx"))
    assert "MatMulInteger" not in ops and "DynamicQuantizeLinear" not in ops
    assert sum(ops.values()) < len(onnx.load(str(q)).graph.node)
    assert format_ops("int8", ops).startswith(f"  int8: {sum(ops.values())} nodes")


def test_fused_rmt_token_step_equals_the_profile_step(tmp_path: Path) -> None:
    """The split RMT's token step (cpu-int8's export settings): whatever the rewrites match there computes
    the same poses, across a segment boundary (the segment graph next to each step)."""
    import shutil

    from hoov_edge.export.profiles import resolve_profile
    from hoov_edge.model.rmt import HoovRMT

    torch.manual_seed(13)
    net = HoovRMT(HoovConfig.tiny(variant="rmt")).eval()
    kwargs = resolve_profile("cpu-int8").export_kwargs("rmt")
    assert kwargs["split_segment"]
    plain, fused = tmp_path / "plain", tmp_path / "fused"
    plain.mkdir()
    fused.mkdir()
    for g in ("init", "step", "segment"):
        export_graph(net, g, plain / f"{g}.onnx", **kwargs)
    counts = fuse_step_file(plain / "step.onnx", fused / "step.onnx")
    assert sum(counts.values()) > 0
    shutil.copy2(plain / "segment.onnx", fused / "segment.onnx")
    init = plain / "init.onnx"
    ref, got = _poses(init, plain / "step.onnx"), _poses(init, fused / "step.onnx")
    assert StepEngine(init, fused / "step.onnx").segment_tokens < 40  # the 40 steps cross a boundary
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-5)
