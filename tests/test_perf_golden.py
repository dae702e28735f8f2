"""Bit-identity guard for the performance work on the per-sample path (fusion, tracker, pipeline, replay).

``tests/data/perf_golden.npz`` was generated from the code *before* any speed change (training data are
prepared with ``fuse_session`` and the runtime must keep giving the very same features: train/serve
equality is a contract). Every array produced here must equal the stored one bit for bit.

Covered: ``fuse_session`` on the runtime's view of a short simulated session (all per-sample outputs,
the tracked-frame history, stats, the X/S features of each out-of-view segment); the same fusion as a
stream (``StreamingFusion.push_imu`` with frames pushed in time order, X rows from
``begin_out_of_view``); a synthetic stream with the EKF's and the pinch detector's edge cases (rest,
NaN/inf samples, duplicate and backwards timestamps, a gap, saturation, impacts); and a full
``replay_through_runtime`` with the fixture model (every pose, pinch and counter; the raw model positions,
and ``replay_filtered_pos``, the positions the runtime publishes through the hand-off filter).

Regenerate ONLY from code whose outputs are known to be the reference:
``python3 tests/test_perf_golden.py --regenerate`` (from the stored inputs; ``--resimulate`` simulates
them again, which on another CPU may differ in the last bit).
"""

from __future__ import annotations

import asyncio
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

GOLDEN = Path(__file__).parent / "data" / "perf_golden.npz"
SEED, DURATION = 31, 5.0


# The session's wire-level inputs are stored in the golden file and the session is rebuilt from them:
# simulate_session uses numpy's sin/cos/exp, whose SIMD kernels (AVX2 vs AVX-512) may differ in the last
# bit between machines, while everything downstream (fusion: + - * / sqrt only) must not.
INPUT_KEYS = (
    "in_imu_t", "in_raw_acc", "in_raw_gyro", "in_sens", "in_head_t", "in_head_pos", "in_head_quat",
    "in_hand_t", "in_hand_pos", "in_hand_quat", "in_hand_tracked",
)  # fmt: skip
# replay outputs computed from the fixture graph's (onnxruntime) float32 results
MODEL_KEYS = (
    "replay_step_pose", "replay_pose_pos", "replay_pose_pinch", "replay_pinch_point", "replay_filtered_pos",
)  # fmt: skip


def _simulated_inputs() -> dict[str, np.ndarray]:
    from hoov_edge.sim.generator import SimConfig, simulate_session

    s = simulate_session(SEED, SimConfig(duration=DURATION))
    dev = s.meta["device"]
    return {
        "in_imu_t": np.asarray(s.imu.t, np.float64),
        "in_raw_acc": np.asarray(s.imu.raw_acc, np.int16),
        "in_raw_gyro": np.asarray(s.imu.raw_gyro, np.int16),
        "in_sens": np.array([float(dev["acc_sensitivity"]), float(dev["gyro_sensitivity"])]),
        "in_head_t": np.asarray(s.head.t, np.float64),
        "in_head_pos": np.asarray(s.head.pos, np.float64),
        "in_head_quat": np.asarray(s.head.quat, np.float64),
        "in_hand_t": np.asarray(s.hand.t, np.float64),
        "in_hand_pos": np.asarray(s.hand.pos, np.float64),
        "in_hand_quat": np.asarray(s.hand.quat, np.float64),
        "in_hand_tracked": np.asarray(s.hand.tracked, bool),
    }


