"""hoov-edge import: every format on small files the tests write, clock alignment, frames, 427 Hz
resampling, bad input (missing columns, non-monotonic / duplicate timestamps, NaN and malformed rows, a
file damaged part-way, memory bounded by the block size), and evaluate on what was recorded."""

from __future__ import annotations

import json
import re
import shutil
import struct
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from hoov_edge import geometry as g
from hoov_edge.cli import main
from hoov_edge.data import read_session
from hoov_edge.data.importers.core import (
    ImportFailed,
    ImportOptions,
    Schedule,
    estimate_clock_offset,
    write_recording,
)
from hoov_edge.data.importers.csvlayout import csv_streams
from hoov_edge.sim import SimConfig, simulate_session

OFFSET = 0.137  # s: the IMU clock runs this much behind the ground truth's in the written files


@pytest.fixture(scope="module")
def sim():  # type: ignore[no-untyped-def]
    return simulate_session(11, SimConfig(duration=24.0, imu_rate=400.0))


def _write(path: Path, header: str, rows: np.ndarray, fmt: str = "%.9g") -> None:
    np.savetxt(path, rows, delimiter=",", header=header, comments="", fmt=fmt)


def _to_zup(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    inv = g.quat_conj(g.Q_ZUP_TO_YUP)
    return g.quat_rotate(inv, p), g.quat_mul(inv, q)


def _csv_folder(sim, d: Path, *, headset: bool = True, gt_every: int = 3) -> Path:  # type: ignore[no-untyped-def]
    """The sim session in the csv layout: IMU at 400 Hz on a clock OFFSET s behind, gt at ~133 Hz in a
    z-up world and millimetres, the recorded headset streams."""
    d.mkdir(parents=True, exist_ok=True)
    imu = np.column_stack([sim.imu.t - OFFSET, sim.imu.acc, np.degrees(sim.imu.gyro)])
    _write(d / "imu.csv", "t,ax,ay,az,gx,gy,gz", imu)
    p, q = _to_zup(sim.gt.imu_pos[::gt_every], sim.gt.imu_quat[::gt_every])
    _write(d / "gt.csv", "t,px,py,pz,qw,qx,qy,qz", np.column_stack([sim.gt.t[::gt_every], p * 1000, q]))
    if headset:
        hp, hq = _to_zup(sim.head.pos, sim.head.quat)
        _write(d / "head.csv", "t,px,py,pz,qw,qx,qy,qz", np.column_stack([sim.head.t, hp * 1000, hq]))
        wp, wq = _to_zup(sim.hand.pos, sim.hand.quat)
        tr = sim.hand.tracked.astype(float)
        wp[~sim.hand.tracked] = np.nan
        _write(
            d / "hand.csv", "t,tracked,px,py,pz,qw,qx,qy,qz", np.column_stack([sim.hand.t, tr, wp * 1000, wq])
        )
    return d


def _import(*args: str) -> int:
    return main(["import", *args])


def test_clock_offset_recovered_from_angular_rate(sim) -> None:  # type: ignore[no-untyped-def]
    d, peak = estimate_clock_offset(
        sim.imu.t - OFFSET, sim.imu.gyro, sim.gt.t, sim.gt.imu_quat, max_lag_s=1.0
    )
    assert abs(d - OFFSET) < 0.003
    assert peak > 0.9
    d0, _ = estimate_clock_offset(sim.imu.t, sim.imu.gyro, sim.gt.t, sim.gt.imu_quat, max_lag_s=1.0)
    assert abs(d0) < 0.003


def test_csv_layout_import_round_trip(sim, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    src = _csv_folder(sim, tmp_path / "rec")
    out = tmp_path / "rec.mcap"
    rc = _import(
        "csv", str(src), "-o", str(out), "--user", "lab-u1", "--world", "zup", "--length-unit", "mm",
        "--gyro-unit", "deg/s", "--max-lag", "1", "--json",
    )  # fmt: skip
    assert rc == 0
    rep = json.loads(capsys.readouterr().out)
    assert abs(rep["clock"]["imu_offset_s"] - OFFSET) < 0.003
    assert rep["headset"] == "recorded"
    s = read_session(out)
    assert s.meta["user"] == "lab-u1" and s.meta["split"] == "test" and s.meta["source"] == "import"
    assert abs(1.0 / np.median(np.diff(s.imu.t)) - 427.0) < 0.01  # resampled 400 -> 427 Hz
    # ground truth at the new samples = the simulator's truth at those instants (y-up world, metres)
    ok = np.all(np.isfinite(s.gt.wrist_pos), axis=1)
    assert ok.mean() > 0.95
    ref_p = np.column_stack([np.interp(s.imu.t[ok], sim.gt.t, sim.gt.imu_pos[:, k]) for k in range(3)])
    assert np.max(np.linalg.norm(s.gt.wrist_pos[ok] - ref_p, axis=1)) < 0.005
    ang = g.quat_angle(
        s.gt.imu_quat[ok], sim.gt.imu_quat[np.searchsorted(sim.gt.t, s.imu.t[ok]).clip(0, len(sim.gt.t) - 1)]
    )
    assert np.median(np.degrees(ang)) < 1.0
    # the IMU resampled onto the ground truth's clock: gyro magnitude agrees with the sim's at those times
    wi = np.interp(s.imu.t, sim.imu.t, np.linalg.norm(sim.imu.gyro, axis=1))
    assert np.corrcoef(wi, np.linalg.norm(s.imu.gyro, axis=1))[0, 1] > 0.99
    # headset streams converted to y-up metres
    assert np.allclose(s.head.pos, sim.head.pos, atol=1e-6)
    assert np.array_equal(s.hand.tracked, sim.hand.tracked)


def _bad_imu(d: Path) -> dict[str, int]:
    """An imu.csv with duplicate and backwards timestamps, NaN rows and malformed lines; expected counts."""
    t = np.arange(4000) / 400.0
    v = np.column_stack(
        [np.zeros((4000, 2)), np.full(4000, 9.81), 0.3 * np.sin(t)[:, None] * np.ones((1, 3))]
    )
    lines = ["t,ax,ay,az,gx,gy,gz"] + [",".join(f"{x:.6f}" for x in (t[i], *v[i])) for i in range(4000)]
    lines[101] = lines[100]  # duplicate
    lines[200] = lines[150]  # backwards
    lines[300] = "1.0,nan,0,9.81,0,0,0"  # NaN row (counted as non-finite before its time is looked at)
    lines[401] = lines[401].replace(",0.000000,", ",,", 1)  # empty cell -> NaN
    lines[500] = "garbage"
    lines[600] = "0.1,2,3"  # too few fields
    d.mkdir(parents=True, exist_ok=True)
    (d / "imu.csv").write_text("\n".join(lines) + "\n")
    return {"duplicate_t": 1, "backwards_t": 1, "nonfinite": 2, "bad_lines": 2}


def test_bad_rows_skipped_and_counted(tmp_path: Path) -> None:
    want = _bad_imu(tmp_path / "bad")
    streams, readers = csv_streams(tmp_path / "bad", block_rows=256)
    rep = write_recording(streams, ImportOptions(out=str(tmp_path / "b.mcap"), user="u", headset="none"), {})
    assert rep.skipped["imu"]["duplicate_t"] == want["duplicate_t"]
    assert rep.skipped["imu"]["backwards_t"] == want["backwards_t"]
    assert rep.skipped["imu"]["nonfinite"] == want["nonfinite"]
    assert readers["imu"].bad_lines == want["bad_lines"]
    s = read_session(tmp_path / "b.mcap")
    assert np.all(np.diff(s.imu.t) > 0) and np.all(np.isfinite(s.imu.acc))
    assert abs(s.imu.t[-1] - 3999 / 400.0) < 0.01  # nothing after the bad rows was lost


def test_missing_columns_is_a_clear_error(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    d = tmp_path / "m"
    d.mkdir()
    (d / "imu.csv").write_text("t,ax,ay,az,gx,gy\n0,0,0,9.8,0,0\n")
    assert _import("csv", str(d), "-o", str(tmp_path / "m.mcap"), "--user", "u") == 2
    err = capsys.readouterr().err
    assert "missing column(s) gz" in err and "imu.csv" in err
    assert not (tmp_path / "m.mcap").exists()


def test_damaged_part_way_keeps_the_session_up_to_it(sim, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    src = _csv_folder(sim, tmp_path / "dmg", headset=False)
    raw = (src / "imu.csv").read_bytes()
    cut = len(raw) // 2
    (src / "imu.csv").write_bytes(raw[:cut] + b"\xff\xfe\x00garbage\x00" * 3 + b"\n" + raw[cut : cut + 40])
    streams, _ = csv_streams(src, block_rows=1024)
    rep = write_recording(
        streams,
        ImportOptions(out=str(tmp_path / "d.mcap"), user="u", world="zup", length_unit="mm", max_lag_s=1.0),
        {},
    )
    s = read_session(tmp_path / "d.mcap")
    n_half = int(np.searchsorted(sim.imu.t - OFFSET, sim.imu.t[len(sim.imu.t) // 2] - OFFSET))
    assert s.duration > 0.45 * sim.duration  # everything before the damage is there
    assert s.duration < 0.55 * sim.duration and n_half > 0  # it stops at the damage
    assert rep.stopped is not None and "imu.csv" in rep.stopped and s.meta["import"]["stopped"] == rep.stopped
    assert len(s.gt) == len(s.imu) and rep.imu_samples_out == len(s.imu)


def test_memory_is_bounded_by_the_block_size(tmp_path: Path) -> None:
    """Peak traced Python memory of an import with 2048-row blocks: 8k and 40k IMU rows need about the
    same (the rows are streamed, never all held)."""

    def peak(n: int) -> int:
        d = tmp_path / f"big{n}"
        d.mkdir()
        t = np.arange(n) / 427.0
        rows = np.column_stack([t, np.zeros((n, 2)), np.full(n, 9.81), np.zeros((n, 3))])
        _write(d / "imu.csv", "t,ax,ay,az,gx,gy,gz", rows, fmt="%.6f")
        del rows, t
        streams, _ = csv_streams(d, block_rows=2048)
        tracemalloc.start()
        try:
            opts = ImportOptions(out=str(d / "o.mcap"), user="u", headset="none", align_s=2.0)
            rep = write_recording(streams, opts, {}, block_rows=2048)
            _, pk = tracemalloc.get_traced_memory()
        finally:
            tracemalloc.stop()
        assert abs(rep.imu_samples_out - n) <= 1
        return pk

    small, large = peak(8_000), peak(40_000)
    assert large < 1.25 * small + 500_000, (small, large)
    assert large - small < 32_000 * 7 * 8  # less than the extra rows themselves as float64


def _broad_arrays(a: int = 286 * 40, b: int = 286 * 80) -> dict[str, np.ndarray]:
    """40 s of a shipped BROAD trial (inside its movement phase), as arrays of the BROAD layout."""
    z = np.load(Path(__file__).parent.parent / "data" / "broad" / "10_undisturbed_slow_translation_A.npz")
    keys = ("imu_acc", "imu_gyr", "opt_quat", "opt_pos", "movement", "sampling_rate")
    return {k: np.asarray(z[k])[a:b] if np.ndim(z[k]) else np.asarray(z[k]) for k in keys}


@pytest.mark.parametrize("suffix", [".npz", ".mat"])
def test_broad_trial_import(tmp_path: Path, suffix: str) -> None:
    d = _broad_arrays()
    p = tmp_path / f"trial{suffix}"
    if suffix == ".npz":
        np.savez(p, **d)
    else:
        from scipy.io import savemat

        savemat(p, {k: np.atleast_2d(v) if np.ndim(v) == 0 else v for k, v in d.items()})
    out = tmp_path / "t.mcap"
    assert _import("broad", str(p), "-o", str(out), "--user", "broad-10") == 0
    s = read_session(out)
    assert abs(1.0 / np.median(np.diff(s.imu.t)) - 427.0) < 0.01
    assert s.meta["headset"]["kind"] == "synthetic" and len(s.head) > 0
    n_out = sum(1 for lab in s.labels if lab.kind == "out_of_view")
    assert n_out >= 3
    # inside each imposed interval the hand is untracked, ground truth present in y-up metres
    lab = next(lab for lab in s.labels if lab.kind == "out_of_view")
    inside = (s.hand.t >= lab.t0 + 0.02) & (s.hand.t < lab.t1 - 0.02)
    assert inside.any() and not s.hand.tracked[inside].any()
    q_enu = d["opt_quat"][5]
    i = int(np.argmin(np.abs(s.imu.t - 5 / float(d["sampling_rate"]))))
    assert np.degrees(g.quat_angle(s.gt.imu_quat[i], g.quat_mul(g.Q_ZUP_TO_YUP, q_enu))) < 2.0
    assert np.allclose(
        s.meta["device"]["mount_quat_wrist"], g.quat_normalize(s.meta["device"]["mount_quat_wrist"])
    )


def test_motive_csv_import(sim, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    src = _csv_folder(sim, tmp_path / "m", headset=False)
    k = slice(None, None, 4)
    p, q = sim.gt.imu_pos[k], sim.gt.imu_quat[k]
    rows = [
        "Format Version,1.23,Take Name,t1,Capture Frame Rate,106.75,Rotation Type,Quaternion,"
        "Length Units,Millimeters,Coordinate Space,Global",
        "",
        ",Type,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body",
        ",Name,other,wrist,wrist,wrist,wrist,wrist,wrist,wrist",
        ",ID,2,1,1,1,1,1,1,1",
        ",,Rotation,Rotation,Rotation,Rotation,Rotation,Position,Position,Position",
        "Frame,Time (Seconds),X,X,Y,Z,W,X,Y,Z",
    ]
    for i in range(len(p)):
        cells = [str(i), f"{sim.gt.t[k][i]:.6f}", "0"] + [
            f"{v:.7f}" for v in (q[i, 1], q[i, 2], q[i, 3], q[i, 0])
        ]
        cells += [f"{v * 1000:.4f}" for v in p[i]]
        if 300 <= i < 320:  # occluded
            cells[3:] = [""] * 7
        rows.append(",".join(cells))
    (tmp_path / "take.csv").write_text("\n".join(rows) + "\n")
    out = tmp_path / "m.mcap"
    args = ["mocap-csv", str(tmp_path / "take.csv"), "--imu", str(src / "imu.csv"), "--rigid-body", "wrist"]
    assert _import(*args, "-o", str(out), "--user", "u", "--gyro-unit", "deg/s", "--max-lag", "1") == 0
    s = read_session(out)
    ok = np.all(np.isfinite(s.gt.wrist_pos), axis=1)
    assert 0.8 < ok.mean() < 1.0  # the occluded frames are "not seen", nothing bridged across them
    ref = np.column_stack([np.interp(s.imu.t[ok], sim.gt.t, sim.gt.imu_pos[:, j]) for j in range(3)])
    assert np.median(np.linalg.norm(s.gt.wrist_pos[ok] - ref, axis=1)) < 0.003
    assert _import(*args[:-1], "elbow", "-o", str(tmp_path / "x.mcap"), "--user", "u") == 2


def _write_c3d(path: Path, labels: list[str], pts: np.ndarray, rate: float) -> None:
    """A minimal C3D (Intel, float) with POINT:LABELS / UNITS: what a motion-capture system writes."""
    n_frames, n_pts, _ = pts.shape

    def param(name: str, gid: int, dtype: int, dims: list[int], data: bytes) -> bytes:
        nb = name.encode()
        body = struct.pack("<bb", dtype, len(dims)) + bytes(dims) + data + b"\x00"
        return struct.pack("<bb", len(nb), gid) + nb + struct.pack("<h", len(body) + 2) + body

    grp = b"POINT"
    groups = struct.pack("<bb", len(grp), -1) + grp + struct.pack("<h", 3) + b"\x00"
    w = max(len(s) for s in labels)
    lab = b"".join(s.ljust(w).encode() for s in labels)
    params = groups + param("LABELS", 1, -1, [w, n_pts], lab) + param("UNITS", 1, -1, [2], b"mm")
    params += b"\x00\x00"
    pblock = struct.pack("<BBBB", 1, 0x50, 1, 84) + params
    pblock = pblock.ljust(512, b"\x00")
    hdr = bytearray(512)
    hdr[0], hdr[1] = 2, 0x50
    struct.pack_into("<HHHHH", hdr, 2, n_pts, 0, 1, n_frames, 0)
    struct.pack_into("<f", hdr, 12, -1.0)
    struct.pack_into("<HH", hdr, 16, 3, 0)  # data from block 3 (header, parameters, data)
    struct.pack_into("<f", hdr, 20, rate)
    data = np.concatenate([pts, np.zeros((n_frames, n_pts, 1))], axis=2).astype("<f4")
    path.write_bytes(bytes(hdr) + pblock + data.tobytes())


def test_c3d_import(sim, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    src = _csv_folder(sim, tmp_path / "c", headset=False)
    k = slice(None, None, 4)
    p, q = sim.gt.imu_pos[k], sim.gt.imu_quat[k]
    rate = 400.0 / 4
    o = p
    x = p + g.quat_rotate(q, np.array([0.05, 0, 0]))
    pl = p + g.quat_rotate(q, np.array([0, 0.04, 0]))
    zo, _ = _to_zup(o, q)
    zx, _ = _to_zup(x, q)
    zp, _ = _to_zup(pl, q)
    pts = np.stack([zo, zx, zp], axis=1) * 1000.0
    t0 = sim.gt.t[0]
    _write_c3d(tmp_path / "take.c3d", ["O", "XA", "PL"], pts, rate)
    out = tmp_path / "c.mcap"
    rc = _import(
        "c3d", str(tmp_path / "take.c3d"), "--imu", str(src / "imu.csv"), "--markers", "O,XA,PL",
        "-o", str(out), "--user", "u", "--gyro-unit", "deg/s", "--max-lag", "1",
        "--gt-offset", f"{t0:.9f}",
    )  # fmt: skip
    assert rc == 0
    s = read_session(out)
    ok = np.all(np.isfinite(s.gt.imu_quat), axis=1)
    assert ok.mean() > 0.9
    j = np.clip(np.searchsorted(sim.gt.t, s.imu.t[ok]), 0, len(sim.gt.t) - 1)
    assert np.median(np.degrees(g.quat_angle(s.gt.imu_quat[ok], sim.gt.imu_quat[j]))) < 1.5
    with pytest.raises(ImportFailed, match="no marker"):
        from hoov_edge.data.importers.mocap import c3d_stream

        c3d_stream(tmp_path / "take.c3d", ("O", "XA", "nope"))


def test_schedule_is_seeded_and_respects_may_start() -> None:
    t = np.arange(0, 60, 1 / 72)
    may = t > 20
    a = Schedule(3).tracked(t, may)
    b = Schedule(3).tracked(t, may)
    assert np.array_equal(a, b) and a[t <= 20].all() and not a.all()


def test_evaluate_scores_what_was_recorded(sim, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    src = _csv_folder(sim, tmp_path / "rec", headset=True)
    data = tmp_path / "data"
    data.mkdir()
    rc = _import(
        "csv", str(src), "-o", str(data / "r.mcap"), "--user", "lab-u1", "--split", "val", "--world", "zup",
        "--length-unit", "mm", "--gyro-unit", "deg/s", "--max-lag", "1",
    )  # fmt: skip
    assert rc == 0
    capsys.readouterr()
    # the default test split has no such session: the reason names the file and its split
    assert main(["evaluate", "--baselines-only", "--data", str(data)]) == 2
    assert "r.mcap: val" in capsys.readouterr().err
    assert main(["evaluate", "--baselines-only", "--data", str(data), "--split", "val", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert list(rep["fovs"]) == ["recorded"] and rep["fovs"]["recorded"]["windows"] >= 1
    # a simulator FOV on a recording: the per-file reason, not "no out-of-view interval"
    assert main(["evaluate", "--baselines-only", "--data", str(data), "--split", "val", "--fov", "120"]) == 2
    err = capsys.readouterr().err
    assert "needs the simulator's hand angles" in err and "r.mcap: r.mcap" not in err  # named once
    # an imposed schedule on top of the recorded tracking
    rc = main(
        [
            "evaluate",
            "--baselines-only",
            "--data",
            str(data),
            "--split",
            "val",
            "--fov",
            "imposed:1",
            "--json",
        ]
    )
    assert rc == 0
    assert json.loads(capsys.readouterr().out)["fovs"]["imposed:1"]["windows"] >= 1
    # windows fused from the recording (the cache) are scored as they are: FOV 'recorded'
    rc = main(
        ["evaluate", "--baselines-only", "--windows", str(data / ".hoov-cache"), "--split", "val", "--json"]
    )
    assert rc == 0
    fovs = json.loads(capsys.readouterr().out)["fovs"]
    assert next(iter(fovs)) == "recorded" and fovs["recorded"]["windows"] >= 1


def test_evaluate_checks_the_imu_rate(tmp_path: Path) -> None:
    from hoov_edge.data.dataset import DatasetError, session_windows

    s = simulate_session(5, SimConfig(duration=20.0, imu_rate=300.0))
    ws = session_windows(s, source="s300")
    assert ws.stats["resampled"] == 1 and len(ws) >= 1
    with pytest.raises(DatasetError, match="300"):
        session_windows(s, source="s300", rate_policy="error")


def test_broad_synthetic_head_sits_behind_along_the_forearm(tmp_path: Path) -> None:
    """The synthetic headset's "behind" runs along the recording's mean forearm direction (wrist +y,
    horizontal), so the wrist faces away from the head as a forearm does; ``--head-facing world`` keeps
    world +z. Both look at the mean hand from 0.35 m above."""
    from hoov_edge.data.importers.core import forearm_direction

    p = tmp_path / "trial.npz"
    np.savez(p, **_broad_arrays())
    heads = {}
    for facing in ("forearm", "world"):
        out = tmp_path / f"{facing}.mcap"
        args = ("broad", str(p), "-o", str(out), "--user", "broad-10", "--head-facing", facing)
        assert _import(*args) == 0
        s = read_session(out)
        h = s.meta["headset"]
        heads[facing] = s
        assert h["facing"] == facing and h["offset_right_up_behind_m"] == [0.0, 0.35, 0.45]
    s = heads["forearm"]
    d = forearm_direction(s.gt.wrist_quat)
    assert d is not None
    b = np.asarray(s.meta["headset"]["behind_axis"])
    assert np.degrees(np.arccos(np.clip(b @ d, -1, 1))) < 10.0  # the import's prefix vs the whole file
    centre = np.asarray(s.head.pos[0]) - 0.35 * np.array([0, 1, 0]) - 0.45 * b
    fin = np.all(np.isfinite(s.gt.wrist_pos), axis=1)
    assert np.linalg.norm(centre - s.gt.wrist_pos[fin].mean(axis=0)) < 0.05  # mean hand (prefix vs whole)
    assert np.allclose(heads["world"].meta["headset"]["behind_axis"], [0.0, 0.0, 1.0])
    # the forearm points away from the head in the head's yaw frame: +y of the wrist towards the head
    to_head = np.asarray(s.head.pos[0]) - s.gt.wrist_pos[fin].mean(axis=0)
    to_head[1] = 0.0
    assert float(to_head @ d) > 0.3
    # a forearm pointing straight up or down on average gives no direction
    up = g.quat_from_axis_angle(np.array([1.0, 0.0, 0.0]), 0.0)
    assert forearm_direction(np.tile(up, (5, 1))) is None
    assert forearm_direction(np.full((3, 4), np.nan)) is None


def test_mount_recorded_fuses_each_recording_with_its_stated_mount(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """``--mount recorded``: a recording's ``meta.device.mount_quat_wrist`` becomes its fixed mount;
    sources that state none are estimated."""
    from hoov_edge.data.dataset import FileSource, SimSource, mount_fusion, recorded_mount
    from hoov_edge.fusion.pipeline import FusionConfig

    p = tmp_path / "trial.npz"
    np.savez(p, **_broad_arrays())
    out = tmp_path / "t.mcap"
    assert _import("broad", str(p), "-o", str(out), "--user", "broad-10") == 0
    src = FileSource(out)
    q = recorded_mount(src)
    assert q is not None and np.allclose(q, read_session(out).meta["device"]["mount_quat_wrist"])
    per = mount_fusion("recorded")
    assert callable(per)
    assert per(src) == FusionConfig(fixed_mount=q)
    assert per(SimSource(1, ())) == FusionConfig()  # simulated: estimated
    assert mount_fusion(None) is None
    assert mount_fusion("box") == FusionConfig(fixed_mount=mount_fusion("box").fixed_mount)  # type: ignore[union-attr]

    def hold_rot(*mount: str) -> float:
        args = ["evaluate", "--baselines-only", "--data", str(tmp_path), "--split", "all", "--json", *mount]
        capsys.readouterr()
        assert main(args) == 0
        rep = json.loads(capsys.readouterr().out)
        return float(rep["fovs"]["recorded"]["results"]["hold-last"]["rot_mean_deg"])

    # the stated mount makes the fused wrist orientation that of the ground truth
    known, estimated = hold_rot("--mount", "recorded"), hold_rot()
    assert known < 2.0 and known < estimated


def test_synthetic_hand_tracking_latency_and_noise(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """``--hand-latency`` / ``--hand-noise``: the synthetic headset reports the ground-truth wrist pose that
    long before each frame's stamp, with white noise of that size; the schedule and the frames stay
    those of the ideal import (default). The meta states the model; bad values are one clear error."""
    p = tmp_path / "trial.npz"
    np.savez(p, **_broad_arrays())
    runs = {"ideal": (), "late": ("--hand-latency", "0.05"), "noisy": ("--hand-noise", "0.004,2")}
    s = {}
    for name, extra in runs.items():
        out = tmp_path / f"{name}.mcap"
        assert _import("broad", str(p), "-o", str(out), "--user", "broad-10", *extra) == 0
        s[name] = read_session(out)
    ideal, late, noisy = s["ideal"], s["late"], s["noisy"]
    assert ideal.meta["headset"]["hand_latency_s"] == 0.0
    assert ideal.meta["headset"]["hand_noise_m_deg"] == [0, 0]
    assert late.meta["headset"]["hand_latency_s"] == 0.05 and "latency" in late.meta["headset"]["hand"]
    ivals = [(lab.t0, lab.t1) for lab in ideal.labels if lab.kind == "out_of_view"]
    for other in (late, noisy):
        assert np.array_equal(other.hand.t, ideal.hand.t)
        assert [(lab.t0, lab.t1) for lab in other.labels if lab.kind == "out_of_view"] == ivals
    assert np.array_equal(noisy.hand.tracked, ideal.hand.tracked)
    # late: also untracked where the truth 50 ms earlier is missing (marker occlusion), nowhere else
    assert not np.any(late.hand.tracked & ~ideal.hand.tracked)
    assert 0 < np.sum(ideal.hand.tracked & ~late.hand.tracked) < 0.02 * len(ideal.hand.t)
    tr = late.hand.tracked

    def gt_at(t: np.ndarray) -> np.ndarray:
        return np.stack([np.interp(t, ideal.gt.t, ideal.gt.wrist_pos[:, k]) for k in range(3)], axis=1)

    step = 1.0 / 427.0  # the nearest resampled IMU row: within half a sample of the asked time
    t = ideal.hand.t[tr]
    ok = t > ideal.gt.t[0] + 0.1
    for lag in (0.0, 0.05, 0.05 + step):
        ok &= np.all(np.isfinite(gt_at(t - lag)), axis=1)

    def err(h, lag):  # type: ignore[no-untyped-def]
        return float(np.median(np.linalg.norm(h.hand.pos[tr][ok] - gt_at(t[ok] - lag), axis=1)))

    assert err(ideal, 0.0) < 0.002 and err(late, 0.05) < 0.002
    assert err(late, 0.0) > 3 * err(late, 0.05)  # the trial moves: 50 ms of lag shows
    assert abs(err(late, 0.05 + step) - err(late, 0.05)) < 0.01
    dp = noisy.hand.pos[tr] - ideal.hand.pos[tr]
    assert 0.0035 < float(np.std(dp)) < 0.0045  # per axis (m)
    ang = np.degrees(g.quat_angle(noisy.hand.quat[tr], ideal.hand.quat[tr]))
    assert 2.0 * np.sqrt(3) * 0.85 < float(np.sqrt(np.mean(ang**2))) < 2.0 * np.sqrt(3) * 1.15
    capsys.readouterr()
    bad = ("broad", str(p), "-o", str(tmp_path / "bad.mcap"), "--user", "broad-10", "--hand-latency", "-1")
    assert _import(*bad) == 2
    assert "hand latency" in capsys.readouterr().err


# ------------------------------------------------------------------ robustness of the csv import (A-F)
def _rows(path: Path) -> list[str]:
    return path.read_text().splitlines()


def _retime(path: Path, scale: float = 1.0, shift: float = 0.0) -> None:
    """Rewrite the ``t`` column (the first) of a csv file as ``t * scale + shift``."""
    lines = _rows(path)
    rows = [ln.split(",") for ln in lines[1:]]
    out = [lines[0]] + [",".join([f"{float(r[0]) * scale + shift:.6f}", *r[1:]]) for r in rows]
    path.write_text("\n".join(out) + "\n")


def test_non_numeric_extra_columns_are_ignored(sim, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    """A text column the layout does not name (``note``) is ignored like a numeric one (A)."""
    src = _csv_folder(sim, tmp_path / "note", headset=False)
    for name in ("imu", "gt"):
        lines = _rows(src / f"{name}.csv")
        text = [lines[0] + ",note"] + [f"{ln},take {i} ok" for i, ln in enumerate(lines[1:])]
        (src / f"{name}.csv").write_text("\n".join(text) + "\n")
    streams, readers = csv_streams(src, block_rows=1024)
    opts = ImportOptions(out=str(tmp_path / "n.mcap"), user="u", world="zup", length_unit="mm", max_lag_s=1.0)
    rep = write_recording(streams, opts, {})
    assert rep.rows_in["imu"] == len(sim.imu.t) and rep.rows_in["gt"] == len(sim.gt.t[::3])
    assert readers["imu"].bad_lines == 0 and readers["gt"].bad_lines == 0
    assert rep.stopped is None and abs(rep.clock["imu_offset_s"] - OFFSET) < 0.003  # type: ignore[operator]
    s = read_session(tmp_path / "n.mcap")
    assert np.all(np.isfinite(s.gt.wrist_pos), axis=1).mean() > 0.95


def test_unseen_ground_truth_is_nan_in_every_column(sim, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    """Where the truth is not seen (a NaN block, empty cells, before / after its time span) every gt column
    is NaN, orientations included, and orientation-eval scores none of those rows (B)."""
    from hoov_edge.data import orientation_eval_arrays

    src = _csv_folder(sim, tmp_path / "gap", headset=False)
    lines = _rows(src / "gt.csv")
    for i in range(1200, 1260):  # ~1.35 s not seen in the middle, NaN and empty cells
        t = lines[i].split(",")[0]
        lines[i] = t + (",NaN" * 7 if i < 1230 else "," * 7)
    lines = [lines[0], *lines[300:-300]]  # the truth starts ~2.25 s late and ends ~2.25 s early
    (src / "gt.csv").write_text("\n".join(lines) + "\n")
    out = tmp_path / "g.mcap"
    args = ["--world", "zup", "--length-unit", "mm", "--gyro-unit", "deg/s", "--max-lag", "1"]
    assert _import("csv", str(src), "-o", str(out), "--user", "u", "--mount", "forearm", *args) == 0
    s = read_session(out)
    seen = np.all(np.isfinite(s.gt.wrist_pos), axis=1)
    assert not seen[:100].any() and not seen[-100:].any()  # the ends
    mid = (s.imu.t > sim.gt.t[3 * 1215]) & (s.imu.t < sim.gt.t[3 * 1245])
    assert mid.any() and not seen[mid].any()  # the block inside
    assert seen.mean() > 0.7
    for col in (s.gt.wrist_quat, s.gt.imu_pos, s.gt.imu_quat):
        assert col is not None
        assert np.all(np.isnan(col[~seen])) and np.all(np.isfinite(col[seen]))
    _, _, _, q, mask = orientation_eval_arrays(s)
    assert not mask[~seen].any() and mask[seen].all() and np.all(np.isnan(q[~seen]))
    # a file from the old importer (a filler rotation where the position is NaN): those rows not scored
    from dataclasses import replace

    assert s.gt.imu_quat is not None
    old_q = np.where(seen[:, None], s.gt.imu_quat, [1.0, 0.0, 0.0, 0.0])
    _, _, _, q, mask = orientation_eval_arrays(replace(s, gt=replace(s.gt, imu_quat=old_q)))
    assert not mask[~seen].any() and mask[seen].all()


def test_clock_alignment_ignores_unseen_rows(sim, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    """One not-seen gt row (or a NaN block) leaves the cross-correlation as it is on clean data (C)."""
    peaks = {}
    for case, rows in {"clean": [], "one": [700], "block": list(range(900, 960))}.items():
        src = _csv_folder(sim, tmp_path / case, headset=False)
        lines = _rows(src / "gt.csv")
        for i in rows:
            lines[i] = lines[i].split(",")[0] + ",nan" * 7
        (src / "gt.csv").write_text("\n".join(lines) + "\n")
        streams, _ = csv_streams(src)
        opts = ImportOptions(
            out=str(tmp_path / f"{case}.mcap"), user="u", world="zup", length_unit="mm", max_lag_s=1.0
        )
        rep = write_recording(streams, opts, {})
        assert abs(float(rep.clock["imu_offset_s"]) - OFFSET) < 0.002, (case, rep.clock)  # type: ignore[arg-type]
        peaks[case] = float(rep.clock["peak"])  # type: ignore[arg-type]
    assert peaks["clean"] > 0.9
    assert abs(peaks["one"] - peaks["clean"]) < 0.02 and abs(peaks["block"] - peaks["clean"]) < 0.05


def test_implausible_imu_rate_and_untrusted_alignment_are_refused(sim, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """Milliseconds read as seconds (0.4 Hz) are refused naming the rate and ``--time-unit``; so is an
    automatic alignment whose correlation peak is too low or on the edge of the search range (D)."""
    src = _csv_folder(sim, tmp_path / "ms", headset=False)
    for name in ("imu", "gt"):
        _retime(src / f"{name}.csv", scale=1000.0)
    common = ["--world", "zup", "--length-unit", "mm", "--gyro-unit", "deg/s", "--max-lag", "1"]
    capsys.readouterr()
    assert _import("csv", str(src), "-o", str(tmp_path / "ms.mcap"), "--user", "u", *common) == 2
    err = capsys.readouterr().err
    assert "0.4 Hz" in err and "--time-unit" in err and not (tmp_path / "ms.mcap").exists()
    out = tmp_path / "ok.mcap"
    assert _import("csv", str(src), "-o", str(out), "--user", "u", "--time-unit", "ms", *common) == 0
    # the ground truth 5 s off the IMU, far outside --max-lag 1: no trustworthy peak inside the range
    src2 = _csv_folder(sim, tmp_path / "far", headset=False)
    _retime(src2 / "gt.csv", shift=5.0)
    assert _import("csv", str(src2), "-o", str(tmp_path / "far.mcap"), "--user", "u", *common) == 2
    err = capsys.readouterr().err
    assert "clock alignment" in err and "--align" in err and not (tmp_path / "far.mcap").exists()


def test_damaged_bytes_stop_the_import_where_they_are(sim, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """NUL bytes / invalid UTF-8 part-way, or a line longer than the cap: the session is written up to the
    damage, ``meta.import.stopped`` says where, exit 1; nothing unbounded is read (E)."""
    common = ["--world", "zup", "--length-unit", "mm", "--gyro-unit", "deg/s", "--max-lag", "1"]
    for case, junk in {"nul": b"\x00" * 4096 + b"\xff\xfe", "long": b"1" * 300_000}.items():
        src = _csv_folder(sim, tmp_path / case, headset=False)
        raw = (src / "imu.csv").read_bytes()
        k = raw.index(b"\n", len(raw) * 3 // 4) + 1  # at the start of a line, 3/4 into the file
        line_no = raw[:k].count(b"\n") + 1
        (src / "imu.csv").write_bytes(raw[:k] + junk + raw[k:])
        out = tmp_path / f"{case}.mcap"
        capsys.readouterr()
        assert _import("csv", str(src), "-o", str(out), "--user", "u", *common, "--json") == 1, case
        rep = json.loads(capsys.readouterr().out)
        stopped = read_session(out).meta["import"]["stopped"]
        assert stopped == rep["stopped"] and "imu.csv" in stopped and f"line {line_no}" in stopped, stopped
        s = read_session(out)
        t_damage = sim.imu.t[line_no - 2]  # the last good row, on the ground truth's clock
        assert abs(s.imu.t[-1] - t_damage) < 0.01, (s.imu.t[-1], t_damage)
        assert rep["rows_in"]["imu"] == line_no - 2
    # the ground truth damaged: the session ends there as well
    src = _csv_folder(sim, tmp_path / "gtd", headset=False)
    raw = (src / "gt.csv").read_bytes()
    k = raw.index(b"\n", len(raw) // 2) + 1
    (src / "gt.csv").write_bytes(raw[:k] + b"\x00" * 50 + raw[k:])
    t_last = float(raw[:k].splitlines()[-1].split(b",")[0])
    streams, _ = csv_streams(src)
    rep2 = write_recording(
        streams,
        ImportOptions(out=str(tmp_path / "gtd.mcap"), user="u", world="zup", length_unit="mm", max_lag_s=1.0),
        {},
    )
    assert rep2.stopped is not None and "gt.csv" in rep2.stopped
    assert abs(read_session(tmp_path / "gtd.mcap").imu.t[-1] - t_last) < 0.01


def test_bad_lines_are_counted_in_the_report(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """Lines with the wrong number of fields, non-numbers and a truncated last line: counted per file in
    the report, ``meta.import`` and the printed summary (F)."""
    want = _bad_imu(tmp_path / "bad")
    p = tmp_path / "bad" / "imu.csv"
    p.write_text(p.read_text() + "10.1,0.1,0")  # a truncated last line, no newline
    out = tmp_path / "b.mcap"
    assert _import("csv", str(tmp_path / "bad"), "-o", str(out), "--user", "u", "--block-rows", "256") == 0
    summary = capsys.readouterr().out
    n_bad = want["bad_lines"] + 1
    assert re.search(f"skipped imu [^,;]*bad_lines {n_bad}", summary), summary
    assert read_session(out).meta["import"]["skipped"]["imu"]["bad_lines"] == n_bad


def test_partial_headsets_warn_and_kept_hand_rows_are_not_called_skipped(sim, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    """A recorded headset with only a head or only a hand stream imports with a warning (report, meta,
    summary); a tracked hand row with a NaN pose is kept as untracked and counted apart from the skipped."""
    src = _csv_folder(sim, tmp_path / "hs")
    lines = _rows(src / "hand.csv")
    tracked = [i for i, ln in enumerate(lines[1:], 1) if ln.split(",")[1] == "1"][:5]
    for i in tracked:  # tracked, but no pose
        f = lines[i].split(",")
        lines[i] = ",".join(f[:2] + ["nan"] * 3 + f[5:])
    (src / "hand.csv").write_text("\n".join(lines) + "\n")
    opts = dict(user="u", world="zup", length_unit="mm", max_lag_s=1.0)
    streams, _ = csv_streams(src, block_rows=1024)
    rep = write_recording(streams, ImportOptions(out=str(tmp_path / "a.mcap"), **opts), {})  # type: ignore[arg-type]
    assert rep.skipped["hand"]["nonfinite_kept_untracked"] == 5 and not rep.warnings
    text = rep.summary()
    assert "kept as untracked (non-finite pose): hand 5" in text and "nonfinite_kept" not in text
    for gone, why in (("hand.csv", "no hand stream"), ("head.csv", "no head stream")):
        d = tmp_path / gone
        shutil.copytree(src, d)
        (d / gone).unlink()
        streams, _ = csv_streams(d, block_rows=1024)
        rep = write_recording(streams, ImportOptions(out=str(tmp_path / f"{gone}.mcap"), **opts), {})  # type: ignore[arg-type]
        assert rep.headset == "recorded" and len(rep.warnings) == 1 and why in rep.warnings[0]
        assert "WARNING: " + rep.warnings[0] in rep.summary()
        assert read_session(tmp_path / f"{gone}.mcap").meta["import"]["warnings"] == rep.warnings


def test_imu_full_scale_is_stated_and_fuses_with_those_rails(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """``--imu-full-scale G,DPS`` states the IMU's full scales in ``meta.device``; the fusion of that
    recording (``orientation-eval`` here) flags the samples at those rails; a bad value is one clear
    error and writes nothing."""
    from hoov_edge.fusion.orient_eval import evaluate_file

    arrays = _broad_arrays()
    p = tmp_path / "trial.npz"
    np.savez(p, **arrays)
    out, plain = tmp_path / "fs.mcap", tmp_path / "plain.mcap"
    assert _import("broad", str(p), "-o", str(out), "--user", "broad-10", "--imu-full-scale", "1,250") == 0
    assert _import("broad", str(p), "-o", str(plain), "--user", "broad-10") == 0
    dev = read_session(out).meta["device"]
    assert (dev["acc_full_scale_g"], dev["gyro_full_scale_dps"]) == (1.0, 250.0)
    assert "acc_full_scale_g" not in read_session(plain).meta["device"]
    _, q1 = evaluate_file(out)
    _, q0 = evaluate_file(plain)
    assert not np.array_equal(q1, q0)  # +-1 g rails: the samples beyond 0.98 g are flagged
    for bad in ("16", "16,x", "0,2000", "16,-5"):
        capsys.readouterr()
        bad_out = tmp_path / "bad.mcap"
        assert _import("broad", str(p), "-o", str(bad_out), "--user", "b", "--imu-full-scale", bad) == 2
        assert "--imu-full-scale" in capsys.readouterr().err and not bad_out.exists()


def test_imu_calibrations_are_stated_and_the_fusion_reads_through_them(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """``--gyro-calibration FILE --acc-calibration FILE`` state the IMU's calibrations in ``meta.device``;
    the offline fusion of that recording reads the IMU through them (its orientation differs from the
    plain import's and equals the plain one evaluated with the same calibrations); a damaged file is one
    clear error and writes nothing."""
    from hoov_edge.fusion import acccal, gyrocal
    from hoov_edge.fusion.orient_eval import evaluate_file

    arrays = _broad_arrays()
    p = tmp_path / "trial.npz"
    np.savez(p, **arrays)
    cal = gyrocal.GyroCalibration(matrix=((1.01, 0.003, 0.0), (0.003, 0.99, 0.0), (0.0, 0.0, 1.0)))
    cal_file = tmp_path / "band.json"
    gyrocal.save(cal, cal_file)
    acal = acccal.AccCalibration(
        matrix=((1.0, 0.002, 0.0), (0.002, 1.0, 0.0), (0.0, 0.0, 1.0)), offset=(0.1, 0.0, -0.1)
    )
    acc_file = tmp_path / "acc.json"
    acccal.save(acal, acc_file)
    out, plain = tmp_path / "cal.mcap", tmp_path / "plain.mcap"
    argv = ["--user", "broad-10", "--gyro-calibration", str(cal_file), "--acc-calibration", str(acc_file)]
    assert _import("broad", str(p), "-o", str(out), *argv) == 0
    assert _import("broad", str(p), "-o", str(plain), "--user", "broad-10") == 0
    dev = read_session(out).meta["device"]
    assert dev["gyro_correction"] == [list(r) for r in cal.matrix]
    assert dev["acc_correction"] == acccal.to_meta(acal.correction)
    _, q1 = evaluate_file(out)
    _, q0 = evaluate_file(plain)
    _, q2 = evaluate_file(plain, gyro_correction=cal.matrix, acc_correction=acal.correction)
    _, q3 = evaluate_file(plain, gyro_correction=cal.matrix)
    assert not np.array_equal(q1, q0) and np.array_equal(q1, q2) and not np.array_equal(q1, q3)
    bad = tmp_path / "bad.json"
    bad.write_text(
        '{"format": "hoov-edge.gyro-calibration/1", "matrix": [[1, 0.5, 0], [0.5, 1, 0], [0, 0, 1]]}'
    )
    capsys.readouterr()
    bad_out = tmp_path / "bad.mcap"
    assert _import("broad", str(p), "-o", str(bad_out), "--user", "b", "--gyro-calibration", str(bad)) == 2
    assert "implausible" in capsys.readouterr().err and not bad_out.exists()
