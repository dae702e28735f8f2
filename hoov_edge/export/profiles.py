"""Deployment target profiles: one TOML file per target in ONE folder inside the package,
``hoov_edge/export/profiles/<name>.toml`` (found through ``importlib.resources``, so an installed package
has them). A name resolves to that folder only (nothing in the current directory overrides it); any other
profile is given as a path (``--target PATH.toml``). Adding a target = adding a file.

A profile names the deployment target (the runtime that runs the graphs), the graphs, the precision, the
quantisation scheme, the opset, the calibration and evaluation data (simulated sessions + seeds), optional
constraints on the network it is for, and the acceptance thresholds. Unknown keys, wrong types and
impossible combinations raise :class:`ProfileError` naming the file and the key.
"""

from __future__ import annotations

import dataclasses
import importlib.resources
import os
import sys
from dataclasses import dataclass, field
from importlib.resources.abc import Traversable
from pathlib import Path
from typing import Any, TypedDict

if sys.version_info >= (3, 11):
    import tomllib
else:  # Python 3.10: the same parser from PyPI
    import tomli as tomllib


#: the one profiles folder (package data)
PACKAGE_PROFILES: Traversable = importlib.resources.files("hoov_edge.export").joinpath("profiles")
#: deployment targets: onnxruntime's CPU EP, a GPU / fp16 NPU EP, NNAPI and Core ML through onnxruntime
#: (mobile-friendly ONNX graphs), Qualcomm HTP through the QNN EP, LiteRT (.tflite) and Core ML (.mlpackage)
TARGETS = ("cpu", "gpu", "nnapi", "coreml-onnx", "qnn-htp", "litert", "coreml")
#: targets whose graphs this machine cannot time on the target's own runtime (no such device here)
DEVICE_TARGETS = ("nnapi", "coreml-onnx", "qnn-htp", "litert", "coreml")
PRECISIONS = ("fp32", "fp16", "int8-dynamic", "qdq")
#: the LiteRT precisions: float32, dynamic-range INT8 (int8 weights, float activations), full INT8
#: (int8 weights and activations, calibrated), int16x8 (int8 weights, int16 activations, calibrated)
LITERT_PRECISIONS = ("fp32", "int8-dynamic", "int8", "int16x8")
#: the calibrated (static) LiteRT builds and their activation bits (weights int8 per channel in both)
LITERT_STATIC_PRECISIONS = {"int8": 8, "int16x8": 16}
MOBILE_EPS = ("nnapi", "coreml-neuralnetwork", "coreml-mlprogram")
VARIANTS = ("reference", "rmt")
GRAPH_NAMES = ("init", "step", "full")
QUANT_TYPES = ("u8", "s8", "u16", "s16")
CALIBRATION_METHODS = ("minmax", "percentile")  # QDQ activation ranges: extremes | central percentile


class ProfileError(ValueError):
    """A target profile that cannot be used (missing, bad TOML, unknown keys, impossible settings)."""


class ExportKwargs(TypedDict):
    """A profile's keyword arguments for ``onnx_export.export_graph`` (:meth:`Profile.export_kwargs`)."""

    opset: int
    fused: bool
    cache: str
    conv_gemm: bool
    split_segment: bool
    attention: str
    mobile: bool


@dataclass(frozen=True)
class ExportSection:
    fused: bool = True  # reference: the fused/constant-folded step rewrite (graphs.FusedReferenceStep)
    cache: str = (
        "fifo"  # fifo (NPU-safe Slice/Concat) | scatter (ScatterND ring; CPU) | ring (Where ring; CPU)
    )
    conv_gemm: bool = True  # causal convs as time-major Gemms (int8-quantisable, fewer copies)
    full_window: str = "step"  # "step": full graph banded like the step (exact parity); "none": paper's
    # RMT: the step as two graphs, the token half (`step`) every step and the segment boundary (`segment`)
    # only every L steps (~8x less compute per step than the one-graph step, which computes the boundary in
    # every step); the reference has no segment graph and ignores it
    rmt_split: bool = False
    # fused steps' single-query cache attention: "matmul" (CPU) | "elementwise" (Mul + ReduceSum: QNN
    # HTP's 16-bit activation x activation MatMul loses ~2 % of the logits' range, Mul + ReduceSum ~0.3 %)
    attention: str = "matmul"
    # NNAPI / Core ML: operators those EPs run as one partition (LayerNorm written out, 2-D Conv + MaxPool,
    # table rows by one-hot MatMul instead of Gather); needs cache = "fifo" and conv_gemm = false
    mobile: bool = False


