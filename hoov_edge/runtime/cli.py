"""Subcommands ``run``, ``demo`` and ``record`` (the live runtime). No torch, no onnx anywhere."""

from __future__ import annotations

import argparse
import asyncio
import json
import signal
import sys
import time
from collections.abc import Callable
from contextlib import suppress
from pathlib import Path
from typing import TYPE_CHECKING

from hoov_edge.runtime import loop as event_loop

if TYPE_CHECKING:
    from hoov_edge.data.session import Session
    from hoov_edge.fusion.acccal import AccCorrection
    from hoov_edge.fusion.gyrocal import Matrix3
    from hoov_edge.headset.server import HeadsetServer
    from hoov_edge.runtime.engine import StepEngine
    from hoov_edge.runtime.pipeline import Pipeline, PipelineConfig
    from hoov_edge.runtime.recorder import Recorder
    from hoov_edge.transport.base import Transport

MODEL_HELP = "export directory or shipped model name (default: the shipped hoov-reference cpu-int8)"


def _add_source(p: argparse.ArgumentParser, replay: bool = True) -> None:
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--serial", metavar="PORT", help="USB CDC-ACM / UART wristband, e.g. /dev/ttyACM0")
    g.add_argument(
        "--ble",
        nargs="?",
        const="",
        metavar="NAME",
        help="BLE wristband (scan by NAME, or by the HOOV service)",
    )
    if replay:
        g.add_argument("--replay", metavar="FILE", help="replay a session file's wristband stream")
    g.add_argument(
        "--simulate", action="store_true", help="simulated wristband AND headset (a fresh session)"
    )
    g.add_argument("--firmware-sim", action="store_true", help="the firmware host simulator on a pty")
    p.add_argument(
        "--imu-full-scale",
        type=_full_scale,
        default=None,
        metavar="G,DPS",
        help="ask the band for these full scales (CONFIG), e.g. 16,2000 for fast throws; accel 2/4/8/16 g, "
        "gyro 125/250/500/1000/2000 dps (default: keep the band's, +-8 g / +-2000 dps on stock firmware)",
    )
    p.add_argument(
        "--gyro-calibration",
        type=Path,
        default=None,
        metavar="FILE",
        help="read the band's gyro through this calibration (`hoov-edge gyro-calibrate`; recorded in the "
        "session's meta). Default: none, or for --replay the one the session states",
    )
    p.add_argument(
        "--acc-calibration",
        type=Path,
        default=None,
        metavar="FILE",
        help="read the band's accelerometer through this calibration (`hoov-edge acc-calibrate`: offsets, "
        "scale; recorded in the session's meta). Default: none, or for --replay the one the session states",
    )
    p.add_argument(
        "--knock-shake",
        type=float,
        default=0.0,
        metavar="M_S2",
        help="--firmware-sim: FAKE coupling of the simulated band's actuator into its accelerometer "
        "(m/s^2 at 170 Hz while a knock plays), to watch HAPTIC_ACTIVE hold those samples back",
    )


def _full_scale(text: str) -> tuple[int, int]:
    """``G,DPS`` -> (g, dps), each one the wire's HELLO / CONFIG can carry (PROTOCOL.md)."""
    from hoov_edge.transport.codec import ACCEL_SENS_NG, GYRO_SENS_UDPS

    try:
        g_fs, dps = (int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"want G,DPS (e.g. 16,2000), got {text!r}") from None
    if g_fs not in ACCEL_SENS_NG or dps not in GYRO_SENS_UDPS:
        acc, gyr = "/".join(map(str, ACCEL_SENS_NG)), "/".join(map(str, GYRO_SENS_UDPS))
        raise argparse.ArgumentTypeError(f"accel +-{acc} g and gyro +-{gyr} dps, got {text!r}")
    return g_fs, dps


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    run = subparsers.add_parser("run", help="run the live tracker: wristband + headset WebSocket")
    run.add_argument(
        "--model",
        help=MODEL_HELP,
    )
    _add_source(run)
    _add_server(run)
    run.add_argument("--speed", type=float, default=1.0, help="--replay/--simulate: x real time (0 = max)")
    run.add_argument("--duration", type=float, default=60.0, help="--simulate: session length (s)")
    run.add_argument("--seed", type=int, default=0, help="--simulate: session seed")
    run.add_argument("--quiet", action="store_true", help="no status line")
    run.add_argument(
        "--pinch-mode",
        choices=("transient", "gated", "reference"),
        default=None,
        help="pinch detector (default transient; gated for a wristband below 200 Hz: docs/fusion.md)",
    )
    _add_handoff_filter(run)
    run.set_defaults(func=_cmd_run)

    rec = subparsers.add_parser("record", help="record raw wristband + headset streams to a session file")
    rec.add_argument("--out", required=True, help="session file to write (.mcap)")
    _add_source(rec, replay=False)
    _add_server(rec, view=False)
    rec.add_argument("--duration", type=float, default=0.0, help="stop after this many seconds (0 = Ctrl-C)")
    rec.add_argument("--seed", type=int, default=0, help="--simulate: session seed")
    rec.set_defaults(func=_cmd_record)

    demo = subparsers.add_parser("demo", help="one command: a simulated session through the whole runtime")
    demo.add_argument(
        "--model",
        help=MODEL_HELP,
    )
    demo.add_argument("--duration", type=float, default=60.0, help="session length in seconds (default 60)")
    demo.add_argument("--seed", type=int, default=2023)
    demo.add_argument("--json", action="store_true", help="print the scores as JSON")
    demo.add_argument(
        "--view",
        action="store_true",
        help="replay in real time and open the 3D viewer (head, tracked/predicted wrist, truth, error)",
    )
    demo.add_argument("--port", type=int, default=8765, help="--view: the viewer's port (default 8765)")
    demo.add_argument("--no-browser", action="store_true", help="--view: print the URL, do not open it")
    _add_handoff_filter(demo)
    demo.set_defaults(func=_cmd_demo)


