"""onnxruntime CPU engine for the exported HOOV init + step graphs (no torch).

The graphs follow the step-graph contract (docs/runtime.md, *Engine*; docs/model.md): ``init``: ``s``
(1,5,18) -> ``state_out.<name>``; ``step``: ``x`` (1,8,21) + ``state_in.<name>`` -> ``pose`` (1,9) +
``state_out.<name>``. Everything the runtime needs is in the models' ``metadata_props`` (``hoov.*``).

Sessions use the settings that suit a small model called at ~53 Hz on a shared laptop core:
``intra_op_num_threads=1``, ``ORT_SEQUENTIAL``, ``ORT_ENABLE_ALL`` and
``session.intra_op.allow_spinning=0`` (onnxruntime's threading guide,
https://onnxruntime.ai/docs/performance/tune-performance/threading.html: spinning threads keep cores
busy after each run, and more than one thread slows a model this small). The step runs through
IOBinding on preallocated buffers whose state ping-pongs between two sets, so a step allocates nothing
and copies no state on the host.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import onnxruntime as ort
from numpy.typing import ArrayLike, NDArray

from hoov_edge._types import F32, F64

X_DIM = 21
S_SHAPE = (5, 18)
POSE_DIM = 9
STEP_SAMPLES = 8

_ORT_TYPES = {
    "tensor(float)": np.float32,
    "tensor(float16)": np.float16,
    "tensor(double)": np.float64,
    "tensor(int32)": np.int32,
    "tensor(int64)": np.int64,
    "tensor(bool)": np.bool_,
}
_DTYPES = {
    "float32": np.float32,
    "float": np.float32,
    "float16": np.float16,
    "int32": np.int32,
    "int64": np.int64,
    "bool": np.bool_,
    "float64": np.float64,
}


class ModelError(ValueError):
    """A model file or directory that cannot be used (missing, damaged, wrong contract)."""


class ModelMismatchError(ModelError):
    """The model's metadata does not match the stream (feature layout, sample rate, step size)."""


@dataclass(frozen=True)
class StateSpec:
    name: str
    shape: tuple[int, ...]
    dtype: str


@dataclass(frozen=True)
class ModelInfo:
    """Parsed ``hoov.*`` metadata of one graph."""

    graph: str
    variant: str
    precision: str
    feature_layout: int
    sample_rate: float
    step_samples: int
    state: tuple[StateSpec, ...]
    window_tokens: int | None = None
    checkpoint_sha256: str = ""
    version: str = ""
    config: dict[str, object] = field(default_factory=dict)
    path: str = ""

    @classmethod
    def from_metadata(cls, meta: dict[str, str], path: str = "") -> ModelInfo:
        where = path or "model"

        def need(key: str) -> str:
            if key not in meta:
                raise ModelError(f"{where}: metadata_props lacks '{key}' (not a hoov-edge export?)")
            return meta[key]

        for key in (
            "hoov.graph",
            "hoov.feature_layout",
            "hoov.sample_rate",
            "hoov.step_samples",
            "hoov.state",
        ):
            need(key)
        try:
            state_raw = json.loads(need("hoov.state"))
            state = tuple(
                StateSpec(name=str(e["name"]), shape=tuple(int(d) for d in e["shape"]), dtype=str(e["dtype"]))
                for e in state_raw
            )
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
            raise ModelError(f"{where}: 'hoov.state' is not a JSON list of name/shape/dtype: {exc}") from exc
        for sp in state:
            if sp.dtype not in _DTYPES:
                raise ModelError(f"{where}: state '{sp.name}' has unsupported dtype {sp.dtype!r}")
        try:
            config = json.loads(meta.get("hoov.config", "{}") or "{}")
            wt = meta.get("hoov.window_tokens", "")
            info = cls(
                graph=need("hoov.graph"),
                variant=meta.get("hoov.variant", ""),
                precision=meta.get("hoov.precision", ""),
                feature_layout=int(need("hoov.feature_layout")),
                sample_rate=float(need("hoov.sample_rate")),
                step_samples=int(need("hoov.step_samples")),
                state=state,
                window_tokens=int(wt) if wt not in ("", "None", "null") else None,
                checkpoint_sha256=meta.get("hoov.checkpoint_sha256", ""),
                version=meta.get("hoov.version", ""),
                config=config if isinstance(config, dict) else {},
                path=path,
            )
        except (ValueError, json.JSONDecodeError) as exc:
            raise ModelError(f"{where}: bad hoov.* metadata value: {exc}") from exc
        if info.sample_rate <= 0 or info.step_samples <= 0:
            raise ModelError(f"{where}: sample_rate and step_samples must be positive")
        return info

    def check_stream(
        self,
        feature_layout: int | None = None,
        sample_rate: float | None = None,
        step_samples: int | None = STEP_SAMPLES,
        rate_tolerance: float = 0.02,
    ) -> None:
        """Raise ``ModelMismatchError`` when the model cannot run on this stream."""
        problems = []
        if feature_layout is not None and self.feature_layout != feature_layout:
            problems.append(f"feature layout {self.feature_layout} != runtime's {feature_layout}")
        if step_samples is not None and self.step_samples != step_samples:
            problems.append(f"step_samples {self.step_samples} != runtime's {step_samples}")
        if sample_rate is not None and abs(self.sample_rate / sample_rate - 1.0) > rate_tolerance:
            problems.append(
                f"sample rate {self.sample_rate:g} Hz != stream's {sample_rate:g} Hz "
                f"(beyond {100 * rate_tolerance:g} %; the runtime resamples only small clock differences)"
            )
        if problems:
            raise ModelMismatchError(f"{self.path or 'model'}: " + "; ".join(problems))


