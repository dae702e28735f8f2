"""``run_export``: checkpoint + target profile -> ONNX graphs + ``report.json``, all checked.

Stages: load the checkpoint; export the fp32 graphs; build the evaluation (and calibration) windows from
simulated sessions through the real feature pipeline; fp32 parity of every graph against PyTorch and of the
step graph (closed loop) against the full graph; conversion to the profile's precision (fp16 / int8
dynamic / static QDQ calibrated on closed-loop fp32 step states); accuracy of the converted graphs against
the PyTorch model (mean position error in cm, rotation error in deg, and their change); per-step latency
(CPU EP, 1 thread, pinned); the QNN HTP proof where the profile asks for it; thresholds.

Everything is written into a temporary directory next to ``out`` and renamed at the end: ``out`` only ever
holds a complete export whose thresholds were met. An export that misses thresholds is moved to
``out.failed`` (for inspection) and :class:`ExportFailed` says which thresholds were missed.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TextIO, TypedDict

import numpy as np
import torch

from hoov_edge import __version__
from hoov_edge.export.evalset import Window, WindowSet, accuracy, simulated_windows
from hoov_edge.export.graphs import to_model_state
from hoov_edge.export.onnx_export import ExportError, count_macs, export_graph, op_counts
from hoov_edge.export.profiles import DataSection, Profile
from hoov_edge.export.quantize import (
    CalibrationError,
    collect_step_feeds,
    convert_precision,
    cpu_session,
)
from hoov_edge.export.timing import file_mb, pinned, time_full, time_step
from hoov_edge.runtime.engine import StepEngine


class ExportFailed(RuntimeError):
    """The export ran but missed thresholds (``report`` holds the details)."""

    def __init__(self, message: str, report: dict[str, object]) -> None:
        super().__init__(message)
        self.report = report


class NetworkMismatch(ExportError):
    """The checkpoint's network is not the one the profile is for (``[network]``)."""


class OutputFolderError(ExportError):
    """The export folder holds files an export did not write (it would be replaced)."""


#: what an export writes into its folder (anything else there is someone else's)
EXPORT_FILES = ("report.json", "init.onnx", "step.onnx", "segment.onnx", "full.onnx", "step_qnn_ctx.onnx")
EXPORT_SUFFIXES = (".tflite", ".mlpackage")


def check_network(p: Profile, net: torch.nn.Module, checkpoint: str | os.PathLike[str]) -> None:
    """Raise :class:`NetworkMismatch` when the checkpoint's network breaks the profile's ``[network]``."""
    cfg = net.cfg
    n = p.network
    have = {"variant": net.variant, "feature_layout": cfg.feature_layout, "window_tokens": cfg.window_tokens}
    want = {"variant": n.variant, "feature_layout": n.feature_layout, "window_tokens": n.window_tokens}
    bad = [f"{k} {have[k]!r} (profile: {v!r})" for k, v in want.items() if v is not None and v != have[k]]
    if bad:
        raise NetworkMismatch(
            f"checkpoint {checkpoint} does not match profile {p.name!r} ({p.path or p.name}): "
            + ", ".join(bad)
        )


def check_output_folder(out: Path) -> None:
    """``out`` (and ``out.failed``) must be new, empty, or an earlier export (only the files an export
    writes, with its report.json): the export replaces it as a whole, so anything else in it would be
    lost. Raises :class:`OutputFolderError` naming the foreign entries."""
    for d in (out, out.with_name(out.name + ".failed")):
        if not d.exists():
            continue
        if not d.is_dir():
            raise OutputFolderError(f"{d} exists and is not a folder: choose a new or empty export folder")
        entries = sorted(e.name for e in d.iterdir())
        foreign = [e for e in entries if e not in EXPORT_FILES and not e.endswith(EXPORT_SUFFIXES)]
        if entries and "report.json" not in entries:
            foreign = entries
        if foreign:
            shown = ", ".join(foreign[:5]) + (f" and {len(foreign) - 5} more" if len(foreign) > 5 else "")
            raise OutputFolderError(
                f"{d} already holds other files ({shown}); an export replaces its folder as a whole: "
                "choose a new or empty folder (or one that holds only an earlier export)"
            )


