"""The session file format: round trips, append-only crash safety, damage handling, MCAP interop."""

from __future__ import annotations

import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

from hoov_edge.data import (
    GroundTruth,
    HandStream,
    ImuStream,
    Label,
    PoseStream,
    Session,
    SessionFormatError,
    SessionWriter,
    orientation_eval_arrays,
    read_meta,
    read_session,
    write_session,
)
from hoov_edge.data.session import handoffs
from hoov_edge.sim import SimConfig, simulate_session


@pytest.fixture(scope="module")
def sim() -> Session:
    return simulate_session(21, SimConfig(duration=8.0))


def _assert_same(a: Session, b: Session) -> None:
    for name in ("t", "acc", "gyro", "raw_acc", "raw_gyro", "t_host"):
        x, y = getattr(a.imu, name), getattr(b.imu, name)
        assert (x is None) == (y is None), name
        if x is not None:
            np.testing.assert_array_equal(x, y)
    for stream in ("head", "hand"):
        sa, sb = getattr(a, stream), getattr(b, stream)
        for name in sa.__dataclass_fields__:
            x, y = getattr(sa, name), getattr(sb, name)
            assert (x is None) == (y is None), (stream, name)
            if x is not None:
                np.testing.assert_array_equal(x, y)
    assert (a.gt is None) == (b.gt is None)
    if a.gt is not None:
        for name in a.gt.__dataclass_fields__:
            np.testing.assert_array_equal(getattr(a.gt, name), getattr(b.gt, name))
    assert [lab.to_json() for lab in sorted(a.labels, key=lambda x: (x.t0, x.t1, x.kind))] == [
        lab.to_json() for lab in b.labels
    ]


def test_round_trip_simulated_session(tmp_path: Path, sim: Session) -> None:
    p = tmp_path / "s.mcap"
    write_session(p, sim, block_s=1.0)
    back = read_session(p)
    _assert_same(sim, back)
    assert back.meta["seed"] == 21 and back.meta["format_version"] == 1
    assert "truncated_at" not in back.meta
    assert read_meta(p)["body"]["id"] == sim.meta["body"]["id"]


def test_live_recording_without_ground_truth(tmp_path: Path) -> None:
    n = 500
    t = 100.0 + np.arange(n) / 427.0
    p = tmp_path / "live.mcap"
    with SessionWriter(p, {"source": "live", "user": "u1"}, flush_every_s=0.2) as w:
        for a in range(0, n, 37):
            b = min(n, a + 37)
            w.write_imu(t[a:b], np.ones((b - a, 3)), np.zeros((b - a, 3)), t_host=t[a:b] + 0.004)
        ht = 100.0 + np.arange(80) / 72.0
        tracked = np.arange(80) % 20 < 12
        pos = np.where(tracked[:, None], 0.3, np.nan) * np.ones((80, 3))
        quat = np.where(tracked[:, None], [1.0, 0, 0, 0], np.nan)
        w.write_head(ht, np.zeros((80, 3)), np.tile([1.0, 0, 0, 0], (80, 1)))
        w.write_hand(ht, pos, quat, tracked)
        w.write_label("pinch", 100.5, phase="grab")
        w.update_meta({"duration_s": 1.17})
    s = read_session(p)
    assert s.gt is None and s.imu.raw_acc is None
    np.testing.assert_array_equal(s.imu.t, t)
    np.testing.assert_allclose(s.imu.t_host, t + 0.004)
    np.testing.assert_array_equal(s.hand.tracked, tracked)
    assert np.isnan(s.hand.pos[~tracked]).all() and np.isfinite(s.hand.pos[tracked]).all()
    assert s.meta["duration_s"] == 1.17 and s.meta["user"] == "u1"
    assert s.labels == [Label("pinch", 100.5, 100.5, {"phase": "grab"})]
    t_out, t_in = handoffs(s.hand)
    assert len(t_out) == 4 and len(t_in) == 3
    with pytest.raises(ValueError, match="no ground truth"):
        orientation_eval_arrays(s)


