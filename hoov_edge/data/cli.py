"""``hoov-edge import``: recordings with their own ground truth -> session files (numpy only)."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from hoov_edge.data.importers.core import Block
    from hoov_edge.evaluate.runner import Predictor
    from hoov_edge.fusion.acccal import AccCorrection
    from hoov_edge.fusion.gyrocal import Matrix3

FORMAT_HELP = """formats:
  csv DIR        the documented layout: DIR/imu.csv [gt.csv head.csv hand.csv] (docs/session-format.md)
  broad FILE     a BROAD trial (.npz as in data/broad/, or BROAD's .mat; .mat needs scipy)
  mocap-csv FILE an OptiTrack Motive rigid-body CSV export (--rigid-body NAME) + --imu imu.csv
  c3d FILE       a C3D marker file (--markers O,X,P: origin, x-axis, plane markers) + --imu imu.csv
"""


def _floats(text: str, n: int) -> tuple[float, ...]:
    try:
        v = tuple(float(x) for x in text.split(","))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: need {n} comma-separated numbers") from exc
    if len(v) != n:
        raise argparse.ArgumentTypeError(f"{text!r}: need {n} comma-separated numbers")
    return v


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser(
        "import",
        help="import a recording with its own ground truth (CSV, BROAD, Motive CSV, C3D) as a session",
        description="Writes a session file (.mcap) from a recording: IMU resampled to 427 Hz, clock aligned "
        "by cross-correlation of angular rate, frames converted to the y-up world, ground truth at the IMU "
        "samples; a synthetic headset with an imposed out-of-view schedule where the recording has none.",
        epilog=FORMAT_HELP,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("format", choices=("csv", "broad", "mocap-csv", "c3d"))
    p.add_argument("input", help="the recording (folder for csv, file otherwise)")
    p.add_argument("-o", "--out", required=True, help="output session file (.mcap)")
    p.add_argument("--user", help="user id: the session's split key (default: the input's name)")
    p.add_argument("--split", choices=("train", "val", "test"), default="test", help="split (default test)")
    p.add_argument("--imu", metavar="CSV", help="mocap-csv / c3d: the IMU in the imu.csv layout")
    p.add_argument("--rigid-body", help="mocap-csv: the rigid body's name")
    p.add_argument("--markers", help="c3d: three marker labels O,X,P")
    p.add_argument(
        "--world", choices=("yup", "zup"), default=None, help="input world frame (per-format default)"
    )
    p.add_argument("--length-unit", choices=("m", "cm", "mm"), default=None, help="positions (default m)")
    p.add_argument("--time-unit", choices=("s", "ms", "us", "ns"), default="s", help="csv timestamps")
    p.add_argument("--acc-unit", choices=("m/s2", "g"), default="m/s2")
    p.add_argument("--gyro-unit", choices=("rad/s", "deg/s"), default="rad/s")
    p.add_argument(
        "--mount", default=None, help="wrist -> sensor mount: box, forearm or w,x,y,z (broad default forearm)"
    )
    p.add_argument(
        "--gt-frame", choices=("sensor", "wrist"), default="sensor", help="whose rotation the gt is"
    )
    p.add_argument(
        "--align",
        default=None,
        help="clock: auto (cross-correlation), check (estimate only), none, or seconds",
    )
    p.add_argument(
        "--gt-offset", type=float, default=0.0, help="seconds added to gt times (gt vs headset clock)"
    )
    p.add_argument("--max-lag", type=float, default=2.0, help="clock alignment search range, s (default 2)")
    p.add_argument(
        "--headset", choices=("auto", "recorded", "synthetic", "none"), default="auto", help="headset streams"
    )
    p.add_argument(
        "--head-offset",
        type=lambda s: _floats(s, 3),
        default=(0.0, 0.35, 0.45),
        metavar="RIGHT,UP,BEHIND",
        help="synthetic headset: m from the mean hand position (default 0,0.35,0.45)",
    )
    p.add_argument(
        "--head-facing",
        choices=("forearm", "world"),
        default="forearm",
        help="synthetic headset: BEHIND runs along the recording's mean forearm direction (wrist +y, "
        "towards the body; default) or along world +z",
    )
    p.add_argument(
        "--hand-latency",
        type=float,
        default=0.0,
        metavar="S",
        help="synthetic headset: each frame reports the ground-truth wrist pose this many seconds earlier "
        "(default 0: ideal; the simulator's headset: 0.02-0.045)",
    )
    p.add_argument(
        "--hand-noise",
        type=lambda s: _floats(s, 2),
        default=(0.0, 0.0),
        metavar="POS_M,ROT_DEG",
        help="synthetic headset: white noise on the reported wrist pose (default 0,0; the simulator's: "
        "0.003,1.5)",
    )
    p.add_argument("--schedule-seed", type=int, default=0, help="imposed out-of-view schedule and noise seed")
    p.add_argument(
        "--block-rows", type=int, default=1 << 16, help="rows read and written per block (memory bound)"
    )
    p.add_argument(
        "--imu-full-scale",
        metavar="G,DPS",
        help="the IMU's full scales, e.g. 16,2000: stated in the session, the fusion's clipping rails "
        "(default: none stated, the fusion assumes +-8 g / +-2000 dps)",
    )
    p.add_argument(
        "--gyro-calibration",
        type=Path,
        metavar="FILE",
        help="the IMU's gyro calibration (`hoov-edge gyro-calibrate`): stated in the session, the fusion "
        "reads the gyro through it",
    )
    p.add_argument(
        "--acc-calibration",
        type=Path,
        metavar="FILE",
        help="the IMU's accelerometer calibration (`hoov-edge acc-calibrate`): stated in the session, the "
        "fusion reads the accelerometer through it",
    )
    p.add_argument("--json", action="store_true", help="print the import report as JSON")
    p.add_argument(
        "--foxglove-rate", type=float, default=30.0, help="Hz of the Foxglove pose channels (0: none)"
    )
    p.set_defaults(func=_import)

    f = subparsers.add_parser(
        "foxglove",
        help="copy a session with Foxglove pose channels (head, wrists: tracked, truth, HOOV's prediction)",
        description="Writes a copy of a session (simulated, imported or recorded live) that also carries "
        "foxglove.FrameTransform / foxglove.PoseInFrame channels (JSON), so it opens in Foxglove's 3D panel; "
        "with --checkpoint or --onnx, HOOV's prediction over every recorded out-of-view interval too.",
    )
    f.add_argument("session", help="session file (.mcap)")
    f.add_argument("-o", "--out", required=True, help="output session file (.mcap)")
    what = f.add_mutually_exclusive_group()
    what.add_argument("--checkpoint", metavar="CKPT", help="a checkpoint for wrist_hoov (needs torch)")
    what.add_argument("--onnx", metavar="DIR", help="an exported model dir (init+step) for wrist_hoov")
    f.add_argument("--rate", type=float, default=30.0, help="poses per second per channel (default 30)")
    f.set_defaults(func=_foxglove)


def _foxglove(args: argparse.Namespace) -> int:
    from hoov_edge.data.dataset import DatasetError
    from hoov_edge.data.foxglove import write_foxglove_copy
    from hoov_edge.data.session import SessionFormatError, read_session

    try:
        if Path(args.out).resolve() == Path(args.session).resolve():
            raise ValueError("--out must differ from the input session")
        s = read_session(args.session)
        pred: Predictor | None = None
        if args.checkpoint:
            from hoov_edge.evaluate.runner import TorchPredictor
            from hoov_edge.model.checkpoint import load_checkpoint

            net, _ = load_checkpoint(args.checkpoint)
            pred = TorchPredictor(net)
        elif args.onnx:
            from hoov_edge.evaluate.runner import OnnxStepPredictor

            pred = OnnxStepPredictor(args.onnx)
        n = write_foxglove_copy(s, args.out, pred, args.rate)
    except (SessionFormatError, DatasetError, OSError, ValueError) as exc:
        print(f"foxglove: {exc}", file=sys.stderr)
        return 2
    print(f"foxglove: {args.out}: {n} Foxglove messages ({'with' if pred else 'without'} HOOV's prediction)")
    return 0


def _corrections(gyro: Path | None, acc: Path | None) -> tuple[Matrix3 | None, AccCorrection | None]:
    from hoov_edge.data.importers.core import ImportFailed
    from hoov_edge.fusion.pipeline import load_corrections

    try:
        return load_corrections(gyro, acc)
    except ValueError as exc:
        raise ImportFailed(str(exc)) from None


def _full_scale(text: str | None) -> tuple[float, float] | None:
    """``--imu-full-scale G,DPS`` -> (g, dps); ValueError for anything but two positive numbers."""
    if text is None:
        return None
    try:
        g_fs, dps = (float(v) for v in text.split(","))
    except ValueError:
        raise ValueError(f"--imu-full-scale wants G,DPS (e.g. 16,2000), got {text!r}") from None
    if not (math.isfinite(g_fs) and math.isfinite(dps) and g_fs > 0 and dps > 0):
        raise ValueError(f"--imu-full-scale wants two positive numbers, got {text!r}")
    return g_fs, dps


def _import(args: argparse.Namespace) -> int:
    from hoov_edge.data.importers.core import ImportFailed, ImportOptions, out_path, write_recording

    try:
        src = Path(args.input)
        if not src.exists():
            raise ImportFailed(f"{src}: no such file or folder")
        streams: dict[str, Iterator[Block]]
        meta: dict[str, object] = {}
        world, unit, mount, align = args.world, args.length_unit, args.mount, args.align
        if args.format == "csv":
            from hoov_edge.data.importers.csvlayout import csv_streams

            streams, _ = csv_streams(
                src,
                time_unit=args.time_unit,
                acc_unit=args.acc_unit,
                gyro_unit=args.gyro_unit,
                block_rows=args.block_rows,
            )
            meta = {"recording": {"format": "csv", "folder": src.name}}
        elif args.format == "broad":
            from hoov_edge.data.importers.broad import broad_streams

            streams, meta = broad_streams(src)
            world, mount, align = world or "zup", mount or "forearm", align or "check"
        else:
            from hoov_edge.data.importers.csvlayout import COLUMNS, CsvStream, _stream
            from hoov_edge.data.importers.frames import ACC_UNITS, GYRO_UNITS, TIME_UNITS

            if not args.imu:
                raise ImportFailed(f"{args.format} needs --imu imu.csv (the IMU in the csv layout)")
            import numpy as np

            cs = CsvStream(args.imu, COLUMNS["imu"], block_rows=args.block_rows)
            scales = np.array([ACC_UNITS[args.acc_unit]] * 3 + [GYRO_UNITS[args.gyro_unit]] * 3)
            imu = _stream(cs, TIME_UNITS[args.time_unit], scales)
            if args.format == "mocap-csv":
                from hoov_edge.data.importers.mocap import motive_stream

                if not args.rigid_body:
                    raise ImportFailed("mocap-csv needs --rigid-body NAME")
                gt, rec = motive_stream(src, args.rigid_body)
                world = world or "yup"
            else:
                from hoov_edge.data.importers.mocap import c3d_stream

                names = tuple(m.strip() for m in (args.markers or "").split(","))
                if len(names) != 3 or not all(names):
                    raise ImportFailed("c3d needs --markers O,X,P (three marker labels)")
                gt, rec = c3d_stream(src, names)
                world = world or "zup"
            unit = unit or rec["length_unit"]
            streams = {"imu": imu, "gt": gt}
            meta = {"recording": rec}
        gyro_c, acc_c = _corrections(args.gyro_calibration, args.acc_calibration)
        opts = ImportOptions(
            out=out_path(args.out),
            user=args.user or src.stem,
            split=args.split,
            world=world or "yup",
            length_unit=unit or "m",
            mount=mount,
            gt_frame=args.gt_frame,
            align=align or "auto",
            max_lag_s=args.max_lag,
            gt_offset_s=args.gt_offset,
            headset=args.headset,
            head_offset=tuple(args.head_offset),
            head_facing=args.head_facing,
            hand_latency_s=args.hand_latency,
            hand_noise=tuple(args.hand_noise),
            schedule_seed=args.schedule_seed,
            foxglove_rate=args.foxglove_rate,
            imu_full_scale=_full_scale(args.imu_full_scale),
            gyro_correction=gyro_c,
            acc_correction=acc_c,
        )
        if args.block_rows < 16:
            raise ImportFailed("--block-rows must be >= 16")
        rep = write_recording(streams, opts, meta, block_rows=args.block_rows)
    except (ImportFailed, OSError, ValueError) as exc:
        print(f"import: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(rep.to_json()) if args.json else rep.summary())
    return 1 if rep.stopped else 0
