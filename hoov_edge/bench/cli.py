"""``hoov-edge bench <area>``: the benchmarks of every area, apart from the product's commands.

``runtime`` (latency, CPU share, replay speed, memory growth, with the machine's floors), ``export``
(per-step latency of the exported graphs against their weight-streaming floors), ``fusion`` (us/sample),
``model`` (torch per-update cost against time out of view) and ``sim`` (simulator speed). Heavy modules
are imported inside the handlers, so ``hoov-edge --help`` stays light.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

from hoov_edge.runtime.cli import MODEL_HELP
from hoov_edge.sim.cli import _duration, _positive_int, _seed


def register(subparsers: Any) -> None:
    bench = subparsers.add_parser(
        "bench", help="benchmarks: runtime, export, fusion, model, sim, flood (each with its floors)"
    )
    bench.set_defaults(func=lambda a: (bench.print_help(), 2)[1])
    sub = bench.add_subparsers(dest="area", metavar="AREA")
    p = sub.add_parser("runtime", help="latency, CPU share, replay speed, memory growth of the runtime")
    p.add_argument(
        "--model",
        help=MODEL_HELP,
    )
    p.add_argument("--duration", type=float, default=60.0, help="as-fast replay session (s)")
    p.add_argument("--realtime", type=float, default=20.0, help="seconds streamed at 1x for the CPU share")
    p.add_argument("--memory-minutes", type=float, default=10.0, help="long run for memory growth (min)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument(
        "--headset",
        choices=("json", "binary"),
        default="json",
        help="the headset client's messages (PROTOCOL.md)",
    )
    p.set_defaults(func=_runtime)

    p = sub.add_parser(
        "export",
        help="per-step latency of step graphs (fp32/int8/QDQ) at 1/14/60 s out of view vs the full graph",
    )
    p.add_argument("--checkpoint", help="checkpoint; default: a fresh untrained paper-size reference network")
    p.add_argument("--targets", default="cpu-fp32,cpu-int8,cpu-qdq", help="comma-separated profiles")
    p.add_argument("--marks", default="1,14,60", help="seconds out of view for the step/full columns")
    p.add_argument("--full-marks", default="1,14", help="seconds for the full graph (it gets slow)")
    p.add_argument("--passes", type=int, default=3)
    p.add_argument("--tiny", action="store_true", help="tiny network (smoke test)")
    p.add_argument(
        "--floors",
        action="store_true",
        help="also print the weight-streaming floors of the step (numpy GEMV, onnxruntime MatMul chain)",
    )
    p.add_argument(
        "--baseline",
        action="store_true",
        help="also time the prototype's recipe (the model's own step, unfused; INT8 on every MatMul)",
    )
    p.add_argument(
        "--side-by-side",
        type=int,
        default=0,
        metavar="ROUNDS",
        help="also time every step graph and the floors' MatMul chains round robin (ROUNDS rounds of 60 "
        "runs each) and print their ratios round by round",
    )
    p.add_argument(
        "--fused",
        action="store_true",
        help="with --side-by-side: also the cpu-* steps with onnxruntime's fused CPU operators "
        "(MultiHeadAttention, SkipLayerNormalization; hoov_edge.bench.cpufuse) next to the profile's",
    )
    p.add_argument("--json", help="also write the figures to this JSON file")
    p.set_defaults(func=_export)

    p = sub.add_parser("fusion", help="fusion speed: streaming us/sample and batch samples/s")
    p.add_argument("--samples", type=int, default=20000, help="streaming samples to time")
    p.add_argument("--batch", type=int, default=4096, help="B streams for the batch EKF")
    p.add_argument("--batch-steps", type=int, default=200, help="samples per stream for the batch EKF")
    p.add_argument("--resample-study", action="store_true", help="also compare causal head resampling modes")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_fusion)

    p = sub.add_parser(
        "model",
        help="per-update compute vs time out of view: reference full forward, reference step, RMT step",
        description=(
            "Times (torch CPU) the reference network's full forward over the whole out-of-view sequence and "
            "the streaming steps of the reference (sliding KV window) and recurrent-memory networks after "
            "the same time of streaming. Random weights: compute only, not accuracy."
        ),
    )
    p.add_argument(
        "--seconds",
        type=float,
        nargs="+",
        default=[1.0, 3.0, 14.0, 30.0, 60.0],
        help="out-of-view durations in seconds (default: 1 3 14 30 60)",
    )
    p.add_argument("--tiny", action="store_true", help="use the tiny test config instead of the paper size")
    p.add_argument("--threads", type=int, default=1, help="torch intra-op threads (default 1)")
    p.add_argument("--repeats", type=int, default=3, help="full-forward repeats per duration (median)")
    p.add_argument("--steps", type=int, default=30, help="timed streaming steps per duration (median)")
    p.add_argument("--window", type=int, default=None, help="reference KV window in tokens (default: config)")
    p.add_argument("--segment", type=int, default=None, help="RMT segment length in tokens (default: config)")
    p.add_argument("--memory", type=int, default=None, help="RMT memory tokens (default: config)")
    p.set_defaults(func=_model)

    p = sub.add_parser("sim", help="time the simulator on a 60 s session")
    p.add_argument("--duration", type=_duration, default=60.0)
    p.add_argument("--repeat", type=_positive_int, default=3)
    p.add_argument("--seed", type=_seed, default=0)
    p.add_argument("--check", action="store_true", help="also print the physical-consistency figures")
    p.set_defaults(func=_sim)

    p = sub.add_parser(
        "flood", help="a 10k msg/s flooding client vs the headset's frame-to-pose latency and IMU samples"
    )
    p.add_argument("--seconds", type=float, default=10.0, help="length of each run (<= 180)")
    p.add_argument("--rate", type=float, default=10000.0, help="flood messages per second")
    p.add_argument("--wristband", choices=("sim", "feed"), default="sim", help="firmware simulator or a feed")
    p.add_argument("--model", default=None, help="export directory (default: the test fixture)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_flood)


def _runtime(args: argparse.Namespace) -> int:
    from hoov_edge.bench.runtime import format_report, run_bench
    from hoov_edge.runtime.cli import load_engine

    def say(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    engine = load_engine(args.model, note=say)
    r = run_bench(
        engine,
        args.duration,
        args.realtime,
        args.memory_minutes,
        progress=say,
        headset_binary=args.headset == "binary",
    )
    if args.json:
        print(json.dumps(r, indent=2))
    else:
        print(format_report(r))
    return 0


def _export(args: argparse.Namespace) -> int:
    from hoov_edge.bench.export import run_bench_export

    return run_bench_export(args)


def _fusion(args: argparse.Namespace) -> int:
    from hoov_edge.bench.fusion import run_bench

    res = run_bench(args.samples, args.batch, args.batch_steps)
    study = None
    if args.resample_study:
        from hoov_edge.bench.fusion import resample_study

        study = resample_study()
    if args.json:
        print(json.dumps({**res, "resample_study": study} if study else res, indent=2))
        return 0
    for k, v in res.items():
        print(f"{k:40s} {v:12.2f}" if isinstance(v, float) else f"{k:40s} {v}")
    if study:
        print(
            "\ncausal head resampling, synthetic head: 72 Hz, 2 ms jitter, 2 % drops, 0.5 mm / 0.1 deg noise"
        )
        print(f"{'mode':38s} {'pos mm':>7s} {'rot deg':>7s} {'rot p99':>7s} | {'pos mm':>7s} {'rot deg':>7s}")
        print(f"{'(RMS errors)':38s} {'vs truth at t - delay':>23s} | {'vs truth at t':>15s}")
        for r in study:
            a = f"{r['pos_rms_mm_vs_t_minus_delay']:7.2f} {r['rot_rms_deg_vs_t_minus_delay']:7.3f}"
            b = f"{r['rot_p99_deg_vs_t_minus_delay']:7.3f} | {r['pos_rms_mm_vs_t']:7.2f}"
            b += f" {r['rot_rms_deg_vs_t']:7.3f}"
            print(f"{r['mode']:38s} {a} {b}")
    return 0


def _model(args: argparse.Namespace) -> int:
    from hoov_edge.bench.model import format_table, run_bench
    from hoov_edge.model.config import HoovConfig

    if any(s <= 0 for s in args.seconds) or args.threads < 1 or args.repeats < 1 or args.steps < 1:
        print("bench model: --seconds must be > 0 and --threads/--repeats/--steps >= 1")
        return 2
    cfg = HoovConfig.tiny() if args.tiny else HoovConfig.paper()
    changes = {}
    if args.window is not None:
        changes["window_tokens"] = args.window
    if args.segment is not None:
        changes["rmt_segment"] = args.segment
    if args.memory is not None:
        changes["rmt_memory"] = args.memory
    # the position table must cover the longest full forward
    longest = max(round(s * cfg.sample_rate / 8) for s in args.seconds) + 1
    changes["pe_rows"] = max(cfg.pe_rows, longest)
    try:
        cfg = cfg.replace(**changes)
    except ValueError as exc:
        print(f"bench model: {exc}")
        return 2
    rows = run_bench(
        cfg,
        tuple(args.seconds),
        full_repeats=args.repeats,
        step_samples_timed=args.steps,
        threads=args.threads,
    )
    print(format_table(rows, cfg))
    return 0


def _sim(args: argparse.Namespace) -> int:
    import tempfile

    from hoov_edge.data.session import read_session, write_session
    from hoov_edge.sim.generator import SimConfig, simulate_session

    cfg = SimConfig(duration=args.duration)
    sim_t, write_t, read_t = [], [], []
    with tempfile.TemporaryDirectory() as d:
        for r in range(args.repeat):
            t0 = time.perf_counter()
            s = simulate_session(args.seed + r, cfg)
            t1 = time.perf_counter()
            path = Path(d) / "bench.mcap"
            write_session(path, s)
            t2 = time.perf_counter()
            read_session(path)
            t3 = time.perf_counter()
            sim_t.append(t1 - t0)
            write_t.append(t2 - t1)
            read_t.append(t3 - t2)
        size = path.stat().st_size
    print(f"bench sim: {args.duration:g} s session, {len(s.imu)} IMU samples, {len(s.head)} headset frames")

    def med(x: list[float]) -> float:
        return sorted(x)[len(x) // 2]

    print(f"  simulate  median {med(sim_t):.3f} s  (min {min(sim_t):.3f}, max {max(sim_t):.3f})")
    print(f"  write     median {med(write_t):.3f} s  file {size / 1e6:.2f} MB")
    print(f"  read      median {med(read_t):.3f} s")
    print(f"  real-time factor {args.duration / min(sim_t):.0f}x")
    if args.check:
        from hoov_edge.sim.stats import physics_check

        c = physics_check()
        print("physical consistency (noise-free session, seed 5):")
        print(
            f"  gyro integrated 10 s vs true orientation: {c['gyro_integration_error_deg_10s']:.4f} deg"
            f" (rates up to {c['max_gyro_rad_s']:.1f} rad/s)"
        )
        worst = c["double_integration_error_mm_1s_worst"]
        print(f"  specific force double-integrated 1 s vs true position: worst {worst:.3f} mm")
    return 0


def _flood(args: argparse.Namespace) -> int:
    from hoov_edge.bench.flood import format_report, run_bench

    rows = run_bench(args.seconds, args.rate, args.wristband, args.model)
    print(json.dumps(rows, indent=2) if args.json else format_report(rows))
    return 0
