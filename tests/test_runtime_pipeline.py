"""End to end: a simulated session replayed through the whole runtime (replay transport, timeline,
StreamingFusion, tracker, onnxruntime, pinch/haptics, real WebSocket to the example client) gives the
same step-graph outputs as the offline evaluation of the same graph on the same session.

The model is the contract-following fixture (``hoov_edge.testing.testmodel``) unless
``HOOV_EDGE_TEST_MODEL_DIR`` names an exporter output directory (init.onnx + step.onnx).
"""

from __future__ import annotations

import asyncio
import logging
import os
from pathlib import Path

import numpy as np
import pytest

from hoov_edge.fusion import features as F
from hoov_edge.runtime import loop as event_loop
from hoov_edge.runtime.demo import replay_through_runtime
from hoov_edge.runtime.engine import StepEngine
from hoov_edge.runtime.offline import offline_fused
from hoov_edge.runtime.pipeline import PipelineConfig
from hoov_edge.runtime.tracker import (
    frame_rotation,
    model_position,
    offline_poses,
    offline_segments,
    pinch_point_lanes,
)
from hoov_edge.sim.generator import SimConfig, simulate_session
from hoov_edge.testing.testmodel import build_test_model


@pytest.fixture(scope="module")
def engine(tmp_path_factory: pytest.TempPathFactory) -> StepEngine:
    d = os.environ.get("HOOV_EDGE_TEST_MODEL_DIR")
    model = Path(d) if d else build_test_model(tmp_path_factory.mktemp("model"))
    return StepEngine.from_dir(model)


@pytest.fixture(scope="module")
def session():  # type: ignore[no-untyped-def]
    return simulate_session(11, SimConfig(duration=20.0))


@pytest.fixture(scope="module")
def replayed(engine: StepEngine, session):  # type: ignore[no-untyped-def]
    return asyncio.run(replay_through_runtime(session, engine, speed=None))


def _assert_model_poses_equal(p, off: list[np.ndarray]) -> None:  # type: ignore[no-untyped-def]
    """The runtime's step outputs, per out-of-view segment, equal the offline evaluation's bit for bit."""
    got: dict[int, list[np.ndarray]] = {}
    for o in p.poses:
        if o.model_pose is not None:
            got.setdefault(o.segment, []).append(o.model_pose)
    assert sorted(got) == [k for k, x in enumerate(off) if len(x)]
    for k, ref in enumerate(off):
        if len(ref) == 0:
            continue
        run = np.stack(got[k])
        assert run.shape == ref.shape
        np.testing.assert_array_equal(run, ref)  # same features, same graph, same results


def test_runtime_equals_offline_evaluation(engine: StepEngine, session, replayed) -> None:  # type: ignore[no-untyped-def]
    res = replayed
    p = res.pipeline
    assert p.stats.imu_samples == len(session.imu)
    assert p.tracker.fusion.stats["late_frames"] == 0  # lockstep ordering held
    fused = offline_fused(session)
    segs = offline_segments(fused)
    assert len(segs) >= 2, "the session should leave the view a few times"
    _assert_model_poses_equal(p, offline_poses(engine, fused))
    assert p.tracker.stats.handoffs == len(segs)
    # the runtime's poses went out over the WebSocket to the example client
    assert len(res.client.poses) == p.stats.poses_out
    hoov = [m for m in res.client.poses if m["source"] == "hoov"]
    assert hoov and all(m["since_handoff"] >= 0 for m in hoov)
    # pinch events: one haptic command per event, one event message per event
    assert len(res.client.pinches) == p.stats.pinches == len(res.transport.commands)
    assert p.stats.pinches == int(fused.pinch_event.sum())
    # no NaN anywhere
    assert all(np.all(np.isfinite(o.pos)) and np.all(np.isfinite(o.quat)) for o in p.poses)


