"""``hoov-edge export``, ``bench export`` and ``zoo`` (torch / onnx are imported inside the handlers)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from hoov_edge.export.profiles import Profile


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "export",
        help="checkpoint -> ONNX graphs for a target profile, with parity/accuracy/latency report",
        description="Export a training checkpoint to ONNX (init/step/full graphs) for a target profile "
        "(the package's profiles: cpu-fp32, cpu-int8, cpu-qdq, fp16, qnn-htp, nnapi, coreml-onnx, litert, "
        "coreml; or a path to a .toml), check parity against "
        "PyTorch, accuracy in cm, latency, and write DIR/report.json. Exit 0: thresholds met; 1: "
        "thresholds missed (files in DIR.failed); 2: bad input.",
    )
    p.add_argument(
        "--checkpoint",
        help="checkpoint (.safetensors) from hoov-edge train, or a shipped name (hoov-reference, hoov-rmt)",
    )
    p.add_argument("--target", help="profile name or path to a .toml profile")
    p.add_argument("--out", help="output directory (replaced atomically)")
    p.add_argument("--list-targets", action="store_true", help="list the available target profiles")
    p.add_argument("--no-latency", action="store_true", help="skip the latency measurement")
    p.add_argument(
        "--advisory-latency",
        action="store_true",
        help="report latency thresholds but do not fail on them (shared/noisy machines)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.set_defaults(func=_export)

    z = subparsers.add_parser(
        "zoo",
        help="export every checkpoint (default: the shipped ones) for every target, with the zoo table",
    )
    z.add_argument(
        "--models", default=None, help="directory with *.safetensors checkpoints (default: the shipped ones)"
    )
    z.add_argument("--out", default="zoo", help="output root: OUT/<checkpoint>/<target>/ (default ./zoo)")
    z.add_argument("--targets", default="cpu-fp32,cpu-int8,qnn-htp")
    z.add_argument(
        "--enforce-latency", action="store_true", help="fail on latency thresholds (default: advisory)"
    )
    z.add_argument("--table", help="also write the Markdown table of the exports to this file")
    z.set_defaults(func=_zoo)


def _export(args: argparse.Namespace) -> int:
    from hoov_edge.export.profiles import ProfileError, available_profiles, resolve_profile

    if args.list_targets:
        for name, path in available_profiles().items():
            print(f"{name:14s} {path}")
        return 0
    missing = [n for n in ("checkpoint", "target", "out") if not getattr(args, n)]
    if missing:
        print(f"hoov-edge export: missing --{', --'.join(missing)}", file=sys.stderr)
        return 2
    try:
        profile = resolve_profile(args.target)
    except ProfileError as exc:
        print(f"hoov-edge export: {exc}", file=sys.stderr)
        return 2
    return export_one(
        args.checkpoint,
        profile,
        args.out,
        latency=not args.no_latency,
        quiet=args.quiet,
        enforce_latency=False if args.advisory_latency else None,
    )


def export_one(
    checkpoint: str,
    profile: Profile,
    out: str,
    *,
    latency: bool = True,
    quiet: bool = False,
    enforce_latency: bool | None = None,
) -> int:
    from hoov_edge.export.onnx_export import ExportError
    from hoov_edge.export.quantize import CalibrationError
    from hoov_edge.export.report import ExportFailed, run_export
    from hoov_edge.model.checkpoint import CheckpointError
    from hoov_edge.models import resolve_checkpoint

    try:
        rep = run_export(
            resolve_checkpoint(checkpoint),
            profile,
            out,
            latency=latency,
            quiet=quiet,
            enforce_latency=enforce_latency,
        )
    except (CheckpointError, FileNotFoundError) as exc:
        print(f"hoov-edge export: bad checkpoint: {exc}", file=sys.stderr)
        return 2
    except (CalibrationError, ExportError) as exc:
        print(f"hoov-edge export: {exc}", file=sys.stderr)
        return 2
    except ExportFailed as exc:
        print(f"hoov-edge export: FAILED: {exc}", file=sys.stderr)
        return 1
    print(summary_line(rep, out))
    return 0


def summary_line(rep: dict, out: str) -> str:
    g = rep["graphs"]
    step = g.get("step", {})
    lat = rep.get("latency", {}).get("step", {})
    acc = rep.get("accuracy", {})
    parts = [f"{out}: {rep['profile']['name']} OK"]
    if step:
        parts.append(f"step {step['size_mb']:.2f} MB, {step['macs']['total'] / 1e6:.2f} M MACs")
    if lat:
        parts.append(f"{lat['median_ms']:.3f} ms/step (p99 {lat['p99_ms']:.3f})")
    if acc:
        parts.append(f"mean pos err change {acc['mean_pos_delta_cm']:+.4f} cm")
    return ", ".join(parts)


def _zoo(args: argparse.Namespace) -> int:
    from hoov_edge.export.profiles import ProfileError, resolve_profile

    if args.models is None:
        from hoov_edge import models as shipped

        args.models = str(shipped.root())
    models = Path(args.models)
    ckpts = sorted(models.glob("*.safetensors"))
    if not ckpts:
        print(f"hoov-edge zoo: no *.safetensors in {models}", file=sys.stderr)
        return 2
    try:
        profiles = [resolve_profile(t.strip()) for t in args.targets.split(",") if t.strip()]
    except ProfileError as exc:
        print(f"hoov-edge zoo: {exc}", file=sys.stderr)
        return 2
    rc = 0
    for ck in ckpts:
        for prof in profiles:
            out = Path(args.out) / ck.stem / prof.name
            rc = max(rc, export_one(str(ck), prof, str(out), enforce_latency=bool(args.enforce_latency)))
    table = zoo_table(Path(args.out))
    print(table)
    if args.table:
        Path(args.table).write_text(table + "\n", encoding="utf-8")
    return rc


def _mobile_cell(r: dict) -> str:
    v = r.get("mobile", {}).get("step")
    if not v:
        return "-"
    short = {"nnapi": "NNAPI", "coreml-mlprogram": "CoreML-MLProgram", "coreml-neuralnetwork": "CoreML-NN"}
    return ", ".join(f"{short[k]} {v[k]['verdict']} ({v[k]['partitions']})" for k in short if k in v)


def _device_cell(r: dict) -> str:
    """Latency on the target's own runtime: measurable here only for the CPU and LiteRT's x86 kernels."""
    tgt = r["profile"].get("target", "cpu")
    if tgt == "cpu":
        return "= CPU column"
    if tgt == "litert":
        rows = r.get("litert", {}).get("precisions", {})
        inner = "; ".join(f"{p} {v['x86_step_ms']:.3f} ms" for p, v in rows.items())
        return f"x86 interpreter here: {inner}; device: not measurable here"
    if tgt == "qnn-htp":
        q = r.get("qnn") or {}
        em = q.get("emulated_ms_median")
        return "not measurable here" + (f" (x86 HTP emulation {em:.0f} ms/step)" if em else "")
    return "not measurable here"


def zoo_table(root: Path) -> str:
    """Markdown table of every ``root/<checkpoint>/<target>/report.json``: target, graphs and sizes, fp32
    parity, step latency on the CPU EP (for a split RMT also the segment graph), latency on the target's
    own runtime where this machine can measure it, the mobile usability verdict of the step graph
    (NNAPI / Core ML, partitions), accuracy change against PyTorch; LiteRT precisions and Core ML's
    .mlpackage get their own lines."""
    import json

    rows = [
        "| checkpoint | target | graphs (MB) | fp32 parity (max abs) | step ms median / p99, CPU EP 1 thread "
        "| target runtime latency | mobile check (step; partitions) | mean position error "
        "(change vs PyTorch) | rotation change |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    nan = float("nan")
    for rep_path in sorted(root.glob("*/*/report.json")):
        r = json.loads(rep_path.read_text(encoding="utf-8"))
        ck = rep_path.parent.parent.name
        graphs = ", ".join(f"{g} {v['size_mb']:.2f}" for g, v in r.get("graphs", {}).items())
        par = r.get("parity_fp32", {})
        par_s = f"{max((v for k, v in par.items() if k.endswith(('_torch', '_full'))), default=nan):.1e}"
        lat = r.get("latency", {}).get("step", {})
        lat_s = f"{lat['median_ms']:.3f} / {lat['p99_ms']:.3f}" if lat else "-"
        if lat.get("segment_median_ms") is not None:
            lat_s += f"; segment {lat['segment_median_ms']:.2f} every L; mean {lat['amortised_mean_ms']:.3f}"
        q = r.get("qnn") or {}
        if q.get("accepted"):
            lat_s += "; HTP: whole graph accepted"
            if q.get("max_abs_pose_vs_cpu") is not None:
                lat_s += f", max \\|HTP - CPU QDQ\\| {q['max_abs_pose_vs_cpu']:.3f}"
            if q.get("context_accepted"):
                lat_s += (
                    f"; context model {q.get('context_mb', nan):.1f} MB, == ONNX on HTP "
                    f"(max {q.get('context_max_abs_vs_onnx', nan):.0e})"
                )
        a = r.get("accuracy", {})
        tgt = a.get("target", {})
        acc_s = f"{tgt.get('mean_pos_cm', nan):.2f} cm ({a.get('mean_pos_delta_cm', nan):+.3f})"
        rot_s = f"{a.get('rot_delta_deg', nan):+.3f} deg"
        prec = r["profile"]["precision"]
        target = f"{r['profile']['name']} ({prec})"
        if not r.get("passed", True):
            missed = [
                c["name"] for c in r.get("thresholds", []) if not c.get("passed") and c.get("gate", True)
            ]
            target += " **FAILED**: " + "; ".join(missed)
        dev = _device_cell(r)
        mob = _mobile_cell(r)
        rows.append(f"| {ck} | {target} | {graphs} | {par_s} | {lat_s} | {dev} | {mob} | {acc_s} | {rot_s} |")
        for p, v in r.get("litert", {}).get("precisions", {}).items():
            real = v.get("mean_pos_delta_cm_real")
            acc_l = f"{v['accuracy']['mean_pos_cm']:.2f} cm ({v['mean_pos_delta_cm']:+.3f})"
            if real is not None:
                acc_l += f"; real BROAD {real:+.3f}"
            rows.append(
                f"| {ck} | litert {p} (.tflite) | {v['file']} {v['size_mb']:.2f} | "
                f"{v['max_abs_pose_vs_onnx_fp32']:.1e} vs ONNX fp32 | - | x86 interpreter here "
                f"{v['x86_step_ms']:.3f} ms; device: not measurable here | - | {acc_l} | "
                f"{v['rot_delta_deg']:+.3f} deg |"
            )
        c = r.get("coreml")
        if c:
            rows.append(
                f"| {ck} | coreml (.mlpackage, {c['compute_precision']}) | {c['file']} {c['size_mb']:.2f} | "
                f"not measurable here (macOS) | - | not measurable here (macOS) | {c['format']}, "
                f"{sum(c['ops'].values())} ops, I/O {'ok' if c['shapes_ok'] else 'WRONG'} | not measurable "
                "here (macOS) | - |"
            )
    return "\n".join(rows)
