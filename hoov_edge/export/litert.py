"""LiteRT (.tflite) export of the init and step graphs (Wear OS watches, Android headsets).

The torch step module the ONNX export uses (``graphs.FusedReferenceStep`` / ``FusedRMTStep``, the
profile's ``[export]`` settings) is converted by ``litert-torch`` (``litert_torch.convert``). The init graph
(run once per out-of-view episode) stays ONNX: litert-torch 0.10 converts it, but ai-edge-litert 2.3's
interpreter cannot prepare the result (builtin kernels: "reduce.cc Invalid axis index. Node (MEAN) failed
to prepare"; with XNNPACK: "XNNPack delegate failed to reshape"), reproduced on the tiny and the
paper-size network. Precisions (``[litert] precisions``):

* ``fp32``: the converted step as is;
* ``int8-dynamic``: dynamic-range INT8 (``ai_edge_quantizer.recipe.dynamic_wi8_afp32``: int8 per-channel
  weights, activations quantised on the fly);
* ``int8``: full INT8 (``recipe.static_wi8_ai8``: int8 weights and activations) calibrated on closed-loop
  step states of real recorded motion (BROAD trials, :func:`evalset.broad_windows`);
* ``int16x8``: the same with 16-bit activations (int8 weights, int16 activations and I/O: LiteRT's
  "16x8" integer mode, for NPUs that run it), calibrated the same way, its ranges with the headroom of
  :data:`RANGE_HEADROOM`.

Everything runs here with ``ai-edge-litert``'s interpreter (x86 CPU kernels): parity (max abs pose
difference against the fp32 ONNX step, closed loop) and accuracy in cm. On-device latency and NPU
delegation need the device. The packages are optional (``pip install 'hoov-edge[litert]'``); a profile
that needs them raises :class:`LitertUnavailable` with that hint when they are missing.

Signature: ``serving_default`` with inputs ``args_0`` (x) and ``args_<1+i>`` (state ``i`` in
``hoov.state`` order), outputs ``output_0`` (pose) and ``output_<1+i>`` (the new states); the init graph
takes ``args_0`` (s) and returns the states as ``output_<i>``.
"""

from __future__ import annotations

import contextlib
import io
import logging
import os
import warnings
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
import torch

from hoov_edge.export.onnx_export import ExportError
from hoov_edge.export.profiles import LITERT_STATIC_PRECISIONS

if TYPE_CHECKING:
    from ai_edge_litert.interpreter import Interpreter, SignatureRunner

    from hoov_edge.data.dataset import Window
    from hoov_edge.export.graphs import FusedReferenceStep, FusedRMTStep
    from hoov_edge.export.profiles import ExportKwargs, Profile
    from hoov_edge.model.layers import HoovBase

SIGNATURE = "serving_default"

# (scale, zero point, dtype) of an int8 / uint8 quantised signature tensor
_QParams = tuple[float, int, "np.dtype[np.int8] | np.dtype[np.uint8]"]


class LitertUnavailable(ExportError):
    """litert-torch / ai-edge-litert / ai-edge-quantizer are not installed."""


def litert_available() -> bool:
    try:
        _require()
    except LitertUnavailable:
        return False
    return True


def _require() -> None:
    try:
        import ai_edge_litert.interpreter  # noqa: F401
        import ai_edge_quantizer  # noqa: F401
        import litert_torch  # noqa: F401
    except ImportError as exc:
        raise LitertUnavailable(
            f"the litert target needs litert-torch and ai-edge-litert ({exc.name} is missing): "
            "pip install 'hoov-edge[litert]'"
        ) from exc


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    """litert-torch prints a progress tree and TensorFlow-style logs; keep them out of the export's."""
    buf = io.StringIO()
    os.environ["TQDM_DISABLE"] = "1"  # ai-edge-quantizer's progress bars where it leaves `disable` unset
    # its calibrator passes `disable=False` for large models, so its bar goes to sys.stderr: taken here too
    # (errors still arrive as exceptions, which the callers turn into ExportError)
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name in ("litert_torch", "absl", "torch.export"):
            logging.getLogger(name).setLevel(logging.ERROR)
        yield


