"""What the QNN HTP target changes to keep HTP and the CPU provider in agreement (docs/export.md, "QNN HTP"):
the single-query cache attention as Mul + ReduceSum (``attention = "elementwise"``), symmetric uint8
weights, and a CPU reference session that computes the QDQ arithmetic as written (``exact=True``)."""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any

import numpy as np
import onnx
import pytest
import torch
from onnx import TensorProto, helper
from onnx import numpy_helper as nh

from hoov_edge.export.graphs import ATTENTION_MODES, FusedReferenceInit, FusedReferenceStep, FusedRMTStep
from hoov_edge.export.onnx_export import export_graph, read_metadata
from hoov_edge.export.profiles import ProfileError, parse_profile, resolve_profile, validate
from hoov_edge.export.quantize import convert_precision, cpu_session, quantize_qdq
from hoov_edge.model import HoovConfig, build_network

torch.set_num_threads(1)


def _ref() -> torch.nn.Module:
    torch.manual_seed(0)
    return build_network(HoovConfig.tiny()).eval()


def test_elementwise_attention_is_the_same_maths_for_both_variants() -> None:
    g = torch.Generator().manual_seed(2)
    s = torch.randn(1, 5, 18, generator=g)
    ref = _ref()
    torch.manual_seed(1)
    rmt = build_network(HoovConfig.tiny("rmt", rmt_segment=4, rmt_memory=3)).eval()
    with torch.no_grad():
        for net, make in (
            (ref, lambda n, a: FusedReferenceStep(n, "fifo", attention=a)),
            (rmt, lambda n, a: FusedRMTStep(n, one_graph=True, attention=a)),
        ):
            a, b = make(net, "matmul"), make(net, "elementwise")
            st = FusedReferenceInit(net)(s)  # the fused steps' state layout, both variants
            sa, sb, worst = st, st, 0.0
            for _ in range(3 * 8 + 1):  # past the KV window / over several RMT segment boundaries
                x = 2.0 * torch.randn(1, 8, 21, generator=g)
                oa, ob = a(x, *sa), b(x, *sb)
                sa, sb = oa[1:], ob[1:]
                worst = max(worst, float((oa[0] - ob[0]).abs().max()))
            assert worst < 1e-5, net.variant
    with pytest.raises(ValueError, match="attention must be one of"):
        FusedReferenceStep(ref, "fifo", attention="flash")
    assert ATTENTION_MODES == ("matmul", "elementwise")


def test_elementwise_export_has_no_activation_matmul(tmp_path: Path) -> None:
    net = _ref()
    for att in ATTENTION_MODES:
        export_graph(net, "step", tmp_path / f"{att}.onnx", cache="fifo", attention=att)
    meta = read_metadata(tmp_path / "elementwise.onnx")
    assert meta["hoov.step_impl"] == "fused-fifo-convgemm-attnelementwise"
    assert read_metadata(tmp_path / "matmul.onnx")["hoov.step_impl"] == "fused-fifo-convgemm"

    def act_matmuls(path: Path) -> int:
        m = onnx.load(str(path))
        consts = {i.name for i in m.graph.initializer} | {
            o for n in m.graph.node if n.op_type == "Constant" for o in n.output
        }
        return sum(1 for n in m.graph.node if n.op_type == "MatMul" and not (set(n.input) & consts))

    assert act_matmuls(tmp_path / "matmul.onnx") == 2 * net.cfg.n_layers  # q K^T and p V per layer
    assert act_matmuls(tmp_path / "elementwise.onnx") == 0


def test_qnn_htp_profile_settings_and_their_validation() -> None:
    p = resolve_profile("qnn-htp")
    assert p.export.attention == "elementwise" and p.quantization.weight_symmetric is True
    assert p.export_kwargs("reference")["attention"] == "elementwise"
    assert resolve_profile("cpu-int8").export.attention == "matmul"
    with pytest.raises(ProfileError, match=r"export\.attention"):
        validate(dataclasses.replace(p, export=dataclasses.replace(p.export, attention="flash")))
    with pytest.raises(ProfileError, match="weight_symmetric must be true/false"):
        parse_profile({"name": "x", "precision": "qdq", "quantization": {"weight_symmetric": "yes"}})


def _u16_matmul_model(path: Path, w: np.ndarray) -> None:
    x = helper.make_tensor_value_info("x", TensorProto.FLOAT, [1, w.shape[0]])
    y = helper.make_tensor_value_info("y", TensorProto.FLOAT, [1, w.shape[1]])
    g = helper.make_graph(
        [helper.make_node("MatMul", ["x", "w"], ["y"])], "mm", [x], [y], [nh.from_array(w, "w")]
    )
    onnx.save(helper.make_model(g, opset_imports=[helper.make_opsetid("", 18)]), str(path))


