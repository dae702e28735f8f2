"""``hoov-edge orientation-eval``, ``pinch-eval``, ``stress-eval``, ``gyro-calibrate`` and
``acc-calibrate`` (the benchmark: ``bench fusion``)."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from hoov_edge.fusion.ekf import EKFConfig
    from hoov_edge.fusion.pinch import PinchConfig
    from hoov_edge.fusion.pinch_eval import Trial


def _add_ekf_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--ekf",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="change an EKFConfig field for this run (repeatable), e.g. --ekf bias_rate_max=1",
    )


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser(
        "orientation-eval",
        help="orientation error (BROAD measures) of the EKF / vqf / imufusion on recordings",
        description="Per file and mean: inclination, heading (after removing one constant heading offset per "
        "file) and total RMS in degrees over `movement` samples with finite ground truth (session files: "
        "every sample with finite ground truth and no saturated axis), and the worst 10 s "
        "window of mean inclination error (a divergence shows there, not in the RMS).",
    )
    p.add_argument("files", nargs="+", type=Path, metavar="FILE")
    p.add_argument("--filter", choices=("ekf", "vqf", "imufusion"), default="ekf")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.add_argument("--save", type=Path, metavar="DIR", help="write DIR/<stem>.npz with `quat` (N x 4, ENU)")
    p.add_argument(
        "--orientation-updates",
        type=float,
        default=0.0,
        metavar="HZ",
        help="feed noisy ground truth as absolute orientation updates at HZ (ekf only)",
    )
    p.add_argument(
        "--orientation-sigma", type=float, default=1.0, metavar="DEG", help="noise of those updates"
    )
    _add_ekf_option(p)
    p.add_argument(
        "--gyro-calibration",
        type=Path,
        metavar="FILE",
        help="read the gyro through this calibration (gyro-calibrate's output) instead of the one a "
        "session states (meta.device.gyro_correction) or none",
    )
    p.add_argument(
        "--acc-calibration",
        type=Path,
        metavar="FILE",
        help="read the accelerometer through this calibration (acc-calibrate's output) instead of the one a "
        "session states (meta.device.acc_correction) or none",
    )
    p.add_argument(
        "--loo",
        action="store_true",
        help="leave-one-trial-out choice of the inclination defaults over the files (+ simulated stress)",
    )
    p.set_defaults(func=_orientation_eval)

    p = sub.add_parser(
        "gyro-calibrate",
        help="fit a gyro's scale / cross-axis correction against a reference orientation (motion capture)",
        description="Fits the symmetric correction P (w_c = P w) of a gyro from recordings that carry a "
        "reference orientation of a rigid body holding the sensor: session files with ground truth (an "
        "imported motion-capture recording) or BROAD-style .npz/.mat trials. Several files of one sensor "
        "are combined (inverse-variance mean). Rotate the sensor about all three axes; a fit that does "
        "not determine every entry to --max-std is refused. Use the result with `run/record "
        "--gyro-calibration`, `import --gyro-calibration` or `orientation-eval --gyro-calibration`.",
    )
    p.add_argument("files", nargs="+", type=Path, metavar="FILE")
    p.add_argument("-o", "--out", type=Path, help="write the calibration (JSON) here")
    p.add_argument("--span", type=float, default=1.0, metavar="S", help="interval length of the fit, s")
    p.add_argument(
        "--max-std",
        type=float,
        default=0.002,
        metavar="X",
        help="refuse a fit whose largest standard error of an entry of P exceeds X (default 0.002)",
    )
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_gyro_calibrate)

    p = sub.add_parser(
        "acc-calibrate",
        help="fit an accelerometer's offsets and scale / cross-axis correction from rests in many poses",
        description="Fits the correction f_c = P (a - o) (P symmetric, o the zero-g offsets) of an "
        "accelerometer from recordings in which the sensor rests, still, in many orientations: at rest "
        "|f| = g. No reference is needed: set the band down (a table, >= 2 s each) on each of its six faces "
        "and in a dozen poses between them, then record or import that as a session file (or give "
        "BROAD-style .npz/.mat trials). The rests of all files are fitted together (one sensor). A fit that "
        "does not determine every unknown is refused. Use the result with `run/record --acc-calibration`, "
        "`import --acc-calibration` or `orientation-eval --acc-calibration`.",
    )
    p.add_argument("files", nargs="+", type=Path, metavar="FILE")
    p.add_argument("-o", "--out", type=Path, help="write the calibration (JSON) here")
    p.add_argument(
        "--min-rests", type=int, default=12, metavar="N", help="refuse fewer rests than N (default 12)"
    )
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_acc_calibrate)

    p = sub.add_parser(
        "pinch-eval",
        help="pinch detector on BROAD: tap recall on the tapping trial, false events per minute elsewhere",
    )
    p.add_argument("files", nargs="*", type=Path, metavar="FILE")
    p.add_argument(
        "--mode",
        choices=("reference", "gated", "transient", "all"),
        default="all",
        help="detector(s) to score (default all three; --loo: the mode whose settings are chosen, "
        "'all' = the default mode)",
    )
    p.add_argument("--simulate", type=int, default=0, metavar="N", help="also score N simulated sessions")
    p.add_argument("--sim-seed", type=int, default=30, help="first seed of --simulate (default 30)")
    p.add_argument("--sim-duration", type=float, default=60.0, help="s per simulated session")
    p.add_argument(
        "--sim-pinch-hz",
        default=None,
        metavar="LO,HI",
        help="band the simulated pinches ring in, Hz (default: the model's 30,80; others for sensitivity)",
    )
    p.add_argument("--gated-threshold", type=float, default=None, help="override the gated base threshold")
    p.add_argument("--adapt-gain", type=float, default=None, help="override the gated adaptive gain")
    p.add_argument("--hp-cutoff", type=float, default=None, help="override the gated high-pass (Hz)")
    for flag, kind, what in (
        ("--tr-cutoff", float, "the transient stages' corner (Hz)"),
        ("--tr-stages", int, "the transient high-pass stages"),
        ("--tr-tau", float, "the transient envelope time constant (s)"),
        ("--tr-band-gain", float, "the transient motion-band gain"),
        ("--tr-adapt-gain", float, "the transient adaptive gain"),
        ("--tr-threshold", float, "the transient threshold"),
    ):
        p.add_argument(flag, type=kind, default=None, help=f"override {what}")
    p.add_argument(
        "--taps",
        nargs="*",
        default=None,
        metavar="STEM_PREFIX",
        help="files whose stem starts with one of these contain reference taps (default: 24)",
    )
    p.add_argument(
        "--loo",
        action="store_true",
        help="leave-one-trial-out choice of the --mode detector's settings (pinch_eval.LOO_GRIDS) "
        "over the files: each file scored with the setting chosen on the others",
    )
    p.add_argument(
        "--min-sim-recall",
        type=float,
        default=None,
        metavar="R",
        help="--loo with --simulate: choose only among settings with at least this recall (0-1) there",
    )
    p.add_argument(
        "--min-sim-precision",
        type=float,
        default=None,
        metavar="P",
        help="--loo with --simulate: ... and at least this precision (0-1) there",
    )
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_pinch_eval)

    p = sub.add_parser(
        "stress-eval",
        help="inclination error on simulated stress motion (reaches/throws, shaking, flicks, oscillation)",
    )
    p.add_argument("--filter", choices=("ekf", "vqf", "imufusion"), default="ekf")
    p.add_argument("--seeds", default="10-19", help="seed range A-B (inclusive) or a comma list")
    p.add_argument("--kinds", default="reach,shake,flick,oscillation,mixed")
    p.add_argument("--duration", type=float, default=60.0, help="s per session")
    p.add_argument(
        "--ideal",
        action="store_true",
        help="the same motion without the sensor error model (no noise, bias, scale, cross-axis or "
        "clipping): what is left is the filter's own error",
    )
    p.add_argument(
        "--gyro-calibrated",
        action="store_true",
        help="read each session's gyro through the calibration fitted (gyro-calibrate's fit) on a "
        "simulated 180 s calibration recording of the same sensor against an optical reference",
    )
    p.add_argument(
        "--acc-calibrated",
        action="store_true",
        help="read each session's accelerometer through the calibration fitted (acc-calibrate's fit) on a "
        "simulated recording of the same sensor rested in 24 poses",
    )
    p.add_argument("--json", action="store_true")
    _add_ekf_option(p)
    p.set_defaults(func=_stress_eval)


def ekf_overrides(items: list[str], filt: str = "ekf") -> EKFConfig | None:
    """``--ekf KEY=VALUE`` options -> an EKFConfig (the defaults with those fields changed); None for none.
    A bad item, or overrides for another filter than the EKF, is a ValueError saying so."""
    from dataclasses import asdict

    from hoov_edge.fusion.ekf import EKFConfig

    if not items:
        return None
    if filt != "ekf":
        raise ValueError("--ekf changes the EKF only (--filter ekf)")
    d = asdict(EKFConfig())
    for it in items:
        key, sep, val = it.partition("=")
        if not sep or key.strip() not in d:
            known = ", ".join(sorted(d))
            raise ValueError(
                f"--ekf {it!r}: expected KEY=VALUE with KEY one of the EKFConfig fields ({known})"
            )
        try:
            d[key.strip()] = float(val)
        except ValueError:
            raise ValueError(f"--ekf {it!r}: {val!r} is not a number") from None
    return EKFConfig.from_dict(d)


def _orientation_eval(args: argparse.Namespace) -> int:
    import numpy as np

    from hoov_edge.fusion import broad
    from hoov_edge.fusion.orient_eval import evaluate_file

    if args.loo:
        if args.ekf:
            print("error: --loo chooses the EKF's defaults itself: no --ekf with it", file=sys.stderr)
            return 2
        return _loo(args)
    try:
        cfg = ekf_overrides(args.ekf, args.filter)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    from hoov_edge.fusion.pipeline import load_corrections

    try:
        correction, acc_correction = load_corrections(args.gyro_calibration, args.acc_calibration)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    rows = []
    for f in args.files:
        try:
            err, q = evaluate_file(
                f, args.filter, args.orientation_updates, args.orientation_sigma, config=cfg,
                gyro_correction=correction, acc_correction=acc_correction,
            )  # fmt: skip
        except (ValueError, OSError) as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 1
        rows.append({"file": f.name, **err.to_dict()})
        if args.save:
            args.save.mkdir(parents=True, exist_ok=True)
            np.savez_compressed(args.save / f"{f.stem}.npz", quat=broad.yup_to_enu(q))
    keys = ("inclination_rms_deg", "heading_rms_deg", "total_rms_deg")
    mean = {k: float(np.mean([r[k] for r in rows])) for k in keys}
    if args.json:
        print(json.dumps({"filter": args.filter, "files": rows, "mean": mean}, indent=2))
        return 0
    print(
        f"filter: {args.filter}"
        + (f", orientation updates {args.orientation_updates:g} Hz" if args.orientation_updates else "")
        + (f"; EKF overrides {', '.join(args.ekf)}" if args.ekf else "")
        + (f"; gyro read through {args.gyro_calibration}" if args.gyro_calibration else "")
        + (f"; accelerometer read through {args.acc_calibration}" if args.acc_calibration else "")
    )
    w = max([len(r["file"]) for r in rows] + [20])
    head_row = f"{'file':{w}s} {'incl':>7s} {'heading':>8s} {'total':>7s}  (RMS deg)"
    print(head_row + " | worst 10 s: incl heading  at s")
    for r in rows:
        incl, head, tot = r["inclination_rms_deg"], r["heading_rms_deg"], r["total_rms_deg"]
        wi, wh = r["worst_window_inclination_deg"], r["worst_window_heading_deg"]
        ws = r["worst_window_start_s"]
        rms = f"{r['file']:{w}s} {incl:7.2f} {head:8.2f} {tot:7.2f}"
        print(f"{rms}            | {wi:16.2f} {wh:7.2f} {ws:5.0f}")
    print(f"{'mean of per-file RMS':{w}s} {mean[keys[0]]:7.2f} {mean[keys[1]]:8.2f} {mean[keys[2]]:7.2f}")
    return 0


def _loo(args: argparse.Namespace) -> int:
    import numpy as np

    from hoov_edge.fusion.orient_eval import leave_one_out

    try:
        out = leave_one_out(list(args.files))
    except (ValueError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(f"grid {out['grid']}; in-sample choice {out['in_sample_choice']}")
    print(f"{'file':52s} {'LOO incl':>8s} {'heading':>8s} | {'in-sample':>9s} {'heading':>8s} | "
          f"{'vqf incl':>8s} {'heading':>8s} | fold's choice")  # fmt: skip
    tr = out["trials"]
    for r in tr:
        print(f"{r['file']:52s} {r['loo_inclination_deg']:8.2f} {r['loo_heading_deg']:8.2f} | "
              f"{r['in_sample_inclination_deg']:9.2f} {r['in_sample_heading_deg']:8.2f} | "
              f"{r['vqf_inclination_deg']:8.2f} {r['vqf_heading_deg']:8.2f} | {r['choice']}")  # fmt: skip
    m = {k: float(np.mean([r[k] for r in tr])) for k in tr[0] if k.endswith("_deg")}
    print(f"{'mean':52s} {m['loo_inclination_deg']:8.3f} {m['loo_heading_deg']:8.3f} | "
          f"{m['in_sample_inclination_deg']:9.3f} {m['in_sample_heading_deg']:8.3f} | "
          f"{m['vqf_inclination_deg']:8.3f} {m['vqf_heading_deg']:8.3f}")  # fmt: skip
    return 0


def _seed_list(spec: str) -> list[int]:
    if "-" in spec:
        a, b = spec.split("-", 1)
        return list(range(int(a), int(b) + 1))
    return [int(v) for v in spec.split(",") if v.strip()]


def _stress_eval(args: argparse.Namespace) -> int:
    import numpy as np

    from hoov_edge.fusion.orient_eval import stress_eval

    try:
        cfg = ekf_overrides(args.ekf, args.filter)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    try:
        seeds = _seed_list(args.seeds)
        kinds = tuple(k.strip() for k in args.kinds.split(",") if k.strip())
        rows = stress_eval(
            seeds, kinds, args.duration, args.filter, config=cfg, ideal=args.ideal,
            gyro_calibrated=args.gyro_calibrated, acc_calibrated=args.acc_calibrated,
        )  # fmt: skip
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if args.json:
        out = {"filter": args.filter, "ideal": args.ideal, "gyro_calibrated": args.gyro_calibrated,
               "acc_calibrated": args.acc_calibrated}  # fmt: skip
        out["sessions"] = rows
        print(json.dumps(out, indent=2))
        return 0
    extra = f"; EKF overrides {', '.join(args.ekf)}" if args.ekf else ""
    extra += "; ideal sensor (no error model)" if args.ideal else ""
    extra += "; gyro calibrated on a separate recording of each sensor" if args.gyro_calibrated else ""
    if args.acc_calibrated:
        extra += "; accelerometer calibrated on a separate recording of each sensor"
    print(f"filter: {args.filter}; inclination error (deg), {args.duration:g} s sessions{extra}")
    print(f"{'kind':12s} {'seed':>4s} {'p99 motion':>10s} {'max >=2 s after':>15s} {'acc floor':>9s} "
          f"{'max':>6s} {'last 10 s':>9s} {'clipped a/g':>11s}")  # fmt: skip
    for r in rows:
        print(f"{r['kind']:12s} {r['seed']:4d} {r['p99_motion_deg']:10.2f} {r['max_after_deg']:15.2f} "
              f"{r['acc_floor_deg']:9.2f} {r['max_deg']:6.1f} {r['last_10s_mean_deg']:9.2f} "
              f"{r['clipped_acc']:6d}/{r['clipped_gyro']}"
              f"{_cal_note(r) if args.gyro_calibrated else ''}"
              f"{_acc_cal_note(r) if args.acc_calibrated else ''}")  # fmt: skip
    for kind in kinds:
        sel = [r for r in rows if r["kind"] == kind]
        p99 = np.array([r["p99_motion_deg"] for r in sel], float)
        aft = np.array([r["max_after_deg"] for r in sel], float)
        flo = np.array([r["acc_floor_deg"] for r in sel], float)
        print(f"{kind:12s} mean {np.nanmean(p99):10.2f} {np.nanmean(aft):15.2f} {np.nanmean(flo):9.2f}")
    return 0


def _cal_note(r: Mapping[str, object]) -> str:
    err = r["gyro_cal_error"]
    return f"  gyro calibration: {r['gyro_cal_failed'] or f'error {err:.4f}'}"


def _acc_cal_note(r: Mapping[str, object]) -> str:
    off, m = r["acc_cal_offset_error_mg"], r["acc_cal_matrix_error"]
    return f"  acc calibration: {r['acc_cal_failed'] or f'offset error {off:.2f} mg, P {m:.4f}'}"


def _acc_calibrate(args: argparse.Namespace) -> int:
    import numpy as np

    from hoov_edge.fusion import acccal

    if args.min_rests < 9:
        print("error: --min-rests must be >= 9 (the fit has nine unknowns)", file=sys.stderr)
        return 2
    rests, used, failed = [], [], []
    for f in args.files:
        try:
            r = acccal.file_rests(f)
        except (ValueError, OSError) as exc:  # CalibrationFailed is a ValueError
            failed.append(f"{exc}")
            continue
        if len(r) == 0:
            failed.append(f"{f}: no rest of >= 1 s")
            continue
        rests.append(r)
        used.append(f"{f.name} ({len(r)} rests)")
    for msg in failed:
        print(f"skipped: {msg}", file=sys.stderr)
    if not rests:
        print("error: no file has a rest", file=sys.stderr)
        return 1
    try:
        cal = acccal.fit_rests(
            np.concatenate(rests), min_rests=args.min_rests, sources=tuple(f.name for f in args.files)
        )
    except acccal.CalibrationFailed as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    if args.out is not None:
        acccal.save(cal, args.out)
    if args.json:
        print(json.dumps({"calibration": cal.to_dict(), "files": used, "skipped": failed}, indent=2))
        return 0
    m, o = np.array(cal.matrix), np.array(cal.offset) * 1000.0 / acccal.G
    print(f"accelerometer calibration f_c = P (a - o) from {cal.rests} rests: {', '.join(used)}")
    print(f"offset o: x {o[0]:+.2f} y {o[1]:+.2f} z {o[2]:+.2f} mg; scale x {100 * (1 / m[0, 0] - 1):+.3f} "
          f"y {100 * (1 / m[1, 1] - 1):+.3f} z {100 * (1 / m[2, 2] - 1):+.3f} %; cross xy {m[0, 1]:+.4f} "
          f"xz {m[0, 2]:+.4f} yz {m[1, 2]:+.4f}")  # fmt: skip
    print(f"std: P {cal.std_matrix:.4f}, offset {1000 * cal.std_offset / acccal.G:.2f} mg; residual "
          f"{1000 * cal.residual / acccal.G:.2f} mg; spread {cal.spread:.3f} (1/3 at best)")  # fmt: skip
    if args.out is not None:
        print(f"written: {args.out}")
    return 0


def _gyro_calibrate(args: argparse.Namespace) -> int:
    from hoov_edge.fusion import gyrocal

    if not (args.span > 0 and args.max_std > 0):
        print("error: --span and --max-std must be positive", file=sys.stderr)
        return 2
    fits, failed = [], []
    for f in args.files:
        try:
            fits.append(gyrocal.fit_file(f, span=args.span, max_std=args.max_std))
        except (ValueError, OSError) as exc:  # CalibrationFailed is a ValueError
            failed.append(f"{exc}")
    for msg in failed:
        print(f"skipped: {msg}", file=sys.stderr)
    if not fits:
        print("error: no file gave a calibration", file=sys.stderr)
        return 1
    cal = gyrocal.combine(fits) if len(fits) > 1 else fits[0]
    if args.out is not None:
        gyrocal.save(cal, args.out)
    if args.json:
        print(json.dumps({"calibration": cal.to_dict(), "fits": [c.to_dict() for c in fits],
                          "skipped": failed}, indent=2))  # fmt: skip
        return 0
    print("gyro calibration P (w_c = P w); scale: how much each axis reads too high")
    named = [(", ".join(c.sources), c) for c in fits]
    if len(fits) > 1:
        named.append((f"combined ({len(fits)} files)", cal))
    for name, c in named:
        sx, sy, sz = c.scale_percent()
        m = c.array
        print(f"{name}: scale x {sx:+.3f} % y {sy:+.3f} % z {sz:+.3f} %; cross xy {m[0, 1]:+.4f} "
              f"xz {m[0, 2]:+.4f} yz {m[1, 2]:+.4f}; std {c.std_max:.4f}; residual {c.residual_deg:.3f} deg "
              f"over {c.intervals} intervals")  # fmt: skip
    if args.out is not None:
        print(f"written: {args.out}")
    return 0


def _pinch_eval(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from hoov_edge.fusion.pinch import MODES
    from hoov_edge.fusion.pinch_eval import evaluate

    prefixes = tuple(args.taps) if args.taps is not None else ("24",)
    if args.loo:
        return _pinch_loo(args, prefixes)
    modes = MODES if args.mode == "all" else (args.mode,)
    if not args.files and args.simulate <= 0:
        print("error: give BROAD files and/or --simulate N", file=sys.stderr)
        return 1
    try:
        cfgs = {mode: replace(_pinch_overrides(args), mode=mode) for mode in modes}
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    trials = _read_trials(args.files, prefixes)
    if trials is None:
        return 1
    out: dict[str, Any] = {}
    for mode in modes:
        cfg = cfgs[mode]
        rows = []
        for tr in trials:
            s = evaluate(tr.t, tr.acc, tr.mask, cfg, taps=tr.has_taps)
            rows.append({"file": tr.name, "tap_trial": tr.has_taps, **s.to_dict()})
        motion = [r for r in rows if not r["tap_trial"]]
        fe = sum(r["false_events"] for r in motion)
        mins = sum(r["minutes"] for r in motion)
        und = [r for r in motion if "undisturbed" in r["file"]]
        ue = sum(r["false_events"] for r in und)
        um = sum(r["minutes"] for r in und)
        tap = [r for r in rows if r["tap_trial"]]
        out[mode] = {
            "files": rows,
            "taps": sum(r["taps"] for r in tap),
            "hits": sum(r["hits"] for r in tap),
            "false_on_tap_trials": sum(r["false_events"] for r in tap),
            "motion_false_events": fe,
            "motion_minutes": mins,
            "motion_false_per_min": fe / mins if mins > 0 else float("nan"),
            "undisturbed_false_events": ue,
            "undisturbed_minutes": um,
            "undisturbed_false_per_min": ue / um if um > 0 else float("nan"),
        }
    sim = {}
    if args.simulate > 0:
        from hoov_edge.fusion.pinch_eval import evaluate_simulated

        seeds = list(range(args.sim_seed, args.sim_seed + args.simulate))
        try:
            band = None
            if args.sim_pinch_hz is not None:
                lo, hi = (float(v) for v in args.sim_pinch_hz.split(","))
                band = (lo, hi)
            res = evaluate_simulated(seeds, cfgs, args.sim_duration, band)
        except ValueError as exc:
            print(f"error: --sim-pinch-hz {args.sim_pinch_hz}: {exc}", file=sys.stderr)
            return 1
        sim = {k: v.to_dict() for k, v in res.items()}
        for mode in modes:
            out[mode]["simulated"] = sim[mode]
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    for mode, o in out.items():
        c = cfgs[mode]
        if mode == "reference":
            what = f"threshold {c.threshold:g} m/s^2"
        elif mode == "gated":
            what = (
                f"threshold {c.gated_threshold:g} m/s^2, adaptive gain {c.adapt_gain:g}, "
                f"high-pass {c.hp_cutoff:g} Hz"
            )
        else:
            what = (
                f"{c.tr_stages} stages at {c.tr_cutoff:g} Hz, envelope {c.tr_tau * 1e3:g} ms, band gain "
                f"{c.tr_band_gain:g}, threshold {c.tr_threshold:g}, adaptive gain {c.tr_adapt_gain:g}"
            )
        print(f"mode {mode} ({what}, refractory {c.refractory * 1e3:.0f} ms)")
        print(f"  {'file':44s} {'taps':>5s} {'hits':>5s} {'false':>6s} {'min':>6s} {'false/min':>9s}")
        for r in o["files"]:
            cols = f"{r['taps']:5d} {r['hits']:5d} {r['false_events']:6d} {r['minutes']:6.2f}"
            print(f"  {r['file']:44s} {cols} {r['false_per_min']:9.2f}")
        print(f"  taps {o['hits']}/{o['taps']} detected, {o['false_on_tap_trials']} false on tap trials; "
              f"motion-only: {o['motion_false_events']} false in {o['motion_minutes']:.1f} min = "
              f"{o['motion_false_per_min']:.2f} /min")  # fmt: skip
        if o["undisturbed_minutes"] > 0:
            ue, um, ur = (
                o["undisturbed_false_events"],
                o["undisturbed_minutes"],
                o["undisturbed_false_per_min"],
            )
            print(f"  'undisturbed' trials only: {ue} false in {um:.1f} min = {ur:.2f} /min")
        if mode in sim:
            r = sim[mode]
            print(f"  simulated: {r['sessions']} sessions, {r['hits']}/{r['pinches']} pinches hit, recall "
                  f"{100 * r['recall']:.2f} %, precision {100 * r['precision']:.2f} % ({r['events']} events, "
                  f"{r['false_on_negatives']} false on hard negatives)")  # fmt: skip
    return 0


_PINCH_OVERRIDES = (
    "gated_threshold", "adapt_gain", "hp_cutoff",
    "tr_cutoff", "tr_stages", "tr_tau", "tr_band_gain", "tr_adapt_gain", "tr_threshold",
)  # fmt: skip


def _pinch_overrides(args: argparse.Namespace) -> PinchConfig:
    """The default ``PinchConfig`` with the command line's overrides (ValueError: a bad value)."""
    from hoov_edge.fusion.pinch import PinchConfig

    return PinchConfig(**{k: getattr(args, k) for k in _PINCH_OVERRIDES if getattr(args, k) is not None})


