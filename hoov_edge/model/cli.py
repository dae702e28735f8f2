"""``hoov-edge`` subcommands of the model area.

Only ``bench-model`` lives here for now; ``train`` and ``evaluate`` are added by the training side with
their own ``_register_<name>`` functions called from :func:`register`. torch is imported in handlers only.
"""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    _register_bench_model(subparsers)
    # _register_train(subparsers)     (training engineer)
    # _register_evaluate(subparsers)  (training engineer)


def _register_bench_model(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "bench-model",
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
    p.set_defaults(func=_bench_model)


def _bench_model(args: argparse.Namespace) -> int:
    from hoov_edge.model.bench import format_table, run_bench
    from hoov_edge.model.config import HoovConfig

    if any(s <= 0 for s in args.seconds) or args.threads < 1 or args.repeats < 1 or args.steps < 1:
        print("bench-model: --seconds must be > 0 and --threads/--repeats/--steps >= 1")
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
        print(f"bench-model: {exc}")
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
