"""``hoov-edge bench``: latency, CPU share, replay speed and memory growth of the whole live pipeline.

Every figure comes from running the real parts (replay transport -> timeline -> StreamingFusion ->
tracker -> onnxruntime -> WebSocket server) on a simulated session; the headset side is the example
client in a **separate process** (``python -m hoov_edge.headset.client``) so the runtime process's CPU
time and memory are the runtime's alone. When the runtime is pinned to some cores (``taskset``), the
client runs on the others: a headset is another device, and a client sharing the runtime's core preempts
it right after each pose send (replay p99 5.2 ms instead of 1.4 ms on this 2-core VM).

* per-step latency: processing of the IMU samples of one wristband frame (or of the part of one before
  a headset frame) that complete a model step, from the pipeline taking them to their ``pose``
  messages handed to the WebSocket layer (fusion, X rows, step graph, decode, JSON, broadcast).
* per-sample latency: the same for the other blocks, divided by their samples (fusion, pinch, maybe a
  between-steps pose).
* CPU share: runtime process CPU seconds / wall seconds while streaming at 1x (427 Hz).
* replay speed: session seconds / wall seconds when replaying as fast as possible.
* memory growth: RSS of the runtime process after the first minute vs at the end of a long replay.
* floors: what this machine leaves to any runtime - an event loop that only wakes and reads once per
  incoming message at the serial link's rates (:func:`wakeup_floor`), the model steps at their
  after-idle cost out of view, and the replay speed the steps alone allow (:func:`floors`).
"""

from __future__ import annotations

import asyncio
import itertools
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from hoov_edge.fusion import native as fusion_native
from hoov_edge.headset.server import HeadsetServer
from hoov_edge.runtime import loop as event_loop
from hoov_edge.runtime.engine import S_SHAPE, X_DIM
from hoov_edge.runtime.pipeline import Pipeline, PipelineConfig
from hoov_edge.transport.codec import native_decoder_status
from hoov_edge.transport.replay import ReplayTransport


def rss_bytes() -> int:
    """Resident set size of this process (Linux /proc; elsewhere the peak from getrusage)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError):
        import resource

        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        return int(peak * (1 if sys.platform == "darwin" else 1024))


def anon_huge_pages_mb() -> float | None:
    """This process's anonymous memory on transparent huge pages (MB; Linux), or None if unknown."""
    try:
        with open("/proc/self/smaps_rollup") as f:
            for line in f:
                if line.startswith("AnonHugePages:"):
                    return int(line.split()[1]) / 1024.0
    except (OSError, ValueError, IndexError):
        return None
    return None


def client_cpus() -> set[int] | None:
    """The CPUs this process is not pinned to (for the headset client), or None when it may use them all."""
    try:
        mine = os.sched_getaffinity(0)
    except (AttributeError, OSError):  # not Linux
        return None
    others = set(range(os.cpu_count() or 1)) - mine
    return others or None


def pin_process(pid: int, cpus: set[int] | None) -> bool:
    """Move process ``pid`` to ``cpus`` (no-op for None / empty, or where the CPUs are not ours)."""
    if not cpus:
        return False
    try:
        os.sched_setaffinity(pid, cpus)
    except OSError:  # e.g. the other CPUs are outside this cgroup: the client shares the runtime's
        return False
    return True


def _pcts(a: Any) -> dict[str, float]:
    arr = np.asarray(list(a), dtype=np.float64) * 1e3
    if arr.size == 0:
        return {"n": 0, "p50_ms": float("nan"), "p99_ms": float("nan"), "max_ms": float("nan")}
    return {
        "n": int(arr.size),
        "p50_ms": float(np.percentile(arr, 50)),
        "p99_ms": float(np.percentile(arr, 99)),
        "max_ms": float(arr.max()),
    }


def _start_client(session_path: str, url: str, binary: bool, *args: str) -> subprocess.Popen[bytes]:
    """The example headset client (``python -m hoov_edge.headset.client``) on ``session_path``'s headset
    stream in its own process, output piped; ``args``: its timing options."""
    cmd = [sys.executable, "-m", "hoov_edge.headset.client", "--session", session_path, "--url", url, *args]
    if binary:
        cmd.append("--binary")
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)