def _add_handoff_filter(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--handoff-filter",
        choices=("on", "off"),
        default="on",
        help="out of view, publish the model's position fused with the IMU's double integration (on, "
        "default) or the raw model output (off): docs/runtime.md",
    )


# ----------------------------------------------------------------------------------------------- helpers
def _add_server(p: argparse.ArgumentParser, view: bool = True) -> None:
    p.add_argument(
        "--host",
        default="127.0.0.1",
        help="bind address of the headset server (default loopback; any other, e.g. 0.0.0.0 for a headset "
        "on Wi-Fi, serves https/wss only, with a self-signed certificate made on first run)",
    )
    p.add_argument("--port", type=int, default=8765, help="headset server port (default 8765)")
    p.add_argument("--token", default=None, help="pairing token (default: a fresh random one, printed)")
    p.add_argument("--tls-cert", default=None, help="PEM certificate instead of the self-signed one")
    p.add_argument("--tls-key", default=None, help="PEM private key of --tls-cert")
    p.add_argument(
        "--tls", action="store_true", help="https/wss on loopback too (off loopback it is always on)"
    )
    if view:
        p.add_argument("--view", action="store_true", help="open the 3D viewer page in a browser")


def _loopback(host: str) -> bool:
    return host in ("127.0.0.1", "::1", "localhost")


def make_server(args: argparse.Namespace, say: Callable[[str], None] | None = None) -> HeadsetServer:
    """The headset server the CLI flags ask for: loopback plain http/ws, anything else TLS only."""
    from hoov_edge.headset.server import HeadsetServer, local_hostnames
    from hoov_edge.headset.tls import TlsError, ensure_certificate, fingerprint, server_context

    host = getattr(args, "host", "127.0.0.1")
    ctx = None
    cert_file: Path | None = None
    if not _loopback(host) or getattr(args, "tls", False) or getattr(args, "tls_cert", None):
        try:
            if args.tls_cert:
                if not args.tls_key:
                    raise SystemExit("error: --tls-cert needs --tls-key")
                cert, key = Path(args.tls_cert), Path(args.tls_key)
                made = False
            else:
                names = [n for n in local_hostnames(host)]
                cert, key, made = ensure_certificate(names)
            ctx = server_context(cert, key)
            cert_file = cert
        except TlsError as exc:
            raise SystemExit(f"error: {exc}") from None
        if say is not None:
            say(f"TLS certificate {cert}{' (made now)' if made else ''}")
            say(f"  SHA-256 fingerprint {fingerprint(cert)}")
    server = HeadsetServer(host=host, port=args.port, token=getattr(args, "token", None), ssl_context=ctx)
    server.cert_file = cert_file if ctx is not None else None
    return server


def _print_urls(server: HeadsetServer) -> None:
    print(f"headset page / 3D viewer: {server.page_url}", file=sys.stderr)
    print(f"headset WebSocket (token in the URL): {server.url}", file=sys.stderr)
    if server.ssl_context is None:
        print(
            f"  on a Quest over USB: adb reverse tcp:{server.port} tcp:{server.port}, then open the page URL "
            "in the headset's browser",
            file=sys.stderr,
        )


