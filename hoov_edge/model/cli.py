"""``hoov-edge`` subcommands of the model area: ``train`` and ``evaluate``.

torch is imported in handlers only (``evaluate --onnx`` never imports it).
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from hoov_edge.data.dataset import FusionChoice


def register(subparsers: argparse._SubParsersAction) -> None:
    _register_train(subparsers)
    _register_evaluate(subparsers)


# ----------------------------------------------------------------------------------------- data args
def _add_data_args(p: argparse.ArgumentParser, windows: bool = False) -> None:
    src = p.add_mutually_exclusive_group(required=True)
    if windows:
        src.add_argument(
            "--windows", metavar="DIR", help="train on every window file (*.npz) of a cache folder as it is"
        )
    src.add_argument(
        "--data", metavar="DIR", help="folder of session files (*.mcap), e.g. from hoov-edge simulate"
    )
    src.add_argument("--simulate", type=int, metavar="N", help="simulate N sessions in memory instead")
    p.add_argument("--sim-seed", type=int, default=0, help="run seed of --simulate (default 0)")
    p.add_argument(
        "--sim-duration", type=float, default=60.0, help="seconds per simulated session (default 60)"
    )
    p.add_argument(
        "--sessions-per-body", type=int, default=2, help="--simulate: sessions sharing one body (default 2)"
    )
    p.add_argument(
        "--sim-motion",
        default="tasks",
        help="--simulate: comma list of motions, sessions cycle through them: tasks (default), oscillation, "
        "smooth, in_hand, held (hoov_edge.sim.motions)",
    )
    p.add_argument(
        "--sim-imu-rate", type=float, default=None, help="--simulate: IMU rate in Hz (default 427)"
    )
    p.add_argument("--cache", metavar="DIR", default=None, help="cache folder for fused windows (.npz)")
    p.add_argument("--workers", type=int, default=1, help="processes for fusing sessions (default 1)")
    p.add_argument(
        "--cache-only", action="store_true", help="use only windows already in --cache (skip the others)"
    )


def _sources(args: argparse.Namespace) -> list:
    from hoov_edge.data.dataset import find_sessions, sim_sources

    if args.data is not None:
        return find_sessions(args.data)
    if args.simulate < 1:
        raise ValueError("--simulate needs N >= 1")
    from hoov_edge.sim.motions import MOTIONS

    motions = [m.strip() for m in str(getattr(args, "sim_motion", "tasks")).split(",") if m.strip()]
    bad = [m for m in motions if m not in MOTIONS]
    if not motions or bad:
        raise ValueError(f"--sim-motion: {', '.join(bad) or 'empty'}; choose from {', '.join(MOTIONS)}")
    extra: dict = {}
    if getattr(args, "sim_imu_rate", None) is not None:
        extra["imu_rate"] = float(args.sim_imu_rate)
    srcs = sim_sources(
        args.simulate, args.sim_seed, args.sessions_per_body, duration=args.sim_duration, **extra
    )
    if motions == ["tasks"]:
        return srcs
    from dataclasses import replace

    out = []
    for i, s in enumerate(srcs):
        cfg = dict(s.config)
        m = motions[i % len(motions)]
        if m != "tasks":
            cfg["motion"] = m
        out.append(replace(s, config=tuple(sorted(cfg.items()))))
    return out


def _progress(what: str):
    import sys

    def cb(i: int, n: int) -> None:
        if i == n or i % max(1, n // 20) == 0:
            print(f"{what}: {i}/{n} sessions", file=sys.stderr, flush=True)

    return cb


# ------------------------------------------------------------------------------------------------ train
def _register_train(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "train",
        help="train a HOOV network (reference or recurrent-memory) on sessions",
        description=(
            "Trains on the out-of-view intervals of the 'train' split (by body id) with FOV augmentation, "
            "validates on the 'val' split, writes a safetensors checkpoint "
            "(+ <out>.trainstate.pt for --resume)."
        ),
    )
    _add_data_args(p, windows=True)
    p.add_argument("--config", choices=("paper", "small", "tiny"), default="paper", help="network size")
    p.add_argument("--variant", choices=("reference", "rmt"), default="reference")
    p.add_argument("--init-from", metavar="CKPT", help="initialise from a checkpoint (RMT from a reference)")
    p.add_argument("--distill", metavar="CKPT", help="teacher checkpoint for the distillation loss")
    p.add_argument("--distill-weight", type=float, default=0.5)
    p.add_argument("--out", required=True, metavar="CKPT", help="output checkpoint (.safetensors)")
    p.add_argument("--resume", action="store_true", help="continue the run saved at --out")
    stop = p.add_mutually_exclusive_group(required=True)
    stop.add_argument("--minutes", type=float, help="wall-clock training time")
    stop.add_argument("--steps", type=int, help="optimiser steps")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--device", default="cpu", help="cpu (default) or cuda[:i]")
    p.add_argument("--threads", type=int, default=None, help="torch intra-op threads")
    p.add_argument("--lr", type=float, default=3e-4, help="Adam learning rate (paper 1e-4; default 3e-4)")
    p.add_argument("--batch-tokens", type=int, default=2048, help="padded tokens per batch (default 2048)")
    p.add_argument(
        "--max-tokens", type=int, default=512, help="crop windows to N tokens (default 512 = 9.6 s)"
    )
    p.add_argument("--warmup", type=int, default=50, help="warm-up steps")
    p.add_argument("--detach-every", type=int, default=None, help="RMT: truncated BPTT every k segments")
    p.add_argument(
        "--rmt-segment", type=int, default=None, help="RMT: segment length in tokens (default: config, 16)"
    )
    p.add_argument("--rmt-memory", type=int, default=None, help="RMT: memory tokens (default: config, 8)")
    p.add_argument("--fov-aug", type=int, default=1, help="random FOVs (40-120 deg) per training session")
    p.add_argument(
        "--mount",
        default=None,
        help="known wrist -> sensor mount for fusing the data: box, forearm, w,x,y,z, or recorded (each "
        "recording's stated mount, meta device.mount_quat_wrist; default: estimated)",
    )
    p.add_argument(
        "--val-data",
        metavar="DIR",
        default=None,
        help="also validate on the recordings of DIR as recorded, every split (e.g. real motion: imported "
        "BROAD trials); --keep-best then minimises the mean of the two validation errors",
    )
    p.add_argument("--val-every", type=float, default=180.0, help="seconds between validations/checkpoints")
    p.add_argument("--val-every-steps", type=int, default=None)
    p.add_argument(
        "--ema",
        type=float,
        default=None,
        metavar="DECAY",
        help="validate and ship an exponential moving average of the weights (e.g. 0.998 per step)",
    )
    p.add_argument(
        "--kinematic-prior",
        action="store_true",
        help="learn a residual on the kinematic prior (an --init-from network without it is converted: "
        "last head layers zeroed, output statistics of the residual targets)",
    )
    p.add_argument("--forearm", type=float, default=0.26, help="the prior's forearm length in m (0.26)")
    p.add_argument(
        "--keep-best", action="store_true", help="also keep <out>.best.safetensors (best validation)"
    )
    p.add_argument("--no-progress", action="store_true")
    p.add_argument(
        "--ddp", action="store_true", help="force DistributedDataParallel (auto when WORLD_SIZE > 1)"
    )
    p.add_argument(
        "--recipe",
        metavar="FILE",
        help="TOML file of training options (keys: the long option names, e.g. batch-tokens = 1024; "
        "options given here override it; relative paths in it are relative to the file), e.g. "
        "hoov_edge/models/recipes/hoov-rmt.toml",
    )
    p.__class__ = _RecipeParser
    p.set_defaults(func=_train)


class _RecipeParser(argparse.ArgumentParser):
    """The ``train`` parser: ``--recipe FILE`` becomes the options it lists, placed before the command
    line's own, so an option given explicitly wins (and one of a mutually exclusive group given on the
    command line drops the recipe's member of that group). An unknown key is an error."""

    def parse_known_args(  # the namespace type follows the caller's, as argparse's own overloads do
        self, args: Iterable[str] | None = None, namespace: Any = None
    ) -> tuple[Any, list[str]]:
        import sys

        argv = list(sys.argv[1:] if args is None else args)
        return super().parse_known_args(_recipe_argv(self, argv), namespace)