def convert_module(module: torch.nn.Module, args: tuple[torch.Tensor, ...], dst: Path) -> Path:
    """``litert_torch.convert(module, args)`` -> ``dst`` (.tflite, float32)."""
    _require()
    import litert_torch

    try:
        with _quiet(), torch.no_grad():
            edge = litert_torch.convert(module.eval(), args)
            edge.export(str(dst))
    except Exception as exc:
        raise ExportError(f"litert-torch conversion failed: {type(exc).__name__}: {str(exc)[:600]}") from exc
    return dst


# Ops that full INT8 leaves in float: the step's only SQRT / MAXIMUM / DIV are the two vector
# normalisations of the 6D rotation output (a / max(|a|, eps)); with int8 activations the divisor of a short
# vector quantises to the zero point and the interpreter refuses the division ("div.cc data[i] !=
# zero_point"), seen on real BROAD windows with the shipped reference.
FLOAT_OPS_IN_FULL_INT8 = ("SQRT", "MAXIMUM", "DIV")


#: each calibrated build's activation ranges are the calibration extremes times this factor. The closed-loop
#: step carries its own pose and elbow as states, and a range cut at the calibration set's extremes clamps
#: a prediction that runs further on other motion. On the held-out BROAD trials (11, 14, 15, 24, 27) the
#: shipped reference's int16x8 step was 0.53 cm "better" than fp32 in the mean, the median window +0.006 cm:
#: six windows whose fp32 poses run 0.92-1.31 m from the hand-off origin, clamped to 0.59-0.99 m. 16-bit
#: activations can spare one bit of resolution: 2x. Full INT8 cannot (docs/export.md): 1x.
RANGE_HEADROOM = {"int8": 1.0, "int16x8": 2.0}


def _static_recipe(activation_bits: int = 8) -> object:
    """ai-edge-quantizer's ``static_wi8_ai8`` (``activation_bits`` 16: ``static_wi8_ai16``; int8
    per-channel weights) with :data:`FLOAT_OPS_IN_FULL_INT8` kept in float."""
    from ai_edge_quantizer import algorithm_manager, qtyping, recipe, recipe_manager

    rm = recipe_manager.RecipeManager()
    rm.load_quantization_recipe(
        recipe.static_wi8_ai16() if activation_bits == 16 else recipe.static_wi8_ai8()
    )
    for op in FLOAT_OPS_IN_FULL_INT8:
        rm.add_quantization_config(
            regex=".*",
            operation_name=qtyping.TFLOperationName(op),
            algorithm_key=algorithm_manager.AlgorithmName.NO_QUANTIZE,
        )
    return rm.get_quantization_recipe()


def quantize_tflite(
    src: Path, dst: Path, precision: str, calibration: Sequence[dict[str, np.ndarray]] = ()
) -> Path:
    """``fp32`` .tflite -> dynamic-range (``int8-dynamic``) or full INT8 (``int8``, calibrated on the
    signature feeds ``calibration``) with ai-edge-quantizer."""
    _require()
    from ai_edge_quantizer import quantizer, recipe

    if precision == "int8-dynamic":
        rec = recipe.dynamic_wi8_afp32()
    elif precision in LITERT_STATIC_PRECISIONS:
        if not calibration:
            raise ExportError(f"{precision} LiteRT needs calibration feeds (none were given)")
        rec = _static_recipe(LITERT_STATIC_PRECISIONS[precision])
    else:
        raise ValueError(f"no LiteRT quantisation for precision {precision!r}")
    try:
        with _quiet():
            q = quantizer.Quantizer(str(src), rec)
            cal = None
            if q.need_calibration:
                cal = _calibrate_extremes(src, rec, calibration, RANGE_HEADROOM[precision])
            q.quantize(cal, enable_progress_bar=False, enable_progress_report=False).export_model(
                str(dst), overwrite=True
            )
    except Exception as exc:
        raise ExportError(f"ai-edge-quantizer ({precision}) failed: {type(exc).__name__}: {exc}") from exc
    repair_signature_outputs(dst)
    return dst