def _session(inp: dict[str, np.ndarray]) -> Any:
    from hoov_edge.data.session import HandStream, ImuStream, PoseStream, Session

    sa, sg = (float(v) for v in inp["in_sens"])
    raw_a, raw_g = inp["in_raw_acc"], inp["in_raw_gyro"]
    imu = ImuStream(t=inp["in_imu_t"], acc=raw_a * sa, gyro=raw_g * sg, raw_acc=raw_a, raw_gyro=raw_g)
    head = PoseStream(t=inp["in_head_t"], pos=inp["in_head_pos"], quat=inp["in_head_quat"])
    hand = HandStream(
        t=inp["in_hand_t"], pos=inp["in_hand_pos"], quat=inp["in_hand_quat"], tracked=inp["in_hand_tracked"]
    )
    return Session(
        imu=imu, head=head, hand=hand, meta={"device": {"acc_sensitivity": sa, "gyro_sensitivity": sg}}
    )


def _stats_arrays(prefix: str, stats: dict[str, Any]) -> dict[str, np.ndarray]:
    keys = sorted(stats)
    return {
        f"{prefix}_stat_names": np.array(keys),
        f"{prefix}_stat_values": np.array([int(stats[k]) for k in keys], np.int64),
    }


def _fused_arrays(prefix: str, fz: Any, full: bool = True) -> dict[str, np.ndarray]:
    names = ["ekf_quat", "wrist_quat", "pinch_score", "pinch_event", "mount_calibrated"]
    if full:
        names += [
            "mount_quat", "head_pos", "head_quat", "head_flag", "hand_tracked", "n_hist",
            "hist_t", "hist_wrist_pos", "hist_wrist_quat", "hist_head_pos", "hist_head_quat",
        ]  # fmt: skip
    else:
        names += ["head_flag"]
    out = {f"{prefix}_{n}": np.asarray(getattr(fz, n)) for n in names}
    out.update(_stats_arrays(prefix, fz.stats))
    return out


def _batch(session: Any) -> dict[str, np.ndarray]:
    from hoov_edge.fusion.pipeline import segment_features
    from hoov_edge.runtime.offline import offline_fused
    from hoov_edge.runtime.tracker import offline_segments

    fz = offline_fused(session)
    out = _fused_arrays("batch", fz)
    segs = offline_segments(fz)
    out["batch_segments"] = np.array(segs, np.int64).reshape(-1, 2)
    for k, (a, b) in enumerate(segs):
        _, x, s = segment_features(fz, a, b)
        out[f"batch_seg{k}_x"] = x
        out[f"batch_seg{k}_s"] = s
    return out


def _stream(session: Any) -> dict[str, np.ndarray]:
    """StreamingFusion fed in event order (frames as soon as they are due), X rows while out of view."""
    from hoov_edge.fusion.pipeline import StreamingFusion
    from hoov_edge.runtime.offline import runtime_inputs
    from hoov_edge.runtime.tracker import offline_segments

    t, acc, gyro, (ht, hp, hq), (wt, wp, wq, tr) = runtime_inputs(session)
    from hoov_edge.runtime.offline import offline_fused

    segs = offline_segments(offline_fused(session))
    starts = {a: b for a, b in segs}
    sf = StreamingFusion()
    lat = sf.config.resample.latency
    hi = wi = 0
    rows: dict[str, list[Any]] = {k: [] for k in ("q", "w", "hp", "hq", "flag", "tr", "ps", "pe")}
    xs: list[np.ndarray] = []
    ss: list[np.ndarray] = []
    end = -1
    tl, al, gl = t.tolist(), acc.tolist(), gyro.tolist()
    for i in range(len(tl)):
        while hi < len(ht) and ht[hi] + lat <= tl[i]:
            sf.push_head(ht[hi], hp[hi], hq[hi])
            hi += 1
        while wi < len(wt) and wt[wi] + lat <= tl[i]:
            sf.push_hand(wt[wi], wp[wi], wq[wi], bool(tr[wi]))
            wi += 1
        r = sf.push_imu(tl[i], al[i], gl[i])
        for k, v in zip(rows, (r.ekf_quat, r.wrist_quat, r.head_pos, r.head_quat, r.head_flag,
                               r.hand_tracked, r.pinch_score, r.pinch_event), strict=True):  # fmt: skip
            rows[k].append(v)
        if i in starts:
            _, s = sf.begin_out_of_view()
            ss.append(s)
            xs.append(sf.current_x())
            end = starts[i]
        elif sf.out_of_view:
            assert r.x is not None
            xs.append(r.x)
        if sf.out_of_view and i + 1 == end:
            sf.end_out_of_view()
    # per-sample outputs are compared with the batch reference (the same pipeline; saves space)
    out = {f"stream_{k}": np.asarray(v) for k, v in rows.items()}
    out["stream_x"] = np.asarray(xs, np.float32).reshape(-1, 21)
    out["stream_s"] = np.asarray(ss, np.float32)
    out.update(_stats_arrays("stream", sf.all_stats()))
    return out


