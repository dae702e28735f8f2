"""The firmware host simulator (real firmware core, fake IMU) on a pseudo-terminal, read by the ordinary
SerialTransport with real pyserial: HELLO, IMU batches at the device's rate, a haptic command ACKed and
played (the simulator's knock log)."""

from __future__ import annotations

import asyncio
import os
import time
from pathlib import Path

import numpy as np
import pytest

from hoov_edge.transport.base import LinkEvent
from hoov_edge.transport.clock import DeviceTimeline
from hoov_edge.transport.codec import Ack, DeviceHello, HapticCommand, ImuBatch
from hoov_edge.transport.simulator import FirmwareSimulator, SimulatorError, find_or_build_simulator

pytestmark = pytest.mark.skipif(not hasattr(os, "openpty"), reason="needs POSIX pseudo-terminals")


@pytest.fixture(scope="module")
def sim_binary(tmp_path_factory: pytest.TempPathFactory) -> Path:
    try:
        return find_or_build_simulator(tmp_path_factory.mktemp("fwbuild"))
    except SimulatorError as exc:  # pragma: no cover - only without cmake / a C compiler
        pytest.skip(f"firmware simulator unavailable: {exc}")


def test_simulator_stream_and_haptic_ack(sim_binary: Path, tmp_path: Path) -> None:
    log = tmp_path / "knocks.log"

    async def body() -> None:
        with FirmwareSimulator(sim_binary, duration_s=0, log_path=str(log)) as sim:
            tr = sim.transport()
            await tr.start()
            hello: DeviceHello | None = None
            batches: list[tuple[ImuBatch, float]] = []
            acks: list[Ack] = []
            sent = False
            ack_at: int | None = None
            end = time.monotonic() + 10.0
            while time.monotonic() < end:
                r = await tr.recv(timeout=0.1)
                if r is None:
                    continue
                if isinstance(r.msg, DeviceHello):
                    hello = r.msg
                elif isinstance(r.msg, ImuBatch):
                    batches.append((r.msg, r.host_time))
                elif isinstance(r.msg, Ack):
                    acks.append(r.msg)
                elif isinstance(r.msg, LinkEvent):
                    continue
                if len(batches) > 150 and not sent:
                    assert await tr.send(HapticCommand(id=77, frequency_hz=170, cycles=4))
                    sent = True
                if sent and ack_at is None and any(a.cmd_id == 77 for a in acks):
                    ack_at = len(batches)
                # keep streaming ~0.5 s after the ACK so the knock is rendered and logged
                if ack_at is not None and len(batches) > max(250, ack_at + 60):
                    break
            await tr.close()
            assert hello is not None and hello.protocol_version == 1
            assert len(batches) > 250
            ack = next(a for a in acks if a.cmd_id == 77)
            assert ack.cmd_type == HapticCommand.TYPE and ack.status == 0
            # timeline over the real stream: no loss, rate = the HELLO's rate (within clock noise)
            tl = DeviceTimeline(tick_ns=hello.tick_ns)
            for b, t in batches:
                tl.add_batch(b.first_sample_index, b.n, b.t0, b.period_ns, t, seq=b.seq)
            assert tl.health.lost_samples == 0 and tl.health.lost_frames == 0
            assert tl.sample_rate_host == pytest.approx(hello.sample_rate_hz, rel=0.01)
            assert tr.stats.errors == 0

    asyncio.run(body())
    text = log.read_text()
    assert "cmd,77," in text and "knock,77," in text, "the simulator did not play the knock"


