"""``hoov-edge bench export``: per-step latency table of the step graphs of several targets at 1 s, 14 s and
60 s out of view, next to the full graph's per-update latency at those durations, and MACs per step."""

from __future__ import annotations

import argparse
import json
import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from hoov_edge.bench.floors import SideBySide
    from hoov_edge.export.profiles import Profile


def save_untrained(path: str | os.PathLike[str], tiny: bool = False, seed: int = 0) -> Path:
    """Save a fresh (random, UNTRAINED) reference network as a checkpoint, clearly labelled."""
    import torch

    from hoov_edge.export.evalset import simulated_windows
    from hoov_edge.model import HoovConfig, build_network
    from hoov_edge.model.checkpoint import save_checkpoint

    torch.manual_seed(seed)
    cfg = HoovConfig.tiny() if tiny else HoovConfig.paper()
    net = build_network(cfg).eval()
    # Feature statistics from simulated out-of-view windows (as training would set them), and a plausible
    # output scale (hand-off-frame wrist ~0.5 m in front/below, 6D near identity), so activations and
    # output ranges look like a trained network's for quantisation - the weights stay random.
    ws = simulated_windows(2, 99, duration=20.0, max_tokens=256)
    xs = np.concatenate([w.x for w in ws.windows])
    ss = np.stack([w.s for w in ws.windows]).reshape(-1, xs.shape[1] - 3)
    net.set_normalisation(
        x_mean=xs.mean(0),
        x_std=np.maximum(xs.std(0), 1e-3),
        s_mean=ss.mean(0),
        s_std=np.maximum(ss.std(0), 1e-3),
        y_mean=[0.15, -0.35, -0.35, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        y_std=[0.15] * 3 + [0.3] * 6,
    )
    save_checkpoint(
        path,
        net,
        provenance={
            "trained": False,
            "note": f"UNTRAINED: random weights (torch.manual_seed({seed})); for export timing and parity "
            "only, not a tracker",
            "made_by": "hoov-edge zoo --make-untrained / export tests",
        },
        scores={},
    )
    return Path(path)


def run_bench_export(args: argparse.Namespace) -> int:
    import torch

    from hoov_edge.export.evalset import simulated_windows
    from hoov_edge.export.onnx_export import count_macs, export_graph
    from hoov_edge.export.profiles import ProfileError, resolve_profile
    from hoov_edge.export.quantize import collect_step_feeds, convert_precision
    from hoov_edge.export.timing import TOKEN_RATE, file_mb, pinned, time_full, time_step
    from hoov_edge.model import HoovConfig, build_network
    from hoov_edge.model.checkpoint import CheckpointError, load_checkpoint

    torch.set_num_threads(1)
    try:
        profiles = [resolve_profile(t.strip()) for t in args.targets.split(",") if t.strip()]
    except ProfileError as exc:
        print(f"hoov-edge bench export: {exc}")
        return 2
    if args.checkpoint:
        try:
            net, _ = load_checkpoint(args.checkpoint)
        except CheckpointError as exc:
            print(f"hoov-edge bench export: {exc}")
            return 2
        label = args.checkpoint
    else:
        torch.manual_seed(0)
        net = build_network(HoovConfig.tiny() if args.tiny else HoovConfig.paper()).eval()
        label = "untrained %s reference network (random weights)" % ("tiny" if args.tiny else "paper-size")
    marks = [float(m) for m in args.marks.split(",") if m]
    full_marks = [float(m) for m in args.full_marks.split(",") if m]
    rows: list[dict[str, Any]] = []
    windows = simulated_windows(1, 3, duration=20.0, max_tokens=256)
    w0 = max(windows.windows, key=lambda w: w.tokens)
    with tempfile.TemporaryDirectory(prefix="hoov-bench-") as tmpd:
        tmp = Path(tmpd)
        exported: dict[str, dict[str, Path]] = {}
        sbs_steps: dict[str, tuple[Path, Path]] = {}  # --side-by-side: label -> (init, step)
        sbs_pairs: list[tuple[str, str]] = []
        # the first and last mark, side by side too (the profile's steps; a fused variant streams only)
        sbs_marks = tuple(sorted({min(marks), max(marks)})) if marks else ()
        for prof in profiles:
            split = prof.split_for(net.variant)
            kwargs = prof.export_kwargs(net.variant)
            key = "-".join(f"{v}" for v in kwargs.values())
            if key not in exported:
                d = tmp / key
                d.mkdir()
                paths = {}
                for g in ("init", "step", "segment") if split else ("init", "step"):
                    export_graph(net, g, d / f"{g}.onnx", **kwargs)
                    paths[g] = d / f"{g}.onnx"
                exported[key] = paths
            paths = exported[key]
            step = paths["step"]
            if prof.precision != "fp32" and "step" in prof.converted_graphs(net.variant):
                feeds: list[dict[str, np.ndarray]] = []
                if prof.precision == "qdq":
                    feeds, _ = collect_step_feeds(
                        paths["init"], step, windows.windows, prof.quantization.calibration_steps
                    )
                conv_dir = tmp / prof.name  # the converted step (and segment) graph next to each other
                conv_dir.mkdir()
                step = conv_dir / "step.onnx"
                convert_precision(prof, paths["step"], step, feeds)
                if split:
                    convert_precision(prof, paths["segment"], conv_dir / "segment.onnx", feeds)
            if getattr(args, "side_by_side", 0):
                floor = "floor_int8" if prof.precision == "int8-dynamic" else "floor_fp32"
                sbs_steps[prof.name] = (paths["init"], step)
                if prof.precision in ("fp32", "int8-dynamic"):
                    sbs_pairs += [(prof.name, floor), (prof.name, f"{floor}+attn")]
                if len(sbs_marks) == 2:
                    sbs_pairs.append((f"{prof.name}@{sbs_marks[1]:g}s", f"{prof.name}@{sbs_marks[0]:g}s"))
                if getattr(args, "fused", False) and prof.precision in ("fp32", "int8-dynamic"):
                    sbs_steps[f"{prof.name}+fused"] = (paths["init"], _fused_step(prof, paths, tmp, split))
                    sbs_pairs.append((f"{prof.name}+fused", prof.name))
            with pinned():
                _, by = time_step(
                    paths["init"], step, w0.s, w0.x, marks_s=marks, passes=args.passes, warmup=30
                )
            rows.append(
                {
                    "target": prof.name,
                    "precision": prof.precision_tag,
                    "cache": prof.export.cache,
                    "size_mb": round(file_mb(step), 2),
                    "macs": count_macs(paths["step"])["total"],
                    "marks": {f"{m:g}": by[m].to_dict() for m in marks},
                    "split": split,
                    "segment_macs": count_macs(paths["segment"])["total"] if split else 0,
                    "segment_tokens": net.cfg.rmt_segment if split else 0,
                }
            )
            print(f"  measured {prof.name}", flush=True)
        if args.baseline:
            # the prototype's recipe in the same run: the model's own step (unfused, FIFO, Conv ops) in
            # fp32 and INT8 dynamic on every MatMul/Gemm (attention included)
            from hoov_edge.export.quantize import quantize_int8_dynamic

            d = tmp / "baseline"
            d.mkdir()
            for g in ("init", "step"):
                export_graph(net, g, d / f"{g}.onnx", opset=18, fused=False)
            quantize_int8_dynamic(
                d / "step.onnx", d / "step_dyn.onnx", weights_only_matmuls=False, quantize_pe_table=False
            )
            for name, step, prec in (
                ("baseline", d / "step.onnx", "fp32"),
                ("baseline", d / "step_dyn.onnx", "int8-dynamic"),
            ):
                with pinned():
                    _, by = time_step(
                        d / "init.onnx", step, w0.s, w0.x, marks_s=marks, passes=args.passes, warmup=30
                    )
                rows.append(
                    {
                        "target": name,
                        "precision": prec,
                        "cache": "model step",
                        "size_mb": round(file_mb(step), 2),
                        "macs": count_macs(d / "step.onnx")["total"],
                        "marks": {f"{m:g}": by[m].to_dict() for m in marks},
                    }
                )
                print(f"  measured baseline {prec}", flush=True)
        floors: dict[str, float] | None = None
        if getattr(args, "floors", False) and exported:
            from hoov_edge.bench.floors import format_floors, measure_floors

            with pinned():
                floors = measure_floors(next(iter(exported.values()))["step"])
            print("  measured the weight floors", flush=True)
        fpath: Path | None = None
        if full_marks and net.variant != "reference":
            print("  (full graph timed for the reference only: the RMT's full graph has a static length)")
        elif full_marks:
            fpath = tmp / "full.onnx"
            export_graph(net, "full", fpath, opset=18, full_window=None)
        sbs: SideBySide | None = None
        sbs_ops: dict[str, dict[str, int]] = {}
        if sbs_steps:
            from hoov_edge.bench.floors import optimized_ops, side_by_side

            sbs_full = None
            if fpath is not None:  # the full graph at each full mark against each INT8 step, per round too
                sbs_full = (fpath, tuple(full_marks))
                int8 = [p.name for p in profiles if p.precision == "int8-dynamic" and p.name in sbs_steps]
                sbs_pairs += [(f"full@{m:g}s", name) for m in full_marks for name in int8]
            with pinned():
                sbs = side_by_side(
                    sbs_steps,
                    next(iter(exported.values()))["step"],
                    rounds=args.side_by_side,
                    marks_s=sbs_marks,
                    marked=tuple(p.name for p in profiles),
                    full=sbs_full,
                )
            print("  measured the graphs side by side", flush=True)
            sbs_ops = {k: optimized_ops(v[1]) for k, v in sbs_steps.items() if "@" not in k}
        full_rows: dict[str, Any] = {}
        if fpath is not None:
            with pinned():
                for m in full_marks:
                    n = round(m * TOKEN_RATE)
                    t = time_full(fpath, w0.s, n, w0.x, runs=3 if n > 500 else 7, passes=1)
                    full_rows[f"{m:g}"] = t.to_dict()
                    print(f"  measured full graph at {m:g} s", flush=True)
    print(format_bench(rows, full_rows, marks, label))
    if floors is not None:
        print(format_floors(floors))
    if sbs is not None:
        from hoov_edge.bench.floors import format_ops, format_side_by_side

        print(format_side_by_side(sbs, sbs_pairs))
        print("the graphs onnxruntime runs (ORT_ENABLE_ALL, after its own fusions):")
        for lbl, line in sbs_ops.items():
            print(format_ops(lbl, line))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(
                {
                    "label": label,
                    "steps": rows,
                    "full": full_rows,
                    "floors": floors,
                    "side_by_side": sbs.to_dict() if sbs is not None else None,
                    "optimized_ops": sbs_ops,
                },
                f,
                indent=2,
            )
    return 0


def _fused_step(prof: Profile, paths: dict[str, Path], tmp: Path, split: bool) -> Path:
    """The profile's step with onnxruntime's fused CPU operators (``bench.cpufuse``) written in before the
    precision conversion, next to a copy of the segment graph (split RMT) in a folder of its own."""
    import shutil

    from hoov_edge.bench.cpufuse import fuse_step_file
    from hoov_edge.export.quantize import convert_precision

    d = tmp / f"{prof.name}-fused"
    d.mkdir()
    fused32 = d / ("step.onnx" if prof.precision == "fp32" else "step_fp32.onnx")
    fuse_step_file(paths["step"], fused32)
    step = fused32
    if prof.precision != "fp32":
        step = d / "step.onnx"
        convert_precision(prof, fused32, step, [])
    if split:
        seg = d / "segment.onnx"
        if prof.precision != "fp32":
            convert_precision(prof, paths["segment"], seg, [])
        else:
            shutil.copy2(paths["segment"], seg)
    return step


def format_bench(rows: list[dict[str, Any]], full: dict[str, Any], marks: list[float], label: str) -> str:
    lines = [
        f"bench export: {label}; onnxruntime CPU EP, 1 thread, pinned, closed loop; "
        "median of pass medians (spread of pass medians) in ms",
        "",
        "| graph | precision | size MB | M MACs/step | "
        + " | ".join(f"{m:g} s out of view" for m in marks)
        + " |",
        "|---|---|---|---|" + "---|" * len(marks),
    ]
    for r in rows:
        cells = []
        for m in marks:
            t = r["marks"][f"{m:g}"]
            cells.append(f"{t['median_ms']:.3f} ({t['spread_ms'][0]:.3f}-{t['spread_ms'][1]:.3f})")
        lines.append(
            f"| step {r['target']} ({r['cache']}) | {r['precision']} | {r['size_mb']:.2f} | "
            f"{r['macs'] / 1e6:.2f} | " + " | ".join(cells) + " |"
        )
    for r in rows:
        if r.get("split"):
            t = r["marks"][f"{marks[-1]:g}"]
            if t["segment_median_ms"] is None:  # the stream ended before the first segment boundary
                lines.append(
                    f"step {r['target']}: token step above; no segment boundary within the marks (one "
                    f"every {r['segment_tokens']} steps)"
                )
                continue
            lines.append(
                f"step {r['target']}: token step above; the segment graph "
                f"({r['segment_macs'] / 1e6:.2f} M MACs) "
                f"runs once every {r['segment_tokens']} steps after the pose, median "
                f"{t['segment_median_ms']:.3f} ms; mean cost per step with it spread "
                f"{t['amortised_mean_ms']:.3f} ms"
            )
    if full:
        cells = []
        for m in marks:
            t = full.get(f"{m:g}")
            cells.append(f"{t['median_ms']:.1f}" if t else "-")
        lines.append("| full (per update) | fp32 | - | - | " + " | ".join(cells) + " |")
        lines.append(
            "full graph per update (fp32): "
            + ", ".join(
                f"{k} s: {v['median_ms']:.1f} ms"
                for k, v in sorted(full.items(), key=lambda kv: float(kv[0]))
            )
        )
        for r in rows:
            for m in marks:
                t = full.get(f"{m:g}")
                if t:
                    ratio = t["median_ms"] / r["marks"][f"{m:g}"]["median_ms"]
                    lines.append(f"full / step {r['target']} {r['precision']} at {m:g} s: {ratio:.0f}x")
    return "\n".join(lines)