def _read_trials(files: list[Path], prefixes: tuple[str, ...]) -> list[Trial] | None:
    """The files as pinch-eval trials (taps where the stem starts with one of ``prefixes``); None after
    printing the error of the first that cannot be read."""
    from hoov_edge.fusion import broad
    from hoov_edge.fusion.pinch_eval import Trial

    trials = []
    for f in files:
        try:
            t, _, acc, _, mask = broad.read_any(f)
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr)
            return None
        trials.append(Trial(f.name, t, acc, mask, f.stem.startswith(prefixes)))
    return trials


def _pinch_loo(args: argparse.Namespace, prefixes: tuple[str, ...]) -> int:
    from hoov_edge.fusion.pinch_eval import leave_one_out

    if len(args.files) < 2:
        print("error: --loo needs at least two files", file=sys.stderr)
        return 1
    trials = _read_trials(args.files, prefixes)
    if trials is None:
        return 1
    from hoov_edge.fusion.pinch import PinchConfig

    seeds = list(range(args.sim_seed, args.sim_seed + args.simulate)) if args.simulate > 0 else None
    mode = PinchConfig().mode if args.mode == "all" else args.mode
    if mode == "reference":
        print("error: the reference mode has no settings to choose (--mode gated|transient)", file=sys.stderr)
        return 1
    out = leave_one_out(
        trials,
        sim_seeds=seeds,
        min_sim_recall=args.min_sim_recall,
        min_sim_precision=args.min_sim_precision,
        sim_duration=args.sim_duration,
        mode=mode,
    )
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    order = "/".join(str(k) for k in out["order"])
    print(f"{mode} detector, leave-one-trial-out over {len(trials)} files; setting = {order}")
    print(f"  {'file':44s} {'chosen on the others':>28s} {'LOO':>14s} {'in-sample':>14s}")

    def cell(s: dict[str, float], tap_trial: bool) -> str:
        if tap_trial:
            return f"{s['hits']}/{s['taps']} +{s['false_events']}"
        return f"{s['false_per_min']:.2f}/min"

    for r in out["rows"]:
        lo, ins = cell(r["loo"], r["tap_trial"]), cell(r["in_sample"], r["tap_trial"])
        print(f"  {r['file']:44s} {r['chosen']:>28s} {lo:>14s} {ins:>14s}")
    for which, o in (("loo", out["loo"]), ("in_sample", out["in_sample"])):
        print(
            f"  {which}: motion {o['motion_false_events']} false in {o['motion_minutes']:.1f} min = "
            f"{o['motion_false_per_min']:.2f} /min; taps {o['hits']}/{o['taps']} "
            f"(+{o['false_on_tap_trials']} false)"
        )
    print(f"  in-sample choice: {out['in_sample_choice']}")
    sim = out["simulated"]
    if sim:
        lims = [
            f"{name} >= {100 * v:.2f} %"
            for name, v in (("recall", out["min_sim_recall"]), ("precision", out["min_sim_precision"]))
            if isinstance(v, float)
        ]
        by = f" by {' and '.join(lims)}" if lims else ""
        print(
            f"  simulated ({args.simulate} sessions from seed {args.sim_seed}; "
            f"{out['allowed']} settings allowed{by}):"
        )
        for k, r in sim.items():
            print(f"    {k:>28s}: recall {100 * r['recall']:.2f} %, precision {100 * r['precision']:.2f} %")
    return 0
