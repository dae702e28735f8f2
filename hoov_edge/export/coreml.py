"""Core ML ML Program (``step.mlpackage``, float16 compute) of the static step graph, for Apple devices.

The torch step module of the profile's ``[export]`` settings is exported (``torch.export``) and converted
by coremltools (``ct.convert(..., convert_to="mlprogram", compute_precision=FLOAT16)``) with the ONNX
graph's input and output names. On Linux coremltools converts but cannot run a model (its runtime is
macOS-only), so the export checks what it can here: the format is an ML Program, the operator histogram
of its ``main`` function, and that every input and output has the ONNX step's name, shape and dtype.
Latency and fp16 accuracy need macOS (``coremltools`` ``MLModel.predict``). Optional package:
``pip install 'hoov-edge[coreml]'``.
"""

from __future__ import annotations

import contextlib
import io
import logging
import shutil
import warnings
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import torch

from hoov_edge.export.onnx_export import ExportError

if TYPE_CHECKING:
    from hoov_edge.export.profiles import Profile
    from hoov_edge.model.layers import HoovBase

NOT_HERE = "latency and fp16 accuracy need macOS: coremltools cannot run a model on Linux"


class CoremlUnavailable(ExportError):
    """coremltools is not installed."""


def coreml_available() -> bool:
    try:
        import coremltools  # noqa: F401
    except ImportError:
        return False
    return True


def _dir_mb(path: Path) -> float:
    return sum(f.stat().st_size for f in path.rglob("*") if f.is_file()) / 1e6


def coreml_export(net: HoovBase, profile: Profile, out: Path) -> dict[str, object]:
    """Convert the step to ``out/step.mlpackage`` and check its program (format, ops, I/O)."""
    try:
        import coremltools as ct
    except ImportError as exc:
        raise CoremlUnavailable(
            "the coreml target needs coremltools: pip install 'hoov-edge[coreml]'"
        ) from exc
    from hoov_edge.export.litert import step_module

    step, args = step_module(net, profile.export_kwargs(net.variant))
    names = list(step.state_spec())
    in_names = ["x", *[f"state_in.{n}" for n in names]]
    out_names = ["pose", *[f"state_out.{n}" for n in names]]
    ct_name = {n: n.replace(".", "_") for n in in_names + out_names}  # Core ML names: no dots
    inputs = [
        ct.TensorType(
            name=ct_name[n], shape=tuple(a.shape), dtype=np.int32 if a.dtype == torch.int32 else np.float32
        )
        for n, a in zip(in_names, args, strict=True)
    ]
    outputs = [ct.TensorType(name=ct_name[n]) for n in out_names]
    dst = out / "step.mlpackage"
    buf = io.StringIO()
    try:
        with torch.no_grad(), warnings.catch_warnings(), contextlib.redirect_stdout(buf):
            warnings.simplefilter("ignore")
            logging.getLogger("coremltools").setLevel(logging.ERROR)
            # torch.export (ATen graph) rather than TorchScript tracing: the traced graph's shape arithmetic
            # (aten::size -> int) does not convert
            prog_in = torch.export.export(step, args).run_decompositions({})
            # coremltools 9's fuse_linear_bias pass fails on a MatMul followed by a scalar Add (the
            # written-out LayerNorm's variance + eps: "IndexError: tuple index out of range"); skip it
            pipeline = ct.PassPipeline.DEFAULT
            pipeline.remove_passes(["common::fuse_linear_bias"])
            ml = ct.convert(
                prog_in,
                pass_pipeline=pipeline,
                inputs=inputs,
                outputs=outputs,
                convert_to="mlprogram",
                compute_precision=ct.precision.FLOAT16,
                minimum_deployment_target=ct.target.iOS16,
            )
            if dst.exists():
                shutil.rmtree(dst)
            ml.save(str(dst))
    except Exception as exc:
        raise ExportError(f"coremltools conversion failed: {type(exc).__name__}: {str(exc)[:600]}") from exc
    spec = ml.get_spec()
    fmt = spec.WhichOneof("Type")
    ops: dict[str, int] = {}
    prog = getattr(ml, "_mil_program", None)
    if prog is not None:
        for op in prog.functions["main"].operations:
            ops[op.op_type] = ops.get(op.op_type, 0) + 1
    want = {
        ct_name[n]: (list(a.shape), "int32" if a.dtype == torch.int32 else "float32")
        for n, a in zip(in_names, args, strict=True)
    }
    with torch.no_grad():
        outs = step(*args)
    want_out = {ct_name[n]: list(o.shape) for n, o in zip(out_names, outs, strict=True)}
    have_in, have_out, problems = {}, {}, []
    for d in spec.description.input:
        have_in[d.name] = list(d.type.multiArrayType.shape)
        dt = {65568: "float32", 131104: "int32", 65552: "float16"}.get(d.type.multiArrayType.dataType, "?")
        if d.name not in want or want[d.name] != (have_in[d.name], dt):
            problems.append(f"input {d.name}: {have_in[d.name]} {dt}, expected {want.get(d.name)}")
    for d in spec.description.output:
        have_out[d.name] = list(d.type.multiArrayType.shape)
        if d.name not in want_out or (have_out[d.name] and want_out[d.name] != have_out[d.name]):
            problems.append(f"output {d.name}: {have_out[d.name]}, expected {want_out.get(d.name)}")
    missing = sorted(set(want) - set(have_in)) + sorted(set(want_out) - set(have_out))
    problems += [f"missing {m}" for m in missing]
    return {
        "file": dst.name,
        "format": fmt,
        "compute_precision": "float16",
        "minimum_deployment_target": "iOS16",
        "size_mb": round(_dir_mb(dst), 3),
        "ops": dict(sorted(ops.items())),
        "inputs": have_in,
        "outputs": have_out,
        "shapes_ok": not problems,
        "problems": problems,
        "numbers": NOT_HERE,
    }
