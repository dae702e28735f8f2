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
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import onnx
import onnxruntime as ort
from onnx import TensorProto, helper, numpy_helper

from hoov_edge._types import F32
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


def _chain_feeds(shapes: list[tuple[int, int]], rng: np.random.Generator) -> dict[str, F32]:
    return {f"x{i}": rng.normal(size=(1, a)).astype(np.float32) for i, (a, _) in enumerate(shapes)}


def _chain_graphs(shapes: list[tuple[int, int]], folder: Path) -> tuple[Path, Path]:
    """The fp32 MatMul chain on ``shapes`` and its dynamic INT8 form, written into ``folder``."""
    f32, i8 = folder / "chain.onnx", folder / "chain_int8.onnx"
    onnx.save(_chain_model(shapes), str(f32))
    quantize_int8_dynamic(f32, i8, quantize_pe_table=False)
    return f32, i8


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
    feeds = _chain_feeds(shapes, rng)
    with tempfile.TemporaryDirectory(prefix="hoov-floors-") as td:
        f32, i8 = _chain_graphs(shapes, Path(td))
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


def _block_ms(fn: Callable[[], object], block: int) -> float:
    ts = []
    for _ in range(block):
        t0 = time.perf_counter_ns()
        fn()
        ts.append((time.perf_counter_ns() - t0) / 1e6)
    return float(np.median(ts))


@dataclass
class SideBySide:
    """Per-round block medians (ms) of every timed graph, by label (``side_by_side``)."""

    rounds: int
    block: int
    ms: dict[str, list[float]] = field(default_factory=dict)

    def median(self, label: str) -> float:
        return float(np.median(self.ms[label]))

    def ratio(self, a: str, b: str) -> tuple[float, float, float]:
        """Median (p25, p75) over the rounds of ``a``'s block median / ``b``'s in the same round."""
        r = np.asarray(self.ms[a]) / np.asarray(self.ms[b])
        return float(np.median(r)), float(np.percentile(r, 25)), float(np.percentile(r, 75))

    def to_dict(self) -> dict[str, object]:
        return {"rounds": self.rounds, "block": self.block, "ms": self.ms}


def side_by_side(
    steps: dict[str, tuple[Path, Path]],
    floor_step: str | os.PathLike[str],
    rounds: int = 20,
    block: int = 60,
    seed: int = 0,
    marks_s: tuple[float, ...] = (),
    marked: tuple[str, ...] | None = None,
) -> SideBySide:
    """Step graphs (label -> (init, step)) and the onnxruntime fp32 / INT8 weight chains of ``floor_step``
    (an fp32 step), timed round robin: each round runs ``block`` closed-loop steps of every graph (the
    order reversed every other round) and keeps the block's median. The ratios between two graphs are taken
    round by round, so the machine's load drifts out of them; returns the per-round medians (ms) by label
    (``floor_fp32``, ``floor_int8`` and the step labels) as a :class:`SideBySide`.

    The step engines stream on from round to round (past the cache's fill after a few rounds). For every
    mark in ``marks_s`` each step of ``marked`` (``None``: all) also gets a ``LABEL@Ms`` timer of its own
    engine, reset every round and timed over the ``block`` steps before the mark (``time_step``'s mark
    window)."""
    from hoov_edge.export.timing import TOKEN_RATE
    from hoov_edge.runtime.engine import StepEngine

    rng = np.random.default_rng(seed)
    s = rng.normal(size=(1, 5, 18)).astype(np.float32)
    n_x = 4096
    xs = rng.normal(size=(n_x, 8, 21)).astype(np.float32)
    timers: dict[str, Callable[[], float]] = {}
    for label, (init, step) in steps.items():
        eng = StepEngine(init, step)
        eng.reset(s)
        pos = [0]

        def run_step(eng: StepEngine = eng, pos: list[int] = pos) -> None:
            eng.step(xs[pos[0] % n_x])
            pos[0] += 1

        def time_block(f: Callable[[], None] = run_step) -> float:
            return _block_ms(f, block)

        timers[label] = time_block
        for m in marks_s if marked is None or label in marked else ():
            eng_m = StepEngine(init, step)
            n_mark = max(1, round(m * TOKEN_RATE))

            def run_mark(eng: StepEngine = eng_m, n: int = n_mark) -> float:
                eng.reset(s)
                timed = min(block, n)
                for i in range(n - timed):
                    eng.step(xs[i % n_x])
                it = iter(range(n - timed, n))
                return _block_ms(lambda: eng.step(xs[next(it) % n_x]), timed)

            timers[f"{label}@{m:g}s"] = run_mark
    shapes = weight_shapes(floor_step)
    feeds = _chain_feeds(shapes, rng)
    with tempfile.TemporaryDirectory(prefix="hoov-floors-") as td:
        f32, i8 = _chain_graphs(shapes, Path(td))
        for key, path in (("floor_fp32", f32), ("floor_int8", i8)):
            sess = cpu_session(path)

            def time_chain(sess: ort.InferenceSession = sess) -> float:
                return _block_ms(lambda: sess.run(None, feeds), block)

            timers[key] = time_chain
        for fn in timers.values():  # warm-up round (and the steps past their first tokens)
            fn()
        per: dict[str, list[float]] = {k: [] for k in timers}
        for r in range(rounds):
            order = list(timers) if r % 2 == 0 else list(timers)[::-1]
            for k in order:
                per[k].append(timers[k]())
    return SideBySide(rounds, block, per)


def optimized_ops(path: str | os.PathLike[str]) -> dict[str, int]:
    """Op counts of the graph onnxruntime runs for ``path`` (the CPU session's optimisation level,
    ``session_options``: ORT_ENABLE_ALL), most frequent first."""
    from collections import Counter

    from hoov_edge.runtime.engine import session_options

    with tempfile.TemporaryDirectory(prefix="hoov-opt-") as td:
        out = Path(td) / "optimized.onnx"
        ort.InferenceSession(str(path), session_options(1, str(out)), providers=["CPUExecutionProvider"])
        m = onnx.load(str(out), load_external_data=False)
    return dict(Counter(n.op_type for n in m.graph.node).most_common())


def format_ops(label: str, ops: dict[str, int], top: int = 6) -> str:
    rest = ", ".join(f"{n} {k}" for k, n in list(ops.items())[:top])
    return f"  {label}: {sum(ops.values())} nodes ({rest}, ...)"


def format_side_by_side(sbs: SideBySide, pairs: list[tuple[str, str]]) -> str:
    lines = [
        f"side by side ({sbs.rounds} rounds x {sbs.block} runs of each graph, interleaved, 1 thread): "
        + ", ".join(f"{k} {sbs.median(k):.3f} ms" for k in sbs.ms)
    ]
    for a, b in pairs:
        m, lo, hi = sbs.ratio(a, b)
        lines.append(f"  {a} / {b}: {m:.2f}x (rounds p25-p75 {lo:.2f}-{hi:.2f})")
    return "\n".join(lines)