def _recipe_argv(parser: argparse.ArgumentParser, argv: list[str]) -> list[str]:
    """``argv`` with the options of its ``--recipe FILE`` (a TOML table) put in front; see _RecipeParser."""
    import sys
    from pathlib import Path

    longs = {o: a for a in parser._actions for o in a.option_strings if o.startswith("--")}

    def action_of(tok: str) -> argparse.Action | None:
        opt = tok.split("=", 1)[0]
        hits = [longs[opt]] if opt in longs else [a for o, a in longs.items() if o.startswith(opt)]
        return hits[0] if len({id(a) for a in hits}) == 1 else None

    end = argv.index("--") if "--" in argv else len(argv)
    given: set[int] = set()
    recipe = None
    for i, tok in enumerate(argv[:end]):
        act = action_of(tok) if tok.startswith("--") else None
        if act is not None:
            given.add(id(act))
            if act.dest == "recipe":
                recipe = tok.split("=", 1)[1] if "=" in tok else (argv[i + 1] if i + 1 < end else None)
    if recipe is None:
        return argv
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - Python 3.10
        import tomli as tomllib
    path = Path(recipe)
    try:
        table = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        parser.error(f"--recipe {recipe}: cannot read it ({exc.strerror or exc})")
    except tomllib.TOMLDecodeError as exc:
        parser.error(f"--recipe {recipe}: not valid TOML ({exc})")
    for group in parser._mutually_exclusive_groups:
        if any(id(a) in given for a in group._group_actions):
            given.update(id(a) for a in group._group_actions)
    front: list[str] = []
    for key, value in table.items():
        act = longs.get(f"--{key}")
        if act is None or act.dest in ("help", "recipe"):
            known = ", ".join(sorted(o[2:] for o in longs if o not in ("--help", "--recipe")))
            parser.error(
                f"--recipe {recipe}: unknown key {key!r} (the keys are {parser.prog}'s options: {known})"
            )
        if id(act) in given:
            continue
        if act.nargs == 0:  # a flag (store_true)
            if not isinstance(value, bool):
                parser.error(f"--recipe {recipe}: {key} must be true or false, not {value!r}")
            front += [f"--{key}"] if value else []
            continue
        if isinstance(value, bool) or not isinstance(value, (str, int, float)):
            parser.error(f"--recipe {recipe}: {key} must be a string or a number, not {value!r}")
        if isinstance(value, str) and act.metavar in ("CKPT", "DIR") and not Path(value).is_absolute():
            value = str(path.parent / value)
        front += [f"--{key}", str(value)]
    return front + argv