def load_engine(model: str | None, note: Callable[[str], None] | None = None) -> StepEngine:
    """``--model`` -> a ready engine (:func:`hoov_edge.runtime.live.load_engine`), or a clear exit."""
    from hoov_edge.runtime.engine import ModelError
    from hoov_edge.runtime.live import load_engine as load

    try:
        engine = load(model)
    except (FileNotFoundError, ModelError) as exc:
        raise SystemExit(f"error: {exc}") from None
    if note is not None and model is None:
        d = engine.step_path.parent
        note(f"model: the shipped {d.parent.name} ({d.name}) export")
    return engine


def _transport(args: argparse.Namespace) -> tuple[Transport, Session | None, Callable[[], object] | None]:
    """-> (transport, session for a built-in headset client or None, cleanup)."""
    from hoov_edge.transport.replay import ReplayTransport

    speed = None if getattr(args, "speed", 1.0) <= 0 else getattr(args, "speed", 1.0)
    if args.knock_shake and not args.firmware_sim:
        raise SystemExit("--knock-shake needs --firmware-sim (it shakes the simulated band only)")
    if args.serial:
        from hoov_edge.transport.serial import SerialTransport

        return SerialTransport(args.serial), None, None
    if args.ble is not None:
        from hoov_edge.transport.ble import BleTransport

        return BleTransport(name=args.ble or None), None, None
    if getattr(args, "replay", None):
        try:
            tr = ReplayTransport(args.replay, speed=speed)
        except (OSError, ValueError) as exc:  # (SessionFormatError is a ValueError)
            raise SystemExit(f"error: cannot replay {args.replay}: {exc}") from None
        return tr, None, None
    if args.firmware_sim:
        from hoov_edge.transport.simulator import FirmwareSimulator

        try:
            sim = FirmwareSimulator(knock_shake=args.knock_shake)
        except ValueError as exc:
            raise SystemExit(str(exc)) from None
        port = sim.start()
        print(f"firmware simulator on {port}", file=sys.stderr)
        return sim.transport(), None, sim.stop
    from hoov_edge.sim.generator import SimConfig, simulate_session

    session = simulate_session(args.seed, SimConfig(duration=args.duration))
    return ReplayTransport(session, speed=speed), session, None


def _status_line(p: Pipeline) -> None:
    st = p.status()
    lat = p.stats.step_latency_s
    import numpy as np

    p99 = float(np.percentile(np.asarray(lat), 99)) * 1e3 if lat else 0.0
    sys.stderr.write(
        f"\r{st.state:<11} rate {st.rate_hz:6.1f} Hz  loss {100 * st.loss:5.2f} %  "
        f"step {st.latency_ms:5.2f} ms (p99 {p99:5.2f})  poses {p.stats.poses_out:7d}  "
        f"pinches {p.stats.pinches:4d}  clients {st.clients}  "
    )
    sys.stderr.flush()