class Progress:
    """One line per stage on stderr, with elapsed time."""

    def __init__(self, total: int, stream: TextIO | None = None, quiet: bool = False) -> None:
        self.total, self.i, self.t0 = total, 0, time.monotonic()
        self.stream = stream or sys.stderr
        self.quiet = quiet

    def __call__(self, what: str) -> None:
        self.i += 1
        if not self.quiet:
            el = time.monotonic() - self.t0
            print(f"[{self.i}/{self.total}] {el:6.1f}s  {what}", file=self.stream, flush=True)

    def note(self, what: str) -> None:
        if not self.quiet:
            print(f"          {what}", file=self.stream, flush=True)


# ------------------------------------------------------------------------------------------- running graphs
def ort_step_poses(
    init_path: Path, step_path: Path, w: Window, exact: bool = False
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Closed-loop poses (T/8, 9) of an init+step pair over one window, and the final state, through the
    runtime's engine (which also runs a split RMT's segment graph, found next to the step graph);
    ``exact``: the QDQ arithmetic as written (``StepEngine(exact=True)``)."""
    eng = StepEngine(init_path, step_path, exact=exact)
    eng.reset(w.s.reshape(1, 5, -1))
    poses = [eng.step(w.x[8 * k : 8 * k + 8]) for k in range(w.tokens)]
    return np.asarray(poses, np.float64).reshape(-1, 9), eng.state()


def ort_full_poses(full_path: Path, w: Window) -> np.ndarray:
    sess = cpu_session(full_path)
    r = sess.run(
        ["poses"], {"x": w.x[None].astype(np.float32), "s": w.s.reshape(1, 5, -1).astype(np.float32)}
    )
    return np.asarray(r[0][0], np.float64)


def torch_poses(net: torch.nn.Module, w: Window, window: int | None) -> np.ndarray:
    """PyTorch poses with the step's semantics (reference: banded attention of the KV window)."""
    x = torch.from_numpy(w.x[None].astype(np.float32))
    s = torch.from_numpy(w.s.reshape(1, 5, -1).astype(np.float32))
    with torch.no_grad():
        y = net(x, s, window_tokens=window) if net.variant == "reference" else net(x, s)
    return y[0].double().numpy()


# --------------------------------------------------------------------------------------------- thresholds
class _CheckFields(TypedDict):
    name: str
    value: float | str | None  # a measured number, or a verdict (the mobile usability check)
    limit: float | str
    passed: bool


class ThresholdCheck(_CheckFields, total=False):
    """One threshold of the report; ``gate``: whether it decides ``passed`` (set by :func:`run_export`)."""

    gate: bool


def _check(name: str, value: float | None, limit: float | None, cmp: str = "<=") -> ThresholdCheck | None:
    if limit is None:
        return None
    ok = value is not None and math.isfinite(value) and (value <= limit if cmp == "<=" else value >= limit)
    return {"name": name, "value": value, "limit": limit, "passed": bool(ok)}


def _check_change(name: str, value: float | None, limit: float | None) -> ThresholdCheck | None:
    """A change against the reference (PyTorch, fp32) judged by its size: a quantised build that is
    more than ``limit`` *better* deviates as much as one that is worse (the sign stays in the report's
    accuracy section)."""
    return _check(name, None if value is None else abs(value), limit)


def _clean(o: object) -> object:
    """Strict JSON: NaN/inf -> None, numpy -> python."""
    if isinstance(o, dict):
        return {str(k): _clean(v) for k, v in o.items()}
    if isinstance(o, list | tuple):
        return [_clean(v) for v in o]
    if isinstance(o, np.generic):
        o = o.item()
    if isinstance(o, float) and not math.isfinite(o):
        return None
    return o