def _train(args: argparse.Namespace) -> int:
    import sys
    from pathlib import Path

    import numpy as np

    from hoov_edge.data.dataset import DatasetError, mount_fusion, training_windows
    from hoov_edge.model.checkpoint import CheckpointError
    from hoov_edge.model.train import TrainConfig, train
    from hoov_edge.models import resolve_checkpoint

    try:
        if (args.steps is not None and args.steps < 1) or (args.minutes is not None and args.minutes <= 0):
            raise ValueError("--steps must be >= 1 and --minutes > 0")
        extra: dict = {}
        fusion = mount_fusion(args.mount) if args.windows is None else None
        if args.windows is not None:
            from hoov_edge.data.dataset import load_window_dir, split_indices

            ws, summary = load_window_dir(args.windows)
            idx = split_indices(ws)
            full = np.array([d.get("fov") == "full" for d in ws.info], bool)
            tr = ws.subset(idx["train"])
            va = ws.subset(np.intersect1d(idx["val"], np.flatnonzero(full)))
            srcs = sorted({d.get("source") for d in ws.info})
            extra = {"windows_dir": args.windows, **summary}
        else:
            srcs = _sources(args)
            cache = args.cache
            if cache is None and args.data is not None:
                cache = str(Path(args.data) / ".hoov-cache")
            tr, va = training_windows(
                srcs,
                fusion=fusion,
                cache_dir=cache,
                workers=args.workers,
                n_aug=args.fov_aug,
                progress=_progress("fusing"),
                cache_only=args.cache_only,
            )
        val_extra = None
        if args.val_data is not None:
            from hoov_edge.data.dataset import build_windows, find_sessions

            vsrcs = find_sessions(args.val_data)
            val_extra = build_windows(
                vsrcs,
                lambda s: [None],
                fusion=fusion,
                cache_dir=args.cache or str(Path(args.val_data) / ".hoov-cache"),
                progress=_progress("fusing --val-data"),
            )
            if len(val_extra) == 0:
                raise DatasetError(f"--val-data {args.val_data}: no out-of-view interval in its recordings")
        if len(tr) == 0:
            raise DatasetError(
                "no training windows: the train split has no out-of-view interval (recordings: import them "
                "with --split train, and one with --split val to validate)"
            )
        cfg = TrainConfig(
            model=args.config,
            variant=args.variant,
            seed=args.seed,
            steps=args.steps,
            minutes=args.minutes,
            lr=args.lr,
            batch_tokens=args.batch_tokens,
            max_tokens=args.max_tokens,
            warmup_steps=args.warmup,
            distill_weight=args.distill_weight,
            detach_every=args.detach_every,
            val_every_s=args.val_every,
            val_every_steps=args.val_every_steps,
            device=args.device,
            threads=args.threads,
            progress=not args.no_progress,
            kinematic_prior=args.kinematic_prior,
            forearm_m=args.forearm,
            keep_best=args.keep_best,
            ema=args.ema,
            rmt_segment=args.rmt_segment,
            rmt_memory=args.rmt_memory,
        )
        prov = {
            **extra,
            "data": args.windows or args.data or f"simulate {args.simulate} seed {args.sim_seed}",
            "sessions": len(srcs),
            "train_windows_not_cached": int(tr.stats.get("not_cached", 0)),
            "fov_augmentation": f"full + {args.fov_aug} x uniform 40-120 deg per training session",
            "split": "train/val/test by body id (hoov_edge.data.splits), or a recording's own meta split",
        }
        res = train(
            cfg,
            tr,
            va,
            args.out,
            init_from=str(resolve_checkpoint(args.init_from)) if args.init_from else None,
            distill=str(resolve_checkpoint(args.distill)) if args.distill else None,
            resume=args.resume,
            provenance=prov,
            ddp=True if args.ddp else None,
            val_extra=val_extra,
        )
    except (DatasetError, CheckpointError, ValueError, FileNotFoundError, RuntimeError) as exc:
        print(f"train: {exc}", file=sys.stderr)
        return 2
    print(f"train: {res.steps} steps in {res.seconds / 60:.1f} min -> {args.out}")
    if res.history:
        last = res.history[-1]
        if "val_pos_cm" in last:
            print(
                f"train: validation position error {last['val_pos_cm']:.2f} cm, "
                f"rotation {last['val_rot_deg']:.2f} deg"
            )
    return 0