async def _run_live(
    args: argparse.Namespace, engine: StepEngine | None, recorder: Recorder | None = None
) -> int:
    from hoov_edge.headset.client import HeadsetClient, frames_from_session
    from hoov_edge.runtime.engine import ModelMismatchError
    from hoov_edge.runtime.live import Runtime

    correction, acc_correction = _corrections(args)
    transport, session, cleanup = _transport(args)
    server = make_server(args, say=lambda m: print(m, file=sys.stderr))
    rt = Runtime(
        transport,
        engine if engine is not None else False,
        server=server,
        recorder=recorder,
        config=pipeline_config(
            getattr(args, "pinch_mode", None),
            getattr(args, "imu_full_scale", None),
            correction,
            acc_correction,
            handoff_filter=getattr(args, "handoff_filter", "on") == "on",
        ),
    )
    try:
        await rt.start()
    except OSError as exc:
        raise SystemExit(f"error: cannot listen on {args.host}:{args.port}: {exc}") from None
    _print_urls(server)
    print(f"wristband: {transport.describe()}", file=sys.stderr)
    if getattr(args, "view", False):
        import webbrowser

        webbrowser.open(server.page_url)
    from hoov_edge.fusion import native as fusion_native
    from hoov_edge.transport.codec import native_decoder_status

    print(f"fusion kernels: {fusion_native.status()}", file=sys.stderr)
    print(f"wire decoder (serial and BLE): {native_decoder_status()}", file=sys.stderr)
    print(f"event loop: {event_loop.loop_name()}", file=sys.stderr)
    loop = asyncio.get_running_loop()
    for sig in (signal.SIGINT, signal.SIGTERM):
        with suppress(NotImplementedError, RuntimeError):
            loop.add_signal_handler(sig, rt.stop)
    duration = getattr(args, "duration", 0.0) if recorder is not None else 0.0
    if duration:
        loop.call_later(duration, rt.stop)
    pipe = rt.pipeline
    client_task = None
    if session is not None:  # --simulate: the simulated headset is the example client
        ctx = None
        if server.ssl_context is not None:  # trust the runtime's own certificate
            import ssl

            ctx = ssl.create_default_context(cafile=str(server.cert_file))
        client = HeadsetClient(server.url, name="simulated headset", clock="stream", keep=False, ssl=ctx)
        await client.connect()
        while pipe._primary is None:
            await asyncio.sleep(0.01)
        speed = None if getattr(args, "speed", 1.0) <= 0 else getattr(args, "speed", 1.0)
        client_task = asyncio.create_task(client.replay(frames_from_session(session), speed=speed))
    try:
        await rt.run(on_status=None if getattr(args, "quiet", False) else _status_line)
    except ModelMismatchError as exc:
        print(f"\nerror: {exc}", file=sys.stderr)
        return 2
    finally:
        if client_task is not None:
            client_task.cancel()
            with suppress(asyncio.CancelledError, Exception):
                await client_task
        if cleanup is not None:
            cleanup()
    print(
        f"\n{pipe.stats.imu_samples} IMU samples, {pipe.health.lost_samples} lost, "
        f"{pipe.stats.poses_out} poses, "
        f"{pipe.stats.pinches} pinches ({pipe.tracker.fusion.pinch.suppressed} held back while the band's "
        f"actuator ran), {pipe.tracker.stats.steps} model steps",
        file=sys.stderr,
    )
    link = pipe.link_counts()
    print(format_link_counts(link), file=sys.stderr)
    print(full_scale_line(pipe), file=sys.stderr)
    if recorder is not None:
        recorder.link(link)
    return 0


def full_scale_line(p: Pipeline) -> str:
    """The band's full scales at the end (the fusion's rails), and what became of ``--imu-full-scale``."""
    h = p.device_hello
    line = (
        "wristband full scale: unknown (no HELLO)"
        if h is None
        else (f"wristband full scale: +-{h.accel_fs_g} g / +-{h.gyro_fs_dps} dps")
    )
    want = p.config.imu_full_scale
    if want is not None and (h is None or (h.accel_fs_g, h.gyro_fs_dps) != tuple(want)):
        why = (
            "refused by the band"
            if p.stats.config_refused
            else f"{p.stats.configs_sent} CONFIG sent, not applied"
        )
        line += f" (asked for +-{want[0]} g / +-{want[1]} dps: {why})"
    if p.stats.samples_before_full_scale:
        line += (
            f"; {p.stats.samples_before_full_scale} samples dropped before the band had the scale asked for"
        )
    return line


def format_link_counts(c: dict[str, object]) -> str:
    """The wristband link's counters as one line (``Pipeline.link_counts``)."""
    errs = c["decode_errors"]
    rejected = ", ".join(f"{k} {v}" for k, v in errs.items()) if isinstance(errs, dict) and errs else "none"
    return (
        f"wristband link: {c['lost_samples']} samples lost in {c['lost_frames']} missing frames, "
        f"{c['duplicates']} duplicate batches dropped, {c['restarts']} stream restarts, "
        f"{c['samples_before_hello']} samples dropped before the first HELLO ({c['hello_requests']} HELLO "
        f"requests), frames rejected: {rejected}, {c['queue_drops']} queue drops, "
        f"{c['disconnects']} disconnects"
    )


# ---------------------------------------------------------------------------------------------- commands
def pipeline_config(
    pinch_mode: str | None = None,
    imu_full_scale: tuple[int, int] | None = None,
    gyro_correction: Matrix3 | None = None,
    acc_correction: AccCorrection | None = None,
    handoff_filter: bool = True,
) -> PipelineConfig:
    """The runtime's configuration with the command line's pinch mode, full scales, gyro and
    accelerometer calibrations (None: the defaults) and the hand-off filter (off: the raw positions)."""
    from dataclasses import replace

    from hoov_edge.runtime.pipeline import PipelineConfig

    cfg = PipelineConfig(imu_full_scale=imu_full_scale)
    if pinch_mode is not None:
        fusion = cfg.tracker.fusion
        cfg.tracker.fusion = replace(fusion, pinch=replace(fusion.pinch, mode=pinch_mode))
    cfg.tracker.fusion = cfg.tracker.fusion.with_corrections(gyro_correction, acc_correction)
    if not handoff_filter:
        cfg.tracker.handoff_filter = None
    return cfg