def test_the_bands_own_knocks_fire_no_pinch_end_to_end(
    sim_binary: Path, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """The firmware simulator plays a knock every 0.9 s (as if a headset app asked for it) and its FAKE
    actuator coupling shakes the accelerometer at 170 Hz; its synthetic motion carries a pinch-like
    transient every 2 s. Through SerialTransport and the runtime (no model): the knocks fire no pinch,
    because the firmware flags those batches HAPTIC_ACTIVE; with the flag ignored they do. The run is
    recorded, and a replay of the recording holds the same knocks back (the session's ``haptic``
    column)."""
    from hoov_edge.data.session import read_session
    from hoov_edge.headset.server import HeadsetServer
    from hoov_edge.runtime import pipeline as pipeline_mod
    from hoov_edge.runtime.live import Runtime
    from hoov_edge.runtime.recorder import Recorder
    from hoov_edge.transport.replay import ReplayTransport

    rec_path = tmp_path / "knocks.mcap"

    async def body(record: bool) -> tuple[int, int, int]:
        with FirmwareSimulator(sim_binary, duration_s=0, knock_every_s=0.9, knock_shake=20.0) as sim:
            rec = Recorder(rec_path) if record else None
            rt = Runtime(sim.transport(), False, server=HeadsetServer(port=0), recorder=rec)
            await rt.start()
            asyncio.get_running_loop().call_later(6.5, rt.stop)
            await rt.run(on_status=None)
            if rec is not None:
                rec.close()
            p = rt.pipeline
            return p.stats.pinches, p.tracker.fusion.pinch.suppressed, p.stats.imu_samples

    async def replay() -> tuple[int, int, int]:
        rt = Runtime(ReplayTransport(rec_path, speed=None), False, server=HeadsetServer(port=0))
        await rt.start()
        await rt.run(on_status=None)
        p = rt.pipeline
        return p.stats.pinches, p.tracker.fusion.pinch.suppressed, p.stats.imu_samples

    pinches, held, n = asyncio.run(body(record=True))
    assert n > 2000 and held >= 3  # the knocks were seen and held back
    assert 2 <= pinches <= 4  # the synthetic transients at 1, 3, 5 s of streaming (one may fall outside)
    s = read_session(rec_path)
    assert s.imu.haptic is not None and 0 < int(s.imu.haptic.sum()) < len(s.imu)
    r_pinches, r_held, r_n = asyncio.run(replay())
    assert r_n == len(s.imu) and r_held >= 3 and abs(r_pinches - pinches) <= 1
    monkeypatch.setattr(pipeline_mod, "IMU_FLAG_HAPTIC_ACTIVE", 0)  # a host that ignores the flag
    pinches_raw, held_raw, _ = asyncio.run(body(record=False))
    assert held_raw == 0 and pinches_raw >= pinches + 2  # (7 vs 3 here: knocks also raise the threshold)


def test_record_with_the_firmware_sims_knock_shake_flags_the_shaken_samples(
    sim_binary: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``hoov-edge record --firmware-sim --knock-shake A``: the runtime answers the simulator's pinch-like
    transients with knocks, the simulated band's FAKE coupling shakes its accelerometer while they play,
    and the recording's ``haptic`` column marks those samples; without ``--knock-shake`` the band still
    flags the knock (the actuator ran) but nothing shakes. ``--knock-shake`` with another source is an
    error."""
    from hoov_edge.cli import main
    from hoov_edge.data.session import read_session

    monkeypatch.setenv("HOOV_SIM", str(sim_binary))
    out = tmp_path / "ks.mcap"
    argv = ["record", "--out", str(out), "--firmware-sim", "--duration", "4", "--port", "0"]
    assert main([*argv, "--knock-shake", "20"]) == 0
    s = read_session(out)
    assert s.imu.haptic is not None and 0 < int(s.imu.haptic.sum()) < len(s.imu)
    link = s.meta["link"]  # the link's counters at the end of the recording
    assert link["samples"] == len(s.imu) and link["lost_samples"] == 0 and link["decode_errors"] == {}
    assert link["samples_before_hello"] == 0 and link["hello_requests"] == 0
    shaken = s.imu.acc[s.imu.haptic, 2]
    still = s.imu.acc[~s.imu.haptic, 2]
    assert shaken.std() > 3.0 * still.std()  # the FAKE coupling shook the flagged samples
    assert main(argv) == 0
    s0 = read_session(out)
    assert s0.imu.haptic is not None and int(s0.imu.haptic.sum()) > 0  # the knocks played, flagged
    assert s0.imu.acc[s0.imu.haptic, 2].std() < 0.5 * shaken.std()  # ... and shook nothing
    with pytest.raises(SystemExit, match="needs --firmware-sim"):
        main(["run", "--simulate", "--knock-shake", "5", "--port", "0"])
    with pytest.raises(SystemExit, match="within"):
        main([*argv, "--knock-shake", "nan"])


def test_imu_full_scale_reconfigures_the_band_and_the_fusion_follows(
    sim_binary: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """``record --firmware-sim --imu-full-scale 16,2000``: the runtime sends one CONFIG, the real firmware
    core switches its (fake) LSM6DSOX to +-16 g and answers a HELLO saying so; the samples of the old
    scale are dropped, so the recording holds one scale and states it with its sensitivity (the
    accelerometer still reads ~1 g: raw x the stated sensitivity). Live, the fusion's rails are +-16 g.
    Without the option the band stays at its +-8 g."""
    from hoov_edge.cli import main
    from hoov_edge.data.session import read_session
    from hoov_edge.fusion.ekf import GRAVITY
    from hoov_edge.headset.server import HeadsetServer
    from hoov_edge.runtime.live import Runtime
    from hoov_edge.runtime.pipeline import PipelineConfig

    monkeypatch.setenv("HOOV_SIM", str(sim_binary))
    out = tmp_path / "fs16.mcap"
    argv = ["record", "--out", str(out), "--firmware-sim", "--duration", "3", "--port", "0"]
    assert main([*argv, "--imu-full-scale", "16,2000"]) == 0
    assert "wristband full scale: +-16 g / +-2000 dps" in capsys.readouterr().err
    s = read_session(out)
    dev = s.meta["device"]
    assert (dev["acc_full_scale_g"], dev["gyro_full_scale_dps"]) == (16, 2000)
    assert dev["acc_sensitivity"] == pytest.approx(488e-6 * GRAVITY) and dev["full_scale_changes"] == 1
    assert s.imu.raw_acc is not None and len(s.imu) > 800
    assert s.meta["link"]["samples_before_full_scale"] > 0 and s.meta["link"]["samples"] == len(s.imu)
    a = np.asarray(s.imu.raw_acc, np.float64) * dev["acc_sensitivity"]
    assert np.median(np.linalg.norm(a, axis=1)) == pytest.approx(GRAVITY, rel=0.1)
    assert main(argv) == 0
    d8 = read_session(out).meta["device"]
    assert d8["acc_full_scale_g"] == 8 and "full_scale_changes" not in d8
    with pytest.raises(SystemExit):
        main([*argv, "--imu-full-scale", "3,2000"])  # not a scale the band has

    async def live() -> tuple[float, int, int, int]:
        with FirmwareSimulator(sim_binary, duration_s=0) as sim:
            cfg = PipelineConfig(imu_full_scale=(16, 2000))
            rt = Runtime(sim.transport(), False, server=HeadsetServer(port=0), config=cfg)
            await rt.start()
            asyncio.get_running_loop().call_later(2.0, rt.stop)
            await rt.run(on_status=None)
            p = rt.pipeline
            return (
                p.tracker.fusion.ekf.config.acc_range, p.stats.configs_sent, p.stats.config_refused,
                p.stats.imu_samples,
            )  # fmt: skip

    rails, sent, refused, n = asyncio.run(live())
    assert rails == 16 * GRAVITY and sent == 1 and refused == 0 and n > 500