def test_runtime_publishes_the_filtered_position_the_evaluation_scores(  # type: ignore[no-untyped-def]
    engine: StepEngine, session, replayed
) -> None:
    """At each step the runtime publishes the hand-off filter's position (not the raw step output):
    the same positions as ``HandoffFilter.run`` over the offline windows, which ``evaluate`` scores."""
    from hoov_edge.fusion.handoff_filter import HandoffFilter
    from hoov_edge.fusion.pipeline import segment_features

    fused = offline_fused(session)
    p = replayed.pipeline
    got: dict[int, list[tuple]] = {}
    for o in p.poses:
        if o.model_pose is not None:
            got.setdefault(o.segment, []).append(o.pos)
    hf = HandoffFilter()
    moved = 0.0
    segs, raws = offline_segments(fused), offline_poses(engine, fused)
    for k, ((start, end), raw) in enumerate(zip(segs, raws, strict=True)):
        if len(raw) == 0:
            continue
        frame, x, s = segment_features(fused, start, end)
        filt = hf.run(x, s, raw)
        lanes = frame_rotation(frame)
        ref = np.array([model_position(lanes, f) for f in filt])
        np.testing.assert_allclose(np.array(got[k]), ref, rtol=0, atol=1e-9)
        raw_w = np.array([model_position(lanes, r) for r in raw])
        moved = max(moved, float(np.abs(ref - raw_w).max()))
    assert moved > 1e-3  # the filter changed what is published