# --------------------------------------------------------------------------------------------- evaluate
def _recordings(args: argparse.Namespace) -> bool:
    """Whether --data holds any session that is not simulated (read from the metadata only)."""
    if getattr(args, "data", None) is None:
        return False
    from hoov_edge.data.dataset import DatasetError, find_sessions
    from hoov_edge.data.session import SessionFormatError, read_meta

    try:
        srcs = find_sessions(args.data)
    except DatasetError:
        return False
    for s in srcs:
        try:
            if read_meta(s.path).get("source") != "sim":
                return True
        except (SessionFormatError, OSError):
            continue
    return False


def _user_of(src: Any) -> str | None:
    from hoov_edge.data.session import SessionFormatError, read_meta
    from hoov_edge.data.splits import body_id_of

    try:
        return body_id_of(read_meta(src.path))
    except (SessionFormatError, OSError, ValueError, AttributeError):
        return None


def _reasons(srcs: list, fov: str, fusion: FusionChoice, cache: str | None, rate_policy: str) -> list[str]:
    """Why each source gave no window at ``fov`` (one line per file)."""
    from hoov_edge.data.dataset import build_windows

    out = []
    for src in srcs:
        ws = build_windows([src], [fov], fusion=fusion, cache_dir=cache, rate_policy=rate_policy)
        errs = getattr(build_windows, "last_errors", [])
        st = ws.stats
        if errs:
            out.append(errs[0])
        elif len(ws):
            continue
        elif st.get("segments", 0) == 0:
            out.append(f"{src.name}: no hand-off (no tracked -> untracked transition after a head pose)")
        else:
            out.append(
                f"{src.name}: {st.get('segments', 0)} out-of-view intervals, {st.get('skipped_short', 0)} "
                f"shorter than 8 IMU samples, {st.get('skipped_nonfinite', 0)} with non-finite features or "
                "ground truth"
            )
    return out or ["every file has windows at another FOV only"]


