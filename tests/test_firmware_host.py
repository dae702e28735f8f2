"""Firmware on the host: core unit tests under ASan/UBSan (CTest), and the wristband simulator
(firmware core + FAKE LSM6DSOX) streaming to the Python codec, 60 s as fast as possible and a short
real-time run over a pseudo-terminal with haptic commands."""

from __future__ import annotations

import math
import re
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import serial

from hoov_edge.firmware import cli as fw
from hoov_edge.transport import codec

pytestmark = pytest.mark.timeout(300)


@pytest.fixture(scope="module")
def host_build() -> Path:
    return fw.build(fw.FIRMWARE_DIR / "build-pytest", sanitize=True)


def _stats(path: Path) -> dict[str, str]:
    return dict(line.split("=", 1) for line in path.read_text().split())


def test_core_unit_tests_under_sanitizers(host_build: Path) -> None:
    out = fw.run_ctest(host_build)
    assert "100% tests passed" in out
    res = subprocess.run([str(host_build / "hoov_core_tests")], capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    m = re.search(r"hoov core tests: (\d+) checks, (\d+) failed", res.stdout)
    assert m is not None and int(m.group(2)) == 0 and int(m.group(1)) > 10000, res.stdout[-500:]


def _decode_stream(data: bytes) -> tuple[list[codec.Message], codec.SerialFrameDecoder]:
    dec = codec.SerialFrameDecoder()
    msgs: list[codec.Message] = []
    for i in range(0, len(data), 4096):  # like a serial port delivering chunks
        msgs += dec.feed(data[i : i + 4096])
    return msgs, dec


def test_sim_60s_fast_every_sample_decoded(host_build: Path, tmp_path: Path) -> None:
    stats = tmp_path / "stats.txt"
    res = subprocess.run(
        [str(host_build / "hoov_sim"), "--fast", "--duration", "60", "--stats", str(stats)],
        capture_output=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
    )
    assert res.returncode == 0, res.stderr.decode()[-2000:]
    st = _stats(stats)
    msgs, dec = _decode_stream(res.stdout)
    assert dec.stats.errors == 0 and dec.stats.frames_ok == len(msgs) == int(st["frames"])
    hello = next(m for m in msgs if isinstance(m, codec.DeviceHello))
    assert hello.sample_rate_mhz == 427313 and hello.freq_fine == 17 and hello.tick_ns == 1000
    batches = [m for m in msgs if isinstance(m, codec.ImuBatch)]
    # 60 s of device time at the true rate, every sample delivered, in order, no gaps
    made = int(st["samples_made"])
    assert abs(made - 60 * 427.313) <= 2
    assert sum(b.n for b in batches) == made
    idx, acc, gyro = codec.imu_batches_to_si(batches, hello)
    np.testing.assert_array_equal(idx, np.arange(made))
    seq = np.array([b.seq for b in batches])
    assert np.all(np.diff(seq) % 65536 == 1)
    assert batches[0].flags & codec.IMU_FLAG_STREAM_START
    assert not any(b.flags & (codec.IMU_FLAG_FIFO_OVERRUN | codec.IMU_FLAG_RING_OVERFLOW) for b in batches)
    # the synthetic motion: gravity (norm ~ g except during the pinch transients), roll rate
    norm = np.linalg.norm(acc, axis=1)
    assert np.median(norm) == pytest.approx(9.80665, abs=0.05)
    assert np.max(np.abs(gyro[:, 0])) == pytest.approx(0.5 * 2 * math.pi * 0.5, rel=0.02)
    # device timestamps advance by the true period (sample k at t0 + k * period)
    t0 = np.array([b.t0 for b in batches], dtype=np.int64)
    first = np.array([b.first_sample_index for b in batches], dtype=np.int64)
    expect_us = first * 1e6 / 427.313
    assert np.max(np.abs(t0 - expect_us - (t0[0] - expect_us[0]))) < 30  # us: the map tracks the IMU clock
    status = [m for m in msgs if isinstance(m, codec.DeviceStatus)]
    assert len(status) >= 55 and status[-1].fifo_overruns == 0 and status[-1].ring_drops == 0


def test_sim_motion_file_roundtrip(host_build: Path, tmp_path: Path) -> None:
    rng = np.random.default_rng(3)
    n = 200
    motion = np.concatenate([rng.uniform(-60, 60, (n, 3)), rng.uniform(-30, 30, (n, 3))], axis=1)
    motion[5] = [100.0, -100.0, 0.0, 50.0, -50.0, 0.0]  # beyond +-8 g, +-2000 dps: saturates
    csv = tmp_path / "m.csv"
    np.savetxt(csv, motion, delimiter=",", fmt="%.6f", header="ax,ay,az,gx,gy,gz")
    res = subprocess.run(
        [str(host_build / "hoov_sim"), "--fast", "--duration", str(n / 427.313), "--motion", str(csv)],
        capture_output=True,
        timeout=60,
        stdin=subprocess.DEVNULL,
    )
    assert res.returncode == 0, res.stderr.decode()
    msgs, _ = _decode_stream(res.stdout)
    hello = next(m for m in msgs if isinstance(m, codec.DeviceHello))
    batches = [m for m in msgs if isinstance(m, codec.ImuBatch)]
    idx, acc, gyro = codec.imu_batches_to_si(batches, hello)
    k = min(len(idx), n)
    assert k >= n - 1
    lsb_a, lsb_g = 0.244e-3 * 9.80665, 70e-3 * math.pi / 180
    ok = np.ones(k, bool)
    ok[5] = False
    np.testing.assert_allclose(acc[:k][ok], motion[:k, :3][ok], atol=lsb_a * 0.51)
    np.testing.assert_allclose(gyro[:k][ok], motion[:k, 3:][ok], atol=lsb_g * 0.51)
    # the saturated sample is clipped at the rails and its batch says so
    assert batches[5 // hello.samples_per_frame].flags & codec.IMU_FLAG_CLIPPED
    assert acc[5, 0] == pytest.approx(32767 * lsb_a) and acc[5, 1] == pytest.approx(-32768 * lsb_a)


@pytest.mark.parametrize("content", ["1,2,3,4,5,nan\n", "1,2,3\n", "# only a comment\n"])
def test_sim_rejects_bad_motion_file(host_build: Path, tmp_path: Path, content: str) -> None:
    csv = tmp_path / "bad.csv"
    csv.write_text(content)
    res = subprocess.run(
        [str(host_build / "hoov_sim"), "--fast", "--duration", "1", "--motion", str(csv)],
        capture_output=True,
        text=True,
        timeout=30,
        stdin=subprocess.DEVNULL,
    )
    assert res.returncode != 0
    assert "motion file" in res.stderr or "expected 6 finite numbers" in res.stderr


def test_sim_rejects_bad_arguments(host_build: Path) -> None:
    for args in (["--spf", "9"], ["--freq-fine", "300"], ["--bogus"], ["--pty", "--port", "/dev/null"]):
        res = subprocess.run(
            [str(host_build / "hoov_sim"), *args], capture_output=True, text=True, timeout=10
        )
        assert res.returncode == 2, args


def test_sim_realtime_pty_haptic_and_commands(host_build: Path, tmp_path: Path) -> None:
    log, stats = tmp_path / "haptic.log", tmp_path / "stats.txt"
    seconds = 3.0
    proc = subprocess.Popen(
        [
            str(host_build / "hoov_sim"),
            "--pty",
            "--duration",
            str(seconds),
            "--log",
            str(log),
            "--stats",
            str(stats),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    try:
        assert proc.stdout is not None
        port = proc.stdout.readline().decode().strip()
        assert port.startswith("/dev/pts/"), port
        ser = serial.Serial(port, timeout=0.005)
        dec = codec.SerialFrameDecoder()
        msgs: list[tuple[float, codec.Message]] = []
        ser.write(codec.frame_serial(codec.Ping(id=1, flags=codec.PING_FLAG_HELLO)))
        t_start = time.monotonic()
        plan = [
            (0.8, codec.frame_serial(codec.HapticCommand(id=10, frequency_hz=170, cycles=4, amplitude=200))),
            (1.2, codec.frame_payload(bytes([0x81, 11, 0, 5, 0, 4, 200, 10, 0, 0]))),  # 5 Hz: invalid
            (1.4, b"\x13\x37\x00" + codec.frame_serial(codec.HapticCommand(id=12, delay_us=1500))),  # garbage
            (1.8, codec.frame_payload(b"\x81\x0d\x00")),  # truncated haptic
        ]
        while True:
            now = time.monotonic() - t_start
            while plan and now >= plan[0][0]:
                ser.write(plan.pop(0)[1])
            try:
                data = ser.read(max(1, ser.in_waiting))
            except OSError:  # the simulator closed its end: SerialException from read, EIO from in_waiting
                proc.wait(timeout=5)
                data = b""
            msgs += [(now, m) for m in dec.feed(data)]
            if not data and proc.poll() is not None:
                break
            assert now < seconds + 15, "simulator did not stop"
        ser.close()
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(timeout=5)
    assert proc.returncode == 0, proc.stderr.read().decode() if proc.stderr else ""
    st = _stats(stats)
    assert dec.stats.errors == 0
    batches = [m for _, m in msgs if isinstance(m, codec.ImuBatch)]
    made = int(st["samples_made"])
    assert sum(b.n for b in batches) == made
    assert abs(made - seconds * 427.313) < 0.03 * seconds * 427.313  # paced by the wall clock
    first = batches[0].first_sample_index
    assert first == 0
    exp = 0
    for b in batches:
        assert b.first_sample_index == exp
        exp += b.n
    acks = {m.cmd_id: m for _, m in msgs if isinstance(m, codec.Ack)}
    assert acks[1].status == codec.ACK_OK
    knock = acks[10]
    assert knock.status == codec.ACK_OK and knock.cmd_type == codec.TYPE_HAPTIC
    # the amplifier is off until a knock asks for it: clocks 5 ms before SD_MODE, then the 10 ms turn-on
    assert 15000 <= knock.t_start - knock.t_rx <= 15000 + 2000
    assert acks[11].status == codec.ACK_BAD_PARAM
    assert acks[12].status == codec.ACK_OK and 1500 <= acks[12].t_start - acks[12].t_rx <= 2000 + 1500
    assert acks[13].status == codec.ACK_BAD_LENGTH
    # the device log: start time as rendered == acknowledged start, PCM starts at 0, decays
    lines = log.read_text().splitlines()
    cmd = [ln.split(",") for ln in lines if ln.startswith("cmd,")]
    kn = {int(p[1]): int(p[2]) for p in (ln.split(",") for ln in lines if ln.startswith("knock,"))}
    assert [int(c[1]) for c in cmd] == [10, 12]
    # a stalled host process (a loaded CI machine) skips the audio blocks it missed and logs an underrun
    underruns = [int(ln.split(",")[2]) for ln in lines if ln.startswith("underrun,")]
    for c in cmd:
        kid, t_rx, t_st = int(c[1]), int(c[2]), int(c[3])
        stalled = any(t_rx <= t_now <= kn[kid] for t_now in underruns)
        # rendered at the acknowledged start, or in the next 1 ms I2S block when the host loop reached the
        # command after that block was queued (or later, after a logged stall)
        assert -125 <= kn[kid] - t_st <= 1000 or (stalled and kn[kid] > t_st), (kid, t_rx, t_st, kn[kid])
        if kid == 10:  # no delay asked, amplifier off: heard once it has turned on
            assert kn[kid] - t_rx <= 15000 + 2000 or stalled, (t_rx, kn[kid])
        assert t_rx == acks[kid].t_rx
    pcm = [ln for ln in lines if ln.startswith("pcm,")]
    samples = np.array([int(x) for ln in pcm for x in ln.split(",", 2)[2].split()])
    assert np.abs(samples).max() > 20000 and samples[-1] == 0
    status = [m for _, m in msgs if isinstance(m, codec.DeviceStatus)]
    assert status and status[-1].cmd_rejected >= 1
    assert int(st["cmd_rejected"]) == 2 and int(st["rx_crc"]) + int(st["rx_cobs"]) >= 1


def test_export_motion_from_session(host_build: Path, tmp_path: Path) -> None:
    from hoov_edge.data.session import ImuStream, Session, write_session

    t = np.arange(0, 2.0, 0.01)  # 100 Hz
    acc = np.stack([np.sin(t), np.cos(t), np.full_like(t, 9.8)], axis=1)
    gyro = np.stack([t, -t, np.zeros_like(t)], axis=1)
    path = tmp_path / "s.mcap"
    write_session(path, Session(imu=ImuStream(t=t, acc=acc, gyro=gyro)))
    out = tmp_path / "motion.csv"
    n = fw.export_motion(path, out, 427.313)
    assert n == int(np.floor(1.99 * 427.313)) + 1
    data = np.loadtxt(out, delimiter=",")
    assert data.shape == (n, 6)
    tq = np.arange(n) / 427.313
    np.testing.assert_allclose(data[:, 0], np.sin(tq), atol=2e-5)
    np.testing.assert_allclose(data[:, 3], tq, atol=2e-6)
    with pytest.raises(fw.FirmwareToolError):
        fw.export_motion(path, out, -1.0)
    # the simulator plays it
    res = subprocess.run(
        [str(host_build / "hoov_sim"), "--fast", "--duration", "0.5", "--motion", str(out)],
        capture_output=True,
        timeout=30,
        stdin=subprocess.DEVNULL,
    )
    assert res.returncode == 0
    msgs, _ = _decode_stream(res.stdout)
    hello = next(m for m in msgs if isinstance(m, codec.DeviceHello))
    _, a, _ = codec.imu_batches_to_si([m for m in msgs if isinstance(m, codec.ImuBatch)], hello)
    np.testing.assert_allclose(a[:100, 2], 9.8, atol=0.003)


def test_sim_streams_to_an_existing_port(host_build: Path) -> None:
    """--port PATH: the simulator opens a tty it did not create (here the slave of a pty pair)."""
    import os
    import select

    master, slave = os.openpty()
    name = os.ttyname(slave)
    proc = subprocess.Popen(
        [str(host_build / "hoov_sim"), "--port", name, "--duration", "1.0"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    data = bytearray()
    try:
        end = time.monotonic() + 10
        while time.monotonic() < end:
            r, _, _ = select.select([master], [], [], 0.05)
            if r:
                try:
                    data += os.read(master, 65536)
                except OSError:
                    break
            elif proc.poll() is not None:
                break
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(timeout=5)
        os.close(master)
        os.close(slave)
    assert proc.returncode == 0, proc.stderr.read().decode() if proc.stderr else ""
    msgs, dec = _decode_stream(bytes(data))
    assert dec.stats.errors == 0
    assert isinstance(msgs[0], codec.DeviceHello)
    n = sum(m.n for m in msgs if isinstance(m, codec.ImuBatch))
    assert 400 <= n <= 440  # 1 s at 427.3 Hz


@pytest.mark.parametrize("odd", [False, True])
def test_sim_fifo_tag_parity_sense_loses_nothing(host_build: Path, tmp_path: Path, odd: bool) -> None:
    """The TAG_PARITY sense is not documented, so the driver counts mismatches and keeps the word: with the
    FAKE IMU setting odd parity every sample still arrives and every FIFO word is counted."""
    stats = tmp_path / "stats.txt"
    args = [str(host_build / "hoov_sim"), "--fast", "--duration", "10", "--stats", str(stats)]
    res = subprocess.run(
        args + (["--fake-odd-parity"] if odd else []),
        capture_output=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
    )
    assert res.returncode == 0, res.stderr.decode()[-2000:]
    st = _stats(stats)
    msgs, dec = _decode_stream(res.stdout)
    batches = [m for m in msgs if isinstance(m, codec.ImuBatch)]
    made = int(st["samples_made"])
    assert dec.stats.errors == 0 and sum(b.n for b in batches) == made > 4000
    words = int(st["bad_parity"])
    if odd:
        assert 2.0 * made <= words <= 2.2 * made  # XL + G + a timestamp word every 8 samples
    else:
        assert words == 0