async def run_with_subprocess_client(
    session_path: str,
    session: Any,
    engine: Any,
    speed: float | None,
    keep_outputs: bool = False,
    sample_every_s: float | None = None,
    measure_cpu: bool = False,
    state_cpu_every_s: float | None = None,
    binary: bool = False,
) -> dict[str, Any]:
    """Replay ``session`` through the runtime with the headset client in another process (``binary``:
    it speaks the binary frame / pose messages instead of JSON).

    ``state_cpu_every_s``: also split the process CPU by tracker state (``cpu_by_state``: CPU and wall
    seconds per state, from samples this far apart; intervals with a state change are left out)."""
    transport = ReplayTransport(session, speed=speed)
    server = HeadsetServer(port=0)
    await server.start()
    cfg = PipelineConfig(keep_outputs=keep_outputs, measure_cpu=measure_cpu)
    pipe = Pipeline(transport, engine=engine, server=server, config=cfg)
    server.on_message = pipe.on_headset_message
    server.on_connection = pipe.on_headset_connection
    # a headset stays connected: it gets every pose; the server's stop() at the end ends its linger
    proc = _start_client(
        session_path, server.url, binary, "--speed", "0" if speed is None else f"{speed:g}", "--linger", "60"
    )
    pin_process(proc.pid, client_cpus())  # while it imports, before it connects
    samples: list[tuple[float, int, int]] = []
    states: list[tuple[float, float, str]] = []  # (wall, process CPU, tracker state)
    try:
        deadline = time.monotonic() + 60.0
        while pipe._primary is None:
            if proc.poll() is not None or time.monotonic() > deadline:
                raise RuntimeError(f"headset client did not connect: {proc.stderr.read().decode()[-400:]}")  # type: ignore[union-attr]
            await asyncio.sleep(0.02)
        stop_sampling = asyncio.Event()

        async def sampler() -> None:
            if sample_every_s is None:
                return
            while not stop_sampling.is_set():
                samples.append(
                    (pipe._last_processed_t - transport.stream_offset, rss_bytes(), sys.getallocatedblocks())
                )
                await asyncio.sleep(sample_every_s)

        st = asyncio.create_task(sampler())
        st2 = asyncio.create_task(_sample_states(states, pipe, state_cpu_every_s, stop_sampling))
        wall0, cpu0 = time.monotonic(), time.process_time()
        await pipe.run()
        wall, cpu = time.monotonic() - wall0, time.process_time() - cpu0
        stop_sampling.set()
        await st
        await st2
        samples.append(
            (pipe._last_processed_t - transport.stream_offset, rss_bytes(), sys.getallocatedblocks())
        )
    finally:
        await server.stop()  # closes the client's connection, which ends its linger
        try:
            out, _ = proc.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
    return {
        "pipeline": pipe,
        "cpu_by_state": _split_by_state(states),
        "wall_s": wall,
        "cpu_s": cpu,
        "rss": samples,
        "client_said": out.decode(errors="replace").strip().splitlines()[-1:] if out else [],
    }