def needs_calibration(p: Profile) -> bool:
    """Whether an export with profile ``p`` calibrates on the profile's ``[calibration]`` sessions: QDQ
    graphs, the QNN check's feeds, and every calibrated LiteRT build (int8 and int16x8 alike)."""
    return p.precision == "qdq" or p.qnn.check or (p.target == "litert" and p.litert.calibrated)


def _simulated_set(d: DataSection) -> WindowSet:
    """The out-of-view windows a profile's ``[evaluation]`` / ``[calibration]`` section describes."""
    return simulated_windows(
        d.sessions, d.seed, duration=d.duration, fov=d.fov, min_tokens=d.min_tokens, max_tokens=d.max_tokens
    )


# ------------------------------------------------------------------------------------------------ export
def run_export(
    checkpoint: str | os.PathLike[str],
    profile: Profile,
    out: str | os.PathLike[str],
    *,
    quiet: bool = False,
    overwrite: bool = True,
    windows: WindowSet | None = None,
    calib_windows: WindowSet | None = None,
    latency: bool = True,
    progress_stream: TextIO | None = None,
    enforce_latency: bool | None = None,
    real_windows: tuple[WindowSet, WindowSet] | None = None,
) -> dict[str, Any]:
    """Export ``checkpoint`` for ``profile`` into directory ``out``; returns the report dict.

    Raises CheckpointError (bad checkpoint), CalibrationError (no calibration data), ExportError (the
    exporter failed) or ExportFailed (thresholds missed; the files are in ``out.failed``). ``windows`` /
    ``calib_windows`` override the profile's simulated evaluation / calibration sets (tests);
    ``real_windows`` = (calibration, evaluation) windows of real motion for the ``litert`` target
    (default: the profile's BROAD trials)."""
    from hoov_edge.model.checkpoint import load_checkpoint

    out = Path(out)
    if out.exists() and not overwrite:
        raise FileExistsError(f"{out} exists (use --overwrite)")
    p = profile
    extra_stages = (1 if p.qnn.check else 0) + (1 if p.target in ("litert", "coreml") else 0)
    prog = Progress(8 + extra_stages, progress_stream, quiet)
    t_start = time.monotonic()
    prog(f"loading checkpoint {checkpoint}")
    net, meta = load_checkpoint(checkpoint)
    check_network(p, net, checkpoint)
    check_output_folder(out)
    torch.set_num_threads(1)
    cfg = net.cfg
    sha = str(meta.get("weights_sha256", ""))
    window = cfg.window_tokens if net.variant == "reference" else None
    graphs, converted = p.graphs_for(net.variant), p.converted_graphs(net.variant)
    full_window = window if (p.export.full_window == "step") else None
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes it 0700; the export is an ordinary directory
    report: dict[str, Any] = {
        "hoov_edge_version": __version__,
        "checkpoint": str(checkpoint),
        "checkpoint_sha256": sha,
        "checkpoint_provenance": meta.get("provenance", {}),
        "variant": net.variant,
        "config": cfg.to_dict(),
        "profile": p.to_dict(),
        "graphs": {},
    }
    try:
        prog("building evaluation windows (simulated sessions -> fusion pipeline)")
        ev = p.evaluation
        if windows is None:
            windows = _simulated_set(ev)
        if len(windows) == 0:
            raise CalibrationError("empty evaluation set: the simulated sessions gave no out-of-view window")
        prog.note(f"{len(windows)} windows, {windows.tokens} tokens, skipped {windows.skipped}")
        report["evaluation_set"] = {
            "windows": len(windows),
            "tokens": windows.tokens,
            "skipped": windows.skipped,
            "sessions": ev.sessions,
            "seed": ev.seed,
            "duration_s": ev.duration,
            "fov": ev.fov,
        }

        if needs_calibration(p):
            cal = p.calibration
            if calib_windows is None:
                calib_windows = _simulated_set(cal)
            if len(calib_windows) == 0:
                raise CalibrationError(
                    "empty calibration set: the calibration sessions gave no out-of-view window"
                )
        fp = tmp / "fp32"
        fp.mkdir()
        prog(f"exporting fp32 graphs {list(graphs)} (opset {p.opset}, {net.variant}, cache {p.export.cache})")
        paths32: dict[str, Path] = {}
        for g in graphs:
            t0 = time.monotonic()
            export_graph(
                net,
                g,
                fp / f"{g}.onnx",
                **p.export_kwargs(net.variant),
                full_window=full_window,
                checkpoint_sha256=sha,
                # the RMT's full graph unrolls its segment loop: static T = the longest parity window
                example_tokens=max(w.tokens for w in windows.windows) if net.variant == "rmt" else 16,
            )
            paths32[g] = fp / f"{g}.onnx"
            prog.note(f"{g}: {file_mb(paths32[g]):.2f} MB in {time.monotonic() - t0:.1f}s")

        # ---------------------------------------------------------------- fp32 parity
        prog("fp32 parity: onnxruntime vs PyTorch (every graph), step (closed loop) vs full")
        par = fp32_parity(net, paths32, windows.windows, window, full_window)
        report["parity_fp32"] = par
        prog.note(", ".join(f"{k} {v:.2e}" for k, v in par.items() if isinstance(v, float)))

        # ---------------------------------------------------------------- conversion
        prog(f"converting to {p.precision_tag} ({', '.join(converted) or 'nothing'})")
        final: dict[str, Path] = {}
        feeds: list[dict[str, np.ndarray]] = []
        calib_info: dict[str, Any] = {}
        if p.precision == "qdq" or p.qnn.check:
            cal = p.calibration
            assert calib_windows is not None
            feeds, cal_poses = collect_step_feeds(
                paths32["init"],
                paths32["step"],
                calib_windows.windows,
                p.quantization.calibration_steps,
                cal.seed,
            )
            calib_info = {
                "windows": len(calib_windows),
                "tokens": calib_windows.tokens,
                "feeds": len(feeds),
                "pose_min": cal_poses.min(0).tolist(),
                "pose_max": cal_poses.max(0).tolist(),
                "sessions": cal.sessions,
                "seed": cal.seed,
            }
            report["calibration_set"] = calib_info
            prog.note(f"calibration: {len(feeds)} closed-loop step feeds from {len(calib_windows)} windows")
        for g in graphs:
            if g not in converted:
                shutil.copy2(paths32[g], tmp / f"{g}.onnx")
                final[g] = tmp / f"{g}.onnx"
                continue
            dst = tmp / f"{g}.onnx"
            convert_precision(p, paths32[g], dst, feeds)
            final[g] = dst
        for g, path in final.items():
            info: dict[str, Any] = {
                "file": path.name,
                "size_mb": round(file_mb(path), 3),
                "precision": p.precision_tag if g in converted else "fp32",
                "ops": op_counts(path),
            }
            if g == "step":
                info["macs"] = count_macs(paths32["step"])
            report["graphs"][g] = info
        if p.mobile.check:
            from hoov_edge.export.mobile import mobile_usability

            report["mobile"] = {}
            for g, path in final.items():
                report["mobile"][g] = {k: v.to_dict() for k, v in mobile_usability(path).items()}
            prog.note(
                "mobile usability (step): "
                + ", ".join(f"{k} {v['verdict']}" for k, v in report["mobile"].get("step", {}).items())
            )

        # ---------------------------------------------------------------- accuracy
        prog("accuracy on the evaluation set: PyTorch vs fp32 ONNX vs target precision")
        report["accuracy"] = accuracy_report(net, paths32, final, windows.windows, window, p)
        a = report["accuracy"]
        prog.note(
            f"mean position error: torch {a['torch']['mean_pos_cm']:.3f} cm, "
            f"target {a['target']['mean_pos_cm']:.3f} cm (change {a['mean_pos_delta_cm']:+.4f} cm), "
            f"rotation change {a['rot_delta_deg']:+.4f} deg"
        )

        # ---------------------------------------------------------------- latency
        prog("latency (CPU EP, 1 thread, pinned to one core)")
        if latency and "step" in final:
            report["latency"] = latency_report(final, windows.windows[0], p)
            lt = report["latency"]["step"]
            prog.note(
                f"step median {lt['median_ms']:.3f} ms "
                f"(passes {lt['spread_ms'][0]:.3f}-{lt['spread_ms'][1]:.3f}), "
                f"p99 {lt['p99_ms']:.3f} ms, {report['graphs']['step']['macs']['total'] / 1e6:.2f} M MACs"
            )

        if p.qnn.check:
            prog(f"QNN HTP proof ({p.qnn.steps} steps, CPU fallback disabled)")
            from hoov_edge.export.qnn import check_qnn_step

            ctx = tmp / "step_qnn_ctx.onnx" if p.qnn.context_binary else None
            qres = check_qnn_step(
                final["step"],
                feeds[: p.qnn.steps],
                tolerance=p.qnn.tolerance,
                fp32_step=paths32["step"],
                context_path=ctx,
                provider_options=p.qnn.provider_options,
            )
            report["qnn"] = qres.to_dict()
            if qres.context_binary:
                report["qnn"]["context_binary"] = Path(qres.context_binary).name
            prog.note(
                f"accepted {qres.accepted}, max |HTP - CPU| {qres.max_abs_pose_vs_cpu:.4g}, "
                f"emulated {qres.emulated_ms_median:.0f} ms/step {qres.error}"
            )

        if p.target == "litert":
            prog(f"LiteRT: {', '.join(p.litert.precisions)} (litert-torch, ai-edge-litert interpreter)")
            from hoov_edge.export.litert import litert_export

            if real_windows is None:
                real_windows = _broad_sets(p, cfg.sample_rate)
            report["litert"] = litert_export(
                net,
                p,
                tmp,
                final["init"],
                paths32["step"],
                windows.windows,
                real_windows[0].windows,
                real_windows[1].windows,
                lambda w: torch_poses(net, w, window),
                note=prog.note,
                sim_calib_windows=calib_windows.windows if calib_windows is not None else (),
            )
        if p.target == "coreml":
            prog("Core ML: ML Program (.mlpackage, fp16) of the static step (coremltools)")
            from hoov_edge.export.coreml import coreml_export

            report["coreml"] = coreml_export(net, p, tmp)
            prog.note(
                f"step.mlpackage: {report['coreml']['size_mb']:.2f} MB, "
                f"{sum(report['coreml']['ops'].values())} ops; {report['coreml']['numbers']}"
            )

        # ---------------------------------------------------------------- thresholds
        prog("thresholds")
        enforce = p.latency.enforce if enforce_latency is None else enforce_latency
        report["thresholds"] = evaluate_thresholds(report, p)
        for c in report["thresholds"]:
            c["gate"] = bool(enforce or "latency" not in c["name"])
        report["passed"] = all(c["passed"] for c in report["thresholds"] if c["gate"])
        report["elapsed_s"] = round(time.monotonic() - t_start, 1)
        shutil.rmtree(fp)
        with open(tmp / "report.json", "w", encoding="utf-8") as f:
            json.dump(_clean(report), f, indent=2, allow_nan=False)
        missed = [c for c in report["thresholds"] if not c["passed"] and c["gate"]]
        dest = out if not missed else out.with_name(out.name + ".failed")
        if dest.exists():
            shutil.rmtree(dest)
        os.replace(tmp, dest)
        for c in report["thresholds"]:
            flag = "ok  " if c["passed"] else ("MISS" if c["gate"] else "miss (advisory)")
            prog.note(f"{flag} {c['name']}: {c['value']} (limit {c['limit']})")
        if missed:
            names = ", ".join(f"{c['name']} = {c['value']} (limit {c['limit']})" for c in missed)
            raise ExportFailed(f"export missed thresholds: {names}; files left in {dest}", report)
        return report
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def _broad_sets(p: Profile, sample_rate: float) -> tuple[WindowSet, WindowSet]:
    """The litert profile's real-motion windows: (calibration trials, evaluation trials) of BROAD."""
    from hoov_edge.export.evalset import broad_windows

    lp, ev = p.litert, p.evaluation
    trials = sorted(Path(lp.broad_dir).glob("*.npz"))
    if len(trials) <= lp.calibration_trials:
        raise CalibrationError(
            f"the litert target calibrates full INT8 on real recordings: {lp.broad_dir} has {len(trials)} "
            f"BROAD trials, need more than calibration_trials = {lp.calibration_trials} (run from the "
            "repository or set [litert] broad_dir)"
        )
    kw = {"sample_rate": sample_rate, "min_tokens": ev.min_tokens, "max_tokens": ev.max_tokens}
    n = lp.calibration_trials
    return broad_windows(trials[:n], **kw), broad_windows(trials[n:], **kw)