def _edge_inputs(session: Any) -> tuple[Any, ...]:
    """A 2.8 s IMU stream with rest, bad samples, a gap, saturation and impacts (deterministic)."""
    from hoov_edge.runtime.offline import runtime_inputs

    _, _, _, head, hand = runtime_inputs(session)
    rng = np.random.default_rng(7)
    n = 1200
    t = 0.05 + np.arange(n) / 427.0
    t[700:] += 0.2  # a 0.2 s gap (> max_dt)
    t[300] = t[299]  # duplicate stamp
    t[450] = t[448]  # backwards
    acc = np.array([0.3, 9.7, -0.4]) + 0.01 * rng.standard_normal((n, 3))  # at rest (bias measured)
    gyro = np.array([0.004, -0.003, 0.002]) + 0.0005 * rng.standard_normal((n, 3))
    mov = slice(800, n)
    tm = t[mov].tolist()  # math.sin (libm), not numpy's SIMD kernels: the same floats on every machine
    gyro[mov] += np.array([(math.sin(3.0 * v), math.cos(2.0 * v), 0.5 * math.sin(5.0 * v)) for v in tm])
    acc[mov] += 2.0 * rng.standard_normal((n - 800, 3))
    acc[900, 1] = 70.0  # impact (beyond the innovation gate later)
    acc[950] = [0.0, 80.0, 0.0]  # saturated accelerometer
    gyro[1000, 2] = 40.0  # saturated gyro
    acc[1100, 0] = acc[1101, 0] = acc[1102, 0] = 30.0  # a tap for the pinch detector
    acc[400, 0] = np.nan
    gyro[500, 1] = np.inf
    t[600] = np.nan
    return t, acc, gyro, head, hand


def _edge(session: Any) -> dict[str, np.ndarray]:
    from hoov_edge.fusion.pipeline import fuse_session

    t, acc, gyro, head, hand = _edge_inputs(session)
    return _fused_arrays("edge", fuse_session(t, acc, gyro, *head, *hand), full=False)


