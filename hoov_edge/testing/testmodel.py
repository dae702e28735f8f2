"""A tiny stand-in model that follows the step-graph contract - a TEST FIXTURE, not a tracker.

``build_test_model(DIR)`` writes ``init.onnx`` / ``step.onnx`` (and ``full.onnx``, the same computation
unrolled for a fixed number of tokens) with ``onnx.helper`` so that the runtime, its tests and the
demo can run before (or without) an exported HOOV network. Its poses are a small recurrent function of
the raw features - deterministic, stateful and sensitive to every input - but it was never trained:
its positions are meaningless as tracking. Needs the ``onnx`` package (export extra), never torch.

Structure (normalisation inside the graph, as the contract asks):
    init:  h = tanh(W_s . flatten((s - s_mean) / s_std) + b_s);  buf = 0;  count = 0 (int32)
    step:  z = (x - x_mean) / x_std;  c = mean(concat(buf, z)) over 10 rows;  buf' = last 2 rows of z
           h' = tanh(W_h h + W_x c + b);  pose = W_o h' + b_o + 1e-3 * count;  count' = count + 1
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

HIDDEN = 16
BUF = 2


def _weights(seed: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    f = np.float32
    w = {
        "x_mean": rng.normal(0, 0.1, (21,)).astype(f),
        "x_std": (1.0 + rng.random(21)).astype(f),
        "s_mean": rng.normal(0, 0.1, (90,)).astype(f),
        "s_std": (1.0 + rng.random(90)).astype(f),
        "W_s": rng.normal(0, 0.15, (90, HIDDEN)).astype(f),
        "b_s": rng.normal(0, 0.1, (HIDDEN,)).astype(f),
        "W_h": rng.normal(0, 0.3, (HIDDEN, HIDDEN)).astype(f),
        "W_x": rng.normal(0, 0.4, (21, HIDDEN)).astype(f),
        "b": rng.normal(0, 0.1, (HIDDEN,)).astype(f),
        "W_o": rng.normal(0, 0.05, (HIDDEN, 9)).astype(f),
        # plausible pose: wrist 0.2 m right, 0.3 m down, 0.35 m ahead of the head; 6D near identity
        "b_o": np.array([0.2, -0.3, -0.35, 1, 0, 0, 0, 1, 0], dtype=f),
    }
    return w


def _meta(
    graph: str, state: list[dict[str, object]], sample_rate: float, feature_layout: int
) -> dict[str, str]:
    return {
        "hoov.graph": graph,
        "hoov.variant": "reference",
        "hoov.precision": "fp32",
        "hoov.feature_layout": str(feature_layout),
        "hoov.sample_rate": f"{sample_rate:g}",
        "hoov.step_samples": "8",
        "hoov.state": json.dumps(state),
        "hoov.window_tokens": "0",
        "hoov.checkpoint_sha256": "test-fixture-not-a-checkpoint",
        "hoov.config": json.dumps({"fixture": "hoov_edge.testing.testmodel", "hidden": HIDDEN}),
        "hoov.version": "test-fixture",
    }


def build_test_model(
    out_dir: str | os.PathLike[str],
    seed: int = 0,
    sample_rate: float = 427.0,
    feature_layout: int = 1,
    full_tokens: int = 64,
) -> Path:
    """Write the fixture's init/step/full graphs into ``out_dir``; returns the directory."""
    import onnx
    from onnx import TensorProto, helper, numpy_helper

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    w = _weights(seed)
    state: list[dict[str, object]] = [
        {"name": "h", "shape": [1, HIDDEN], "dtype": "float32"},
        {"name": "buf", "shape": [1, BUF, 21], "dtype": "float32"},
        {"name": "count", "shape": [1], "dtype": "int32"},
    ]
    fl = TensorProto.FLOAT

    def init(name: str, arr: np.ndarray) -> onnx.TensorProto:
        return numpy_helper.from_array(arr, name)

    def const(name: str, arr: np.ndarray) -> onnx.TensorProto:
        return numpy_helper.from_array(np.asarray(arr), name)

    def save(graph: onnx.GraphProto, kind: str) -> None:
        model = helper.make_model(
            graph, opset_imports=[helper.make_opsetid("", 17)], producer_name="hoov-test"
        )
        model.ir_version = 8
        for k, v in _meta(kind, state, sample_rate, feature_layout).items():
            helper.set_model_props(model, {**{p.key: p.value for p in model.metadata_props}, k: v})
        onnx.checker.check_model(model)
        onnx.save(model, str(out / f"{kind}.onnx"))

    def step_nodes(px: str, x: str, h: str, buf: str, count: str, pose: str, h2: str, buf2: str, count2: str):
        p = px
        return [
            helper.make_node("Sub", [x, "x_mean"], [p + "xc"]),
            helper.make_node("Div", [p + "xc", "x_std"], [p + "z"]),
            helper.make_node("Concat", [buf, p + "z"], [p + "cat"], axis=1),
            helper.make_node("ReduceMean", [p + "cat"], [p + "c"], axes=[1], keepdims=0),
            helper.make_node("Slice", [p + "cat", "sl_start", "sl_end", "sl_axis"], [buf2]),
            helper.make_node("MatMul", [h, "W_h"], [p + "hh"]),
            helper.make_node("MatMul", [p + "c", "W_x"], [p + "hx"]),
            helper.make_node("Add", [p + "hh", p + "hx"], [p + "hs"]),
            helper.make_node("Add", [p + "hs", "b"], [p + "hb"]),
            helper.make_node("Tanh", [p + "hb"], [h2]),
            helper.make_node("MatMul", [h2, "W_o"], [p + "o"]),
            helper.make_node("Add", [p + "o", "b_o"], [p + "ob"]),
            helper.make_node("Cast", [count], [p + "cf"], to=fl),
            helper.make_node("Mul", [p + "cf", "k_count"], [p + "ck"]),
            helper.make_node("Add", [p + "ob", p + "ck"], [pose]),
            helper.make_node("Add", [count, "one_i"], [count2]),
        ]

    shared = [
        init("x_mean", w["x_mean"]),
        init("x_std", w["x_std"]),
        init("W_h", w["W_h"]),
        init("W_x", w["W_x"]),
        init("b", w["b"]),
        init("W_o", w["W_o"]),
        init("b_o", w["b_o"]),
        const("sl_start", np.array([8], np.int64)),
        const("sl_end", np.array([8 + BUF], np.int64)),
        const("sl_axis", np.array([1], np.int64)),
        const("k_count", np.array([1e-3], np.float32)),
        const("one_i", np.array([1], np.int32)),
    ]

    # ---- init graph
    g_init = helper.make_graph(
        [
            helper.make_node("Reshape", ["s", "flat_shape"], ["sf"]),
            helper.make_node("Sub", ["sf", "s_mean"], ["sc"]),
            helper.make_node("Div", ["sc", "s_std"], ["sz"]),
            helper.make_node("MatMul", ["sz", "W_s"], ["sh"]),
            helper.make_node("Add", ["sh", "b_s"], ["shb"]),
            helper.make_node("Tanh", ["shb"], ["state_out.h"]),
            helper.make_node("Identity", ["zero_buf"], ["state_out.buf"]),
            helper.make_node("Identity", ["zero_count"], ["state_out.count"]),
        ],
        "hoov_test_init",
        [helper.make_tensor_value_info("s", fl, [1, 5, 18])],
        [
            helper.make_tensor_value_info("state_out.h", fl, [1, HIDDEN]),
            helper.make_tensor_value_info("state_out.buf", fl, [1, BUF, 21]),
            helper.make_tensor_value_info("state_out.count", TensorProto.INT32, [1]),
        ],
        [
            const("flat_shape", np.array([1, 90], np.int64)),
            init("s_mean", w["s_mean"]),
            init("s_std", w["s_std"]),
            init("W_s", w["W_s"]),
            init("b_s", w["b_s"]),
            const("zero_buf", np.zeros((1, BUF, 21), np.float32)),
            const("zero_count", np.zeros((1,), np.int32)),
        ],
    )
    save(g_init, "init")

    # ---- step graph
    g_step = helper.make_graph(
        step_nodes(
            "",
            "x",
            "state_in.h",
            "state_in.buf",
            "state_in.count",
            "pose",
            "state_out.h",
            "state_out.buf",
            "state_out.count",
        ),
        "hoov_test_step",
        [
            helper.make_tensor_value_info("x", fl, [1, 8, 21]),
            helper.make_tensor_value_info("state_in.h", fl, [1, HIDDEN]),
            helper.make_tensor_value_info("state_in.buf", fl, [1, BUF, 21]),
            helper.make_tensor_value_info("state_in.count", TensorProto.INT32, [1]),
        ],
        [
            helper.make_tensor_value_info("pose", fl, [1, 9]),
            helper.make_tensor_value_info("state_out.h", fl, [1, HIDDEN]),
            helper.make_tensor_value_info("state_out.buf", fl, [1, BUF, 21]),
            helper.make_tensor_value_info("state_out.count", TensorProto.INT32, [1]),
        ],
        shared,
    )
    save(g_step, "step")

    # ---- full graph: the init nodes then the step unrolled full_tokens times (fixed T = 8 * full_tokens)
    nodes = [n for n in g_init.node]
    for k in range(full_tokens):
        nodes.append(
            helper.make_node("Slice", ["x", f"t{k}_a", f"t{k}_b", "sl_axis"], [f"t{k}_x"]),
        )
        if k == 0:
            hin, bin_, cin = "state_out.h", "state_out.buf", "state_out.count"
        else:
            hin, bin_, cin = f"t{k - 1}_h", f"t{k - 1}_buf", f"t{k - 1}_count"
        nodes += step_nodes(
            f"t{k}_", f"t{k}_x", hin, bin_, cin, f"t{k}_pose", f"t{k}_h", f"t{k}_buf", f"t{k}_count"
        )
        nodes.append(helper.make_node("Unsqueeze", [f"t{k}_pose", "ax1"], [f"t{k}_p3"]))
    nodes.append(helper.make_node("Concat", [f"t{k}_p3" for k in range(full_tokens)], ["poses"], axis=1))
    extra = [const("ax1", np.array([1], np.int64))]
    for k in range(full_tokens):
        extra += [
            const(f"t{k}_a", np.array([8 * k], np.int64)),
            const(f"t{k}_b", np.array([8 * k + 8], np.int64)),
        ]
    g_full = helper.make_graph(
        nodes,
        "hoov_test_full",
        [
            helper.make_tensor_value_info("x", fl, [1, 8 * full_tokens, 21]),
            helper.make_tensor_value_info("s", fl, [1, 5, 18]),
        ],
        [helper.make_tensor_value_info("poses", fl, [1, full_tokens, 9])],
        list(g_init.initializer) + shared + extra,
    )
    save(g_full, "full")
    return out