def session_options(
    threads: int = 1, optimized_path: str | None = None, exact: bool = False
) -> ort.SessionOptions:
    """The runtime's CPU session options. ``exact``: basic graph optimisations only, so a QDQ graph runs
    the arithmetic its Q/DQ nodes say (the extended level rewrites DQ(uint8 weight) + MatMul into
    MatMulNBits, which re-quantises activations to int8; measured in docs/export.md, "QNN HTP")."""
    so = ort.SessionOptions()
    so.intra_op_num_threads = int(threads)
    so.inter_op_num_threads = 1
    so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    so.graph_optimization_level = (
        ort.GraphOptimizationLevel.ORT_ENABLE_BASIC if exact else ort.GraphOptimizationLevel.ORT_ENABLE_ALL
    )
    so.add_session_config_entry("session.intra_op.allow_spinning", "0")
    so.add_session_config_entry("session.inter_op.allow_spinning", "0")
    so.log_severity_level = 3
    if optimized_path:
        so.optimized_model_filepath = optimized_path
    return so


def _open(path: Path, threads: int, exact: bool = False) -> ort.InferenceSession:
    if not path.is_file():
        raise ModelError(f"model file not found: {path}")
    try:
        return ort.InferenceSession(
            str(path), session_options(threads, exact=exact), providers=["CPUExecutionProvider"]
        )
    except Exception as exc:  # onnxruntime raises its own types (InvalidProtobuf, Fail, ...)
        raise ModelError(f"{path}: onnxruntime cannot load it: {str(exc).splitlines()[0][:300]}") from exc


def _io_types(
    sess: ort.InferenceSession, outputs: bool = False
) -> dict[str, tuple[tuple[int | str | None, ...], type[np.generic] | None]]:
    nodes = sess.get_outputs() if outputs else sess.get_inputs()
    return {n.name: (tuple(n.shape), _ORT_TYPES.get(n.type)) for n in nodes}