async def run_serial_link(
    session_path: str,
    session: Any,
    engine: Any,
    lead_s: float = 3.0,
    state_cpu_every_s: float | None = 0.25,
    binary: bool = False,
) -> dict[str, Any]:
    """The session at 1x over the live path: its wristband stream framed as the firmware frames it and
    written into a pseudo-terminal by another process (``bench.ptyfeed``), read by SerialTransport
    (loop reader, COBS/CRC decode, device clock model); the headset client in another process sends
    the headset stream on this machine's clock (``clock="headset"``, mapped by its clock model). The CPU
    share is taken from 1 s after the first sample to 0.5 s before the last (a fifth and a tenth of a
    session shorter than 5 s)."""
    import tty

    from hoov_edge.transport.serial import SerialTransport

    master, slave = os.openpty()
    tty.setraw(slave)  # raw before the first byte arrives (pyserial sets it again when it opens)
    transport = SerialTransport(os.ttyname(slave))
    server = HeadsetServer(port=0)
    await server.start()
    pipe = Pipeline(transport, engine=engine, server=server, config=PipelineConfig())
    server.on_message = pipe.on_headset_message
    server.on_connection = pipe.on_headset_connection
    duration = float(session.duration)
    t0 = time.monotonic() + lead_s  # the monotonic clock is the machine's: both processes share it
    py = sys.executable
    feeder = subprocess.Popen(
        [py, "-m", "hoov_edge.bench.ptyfeed", "--session", session_path, "--fd", str(master),
         "--t0", f"{t0:.6f}"],
        pass_fds=(master,), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
    )  # fmt: skip
    client = _start_client(session_path, server.url, binary, "--t0", f"{t0:.6f}", "--linger", "0.5")
    for proc in (feeder, client):
        pin_process(proc.pid, client_cpus())
    stop = asyncio.Event()
    window: list[tuple[float, float]] = []
    states: list[tuple[float, float, str]] = []

    async def watch() -> None:
        # the window: 1 s after the first sample to 0.5 s before the last (less for a short session)
        await asyncio.sleep(max(0.0, t0 + min(1.0, 0.2 * duration) - time.monotonic()))
        window.append((time.monotonic(), time.process_time()))
        end = t0 + duration - min(0.5, 0.1 * duration)
        await _sample_states(states, pipe, state_cpu_every_s, stop, until=end)
        await asyncio.sleep(max(0.0, end - time.monotonic()))  # (no sampler: wait for the window's end)
        window.append((time.monotonic(), time.process_time()))
        while feeder.poll() is None or client.poll() is None:
            await asyncio.sleep(0.25)
        stop.set()

    try:
        w = asyncio.create_task(watch())
        await pipe.run(stop=stop)
        await w
    finally:
        for proc in (feeder, client):
            if proc.poll() is None:
                proc.kill()
            proc.communicate()
        os.close(master)
        os.close(slave)
        await server.stop()
    (w0, c0), (w1, c1) = window
    return {"pipeline": pipe, "wall_s": w1 - w0, "cpu_s": c1 - c0, "cpu_by_state": _split_by_state(states)}


async def _sample_states(
    states: list[tuple[float, float, str]],
    pipe: Pipeline,
    every_s: float | None,
    stop: asyncio.Event,
    until: float = float("inf"),
) -> None:
    """Append (wall, process CPU, tracker state) every ``every_s`` (``None``: not at all) until ``stop``
    is set or the monotonic time ``until`` (the last sleep ends there)."""
    if every_s is None:
        return
    while not stop.is_set() and time.monotonic() < until:
        states.append((time.monotonic(), time.process_time(), pipe.tracker.state_name()))
        await asyncio.sleep(min(every_s, max(0.0, until - time.monotonic())))


def _split_by_state(states: list[tuple[float, float, str]]) -> dict[str, dict[str, float]]:
    """(wall, process CPU, tracker state) samples -> CPU and wall seconds per state, from consecutive
    samples in the same state (an interval with a state change belongs to neither)."""
    by_state: dict[str, dict[str, float]] = {}
    for (w0, c0, s0), (w1, c1, s1) in itertools.pairwise(states):
        if s0 == s1:
            d = by_state.setdefault(s0, {"cpu_s": 0.0, "wall_s": 0.0})
            d["cpu_s"] += c1 - c0
            d["wall_s"] += w1 - w0
    return by_state


def _simulate(duration: float, seed: int, path: Path) -> Any:
    from hoov_edge.data.session import write_session
    from hoov_edge.sim.generator import SimConfig, simulate_session

    s = simulate_session(seed, SimConfig(duration=duration))
    write_session(path, s)
    return s