def fp32_parity(
    net: torch.nn.Module,
    paths: dict[str, Path],
    windows: Sequence[Window],
    window: int | None,
    full_window: int | None,
    n_windows: int = 3,
) -> dict[str, Any]:
    """Max abs differences (m / 6D units) of the fp32 graphs: init state vs ``net.init_state``, step poses
    (closed loop) vs PyTorch, full vs PyTorch, step vs full."""
    from hoov_edge.export.onnx_export import read_metadata

    ws = sorted(windows, key=lambda w: -w.tokens)[:n_windows]
    res: dict[str, Any] = {"windows": len(ws), "tokens": int(sum(w.tokens for w in ws))}
    if "init" in paths:
        impl = read_metadata(paths["init"]).get("hoov.step_impl", "model")
        fused = impl.startswith("fused")
        cache = impl.split("-")[1] if fused and impl.split("-")[1] in ("ring", "scatter") else "fifo"
        sess = cpu_session(paths["init"])
        names = [o.name.removeprefix("state_out.") for o in sess.get_outputs()]
        d = 0.0
        for w in ws:
            st = dict(
                zip(names, sess.run(None, {"s": w.s.reshape(1, 5, -1).astype(np.float32)}), strict=True)
            )
            tst = {k: torch.from_numpy(np.asarray(v)) for k, v in st.items()}
            mapped = to_model_state(net, tst, fused, cache)
            with torch.no_grad():
                ref = net.init_state(torch.from_numpy(w.s.reshape(1, 5, -1).astype(np.float32)))
            for n in names:
                d = max(d, float((mapped[n].double() - ref[n].double()).abs().max()))
        res["init_vs_torch"] = d
    torch_ref = {id(w): torch_poses(net, w, window) for w in ws}
    if "step" in paths:
        d = 0.0
        for w in ws:
            sp, _ = ort_step_poses(paths["init"], paths["step"], w)
            d = max(d, float(np.abs(sp - torch_ref[id(w)]).max()))
        res["step_vs_torch"] = d
    if "full" in paths:
        d, ds = 0.0, 0.0
        compare_step = "step" in paths
        static_t = read_metadata(paths["full"]).get("hoov.full_tokens")
        for w in ws:
            if static_t is not None and w.tokens != int(static_t):
                continue  # static-length full graph (RMT): only windows of its length
            fpz = ort_full_poses(paths["full"], w)
            tref = (
                torch_ref[id(w)]
                if window == full_window or net.variant != "reference"
                else torch_poses(net, w, None)
            )
            d = max(d, float(np.abs(fpz - tref).max()))
            if compare_step:
                # the step equals the full graph whenever the full graph is banded like the step, or while
                # the sequence fits the window
                if full_window == window or net.variant != "reference" or w.tokens <= (window or 0) - 1:
                    sp, _ = ort_step_poses(paths["init"], paths["step"], w)
                    ds = max(ds, float(np.abs(sp - fpz).max()))
        res["full_vs_torch"] = d
        if compare_step:
            res["step_vs_full"] = ds
    return res


