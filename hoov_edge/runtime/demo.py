"""Replay a session through the WHOLE runtime, and ``hoov-edge demo``.

``replay_through_runtime`` wires the real parts: ``ReplayTransport`` (wire messages from the session) ->
``Pipeline`` (timeline, StreamingFusion, tracker, onnxruntime engine, pinch + haptics) ->
``HeadsetServer`` (a real WebSocket on localhost) -> ``HeadsetClient`` (the example integration,
replaying the session's headset stream and collecting what the runtime sends back).
``score_replay`` compares the runtime's output with the session's ground truth and labels.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from hoov_edge.headset.client import HeadsetClient, Received, frames_from_session
from hoov_edge.headset.server import HeadsetServer
from hoov_edge.runtime.pipeline import Pipeline, PipelineConfig
from hoov_edge.transport.replay import ReplayTransport

if TYPE_CHECKING:
    from hoov_edge.data.session import Session
    from hoov_edge.runtime.engine import StepEngine


@dataclass
class ReplayResult:
    pipeline: Pipeline
    transport: ReplayTransport
    client: Received
    wall_s: float
    frames_sent: int
    extra: dict[str, object] = field(default_factory=dict)


async def replay_through_runtime(
    session: Session,
    engine: StepEngine | None,
    speed: float | None = None,
    config: PipelineConfig | None = None,
    progress: Callable[[float], None] | None = None,
    host: str = "127.0.0.1",
    port: int = 0,
    binary: bool = False,
    on_server: Callable[[HeadsetServer], object] | None = None,  # may return an awaitable
    truth: bool = False,
) -> ReplayResult:
    """Run ``session`` through transport, fusion, tracker, engine, pinch and WebSocket; see module doc.
    ``binary``: the example client speaks the binary frame / pose messages instead of JSON."""
    cfg = config or PipelineConfig(keep_outputs=True)
    transport = ReplayTransport(session, speed=speed)
    server = HeadsetServer(host=host, port=port)
    await server.start()
    pipeline = Pipeline(transport, engine=engine, server=server, config=cfg)
    server.on_message = pipeline.on_headset_message
    server.on_connection = pipeline.on_headset_connection
    if truth and session.gt is not None:
        pipeline.set_truth(session.imu.t, session.gt.wrist_pos)
    if on_server is not None:  # e.g. print the viewer's URL and wait for it to connect
        ret = on_server(server)
        if asyncio.iscoroutine(ret):
            await ret
    frames = frames_from_session(session)
    client = HeadsetClient(server.url, name="hoov-edge demo", clock="stream", binary=binary)
    t0 = time.monotonic()
    try:
        await client.connect()
        # the client's hello must be registered before the first IMU sample is processed
        for _ in range(200):
            if pipeline._primary is not None:
                break
            await asyncio.sleep(0.005)
        run = asyncio.create_task(pipeline.run())
        t_first = float(session.imu.t[0])
        span = max(float(session.imu.t[-1]) - t_first, 1e-9)

        async def report() -> None:  # progress = IMU samples processed, on the session clock
            while progress is not None:
                done = max(0.0, pipeline._last_processed_t - t_first) / span
                progress(min(done, 1.0))
                await asyncio.sleep(0.25)

        rep = asyncio.create_task(report())
        n = await client.replay(frames, speed=speed)
        await run
        rep.cancel()
        if progress is not None:
            progress(1.0)
        # let the last broadcasts reach the client
        want = pipeline.stats.pinches
        await client.wait_for(lambda r: len(r.pinches) >= want, timeout=2.0)
        await asyncio.sleep(0.05)
    finally:
        wall = time.monotonic() - t0
        await client.close()
        await server.stop()
    return ReplayResult(
        pipeline=pipeline, transport=transport, client=client.received, wall_s=wall, frames_sent=n
    )


# ------------------------------------------------------------------------------------------- scoring
@dataclass
class ReplayScore:
    hoov_poses: int
    wrist_mae_cm: float
    wrist_median_cm: float
    error_by_time_cm: dict[str, float]  # mean error by time since hand-off
    pinch_labels: int
    pinch_events: int
    pinch_precision: float
    pinch_recall: float
    step_latency_ms_p50: float
    step_latency_ms_p99: float
    sample_latency_ms_p50: float
    sample_latency_ms_p99: float
    replay_speed_x: float
    ws_poses_received: int
    ws_pinches_received: int

    def as_dict(self) -> dict[str, object]:
        return dict(self.__dict__)


def _pct(a: Iterable[float], q: float) -> float:
    arr = np.asarray(list(a), dtype=np.float64)
    return float(np.percentile(arr, q)) if arr.size else float("nan")


def score_replay(session: Session, res: ReplayResult, pinch_window_s: float = 0.15) -> ReplayScore:
    """Tracking error of the HOOV poses against ground truth; pinch precision/recall against labels."""
    p = res.pipeline
    t_imu = np.asarray(session.imu.t, np.float64)
    errs, since = [], []
    if session.gt is not None:
        gt = session.gt.wrist_pos
        for o in p.poses:
            if o.source != "hoov":
                continue
            i = int(np.clip(np.searchsorted(t_imu, o.t), 0, len(t_imu) - 1))
            if i > 0 and abs(t_imu[i - 1] - o.t) < abs(t_imu[i] - o.t):
                i -= 1
            errs.append(float(np.linalg.norm(np.subtract(o.pos, gt[i]))))
            since.append(o.since_handoff or 0.0)
    e = np.asarray(errs) * 100.0
    s = np.asarray(since)
    bins = {"0-1s": (0, 1), "1-3s": (1, 3), "3-10s": (3, 10), ">10s": (10, np.inf)}
    by_t = {
        k: float(e[(s >= a) & (s < b)].mean()) if np.any((s >= a) & (s < b)) else float("nan")
        for k, (a, b) in bins.items()
    }
    labels = [lab.t0 for lab in session.labels if lab.kind == "pinch"]
    ev = [x.t for x in p.pinch_events]
    matched_ev = sum(any(abs(t - lt) <= pinch_window_s for lt in labels) for t in ev)
    matched_lab = sum(any(abs(t - lt) <= pinch_window_s for t in ev) for lt in labels)
    st = p.stats
    return ReplayScore(
        hoov_poses=len(errs),
        wrist_mae_cm=float(e.mean()) if e.size else float("nan"),
        wrist_median_cm=float(np.median(e)) if e.size else float("nan"),
        error_by_time_cm=by_t,
        pinch_labels=len(labels),
        pinch_events=len(ev),
        pinch_precision=matched_ev / len(ev) if ev else float("nan"),
        pinch_recall=matched_lab / len(labels) if labels else float("nan"),
        step_latency_ms_p50=_pct(st.step_latency_s, 50) * 1e3,
        step_latency_ms_p99=_pct(st.step_latency_s, 99) * 1e3,
        sample_latency_ms_p50=_pct(st.sample_latency_s, 50) * 1e3,
        sample_latency_ms_p99=_pct(st.sample_latency_s, 99) * 1e3,
        replay_speed_x=float(session.duration / res.wall_s) if res.wall_s > 0 else float("nan"),
        ws_poses_received=len(res.client.poses),
        ws_pinches_received=len(res.client.pinches),
    )
