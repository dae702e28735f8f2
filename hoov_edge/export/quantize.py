"""Precisions of an exported fp32 graph, with onnxruntime's own tools used as documented:

* ``fp16``: ``onnxruntime.transformers.float16.convert_float_to_float16`` (I/O kept float32 with casts);
* ``int8-dynamic``: ``quantize_dynamic`` on MatMul/Gemm only (dynamic Conv -> ConvInteger has no CPU kernel);
* ``qdq-u8`` / ``qdq-u16`` ...: static QDQ calibrated on closed-loop step feeds. Generic targets use
  ``quant_pre_process`` + ``quantize_static``; the Qualcomm HTP target uses
  ``execution_providers.qnn.qnn_preprocess_model`` + ``get_qnn_qdq_config`` + ``quantize``.
  Output (head) ranges can be set explicitly (``init_overrides`` / ``TensorQuantOverrides``) so that the
  last Gemm does not clip to a calibrated range that is too narrow (the prototype's ``_ov``).

Calibration feeds come from the FP32 step graph run closed-loop over out-of-view windows built with the
real feature pipeline (``evalset``): the states the quantised graph sees are the states it will see.
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import os
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import onnx
import onnxruntime as ort
from onnxruntime.quantization import CalibrationDataReader, QuantFormat, QuantType

from hoov_edge.export.profiles import CALIBRATION_METHODS
from hoov_edge.runtime.engine import session_options

QUANT_TYPES: dict[str, QuantType] = {
    "u8": QuantType.QUInt8,
    "s8": QuantType.QInt8,
    "u16": QuantType.QUInt16,
    "s16": QuantType.QInt16,
}


class CalibrationError(ValueError):
    """No usable calibration data."""


class FeedReader(CalibrationDataReader):
    """A CalibrationDataReader over a list of feed dicts (re-iterable via ``rewind``)."""

    def __init__(self, feeds: Sequence[dict[str, np.ndarray]]) -> None:
        if not feeds:
            raise CalibrationError("empty calibration set: no step feeds to calibrate on")
        self.feeds = list(feeds)
        self._it: Iterator[dict[str, np.ndarray]] = iter(self.feeds)

    def get_next(self) -> dict[str, np.ndarray] | None:
        return next(self._it, None)

    def rewind(self) -> None:
        self._it = iter(self.feeds)

    def __len__(self) -> int:
        return len(self.feeds)


def cpu_session(path: str | os.PathLike[str], threads: int = 1, exact: bool = False) -> ort.InferenceSession:
    """A CPU EP session. ``exact``: basic graph optimisations only, so a QDQ model computes what its
    QuantizeLinear / DequantizeLinear nodes say. (At the extended level onnxruntime rewrites DQ(uint8
    weight) + MatMul into MatMulNBits with accuracy level 4, which re-quantises the float activation to
    int8 in blocks of 32: ~0.7 % of the range off on a 16-bit QDQ conv of the shipped reference, where the
    exact QDQ arithmetic - and QNN HTP - is ~0.05 % off.)"""
    return ort.InferenceSession(
        str(path), session_options(threads, exact=exact), providers=["CPUExecutionProvider"]
    )


def step_state_names(sess: ort.InferenceSession) -> list[str]:
    return [o.name.removeprefix("state_out.") for o in sess.get_outputs() if o.name.startswith("state_out.")]


def collect_step_feeds(
    init_path: str | os.PathLike[str],
    step_path: str | os.PathLike[str],
    windows: Sequence[Any],
    n_feeds: int,
    seed: int = 0,
) -> tuple[list[dict[str, np.ndarray]], np.ndarray]:
    """Closed-loop feeds of the fp32 step graph over ``windows`` (objects with ``.x`` (T,21) and ``.s``).

    Returns (``n_feeds`` feeds: the first 3 steps of every window plus a random sample of the rest,
    all poses produced (N, 9) float32). Raises CalibrationError when there is nothing to calibrate on."""
    if not windows:
        raise CalibrationError("empty calibration set: no out-of-view windows")
    if n_feeds < 1:
        raise CalibrationError("calibration needs at least one step feed")
    init, step = cpu_session(init_path), cpu_session(step_path)
    if "hoov.segment_graph" in step.get_modelmeta().custom_metadata_map:
        raise CalibrationError("a split RMT step (step + segment graphs) cannot be QDQ-calibrated here")
    names = step_state_names(step)
    outs = ["pose", *[f"state_out.{n}" for n in names]]
    candidates: list[tuple[int, int]] = []
    for wi, w in enumerate(windows):
        candidates.extend((wi, k) for k in range(w.x.shape[0] // 8))
    if not candidates:
        raise CalibrationError("empty calibration set: windows have no complete 8-sample step")
    rng = np.random.default_rng(seed)
    early = [c for c in candidates if c[1] < 3]
    rest = [c for c in candidates if c[1] >= 3]
    n_rest = max(0, n_feeds - len(early))
    pick = set(early[:n_feeds])
    if rest and n_rest:
        sel = rng.choice(len(rest), size=min(n_rest, len(rest)), replace=False)
        pick.update(rest[i] for i in sel.tolist())
    feeds: list[dict[str, np.ndarray]] = []
    poses: list[np.ndarray] = []
    for wi, w in enumerate(windows):
        st = init.run([f"state_out.{n}" for n in names], {"s": np.asarray(w.s, np.float32).reshape(1, 5, -1)})
        state = dict(zip(names, st, strict=True))
        for k in range(w.x.shape[0] // 8):
            x = np.ascontiguousarray(w.x[8 * k : 8 * k + 8][None], np.float32)
            feed = {"x": x, **{f"state_in.{n}": state[n] for n in names}}
            if (wi, k) in pick:
                feeds.append({kk: np.array(v, copy=True) for kk, v in feed.items()})
            r = step.run(outs, feed)
            poses.append(r[0].reshape(-1))
            state = dict(zip(names, r[1:], strict=True))
    return feeds, np.stack(poses).astype(np.float32)


def _quiet() -> contextlib.ExitStack:
    """stdout and every logger below ERROR silenced for the block; the root level restored after it (it
    was left at ERROR for the rest of the process, which hid every later warning)."""
    stack = contextlib.ExitStack()
    stack.enter_context(contextlib.redirect_stdout(io.StringIO()))
    root = logging.getLogger()
    stack.callback(root.setLevel, root.level)
    root.setLevel(logging.ERROR)
    return stack


def to_fp16(src: str | os.PathLike[str], dst: str | os.PathLike[str], keep_io_types: bool = True) -> None:
    """fp16 weights and compute; float32 graph I/O (casts at the boundary) when ``keep_io_types``."""
    from onnxruntime.transformers.float16 import convert_float_to_float16

    model = onnx.load(str(src))
    with _quiet():
        m16 = convert_float_to_float16(model, keep_io_types=keep_io_types)
    onnx.save_model(m16, str(dst))
    copy_metadata(src, dst, "fp16")


def activation_matmuls(model: onnx.ModelProto) -> list[str]:
    """Names of MatMul nodes with no constant operand (attention: q.K^T and p.V over the caches)."""
    consts = {i.name for i in model.graph.initializer}
    consts.update(n.output[0] for n in model.graph.node if n.op_type == "Constant")
    return [
        n.name for n in model.graph.node if n.op_type == "MatMul" and not any(i in consts for i in n.input)
    ]


def float_table_gathers(model: onnx.ModelProto) -> list[str]:
    """Gather nodes to keep in float: every Gather except those over a constant 2-D float table with values
    in [-1, 1] (the sinusoidal position table). The sink-bias table (values down to -log W) must stay exact:
    a quantisation step of 0.02 there would break the masked-softmax identity."""
    from onnx import numpy_helper

    tables = {i.name: i for i in model.graph.initializer}
    keep = []
    for n in model.graph.node:
        if n.op_type != "Gather":
            continue
        t = tables.get(n.input[0])
        arr = numpy_helper.to_array(t) if t is not None else None
        ok = arr is not None and arr.dtype == np.float32 and arr.ndim == 2
        if not (ok and arr.min() >= -1.0001 and arr.max() <= 1.0001):
            keep.append(n.name)
    return keep


def quantize_int8_dynamic(
    src: str | os.PathLike[str],
    dst: str | os.PathLike[str],
    per_channel: bool = False,
    weights_only_matmuls: bool = True,
    quantize_pe_table: bool = True,
) -> None:
    """Dynamic INT8 (weights int8, activations quantised at run time) on MatMul/Gemm only.

    ``weights_only_matmuls`` keeps the activation x activation MatMuls (attention over the KV caches) in
    float: quantising them dynamically re-quantises the whole caches at every step (slow) for no gain.
    ``quantize_pe_table`` also stores the sinusoidal position table (a Gather over a constant table with
    values in [-1, 1]) as int8 (2 MB -> 0.5 MB for the paper network); the sink-bias table (values down
    to -log W, where a step of 0.02 would break the exact masked softmax) stays float."""
    from onnxruntime.quantization import quantize_dynamic

    model = onnx.load(str(src), load_external_data=False)
    exclude = activation_matmuls(model) if weights_only_matmuls else []
    ops = ["MatMul", "Gemm"]
    if quantize_pe_table:
        ops.append("Gather")
        exclude.extend(float_table_gathers(model))
    with _quiet():
        quantize_dynamic(
            str(src),
            str(dst),
            op_types_to_quantize=ops,
            per_channel=per_channel,
            weight_type=QuantType.QInt8,
            nodes_to_exclude=exclude,
        )
    copy_metadata(src, dst, "int8-dynamic")


def head_output_tensors(model: onnx.ModelProto, output: str = "pose") -> list[str]:
    """``output`` and, when it is a Concat, the tensors it concatenates (the head outputs)."""
    names = [output]
    for n in model.graph.node:
        if output in n.output and n.op_type == "Concat":
            names.extend(i for i in n.input if i)
    return names


def quantize_qdq(
    src_path: str | os.PathLike[str],
    dst: str | os.PathLike[str],
    feeds: Sequence[dict[str, np.ndarray]],
    *,
    activation: str = "u8",
    weight: str = "s8",
    per_channel: bool = True,
    weight_symmetric: bool | None = None,
    scheme: str = "generic",
    output_range: tuple[float, float] | None = None,
    op_types: list[str] | None = None,
    calibration: str = "minmax",
    percentile: float = 99.99,
) -> None:
    """Static QDQ quantisation calibrated on ``feeds``: ``calibration="minmax"`` takes each activation's
    range from the feeds' extremes, ``"percentile"`` from the central ``percentile`` % of its values
    (onnxruntime's histogram calibrator; a few extreme values no longer widen the range for all others).

    ``scheme="qnn"`` uses the QNN execution-provider recipe (``qnn_preprocess_model`` +
    ``get_qnn_qdq_config``); ``"generic"`` uses ``quant_pre_process`` + ``quantize_static``.
    ``weight_symmetric``: symmetric weights (uint8: zero point 128; ``None``: onnxruntime's default).
    ``output_range`` fixes the range of the pose output and of the head tensors that feed it.
    ``op_types`` (generic scheme) restricts quantisation to those op types, with the attention MatMuls
    (no constant operand) left in float; ``None`` quantises every supported op (what NPUs need).
    """
    from onnxruntime.quantization import CalibrationMethod, quantize, quantize_static
    from onnxruntime.quantization.execution_providers.qnn import get_qnn_qdq_config, qnn_preprocess_model
    from onnxruntime.quantization.shape_inference import quant_pre_process

    if activation not in QUANT_TYPES or weight not in QUANT_TYPES:
        raise ValueError(f"activation/weight types must be in {sorted(QUANT_TYPES)}")
    if calibration not in CALIBRATION_METHODS:
        raise ValueError(f"calibration must be one of {CALIBRATION_METHODS}, got {calibration!r}")
    method = CalibrationMethod.Percentile if calibration == "percentile" else CalibrationMethod.MinMax
    calib_extra: dict[str, float] = (
        {"CalibPercentile": float(percentile)} if method == CalibrationMethod.Percentile else {}
    )
    reader = FeedReader(feeds)
    with tempfile.TemporaryDirectory(prefix="hoov-quant-") as tmp, _quiet():
        pre = os.path.join(tmp, "pre.onnx")
        # qnn_preprocess_model (ORT 1.32) fails on models that carry metadata_props: quantise a copy
        # without them (copy_metadata puts them back afterwards).
        bare = onnx.load(str(src_path))
        del bare.metadata_props[:]
        src = os.path.join(tmp, "bare.onnx")
        onnx.save_model(bare, src)
        overrides: dict[str, list[dict[str, Any]]] = {}
        if scheme == "qnn":
            changed = qnn_preprocess_model(src, pre)
            model_in = pre if changed else src
        elif scheme == "generic":
            quant_pre_process(src, pre, skip_symbolic_shape=True)  # static shapes: ONNX inference suffices
            model_in = pre
        else:
            raise ValueError(f"scheme must be 'generic' or 'qnn', got {scheme!r}")
        if output_range is not None:
            lo, hi = float(output_range[0]), float(output_range[1])
            if not (lo < 0.0 < hi):
                raise ValueError("output_range must straddle 0 (lo < 0 < hi)")
            for name in head_output_tensors(onnx.load(model_in, load_external_data=False)):
                overrides[name] = [{"rmin": np.float32(lo), "rmax": np.float32(hi)}]
        if scheme == "qnn":
            cfg = get_qnn_qdq_config(
                model_in,
                reader,
                calibrate_method=method,
                activation_type=QUANT_TYPES[activation],
                weight_type=QUANT_TYPES[weight],
                per_channel=per_channel,
                weight_symmetric=weight_symmetric,
                init_overrides=overrides or None,
            )
            cfg.extra_options.update(calib_extra)
            quantize(model_in, str(dst), cfg)
        else:
            extra: dict[str, Any] = {"CalibMovingAverage": False, **calib_extra}
            if weight_symmetric is not None:
                extra["WeightSymmetric"] = weight_symmetric
            if overrides:
                extra["TensorQuantOverrides"] = overrides
            if activation in ("u16", "s16") or weight in ("u16", "s16"):
                extra["UseQDQContribOps"] = True
            quantize_static(
                model_in,
                str(dst),
                reader,
                quant_format=QuantFormat.QDQ,
                op_types_to_quantize=op_types,
                nodes_to_exclude=_generic_excludes(model_in) if op_types is not None else None,
                per_channel=per_channel,
                activation_type=QUANT_TYPES[activation],
                weight_type=QUANT_TYPES[weight],
                calibrate_method=method,
                extra_options=extra,
            )
    # the quantiser drops metadata_props (and QNN preprocessing needs a metadata-free copy): restore the
    # contract's hoov.* metadata, so a QDQ graph is a hoov-edge graph like any other
    copy_metadata(src_path, dst, f"qdq-{activation}")


def _generic_excludes(path: str) -> list[str]:
    m = onnx.load(path, load_external_data=False)
    return activation_matmuls(m) + float_table_gathers(m)


def copy_metadata(src: str | os.PathLike[str], dst: str | os.PathLike[str], precision: str) -> None:
    """Carry the fp32 graph's ``hoov.*`` metadata over to a converted model, with its precision."""
    s = onnx.load(str(src), load_external_data=False)
    d = onnx.load(str(dst))
    meta = {p.key: p.value for p in s.metadata_props}
    meta["hoov.precision"] = precision
    if "hoov.inplace_state" in meta:  # re-derived: quantisation may put readers in front of the cache
        from hoov_edge.export.onnx_export import inplace_states

        still = inplace_states(d)
        if still:
            meta["hoov.inplace_state"] = json.dumps(still)
        else:
            del meta["hoov.inplace_state"]
    del d.metadata_props[:]
    for k, v in meta.items():
        d.metadata_props.add(key=k, value=v)
    tmp = Path(str(dst) + ".part")
    onnx.save_model(d, str(tmp))
    os.replace(tmp, dst)


def convert_precision(profile: Any, src: Path, dst: Path, feeds: list[dict[str, np.ndarray]]) -> None:
    """fp32 graph ``src`` -> ``dst`` in the profile's precision (fp16, INT8 dynamic, QDQ); every converter
    keeps the graph's ``hoov.*`` metadata and sets ``hoov.precision`` (the profile's ``precision_tag``)."""
    q = profile.quantization
    if profile.precision == "fp16":
        to_fp16(src, dst)
    elif profile.precision == "int8-dynamic":
        quantize_int8_dynamic(src, dst, per_channel=q.per_channel)
    elif profile.precision == "qdq":
        quantize_qdq(
            src,
            dst,
            feeds,
            activation=q.activation,
            weight=q.weight,
            per_channel=q.per_channel,
            weight_symmetric=q.weight_symmetric,
            scheme=q.scheme,
            output_range=q.output_range,
            op_types=list(q.op_types) or None,
            calibration=q.calibration_method,
            percentile=q.calibration_percentile,
        )
    else:
        raise ValueError(f"nothing to convert for precision {profile.precision}")