def _poses_for(paths: dict[str, Path], windows: Sequence[Window], exact: bool = False) -> list[np.ndarray]:
    return [ort_step_poses(paths["init"], paths["step"], w, exact)[0] for w in windows]


def accuracy_report(
    net: torch.nn.Module,
    paths32: dict[str, Path],
    final: dict[str, Path],
    windows: Sequence[Window],
    window: int | None,
    p: Profile,
) -> dict[str, Any]:
    ws = list(windows)
    torch_preds = [torch_poses(net, w, window) for w in ws]
    acc_t = accuracy(torch_preds, ws)
    out: dict[str, Any] = {"torch": acc_t}
    if "step" in final:
        fp32_preds = _poses_for(paths32, ws)
        out["onnx_fp32"] = accuracy(fp32_preds, ws)
        # 16-bit QDQ has no CPU kernels: score it as the QDQ graph says (what the NPU computes), not as
        # the CPU provider's MatMulNBits rewrite of it
        exact = p.scores_exact_qdq
        out["target_exact_qdq"] = exact
        tgt_preds = _poses_for(final, ws, exact) if p.converted_graphs(net.variant) else fp32_preds
        out["target"] = accuracy(tgt_preds, ws)
        dev = np.concatenate([np.abs(a - b).max(axis=1) for a, b in zip(tgt_preds, torch_preds, strict=True)])
        out["target_vs_torch_max_abs"] = float(dev.max())
        out["target_vs_torch_rms"] = float(np.sqrt(np.mean(dev**2)))
    else:
        out["target"] = acc_t
    out["mean_pos_delta_cm"] = out["target"]["mean_pos_cm"] - acc_t["mean_pos_cm"]
    out["rot_delta_deg"] = out["target"]["mean_rot_deg"] - acc_t["mean_rot_deg"]
    out["graph"] = "init+step closed loop" if "step" in final else "torch only"
    return out