def run_bench(
    engine: Any,
    duration_s: float = 60.0,
    realtime_s: float = 20.0,
    memory_minutes: float = 10.0,
    seed: int = 5,
    progress: Any = print,
    headset_binary: bool = False,
) -> dict[str, Any]:
    cc = client_cpus()
    out: dict[str, Any] = {
        "engine": None,
        "client_cpus": sorted(cc) if cc else "any",
        "headset_protocol": "binary" if headset_binary else "json",
    }
    if engine is not None:
        out["engine"] = {
            "step_path": str(engine.step_path),
            "variant": engine.info.variant,
            "precision": engine.info.precision,
            "sample_rate": engine.info.sample_rate,
            "step_samples": engine.info.step_samples,
        }
    with tempfile.TemporaryDirectory() as td:
        # 1) as fast as possible: replay speed and per-sample / per-step latency
        p1 = Path(td) / "bench.mcap"
        progress(f"[bench] simulating {duration_s:g} s session ...")
        s1 = _simulate(duration_s, seed, p1)
        progress("[bench] replaying as fast as possible ...")
        r1 = event_loop.run(
            run_with_subprocess_client(str(p1), s1, engine, None, measure_cpu=True, binary=headset_binary)
        )
        pipe: Pipeline = r1["pipeline"]
        out["replay"] = {
            "session_s": s1.duration,
            "wall_s": r1["wall_s"],
            "speed_x": s1.duration / r1["wall_s"],
            # the runtime process's own CPU time: what the replay speed would be on a core of its own
            "cpu_s": r1["cpu_s"],
            "cpu_speed_x": s1.duration / r1["cpu_s"] if r1["cpu_s"] > 0 else float("nan"),
            "cpu_us_per_sample": 1e6 * r1["cpu_s"] / max(pipe.stats.imu_samples, 1),
            "imu_samples": pipe.stats.imu_samples,
            "model_steps": pipe.tracker.stats.steps,
            "poses_out": pipe.stats.poses_out,
            "pinches": pipe.stats.pinches,
        }
        out["latency_step"] = _pcts(pipe.stats.step_latency_s)
        out["latency_sample"] = _pcts(pipe.stats.sample_latency_s)
        out["cpu_step"] = _pcts(pipe.stats.step_cpu_s)
        out["cpu_sample"] = _pcts(pipe.stats.sample_cpu_s)
        # transparent huge pages in use (glibc gives them to malloc only with GLIBC_TUNABLES set by the user)
        out["anon_huge_pages_mb"] = anon_huge_pages_mb()
        out["glibc_tunables"] = os.environ.get("GLIBC_TUNABLES", "")
        out["fusion_kernels"] = fusion_native.status()  # compiled or Python per-sample fusion, and why
        out["wire_decoder"] = native_decoder_status()  # compiled or Python wristband message decoding
        out["event_loop"] = event_loop.loop_name()
        try:
            out["load_average_1min"] = os.getloadavg()[0]
            out["cpu_count"] = os.cpu_count()
        except OSError:
            pass
        # 2) real time: CPU share at the stream rate
        if realtime_s > 0:
            p2 = Path(td) / "rt.mcap"
            s2 = _simulate(realtime_s, seed + 1, p2)
            progress(f"[bench] streaming {realtime_s:g} s at 1x for the CPU share ...")
            r2 = event_loop.run(
                run_with_subprocess_client(
                    str(p2), s2, engine, 1.0, state_cpu_every_s=0.25, binary=headset_binary
                )
            )
            pipe2: Pipeline = r2["pipeline"]
            rate = pipe2.stats.imu_samples / s2.duration
            out["realtime"] = {
                "session_s": s2.duration,
                "wall_s": r2["wall_s"],
                "cpu_s": r2["cpu_s"],
                "cpu_share_of_one_core": r2["cpu_s"] / r2["wall_s"],
                "imu_rate_hz": rate,
                "latency_step": _pcts(pipe2.stats.step_latency_s),
                "latency_e2e_step": _pcts(pipe2.stats.e2e_latency_s),
                # the share while the hand is in the headset's view (no model steps) and out of it
                "cpu_share_by_state": _by_state(r2["cpu_by_state"]),
            }
            # the same session over the live path: pty + SerialTransport + clock models
            progress(f"[bench] streaming {realtime_s:g} s at 1x over a serial link (pty) ...")
            r4 = event_loop.run(run_serial_link(str(p2), s2, engine, binary=headset_binary))
            pipe4: Pipeline = r4["pipeline"]
            out["serial_link"] = {
                "session_s": s2.duration,
                "wall_s": r4["wall_s"],
                "cpu_s": r4["cpu_s"],
                "cpu_share_of_one_core": r4["cpu_s"] / r4["wall_s"],
                "imu_samples": pipe4.stats.imu_samples,
                "model_steps": pipe4.tracker.stats.steps,
                "decode_errors": pipe4.transport.stats.errors,
                "latency_step": _pcts(pipe4.stats.step_latency_s),
                "cpu_share_by_state": _by_state(r4["cpu_by_state"]),
            }
        # what an idle period costs the step on this machine (explains the 1x step figure)
        if engine is not None and realtime_s > 0:
            progress("[bench] the model step back to back and after one 1x step interval idle ...")
            out["step_idle_penalty"] = step_idle_penalty(engine)
        if realtime_s > 0:
            rates = {
                "wristband_frames": pipe4.transport.stats.messages_in / s2.duration,
                "headset_frames": pipe4.stats.headset_frames / s2.duration,
            }
            progress("[bench] an event loop woken at the same message rates, doing nothing else ...")
            wake = event_loop.run(wakeup_floor(rates, duration_s=min(10.0, realtime_s)))
            out["floors"] = floors(out, wake)
        # 3) long run: memory growth
        if memory_minutes > 0:
            p3 = Path(td) / "long.mcap"
            progress(f"[bench] simulating {memory_minutes:g} min session ...")
            s3 = _simulate(60.0 * memory_minutes, seed + 2, p3)
            progress("[bench] long replay (memory) ...")
            r3 = event_loop.run(
                run_with_subprocess_client(
                    str(p3), s3, engine, None, sample_every_s=0.5, binary=headset_binary
                )
            )
            rss = r3["rss"]
            i0 = next((i for i, (t, _, _) in enumerate(rss) if t >= 60.0), 0)
            base, blocks0 = rss[i0][1], rss[i0][2]
            pipe3: Pipeline = r3["pipeline"]
            out["memory"] = {
                "session_s": s3.duration,
                "wall_s": r3["wall_s"],
                "rss_after_1min_mb": base / 2**20,
                "rss_end_mb": rss[-1][1] / 2**20,
                "growth_mb": (rss[-1][1] - base) / 2**20,
                # pymalloc blocks in use: a leak shows here even when freed arenas hide it from the RSS
                "python_blocks_after_1min": blocks0,
                "python_blocks_end": rss[-1][2],
                "fusion_history_frames": len(pipe3.tracker.fusion.history),
                "speed_x": s3.duration / r3["wall_s"],
            }
    return out