def _register_evaluate(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "evaluate",
        help="the paper's metrics for checkpoints / ONNX exports and the baselines",
        description=(
            "Wrist position mean / median / within-user std (cm), rotation error (deg), the error at GRAB / "
            "DROP / COMPOUND events and per out-of-view duration, per tracking FOV, for checkpoints or ONNX "
            "models next to the hold-last, kinematic and double-integration baselines."
        ),
    )
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--checkpoint", nargs="+", metavar="CKPT", help="one or more checkpoints")
    what.add_argument(
        "--onnx", nargs="+", metavar="DIR", help="exported model dirs (init+step, or full.onnx)"
    )
    what.add_argument("--baselines-only", action="store_true", help="score only the baselines")
    _add_data_args(p, windows=True)
    p.add_argument(
        "--split",
        choices=("test", "val", "train", "all"),
        default=None,
        help="sessions to score by body split (default: test for --data, all for --simulate)",
    )
    p.add_argument(
        "--fov",
        default=None,
        help="comma list: simulator FOVs (full, 120, 90, degrees), 'recorded' (the sessions' own tracked "
        "stream) and/or 'imposed[:SEED]' (an imposed out-of-view schedule); default full,120,90 for "
        "simulated sessions, recorded for recordings",
    )
    p.add_argument(
        "--user", action="append", default=None, help="score only sessions of this user (repeatable)"
    )
    p.add_argument(
        "--mount",
        default=None,
        help="known wrist -> sensor mount: box, forearm, w,x,y,z or recorded (each recording's stated mount)",
    )
    p.add_argument(
        "--rate-policy",
        choices=("resample", "error"),
        default="resample",
        help="an IMU more than 2.5 %% off 427 Hz: resample it (default) or refuse the file",
    )
    p.add_argument("--graph", choices=("step", "full"), default="step", help="--onnx: which graph to run")
    p.add_argument("--no-baselines", action="store_true")
    p.add_argument("--max-windows", type=int, default=None, help="score at most N intervals per FOV")
    p.add_argument("--json", action="store_true", help="print the report as JSON instead of the table")
    p.add_argument(
        "--guard",
        action="append",
        default=None,
        metavar="SPEC",
        help="also score each model behind a hand-off guard: clamp:GAIN,FLOOR or energy:E0 (repeatable)",
    )
    p.add_argument(
        "--handoff-filter",
        choices=("on", "off", "both"),
        default="on",
        help="score each model behind the hand-off filter as the runtime publishes it (on, default), "
        "its raw output (off), or both",
    )
    p.add_argument(
        "--ablate",
        action="append",
        default=None,
        metavar="SPEC",
        help="also score each model with inputs changed: GROUP:zero or GROUP:freeze (the hand-off value), "
        "GROUP one of acc, gyro, head_pos, head_rot, wrist_rot; comma-joined, repeatable",
    )
    p.add_argument(
        "--guard-sweep",
        action="store_true",
        help="score the guard grid for each model on the first FOV, print the choice rule's pick (JSON)",
    )
    p.add_argument(
        "--group",
        action="append",
        default=None,
        metavar="NAME=U1,U2",
        help="--per-user: also a pooled row over these users (repeatable)",
    )
    p.add_argument(
        "--per-user",
        action="store_true",
        help="also print per user (trial): mean error and the first second after hand-off",
    )
    p.add_argument("--report", metavar="PATH", help="also write the JSON report to PATH")
    p.add_argument("--plot", metavar="PNG", help="error vs time since hand-off figure (first FOV)")
    p.add_argument("--device", default="cpu")
    p.add_argument("--threads", type=int, default=None)
    p.set_defaults(func=_evaluate)