def latency_report(final: dict[str, Path], w: Window, p: Profile) -> dict[str, Any]:
    from hoov_edge.export.onnx_export import read_metadata

    lat = p.latency
    res: dict[str, Any] = {"threads": 1}
    with pinned() as core:
        res["core"] = core
        total, _ = time_step(
            final["init"], final["step"], w.s, w.x, steps=lat.steps, warmup=lat.warmup, passes=lat.passes
        )
        res["step"] = total.to_dict()
        sess = cpu_session(final["init"])
        feed = {"s": w.s.reshape(1, 5, -1).astype(np.float32)}
        sess.run(None, feed)
        ts = []
        for _ in range(20):
            ti = time.perf_counter_ns()
            sess.run(None, feed)
            ts.append((time.perf_counter_ns() - ti) / 1e6)
        res["init_ms"] = float(np.median(ts))
        if "full" in final and read_metadata(final["full"]).get("hoov.full_tokens") is None:
            res["full_1s"] = time_full(final["full"], w.s, 53, w.x, runs=5).to_dict()
    return res


def evaluate_thresholds(report: dict[str, Any], p: Profile) -> list[ThresholdCheck]:
    th = p.thresholds
    par = report.get("parity_fp32", {})
    acc = report.get("accuracy", {})
    checks: list[ThresholdCheck | None] = []
    for key in ("init_vs_torch", "step_vs_torch", "full_vs_torch"):
        if key in par:
            checks.append(_check(f"fp32 parity {key} (max abs)", par[key], th.parity_max_abs))
    if "step_vs_full" in par:
        checks.append(
            _check(
                "fp32 step (closed loop) vs full graph (max abs)",
                par["step_vs_full"],
                th.step_vs_full_max_abs,
            )
        )
    checks.append(
        _check_change("mean position error change (cm)", acc.get("mean_pos_delta_cm"), th.mean_pos_delta_cm)
    )
    if th.rot_delta_deg is not None:
        checks.append(
            _check_change("rotation error change (deg)", acc.get("rot_delta_deg"), th.rot_delta_deg)
        )
    if "step" in report["graphs"]:
        checks.append(_check("step graph size (MB)", report["graphs"]["step"]["size_mb"], th.step_size_mb))
        lat = report.get("latency", {}).get("step", {})
        if lat.get("median_ms") is not None:  # not measured (latency=False): nothing to judge
            checks.append(
                _check("step latency median, 1 thread (ms)", lat.get("median_ms"), th.step_latency_ms)
            )
    for prec, row in report.get("litert", {}).get("precisions", {}).items():
        checks.append(
            _check_change(
                f"LiteRT {prec}: mean position error change (cm)",
                row.get("mean_pos_delta_cm"),
                th.mean_pos_delta_cm or 0.5,
            )
        )
        if "mean_pos_delta_cm_real" in row:
            checks.append(
                _check_change(
                    f"LiteRT {prec}: mean position error change on real BROAD motion (cm)",
                    row["mean_pos_delta_cm_real"],
                    th.mean_pos_delta_cm or 0.5,
                )
            )
        if prec == "fp32":
            checks.append(
                _check(
                    "LiteRT fp32 step vs the fp32 ONNX step, closed loop (max abs)",
                    row.get("max_abs_pose_vs_onnx_fp32"),
                    th.litert_max_abs if th.litert_max_abs is not None else 1e-4,
                )
            )
    if "coreml" in report:
        c = report["coreml"]
        checks.append(
            {
                "name": "Core ML ML Program: operators and input/output shapes checked",
                "value": bool(c.get("shapes_ok")),
                "limit": True,
                "passed": bool(c.get("shapes_ok")) and c.get("format") == "mlProgram",
            }
        )
    mob = report.get("mobile", {}).get("step", {})
    for ep in p.mobile.require:
        v = mob.get(ep, {})
        checks.append(
            {
                "name": f"mobile usability {ep}: step graph in one partition, 'should perform well: YES'",
                "value": v.get("verdict"),
                "limit": "YES",
                "passed": v.get("verdict") == "YES" and v.get("partitions") == 1,
            }
        )
    if p.qnn.check:
        q = report.get("qnn", {})
        checks.append(
            {
                "name": "QNN HTP accepts the whole step graph (CPU fallback disabled)",
                "value": bool(q.get("accepted")),
                "limit": True,
                "passed": bool(q.get("accepted")),
            }
        )
        checks.append(
            _check(
                "QNN HTP vs CPU QDQ pose (max abs)",
                q.get("max_abs_pose_vs_cpu"),
                th.qnn_max_abs if th.qnn_max_abs is not None else p.qnn.tolerance,
            )
        )
        if p.qnn.context_binary:
            ok = bool(q.get("context_accepted")) and set(q.get("context_ops", {})) == {"EPContext"}
            checks.append(
                {
                    "name": "QNN EP-context model (compiled HTP graph) loads with CPU fallback disabled",
                    "value": ok,
                    "limit": True,
                    "passed": ok,
                }
            )
            checks.append(
                _check(
                    "QNN EP-context model vs the ONNX graph on HTP, every output (max abs)",
                    q.get("context_max_abs_vs_onnx"),
                    th.context_max_abs if th.context_max_abs is not None else 1e-5,
                )
            )
    return [c for c in checks if c is not None]