def test_uvloop_gives_the_same_outputs(engine: StepEngine, session, replayed, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """The runtime on uvloop (its default where installed) emits what it emits on asyncio's loop."""
    monkeypatch.setenv("HOOV_EDGE_LOOP", "uvloop")
    assert event_loop.loop_name().startswith("uvloop")
    res = event_loop.run(replay_through_runtime(session, engine, speed=None))
    a, b = res.pipeline, replayed.pipeline
    assert len(a.poses) == len(b.poses) > 0 and a.stats.pinches == b.stats.pinches
    for x, y in zip(a.poses, b.poses, strict=True):
        assert (x.t, x.source, x.segment, x.pos, x.quat) == (y.t, y.source, y.segment, y.pos, y.quat)
        assert (x.model_pose is None) == (y.model_pose is None)
        if x.model_pose is not None:
            np.testing.assert_array_equal(x.model_pose, y.model_pose)
    assert res.client.poses == replayed.client.poses


@pytest.mark.parametrize("direct", [True, False])
def test_paced_replay_equals_offline_evaluation(engine: StepEngine, direct: bool) -> None:
    """A paced replay (as a live link: messages straight into the merge, or through the queue) gives
    the offline evaluation's model outputs too."""
    short = simulate_session(13, SimConfig(duration=8.0))
    cfg = PipelineConfig(keep_outputs=True, direct=direct)
    res = asyncio.run(replay_through_runtime(short, engine, speed=8.0, config=cfg))
    p = res.pipeline
    assert p.stats.imu_samples == len(short.imu) and p.tracker.fusion.stats["late_frames"] == 0
    off = offline_poses(engine, offline_fused(short))
    assert sum(len(x) for x in off) > 0
    _assert_model_poses_equal(p, off)
    assert (res.transport._sink is None) and len(res.client.poses) == p.stats.poses_out


def test_out_of_view_pose_rate_and_blend(replayed) -> None:  # type: ignore[no-untyped-def]
    poses = replayed.pipeline.poses
    hoov_t = np.array([o.t for o in poses if o.source == "hoov"])
    segs = {o.segment for o in poses if o.source == "hoov"}
    for k in segs:
        ts = np.array([o.t for o in poses if o.source == "hoov" and o.segment == k])
        if len(ts) > 10:
            assert np.median(np.diff(ts)) <= 1 / 90  # >= 90 Hz out of view
    assert len(hoov_t)
    # re-acquisition does not jump: the first headset pose after a HOOV run starts at the HOOV pose
    for i in range(1, len(poses)):
        if poses[i - 1].source == "hoov" and poses[i].source == "headset":
            jump = np.linalg.norm(np.subtract(poses[i].pos, poses[i - 1].pos))
            assert jump < 0.05, jump


def test_lane_helpers_match_fusion(engine: StepEngine) -> None:
    rng = np.random.default_rng(0)
    for _ in range(20):
        frame = F.handoff_frame(rng.normal(size=3), rng.normal(size=4))
        pose9 = rng.normal(size=9)
        ref_pos, _ = F.decode_pose(frame, pose9)
        np.testing.assert_allclose(model_position(frame_rotation(frame), pose9), ref_pos, atol=1e-12)
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        p = rng.normal(size=3)
        np.testing.assert_allclose(pinch_point_lanes(tuple(p), tuple(q)), F.pinch_point(p, q), atol=1e-12)


def test_no_model_only_forwards_headset(session) -> None:  # type: ignore[no-untyped-def]
    res = asyncio.run(
        replay_through_runtime(session, None, speed=None, config=PipelineConfig(keep_outputs=True))
    )
    p = res.pipeline
    assert p.stats.poses_out > 0 and all(o.source == "headset" for o in p.poses)
    assert p.tracker.stats.lost_no_model >= 1
    assert p.stats.pinches == len(res.client.pinches)


def test_headset_that_vanishes_mid_replay_does_not_stall_the_runtime(engine: StepEngine) -> None:
    from hoov_edge.headset.client import HeadsetClient, frames_from_session
    from hoov_edge.headset.server import HeadsetServer
    from hoov_edge.runtime.pipeline import Pipeline
    from hoov_edge.transport.replay import ReplayTransport

    short = simulate_session(12, SimConfig(duration=5.0))

    async def body() -> Pipeline:
        server = HeadsetServer(port=0)
        await server.start()
        pipe = Pipeline(ReplayTransport(short, speed=None), engine=engine, server=server)
        client = HeadsetClient(server.url, clock="stream")
        await client.connect()
        while pipe._primary is None:
            await asyncio.sleep(0.01)
        run = asyncio.create_task(pipe.run())
        frames = frames_from_session(short)
        await client.replay(frames[: len(frames) // 3], speed=None, end=False)
        await client.send_raw("{ junk")  # junk mid-stream: an error reply, nothing else
        await asyncio.sleep(0.2)
        assert client._ws is not None
        client._ws.transport.abort()  # gone without a goodbye
        await asyncio.wait_for(run, timeout=20.0)
        await server.stop()
        return pipe

    pipe = asyncio.run(body())
    assert pipe.stats.imu_samples == len(short.imu)
    assert pipe.stats.headset_frames > 0


def test_a_slow_wristband_gets_the_pinch_rate_warning(
    engine: StepEngine, caplog: pytest.LogCaptureFixture
) -> None:
    """A 100 Hz wristband: the transient pinch detector cannot see its band, so the runtime says so (log
    and ``stats.pinch_warning``) and names the gated mode; with ``--pinch-mode gated`` it does not. (No
    model here: the shipped 427 Hz networks refuse a 100 Hz stream; a network trained at 100 Hz would
    not.)"""
    from hoov_edge.runtime.cli import pipeline_config

    slow = simulate_session(5, SimConfig(duration=3.0, imu_rate=100.0))
    caplog.set_level(logging.WARNING)  # whatever level an earlier test left the root logger at
    for mode, warned in ((None, True), ("gated", False)):
        caplog.clear()
        cfg = pipeline_config(mode)
        assert cfg.tracker.fusion.pinch.mode == (mode or "transient")
        res = asyncio.run(replay_through_runtime(slow, None, speed=None, config=cfg))
        w = res.pipeline.stats.pinch_warning
        assert (w is not None) == warned
        assert any("pinch-mode gated" in r.getMessage() for r in caplog.records) == warned
    fast = simulate_session(5, SimConfig(duration=2.0))
    assert asyncio.run(replay_through_runtime(fast, engine, speed=None)).pipeline.stats.pinch_warning is None


def test_haptic_active_batches_fire_no_pinch() -> None:
    """The wristband flags the IMU batches its own actuator shook (HAPTIC_ACTIVE): no pinch event fires on
    them, so a knock cannot confirm itself; the others still fire, and each one held back is counted."""
    from dataclasses import replace

    from hoov_edge.runtime.pipeline import Pipeline
    from hoov_edge.transport.codec import IMU_FLAG_HAPTIC_ACTIVE
    from hoov_edge.transport.replay import ReplayTransport, wire_schedule

    s = simulate_session(31, SimConfig(duration=20.0))
    t = np.asarray(s.imu.t)

    async def run(flag_at: list[float]) -> Pipeline:
        tr = ReplayTransport(s, speed=None)
        for te in flag_at:  # the batches within 20 ms of each time
            for b in range(len(tr.batches)):
                if abs(float(t[min(4 * b, len(t) - 1)]) - te) < 0.02:
                    tr.batches[b] = replace(tr.batches[b], flags=tr.batches[b].flags | IMU_FLAG_HAPTIC_ACTIVE)
        tr.schedule = wire_schedule(tr.hello, tr.batches, tr.hello_every_s)
        pipe = Pipeline(tr, engine=None, config=PipelineConfig(keep_outputs=True))
        await pipe.run()
        return pipe

    clean = event_loop.run(run([]))
    times = [e.t - clean.transport.stream_offset for e in clean.pinch_events]  # type: ignore[attr-defined]
    assert len(times) >= 2 and clean.tracker.fusion.pinch.suppressed == 0
    one = event_loop.run(run(times[:1]))
    assert one.stats.pinches == len(times) - 1 and one.tracker.fusion.pinch.suppressed == 1
    assert [round(e.t, 6) for e in one.pinch_events] == [round(e.t, 6) for e in clean.pinch_events[1:]]
    every = event_loop.run(run(times))
    assert every.stats.pinches == 0 and every.tracker.fusion.pinch.suppressed == len(times)


def test_the_fusion_takes_its_rails_from_the_hello_as_offline_from_the_meta(engine: StepEngine) -> None:
    """A band at +-2 g: the replay's HELLO says so (the session's meta states it), the runtime's EKF flags
    the samples at its rails, and it still equals the offline evaluation, which reads the meta. The same
    session fused with the default +-8 g rails gives other poses, so the rails did reach both paths."""
    from dataclasses import replace

    from hoov_edge.fusion.ekf import GRAVITY

    base = simulate_session(13, SimConfig(duration=8.0))
    raw = np.clip(base.imu.raw_acc, -8191, 8191)  # +-2 g at the session's 8 g sensitivity (peaks ~2.9 g)
    sens = float(base.meta["device"]["acc_sensitivity"])
    imu = replace(base.imu, raw_acc=raw.astype(np.int16), acc=raw * sens)
    meta = dict(base.meta, device=dict(base.meta["device"], acc_full_scale_g=2))
    short = replace(base, imu=imu, meta=meta)
    res = asyncio.run(replay_through_runtime(short, engine, speed=None))
    p = res.pipeline
    assert res.transport.hello.accel_fs_g == 2 and res.transport.imu_ranges == (2.0, 2000.0)
    ekf = p.tracker.fusion.ekf
    assert ekf.config.acc_range == 2 * GRAVITY
    assert ekf.stats["acc_saturated"] > 0
    fused = offline_fused(short)
    assert fused.stats["ekf_acc_saturated"] == ekf.stats["acc_saturated"]
    _assert_model_poses_equal(p, offline_poses(engine, fused))
    plain = offline_fused(replace(short, meta=base.meta))  # states 8 g: the default rails
    assert plain.stats["ekf_acc_saturated"] == 0
    assert not np.array_equal(plain.ekf_quat, fused.ekf_quat)


def test_a_replay_reads_the_imu_through_the_calibrations_its_session_states(
    engine: StepEngine, tmp_path: Path
) -> None:
    """A session stating gyro and accelerometer calibrations (``meta.device.gyro_correction``,
    ``acc_correction``): the replay's fusion reads the IMU through them and equals the offline
    evaluation, which reads the meta; without them both give other poses. ``record`` writes the
    runtime's calibrations into the recording's meta."""
    from dataclasses import replace

    from hoov_edge.data.session import read_session
    from hoov_edge.fusion.pipeline import acc_correction_of, gyro_correction_of
    from hoov_edge.runtime.pipeline import Pipeline
    from hoov_edge.runtime.recorder import Recorder
    from hoov_edge.transport.replay import ReplayTransport

    p_cal = [[1.008, 0.004, -0.003], [0.004, 0.992, 0.002], [-0.003, 0.002, 0.995]]
    base = simulate_session(13, SimConfig(duration=8.0))
    a_cal = {
        "matrix": [[0.996, 0.002, 0.0], [0.002, 1.003, 0.0], [0.0, 0.0, 1.001]],
        "offset_m_s2": [0.1, -0.2, 0.05],
    }
    device = dict(base.meta["device"], gyro_correction=p_cal, acc_correction=a_cal)
    short = replace(base, meta=dict(base.meta, device=device))
    res = asyncio.run(replay_through_runtime(short, engine, speed=None))
    p = res.pipeline
    assert p.tracker.fusion.config.gyro_correction == tuple(tuple(r) for r in p_cal)
    a_exp = (tuple(tuple(r) for r in a_cal["matrix"]), tuple(a_cal["offset_m_s2"]))
    assert p.tracker.fusion.config.acc_correction == a_exp
    fused = offline_fused(short)
    _assert_model_poses_equal(p, offline_poses(engine, fused))
    plain = offline_fused(base)
    assert not np.array_equal(plain.ekf_quat, fused.ekf_quat)
    rec = Recorder(tmp_path / "rec.mcap")
    transport = ReplayTransport(short)
    Pipeline(transport, recorder=rec)
    rec.device(transport.hello)
    rec.close()
    meta = read_session(tmp_path / "rec.mcap").meta
    assert gyro_correction_of(meta) == tuple(tuple(r) for r in p_cal)
    assert acc_correction_of(meta) == a_exp


def test_a_band_that_ignores_the_full_scale_config_is_given_up_on(engine: StepEngine) -> None:
    """``imu_full_scale`` with a band that never answers the CONFIG (the replay's "wristband" records
    commands and does not act on them): the runtime asks ``config_tries`` times, ``hello_retry_s`` apart,
    dropping the samples meanwhile (counted), then keeps the band's +-8 g, with its rails, and tracks on.
    A scale the protocol cannot carry is refused when the pipeline is made."""
    from hoov_edge.fusion.ekf import GRAVITY
    from hoov_edge.runtime.pipeline import Pipeline
    from hoov_edge.transport.codec import ConfigCommand
    from hoov_edge.transport.replay import ReplayTransport

    short = simulate_session(13, SimConfig(duration=8.0))
    cfg = PipelineConfig(keep_outputs=True, imu_full_scale=(16, 2000), config_tries=2, hello_retry_s=0.5)
    res = asyncio.run(replay_through_runtime(short, engine, speed=None, config=cfg))
    p = res.pipeline
    sent = [c for c in res.transport.commands if isinstance(c, ConfigCommand)]
    assert len(sent) == p.stats.configs_sent == 2 and p.stats.config_refused == 0
    assert (sent[0].accel_fs_g, sent[0].gyro_fs_dps, sent[0].samples_per_frame) == (16, 2000, 4)
    dropped = p.stats.samples_before_full_scale
    assert 0.9 * 427 <= dropped <= 1.6 * 427  # ~1 s: two tries 0.5 s apart, then given up
    assert p.stats.imu_samples == len(short.imu) - dropped
    assert p.tracker.fusion.ekf.config.acc_range == 8 * GRAVITY and p.tracker.stats.steps > 0
    with pytest.raises(ValueError, match="imu_full_scale"):
        Pipeline(ReplayTransport(short), config=PipelineConfig(imu_full_scale=(3, 2000)))


def test_a_band_that_refuses_the_full_scale_keeps_its_own_and_streams_at_once() -> None:
    """A band (FAKE: a replay whose "wristband" answers a CONFIG with ACK status BAD_PARAM) that refuses
    ``imu_full_scale``: one CONFIG, no retry, the band's +-8 g kept with its rails, and only the samples
    up to the refusal dropped; ``run``'s end line says so."""
    from hoov_edge.fusion.ekf import GRAVITY
    from hoov_edge.headset.server import HeadsetServer
    from hoov_edge.runtime.cli import full_scale_line
    from hoov_edge.runtime.live import Runtime
    from hoov_edge.transport.codec import ACK_BAD_PARAM, Ack, ConfigCommand
    from hoov_edge.transport.replay import ReplayTransport

    class RefusingBand(ReplayTransport):
        async def send(self, msg):  # type: ignore[no-untyped-def]
            if isinstance(msg, ConfigCommand):
                self._deliver(Ack(cmd_type=msg.TYPE, cmd_id=msg.id, status=ACK_BAD_PARAM, t_rx=0, t_start=0))
            return await super().send(msg)

    short = simulate_session(13, SimConfig(duration=6.0))

    async def body() -> Runtime:
        cfg = PipelineConfig(imu_full_scale=(16, 2000))
        rt = Runtime(RefusingBand(short, speed=4.0), False, server=HeadsetServer(port=0), config=cfg)
        await rt.start()
        await rt.run(on_status=None)
        return rt

    p = asyncio.run(body()).pipeline
    assert p.stats.configs_sent == 1 and p.stats.config_refused == 1
    assert p.tracker.fusion.ekf.config.acc_range == 8 * GRAVITY
    assert 0 < p.stats.samples_before_full_scale < 0.3 * 427  # dropped only until the refusal came back
    assert p.stats.imu_samples == len(short.imu) - p.stats.samples_before_full_scale
    assert "refused by the band" in full_scale_line(p)