@dataclass(frozen=True)
class NetworkSection:
    """Constraints on the checkpoint a profile is for (unset = any): a checkpoint that does not match is
    refused before anything is written."""

    variant: str | None = None  # "reference" | "rmt"
    feature_layout: int | None = None
    window_tokens: int | None = None  # the reference's KV window (W)


@dataclass(frozen=True)
class MobileSection:
    """onnxruntime's mobile usability check (``check_onnx_model_mobile_usability``) on the exported graphs;
    ``require``: EPs whose verdict on the step graph must be "should perform well: YES" (one partition)."""

    check: bool = True
    require: tuple[str, ...] = ()


@dataclass(frozen=True)
class LitertSection:
    """LiteRT (.tflite through litert-torch): the precisions written and the accuracy gate per precision."""

    precisions: tuple[str, ...] = ("fp32", "int8-dynamic", "int8")
    calibration_steps: int = 400  # full INT8: closed-loop step feeds from the calibration trials
    # real recorded motion: BROAD trials (data/broad/*.npz of the repository, CC BY 4.0); the first
    # ``calibration_trials`` (sorted by name) calibrate full INT8, the others score every precision
    broad_dir: str = "data/broad"
    calibration_trials: int = 5

    @property
    def calibrated(self) -> bool:
        """Whether any precision written is a calibrated build (:data:`LITERT_STATIC_PRECISIONS`)."""
        return any(x in LITERT_STATIC_PRECISIONS for x in self.precisions)


@dataclass(frozen=True)
class QuantSection:
    scheme: str = "generic"  # generic (quant_pre_process + quantize_static) | qnn (get_qnn_qdq_config)
    activation: str = "u8"
    weight: str = "s8"
    per_channel: bool = True
    # symmetric weights (u8: zero point 128); None = onnxruntime's default (symmetric for signed types)
    weight_symmetric: bool | None = None
    output_range: tuple[float, float] | None = None  # fixed range of the pose / head outputs
    # activation ranges from the calibration feeds: "minmax" (their extremes) or "percentile" (the
    # central ``calibration_percentile`` % of each tensor's values; the rare extremes are clipped)
    calibration_method: str = "minmax"
    calibration_percentile: float = 99.99
    calibration_steps: int = 300
    graphs: tuple[str, ...] = ("step",)  # graphs converted to the profile's precision (others stay fp32)
    op_types: tuple[
        str, ...
    ] = ()  # generic QDQ: only these op types (attention MatMuls stay float); () = all


@dataclass(frozen=True)
class DataSection:
    sessions: int = 3
    seed: int = 1
    duration: float = 30.0  # s per simulated session
    fov: str = "full"
    max_tokens: int = 256  # longest window (tokens) taken from an out-of-view episode
    min_tokens: int = 8


@dataclass(frozen=True)
class LatencySection:
    steps: int = 300
    warmup: int = 30
    passes: int = 3
    enforce: bool = True  # false: latency thresholds are reported but do not fail the export


@dataclass(frozen=True)
class QnnSection:
    check: bool = False
    steps: int = 4
    tolerance: float = 0.02  # max |HTP - CPU| of the pose on the same QDQ model (m / 6D units)
    # also write onnxruntime's EP-context model (the compiled HTP graph embedded: step_qnn_ctx.onnx) and
    # check that it loads with CPU fallback disabled and gives the ONNX graph's outputs
    context_binary: bool = False
    provider_options: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Thresholds:
    parity_max_abs: float = 1e-4  # fp32 ONNX vs PyTorch, every graph (m / 6D)
    step_vs_full_max_abs: float = 1e-4  # fp32 step graph closed-loop vs the fp32 full graph
    mean_pos_delta_cm: float | None = None  # target precision vs PyTorch (mean position error change)
    rot_delta_deg: float | None = None
    step_size_mb: float | None = None
    step_latency_ms: float | None = None  # median per-step latency, CPU EP, 1 thread
    qnn_max_abs: float | None = None
    context_max_abs: float | None = None  # QNN EP-context model vs the QDQ ONNX graph on HTP (pose)
    litert_max_abs: float | None = None  # LiteRT fp32 step vs the fp32 ONNX step (pose, closed loop)


