"""``hoov-edge simulate`` and ``hoov-edge bench sim``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Protocol

SEED_STRIDE = 1_000_003  # session seeds of run seed S: S * SEED_STRIDE + i


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if v <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {v}")
    return v


def _seed(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a non-negative integer seed, got {text!r}") from None
    if not 0 <= v < 2**40:
        raise argparse.ArgumentTypeError(f"seed must be within [0, 2^40), got {v}")
    return v


def _duration(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds, got {text!r}") from None
    if not 1.0 <= v <= 3600.0:
        raise argparse.ArgumentTypeError(f"duration must be within [1, 3600] s, got {text}")
    return v


def _fov(text: str) -> str:
    from hoov_edge.sim.headset import fov_spec

    try:
        fov_spec(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def _tasks(text: str) -> tuple[str, ...]:
    from hoov_edge.sim.tasks import TASKS

    names = tuple(t.strip().lower() for t in text.split(",") if t.strip())
    bad = [t for t in names if t not in TASKS]
    if not names or bad:
        raise argparse.ArgumentTypeError(f"--task takes a comma list of {','.join(TASKS)}; got {text!r}")
    return names


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="write synthetic sessions (MCAP session files with ground truth)",
        description="Simulate HOOV-like sessions: body, arm, tasks, headset streams, IMU, pinches.",
    )
    p.add_argument("--out", required=True, type=Path, help="output directory (created)")
    p.add_argument("--sessions", type=_positive_int, default=1, help="number of sessions (default 1)")
    p.add_argument("--seed", type=_seed, default=0, help="run seed (default 0); deterministic")
    p.add_argument("--fov", type=_fov, default="full", help="tracking FOV: full (140 deg), or 40..180 deg")
    p.add_argument("--task", type=_tasks, default=None, help="comma list of grab,drop,compound,free,hold")
    p.add_argument("--duration", type=_duration, default=60.0, help="seconds per session (default 60)")
    p.add_argument("--sessions-per-body", type=_positive_int, default=4, help="sessions sharing one body")
    p.add_argument("--condition", choices=("proprioceptive", "visual", "mixed"), default="mixed")
    p.add_argument("--ideal", action="store_true", help="noise-free sensors and headset (for checks)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--overwrite", action="store_true", help="replace existing session files")
    p.set_defaults(func=_simulate)

    st = subparsers.add_parser(
        "sim-stats", help="realism figures of simulated sessions (reaches, out-of-view, pinch, EKF)"
    )
    st.add_argument("--sessions", type=_positive_int, default=20)
    st.add_argument("--duration", type=_duration, default=60.0)
    st.add_argument("--seed", type=_seed, default=100)
    st.add_argument("--fov", type=_fov, default="full")
    st.add_argument("--input", type=Path, default=None, help="read session files from DIR instead")
    st.add_argument("--broad", type=Path, default=None, help="BROAD .npz directory for the EKF comparison")
    st.add_argument("--no-ekf", action="store_true", help="skip the fusion EKF comparison")
    st.set_defaults(func=_stats)


class _Progress(Protocol):
    """What the simulate loop uses of a progress bar (tqdm's, or the plain counter below)."""

    def update(self, n: int = 1, /) -> object: ...

    def close(self) -> object: ...


def _progress(n: int, disable: bool) -> _Progress:
    try:
        from tqdm import tqdm
    except ModuleNotFoundError:  # tqdm is optional: a plain counter on stderr
        tqdm = None
    if tqdm is not None:
        return tqdm(total=n, unit="session", disable=disable, file=sys.stderr)

    class _Plain:
        def __init__(self) -> None:
            self.i = 0

        def update(self, k: int = 1) -> None:
            self.i += k
            if not disable:
                print(f"\r{self.i}/{n} sessions", end="", file=sys.stderr, flush=True)

        def close(self) -> None:
            if not disable:
                print(file=sys.stderr)

    return _Plain()


def _simulate(args: argparse.Namespace) -> int:
    from hoov_edge.data.session import write_session
    from hoov_edge.data.splits import split_for_body
    from hoov_edge.sim.generator import SimConfig, simulate_session
    from hoov_edge.sim.tasks import TASKS

    out: Path = args.out
    if out.exists() and not out.is_dir():
        print(f"error: --out {out} exists and is not a directory", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    index: list[dict[str, object]] = []
    bar = _progress(args.sessions, args.no_progress)
    try:
        for i in range(args.sessions):
            seed = args.seed * SEED_STRIDE + i
            body_seed = args.seed * SEED_STRIDE + i // args.sessions_per_body
            cfg = SimConfig(
                duration=args.duration,
                tasks=args.task or TASKS,
                fov=args.fov,
                condition=args.condition,
                body_seed=body_seed,
                ideal=args.ideal,
            )
            path = out / f"session_{args.seed}_{i:05d}.mcap"
            if path.exists() and not args.overwrite:
                print(f"error: {path} exists (use --overwrite)", file=sys.stderr)
                return 2
            s = simulate_session(seed, cfg)
            s.meta["run"] = {"seed": args.seed, "index": i, "sessions_per_body": args.sessions_per_body}
            write_session(path, s)
            body = s.meta["body"]
            assert isinstance(body, dict)
            body_id = body["id"]
            index.append(
                {
                    "file": path.name,
                    "seed": seed,
                    "body_id": body_id,
                    "split": split_for_body(body_id),
                    "duration_s": s.duration,
                    "imu_samples": len(s.imu),
                    "tracked_fraction": float(s.hand.tracked.mean()) if len(s.hand) else 0.0,
                }
            )
            bar.update(1)
    finally:
        bar.close()
    (out / f"index_{args.seed}.json").write_text(json.dumps({"sessions": index}, indent=1))
    print(f"wrote {len(index)} sessions to {out}")
    return 0


def _stats(args: argparse.Namespace) -> int:
    from hoov_edge.data.session import read_session
    from hoov_edge.sim.generator import SimConfig, simulate_session
    from hoov_edge.sim.stats import report

    if args.input is not None:
        files = sorted(args.input.glob("*.mcap"))
        if not files:
            print(f"error: no .mcap session files in {args.input}", file=sys.stderr)
            return 2
        sessions = [read_session(f) for f in files]
        sessions = [s for s in sessions if s.gt is not None and s.hand.azimuth is not None]
        if not sessions:
            print("error: sim-stats needs simulated sessions (ground truth and hand angles)", file=sys.stderr)
            return 2
    else:
        cfg = SimConfig(duration=args.duration, fov=args.fov)
        sessions = [simulate_session(args.seed * SEED_STRIDE + i, cfg) for i in range(args.sessions)]
    broad = sorted(args.broad.glob("*.npz")) if args.broad is not None else []
    if args.broad is not None and not broad:
        print(f"error: no BROAD .npz files in {args.broad}", file=sys.stderr)
        return 2
    print(report(sessions, broad, ekf=not args.no_ekf))
    return 0
