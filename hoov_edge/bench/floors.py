"""What one CPU core can do for a step graph at best: the weight-streaming floors (``bench export --floors``).

A batch-1 step multiplies one token row by every weight matrix once, so its matrix work is a chain of
matrix-vector products: it cannot run faster than the core can read the weights. Three measurements on the
step graph's own weight shapes (random values; the time does not depend on them):

* ``gemv_fp32``: numpy's matrix-vector product over the same fp32 bytes (the core's streaming rate, the
  floor for any fp32 kernel);
* ``ort_fp32``: onnxruntime (1 thread) running only the step's MatMul/Gemm chain in fp32;
* ``ort_int8``: the same chain after INT8 dynamic quantisation (``DynamicQuantizeMatMul``).

The rest of a step (attention over the cache, norms, the cache update, the conv im2col) comes on top.
"""

from __future__ import annotations

import os
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

from hoov_edge.export.quantize import cpu_session, quantize_int8_dynamic


def weight_shapes(step_path: str | os.PathLike[str]) -> list[tuple[int, int]]:
    """(in, out) of every MatMul/Gemm with a constant weight in a step graph, in graph order."""
    m = onnx.load(str(step_path), load_external_data=False)
    inits = {i.name: tuple(i.dims) for i in m.graph.initializer}
    shapes: list[tuple[int, int]] = []
    for n in m.graph.node:
        if n.op_type not in ("MatMul", "Gemm") or len(n.input) < 2 or n.input[1] not in inits:
            continue
        dims = inits[n.input[1]]
        if len(dims) != 2:
            continue
        trans_b = any(a.name == "transB" and a.i == 1 for a in n.attribute) if n.op_type == "Gemm" else False
        shapes.append((dims[1], dims[0]) if trans_b else (dims[0], dims[1]))
    return shapes


def _chain_model(shapes: list[tuple[int, int]], seed: int = 0) -> onnx.ModelProto:
    """Independent MatMuls (one input row each), summed into one output so none is dead code."""
    rng = np.random.default_rng(seed)
    nodes, inits, inputs = [], [], []
    outs = []
    for i, (a, b) in enumerate(shapes):
        inits.append(numpy_helper.from_array((rng.normal(size=(a, b)) * 0.05).astype(np.float32), f"w{i}"))
        inputs.append(helper.make_tensor_value_info(f"x{i}", TensorProto.FLOAT, [1, a]))
        nodes.append(helper.make_node("MatMul", [f"x{i}", f"w{i}"], [f"y{i}"]))
        nodes.append(helper.make_node("ReduceSum", [f"y{i}"], [f"r{i}"], keepdims=0))
        outs.append(f"r{i}")
    nodes.append(helper.make_node("Sum", outs, ["total"]))
    graph = helper.make_graph(
        nodes, "weight_chain", inputs, [helper.make_tensor_value_info("total", TensorProto.FLOAT, [])], inits
    )
    return helper.make_model(graph, opset_imports=[helper.make_opsetid("", 18)])


def _median_ms(fn: Callable[..., object], runs: int, warmup: int = 20) -> float:
    for _ in range(warmup):
        fn()
    ts = []
    for _ in range(runs):
        t0 = time.perf_counter_ns()
        fn()
        ts.append((time.perf_counter_ns() - t0) / 1e6)
    return float(np.median(ts))


def measure_floors(step_path: str | os.PathLike[str], runs: int = 300) -> dict[str, float]:
    """The three floors for the weight shapes of ``step_path`` (see the module docstring)."""
    shapes = weight_shapes(step_path)
    if not shapes:
        raise ValueError(f"{step_path}: no MatMul/Gemm with a constant 2-D weight")
    rng = np.random.default_rng(1)
    ws = [rng.normal(size=(b, a)).astype(np.float32) for a, b in shapes]  # row-major (out, in): A @ x
    xs = [rng.normal(size=a).astype(np.float32) for a, _ in shapes]
    n_bytes = int(sum(w.nbytes for w in ws))

    def gemv() -> None:
        for w, x in zip(ws, xs, strict=True):
            w @ x

    out: dict[str, float] = {
        "matrices": len(shapes),
        "weights_mb_fp32": n_bytes / 1e6,
        "macs": int(sum(a * b for a, b in shapes)),
    }
    out["gemv_fp32_ms"] = _median_ms(gemv, runs)
    out["stream_gb_s"] = n_bytes / (out["gemv_fp32_ms"] * 1e-3) / 1e9
    feeds = {f"x{i}": rng.normal(size=(1, a)).astype(np.float32) for i, (a, _) in enumerate(shapes)}
    with tempfile.TemporaryDirectory(prefix="hoov-floors-") as td:
        f32, i8 = Path(td) / "chain.onnx", Path(td) / "chain_int8.onnx"
        onnx.save(_chain_model(shapes), str(f32))
        quantize_int8_dynamic(f32, i8, quantize_pe_table=False)
        for key, path in (("ort_fp32_ms", f32), ("ort_int8_ms", i8)):
            sess = cpu_session(path)
            out[key] = _median_ms(lambda s=sess: s.run(None, feeds), runs)
    return out


def format_floors(f: dict[str, float]) -> str:
    return (
        f"weight floors of the step ({f['matrices']} weight matrices, {f['macs'] / 1e6:.2f} M MACs, "
        f"{f['weights_mb_fp32']:.1f} MB fp32), 1 thread: numpy fp32 matrix-vector {f['gemv_fp32_ms']:.3f} ms "
        f"({f['stream_gb_s']:.1f} GB/s); onnxruntime MatMul chain fp32 {f['ort_fp32_ms']:.3f} ms, "
        f"INT8 dynamic {f['ort_int8_ms']:.3f} ms (the rest of a step comes on top)"
    )