@dataclass(frozen=True)
class Profile:
    name: str
    description: str
    target: str
    precision: str
    graphs: tuple[str, ...]
    opset: int
    export: ExportSection
    quantization: QuantSection
    calibration: DataSection
    evaluation: DataSection
    latency: LatencySection
    qnn: QnnSection
    thresholds: Thresholds
    network: NetworkSection = field(default_factory=NetworkSection)
    mobile: MobileSection = field(default_factory=MobileSection)
    litert: LitertSection = field(default_factory=LitertSection)
    path: str = ""

    @property
    def precision_tag(self) -> str:
        """The ``hoov.precision`` value of the converted graphs."""
        if self.precision == "qdq":
            return f"qdq-{self.quantization.activation}"
        return self.precision

    @property
    def scores_exact_qdq(self) -> bool:
        """16-bit QDQ (NPU) graphs are scored on the CPU provider at the basic optimisation level, i.e. with
        the QDQ arithmetic as written (``StepEngine(exact=True)``)."""
        return self.precision == "qdq" and self.quantization.activation in ("u16", "s16")

    def converted_graphs(self, variant: str = "reference") -> tuple[str, ...]:
        if self.precision == "fp32":
            return ()
        return tuple(g for g in self.quantization.graphs if g in self.graphs_for(variant)) + (
            ("segment",) if self.split_for(variant) and "step" in self.quantization.graphs else ()
        )

    def export_kwargs(self, variant: str) -> ExportKwargs:
        """The ``onnx_export.export_graph`` settings of this profile for a network of ``variant``."""
        e = self.export
        return {
            "opset": self.opset,
            "fused": e.fused,
            "cache": e.cache,
            "conv_gemm": e.conv_gemm,
            "split_segment": self.split_for(variant),
            "attention": e.attention,
            "mobile": e.mobile,
        }

    def split_for(self, variant: str) -> bool:
        """Whether a network of ``variant`` is exported with a separate segment-boundary graph."""
        return self.export.rmt_split and variant == "rmt" and "step" in self.graphs

    def graphs_for(self, variant: str) -> tuple[str, ...]:
        """The graphs exported for a network of ``variant`` (``segment`` right after ``step`` when split)."""
        if not self.split_for(variant):
            return self.graphs
        i = self.graphs.index("step") + 1
        return (*self.graphs[:i], "segment", *self.graphs[i:])

    def to_dict(self) -> dict[str, object]:
        return dataclasses.asdict(self)


_SECTIONS: dict[str, type] = {
    "export": ExportSection,
    "quantization": QuantSection,
    "calibration": DataSection,
    "evaluation": DataSection,
    "latency": LatencySection,
    "qnn": QnnSection,
    "thresholds": Thresholds,
    "network": NetworkSection,
    "mobile": MobileSection,
    "litert": LitertSection,
}
_TOP = {"name", "description", "target", "precision", "graphs", "opset", *_SECTIONS}


def _coerce(where: str, key: str, value: object, default: object, ftype: object) -> Any:
    t = str(ftype)
    if "tuple[float, float]" in t:
        if value is None:
            return None
        if not (
            isinstance(value, list) and len(value) == 2 and all(isinstance(v, int | float) for v in value)
        ):
            raise ProfileError(f"{where}: {key} must be [low, high] numbers")
        return (float(value[0]), float(value[1]))
    if "tuple[str" in t:
        if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
            raise ProfileError(f"{where}: {key} must be a list of strings")
        return tuple(value)
    if "dict" in t:
        if not isinstance(value, dict):
            raise ProfileError(f"{where}: {key} must be a table")
        return {str(k): str(v) for k, v in value.items()}
    if "bool" in t or isinstance(default, bool):
        if not isinstance(value, bool):
            raise ProfileError(f"{where}: {key} must be true/false, got {value!r}")
        return value
    if "float" in t:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise ProfileError(f"{where}: {key} must be a number, got {value!r}")
        return float(value)
    if "int" in t:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ProfileError(f"{where}: {key} must be an integer, got {value!r}")
        return value
    if "str" in t:
        if not isinstance(value, str):
            raise ProfileError(f"{where}: {key} must be a string, got {value!r}")
        return value
    return value


def _section(where: str, name: str, raw: object, cls: type) -> Any:
    if raw is None:
        return cls()
    if not isinstance(raw, dict):
        raise ProfileError(f"{where}: [{name}] must be a table")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(raw) - set(fields))
    if unknown:
        raise ProfileError(f"{where}: unknown keys in [{name}]: {unknown} (known: {sorted(fields)})")
    kw = {}
    for k, v in raw.items():
        f = fields[k]
        default = f.default if f.default is not dataclasses.MISSING else None
        kw[k] = _coerce(where, f"{name}.{k}", v, default, f.type)
    return cls(**kw)