def step_idle_penalty(engine: Any, steps: int = 120, idle_s: float | None = None) -> dict[str, float]:
    """The step's thread CPU back to back and with ``idle_s`` of sleep before each step (default: the
    1x stream's step interval, 8 samples at the model's rate), p50 of ``steps`` each. On a machine that
    loses its caches while idle (a VM whose host runs other work) the second is several times the first,
    and the 1x step latency and CPU share follow it, whatever the runtime does between steps. Leaves
    the engine cleared."""
    if idle_s is None:
        idle_s = engine.info.step_samples / engine.info.sample_rate
    rng = np.random.default_rng(0)
    s = rng.normal(0.0, 1.0, (1, *S_SHAPE))
    x = rng.normal(0.0, 1.0, (engine.info.step_samples, X_DIM)).astype(np.float32)
    out = {}
    for key, idle in (("back_to_back_ms", 0.0), ("after_idle_ms", idle_s)):
        engine.reset(s)
        cpu = []
        for _ in range(steps):
            if idle:
                time.sleep(idle)
            c0 = time.thread_time()
            engine.step(x)
            cpu.append(time.thread_time() - c0)
        out[key] = 1e3 * float(np.median(cpu[steps // 6 :]))
    engine.clear()
    out["idle_s"] = idle_s
    out["ratio"] = out["after_idle_ms"] / out["back_to_back_ms"] if out["back_to_back_ms"] > 0 else math.nan
    return out


def feed_wakeups(fd: int, rates_hz: tuple[float, ...], t0: float, duration_s: float, nbytes: int = 64) -> int:
    """Write ``nbytes`` into ``fd`` once per message of each stream (``rates_hz``), on an absolute
    schedule from ``t0`` (monotonic clock) for ``duration_s``; returns the writes. The other end of
    :func:`wakeup_floor`: it runs in its own process, as the wristband and the headset are other
    devices."""
    times = sorted(
        t0 + k / r for r in rates_hz if r > 0 and math.isfinite(r) for k in range(int(duration_s * r))
    )
    msg = b"\0" * nbytes
    for t in times:
        dt = t - time.monotonic()
        if dt > 0:
            time.sleep(dt)
        os.write(fd, msg)
    return len(times)


async def wakeup_floor(
    rates_hz: dict[str, float], duration_s: float = 5.0, lead_s: float = 1.0
) -> dict[str, Any]:
    """The CPU share of an event loop (the runtime's: uvloop or asyncio) that does nothing but wake up
    and ``read`` once per incoming message at the live stream's rates (``rates_hz``, e.g. wristband
    frames and headset frames per second), fed through a pipe by another process. No decoding, fusion,
    model or replies: a floor under the runtime's 1x share on this machine, whatever the runtime does
    per message. Taken from 0.2 s after the first message to 0.2 s before the last."""
    rates = tuple(float(v) for v in rates_hz.values())
    if not rates or not all(math.isfinite(v) and v >= 0.0 for v in rates):
        raise ValueError(f"wake-up rates must be finite and >= 0 Hz, got {rates_hz!r}")
    r_fd, w_fd = os.pipe()
    os.set_blocking(r_fd, False)
    loop = asyncio.get_running_loop()
    eof = asyncio.Event()
    reads = [0]

    def on_read() -> None:
        try:
            data = os.read(r_fd, 65536)
        except BlockingIOError:
            return
        if not data:
            loop.remove_reader(r_fd)
            eof.set()
            return
        reads[0] += 1

    loop.add_reader(r_fd, on_read)
    t0 = time.monotonic() + lead_s
    code = (
        "from hoov_edge.bench.runtime import feed_wakeups; "
        f"print(feed_wakeups({w_fd}, {rates!r}, {t0!r}, {float(duration_s)!r}))"
    )
    feeder = subprocess.Popen(
        [sys.executable, "-c", code], pass_fds=(w_fd,), stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    os.close(w_fd)  # the feeder holds the only write end: its exit is the pipe's EOF
    pin_process(feeder.pid, client_cpus())
    try:
        margin = min(0.2, 0.1 * duration_s)
        await asyncio.sleep(max(0.0, t0 + margin - time.monotonic()))
        w0, c0, n0 = time.monotonic(), time.process_time(), reads[0]
        await asyncio.sleep(max(0.0, t0 + duration_s - margin - time.monotonic()))
        w1, c1, n1 = time.monotonic(), time.process_time(), reads[0]
        await asyncio.wait_for(eof.wait(), timeout=duration_s + lead_s + 30.0)
    finally:
        loop.remove_reader(r_fd)
        os.close(r_fd)
        if feeder.poll() is None:
            feeder.kill()
        out, err = feeder.communicate()
    if feeder.returncode != 0:
        raise RuntimeError(f"wake-up feeder failed: {err.decode(errors='replace').strip()[-300:]}")
    return {
        "rates_hz": {k: float(v) for k, v in rates_hz.items()},
        "share": (c1 - c0) / (w1 - w0) if w1 > w0 else math.nan,
        "wall_s": w1 - w0,
        "reads_in_window": n1 - n0,
        "reads": reads[0],
        "writes": int(out.decode().strip() or 0),
    }


def floors(r: dict[str, Any], wake: dict[str, Any] | None) -> dict[str, Any]:
    """What this machine leaves to the runtime, from a bench result ``r``: the 1x share out of view can
    not go below the wake-up floor plus the steps at their after-idle cost (one per step's samples); the
    replay can not go faster than the steps alone back to back (one engine run per step is what makes
    the replay reproduce the live outputs: dynamic INT8 quantises each run's activations with their own
    scale, so batched steps would give other poses)."""
    out: dict[str, Any] = {}
    ip = r.get("step_idle_penalty")
    eng = r.get("engine") or {}
    if ip and eng:
        steps_per_s = float(eng["sample_rate"]) / float(eng.get("step_samples", 8))
        out["steps_per_s_out_of_view"] = steps_per_s
        out["step_share_out_of_view"] = steps_per_s * ip["after_idle_ms"] / 1e3
        rp = r["replay"]
        busy = rp["model_steps"] * ip["back_to_back_ms"] / 1e3
        out["replay_steps_s"] = busy
        out["replay_bound_x"] = rp["session_s"] / busy if busy > 0 else math.inf
        cs = r.get("cpu_step") or {}
        if cs.get("n"):  # the same steps at the thread CPU they took inside this replay (p50 x steps)
            ran = rp["model_steps"] * cs["p50_ms"] / 1e3
            out["replay_steps_as_run_s"] = ran
            out["replay_bound_as_run_x"] = rp["session_s"] / ran if ran > 0 else math.inf
    if wake is not None:
        out["wakeup"] = wake
        if "step_share_out_of_view" in out:
            out["share_out_of_view_floor"] = wake["share"] + out["step_share_out_of_view"]
    return out


def _by_state(by: dict[str, dict[str, float]]) -> dict[str, dict[str, float]]:
    return {
        k: {"share": v["cpu_s"] / v["wall_s"], "wall_s": v["wall_s"]}
        for k, v in sorted(by.items())
        if v["wall_s"] > 0
    }


def format_report(r: dict[str, Any]) -> str:
    lines = []
    if r.get("engine"):
        e = r["engine"]
        lines.append(f"model: {e['step_path']} ({e['variant']} {e['precision']}, {e['sample_rate']:g} Hz)")
    rp = r["replay"]
    lines.append(
        f"replay: {rp['session_s']:.1f} s in {rp['wall_s']:.2f} s = {rp['speed_x']:.1f}x real time "
        f"({rp['imu_samples']} samples, {rp['model_steps']} steps, {rp['poses_out']} poses); runtime "
        f"process CPU {rp['cpu_s']:.2f} s = {rp['cpu_speed_x']:.1f}x "
        f"({rp['cpu_us_per_sample']:.1f} us/sample)"
    )
    ls, lp = r["latency_step"], r["latency_sample"]
    lines.append(f"per-step latency  : p50 {ls['p50_ms']:.3f} ms  p99 {ls['p99_ms']:.3f} ms  (n={ls['n']})")
    lines.append(f"per-sample latency: p50 {lp['p50_ms']:.3f} ms  p99 {lp['p99_ms']:.3f} ms  (n={lp['n']})")
    cs, cp = r["cpu_step"], r["cpu_sample"]
    lines.append(
        f"  same on the thread CPU clock: step p50 {cs['p50_ms']:.3f} ms p99 {cs['p99_ms']:.3f} ms; "
        f"sample p50 {cp['p50_ms']:.3f} ms p99 {cp['p99_ms']:.3f} ms"
    )
    if "load_average_1min" in r:
        lines.append(
            f"  (machine load average {r['load_average_1min']:.2f} on {r['cpu_count']} cores; headset "
            f"client on CPUs {r.get('client_cpus', 'any')}, speaking {r.get('headset_protocol', 'json')})"
        )
    if r.get("anon_huge_pages_mb") is not None:
        lines.append(
            f"  (transparent huge pages: {r['anon_huge_pages_mb']:.0f} MB of anonymous memory; "
            f"GLIBC_TUNABLES {r.get('glibc_tunables') or 'unset'}; fusion kernels: "
            f"{r.get('fusion_kernels', '?')}; wire decoder: {r.get('wire_decoder', '?')}; event loop: "
            f"{r.get('event_loop', '?')})"
        )
    if "realtime" in r:
        rt = r["realtime"]
        lines.append(
            f"CPU at {rt['imu_rate_hz']:.0f} Hz: {100 * rt['cpu_share_of_one_core']:.1f} % of one core "
            f"({rt['cpu_s']:.2f} s CPU in {rt['wall_s']:.1f} s); step latency 1x p50 "
            f"{rt['latency_step']['p50_ms']:.3f} ms p99 {rt['latency_step']['p99_ms']:.3f} ms; "
            f"arrival->pose p50 {rt['latency_e2e_step']['p50_ms']:.3f} ms"
        )
        by = rt.get("cpu_share_by_state", {})
        parts = [f"{k} {100 * v['share']:.1f} % ({v['wall_s']:.1f} s)" for k, v in by.items()]
        if parts:
            lines.append("  by tracker state: " + ", ".join(parts))
    if "serial_link" in r:
        sl = r["serial_link"]
        parts = [f"{k} {100 * v['share']:.1f} %" for k, v in sl.get("cpu_share_by_state", {}).items()]
        lines.append(
            f"CPU at 427 Hz over a serial link (pty, SerialTransport, clock models): "
            f"{100 * sl['cpu_share_of_one_core']:.1f} % of one core ({sl['cpu_s']:.2f} s CPU in "
            f"{sl['wall_s']:.1f} s; {sl['imu_samples']} samples, {sl['model_steps']} steps"
            + (f"; {', '.join(parts)}" if parts else "")
            + ")"
        )
    if "step_idle_penalty" in r:
        ip = r["step_idle_penalty"]
        lines.append(
            f"model step on the thread CPU clock: back to back p50 {ip['back_to_back_ms']:.3f} ms, after "
            f"{1e3 * ip['idle_s']:.1f} ms idle {ip['after_idle_ms']:.3f} ms ({ip['ratio']:.1f}x: what this "
            "machine's idle costs the 1x step)"
        )
    fl = r.get("floors") or {}
    if fl.get("wakeup"):
        wk = fl["wakeup"]
        rates = " + ".join(f"{v:.0f} {k.replace('_', ' ')}/s" for k, v in wk["rates_hz"].items())
        lines.append(
            f"floor: an event loop ({r.get('event_loop', '?')}) woken once per incoming message ({rates}) "
            f"and doing nothing else: {100 * wk['share']:.1f} % of one core"
        )
    if "share_out_of_view_floor" in fl:
        oov = r.get("serial_link", {}).get("cpu_share_by_state", {}).get("OUT_OF_VIEW")
        lines.append(
            "  + the model steps out of view at their after-idle cost "
            f"({fl['steps_per_s_out_of_view']:.1f}/s): {100 * fl['step_share_out_of_view']:.1f} % -> "
            f"{100 * fl['share_out_of_view_floor']:.1f} % out of view before any decoding, fusion or reply"
            + (f" (measured over the serial link: {100 * oov['share']:.1f} %)" if oov else "")
        )
    if "replay_bound_x" in fl:
        rp = r["replay"]
        lines.append(
            f"  replay: the {rp['model_steps']} steps alone, back to back, take "
            f"{fl['replay_steps_s']:.2f} s of the {rp['session_s']:.0f} s session: at most "
            f"{fl['replay_bound_x']:.0f}x with one engine run per step"
            + (
                f"; as this replay ran them (p50 {r['cpu_step']['p50_ms']:.3f} ms of CPU each, the "
                f"Python between them cooling the caches) {fl['replay_steps_as_run_s']:.2f} s: at most "
                f"{fl['replay_bound_as_run_x']:.0f}x"
                if "replay_bound_as_run_x" in fl
                else ""
            )
        )
    if "memory" in r:
        m = r["memory"]
        lines.append(
            f"memory over {m['session_s'] / 60:.1f} min: {m['rss_after_1min_mb']:.1f} MB after 1 min -> "
            f"{m['rss_end_mb']:.1f} MB at the end (growth {m['growth_mb']:+.2f} MB; "
            f"replay {m['speed_x']:.1f}x); Python blocks {m['python_blocks_after_1min']} -> "
            f"{m['python_blocks_end']}; fusion history {m['fusion_history_frames']} frames"
        )
    return "\n".join(lines)
