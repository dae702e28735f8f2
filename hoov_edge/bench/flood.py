"""Benchmark: the headset's frame-to-pose latency and the wristband's samples while a second client floods.

``python -m hoov_edge.bench.flood [--seconds 10] [--rate 10000] [--json]`` runs, one after the
other, each with a fresh live runtime on loopback (the wristband: the firmware host simulator on a
pseudo-terminal, or with ``--wristband feed`` a simulated session written into one in real time):

* ``baseline``: the headset alone (72 frames/s, hand tracked, on its own clock);
* ``flood``: the same while a second client, which holds the token, sends ``--rate`` binary frames
  a second (non-blocking writes in 2 ms bursts);
* ``flood, no limits``: the same with the per-client rate limits switched off (what they buy).

The headset and the flooder are separate processes (``--role``). Reported per run: the headset's
frame-to-pose latency (send -> the echoed ``pose``, both on this machine's monotonic clock) p50 / p99 /
max and frames without an echo; the wristband's samples received and lost (index gaps; the simulator's
own ring drops and FIFO overruns); the flood's messages written / taken by the server / dropped. Every
run is bounded: ``--seconds`` each, at most 600 s in all.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from hoov_edge.runtime.engine import StepEngine

FRAME_HZ = 72.0


# ------------------------------------------------------------------------------------ the client roles
def _role_headset(url: str, seconds: float) -> dict[str, object]:
    from websockets.sync.client import connect

    from hoov_edge.headset.protocol import Frame, Hello, encode, encode_frame_binary, make_pose

    sent: list[float] = []
    got: list[float] = []
    stop = threading.Event()
    head = make_pose([0.0, 1.6, 0.0], [1.0, 0.0, 0.0, 0.0])
    hand = make_pose([0.2, 1.2, -0.35], [1.0, 0.0, 0.0, 0.0])
    with connect(url, compression=None, proxy=None, open_timeout=5) as ws:
        ws.send(encode(Hello(client="floodbench headset", binary=True)))

        def reader() -> None:
            while not stop.is_set():
                try:
                    m = ws.recv(timeout=0.2)
                except TimeoutError:
                    continue
                except Exception:
                    return
                if isinstance(m, bytes) and len(m) == 100 and m[0] == 0xB2 and m[1] == 0:  # a headset pose
                    got.append(time.monotonic())

        th = threading.Thread(target=reader, daemon=True)
        th.start()
        t0 = time.monotonic()
        k = 0
        while True:
            due = t0 + k / FRAME_HZ
            if due - t0 > seconds:
                break
            time.sleep(max(0.0, due - time.monotonic()))
            now = time.monotonic()
            ws.send(encode_frame_binary(Frame(t=now, head=head, hand_tracked=True, hand=hand)))
            sent.append(now)
            k += 1
        time.sleep(0.5)
        stop.set()
        th.join(2.0)
    n = min(len(sent), len(got))
    lat = (np.asarray(got[:n]) - np.asarray(sent[:n])) * 1e3
    return {
        "frames": len(sent),
        "echoed": len(got),
        "p50_ms": float(np.percentile(lat, 50)) if n else float("nan"),
        "p99_ms": float(np.percentile(lat, 99)) if n else float("nan"),
        "max_ms": float(lat.max()) if n else float("nan"),
    }


def _open_raw(host: str, port: int, token: str) -> socket.socket | str:
    s = socket.create_connection((host, port), timeout=5)
    s.sendall(
        (
            f"GET /?token={token} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
            "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
            "Sec-WebSocket-Version: 13\r\n\r\n"
        ).encode()
    )
    head = b""
    while b"\r\n\r\n" not in head:
        part = s.recv(4096)
        if not part:
            break
        head += part
    if not head.startswith(b"HTTP/1.1 101"):
        s.close()
        return head.split(b"\r\n", 1)[0].decode(errors="replace")
    s.setblocking(False)
    return s


def _role_flood(host: str, port: int, token: str, rate: float, seconds: float) -> dict[str, object]:
    """Binary frames at ``rate`` a second; reconnects whenever the server closes it (a persistent flood)."""
    from websockets.frames import Frame as WsFrame
    from websockets.frames import Opcode

    from hoov_edge.headset.protocol import Frame, encode_frame_binary, make_pose

    pose = make_pose([0.0, 1.6, 0.0], [1.0, 0.0, 0.0, 0.0])
    msg = WsFrame(Opcode.BINARY, encode_frame_binary(Frame(t=1.0, head=pose, hand_tracked=False, hand=None)))
    one = msg.serialize(mask=True)
    burst_s = 0.002
    per_burst = max(1, round(rate * burst_s))
    chunk = one * per_burst
    written = attempted = connections = 0
    refused: list[str] = []
    s: socket.socket | None = None
    pending = b""
    t0 = time.monotonic()
    k = 0
    while time.monotonic() - t0 < seconds:
        due = t0 + k * burst_s
        time.sleep(max(0.0, due - time.monotonic()))
        k += 1
        attempted += per_burst
        if s is None:
            try:
                r = _open_raw(host, port, token)
            except OSError as exc:  # refused at once (the server's connection rate)
                r = type(exc).__name__
            if isinstance(r, str):
                refused.append(r)
                continue
            s, pending = r, b""
            connections += 1
        data = pending + chunk if len(pending) < 4 * len(chunk) else pending
        try:
            n = s.send(data)
        except BlockingIOError:
            n = 0
        except OSError:  # closed by the server: flood again on a new connection
            s.close()
            s = None
            continue
        pending = data[n:]
        written += n // len(one)
        try:  # read (and discard) what the server sends; b"" = closed
            while True:
                got = s.recv(65536)
                if not got:
                    s.close()
                    s = None
                    break
        except (BlockingIOError, OSError):
            pass
    if s is not None:
        s.close()
    return {
        "attempted": attempted,
        "written": written,
        "attempted_per_s": attempted / seconds,
        "connections": connections,
        "refused": len(refused),
    }


# -------------------------------------------------------------------------------------- one run
async def _one_run(
    name: str,
    engine: StepEngine | None,
    seconds: float,
    rate: float,
    limits: bool,
    wristband: str,
    session_path: str | None,
) -> dict[str, object]:
    from hoov_edge.headset.server import HeadsetServer, RateLimit
    from hoov_edge.runtime.pipeline import Pipeline, PipelineConfig
    from hoov_edge.transport.serial import SerialTransport

    kw: dict[str, Any] = {}
    if not limits:
        kw = {
            "rate_limit": RateLimit(1e12, 1e12, 1e15, 1e15),
            "stream_rate_limit": RateLimit(1e12, 1e12, 1e15, 1e15),
        }
    server = HeadsetServer(port=0, **kw)
    await server.start()
    sim = None
    feeder: subprocess.Popen[bytes] | None = None
    fds: tuple[int, int] | None = None
    if wristband == "sim":
        from hoov_edge.transport.simulator import FirmwareSimulator

        sim = FirmwareSimulator()
        transport = sim.transport()
    else:
        m, s = os.openpty()
        fds = (m, s)
        transport = SerialTransport(os.ttyname(s))
    pipe = Pipeline(transport, engine=engine, server=server, config=PipelineConfig())
    stop = asyncio.Event()
    run = asyncio.create_task(pipe.run(stop=stop))
    try:
        while not transport.stats.connected:
            await asyncio.sleep(0.01)
        if fds is not None:
            t0 = time.monotonic() + 0.3
            feeder = subprocess.Popen(
                [sys.executable, "-m", "hoov_edge.transport.ptyfeed", "--session", str(session_path),
                 "--fd", str(fds[0]), "--t0", f"{t0:.6f}"],
                pass_fds=(fds[0],),
            )  # fmt: skip
        for _ in range(300):
            if pipe.device_hello is not None:
                break
            await asyncio.sleep(0.01)
        await asyncio.sleep(0.5)
        here = [sys.executable, "-m", "hoov_edge.bench.flood"]
        hs = subprocess.Popen(
            [*here, "--role", "headset", "--url", server.url, "--seconds", f"{seconds}"],
            stdout=subprocess.PIPE,
        )
        fl = None
        if rate > 0:
            await asyncio.sleep(0.3)  # the headset holds the slot first
            fl = subprocess.Popen(
                [*here, "--role", "flood", "--port", str(server.port), "--token", server.token,
                 "--rate", f"{rate}", "--seconds", f"{seconds}"],
                stdout=subprocess.PIPE,
            )  # fmt: skip
        samples0, lost0 = pipe.health.samples, pipe.health.lost_samples
        dev0 = dict(pipe.stats.device_status)
        rl0 = server.stats.rate_limited
        rx0 = server.stats.received
        cpu0, wall0 = time.process_time(), time.monotonic()
        out_h, _ = await asyncio.to_thread(hs.communicate, timeout=seconds + 60)
        out_f = b"{}"
        if fl is not None:
            out_f, _ = await asyncio.to_thread(fl.communicate, timeout=seconds + 60)
        dev1 = dict(pipe.stats.device_status)
        cpu = (time.process_time() - cpu0) / max(time.monotonic() - wall0, 1e-9)
        res: dict[str, object] = {
            "runtime_cpu_share": cpu,
            "run": name,
            "headset": json.loads(out_h.decode() or "{}"),
            "flood": json.loads(out_f.decode() or "{}"),
            "imu_samples": pipe.health.samples - samples0,
            "imu_lost": pipe.health.lost_samples - lost0,
            "device_ring_drops": int(dev1.get("ring_drops", 0)) - int(dev0.get("ring_drops", 0)),
            "device_fifo_overruns": int(dev1.get("fifo_overruns", 0)) - int(dev0.get("fifo_overruns", 0)),
            "server_rate_limited": server.stats.rate_limited - rl0,
            "server_rate_closed": server.stats.rate_closed,
            "server_received": server.stats.received - rx0,
            "wristband": transport.describe(),
        }
        return res
    finally:
        stop.set()
        await run
        await server.stop()
        if feeder is not None:
            feeder.terminate()
            feeder.wait(5)
        if sim is not None:
            sim.stop()
        if fds is not None:
            for fd in fds:
                os.close(fd)


def run_bench(seconds: float, rate: float, wristband: str, model: str | None) -> list[dict[str, object]]:
    from hoov_edge.runtime.engine import StepEngine

    seconds = min(float(seconds), 180.0)  # three runs: at most ~10 minutes in all
    engine = None
    tmp = Path(tempfile.mkdtemp(prefix="hoov-floodbench-"))
    if model:
        engine = StepEngine.from_dir(model)
    else:
        try:
            from hoov_edge.testing.testmodel import build_test_model

            engine = StepEngine.from_dir(build_test_model(tmp / "m"))
        except ImportError:  # no onnx: the tracker without a model (hand-off -> LOST)
            engine = None
    session_path = None
    if wristband == "feed":
        from hoov_edge.data.session import write_session
        from hoov_edge.sim.generator import SimConfig, simulate_session

        session_path = str(tmp / "s.mcap")
        write_session(session_path, simulate_session(3, SimConfig(duration=3 * seconds + 20)))
    out = []
    for name, r, lim in (("baseline", 0.0, True), ("flood", rate, True), ("flood, no limits", rate, False)):
        out.append(asyncio.run(_one_run(name, engine, seconds, r, lim, wristband, session_path)))
    return out


def format_report(rows: list[dict[str, Any]]) -> str:
    lines = [
        f"{'run':<18} {'headset p50/p99/max ms':>24} {'frames echoed':>14} {'IMU samples':>12} {'lost':>5} "
        f"{'ring drops':>10} {'flood sent/s':>13} {'dropped':>9} {'closed':>6} {'runtime CPU':>11}"
    ]
    for r in rows:
        h, f = r["headset"], r["flood"]
        secs = max(h.get("frames", 1) / FRAME_HZ, 1e-9)
        lines.append(
            f"{r['run']:<18} {h.get('p50_ms', float('nan')):>8.2f} /{h.get('p99_ms', float('nan')):>6.2f} /"
            f"{h.get('max_ms', float('nan')):>7.1f} {h.get('echoed', 0):>6}/{h.get('frames', 0):<7} "
            f"{r['imu_samples']:>12} {r['imu_lost']:>5} {r['device_ring_drops']:>10} "
            f"{f.get('attempted', 0) / secs:>13.0f} {r['server_rate_limited']:>9} "
            f"{r['server_rate_closed']:>6} {100 * r['runtime_cpu_share']:>10.1f}%"
        )
    lines.append(f"wristband: {rows[0]['wristband']}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="length of each run (<= 180)")
    ap.add_argument("--rate", type=float, default=10000.0, help="flood messages per second")
    ap.add_argument(
        "--wristband", choices=("sim", "feed"), default="sim", help="firmware simulator or a feed"
    )
    ap.add_argument("--model", default=None, help="exported model directory (default: the test fixture)")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--role", choices=("bench", "headset", "flood"), default="bench", help=argparse.SUPPRESS)
    ap.add_argument("--url", help=argparse.SUPPRESS)
    ap.add_argument("--port", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--token", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.role == "headset":
        print(json.dumps(_role_headset(a.url, a.seconds)))
        return 0
    if a.role == "flood":
        print(json.dumps(_role_flood("127.0.0.1", a.port, a.token, a.rate, a.seconds)))
        return 0
    rows = run_bench(a.seconds, a.rate, a.wristband, a.model)
    print(json.dumps(rows, indent=2) if a.json else format_report(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