def parse_profile(data: dict[str, object], where: str = "profile") -> Profile:
    unknown = sorted(set(data) - _TOP)
    if unknown:
        raise ProfileError(f"{where}: unknown top-level keys {unknown} (known: {sorted(_TOP)})")
    for key in ("name", "precision"):
        if key not in data:
            raise ProfileError(f"{where}: missing required key {key!r}")
    sec = {n: _section(where, n, data.get(n), cls) for n, cls in _SECTIONS.items()}
    graphs = _coerce(where, "graphs", data.get("graphs", list(GRAPH_NAMES)), None, "tuple[str, ...]")
    prof = Profile(
        name=_coerce(where, "name", data["name"], "", "str"),
        description=_coerce(where, "description", data.get("description", ""), "", "str"),
        target=_coerce(where, "target", data.get("target", "cpu"), "cpu", "str"),
        precision=_coerce(where, "precision", data["precision"], "", "str"),
        graphs=graphs,
        opset=_coerce(where, "opset", data.get("opset", 18), 18, "int"),
        path=where,
        **sec,
    )
    validate(prof)
    return prof


def validate(p: Profile) -> None:
    """Raise ProfileError for impossible combinations."""
    where = p.path or p.name
    bad: list[str] = []
    if p.target not in TARGETS:
        bad.append(f"unknown target {p.target!r} (known targets: {', '.join(TARGETS)})")
    if p.precision not in PRECISIONS:
        bad.append(f"unknown precision {p.precision!r} (known precisions: {', '.join(PRECISIONS)})")
    n = p.network
    if n.variant is not None and n.variant not in VARIANTS:
        bad.append(f"network.variant must be one of {VARIANTS}, got {n.variant!r}")
    e = p.export
    if e.mobile and (e.cache != "fifo" or e.conv_gemm or not e.fused or e.rmt_split):
        bad.append(
            "export.mobile needs fused = true, cache = 'fifo', conv_gemm = false and rmt_split = false "
            "(NNAPI / Core ML take Slice + Concat caches and 2-D Conv + MaxPool)"
        )
    if p.target in ("nnapi", "coreml-onnx") and not e.mobile:
        bad.append(f"target {p.target!r} needs export.mobile = true (one NNAPI / Core ML partition)")
    bad_eps = [x for x in p.mobile.require if x not in MOBILE_EPS]
    if bad_eps:
        bad.append(f"mobile.require: unknown EPs {bad_eps} (known: {', '.join(MOBILE_EPS)})")
    if p.mobile.require and not p.mobile.check:
        bad.append("mobile.require needs mobile.check = true")
    bad_lp = [x for x in p.litert.precisions if x not in LITERT_PRECISIONS]
    if bad_lp:
        bad.append(f"litert.precisions: unknown precisions {bad_lp} (known: {', '.join(LITERT_PRECISIONS)})")
    if p.target == "litert" and (not p.litert.precisions or p.precision != "fp32"):
        bad.append(
            "target 'litert' converts the fp32 graphs: precision = 'fp32' and litert.precisions non-empty"
        )
    if p.target == "coreml" and p.precision != "fp16":
        bad.append("target 'coreml' writes an fp16 ML Program: precision = 'fp16'")
    if p.qnn.context_binary and not p.qnn.check:
        bad.append("qnn.context_binary needs qnn.check = true (the context model is compiled on HTP)")
    if not p.graphs or any(g not in GRAPH_NAMES for g in p.graphs) or len(set(p.graphs)) != len(p.graphs):
        bad.append(f"graphs must be distinct names from {GRAPH_NAMES}, got {list(p.graphs)}")
    if "step" in p.graphs and "init" not in p.graphs:
        bad.append("a step graph needs its init graph (add 'init' to graphs)")
    if not (18 <= p.opset <= 22):
        bad.append(
            f"opset {p.opset} impossible: the dynamo exporter needs >= 18; 23 fuses attention into one "
            "Attention op that NPU EPs reject (use 18..22)"
        )
    if p.export.cache not in ("fifo", "ring", "scatter"):
        bad.append(f"export.cache must be 'fifo', 'scatter' or 'ring', got {p.export.cache!r}")
    if p.export.attention not in ("matmul", "elementwise"):
        bad.append(f"export.attention must be 'matmul' or 'elementwise', got {p.export.attention!r}")
    if p.export.full_window not in ("step", "none"):
        bad.append(f"export.full_window must be 'step' or 'none', got {p.export.full_window!r}")
    q = p.quantization
    if q.scheme not in ("generic", "qnn"):
        bad.append(f"quantization.scheme must be 'generic' or 'qnn', got {q.scheme!r}")
    if q.activation not in QUANT_TYPES or q.weight not in QUANT_TYPES:
        bad.append(f"quantization activation/weight must be in {QUANT_TYPES}")
    if any(g not in GRAPH_NAMES for g in q.graphs):
        bad.append(f"quantization.graphs must name graphs from {GRAPH_NAMES}")
    if p.precision == "qdq":
        if q.calibration_steps < 1:
            bad.append("quantization.calibration_steps must be >= 1 for a QDQ profile")
        if any(g != "step" for g in q.graphs):
            bad.append("QDQ calibration exists for the step graph only: quantization.graphs = ['step']")
        if q.scheme == "qnn" and (q.activation not in ("u8", "u16") or q.weight not in ("u8", "u16")):
            bad.append("the QNN HTP backend takes unsigned uint8/uint16 activations and weights")
    if q.output_range is not None and not (q.output_range[0] < 0.0 < q.output_range[1]):
        bad.append("quantization.output_range must be [low < 0, high > 0]")
    if q.calibration_method not in CALIBRATION_METHODS:
        bad.append(
            f"quantization.calibration_method must be in {CALIBRATION_METHODS}, got {q.calibration_method!r}"
        )
    if not 90.0 <= q.calibration_percentile <= 100.0:
        bad.append(
            f"quantization.calibration_percentile must be in [90, 100], got {q.calibration_percentile:g}"
        )
    if p.qnn.check:
        if p.precision != "qdq" or q.scheme != "qnn":
            bad.append(
                "qnn.check needs precision = 'qdq' with quantization.scheme = 'qnn' (HTP runs QDQ graphs)"
            )
        if p.export.cache != "fifo":
            bad.append("qnn.check needs export.cache = 'fifo' (HTP rejects Where on float caches / int Mod)")
        if p.qnn.steps < 1:
            bad.append("qnn.steps must be >= 1")
        if "step" not in p.graphs:
            bad.append("qnn.check needs the step graph")
    if p.export.rmt_split and p.precision == "qdq":
        bad.append(
            "export.rmt_split with precision 'qdq': the segment graph has no calibration (use the one-graph "
            "RMT step, rmt_split = false, for QDQ / NPU targets)"
        )
    if p.precision == "fp16" and p.export.cache == "ring":
        pass  # allowed (GPU), noted in the docs
    for name, d in (("calibration", p.calibration), ("evaluation", p.evaluation)):
        if d.sessions < 1 or d.duration <= 0 or d.max_tokens < d.min_tokens or d.min_tokens < 1:
            bad.append(f"[{name}] needs sessions >= 1, duration > 0 and 1 <= min_tokens <= max_tokens")
    if p.latency.steps < 1 or p.latency.passes < 1 or p.latency.warmup < 0:
        bad.append("[latency] needs steps >= 1, passes >= 1, warmup >= 0")
    for f in dataclasses.fields(p.thresholds):
        v = getattr(p.thresholds, f.name)
        if v is not None and not v > 0:
            bad.append(f"thresholds.{f.name} must be > 0")
    if bad:
        raise ProfileError(f"{where}: " + "; ".join(bad))


def load_profile(path: str | os.PathLike[str] | Traversable) -> Profile:
    if not isinstance(path, Traversable):
        path = Path(path)
    if not path.is_file():
        raise ProfileError(f"{path}: no such profile file")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ProfileError(f"{path}: not valid TOML ({exc})") from exc
    return parse_profile(data, str(path))


def available_profiles() -> dict[str, Traversable]:
    """name -> file: the package's profiles (the one profiles folder; the current directory plays no part)."""
    found = [f for f in PACKAGE_PROFILES.iterdir() if f.is_file() and f.name.endswith(".toml")]
    return dict(sorted((f.name.removesuffix(".toml"), f) for f in found))


def resolve_profile(target: str) -> Profile:
    """``target`` = a shipped profile's name (``cpu-int8``) or a path to a TOML file (``.toml`` or a path
    with a directory part)."""
    p = Path(target)
    if p.suffix == ".toml" or os.sep in target or (os.altsep is not None and os.altsep in target):
        return load_profile(p)
    profiles = available_profiles()
    if target not in profiles:
        raise ProfileError(
            f"unknown target profile {target!r}; shipped profiles: {sorted(profiles)} "
            "(or give a path to a .toml)"
        )
    return load_profile(profiles[target])