def _calibrate_extremes(
    src: Path, rec: object, calibration: Sequence[dict[str, np.ndarray]], headroom: float = 1.0
) -> dict[str, object]:
    """Each tensor's range over all the calibration feeds (their min and max), times ``headroom``.
    ``Quantizer.calibrate`` keeps a moving average of the per-feed ranges instead (smoothing 0.95), which
    clipped the carried elbow to +-0.41 m and the pose to +-0.81 m while real windows reach 0.92 and
    1.02 m."""
    from ai_edge_quantizer import calibrator, recipe_manager
    from ai_edge_quantizer.utils import qsv_utils

    rm = recipe_manager.RecipeManager()
    rm.load_quantization_recipe(rec)
    c = calibrator.Calibrator(str(src), num_threads=1, qsv_update_func=qsv_utils.min_max_update)
    c.calibrate({SIGNATURE: list(calibration)}, rm)
    qsvs = dict(c.get_model_qsvs())
    if headroom != 1.0:
        for name, qsv in qsvs.items():
            if isinstance(qsv, dict) and "min" in qsv and "max" in qsv:
                qsvs[name] = {
                    **qsv,
                    "min": np.asarray(qsv["min"]) * headroom,
                    "max": np.asarray(qsv["max"]) * headroom,
                }
    return qsvs


def repair_signature_outputs(path: Path) -> list[str]:
    """Point every signature output at a tensor the subgraph keeps; returns the outputs re-pointed.

    ai-edge-quantizer (0.10) re-points a signature output to the (de)quantised copy it inserts before a
    graph output only when nothing else reads that output (``consumers == [-1]``). An output that another
    op also reads - the step's deep conv buffers, which the next conv consumes - keeps naming the inner
    tensor, which is no longer a subgraph output: the interpreter's arena reuses its memory and the
    signature returns another tensor's bytes. The subgraph's own output is the QUANTIZE/DEQUANTIZE of
    that tensor; the signature is pointed at it."""
    from ai_edge_litert import schema_py_generated as schema
    from ai_edge_litert.tools import flatbuffer_utils as fb

    model = fb.read_model(str(path))
    codes = [max(c.builtinCode, c.deprecatedBuiltinCode) for c in model.operatorCodes]
    copy_ops = (schema.BuiltinOperator.QUANTIZE, schema.BuiltinOperator.DEQUANTIZE)
    fixed: list[str] = []
    for sig in model.signatureDefs or []:
        sg = model.subgraphs[sig.subgraphIndex]
        outs = {int(i) for i in sg.outputs}
        for item in sig.outputs or []:
            if item.tensorIndex in outs:
                continue
            copies = [
                int(op.outputs[0])
                for op in sg.operators
                if codes[op.opcodeIndex] in copy_ops
                and int(op.inputs[0]) == item.tensorIndex
                and int(op.outputs[0]) in outs
            ]
            name = item.name.decode() if isinstance(item.name, bytes) else str(item.name)
            if len(copies) != 1:
                raise ExportError(f"{path.name}: signature output {name!r} names no subgraph output")
            item.tensorIndex = copies[0]
            fixed.append(name)
    if fixed:
        path.write_bytes(bytes(fb.convert_object_to_bytearray(model)))
    return fixed


def _interpreter(path: Path, xnnpack: bool = True) -> tuple[Interpreter, SignatureRunner]:
    """Interpreter + signature runner, 1 thread; ``xnnpack=False``: the builtin kernels only (the init
    graph: XNNPACK's delegate fails to prepare one of its nodes)."""
    from ai_edge_litert.interpreter import Interpreter, OpResolverType

    kw: dict[str, object] = {}
    if not xnnpack:
        kw["experimental_op_resolver_type"] = OpResolverType.BUILTIN_WITHOUT_DEFAULT_DELEGATES
    it = Interpreter(model_path=str(path), num_threads=1, **kw)
    return it, it.get_signature_runner(SIGNATURE)


def tflite_ops(path: Path) -> dict[str, int]:
    """Operator histogram of a .tflite (the interpreter's op details)."""
    it, _ = _interpreter(path)
    counts: dict[str, int] = {}
    for op in it._get_ops_details():
        counts[op["op_name"]] = counts.get(op["op_name"], 0) + 1
    return dict(sorted(counts.items()))