def resolve_model_paths(model: str | os.PathLike[str]) -> tuple[Path, Path, Path | None]:
    """``DIR`` (with init.onnx + step.onnx [+ full.onnx]) or a step.onnx path next to its init.onnx."""
    p = Path(model)
    if p.is_dir():
        init, step, full = p / "init.onnx", p / "step.onnx", p / "full.onnx"
    elif p.is_file():
        step = p
        init = p.with_name(p.name.replace("step", "init")) if "step" in p.name else p.parent / "init.onnx"
        full = p.parent / "full.onnx"
    else:
        raise ModelError(f"model not found: {p} (expected a directory with init.onnx and step.onnx)")
    for f in (init, step):
        if not f.is_file():
            raise ModelError(f"model directory {p} lacks {f.name}")
    return init, step, (full if full.is_file() else None)


class StepEngine:
    """Runs the init graph on S and then the step graph once per 8 IMU samples, looping the state."""

    def __init__(
        self,
        init_path: str | os.PathLike[str],
        step_path: str | os.PathLike[str],
        threads: int = 1,
        exact: bool = False,
    ) -> None:
        """``exact``: sessions at the basic optimisation level (QDQ arithmetic as written; the export
        report scores 16-bit QDQ / NPU graphs this way). The live runtime keeps the default."""
        self.init_path = Path(init_path)
        self.step_path = Path(step_path)
        self._exact = bool(exact)
        self._init = _open(self.init_path, threads, exact)
        self._step = _open(self.step_path, threads, exact)
        self.init_info = ModelInfo.from_metadata(
            self._init.get_modelmeta().custom_metadata_map, str(init_path)
        )
        step_meta = self._step.get_modelmeta().custom_metadata_map
        self.info = ModelInfo.from_metadata(step_meta, str(step_path))
        self._validate()
        self._names = [sp.name for sp in self.info.state]
        self._init_outputs = [f"state_out.{n}" for n in self._names]
        xt = _io_types(self._step)["x"][1]
        self._x_dtype = xt if xt is not None else np.float32
        st = _io_types(self._init)["s"][1]
        self._s_dtype = st if st is not None else np.float32
        # Step I/O lives in preallocated buffers bound to the step session (IOBinding): the state
        # ping-pongs between two buffer sets, so a step allocates nothing and copies no state on the
        # host (state_in of step k+1 is the memory that step k wrote its state_out into).
        self._x = np.zeros((1, self.info.step_samples, X_DIM), self._x_dtype)
        self._pose = np.zeros((1, POSE_DIM), np.float32)
        self._bufs: list[dict[str, NDArray[np.generic]]] = [
            {sp.name: np.zeros(sp.shape, _DTYPES[sp.dtype]) for sp in self.info.state} for _ in range(2)
        ]
        x_val = ort.OrtValue.ortvalue_from_numpy(self._x)
        pose_val = ort.OrtValue.ortvalue_from_numpy(self._pose)
        vals = [{n: ort.OrtValue.ortvalue_from_numpy(a) for n, a in b.items()} for b in self._bufs]
        self._values = (x_val, pose_val, vals)  # keep the OrtValues alive with their bindings
        self._pingpong = self._bind(self._step, frozenset())
        self._bindings = self._pingpong
        # States the exporter declares safe to update in place (hoov.inplace_state: the KV caches of a
        # ScatterND cache, whose only reader is the ScatterND that writes them): bound as the same buffer
        # for state_in and state_out, so the cache is never copied. Verified bit for bit at load.
        try:
            declared = frozenset(json.loads(step_meta.get("hoov.inplace_state", "[]")))
        except (json.JSONDecodeError, TypeError):
            declared = frozenset()
        self.inplace: frozenset[str] = frozenset()
        self._inplace_declared = declared & set(self._names)
        self._cur = 0  # the buffer set that holds the current state
        self._ready = False
        self.steps = 0
        self.segments = 0
        self._pending = False
        self._segment: ort.InferenceSession | None = None
        self._seg_bindings: list[ort.IOBinding] = []
        self.segment_path: Path | None = None
        self.segment_tokens = 0
        self._counter = ""
        self._seg_copy: tuple[tuple[NDArray[np.generic], NDArray[np.generic]], ...] = ()
        self._open_segment(step_meta, threads)
        if self._inplace_declared and self._inplace_ok(self._inplace_declared):
            self._use(self._inplace_declared)

    def _bind(
        self,
        sess: ort.InferenceSession,
        inplace: frozenset[str],
        inplace_out: dict[str, object] | None = None,
        step_io: bool = True,
    ) -> list[ort.IOBinding]:
        """Two bindings of ``sess``: state in set k -> out set 1-k; an ``inplace`` state is read from set 0
        and written to ``inplace_out[name]`` (default: set 0 itself, i.e. in place); ``step_io`` also binds
        the step's ``x`` and ``pose``."""
        x_val, pose_val, vals = self._values
        out_inplace = vals[0] if inplace_out is None else inplace_out
        out = []
        for k in range(2):
            b = sess.io_binding()
            if step_io:
                b.bind_ortvalue_input("x", x_val)
                b.bind_ortvalue_output("pose", pose_val)
            for n in self._names:
                src, dst = (vals[0][n], out_inplace[n]) if n in inplace else (vals[k][n], vals[1 - k][n])
                b.bind_ortvalue_input(f"state_in.{n}", src)
                b.bind_ortvalue_output(f"state_out.{n}", dst)
            out.append(b)
        return out

    def _use(self, inplace: frozenset[str]) -> None:
        """Bind the step (and the segment graph) with ``inplace`` states in one buffer (empty: ping-pong).

        The segment graph reads an in-place state from set 0 and writes it to a scratch buffer that
        :meth:`flush` copies back: the boundary rewrites the whole cache every L steps, and one copy then
        is cheaper than reasoning about onnxruntime writing a graph output over an input it still reads."""
        self.inplace = inplace
        self._bindings = self._bind(self._step, inplace) if inplace else self._pingpong
        if self._segment is not None:
            scratch = {n: np.zeros_like(self._bufs[0][n]) for n in inplace}
            scratch_vals = {n: ort.OrtValue.ortvalue_from_numpy(a) for n, a in scratch.items()}
            self._seg_bindings = self._bind(self._segment, inplace, scratch_vals, step_io=False)
            self._seg_scratch = scratch_vals  # alive with the bindings
            self._seg_copy = tuple((self._bufs[0][n], scratch[n]) for n in sorted(inplace))

    def _inplace_ok(self, names: frozenset[str], steps: int = 12) -> bool:
        """Run ``steps`` steps (past a segment boundary when there is one) with copied and with in-place
        state from a random start: identical poses and states, bit for bit, or the engine keeps copying."""
        if self._segment is not None:
            steps = max(steps, self.segment_tokens + 4)
        rng = np.random.default_rng(0)
        xs = rng.normal(0.0, 1.0, (steps, *self._x.shape)).astype(self._x.dtype)
        s = rng.normal(0.0, 1.0, (1, *S_SHAPE)).astype(self._s_dtype)
        runs = []
        for mode in (frozenset(), names):
            self._use(mode)
            self.reset(s)
            poses = [self.step(x) for x in xs]
            runs.append((np.stack(poses), self._gather(mode)))  # each mode's own buffers
        self._use(frozenset())
        self.clear()
        (p0, s0), (p1, s1) = runs
        return bool(np.array_equal(p0, p1) and all(np.array_equal(s0[k], s1[k]) for k in s0))

    def _gather(self, inplace: frozenset[str]) -> dict[str, NDArray[np.generic]]:
        return {
            n: (self._bufs[0][n] if n in inplace else self._bufs[self._cur][n]).copy() for n in self._names
        }

    def _open_segment(self, meta: dict[str, str], threads: int) -> None:
        """A split RMT step (``hoov.segment_graph``): the boundary graph, run when the counter reaches L."""
        name = meta.get("hoov.segment_graph")
        if not name:
            return
        self.segment_path = self.step_path.parent / name
        try:
            self.segment_tokens = int(meta["hoov.segment_tokens"])
            self._counter = meta["hoov.segment_counter"]
        except (KeyError, ValueError) as exc:
            raise ModelError(
                f"{self.step_path}: hoov.segment_graph without a valid segment_tokens/counter"
            ) from exc
        if self._counter not in self._names or self.segment_tokens < 1:
            raise ModelError(f"{self.step_path}: segment counter {self._counter!r} is not a state / L < 1")
        self._segment = _open(self.segment_path, threads, self._exact)
        seg_in, seg_out = _io_types(self._segment), _io_types(self._segment, outputs=True)
        for sp in self.info.state:
            for table, name_ in ((seg_in, f"state_in.{sp.name}"), (seg_out, f"state_out.{sp.name}")):
                if name_ not in table or tuple(table[name_][0]) != sp.shape:
                    raise ModelError(f"{self.segment_path}: {name_} missing or not {sp.shape}")
        self._seg_bindings = self._bind(self._segment, frozenset(), step_io=False)

    @classmethod
    def from_dir(cls, model: str | os.PathLike[str], threads: int = 1) -> StepEngine:
        init, step, _ = resolve_model_paths(model)
        return cls(init, step, threads)

    # --------------------------------------------------------------------------------- checks
    def _validate(self) -> None:
        ii, si = self.init_info, self.info
        if ii.graph != "init":
            raise ModelError(f"{self.init_path}: hoov.graph is {ii.graph!r}, expected 'init'")
        if si.graph != "step":
            raise ModelError(f"{self.step_path}: hoov.graph is {si.graph!r}, expected 'step'")
        for key in ("variant", "feature_layout", "sample_rate", "step_samples", "state", "checkpoint_sha256"):
            if getattr(ii, key) != getattr(si, key):
                raise ModelError(
                    f"init and step graphs disagree on {key}: {getattr(ii, key)!r} vs {getattr(si, key)!r}"
                )
        t_in, t_out = _io_types(self._init), _io_types(self._init, outputs=True)
        s_in, s_out = _io_types(self._step), _io_types(self._step, outputs=True)
        if set(t_in) != {"s"}:
            raise ModelError(f"{self.init_path}: inputs {sorted(t_in)} != ['s']")
        if tuple(t_in["s"][0]) != (1, *S_SHAPE):
            raise ModelError(f"{self.init_path}: input s has shape {t_in['s'][0]}, expected (1, 5, 18)")
        if tuple(s_in.get("x", ((),))[0]) != (1, si.step_samples, X_DIM):
            raise ModelError(f"{self.step_path}: input x must be (1, {si.step_samples}, {X_DIM})")
        if tuple(s_out.get("pose", ((),))[0]) != (1, POSE_DIM):
            raise ModelError(f"{self.step_path}: output pose must be (1, {POSE_DIM})")
        for sp in si.state:
            dt = _DTYPES[sp.dtype]
            for where, table, name in (
                (self.init_path, t_out, f"state_out.{sp.name}"),
                (self.step_path, s_in, f"state_in.{sp.name}"),
                (self.step_path, s_out, f"state_out.{sp.name}"),
            ):
                if name not in table:
                    raise ModelError(f"{where}: missing {name} (declared in hoov.state)")
                shape, typ = table[name]
                if tuple(shape) != sp.shape or typ is not dt:
                    raise ModelError(
                        f"{where}: {name} is {shape}/{typ} but hoov.state says {sp.shape}/{sp.dtype}"
                    )
        extra = set(s_in) - {"x", *(f"state_in.{sp.name}" for sp in si.state)}
        if extra:
            raise ModelError(f"{self.step_path}: unexpected inputs {sorted(extra)}")

    def check_stream(self, feature_layout: int | None, sample_rate: float | None, step_samples: int) -> None:
        self.info.check_stream(feature_layout, sample_rate, step_samples)

    # ------------------------------------------------------------------------------------ run
    @property
    def ready(self) -> bool:
        return self._ready

    def reset(self, s: ArrayLike) -> None:
        """Initial state from S (5, 18) (or (1, 5, 18)), via the init graph."""
        s_arr = np.ascontiguousarray(np.asarray(s).reshape(1, *S_SHAPE), dtype=self._s_dtype)
        if not np.all(np.isfinite(s_arr)):
            raise ValueError("S contains NaN/inf")
        outs = self._init.run(self._init_outputs, {"s": s_arr})
        self._cur = 0
        for name, arr in zip(self._names, outs, strict=True):
            np.copyto(self._bufs[0][name], arr)
        self._ready = True
        self._pending = False
        self.steps = 0  # steps and segment boundaries since this reset
        self.segments = 0

    def clear(self) -> None:
        self._ready = False
        self._pending = False
        self.steps = 0

    def step(self, x8: ArrayLike) -> NDArray[np.float64]:
        """One model step on 8 raw feature rows (8, 21); returns pose (9,) float64 (pos 3 m, rot 6D)."""
        if not self._ready:
            raise RuntimeError("StepEngine.step before reset(S)")
        x8 = np.asarray(x8)
        if x8.size != self._x.size:
            raise ValueError(f"a step takes {self.info.step_samples} x {X_DIM} feature rows, got {x8.shape}")
        np.copyto(self._x, x8.reshape(self._x.shape), casting="same_kind")
        if self._pending:
            self.flush()
        self._step.run_with_iobinding(self._bindings[self._cur])
        self._cur ^= 1
        self.steps += 1
        if (
            self._segment is not None
            and int(self._bufs[self._cur][self._counter].flat[0]) >= self.segment_tokens
        ):
            self._pending = True  # the segment is complete: flush() runs the boundary graph
        return self._pose.astype(np.float64).reshape(POSE_DIM)

    @property
    def pending(self) -> bool:
        """A segment boundary is due (split RMT): call :meth:`flush` when idle, or the next step will."""
        return self._pending

    def flush(self) -> None:
        """Run the deferred segment boundary, if one is due: a host calls this after it has sent the pose,
        so the boundary's compute (every L steps) is not in the pose's latency."""
        if self._pending and self._segment is not None:
            self._segment.run_with_iobinding(self._seg_bindings[self._cur])
            for dst, src in self._seg_copy:  # in-place caches: the boundary wrote them to scratch
                np.copyto(dst, src)
            self._cur ^= 1
            self.segments += 1
        self._pending = False

    def state(self) -> dict[str, NDArray[np.generic]]:
        """A copy of the current state (tests, debugging); a due segment boundary is applied first."""
        if not self._ready:
            return {}
        self.flush()
        return self._gather(self.inplace)


def offline_step_poses(engine: StepEngine, x: F32, s: ArrayLike) -> NDArray[np.float64]:
    """Offline evaluation of the step graph: init on ``s``, one step per 8 rows of ``x`` (T, 21)."""
    x = np.asarray(x)
    k = engine.info.step_samples
    t = (x.shape[0] // k) * k
    engine.reset(s)
    return np.stack([engine.step(x[i : i + k]) for i in range(0, t, k)]) if t else np.zeros((0, POSE_DIM))


def run_full_graph(path: str | os.PathLike[str], x: F32 | F64, s: ArrayLike) -> NDArray[np.float64]:
    """Offline evaluation with the exporter's ``full`` graph: (T, 21), (5, 18) -> (T // 8, 9)."""
    sess = _open(Path(path), 1)
    k = STEP_SAMPLES
    t = (np.asarray(x).shape[0] // k) * k
    out = sess.run(
        ["poses"],
        {
            "x": np.asarray(x[:t], np.float32)[None],
            "s": np.asarray(s, np.float32).reshape(1, *S_SHAPE),
        },
    )[0]
    return np.asarray(out[0], dtype=np.float64)