def _replay(session: Any, model_dir: Path) -> dict[str, np.ndarray]:
    from hoov_edge.runtime.demo import replay_through_runtime
    from hoov_edge.runtime.engine import StepEngine
    from hoov_edge.runtime.pipeline import PipelineConfig

    engine = StepEngine.from_dir(model_dir)
    raw = PipelineConfig(keep_outputs=True)
    raw.tracker.handoff_filter = None  # the golden's replay keys were stored before the hand-off filter
    res = asyncio.run(replay_through_runtime(session, engine, speed=None, config=raw))
    filtered = asyncio.run(replay_through_runtime(session, StepEngine.from_dir(model_dir), speed=None))
    probe = StepEngine.from_dir(model_dir)  # the graph on fixed inputs: is this onnxruntime the reference's?
    rng = np.random.default_rng(0)
    probe.reset(rng.standard_normal((5, 18)).astype(np.float32))
    ort_probe = np.stack([probe.step(rng.standard_normal((8, 21)).astype(np.float32)) for _ in range(4)])
    p = res.pipeline
    poses = p.poses
    steps = [o for o in poses if o.model_pose is not None]
    out = {
        "replay_pose_t": np.array([o.t for o in poses], np.float64),
        "replay_pose_src": np.array([o.source == "hoov" for o in poses], bool),
        "replay_pose_pos": np.array([o.pos for o in poses], np.float64).reshape(-1, 3),
        # the runtime's default: the positions published through the hand-off filter
        "replay_filtered_pos": np.array([o.pos for o in filtered.pipeline.poses], np.float64).reshape(-1, 3),
        "replay_pose_quat": np.array([o.quat for o in poses], np.float64).reshape(-1, 4),
        "replay_pose_pinch": np.array([o.pinch_point for o in poses], np.float64).reshape(-1, 3),
        "replay_pose_since": np.array(
            [np.nan if o.since_handoff is None else o.since_handoff for o in poses], np.float64
        ),
        "replay_pose_seg": np.array([o.segment for o in poses], np.int64),
        "replay_step_pose": np.array([o.model_pose for o in steps], np.float64).reshape(-1, 9),
        "replay_step_t": np.array([o.t for o in steps], np.float64),
        "replay_ort_probe": np.asarray(ort_probe, np.float64),
        "replay_pinch_t": np.array([e.t for e in p.pinch_events], np.float64),
        "replay_pinch_point": np.array([e.point for e in p.pinch_events], np.float64).reshape(-1, 3),
        "replay_pinch_score": np.array([e.score for e in p.pinch_events], np.float64),
        "replay_counts": np.array(
            [
                p.stats.imu_samples,
                p.stats.poses_out,
                p.stats.pinches,
                p.stats.haptics_sent,
                p.stats.late_frames,
                p.stats.nonfinite_samples,
                p.tracker.stats.steps,
                p.tracker.stats.handoffs,
                p.tracker.stats.reacquired,
                len(res.client.poses),
                len(res.client.pinches),
                len(res.transport.commands),
            ],
            np.int64,
        ),
    }
    out.update(_stats_arrays("replay_fusion", p.tracker.fusion.all_stats()))
    return out


# streaming per-sample outputs -> the batch golden arrays they must equal
STREAM_AS_BATCH = {
    "stream_q": "batch_ekf_quat", "stream_w": "batch_wrist_quat", "stream_hp": "batch_head_pos",
    "stream_hq": "batch_head_quat", "stream_flag": "batch_head_flag", "stream_tr": "batch_hand_tracked",
    "stream_ps": "batch_pinch_score", "stream_pe": "batch_pinch_event",
}  # fmt: skip


def compute_all(model_dir: Path, inputs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    s = _session(inputs)
    out: dict[str, np.ndarray] = dict(inputs)
    for part in (_batch(s), _stream(s), _edge(s), _replay(s, model_dir)):
        out.update(part)
    return out


@pytest.fixture(scope="module")
def golden() -> dict[str, np.ndarray]:
    with np.load(GOLDEN) as z:
        return {k: z[k] for k in z.files}


@pytest.fixture(scope="module")
def computed(
    tmp_path_factory: pytest.TempPathFactory, golden: dict[str, np.ndarray]
) -> dict[str, np.ndarray]:
    from hoov_edge.testing.testmodel import build_test_model

    inputs = {k: golden[k] for k in INPUT_KEYS}
    return compute_all(build_test_model(tmp_path_factory.mktemp("model")), inputs)


def test_golden_keys_match(computed: dict[str, np.ndarray], golden: dict[str, np.ndarray]) -> None:
    assert sorted(set(computed) - set(STREAM_AS_BATCH)) == sorted(golden)
    assert all(k in golden for k in INPUT_KEYS)


@pytest.mark.parametrize("part", ["batch", "stream", "edge", "replay"])
def test_bit_identical_to_golden(
    part: str, computed: dict[str, np.ndarray], golden: dict[str, np.ndarray]
) -> None:
    pairs = [(k, k) for k in golden if k.startswith(part + "_")]
    if part == "stream":
        pairs += list(STREAM_AS_BATCH.items())
    assert pairs
    # onnxruntime's float32 kernels depend on the CPU (AVX2 / AVX-512 code paths): where the fixture graph
    # does not reproduce the reference's outputs on fixed inputs, the model-derived arrays can only be
    # close; every other array (fusion, features, timing, counts, tracker decisions) stays bit-exact
    ort_same = np.array_equal(computed["replay_ort_probe"], golden["replay_ort_probe"])
    for k, ref in pairs:
        want = golden[ref]
        got = computed[k].astype(want.dtype) if k in STREAM_AS_BATCH else computed[k]
        assert got.dtype == want.dtype, k
        if k in MODEL_KEYS and not ort_same:
            np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-6, err_msg=k)
        else:
            np.testing.assert_array_equal(got, want, err_msg=k, strict=True)