def _qparams(detail: dict[str, Any]) -> _QParams | None:
    """(scale, zero point, dtype) of a quantised (int8 / int16) signature tensor, else None."""
    dt = np.dtype(detail["dtype"])
    if dt not in (np.int8, np.uint8, np.int16):
        return None
    q = detail.get("quantization_parameters") or {}
    scales, zps = q.get("scales", []), q.get("zero_points", [])
    if dt == np.int16 and len(scales) == 0:
        return None  # a plain integer tensor
    if len(scales) != 1:
        raise ExportError(f"a .tflite input/output quantised with {len(scales)} scales is not supported")
    return float(scales[0]), int(zps[0]), dt


def _quantise(v: np.ndarray, qp: _QParams | None) -> np.ndarray:
    if qp is None or not np.issubdtype(np.asarray(v).dtype, np.floating):
        return v
    scale, zp, dt = qp
    info = np.iinfo(dt)
    return np.clip(np.rint(v / scale) + zp, info.min, info.max).astype(dt)


def _dequantise(v: np.ndarray, qp: _QParams | None) -> np.ndarray:
    if qp is None:
        return v
    scale, zp, _ = qp
    return ((v.astype(np.float32) - zp) * scale).astype(np.float32)


class TfliteStepper:
    """Closed loop: the ONNX init graph (onnxruntime) then the .tflite step on ai-edge-litert's
    interpreter (XNNPACK, 1 thread), with the ONNX graphs' state contract."""

    def __init__(self, init_onnx: Path, step_path: Path, xnnpack: bool = True) -> None:
        from hoov_edge.export.quantize import cpu_session

        self.path = step_path
        self._init = cpu_session(init_onnx)
        self.names = [o.name.removeprefix("state_out.") for o in self._init.get_outputs()]
        _, self._step = _interpreter(step_path, xnnpack=xnnpack)
        # full INT8 graphs take and give int8 tensors: (de)quantise at the boundary with their parameters
        self._qin = {k: _qparams(v) for k, v in self._step.get_input_details().items()}
        self._qout = {k: _qparams(v) for k, v in self._step.get_output_details().items()}
        self.state: list[np.ndarray] = []

    def reset(self, s: np.ndarray) -> None:
        self.state = list(self._init.run(None, {"s": np.asarray(s, np.float32).reshape(1, 5, -1)}))

    def feed(self, x8: np.ndarray) -> dict[str, np.ndarray]:
        """The signature inputs of one step (x + the current state): what calibration records."""
        f = {"args_0": np.asarray(x8, np.float32).reshape(1, 8, -1)}
        f.update({f"args_{i + 1}": a for i, a in enumerate(self.state)})
        return f

    def step(self, x8: np.ndarray) -> np.ndarray:
        feed = {k: _quantise(v, self._qin.get(k)) for k, v in self.feed(x8).items()}
        try:
            raw = self._step(**feed)
        except RuntimeError as exc:  # a kernel refusing a value (e.g. a quantised divisor at its zero point)
            raise ExportError(f"the LiteRT interpreter failed on {self.path.name}: {exc}") from exc
        out = {k: _dequantise(v, self._qout.get(k)) for k, v in raw.items()}
        self.state = [out[f"output_{i + 1}"] for i in range(len(self.names))]
        return np.asarray(out["output_0"], np.float64).reshape(9)

    def poses(self, w: Window) -> np.ndarray:
        self.reset(w.s)
        return np.stack([self.step(w.x[8 * k : 8 * k + 8]) for k in range(w.tokens)])


class StepFeeder(Protocol):
    """What calibration needs of a closed-loop stepper (:class:`TfliteStepper`)."""

    def reset(self, s: np.ndarray) -> None: ...
    def feed(self, x8: np.ndarray) -> dict[str, np.ndarray]: ...
    def step(self, x8: np.ndarray) -> object: ...


