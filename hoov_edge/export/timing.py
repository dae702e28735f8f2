"""Latency of exported graphs on the onnxruntime CPU provider, 1 thread (no torch).

Method (notes/export-prototype.md section 0): ``intra_op_num_threads=1``, sequential, ``ORT_ENABLE_ALL``,
no spinning; the process pinned to one core (``os.sched_setaffinity``); step graphs timed closed-loop
through the runtime's :class:`~hoov_edge.runtime.engine.StepEngine` (IOBinding; each step's ``state_out``
is written into the buffers the next step reads as ``state_in``) with ``perf_counter_ns`` around
``StepEngine.step``; warm-up,
then several passes: the figure is the median of the pass medians, with the spread of the pass medians.
The machine is shared: repeat and report spread.

``hoov-edge bench export`` (``format_bench``) tabulates step graphs (fp32 / int8 dynamic / QDQ ...) at 1 s,
14 s and 60 s out of view next to the full graph's per-update latency at those durations.
"""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Iterator, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from hoov_edge.export.quantize import cpu_session

TOKEN_RATE = 427.0 / 8.0  # tokens per second at the paper's 427 Hz


@contextlib.contextmanager
def pinned(core: int | None = None) -> Iterator[int | None]:
    """Pin this process to one core (the last allowed one by default) for the duration."""
    if not hasattr(os, "sched_setaffinity"):
        yield None
        return
    before = os.sched_getaffinity(0)
    c = max(before) if core is None else core
    try:
        os.sched_setaffinity(0, {c})
    except OSError:
        yield None
        return
    try:
        yield c
    finally:
        os.sched_setaffinity(0, before)


@dataclass
class Timing:
    median_ms: float
    p99_ms: float
    p10_ms: float
    p90_ms: float
    pass_medians_ms: list[float] = field(default_factory=list)
    n: int = 0
    # split RMT only: the segment-boundary graph (run every L steps, after the pose) and the mean cost of a
    # step with the boundaries spread over the steps
    segment_median_ms: float | None = None
    amortised_mean_ms: float | None = None

    @property
    def spread(self) -> tuple[float, float]:
        return (min(self.pass_medians_ms), max(self.pass_medians_ms)) if self.pass_medians_ms else (0.0, 0.0)

    def to_dict(self) -> dict[str, object]:
        d = asdict(self)
        d["spread_ms"] = list(self.spread)
        return d


def summarise(passes: Sequence[Sequence[float]]) -> Timing:
    all_ms = np.concatenate([np.asarray(p, np.float64) for p in passes])
    meds = [float(np.median(p)) for p in passes]
    return Timing(
        median_ms=float(np.median(meds)),
        p99_ms=float(np.percentile(all_ms, 99)),
        p10_ms=float(np.percentile(all_ms, 10)),
        p90_ms=float(np.percentile(all_ms, 90)),
        pass_medians_ms=meds,
        n=int(all_ms.size),
    )


def _xs(x: np.ndarray | None, n: int, seed: int = 0) -> np.ndarray:
    if x is not None and len(x) >= 8:
        reps = int(np.ceil(8 * n / len(x)))
        return np.ascontiguousarray(np.tile(x, (reps, 1))[: 8 * n].reshape(n, 1, 8, -1), np.float32)
    rng = np.random.default_rng(seed)
    return rng.normal(0.0, 1.0, (n, 1, 8, 21)).astype(np.float32)


def time_step(
    init_path: str | os.PathLike[str],
    step_path: str | os.PathLike[str],
    s: np.ndarray,
    x: np.ndarray | None = None,
    *,
    steps: int = 300,
    warmup: int = 30,
    passes: int = 3,
    marks_s: Sequence[float] = (),
    mark_window: int = 60,
) -> tuple[Timing, dict[float, Timing]]:
    """Closed-loop step latency. Without ``marks_s``: ``passes`` x ``steps`` steps after ``warmup``. With
    marks: every pass streams up to the last mark and times the ``mark_window`` steps before each mark."""
    # the runtime's own engine: IOBinding, state ping-ponging between preallocated buffers
    from hoov_edge.runtime.engine import StepEngine

    eng = StepEngine(init_path, step_path)
    marks = sorted(round(m * TOKEN_RATE) for m in marks_s)
    n_total = warmup + (max(marks) if marks else steps)
    xs = _xs(x, n_total)
    all_passes: list[list[float]] = []
    mark_passes: dict[int, list[list[float]]] = {m: [] for m in marks}
    s1 = np.asarray(s, np.float32).reshape(1, 5, -1)
    seg: list[float] = []  # segment-boundary graph runs (split RMT), ms
    for _ in range(passes):
        eng.reset(s1)
        ts: list[float] = []
        for i in range(n_total):
            xi = xs[i]
            t0 = time.perf_counter_ns()
            eng.step(xi)
            ts.append((time.perf_counter_ns() - t0) / 1e6)
            if eng.pending:  # split RMT: the segment boundary runs after the pose, as in the runtime
                t0 = time.perf_counter_ns()
                eng.flush()
                seg.append((time.perf_counter_ns() - t0) / 1e6)
        timed = ts[warmup:]
        all_passes.append(timed)
        for m in marks:
            mark_passes[m].append(timed[max(0, m - mark_window) : m])
    total = summarise(all_passes)
    by_mark = {float(ms): summarise(mark_passes[m]) for ms, m in zip(sorted(marks_s), marks, strict=True)}
    if seg:
        n_steps = passes * n_total
        timed_all = np.concatenate([np.asarray(p, np.float64) for p in all_passes])
        amortised = float(timed_all.mean()) + float(np.sum(seg)) / n_steps
        for t in (total, *by_mark.values()):
            t.segment_median_ms = float(np.median(seg))
            t.amortised_mean_ms = amortised
    return total, by_mark


def time_full(
    full_path: str | os.PathLike[str],
    s: np.ndarray,
    tokens: int,
    x: np.ndarray | None = None,
    *,
    runs: int = 5,
    warmup: int = 1,
    passes: int = 1,
) -> Timing:
    """Per-update latency of the full graph over ``tokens`` tokens (the paper's cost per pose)."""
    sess = cpu_session(full_path)
    xs = _xs(x, tokens).reshape(1, tokens * 8, -1)
    feeds = {"x": xs, "s": np.asarray(s, np.float32).reshape(1, 5, -1)}
    all_passes = []
    for _ in range(passes):
        for _ in range(warmup):
            sess.run(["poses"], feeds)
        ts = []
        for _ in range(runs):
            t0 = time.perf_counter_ns()
            sess.run(["poses"], feeds)
            ts.append((time.perf_counter_ns() - t0) / 1e6)
        all_passes.append(ts)
    return summarise(all_passes)


def file_mb(path: str | os.PathLike[str]) -> float:
    return Path(path).stat().st_size / 1e6