def test_inputs_are_the_simulated_session(golden: dict[str, np.ndarray]) -> None:
    """The stored inputs are simulate_session's (to the last bit where numpy's kernels match the machine
    that generated them; the fusion checks above do not depend on it)."""
    sim = _simulated_inputs()
    for k in INPUT_KEYS:
        assert sim[k].shape == golden[k].shape and sim[k].dtype == golden[k].dtype, k
        if golden[k].dtype == bool:
            np.testing.assert_array_equal(sim[k], golden[k], err_msg=k)
        else:  # int16 raw samples may move by one LSB when a float rounds the other way
            tol = {"atol": 1.0} if golden[k].dtype.kind == "i" else {"rtol": 1e-9, "atol": 1e-12}
            np.testing.assert_allclose(
                sim[k].astype(np.float64), golden[k].astype(np.float64), err_msg=k, **tol
            )


def test_golden_exercises_the_branches(golden: dict[str, np.ndarray]) -> None:
    """The stored reference must cover what the fast paths could break (else the guard is weak)."""

    def stat(prefix: str, name: str) -> int:
        names = golden[f"{prefix}_stat_names"].tolist()
        return int(golden[f"{prefix}_stat_values"][names.index(name)])

    for name in ("ekf_rest", "ekf_gaps", "ekf_skipped_dt", "ekf_skipped_nonfinite", "ekf_acc_saturated",
                 "ekf_gyro_saturated", "ekf_acc_innov_scaled", "pinch_events"):  # fmt: skip
        assert stat("edge", name) > 0, name
    assert stat("batch", "orientation_updates") > 0 and stat("batch", "ekf_ori_resets") > 0
    # (the scaled accelerometer innovation is exercised by the edge stream above: the batch session's
    # attitude no longer jumps once hand measurements stop re-applying earlier corrections)
    assert stat("batch", "mount_pairs") > 0
    assert len(golden["batch_segments"]) >= 1 and golden["stream_x"].shape[0] > 100
    assert golden["replay_step_pose"].shape[0] > 10 and golden["replay_pinch_t"].shape[0] > 0
    assert 0 in golden["batch_head_flag"] and int(golden["batch_pinch_event"].sum()) > 0


if __name__ == "__main__" and "--regenerate" in sys.argv:
    import tempfile

    from hoov_edge.testing.testmodel import build_test_model

    if "--resimulate" in sys.argv or not GOLDEN.exists():
        inputs = _simulated_inputs()
    else:
        with np.load(GOLDEN) as z:
            inputs = {k: z[k] for k in INPUT_KEYS}
    with tempfile.TemporaryDirectory() as td:
        computed_all = compute_all(build_test_model(td), inputs)
        arrs = {k: v for k, v in computed_all.items() if k not in STREAM_AS_BATCH}
    GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(GOLDEN, **arrs)
    print(f"wrote {GOLDEN} ({GOLDEN.stat().st_size / 1024:.0f} KiB, {len(arrs)} arrays)")