def _evaluate(args: argparse.Namespace) -> int:
    import json
    import sys
    from pathlib import Path

    from hoov_edge.data.dataset import DatasetError, build_windows, source_split
    from hoov_edge.evaluate.baselines import all_baselines
    from hoov_edge.evaluate.runner import evaluate, format_table

    try:
        from hoov_edge.data.dataset import check_fov

        fov_text = args.fov
        if fov_text is None:
            fov_text = "full,120,90" if (args.simulate is not None or not _recordings(args)) else "recorded"
        fovs = [f.strip() for f in fov_text.split(",") if f.strip()]
        if not fovs:
            raise ValueError("--fov needs at least one FOV")
        for f in fovs:
            check_fov(f)
        from hoov_edge.data.dataset import mount_fusion

        fusion = mount_fusion(args.mount)
        predictors: dict = {}
        if args.checkpoint:
            import torch

            from hoov_edge.evaluate.runner import TorchPredictor
            from hoov_edge.model.checkpoint import load_checkpoint

            if args.threads:
                torch.set_num_threads(args.threads)
            from hoov_edge.models import resolve_checkpoint

            for c in args.checkpoint:
                net, meta = load_checkpoint(resolve_checkpoint(c))
                name = f"{Path(c).stem} ({meta['variant']})"
                predictors[name] = TorchPredictor(net.to(args.device), name=name, device=args.device)
        elif args.onnx:
            from hoov_edge.evaluate.runner import OnnxFullPredictor, OnnxStepPredictor

            for d in args.onnx:
                name = f"{Path(d).name} (onnx {args.graph})"
                predictors[name] = (
                    OnnxFullPredictor(d, name) if args.graph == "full" else OnnxStepPredictor(d, name)
                )
        from hoov_edge.fusion.handoff_filter import HandoffFilterConfig

        hf_config = HandoffFilterConfig() if args.handoff_filter != "off" else None
        if hf_config is not None:
            from hoov_edge.evaluate.runner import Filtered

            raw = dict(predictors)
            if args.handoff_filter == "on":
                predictors.clear()
            for name, pred in raw.items():
                label = name if args.handoff_filter == "on" else f"{name} + filter"
                fp = Filtered(pred, hf_config, name=label)
                predictors[fp.name] = fp
        models = dict(predictors)
        if args.guard:
            from hoov_edge.evaluate.guard import HandoffGuard

            for spec in args.guard:
                for name, pred in models.items():
                    gd = HandoffGuard(pred, spec, name=f"{name} + guard {spec}")
                    predictors[gd.name] = gd
        if args.ablate:
            from hoov_edge.evaluate.ablate import InputAblation

            if not models:
                raise ValueError("--ablate needs --checkpoint or --onnx")

            for spec in args.ablate:
                for pred in models.values():
                    ab = InputAblation(pred, spec)
                    predictors[ab.name] = ab
        baselines = {} if args.no_baselines else all_baselines()
        predictors.update(baselines)
        if not predictors:
            raise ValueError("nothing to evaluate (--no-baselines without a model)")
        split = args.split or ("all" if args.simulate is not None else "test")
        sets = {}
        if args.windows is not None:
            import numpy as np

            from hoov_edge.data.dataset import load_window_dir, split_indices

            allw, _ = load_window_dir(args.windows)
            sel = np.arange(len(allw)) if split == "all" else split_indices(allw)[split]
            if args.user:
                sel = np.array([i for i in sel if str(allw.info[int(i)].get("body")) in args.user], np.int64)
            fov_of = np.array([str(d.get("fov")) for d in allw.info])
            if args.fov is None:  # the FOVs the window files hold (a recording's: 'recorded')
                have = set(fov_of[sel].tolist())
                fovs = [f for f in ("full", "120", "90", "recorded") if f in have]
                fovs += sorted(have - set(fovs))
                if not fovs:
                    raise DatasetError(f"no window of the {split!r} split in {args.windows}")
            for fov in fovs:
                idx = sel[fov_of[sel] == fov]
                if len(idx) == 0:
                    raise DatasetError(f"no window of the {split!r} split at FOV {fov} in {args.windows}")
                sets[fov] = allw.subset(idx)
            n_sessions = len({d.get("source") for i in sel for d in [allw.info[int(i)]]})
        else:
            srcs = _sources(args)
            if args.user:
                srcs = [s for s in srcs if _user_of(s) in args.user]
                if not srcs:
                    raise DatasetError(f"no session of user(s) {', '.join(args.user)} in the data")
            if split != "all":
                every = srcs
                srcs = [s for s in srcs if source_split(s) == split]
                if not srcs:
                    listing = "; ".join(f"{s.name}: {source_split(s)}" for s in every[:20])
                    raise DatasetError(
                        f"no session of the {split!r} split in the data ({listing}); "
                        "give --split all or import with --split"
                    )
            n_sessions = len(srcs)
            cache = args.cache
            if cache is None and args.data is not None:
                cache = str(Path(args.data) / ".hoov-cache")
            for fov in fovs:
                ws = build_windows(
                    srcs,
                    [fov],
                    fusion=fusion,
                    cache_dir=cache,
                    workers=args.workers,
                    progress=_progress(f"fusing {fov}"),
                    cache_only=args.cache_only,
                    rate_policy=args.rate_policy,
                )
                if len(ws) == 0:
                    reasons = _reasons(srcs, fov, fusion, cache, args.rate_policy)
                    raise DatasetError(f"no out-of-view interval at FOV {fov}: " + "; ".join(reasons))
                sets[fov] = ws
        if args.max_windows is not None:
            sets = {k: v.subset(range(min(len(v), args.max_windows))) for k, v in sets.items()}
        if args.guard_sweep:
            from hoov_edge.evaluate.guard import sweep

            if not models:
                raise ValueError("--guard-sweep needs --checkpoint or --onnx")
            first = sets[fovs[0]]
            out = {name: sweep(pred, first) for name, pred in models.items()}
            print(json.dumps({"fov": fovs[0], "windows": len(first), "sweeps": out}, indent=1))
            return 0
        report = evaluate(predictors, sets)
        report["data"] = {
            "source": args.windows or args.data or f"simulate {args.simulate} seed {args.sim_seed}",
            "split": split,
            "sessions": n_sessions,
        }
        if models:  # which outputs the models' rows score
            from dataclasses import asdict

            report["handoff_filter"] = {
                "mode": args.handoff_filter,
                "config": asdict(hf_config) if hf_config is not None else None,
            }
    except ImportError:
        raise
    except Exception as exc:  # every known failure becomes one clear line and exit code 2
        from hoov_edge.data.dataset import DatasetError as DE
        from hoov_edge.runtime.engine import ModelError

        known = (DE, ValueError, FileNotFoundError, ModelError)
        try:
            from hoov_edge.model.checkpoint import CheckpointError

            known = (*known, CheckpointError)
        except ImportError:
            pass
        if not isinstance(exc, known):
            raise
        print(f"evaluate: {exc}", file=sys.stderr)
        return 2
    if args.report:
        Path(args.report).parent.mkdir(parents=True, exist_ok=True)
        Path(args.report).write_text(json.dumps(report, indent=1, allow_nan=False))
    if args.plot:
        from hoov_edge.evaluate.plots import plot_error_vs_time

        names = [n for n in report["fovs"][fovs[0]]["curves"] if n not in ("double-integration",)]
        plot_error_vs_time(report, args.plot, fov=fovs[0], predictors=names, t_max=20.0)
    if args.json:
        print(json.dumps(report, allow_nan=False))
    else:
        print(format_table(report, list(baselines)))
        if args.per_user:
            from hoov_edge.evaluate.runner import format_per_user

            groups = {}
            for g in args.group or []:
                name, _, members = g.partition("=")
                groups[name] = [m.strip() for m in members.split(",") if m.strip()]
            print(format_per_user(report, groups))
    return 0