def _corrections(args: argparse.Namespace) -> tuple[Matrix3 | None, AccCorrection | None]:
    """``--gyro-calibration FILE`` / ``--acc-calibration FILE`` read (one clear error for a damaged file)."""
    from hoov_edge.fusion.pipeline import load_corrections

    try:
        return load_corrections(
            getattr(args, "gyro_calibration", None), getattr(args, "acc_calibration", None)
        )
    except ValueError as exc:
        raise SystemExit(f"error: {exc}") from None


def _cmd_run(args: argparse.Namespace) -> int:
    engine = load_engine(args.model)
    return event_loop.run(_run_live(args, engine))


def _cmd_record(args: argparse.Namespace) -> int:
    from hoov_edge.runtime.recorder import Recorder

    rec = Recorder(args.out)
    try:
        rc = event_loop.run(_run_live(args, None, recorder=rec))
    finally:
        rec.close()
    print(
        f"recorded {rec.imu_rows} IMU samples, {rec.frame_rows} headset frames to {args.out}", file=sys.stderr
    )
    return rc


def _cmd_demo(args: argparse.Namespace) -> int:
    from hoov_edge.runtime.demo import replay_through_runtime, score_replay
    from hoov_edge.sim.generator import SimConfig, simulate_session

    t0 = time.monotonic()

    def say(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    engine = load_engine(args.model, note=say)
    say(f"[1/3] simulating a {args.duration:g} s session (seed {args.seed}) ...")
    session = simulate_session(args.seed, SimConfig(duration=args.duration))
    say("[2/3] replaying it through the runtime: transport -> fusion -> tracker -> onnxruntime -> WebSocket")

    def prog(frac: float) -> None:
        bar = int(30 * frac)
        sys.stderr.write(f"\r      [{'#' * bar}{'.' * (30 - bar)}] {100 * frac:5.1f} %")
        sys.stderr.flush()

    on_server = None
    speed: float | None = None
    if args.view:  # real time, on a fixed port, the viewer page opened first
        speed = 1.0

        async def on_server(server: HeadsetServer) -> None:
            say(f"      3D viewer: {server.page_url}")
            if not args.no_browser:
                import webbrowser

                webbrowser.open(server.page_url)
            for _ in range(150):  # up to 15 s for the viewer to connect, so it sees the whole replay
                if server.has_clients:
                    break
                await asyncio.sleep(0.1)

    cfg = pipeline_config(handoff_filter=args.handoff_filter == "on")
    cfg.keep_outputs = True  # the scores read the poses
    res = event_loop.run(
        replay_through_runtime(
            session,
            engine,
            speed=speed,
            progress=prog,
            port=args.port if args.view else 0,
            on_server=on_server,
            truth=args.view,
            config=cfg,
        )
    )
    sys.stderr.write("\n")
    say("[3/3] scoring against the simulation's ground truth")
    sc = score_replay(session, res)
    if args.json:
        print(json.dumps(sc.as_dict(), indent=2))
    else:
        print(
            f"tracking (HOOV poses while out of view, n={sc.hoov_poses}): wrist error mean "
            f"{sc.wrist_mae_cm:.1f} cm, median {sc.wrist_median_cm:.1f} cm"
        )
        print(
            "  by time out of view: " + ", ".join(f"{k} {v:.1f} cm" for k, v in sc.error_by_time_cm.items())
        )
        print(
            f"pinch: {sc.pinch_events} events for {sc.pinch_labels} labelled pinches: precision "
            f"{100 * sc.pinch_precision:.1f} %, recall {100 * sc.pinch_recall:.1f} %"
        )
        print(
            f"latency per model step: p50 {sc.step_latency_ms_p50:.3f} ms, "
            f"p99 {sc.step_latency_ms_p99:.3f} ms; per IMU sample p50 {sc.sample_latency_ms_p50:.3f} ms"
        )
        print(
            f"replay: {session.duration:.0f} s of data in {res.wall_s:.1f} s "
            f"({sc.replay_speed_x:.1f}x real time); headset client received {sc.ws_poses_received} poses, "
            f"{sc.ws_pinches_received} pinches"
        )
    say(f"done in {time.monotonic() - t0:.1f} s")
    return 0
