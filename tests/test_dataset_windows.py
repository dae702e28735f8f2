"""Window extraction (hoov_edge.data.dataset): the runtime's hand-off rule, X/S/targets from the fusion
pipeline, FOV augmentation from the same motion, the .npz cache and bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hoov_edge.data import write_session
from hoov_edge.data.dataset import (
    STEP,
    DatasetError,
    FileSource,
    SimSource,
    WindowSet,
    augment_fovs,
    build_windows,
    concat,
    find_sessions,
    fovs_for_split,
    normalisation_stats,
    out_of_view_segments,
    session_windows,
    sim_sources,
    source_split,
    split_indices,
    training_windows,
    windows_for,
)
from hoov_edge.fusion import features as F
from hoov_edge.fusion.pipeline import fuse_session, segment_features
from hoov_edge.sim import SimConfig, simulate_session

DUR = 14.0


@pytest.fixture(scope="module")
def session():  # type: ignore[no-untyped-def]
    return simulate_session(11, SimConfig(duration=DUR))


@pytest.fixture(scope="module")
def fused(session):  # type: ignore[no-untyped-def]
    s = session
    return fuse_session(
        s.imu.t, s.imu.acc, s.imu.gyro, s.head.t, s.head.pos, s.head.quat,
        s.hand.t, s.hand.pos, s.hand.quat, s.hand.tracked,
    )  # fmt: skip


@pytest.fixture(scope="module")
def windows(session):  # type: ignore[no-untyped-def]
    return session_windows(session, source="s11")


def test_segments_follow_the_runtime_rule(fused) -> None:  # type: ignore[no-untyped-def]
    from hoov_edge.runtime.tracker import offline_segments

    segs = out_of_view_segments(fused)
    assert segs, "the session should leave the FOV at least once"
    assert segs == offline_segments(fused)
    for a, b in segs:
        assert not fused.hand_tracked[a] and fused.hand_tracked[a - 1]
        assert not fused.hand_tracked[a:b].any()


def test_windows_are_the_pipeline_features(session, fused, windows) -> None:  # type: ignore[no-untyped-def]
    segs = [(a, b) for a, b in out_of_view_segments(fused) if (b - a) >= STEP]
    assert len(windows) == len(segs) > 0
    for w, (a, b) in zip(windows, segs, strict=True):
        k = (b - a) // STEP
        frame, x, s = segment_features(fused, a, a + k * STEP)
        np.testing.assert_array_equal(w.x, x)
        np.testing.assert_array_equal(w.s, s)
        assert w.x.shape == (k * STEP, F.X_DIM) and w.target.shape == (k, 9)
        emit = a + STEP * np.arange(k) + STEP - 1
        y = F.encode_target(frame, session.gt.wrist_pos[emit], session.gt.wrist_quat[emit])
        np.testing.assert_allclose(w.target, y, atol=1e-6)
        pos, _ = F.decode_pose(w.frame, w.target)
        np.testing.assert_allclose(pos, session.gt.wrist_pos[emit], atol=1e-5)
        np.testing.assert_allclose(w.t_tok, session.imu.t[emit] - session.imu.t[a], atol=1e-6)
        assert w.meta["start"] == a and w.meta["body"] == session.meta["body"]["id"]


def test_fov_augmentation_uses_the_same_motion(session, windows) -> None:  # type: ignore[no-untyped-def]
    narrow = session_windows(session, fov="90", source="s11")
    assert narrow.info[0]["fov"] == "90" if len(narrow) else True
    # a narrower FOV keeps the hand out of view at least as long in total
    assert narrow.total_tokens >= windows.total_tokens
    # the same motion: every target of the narrow set is the ground truth at its emit sample
    for w in narrow:
        emit = w.meta["start"] + STEP * np.arange(w.n_tokens) + STEP - 1
        pos, _ = F.decode_pose(w.frame, w.target)
        np.testing.assert_allclose(pos, session.gt.wrist_pos[emit], atol=1e-5)
    fovs = augment_fovs(SimSource(3), 3, seed=1)
    assert fovs[0] == "full" and all(40 <= int(f) <= 120 for f in fovs[1:])
    assert fovs == augment_fovs(SimSource(3), 3, seed=1) != augment_fovs(SimSource(4), 3, seed=1)
    assert fovs_for_split(SimSource(3), "val") == ["full"]


def test_events_point_into_their_windows(windows) -> None:  # type: ignore[no-untyped-def]
    for w, j, kind in windows.events.tolist():
        assert 0 <= w < len(windows) and 0 <= j < int(windows.n_tokens[w]) and 0 <= kind < 3


def test_windowset_subset_concat_roundtrip(windows, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    both = concat([windows, windows])
    assert len(both) == 2 * len(windows) and both.total_tokens == 2 * windows.total_tokens
    back = both.subset(range(len(windows), 2 * len(windows)))
    np.testing.assert_array_equal(back.x, windows.x)
    np.testing.assert_array_equal(back.events, windows.events)
    p = tmp_path / "w.npz"
    windows.save(p, key={"a": 1})
    again = WindowSet.load(p, key={"a": 1})
    np.testing.assert_array_equal(again.y, windows.y)
    assert again.info == windows.info
    with pytest.raises(DatasetError, match="cache key"):
        WindowSet.load(p, key={"a": 2})
    p.write_bytes(p.read_bytes()[:100])
    with pytest.raises(DatasetError, match="not a readable window file"):
        WindowSet.load(p)
    (tmp_path / "t.npz").write_text("hello")
    with pytest.raises(DatasetError):
        WindowSet.load(tmp_path / "t.npz")


def test_cache_hits_and_rebuilds_damaged_files(session, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    f = tmp_path / "data" / "s.mcap"
    f.parent.mkdir()
    write_session(f, session)
    src = FileSource(str(f))
    cache = tmp_path / "cache"
    a = windows_for(src, "full", cache_dir=cache)
    files = list(cache.glob("*.npz"))
    assert len(files) == 1 and "cache_hits" not in a.stats
    b = windows_for(src, "full", cache_dir=cache)
    assert b.stats.get("cache_hits") == 1
    np.testing.assert_array_equal(a.x, b.x)
    files[0].write_bytes(b"garbage")
    c = windows_for(src, "full", cache_dir=cache)
    assert "cache_hits" not in c.stats
    np.testing.assert_array_equal(a.x, c.x)
    header = json.loads(bytes(np.load(files[0])["header"]).decode())
    assert header["key"]["fov"] == "full" and header["key"]["fusion"]["ekf"]


def test_bad_input(tmp_path: Path, session) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(DatasetError, match="no session files"):
        find_sessions(tmp_path)
    with pytest.raises(DatasetError, match="no such data folder"):
        find_sessions(tmp_path / "nope")
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n" + b"x" * 50)
    ws = build_windows([FileSource(str(bad))], ["full"])
    assert len(ws) == 0 and ws.stats["bad_sources"] == 1
    assert "bad.mcap" in build_windows.last_errors[0]  # type: ignore[attr-defined]
    from dataclasses import replace

    with pytest.raises(DatasetError, match="no ground truth"):
        session_windows(replace(session, gt=None))
    with pytest.raises(DatasetError, match="FOV"):
        session_windows(session, fov="10")
    with pytest.raises(DatasetError, match="no windows"):
        normalisation_stats(WindowSet.empty())


def test_normalisation_and_splits(windows) -> None:  # type: ignore[no-untyped-def]
    st = normalisation_stats(windows)
    assert st["x_mean"].shape == (21,) and st["s_std"].shape == (18,) and st["y_std"].shape == (9,)
    assert all(np.all(np.isfinite(v)) for v in st.values()) and all(
        np.all(st[k] > 0) for k in st if "std" in k
    )
    np.testing.assert_allclose(st["x_mean"], windows.x.mean(0), rtol=1e-4, atol=1e-5)
    idx = split_indices(windows)
    assert sum(len(v) for v in idx.values()) == len(windows)


def test_sim_sources_and_training_split() -> None:
    srcs = sim_sources(6, seed=5, sessions_per_body=2, duration=8.0)
    assert [s.seed for s in srcs] == [5 * 1000003 + i for i in range(6)]
    assert dict(srcs[1].config)["body_seed"] == dict(srcs[0].config)["body_seed"]
    splits = [source_split(s) for s in srcs]
    assert splits[0] == splits[1] and splits[2] == splits[3]
    s0 = srcs[0].load()
    assert s0.meta["body"]["id"] == f"body-{dict(srcs[0].config)['body_seed']}"
    # training_windows: the val split goes to validation only; no body in both
    tr, va = training_windows(srcs[:4], n_aug=0)
    assert not {d["body"] for d in tr.info} & {d["body"] for d in va.info}