def test_the_haptic_column_round_trips_and_old_files_read_without_it(tmp_path: Path) -> None:
    t = np.arange(300) / 427.0
    flag = (np.arange(300) // 50) % 3 == 1
    p = tmp_path / "knock.mcap"
    with SessionWriter(p, {"source": "live"}) as w:
        for a in range(0, 300, 64):
            b = min(300, a + 64)
            w.write_imu(t[a:b], np.ones((b - a, 3)), np.zeros((b - a, 3)), haptic=flag[a:b])
    s = read_session(p)
    assert s.imu.haptic is not None and s.imu.haptic.dtype == np.bool_
    np.testing.assert_array_equal(s.imu.haptic, flag)
    q = tmp_path / "plain.mcap"
    with SessionWriter(q, {"source": "live"}) as w:
        w.write_imu(t, np.ones((300, 3)), np.zeros((300, 3)))
    assert read_session(q).imu.haptic is None
    with SessionWriter(tmp_path / "bad.mcap", {"source": "live"}) as w:
        with pytest.raises(ValueError, match="haptic"):
            w.write_imu(t, np.ones((300, 3)), np.zeros((300, 3)), haptic=flag[:10])


def test_crash_loses_at_most_the_unflushed_block(tmp_path: Path) -> None:
    p = tmp_path / "crash.mcap"
    w = SessionWriter(p, {"source": "live"}, flush_every_s=1e9, max_buffer_rows=10**9)
    t = np.arange(1000) / 427.0
    w.write_imu(t[:600], np.zeros((600, 3)), np.zeros((600, 3)))
    w.write_label("task", 0.1, 0.5, task="grab")
    w.flush()
    w.write_imu(t[600:], np.zeros((400, 3)), np.zeros((400, 3)))  # never flushed
    snapshot = tmp_path / "snapshot.mcap"
    shutil.copy(p, snapshot)  # the file as a crash would leave it
    w.close()
    with pytest.warns(UserWarning, match="read up to byte"):
        s = read_session(snapshot)
    assert len(s.imu) == 600 and s.meta["truncated_at"] == snapshot.stat().st_size
    assert "footer" in s.meta["truncated_reason"]
    assert [lab.kind for lab in s.labels] == ["task"]
    assert len(read_session(p).imu) == 1000


def test_truncated_file_reads_back_up_to_the_damage(tmp_path: Path, sim: Session) -> None:
    p = tmp_path / "full.mcap"
    write_session(p, sim, block_s=1.0)
    data = p.read_bytes()
    counts = []
    cut_at_meta_end = 200
    for frac in np.linspace(0.02, 0.98, 9):
        cut = int(len(data) * frac)
        q = tmp_path / f"cut{cut}.mcap"
        q.write_bytes(data[:cut])
        if cut < cut_at_meta_end:
            continue
        with warnings.catch_warnings(record=True) as rec:
            warnings.simplefilter("always")
            s = read_session(q)
        assert rec and "read up to byte" in str(rec[0].message)
        assert 0 < s.meta["truncated_at"] <= cut
        n = len(s.imu)
        counts.append(n)
        np.testing.assert_array_equal(s.imu.acc, sim.imu.acc[:n])
        assert s.gt is None or len(s.gt) == n
    assert counts == sorted(counts) and counts[-1] > counts[0]


def test_corrupt_chunk_is_detected_by_crc(tmp_path: Path, sim: Session) -> None:
    p = tmp_path / "c.mcap"
    write_session(p, sim, block_s=1.0)
    data = bytearray(p.read_bytes())
    pos = len(data) // 2
    data[pos] ^= 0xFF
    p.write_bytes(bytes(data))
    with pytest.warns(UserWarning):
        s = read_session(p)
    assert "CRC" in s.meta["truncated_reason"] or "corrupt" in s.meta["truncated_reason"]
    assert 0 < len(s.imu) < len(sim.imu)
    np.testing.assert_array_equal(s.imu.gyro, sim.imu.gyro[: len(s.imu)])


def test_not_a_session_file(tmp_path: Path) -> None:
    for content in (b"", b"hello world", b"\x89MCAP0\r\n" + b"\x00" * 3):
        p = tmp_path / "bad.mcap"
        p.write_bytes(content)
        with pytest.raises(SessionFormatError):
            read_session(p)
    cut = tmp_path / "cut.mcap"
    with SessionWriter(cut, {"source": "live"}) as w:
        w.write_imu(np.zeros(5), np.zeros((5, 3)), np.zeros((5, 3)))
    cut.write_bytes(cut.read_bytes()[:60])  # inside the metadata record
    with pytest.raises(SessionFormatError, match="before the session metadata"):
        read_session(cut)
    newer = tmp_path / "newer.mcap"
    with SessionWriter(newer, {}) as w:
        w.update_meta({"format_version": 99})
    with pytest.raises(SessionFormatError, match="newer"):
        read_session(newer)
    with pytest.raises(FileNotFoundError):
        read_session(tmp_path / "missing.mcap")


def test_writer_rejects_bad_input(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="JSON"):
        SessionWriter(tmp_path / "m.mcap", {"x": object()})
    with SessionWriter(tmp_path / "w.mcap", {}) as w:
        with pytest.raises(ValueError, match="shape"):
            w.write_imu(np.zeros(3), np.zeros((3, 2)), np.zeros((3, 3)))
        with pytest.raises(ValueError, match="finite"):
            w.write_imu(np.array([0.0, np.nan]), np.zeros((2, 3)), np.zeros((2, 3)))
        with pytest.raises(ValueError, match="both"):
            w.write_imu(np.zeros(1), np.zeros((1, 3)), np.zeros((1, 3)), raw_acc=np.zeros((1, 3)))
        w.write_imu(np.zeros(1), np.zeros((1, 3)), np.zeros((1, 3)))
        with pytest.raises(ValueError, match="differ"):
            w.write_imu(np.ones(1), np.zeros((1, 3)), np.zeros((1, 3)), t_host=np.ones(1))
        with pytest.raises(ValueError, match="interval"):
            w.write_label("task", 2.0, 1.0)
    with pytest.raises(ValueError, match="closed"):
        w.flush()
    bad = Session(imu=ImuStream(np.zeros(3), np.zeros((3, 3)), np.zeros((2, 3))))
    with pytest.raises(SessionFormatError, match="gyro"):
        write_session(tmp_path / "b.mcap", bad)


def test_mcap_package_reads_our_files(tmp_path: Path, sim: Session) -> None:
    mcap_reader = pytest.importorskip("mcap.reader")
    p = tmp_path / "x.mcap"
    write_session(p, sim, block_s=2.0)
    rows: dict[str, int] = {}
    with open(p, "rb") as f:
        reader = mcap_reader.make_reader(f)
        assert reader.get_header().profile == "hoov-session"
        for _schema, channel, message in reader.iter_messages():
            if channel.message_encoding == "hoov-array-v1":
                from hoov_edge.data.session import _dtype_from_json

                dt = _dtype_from_json(_schema.data.decode())
                rows[channel.topic] = rows.get(channel.topic, 0) + len(message.data) // dt.itemsize
            else:
                rows[channel.topic] = rows.get(channel.topic, 0) + 1
        names = [m.name for m in reader.iter_metadata()]
    assert rows["/imu"] == len(sim.imu) == rows["/gt"]
    assert rows["/head"] == len(sim.head) and rows["/hand"] == len(sim.hand)
    assert rows["/labels"] == len(sim.labels)
    assert "hoov-session" in names


def test_orientation_eval_arrays(sim: Session) -> None:
    t, gyro, acc, q, mask = orientation_eval_arrays(sim)
    n = len(sim.imu)
    assert t.shape == (n,) and gyro.shape == (n, 3) and acc.shape == (n, 3) and q.shape == (n, 4)
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
    assert mask.dtype == bool and mask.mean() > 0.99
    # with only the wrist quaternion and the mount, the fallback must still work (hand rigid case)
    assert sim.gt is not None
    no_imu_q = Session(
        imu=sim.imu,
        gt=GroundTruth(sim.gt.t, sim.gt.wrist_pos, sim.gt.wrist_quat),
        meta={"device": {"mount_quat_wrist": [1.0, 0.0, 0.0, 0.0]}},
    )
    q2 = orientation_eval_arrays(no_imu_q)[3]
    np.testing.assert_allclose(np.abs(np.sum(q2 * sim.gt.wrist_quat, axis=1)), 1.0, atol=1e-9)


def test_pose_stream_shapes_validated() -> None:
    s = Session(
        imu=ImuStream(np.zeros(2), np.zeros((2, 3)), np.zeros((2, 3))),
        head=PoseStream(np.zeros(2), np.zeros((2, 3)), np.zeros((2, 3))),
    )
    with pytest.raises(SessionFormatError, match=r"head\.quat"):
        s.validate()
    s2 = Session(
        imu=ImuStream(np.zeros(2), np.zeros((2, 3)), np.zeros((2, 3))),
        hand=HandStream(np.zeros(2), np.zeros((2, 3)), np.zeros((2, 4)), np.zeros(3, bool)),
    )
    with pytest.raises(SessionFormatError, match="tracked"):
        s2.validate()