def calibration_feeds(
    stepper: StepFeeder, windows: Sequence[Window], steps: int, seed: int
) -> list[dict[str, np.ndarray]]:
    """Closed-loop fp32 step feeds over ``windows``: the first 3 steps of every window plus a random
    sample of the rest (the states a deployed step sees, caches full), ``steps`` in all.

    The sample is drawn before the loop and only the picked feeds are copied: each feed holds the whole
    step state (the caches, megabytes), so keeping every step of a few minutes of motion would need tens
    of GB."""
    rng = np.random.default_rng(seed)
    n_early = sum(min(3, w.tokens) for w in windows)
    n_rest_all = sum(max(0, w.tokens - 3) for w in windows)
    n_rest = max(0, steps - n_early)
    pick: set[int] = (
        set(rng.choice(n_rest_all, size=min(n_rest, n_rest_all), replace=False).tolist())
        if n_rest_all
        else set()
    )
    early: list[dict[str, np.ndarray]] = []
    rest: list[dict[str, np.ndarray]] = []  # in the order of the rest's indices, as picked
    i_rest = 0
    for w in windows:
        stepper.reset(w.s)
        for k in range(w.tokens):
            if k < 3 or i_rest in pick:
                f = stepper.feed(w.x[8 * k : 8 * k + 8])
                (early if k < 3 else rest).append({n: a.copy() for n, a in f.items()})
            if k >= 3:
                i_rest += 1
            stepper.step(w.x[8 * k : 8 * k + 8])
    return (early + rest)[: max(steps, 1)]


def file_mb(path: Path) -> float:
    return os.path.getsize(path) / 1e6


def step_module(
    net: HoovBase, kwargs: ExportKwargs
) -> tuple[FusedReferenceStep | FusedRMTStep, tuple[torch.Tensor, ...]]:
    """The fused torch step module of the ONNX export's settings and its example inputs."""
    from hoov_edge.export.graphs import FusedReferenceInit, FusedReferenceStep, FusedRMTStep
    from hoov_edge.model.config import STEP_SAMPLES
    from hoov_edge.model.reference import HoovReference

    cfg = net.cfg
    step: FusedReferenceStep | FusedRMTStep
    if net.variant == "reference":
        assert isinstance(net, HoovReference)  # the class that carries variant "reference"
        step = FusedReferenceStep(
            net, kwargs["cache"], kwargs["conv_gemm"], kwargs["attention"], kwargs["mobile"]
        )
    else:
        step = FusedRMTStep(
            net, kwargs["conv_gemm"], one_graph=True, attention=kwargs["attention"], mobile=kwargs["mobile"]
        )
    step.copy_carried = True  # no output aliasing an input (see _FusedParts._prior)
    init = FusedReferenceInit(net, kwargs["conv_gemm"]).eval()
    with torch.no_grad():
        st = init(torch.zeros(1, cfg.s_len, cfg.s_dim))
    return step.eval(), (torch.zeros(1, STEP_SAMPLES, cfg.x_dim), *st)


def time_tflite_step(stepper: TfliteStepper, w: Window, steps: int = 200, warmup: int = 20) -> float:
    """Median ms of one closed-loop .tflite step here (1 thread, x86): not a device figure."""
    import time

    stepper.reset(w.s)
    ts: list[float] = []
    for k in range(warmup + steps):
        x8 = w.x[8 * (k % w.tokens) : 8 * (k % w.tokens) + 8]
        t0 = time.perf_counter_ns()
        stepper.step(x8)
        if k >= warmup:
            ts.append((time.perf_counter_ns() - t0) / 1e6)
    return float(np.median(ts))


