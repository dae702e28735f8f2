"""Tracker state machine on a simulated session fed in time order: hand-off / re-acquisition,
NaN/inf samples (clean reset, never a NaN out), stream gaps, mismatched model metadata."""

from __future__ import annotations

import asyncio
import math
import shutil
from pathlib import Path

import numpy as np
import onnx
import pytest

from hoov_edge.data.session import Session
from hoov_edge.fusion.pipeline import ImuBlock
from hoov_edge.headset.client import frames_from_session
from hoov_edge.runtime.engine import ModelError, ModelMismatchError, StepEngine
from hoov_edge.runtime.pipeline import Pipeline, PipelineConfig
from hoov_edge.runtime.tracker import IN_VIEW, LOST, OUT_OF_VIEW, PinchHit, PoseOut, Tracker
from hoov_edge.sim.generator import SimConfig, simulate_session
from hoov_edge.testing.testmodel import build_test_model
from hoov_edge.transport.replay import ReplayTransport


@pytest.fixture(scope="module")
def model_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_test_model(tmp_path_factory.mktemp("model"))


@pytest.fixture(scope="module")
def session():  # type: ignore[no-untyped-def]
    return simulate_session(21, SimConfig(duration=15.0))


def feed(tracker: Tracker, session, corrupt=None, hits=None):  # type: ignore[no-untyped-def]
    """Frames and IMU samples in time order (frames first at equal times); ``corrupt(i, acc, gyro)``;
    ``hits``: a list that collects ``(sample index, pinch hit)``."""
    frames = frames_from_session(session)
    t, acc, gyro = session.imu.t, session.imu.acc.copy(), session.imu.gyro.copy()
    outs, states = [], []
    j = 0
    for i in range(len(t)):
        while j < len(frames) and frames[j].t <= t[i]:
            f = frames[j]
            outs += tracker.on_frame(f.t, f.head, f.hand_tracked, f.hand)
            j += 1
        a, w = tuple(acc[i]), tuple(gyro[i])
        if corrupt is not None:
            a, w = corrupt(i, a, w)
        o, h = tracker.on_imu(float(t[i]), a, w)
        if o is not None:
            outs.append(o)
        if h is not None and hits is not None:
            hits.append((i, h))
        states.append(tracker.state)
    return outs, states


def test_handoff_and_reacquire_cycle(model_dir: Path, session) -> None:  # type: ignore[no-untyped-def]
    tr = Tracker(StepEngine.from_dir(model_dir))
    outs, states = feed(tr, session)
    assert OUT_OF_VIEW in states and IN_VIEW in states
    assert tr.stats.handoffs >= 2 and tr.stats.reacquired >= 1 and tr.stats.steps > 50
    hoov = [o for o in outs if o.source == "hoov"]
    assert hoov and all(o.since_handoff is not None and o.since_handoff >= 0 for o in hoov)
    steps = [o for o in hoov if o.model_pose is not None]
    assert [o.step for o in steps if o.segment == 0] == list(range(len([o for o in steps if o.segment == 0])))


