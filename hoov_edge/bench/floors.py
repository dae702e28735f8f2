"""What one CPU core can do for a step graph at best: the weight-streaming floors (``bench export --floors``).

A batch-1 step multiplies one token row by every weight matrix once, so its matrix work is a chain of
matrix-vector products: it cannot run faster than the core can read the weights. Three measurements on the
step graph's own weight shapes (random values; the time does not depend on them):

* ``gemv_fp32``: numpy's matrix-vector product over the same fp32 bytes (the core's streaming rate, the
  floor for any fp32 kernel);
* ``ort_fp32``: onnxruntime (1 thread) running only the step's MatMul/Gemm chain in fp32;
* ``ort_int8``: the same chain after INT8 dynamic quantisation (``DynamicQuantizeMatMul``).

The step's maths also reads its whole KV cache at every step: one query row per layer against every slot
(``q K^T``, Softmax, ``p V``), in float in every CPU precision (activation x activation). ``attention``
times exactly that on the step's own cache shapes (``cache_shapes``), alone and added to each chain
(``ort_fp32_attn`` / ``ort_int8_attn``: one graph, one run, as the step). These are the floors of the
step's maths; norms, the cache update, the conv im2col and the graph's own overhead come on top.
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


def cache_shapes(step_path: str | os.PathLike[str]) -> list[tuple[int, int, int]]:
    """(heads, slots, head dim) of every KV cache pair of a step graph: the state inputs ``state_in.k<i>``
    with a ``state_in.v<i>`` of the same (1, H, S, dh) shape, in layer order; [] for a graph without."""
    m = onnx.load(str(step_path), load_external_data=False)
    dims = {i.name: tuple(d.dim_value for d in i.type.tensor_type.shape.dim) for i in m.graph.input}
    out: list[tuple[int, int, int]] = []
    for i in range(len(dims)):
        k, v = dims.get(f"state_in.k{i}"), dims.get(f"state_in.v{i}")
        if k is None or k != v or len(k) != 4 or k[0] != 1 or min(k) < 1:
            break
        out.append((k[1], k[2], k[3]))
    return out


def _chain_model(
    shapes: list[tuple[int, int]], seed: int = 0, caches: list[tuple[int, int, int]] | None = None
) -> onnx.ModelProto:
    """Independent MatMuls (one input row each) and, for every cache in ``caches``, one query row's
    attention over it, summed into one output so none is dead code."""
    rng = np.random.default_rng(seed)
    nodes, inits, inputs = [], [], []
    outs = []
    for i, (a, b) in enumerate(shapes):
        inits.append(numpy_helper.from_array((rng.normal(size=(a, b)) * 0.05).astype(np.float32), f"w{i}"))
        inputs.append(helper.make_tensor_value_info(f"x{i}", TensorProto.FLOAT, [1, a]))
        nodes.append(helper.make_node("MatMul", [f"x{i}", f"w{i}"], [f"y{i}"]))
        nodes.append(helper.make_node("ReduceSum", [f"y{i}"], [f"r{i}"], keepdims=0))
        outs.append(f"r{i}")
    for i, (h, n, dh) in enumerate(caches or ()):
        for name, shape in ((f"q{i}", [1, h, 1, dh]), (f"k{i}", [1, h, n, dh]), (f"v{i}", [1, h, n, dh])):
            inputs.append(helper.make_tensor_value_info(name, TensorProto.FLOAT, shape))
        nodes += [  # onnxruntime fuses the Transpose into the MatMul (FusedMatMul), as in the step
            helper.make_node("Transpose", [f"k{i}"], [f"kt{i}"], perm=[0, 1, 3, 2]),
            helper.make_node("MatMul", [f"q{i}", f"kt{i}"], [f"sc{i}"]),
            helper.make_node("Softmax", [f"sc{i}"], [f"p{i}"], axis=-1),
            helper.make_node("MatMul", [f"p{i}", f"v{i}"], [f"o{i}"]),
            helper.make_node("ReduceSum", [f"o{i}"], [f"ro{i}"], keepdims=0),
        ]
        outs.append(f"ro{i}")
    for j, n in enumerate(nodes):
        n.name = f"n{j}"  # named: the quantiser's exclusion list (the attention MatMuls) goes by name
    nodes.append(helper.make_node("Sum", outs, ["total"]))
    graph = helper.make_graph(
        nodes, "weight_chain", inputs, [helper.make_tensor_value_info("total", TensorProto.FLOAT, [])], inits
    )
    return helper.make_model(graph, opset_imports=[helper.make_opsetid("", 18)])


def _chain_feeds(
    shapes: list[tuple[int, int]], rng: np.random.Generator, caches: list[tuple[int, int, int]] | None = None
) -> dict[str, F32]:
    feeds = {f"x{i}": rng.normal(size=(1, a)).astype(np.float32) for i, (a, _) in enumerate(shapes)}
    for i, (h, n, dh) in enumerate(caches or ()):
        feeds[f"q{i}"] = rng.normal(size=(1, h, 1, dh)).astype(np.float32)
        feeds[f"k{i}"] = rng.normal(size=(1, h, n, dh)).astype(np.float32)
        feeds[f"v{i}"] = rng.normal(size=(1, h, n, dh)).astype(np.float32)
    return feeds


def _chain_graphs(
    shapes: list[tuple[int, int]],
    folder: Path,
    caches: list[tuple[int, int, int]] | None = None,
    tag: str = "",
) -> tuple[Path, Path]:
    """The fp32 MatMul chain on ``shapes`` (with the attention over ``caches``) and its dynamic INT8 form
    (weights only: the attention stays float, as in the step), written into ``folder``."""
    f32, i8 = folder / f"chain{tag}.onnx", folder / f"chain{tag}_int8.onnx"
    onnx.save(_chain_model(shapes, caches=caches), str(f32))
    quantize_int8_dynamic(f32, i8, quantize_pe_table=False)
    return f32, i8


def _floor_graphs(
    shapes: list[tuple[int, int]], caches: list[tuple[int, int, int]], folder: Path
) -> dict[str, Path]:
    """The weight chains ``fp32`` / ``int8`` and, for a step with KV caches, ``fp32+attn`` / ``int8+attn``
    (the chain and the attention over the caches in one graph), written into ``folder``."""
    graphs = dict(zip(("fp32", "int8"), _chain_graphs(shapes, folder), strict=True))
    if caches:
        graphs.update(
            zip(("fp32+attn", "int8+attn"), _chain_graphs(shapes, folder, caches, "_attn"), strict=True)
        )
    return graphs


def _session_and_feeds(path: Path, feeds: dict[str, F32]) -> tuple[ort.InferenceSession, dict[str, F32]]:
    """A CPU session of ``path`` and the part of ``feeds`` it takes (no q/k/v without attention)."""
    sess = cpu_session(path)
    names = {i.name for i in sess.get_inputs()}
    return sess, {k: v for k, v in feeds.items() if k in names}


def _attention_graph(caches: list[tuple[int, int, int]], folder: Path) -> Path:
    path = folder / "attention.onnx"
    onnx.save(_chain_model([], caches=caches), str(path))
    return path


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
    caches = cache_shapes(step_path)
    out["caches"] = len(caches)
    out["cache_mb_fp32"] = sum(2 * h * n * dh * 4 for h, n, dh in caches) / 1e6
    feeds = _chain_feeds(shapes, rng, caches)
    with tempfile.TemporaryDirectory(prefix="hoov-floors-") as td:
        graphs = {
            f"ort_{k.replace('+attn', '_attn')}_ms": v
            for k, v in _floor_graphs(shapes, caches, Path(td)).items()
        }
        if caches:
            graphs["attention_ms"] = _attention_graph(caches, Path(td))
        for key, path in graphs.items():
            sess, fd = _session_and_feeds(path, feeds)
            out[key] = _median_ms(lambda s=sess, fd=fd: s.run(None, fd), runs)
    return out


def format_floors(f: dict[str, float]) -> str:
    text = (
        f"weight floors of the step ({f['matrices']} weight matrices, {f['macs'] / 1e6:.2f} M MACs, "
        f"{f['weights_mb_fp32']:.1f} MB fp32), 1 thread: numpy fp32 matrix-vector {f['gemv_fp32_ms']:.3f} ms "
        f"({f['stream_gb_s']:.1f} GB/s); onnxruntime MatMul chain fp32 {f['ort_fp32_ms']:.3f} ms, "
        f"INT8 dynamic {f['ort_int8_ms']:.3f} ms"
    )
    if "attention_ms" not in f:
        return text + " (the rest of a step comes on top)"
    return text + (
        f"\n  + the attention over the KV caches of the step's {f['caches']} layers "
        f"({f['cache_mb_fp32']:.1f} MB fp32, read every step; float in every CPU precision): "
        f"{f['attention_ms']:.3f} ms alone; chain + attention fp32 {f['ort_fp32_attn_ms']:.3f} ms, "
        f"INT8 dynamic {f['ort_int8_attn_ms']:.3f} ms (the rest of a step comes on top)"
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
    full: tuple[Path, tuple[float, ...]] | None = None,
    full_block: int = 3,
) -> SideBySide:
    """Step graphs (label -> (init, step)) and the onnxruntime fp32 / INT8 weight chains of ``floor_step``
    (an fp32 step), timed round robin: each round runs ``block`` closed-loop steps of every graph (the
    order reversed every other round) and keeps the block's median. The ratios between two graphs are taken
    round by round, so the machine's load drifts out of them; returns the per-round medians (ms) by label
    (``floor_fp32``, ``floor_int8``, for a step with KV caches also ``floor_fp32+attn`` and
    ``floor_int8+attn``: the chain and the attention over the caches in one graph, and the step labels) as a
    :class:`SideBySide`.

    The step engines stream on from round to round (past the cache's fill after a few rounds). For every
    mark in ``marks_s`` each step of ``marked`` (``None``: all) also gets a ``LABEL@Ms`` timer of its own
    engine, reset every round and timed over the ``block`` steps before the mark (``time_step``'s mark
    window).

    ``full`` = (full graph, marks in s): the whole-sequence graph over each mark's tokens, ``full_block``
    runs per round (``full@Ms``), in the same rounds, so "full / step" is a ratio of one run as well."""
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
    if full is not None:
        fsess = cpu_session(full[0])
        for m in full[1]:
            n = max(1, round(m * TOKEN_RATE))
            fd = {"x": np.ascontiguousarray(np.resize(xs, (n * 8, xs.shape[2]))[None]), "s": s}

            def time_full(fd: dict[str, F32] = fd) -> float:
                return _block_ms(lambda: fsess.run(["poses"], fd), full_block)

            timers[f"full@{m:g}s"] = time_full
    shapes = weight_shapes(floor_step)
    caches = cache_shapes(floor_step)
    feeds = _chain_feeds(shapes, rng, caches)
    with tempfile.TemporaryDirectory(prefix="hoov-floors-") as td:
        for key, path in _floor_graphs(shapes, caches, Path(td)).items():
            sess, fd = _session_and_feeds(path, feeds)

            def time_chain(sess: ort.InferenceSession = sess, fd: dict[str, F32] = fd) -> float:
                return _block_ms(lambda: sess.run(None, fd), block)

            timers[f"floor_{key}"] = time_chain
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
        if a not in sbs.ms or b not in sbs.ms:
            continue  # e.g. the attention floor of a step without KV caches
        m, lo, hi = sbs.ratio(a, b)
        lines.append(f"  {a} / {b}: {m:.2f}x (rounds p25-p75 {lo:.2f}-{hi:.2f})")
    return "\n".join(lines)