def _qdq(v: np.ndarray, scale: np.ndarray, zero: np.ndarray, hi: int) -> np.ndarray:
    z = zero.astype(np.float64)
    return (np.clip(np.rint(v / scale.astype(np.float64)) + z, 0, hi) - z) * scale.astype(np.float64)


def test_exact_cpu_session_computes_the_qdq_arithmetic(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    w = (0.3 * rng.standard_normal((64, 64))).astype(np.float32)
    src, dst = tmp_path / "mm.onnx", tmp_path / "mm_qdq.onnx"
    _u16_matmul_model(src, w)
    feeds = [{"x": (2.0 * rng.standard_normal((1, 64))).astype(np.float32)} for _ in range(16)]
    quantize_qdq(
        src, dst, feeds, activation="u16", weight="u8", scheme="qnn", per_channel=False, weight_symmetric=True
    )
    init = {i.name: nh.to_array(i) for i in onnx.load(str(dst)).graph.initializer}
    assert int(init["w_zero_point"]) == 128  # symmetric uint8 weights
    wq = (init["w_quantized"].astype(np.float64) - 128.0) * init["w_scale"].astype(np.float64)
    exact = cpu_session(dst, exact=True)
    for f in feeds[:6]:
        # the QDQ model's arithmetic: 16-bit input, dequantised weights, float MatMul, 16-bit output (clipped)
        xq = _qdq(f["x"].astype(np.float64), init["x_scale"], init["x_zero_point"], 65535)
        want = _qdq(xq @ wq, init["y_scale"], init["y_zero_point"], 65535)
        # float32 accumulation may round across one output step, never more
        assert np.abs(exact.run(None, f)[0] - want).max() <= 1.01 * float(init["y_scale"])


@pytest.fixture(scope="module")
def tiny_qnn(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[dict], Any]:
    """The tiny reference exported with the qnn-htp profile's settings and quantised as it does:
    (folder with init.onnx / step.onnx / step_qdq.onnx, calibration feeds, the windows they came from)."""
    from hoov_edge.export.quantize import collect_step_feeds
    from hoov_edge.export.report import _simulated_set

    d = tmp_path_factory.mktemp("tiny_qnn")
    p = resolve_profile("qnn-htp")
    net = _ref()
    for gname in ("init", "step"):
        export_graph(net, gname, d / f"{gname}.onnx", **p.export_kwargs("reference"))
    ws = _simulated_set(dataclasses.replace(p.calibration, sessions=1, max_tokens=32))
    feeds, _ = collect_step_feeds(d / "init.onnx", d / "step.onnx", ws.windows, 64, 0)
    convert_precision(p, d / "step.onnx", d / "step_qdq.onnx", feeds)  # as the export does
    return d, feeds, ws


def test_elementwise_step_passes_the_htp_check(tiny_qnn: tuple[Path, list[dict], Any]) -> None:
    pytest.importorskip("onnxruntime_qnn")
    from hoov_edge.export.qnn import check_qnn_step

    d, feeds, _ = tiny_qnn
    res = check_qnn_step(d / "step_qdq.onnx", feeds[:3], tolerance=0.02, fp32_step=d / "step.onnx")
    assert res.accepted, res.error
    assert res.passed and res.max_abs_pose_vs_cpu <= 0.02 and res.closed_loop_max_abs_pose_vs_cpu <= 0.02


def test_exact_engine_runs_the_qdq_graph_as_written(tiny_qnn: tuple[Path, list[dict], Any]) -> None:
    from hoov_edge.runtime.engine import StepEngine

    assert resolve_profile("qnn-htp").scores_exact_qdq
    assert (
        not resolve_profile("cpu-qdq").scores_exact_qdq and not resolve_profile("cpu-int8").scores_exact_qdq
    )
    d, feeds, ws = tiny_qnn
    q = d / "step_qdq.onnx"
    eng = StepEngine(d / "init.onnx", q, exact=True)
    sess = cpu_session(q, exact=True)
    outs = [o.name for o in sess.get_outputs()]
    w = ws.windows[0]
    eng.reset(w.s.reshape(5, -1))
    feed = {k: v for k, v in feeds[0].items() if k.startswith("state_in.")}
    for k in range(4):  # the engine's closed loop == a hand loop over the exact CPU session, bit for bit
        x8 = w.x[8 * k : 8 * k + 8].astype(np.float32)
        got = eng.step(x8)
        r = sess.run(outs, {"x": x8[None], **feed})
        assert np.array_equal(got, r[0][0].astype(got.dtype))
        feed = {"state_in." + n.removeprefix("state_out."): v for n, v in zip(outs[1:], r[1:], strict=True)}