def test_nan_and_inf_samples_reset_cleanly(model_dir: Path, session) -> None:  # type: ignore[no-untyped-def]
    tr0 = Tracker(StepEngine.from_dir(model_dir))
    _, states0 = feed(tr0, session)
    out_idx = [i for i, s in enumerate(states0) if s == OUT_OF_VIEW]
    bad = {out_idx[len(out_idx) // 3], out_idx[len(out_idx) // 3] + 1, out_idx[2 * len(out_idx) // 3]}

    def corrupt(i: int, a: tuple, w: tuple) -> tuple[tuple, tuple]:
        if i in bad:
            return (math.nan, a[1], a[2]), (w[0], math.inf, w[2])
        return a, w

    tr = Tracker(StepEngine.from_dir(model_dir))
    outs, states = feed(tr, session, corrupt)
    assert tr.stats.nan_resets >= 1
    assert LOST in states
    # after a reset the tracker comes back when the hand is seen again, and runs further segments
    first_lost = states.index(LOST)
    assert IN_VIEW in states[first_lost:]
    for o in outs:
        assert all(math.isfinite(v) for v in (*o.pos, *o.quat, *o.pinch_point)), o
    assert tr.fusion.ekf.stats["skipped_nonfinite"] == len(bad)


def feed_blocks(
    tracker: Tracker, session: Session, bad: set[int], seed: int = 0
) -> tuple[list[PoseOut], list[tuple[int, PinchHit]], list[tuple[int, str]]]:
    """As :func:`feed`, the samples in blocks of 1..12 (frames between blocks, as the runtime's merge
    hands them over: a frame due inside a block splits it); ``bad``: samples made NaN / inf."""
    frames = frames_from_session(session)
    t, acc, gyro = session.imu.t.tolist(), session.imu.acc.copy(), session.imu.gyro.copy()
    for i in bad:
        acc[i, 0], gyro[i, 1] = math.nan, math.inf
    imu = np.concatenate([acc, gyro], axis=1)
    rng = np.random.default_rng(seed)
    outs, hits, states = [], [], []
    i = j = 0
    while i < len(t):
        b = min(len(t), i + int(rng.integers(1, 13)))
        blk = ImuBlock(t[i:b], imu[i:b])
        k = 0
        while k < b - i:
            while j < len(frames) and frames[j].t <= t[i + k]:
                f = frames[j]
                outs += [(i + k, o) for o in tracker.on_frame(f.t, f.head, f.hand_tracked, f.hand)]
                j += 1
            m = k + 1
            while m < b - i and not (j < len(frames) and frames[j].t <= t[i + m]):
                m += 1
            o2, h2 = tracker.on_block(blk, k, m)
            outs += [(i + q, o) for q, o in o2]
            hits += [(i + q, h) for q, h in h2]
            states.append((i + m - 1, tracker.state))  # the state after the last sample of the call
            k = m
        i = b
    return [o for _, o in sorted(outs, key=lambda x: x[0])], hits, states


@pytest.mark.parametrize("nan", [False, True])
def test_blocks_equal_samples(model_dir: Path, session: Session, nan: bool) -> None:
    """The tracker fed blocks gives the poses (every field), pinches, hand-off samples and statistics of
    the tracker fed one sample at a time, bit for bit."""
    tr0 = Tracker(StepEngine.from_dir(model_dir))
    _, states0 = feed(tr0, session)
    out_idx = [i for i, s in enumerate(states0) if s == OUT_OF_VIEW]
    bad = {out_idx[len(out_idx) // 3], out_idx[len(out_idx) // 3] + 1, out_idx[2 * len(out_idx) // 3]}
    bad = bad if nan else set()

    def corrupt(i: int, a: tuple, w: tuple) -> tuple[tuple, tuple]:
        return ((math.nan, a[1], a[2]), (w[0], math.inf, w[2])) if i in bad else (a, w)

    ref = Tracker(StepEngine.from_dir(model_dir))
    hits: list = []
    outs, states = feed(ref, session, corrupt, hits)
    tr = Tracker(StepEngine.from_dir(model_dir))
    bouts, bhits, bstates = feed_blocks(tr, session, bad)

    def key(o: PoseOut) -> tuple[object, ...]:
        mp = None if o.model_pose is None else o.model_pose.tobytes()
        return (o.t, o.source, o.pos, o.quat, o.pinch_point, o.since_handoff, o.segment, o.step, mp)

    assert [key(o) for o in bouts] == [key(o) for o in outs] and len(outs) > 500
    assert [(i, h.t, h.point, h.source, h.score) for i, h in bhits] == [
        (i, h.t, h.point, h.source, h.score) for i, h in hits
    ]
    assert [st for _, st in bstates] == [states[i] for i, _ in bstates] and OUT_OF_VIEW in states
    assert tr.stats == ref.stats and (tr.stats.nan_resets > 0) == nan
    assert tr.fusion.all_stats() == ref.fusion.all_stats()


def test_long_gap_out_of_view_goes_lost(model_dir: Path, session) -> None:  # type: ignore[no-untyped-def]
    tr = Tracker(StepEngine.from_dir(model_dir))
    frames = frames_from_session(session)
    t, acc, gyro = session.imu.t, session.imu.acc, session.imu.gyro
    j = 0
    for i in range(len(t)):
        while j < len(frames) and frames[j].t <= t[i]:
            f = frames[j]
            tr.on_frame(f.t, f.head, f.hand_tracked, f.hand)
            j += 1
        tr.on_imu(float(t[i]), tuple(acc[i]), tuple(gyro[i]))
        if tr.state == OUT_OF_VIEW:
            tr.gap(int(0.5 * 427))  # half a second lost on the link
            break
    assert tr.state == LOST and tr.stats.gap_resets == 1


def _retag(src: Path, dst: Path, **props: str) -> Path:
    dst.mkdir(parents=True, exist_ok=True)
    for name in ("init.onnx", "step.onnx"):
        m = onnx.load(str(src / name))
        kv = {p.key: p.value for p in m.metadata_props}
        kv.update(props)
        del m.metadata_props[:]
        for k, v in kv.items():
            e = m.metadata_props.add()
            e.key, e.value = k, v
        onnx.save(m, str(dst / name))
    return dst


def test_mismatched_model_metadata_is_a_clear_error_at_start(
    model_dir: Path, tmp_path: Path, session
) -> None:  # type: ignore[no-untyped-def]
    eng = StepEngine.from_dir(_retag(model_dir, tmp_path / "layout", **{"hoov.feature_layout": "7"}))
    with pytest.raises(ModelMismatchError, match="feature layout 7"):
        Tracker(eng)
    eng = StepEngine.from_dir(_retag(model_dir, tmp_path / "rate", **{"hoov.sample_rate": "200"}))
    pipe = Pipeline(ReplayTransport(session, speed=None), engine=eng, config=PipelineConfig(lockstep=False))
    with pytest.raises(ModelMismatchError, match="sample rate 200 Hz"):
        asyncio.run(pipe.run())
    # a paced replay hands its messages straight to the pipeline (Transport.set_sink): the error raised
    # in the transport's task still comes out of run(), and nothing after the HELLO was merged
    paced = ReplayTransport(session, speed=50.0)
    pipe = Pipeline(paced, engine=eng, config=PipelineConfig(lockstep=False))
    with pytest.raises(ModelMismatchError, match="sample rate 200 Hz"):
        asyncio.run(asyncio.wait_for(pipe.run(), 10.0))
    assert pipe.stats.imu_samples == 0 and paced._sink is None
    # metadata that contradicts the graph itself is caught when the engine loads it
    with pytest.raises(ModelError, match=r"input x must be \(1, 16, 21\)"):
        StepEngine.from_dir(_retag(model_dir, tmp_path / "step", **{"hoov.step_samples": "16"}))
    shutil.rmtree(tmp_path / "layout")


def test_no_nan_from_a_model_that_outputs_nan(model_dir: Path, tmp_path: Path, session) -> None:  # type: ignore[no-untyped-def]
    """A graph whose pose turns NaN: the tracker drops to LOST instead of emitting it."""
    from onnx import numpy_helper

    d = tmp_path / "nan"
    d.mkdir()
    shutil.copy(model_dir / "init.onnx", d / "init.onnx")
    m = onnx.load(str(model_dir / "step.onnx"))
    for init in m.graph.initializer:
        if init.name == "b_o":
            arr = numpy_helper.to_array(init).copy()
            arr[0] = np.nan
            init.CopyFrom(numpy_helper.from_array(arr, "b_o"))
    onnx.save(m, str(d / "step.onnx"))
    tr = Tracker(StepEngine.from_dir(d))
    outs, states = feed(tr, session)
    assert tr.stats.bad_outputs >= 1 and LOST in states
    assert all(math.isfinite(v) for o in outs for v in (*o.pos, *o.quat))


@pytest.mark.filterwarnings("ignore:overflow encountered in cast")
def test_head_poses_beyond_float32_go_lost_at_hand_off_not_crash(model_dir: Path, session) -> None:  # type: ignore[no-untyped-def]
    """A head position finite in float64 but beyond float32 (1e39 m; the headset protocol now refuses
    |p| > 1e4 m, the Python API does not) makes the network's S input inf: the hand-off goes LOST and
    counts it instead of raising out of the engine."""
    from dataclasses import replace

    pos = session.head.pos.copy()
    pos[:, 0] = 1e39
    far = replace(session, head=replace(session.head, pos=pos))
    tr = Tracker(StepEngine.from_dir(model_dir))
    outs, states = feed(tr, far)
    assert all(math.isfinite(v) for o in outs for v in o.pos)
    assert tr.stats.bad_handoffs >= 1 and tr.stats.steps == 0
    assert OUT_OF_VIEW not in states and LOST in states