def litert_export(
    net: HoovBase,
    profile: Profile,
    out: Path,
    init_onnx: Path,
    step_onnx: Path,
    eval_windows: Sequence[Window],
    calib_windows: Sequence[Window],
    real_eval_windows: Sequence[Window],
    torch_poses: Callable[[Window], np.ndarray],
    note: Callable[[str], None] = print,
    sim_calib_windows: Sequence[Window] = (),
) -> dict[str, object]:
    """Write ``out/step_<precision>.tflite`` for the profile's ``[litert] precisions`` and check each:
    parity against the fp32 ONNX step (closed loop, max abs pose difference), accuracy in cm on the
    profile's evaluation windows and on real BROAD windows not used for calibration, op histogram, size,
    and the interpreter's step time here. Full INT8 calibrates on the real windows ``calib_windows`` plus
    the profile's simulated calibration windows ``sim_calib_windows`` (BROAD has no head motion: real
    windows alone leave the ranges of head-motion features uncovered). ``torch_poses(window)`` gives
    PyTorch's poses (the reference)."""
    from hoov_edge.export.evalset import accuracy
    from hoov_edge.export.report import ort_step_poses

    _require()
    lp = profile.litert
    step, args = step_module(net, profile.export_kwargs(net.variant))
    fp32 = out / "step_fp32.tflite"
    convert_module(step, args, fp32)
    res: dict[str, Any] = {
        "init": f"{init_onnx.name} (ONNX on onnxruntime: the interpreter cannot prepare the converted init)",
        "calibration": {
            "source": "BROAD recordings (real IMU + optical wrist pose, CC BY 4.0) + simulated sessions",
            "windows": len(calib_windows),
            "tokens": int(sum(w.tokens for w in calib_windows)),
            "simulated_windows": len(sim_calib_windows),
        },
        "real_evaluation": {
            "windows": len(real_eval_windows),
            "tokens": int(sum(w.tokens for w in real_eval_windows)),
        },
        "precisions": {},
    }
    feeds: list[dict[str, np.ndarray]] = []
    if lp.calibrated:
        seed = profile.calibration.seed
        stepper = TfliteStepper(init_onnx, fp32)
        n_real = lp.calibration_steps if not sim_calib_windows else lp.calibration_steps // 2
        feeds = calibration_feeds(stepper, calib_windows, n_real, seed)
        if sim_calib_windows:
            feeds += calibration_feeds(stepper, sim_calib_windows, lp.calibration_steps - n_real, seed + 1)
        res["calibration"]["feeds"] = len(feeds)
    par_ws = sorted(eval_windows, key=lambda w: -w.tokens)[:3]
    onnx_ref = [ort_step_poses(init_onnx, step_onnx, w)[0] for w in par_ws]
    t_eval = [torch_poses(w) for w in eval_windows]
    t_real = [torch_poses(w) for w in real_eval_windows]
    acc_t, acc_t_real = accuracy(t_eval, list(eval_windows)), None
    if real_eval_windows:
        acc_t_real = accuracy(t_real, list(real_eval_windows))
    for prec in lp.precisions:
        path = fp32 if prec == "fp32" else out / f"step_{prec}.tflite"
        if prec != "fp32":
            quantize_tflite(fp32, path, prec, feeds)
        # the integer builds on the builtin kernels: TFLite's reference integer arithmetic
        xnn = prec not in LITERT_STATIC_PRECISIONS
        stp = TfliteStepper(init_onnx, path, xnnpack=xnn)
        par = max(float(np.abs(stp.poses(w) - r).max()) for w, r in zip(par_ws, onnx_ref, strict=True))
        acc = accuracy([stp.poses(w) for w in eval_windows], list(eval_windows))
        row: dict[str, object] = {
            "file": path.name,
            "size_mb": round(file_mb(path), 3),
            "ops": tflite_ops(path),
            "max_abs_pose_vs_onnx_fp32": par,
            "accuracy": acc,
            "mean_pos_delta_cm": acc["mean_pos_cm"] - acc_t["mean_pos_cm"],
            "rot_delta_deg": acc["mean_rot_deg"] - acc_t["mean_rot_deg"],
            "kernels": "XNNPACK" if xnn else "builtin (reference integer kernels)",
            "x86_step_ms": time_tflite_step(stp, par_ws[0]),
        }
        if acc_t_real is not None:
            acc_r = accuracy([stp.poses(w) for w in real_eval_windows], list(real_eval_windows))
            row["accuracy_real"] = acc_r
            row["mean_pos_delta_cm_real"] = acc_r["mean_pos_cm"] - acc_t_real["mean_pos_cm"]
        res["precisions"][prec] = row
        note(
            f"litert {prec}: {row['size_mb']:.2f} MB, max |tflite - onnx fp32| {par:.2e}, "
            f"mean pos change {row['mean_pos_delta_cm']:+.3f} cm"
            + (f" (real {row['mean_pos_delta_cm_real']:+.3f} cm)" if "mean_pos_delta_cm_real" in row else "")
        )
    res["torch_accuracy"] = acc_t
    if acc_t_real is not None:
        res["torch_accuracy_real"] = acc_t_real
    return res
