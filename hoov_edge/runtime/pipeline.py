"""The live pipeline: transport -> timeline -> (time-ordered merge with headset frames) -> fusion/tracker
-> pose and pinch messages to the headset, haptic knocks to the wristband.

One asyncio loop runs everything. The pipeline does not know which transport it has: it consumes
``Received`` messages (HELLO, IMU_BATCH, STATUS, ACK, link events) from any ``Transport``.

Ordering. Fusion is causal: a headset frame stamped ``t_f`` is visible to IMU samples with
``t >= t_f + latency`` (``hoov_edge.fusion.resample``). The pipeline therefore processes events in
that order: a frame with key ``t_f + latency`` before an IMU sample with ``t >= key``. In a replay
(``lockstep``) an IMU sample waits until the headset stream has passed it (or ended, or is absent), so
the runtime sees exactly the order the offline evaluation sees - whatever the two links' timing.
Live, an IMU sample waits at most ``max_hold_s`` (default 0: no added latency; a late headset frame is
still used for later samples).
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import math
import time
from collections import deque
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from hoov_edge.fusion.pinch import rate_warning
from hoov_edge.fusion.pipeline import ImuBlock
from hoov_edge.headset.protocol import (
    SOURCE_HOOV,
    STATE_NO_WRISTBAND,
    End,
    Frame,
    HeadOut,
    Hello,
    PinchEvent,
    Rejected,
    Status,
    Truth,
)
from hoov_edge.runtime.resample_imu import ImuResampler
from hoov_edge.runtime.tracker import PoseOut, Tracker, TrackerConfig
from hoov_edge.transport.base import LinkEvent, Received, Transport
from hoov_edge.transport.clock import ClockModel, DeviceTimeline, IdentityClock, StreamHealth
from hoov_edge.transport.codec import (
    ACCEL_SENS_NG,
    ACK_OK,
    GYRO_SENS_UDPS,
    IMU_FLAG_HAPTIC_ACTIVE,
    IMU_FLAG_STREAM_START,
    PING_FLAG_HELLO,
    Ack,
    ConfigCommand,
    DeviceHello,
    DeviceStatus,
    HapticCommand,
    ImuBatch,
    Ping,
    si_scale_row,
)

log = logging.getLogger(__name__)


@dataclass
class PipelineConfig:
    lockstep: bool | None = None  # None: lockstep when the transport is on the stream timeline (replay)
    max_hold_s: float = 0.0  # live: wall seconds an IMU sample may wait for headset frames
    headset_stall_s: float = 2.0  # lockstep: a headset silent this long no longer holds the IMU
    slot_timeout_s: float = 1.0  # live: a streaming headset silent this long loses the slot (HEADSET_GONE)
    max_time_lead_s: float = 0.5  # live: a frame's t may run ahead of the wall time since the last by this
    max_pending: int = 8192  # IMU samples buffered while waiting for the headset (then backpressure)
    status_period_s: float = 1.0
    haptic_frequency_hz: int = 170
    haptic_cycles: int = 4
    haptic_amplitude: int = 200
    haptic_decay_pct: int = 10
    hello_retry_s: float = 1.0  # IMU batches but no HELLO yet: ask again (PING, HELLO flag) this often
    # ask the band for these full scales (+-g, +-dps; CONFIG) while its HELLO reports others, dropping its
    # samples meanwhile (one scale per stream): at most config_tries CONFIGs, hello_retry_s of its samples
    # apart, then keep what the band has; None: keep the band's (PROTOCOL.md section 6)
    imu_full_scale: tuple[int, int] | None = None
    config_tries: int = 3
    keep_outputs: bool = False  # keep every pose/pinch output in memory (tests, demo, bench)
    measure_cpu: bool = False  # also time each block on the thread CPU clock (bench; 2 syscalls/block)
    direct: bool = True  # transport messages straight into the merge (Transport.set_sink), not its queue
    # Write the pose messages once per drain / socket read instead of one by one. None: in a replay as
    # fast as possible (a drain emits many there); never on a live or paced stream, where each pose is
    # written as it is made, inside its measured latency.
    coalesce_poses: bool | None = None
    # Resample the IMU onto the model's rate beyond this mismatch. Training sessions already span a
    # +-2.5 % device-rate spread (hoov_edge.sim.imu), so only streams outside what training saw are resampled.
    resample_tolerance: float = 0.025
    tracker: TrackerConfig = field(default_factory=TrackerConfig)


@dataclass
class PinchOut:
    t: float
    point: tuple
    source: str
    score: float
    haptic_sent: bool


@dataclass
class PipelineStats:
    imu_samples: int = 0
    nonfinite_samples: int = 0
    headset_frames: int = 0
    headset_rejected: int = 0
    late_frames: int = 0  # frames that arrived after IMU samples they should have preceded (live)
    poses_out: int = 0
    pinches: int = 0
    haptics_sent: int = 0
    haptic_acks: int = 0
    device_status: dict[str, Any] = field(default_factory=dict)
    pinch_warning: str | None = None  # why the pinch detector cannot work at the wristband's rate
    samples_before_hello: int = 0  # IMU samples dropped because no HELLO (no scales) had arrived yet
    hello_requests: int = 0  # PINGs with the HELLO flag this pipeline sent for them
    configs_sent: int = 0  # CONFIGs sent for imu_full_scale
    config_refused: int = 0  # ... answered with an ACK status other than OK (the band keeps its scales)
    samples_before_full_scale: int = 0  # IMU samples dropped while the band had not yet the scales asked for
    # per block of samples handed to the tracker: blocks that complete a model step (their whole time),
    # the others (their time per sample); e2e: a step block's frame receive -> its poses handed over
    step_latency_s: deque[float] = field(default_factory=lambda: deque(maxlen=4096))
    e2e_latency_s: deque[float] = field(default_factory=lambda: deque(maxlen=4096))
    sample_latency_s: deque[float] = field(default_factory=lambda: deque(maxlen=4096))
    # the same two on this thread's CPU clock: immune to the OS scheduling other processes in between
    step_cpu_s: deque[float] = field(default_factory=lambda: deque(maxlen=4096))
    sample_cpu_s: deque[float] = field(default_factory=lambda: deque(maxlen=4096))


@dataclass(slots=True)
class StreamMarker:
    """A wristband stream event in the merge, in order with the samples: ``gap`` (``n_lost`` samples
    lost just before the next one), ``link_lost`` or ``imu_ranges`` (a HELLO with other full scales
    ``ranges``: +-g, +-dps, None: the fusion's default, for the samples received after it); ``t``: its
    place on the stream timeline."""

    t: float
    kind: str
    n_lost: int = 0
    recv_wall: float = 0.0
    ranges: tuple[float | None, float | None] = (None, None)


@dataclass
class _HeadsetSource:
    client_id: int
    clock: ClockModel | None  # None: times already on the stream timeline
    last_t: float = -math.inf  # last frame time (stream timeline)
    last_raw_t: float = -math.inf  # last accepted frame time as the client sent it
    last_rx_wall: float = 0.0
    ended: bool = False
    connected: bool = True


class Pipeline:
    """Wires a transport, the tracker (fusion + engine) and an optional headset server."""

    def __init__(
        self,
        transport: Transport,
        engine: Any = None,
        server: Any = None,
        config: PipelineConfig | None = None,
        recorder: Any = None,
        tracker_factory: Callable[..., Tracker] | None = None,
    ) -> None:
        self.transport = transport
        self.engine = engine
        self.server = server
        self.config = config or PipelineConfig()
        self.recorder = recorder
        self.lockstep = (
            bool(transport.stream_timeline) if self.config.lockstep is None else bool(self.config.lockstep)
        )
        fs = self.config.imu_full_scale
        if fs is not None and (len(fs) != 2 or fs[0] not in ACCEL_SENS_NG or fs[1] not in GYRO_SENS_UDPS):
            raise ValueError(
                f"imu_full_scale {fs!r}: accel one of {sorted(ACCEL_SENS_NG)} g, gyro one of "
                f"{sorted(GYRO_SENS_UDPS)} dps (PROTOCOL.md CONFIG)"
            )
        fast_replay = bool(transport.stream_timeline) and getattr(transport, "speed", 1.0) is None
        want = self.config.coalesce_poses
        self._coalesce = fast_replay if want is None else bool(want)
        clock: ClockModel = (
            IdentityClock(getattr(transport, "stream_offset", 0.0))
            if transport.stream_timeline
            else ClockModel()
        )
        self.health = StreamHealth()
        self.timeline = DeviceTimeline(clock=clock, health=self.health)
        self.device_hello: DeviceHello | None = None
        self._si_hello: DeviceHello | None = None  # the HELLO that _si_scale was computed from
        self._si_scale = np.ones(6)  # raw -> SI factors (acc m/s^2 x3, gyro rad/s x3)
        self._si_finite = True  # all six factors finite: so is every sample
        self._ingest_error: Exception | None = None  # raised while merging a directly delivered message
        self.resampler: ImuResampler | None = None
        fusion = self.config.tracker.fusion
        # the calibrations a replay states (its session's), as offline, unless configured with its own
        stated = fusion.with_corrections(
            getattr(transport, "gyro_correction", None), getattr(transport, "acc_correction", None)
        )
        if stated is not fusion:
            self.config = replace(self.config, tracker=replace(self.config.tracker, fusion=stated))
        if self.recorder is not None:
            self.recorder.gyro_correction = self.config.tracker.fusion.gyro_correction
            self.recorder.acc_correction = self.config.tracker.fusion.acc_correction
        make = tracker_factory or Tracker
        self.tracker = make(engine=engine, config=self.config.tracker)
        self.stats = PipelineStats()
        self.poses: list[PoseOut] = []
        self.pinch_events: list[PinchOut] = []
        # IMU samples (one block per wristband frame) and stream events waiting for their turn
        self._imu: deque[ImuBlock | StreamMarker] = deque()
        self._n_waiting = 0  # samples (and stream markers) in _imu not processed yet
        # (key, frame on stream timeline or None: the headset left, rx wall)
        self._frames: deque[tuple[float, Frame | None, float]] = deque()
        self._headsets: dict[int, _HeadsetSource] = {}
        self._slot: int | None = None  # the client holding the streaming slot (``_primary``)
        self._link_up = True  # the wristband link (LinkEvent); down: NO_WRISTBAND
        self._truth: tuple[list[float], Any, int] | None = None  # (t, wrist positions, next index)
        self.truth_every_s = 1.0 / 50.0
        self.head_every_s = 1.0 / 30.0  # head poses to viewers
        self._next_head = -math.inf
        self._progress = asyncio.Event()
        self._haptic_id = 0
        self._ping_id = 0x8000  # (the transport's own PINGs on open count up from 1)
        self._rate_window: deque[tuple[float, int]] = deque(maxlen=256)
        self._next_hello_ask = -math.inf  # monotonic time of the next HELLO request allowed
        self._since_config = 0  # samples dropped since the last CONFIG (imu_full_scale)
        self._config_id = 0x4000
        self._scale_pending = False  # the band reports other scales than imu_full_scale: samples dropped
        self._scale_gave_up = False
        self._config_acked = False  # a CONFIG was ACKed OK and no HELLO has come since: scales unknown
        self._ranges: tuple[float | None, float | None] | None = None  # the last rails put into the merge
        self._last_processed_t = -math.inf
        self._imu_watermark = -math.inf  # time of the last IMU sample received (stream timeline)
        self._latency_visible = float(getattr(self.tracker, "frame_latency", 0.0))
        if server is not None:
            server.on_message = self.on_headset_message
            server.on_connection = self.on_headset_connection
            if self.lockstep and hasattr(server, "stream_rate_limit"):
                server.stream_rate_limit = None  # a replay's headset frames are the input, held in lockstep

    @property
    def _primary(self) -> int | None:
        return self._slot

    @_primary.setter
    def _primary(self, cid: int | None) -> None:
        self._slot = cid
        if self.server is not None:
            self.server.slot_holder = cid

    def _slot_free(self, now_wall: float) -> bool:
        """The streaming slot may be taken: nobody holds it, or its holder closed, ended (live) or went
        silent for ``slot_timeout_s`` (live)."""
        if self._slot is None:
            return True
        src = self._headsets.get(self._slot)
        if src is None or not src.connected:
            return True
        if self.lockstep:
            return False
        return src.ended or now_wall - src.last_rx_wall > self.config.slot_timeout_s

    def _headset_gone(self, src: _HeadsetSource) -> None:
        """The streaming headset left: a marker in the merge at its last frame's turn (HOOV poses stop
        there; the tracker is in HEADSET_GONE until a headset streams again)."""
        if self._slot == src.client_id:
            self._primary = None
        if src.last_t > -math.inf:
            self._frames.append((src.last_t + self._latency_visible, None, 0.0))
        self._progress.set()
        self._drain()

    def check_slot(self, now_wall: float | None = None) -> None:
        """Live: vacate the slot of a headset silent for ``slot_timeout_s`` (the runtime calls this ~10
        times a second)."""
        if self.lockstep or self._slot is None:
            return
        src = self._headsets.get(self._slot)
        now = time.monotonic() if now_wall is None else now_wall
        if src is not None and src.connected and now - src.last_rx_wall > self.config.slot_timeout_s:
            log.info("headset client %d silent for %.1f s: it loses the streaming slot", src.client_id,
                     now - src.last_rx_wall)  # fmt: skip
            self._headset_gone(src)

    # ================================================================= headset side (server callback)
    def on_headset_message(self, client: Any, msg: Any, recv_wall: float) -> None:
        """``HeadsetServer.on_message``: raises ValueError to reject (the client gets an error)."""
        cid = int(client.id)
        src = self._headsets.get(cid)
        if isinstance(msg, Hello):
            # a hello resets this client's timeline: a fresh clock model, any next t
            clock = None if msg.clock == "stream" or self.transport.stream_timeline else ClockModel()
            self._headsets[cid] = _HeadsetSource(cid, clock, last_rx_wall=recv_wall)
            if msg.takeover or (msg.clock == "stream" and self._slot_free(recv_wall)):
                # a replaying headset holds the IMU stream from now on (lockstep), even before frame 1;
                # takeover: a headset app restarting while its old connection has not timed out yet
                self._primary = cid
            status = self.status()
            send_to = getattr(self.server, "send_to", None)
            if send_to is not None:
                send_to(cid, status)
            elif self.server is not None:
                self.server.publish(status)
            return
        if src is None:  # no hello: assume the headset's own clock (live) / the stream clock (replay)
            src = _HeadsetSource(cid, None if self.transport.stream_timeline else ClockModel())
            self._headsets[cid] = src
        if isinstance(msg, End):
            src.ended = True
            if not self.lockstep and self._slot == cid:
                self._headset_gone(src)  # live: the stream is over, the slot is free
                return
            self._progress.set()
            self._drain()
            return
        if not isinstance(msg, Frame):
            return
        if cid != self._slot:
            if not self._slot_free(recv_wall):
                raise Rejected(
                    "slot_taken",
                    f"another headset (client {self._slot}) holds the streaming slot; it is free once that "
                    f"client closes or sends nothing for {self.config.slot_timeout_s:g} s, or send a hello "
                    "with takeover",
                )
            old = self._headsets.get(self._slot) if self._slot is not None else None
            if old is not None and old.connected and not self.lockstep:
                self._headset_gone(old)
            self._primary = cid
        # checks on the client's own t before anything moves (a rejected frame changes nothing)
        if msg.t <= src.last_raw_t:
            self.stats.headset_rejected += 1
            raise Rejected("time_not_increasing", f"frame time {msg.t!r} is not after the previous frame's")
        if src.clock is not None and src.last_raw_t > -math.inf:
            lead = (msg.t - src.last_raw_t) - (recv_wall - src.last_rx_wall)
            if lead > self.config.max_time_lead_s:
                self.stats.headset_rejected += 1
                raise Rejected(
                    "time_jump",
                    f"frame time {msg.t!r} is {lead:.3f} s further ahead of the previous frame's than the "
                    f"wall time since (at most {self.config.max_time_lead_s:g} s); send a hello to restart",
                )
        if src.clock is not None:
            src.clock.observe(msg.t, recv_wall)
            t = src.clock.to_host_list([float(msg.t)])[0]  # to_host on floats (pinned bit for bit)
            if t <= src.last_t:  # the model's offset stepped down under an increasing client time
                t = math.nextafter(src.last_t, math.inf)
        else:
            t = msg.t
        src.last_raw_t = msg.t
        src.last_t = t
        src.last_rx_wall = recv_wall
        src.ended = False
        self.stats.headset_frames += 1
        if t != msg.t:
            msg = Frame(t=t, head=msg.head, hand_tracked=msg.hand_tracked, hand=msg.hand)
        self._frames.append((t + self._latency_visible, msg, recv_wall))
        if self.recorder is not None:
            self.recorder.frame(msg)
        self._progress.set()
        self._drain()

    def on_headset_connection(self, client: Any, connected: bool) -> None:
        src = self._headsets.get(int(client.id))
        if src is not None and not connected:
            src.connected = False
            if self._slot == src.client_id:
                if src.ended and self.lockstep:  # a replay that finished: its stream simply ended
                    self._primary = None
                    self._progress.set()
                    self._drain()
                else:
                    self._headset_gone(src)
            gone = [k for k, v in self._headsets.items() if not v.connected]
            for k in gone[:-16]:  # keep the last few for inspection; bounded over many reconnects
                del self._headsets[k]

    def _headset_holds(self, now_wall: float) -> tuple[bool, float]:
        """(does a headset stream still hold IMU samples?, its visible watermark on the stream timeline)"""
        if self._primary is None:
            return False, math.inf
        src = self._headsets.get(self._primary)
        if src is None or src.ended or not src.connected:
            return False, math.inf
        if self.lockstep and now_wall - src.last_rx_wall > self.config.headset_stall_s:
            return False, math.inf
        return True, src.last_t + self._latency_visible

    # ======================================================================= wristband side
    def _on_received(self, r: Received) -> None:
        msg = r.msg
        if isinstance(msg, ImuBatch):
            self._on_batch(msg, r.host_time)
        elif isinstance(msg, DeviceHello):
            if self.device_hello is None or msg.tick_ns != self.device_hello.tick_ns:
                self.timeline.set_tick_ns(msg.tick_ns)
            self.device_hello = msg
            self._config_acked = False
            why = rate_warning(self.tracker.config.fusion.pinch, msg.sample_rate_hz)
            if why is not None and why != self.stats.pinch_warning:
                log.warning("%s", why)
            self.stats.pinch_warning = why
            self.tracker.set_stream_rate(msg.sample_rate_hz)
            band = (int(msg.accel_fs_g), int(msg.gyro_fs_dps))
            ranges = self.transport.imu_ranges or band
            if ranges != self._ranges:
                # the fusion's rails, in order with the samples: those received after this HELLO
                self._ranges = ranges
                self._imu.append(
                    StreamMarker(self._imu_watermark, "imu_ranges", recv_wall=r.host_time, ranges=ranges)
                )
                self._n_waiting += 1
            want = self.config.imu_full_scale
            self._scale_pending = want is not None and band != tuple(want) and not self._scale_gave_up
            self._configure_resampling(msg.sample_rate_hz)
            if self.recorder is not None:
                self.recorder.device(msg, ranges)
        elif isinstance(msg, DeviceStatus):
            self.stats.device_status = {
                "battery_mv": msg.battery_mv,
                "fifo_overruns": msg.fifo_overruns,
                "ring_drops": msg.ring_drops,
                "cmd_rejected": msg.cmd_rejected,
                "temperature_c": msg.temperature_c,
            }
        elif isinstance(msg, Ack):
            if msg.cmd_type == HapticCommand.TYPE:
                self.stats.haptic_acks += 1
            elif msg.cmd_type == ConfigCommand.TYPE and msg.status == ACK_OK:
                self._config_acked = True  # the band has switched: its HELLO (next, normally) says to what
            elif msg.cmd_type == ConfigCommand.TYPE and msg.status != ACK_OK:
                self.stats.config_refused += 1
                self._scale_pending, self._scale_gave_up = False, True  # the band said no: keep its scales
                log.warning(
                    "the wristband refused the full scale %s (ACK status %d)",
                    self.config.imu_full_scale,
                    msg.status,
                )
        elif isinstance(msg, LinkEvent):
            self._link_up = bool(msg.connected)
            if not msg.connected:  # in order with the samples still waiting in the merge
                self._imu.append(StreamMarker(self._imu_watermark, "link_lost", recv_wall=r.host_time))
                self._n_waiting += 1
            log.info("wristband link %s: %s", "up" if msg.connected else "down", msg.detail)

    def _ask_hello(self, now: float) -> None:
        """A band that streams before its HELLO reached us (the answer to the transport's PING on open was
        lost, or the band was already streaming): ask again, at most every ``hello_retry_s``."""
        if now < self._next_hello_ask:
            return
        self._next_hello_ask = now + self.config.hello_retry_s
        self._ping_hello()

    def _ping_hello(self) -> None:
        """One PING with the HELLO flag (counted in ``hello_requests``)."""
        self._ping_id = (self._ping_id + 1) & 0xFFFF
        self._send_command(Ping(id=self._ping_id, flags=PING_FLAG_HELLO))
        self.stats.hello_requests += 1

    def _config_tick(self, n: int) -> None:
        """``n`` samples of a band that reports other full scales than ``imu_full_scale`` were dropped: a
        CONFIG with those (its other fields as its HELLO reports them, the status period the firmware's
        1 s) at the first and then every ``hello_retry_s`` of its samples (the band's time, whatever the
        replay speed), at most ``config_tries`` times; then keep the band's scales. The band answers ACK
        and, where it applied it, a HELLO with the new scales, which ends the wait. A band that ACKed a
        CONFIG but whose HELLO has not come (BLE below an ATT MTU of 39 cannot notify it) is asked for it
        instead, every ``hello_retry_s``, and its samples stay dropped: their scale is unknown."""
        want, hello = self.config.imu_full_scale, self.device_hello
        if want is None or hello is None:
            return
        due = (
            self.stats.configs_sent == 0
            or self._since_config >= self.config.hello_retry_s * hello.sample_rate_hz
        )
        self._since_config += n
        if not due:
            return
        if self._config_acked:  # the band took a CONFIG but its HELLO has not come: its scales are unknown
            self._since_config = n
            self._request_hello()
            return
        if self.stats.configs_sent >= self.config.config_tries:
            self._scale_pending, self._scale_gave_up = False, True
            log.warning(
                "the wristband kept +-%d g / +-%d dps after %d CONFIGs asking for +-%d g / +-%d dps",
                hello.accel_fs_g, hello.gyro_fs_dps, self.stats.configs_sent, want[0], want[1],
            )  # fmt: skip
            return
        self._since_config = n
        self._config_id = (self._config_id + 1) & 0xFFFF
        cmd = ConfigCommand(
            id=self._config_id, stream_enable=1, samples_per_frame=hello.samples_per_frame,
            status_period_ms=1000, accel_fs_g=int(want[0]), gyro_fs_dps=int(want[1]),
        )  # fmt: skip
        self._send_command(cmd)
        self.stats.configs_sent += 1

    def _request_hello(self) -> None:
        """Ask for the band's HELLO now: read it where the transport can (BLE's info characteristic: at
        an ATT MTU below 39 a HELLO is never notified), else a PING with the HELLO flag."""
        refresh = getattr(self.transport, "refresh_hello", None)
        if refresh is None:
            self._ping_hello()
            return
        task = asyncio.get_running_loop().create_task(refresh())
        task.add_done_callback(lambda _t: None)
        self.stats.hello_requests += 1

    def _send_command(self, cmd: HapticCommand | Ping | ConfigCommand) -> bool:
        """One command to the wristband from the loop thread: written at once where the transport can
        (serial ``send_now``: its result), else sent by a task (True: handed over)."""
        send_now = getattr(self.transport, "send_now", None)
        if send_now is not None:
            return bool(send_now(cmd))
        task = asyncio.get_running_loop().create_task(self.transport.send(cmd))
        task.add_done_callback(lambda _t: None)
        return True

    def link_counts(self) -> dict[str, object]:
        """What the wristband link lost, dropped or rejected so far (the end-of-run summary, a
        recording's meta ``link``)."""
        h, ts = self.health, self.transport.stats
        return {
            "samples": h.samples,
            "lost_samples": h.lost_samples,
            "lost_frames": h.lost_frames,
            "duplicates": h.duplicates,
            "restarts": h.restarts,
            "samples_before_hello": self.stats.samples_before_hello,
            "hello_requests": self.stats.hello_requests,
            "samples_before_full_scale": self.stats.samples_before_full_scale,
            "decode_errors": dict(sorted(ts.decode_errors.items())),
            "queue_drops": ts.queue_drops,
            "disconnects": ts.disconnects,
        }

    def _configure_resampling(self, stream_hz: float) -> None:
        if self.engine is None:
            return
        model_hz = float(self.engine.info.sample_rate)
        need = abs(stream_hz / model_hz - 1.0) > self.config.resample_tolerance
        if need and (self.resampler is None or self.resampler.rate != model_hz):
            log.info("wristband at %.2f Hz, model at %.2f Hz: resampling the IMU stream", stream_hz, model_hz)
            self.resampler = ImuResampler(model_hz)
        elif not need:
            self.resampler = None

    def _on_batch(self, b: ImuBatch, recv_wall: float) -> None:
        if self.device_hello is None:  # PROTOCOL.md section 6: no scales before a HELLO
            self.stats.samples_before_hello += b.n
            self._ask_hello(recv_wall)
            return
        if self._scale_pending:  # not yet at the full scale asked for: one scale per stream
            self.stats.samples_before_full_scale += b.n
            self._config_tick(b.n)
            return
        tb = self.timeline.add_batch(
            b.first_sample_index, b.n, b.t0, b.period_ns, recv_wall, seq=b.seq,
            stream_start=bool(b.flags & IMU_FLAG_STREAM_START),
        )  # fmt: skip
        if tb is None:
            return
        host = tb.host_s
        if tb.gap:
            self._imu.append(StreamMarker(host[0], "gap", tb.gap, recv_wall))
            self._n_waiting += 1
        if self._si_hello is not self.device_hello:  # raw -> SI factors (ProtocolError on a bad HELLO)
            self._si_scale = np.asarray(si_scale_row(self.device_hello), np.float64).reshape(6)
            self._si_finite = bool(np.isfinite(self._si_scale).all())
            self._si_hello = self.device_hello
        skip = b.n - len(host)  # overlap trimmed by the timeline
        raw = b.samples[skip:] if skip else b.samples
        si = raw * self._si_scale  # (n, 6) float64: acc m/s^2 | gyro rad/s (int16 -> float64 is exact)
        if self.recorder is not None:
            self.recorder.imu(
                tb.host_t, si[:, :3], si[:, 3:], raw, recv_wall, bool(b.flags & IMU_FLAG_HAPTIC_ACTIVE)
            )
        now = time.monotonic()
        self._rate_window.append((now, len(host)))
        self._imu_watermark = host[-1]
        rs = self.resampler
        if rs is None:
            blk = ImuBlock(host, si, recv_wall, all_finite=self._si_finite)
        else:
            outs: list[tuple[float, ...]] = []
            for t, r in zip(host, si.tolist(), strict=True):
                outs.extend(rs.push((t, r[0], r[1], r[2], r[3], r[4], r[5])))
            if not outs:
                return
            arr = np.array(outs, np.float64).reshape(-1, 7)
            blk = ImuBlock(arr[:, 0].tolist(), arr[:, 1:], recv_wall)
        blk.haptic = bool(b.flags & IMU_FLAG_HAPTIC_ACTIVE)  # (resampled: the resampler lags within a batch)
        self._imu.append(blk)
        self._n_waiting += len(blk)

    # ========================================================================== the merge
    def _drain(self, force: bool = False) -> None:
        """Process everything whose turn has come (see module docstring)."""
        self._merge(force)
        if self._coalesce and self.server is not None:
            self.server.flush()  # (inside a headset socket read: at the end of that read)

    def _merge(self, force: bool) -> None:
        imu, frames = self._imu, self._frames
        now_wall = time.monotonic()
        holds, watermark = (False, math.inf) if force else self._headset_holds(now_wall)
        lockstep, max_hold = self.lockstep, self.config.max_hold_s
        while imu or frames:
            head = imu[0] if imu else None
            head_t = math.inf
            if head is not None:
                head_t = head.t if isinstance(head, StreamMarker) else head.t[head.start]
            if frames and (head is None or frames[0][0] <= head_t):
                if head is None and lockstep and not force and frames[0][0] > self._imu_watermark:
                    break  # lockstep: the wristband stream has not reached this frame yet
                key, fr, _rx = frames.popleft()
                if fr is None:  # the streaming headset left here (``_headset_gone``)
                    self.tracker.headset_gone()
                    continue
                if key < self._last_processed_t:
                    self.stats.late_frames += 1
                if fr.head is not None and fr.t >= self._next_head:
                    self._publish_head(fr)
                self._emit(self.tracker.on_frame(fr.t, fr.head, fr.hand_tracked, fr.hand))
                continue
            assert head is not None
            # a sample waits while a headset holds the stream and has not passed it (lockstep, or live
            # for at most max_hold_s after its frame arrived)
            held = holds and (lockstep or now_wall - head.recv_wall < max_hold)
            if isinstance(head, StreamMarker):
                if held and head.t > watermark:
                    break
                imu.popleft()
                self._n_waiting -= 1
                if head.kind == "gap":
                    self.tracker.gap(head.n_lost)
                elif head.kind == "imu_ranges":
                    self.tracker.set_imu_ranges(*head.ranges)
                else:
                    self.tracker.link_lost()
                continue
            blk = head
            # the samples that go before the next headset frame (key <= t: the frame first) and the hold
            t, i = blk.t, blk.start
            j, n = i, len(t)
            key = frames[0][0] if frames else math.inf
            while j < n and not (key <= t[j]) and not (held and t[j] > watermark):
                j += 1
            if j == i:
                break  # held (a frame due first was taken above)
            self._process_block(blk, i, j)
            if j == n:
                imu.popleft()
            else:
                blk.start = j

    def _process_block(self, blk: ImuBlock, i0: int, i1: int) -> None:
        """Samples ``i0..i1-1`` of one block: fusion, tracker, their poses and pinches in sample order."""
        t = blk.t
        self._last_processed_t = t[i1 - 1]
        n = i1 - i0
        self._n_waiting -= n
        st = self.stats
        st.imu_samples += n
        t_in = time.perf_counter()
        cpu = self.config.measure_cpu
        c_in = time.thread_time() if cpu else 0.0
        if blk.finite is not None:
            st.nonfinite_samples += blk.finite[i0:i1].count(False)
        outs, hits = self.tracker.on_block(blk, i0, i1)
        step = False
        if self._truth is not None or hits:
            # in sample order: truth (before the sample), then its pinch, then its pose
            oi = hi = 0
            for k in range(i0, i1):
                if self._truth is not None:
                    self._publish_truth(t[k])
                while hi < len(hits) and hits[hi][0] == k:
                    self._on_pinch(hits[hi][1])
                    hi += 1
                while oi < len(outs) and outs[oi][0] == k:
                    o = outs[oi][1]
                    step = step or o.model_pose is not None
                    self._emit([o])
                    oi += 1
        elif outs:
            poses = [o for _, o in outs]
            step = any(o.model_pose is not None for o in poses)
            self._emit(poses)
        dt = time.perf_counter() - t_in
        if step:  # a block that completes a model step: its time is the step's latency
            st.step_latency_s.append(dt)
            st.e2e_latency_s.append(time.monotonic() - blk.recv_wall)
            if cpu:
                st.step_cpu_s.append(time.thread_time() - c_in)
        else:  # the others: their time per sample
            st.sample_latency_s.append(dt / n)
            if cpu:
                st.sample_cpu_s.append((time.thread_time() - c_in) / n)
        if getattr(self.engine, "pending", False):
            self.engine.flush()  # a split RMT's segment boundary, after the pose has gone out

    def _publish_head(self, fr: Frame) -> None:
        server = self.server
        if server is None or len(getattr(server, "clients", ())) < 2 or fr.head is None:
            return  # only the streaming headset: nobody else to show the head to
        self._next_head = fr.t + self.head_every_s
        server.publish(HeadOut(t=fr.t, p=fr.head.p, q=fr.head.q), skip=self._slot)

    def set_truth(self, t: Any, wrist_pos: Any) -> None:
        """A replay with ground truth: publish ``truth`` messages (~50 Hz) for viewers."""
        self._truth = (np.asarray(t, np.float64).tolist(), np.asarray(wrist_pos, np.float64), 0)
        self._next_truth = -math.inf

    def _publish_truth(self, t: float) -> None:
        assert self._truth is not None
        ts, pos, i = self._truth
        n = len(ts)
        while i + 1 < n and ts[i + 1] <= t:
            i += 1
        self._truth = (ts, pos, i)
        if t < self._next_truth or self.server is None or not self.server.has_clients:
            return
        self._next_truth = t + self.truth_every_s
        p = pos[i]
        if np.all(np.isfinite(p)):
            self.server.publish(Truth(t=ts[i], p=(float(p[0]), float(p[1]), float(p[2]))))

    def _emit(self, outs: list[PoseOut]) -> None:
        for o in outs:
            self.stats.poses_out += 1
            if self.config.keep_outputs:
                self.poses.append(o)
            if self.server is not None and o.publish and self.server.has_clients:
                flush = not self._coalesce
                self.server.publish_pose(o.t, o.source, o.pos, o.quat, o.pinch_point, o.since_handoff, flush)

    def _on_pinch(self, p: Any) -> None:
        """One event -> ONE haptic command to the wristband and ONE pinch message to the headset."""
        self.stats.pinches += 1
        self._haptic_id = (self._haptic_id + 1) & 0xFFFF
        cmd = HapticCommand(
            id=self._haptic_id,
            frequency_hz=self.config.haptic_frequency_hz,
            cycles=self.config.haptic_cycles,
            amplitude=self.config.haptic_amplitude,
            decay_pct=self.config.haptic_decay_pct,
        )
        sent = self._send_command(cmd)
        if sent:
            self.stats.haptics_sent += 1
        point = (float(p.point[0]), float(p.point[1]), float(p.point[2]))
        ev = PinchOut(t=p.t, point=point, source=p.source, score=float(p.score), haptic_sent=sent)
        if self.config.keep_outputs:
            self.pinch_events.append(ev)
        if self.server is not None:
            self.server.publish(PinchEvent(t=p.t, point=point, source=p.source, score=float(p.score)))

    # ========================================================================= status
    def rate_hz(self) -> float:
        w = self._rate_window
        if len(w) < 2 or time.monotonic() - w[-1][0] > 1.0:
            return 0.0  # (nothing for a second: no rate, not the last one seen)
        span = w[-1][0] - w[0][0]
        return sum(n for _, n in list(w)[1:]) / span if span > 0 else 0.0

    def status(self) -> Status:
        lat = self.stats.step_latency_s
        med = float(np.median(np.asarray(lat))) * 1e3 if lat else 0.0
        model = ""
        if self.engine is not None:
            model = f"{self.engine.info.variant} {self.engine.info.precision}"
        no_band = self.device_hello is None or not self._link_up
        return Status(
            t=self.now(),
            state=STATE_NO_WRISTBAND if no_band else self.tracker.state_name(),
            rate_hz=self.rate_hz(),
            loss=self.health.loss,
            latency_ms=med,
            transport=self.transport.describe(),
            model=model,
            clients=len(self.server.clients) if self.server is not None else 0,
        )

    def now(self) -> float:
        """The present on the timeline of ``pose.t``: the host clock live; in a replay (stream timeline)
        the time of the latest IMU sample processed (of the latest received before any is processed)."""
        if not self.transport.stream_timeline:
            return time.monotonic()
        for t in (self._last_processed_t, self._imu_watermark):
            if t > -math.inf:
                return float(t)
        return float(getattr(self.transport, "stream_offset", 0.0))

    def _send_status(self) -> None:
        if self.server is not None:
            self.server.publish(self.status())

    async def _status_loop(self, on_status: Callable[[Pipeline], None] | None) -> None:
        while True:
            await asyncio.sleep(self.config.status_period_s)
            self._send_status()
            if on_status is not None:
                on_status(self)

    async def _slot_loop(self) -> None:
        """Live: a silent streaming headset loses the slot after ``slot_timeout_s``."""
        while True:
            await asyncio.sleep(min(0.1, self.config.slot_timeout_s / 4))
            self.check_slot()

    async def _tick_loop(self) -> None:
        """Live: release samples whose hold time expired even when nothing else arrives."""
        while True:
            await asyncio.sleep(0.005)
            if self._imu:
                self._drain()

    # ============================================================================ run
    async def run(
        self,
        stop: asyncio.Event | None = None,
        on_status: Callable[[Pipeline], None] | None = None,
        headset_grace_s: float = 5.0,
    ) -> None:
        """Run until the transport ends (replay) or ``stop`` is set; then flush what is pending."""
        self._ingest_error = None
        if self.config.direct:
            self.transport.set_sink(self._ingest, self._room)
        await self.transport.start()
        tasks = [asyncio.create_task(self._status_loop(on_status))]
        if not self.lockstep:
            tasks.append(asyncio.create_task(self._slot_loop()))
        if not self.lockstep and self.config.max_hold_s > 0:
            tasks.append(asyncio.create_task(self._tick_loop()))
        stopped = False
        if stop is not None:

            async def watch() -> None:
                nonlocal stopped
                await stop.wait()
                stopped = True
                await self.transport.close()  # ends the receive loop below

            tasks.append(asyncio.create_task(watch()))
        try:
            recv, recv_nowait, on_received = (
                self.transport.recv,
                self.transport.recv_nowait,
                self._on_received,
            )
            while True:
                r = await recv()
                if r is None:
                    break
                on_received(r)
                # take whatever else is queued without yielding, then merge once
                while True:
                    nxt = recv_nowait()
                    if nxt is False:
                        break
                    if nxt is None:
                        self._drain()
                        raise _TransportEnded
                    on_received(nxt)  # type: ignore[arg-type]
                self._drain()
                if self.lockstep and self._n_waiting > self.config.max_pending:
                    await self._backpressure()
            if self._ingest_error is not None:  # raised where the receive loop would have raised it
                raise self._ingest_error
        except _TransportEnded:
            if self._ingest_error is not None:
                raise self._ingest_error from None
        finally:
            self.transport.set_sink(None)
            # replay finished: give the headset stream time to catch up, then process everything
            deadline = time.monotonic() + headset_grace_s
            while self._imu and time.monotonic() < deadline and not stopped:
                holds, _ = self._headset_holds(time.monotonic())
                if not holds:
                    break
                self._progress.clear()
                with contextlib.suppress(TimeoutError):
                    await asyncio.wait_for(self._progress.wait(), 0.05)
                self._drain()
            self._drain(force=True)
            for t in tasks:
                t.cancel()
            await self.transport.close()
            self._send_status()

    def _ingest(self, r: Received) -> None:
        """Direct delivery (``PipelineConfig.direct``): one transport message in, merged at once, on the
        loop thread, from the transport's read callback or task (no queue, no hop to the run loop)."""
        if self._ingest_error is not None:
            return
        try:
            self._on_received(r)
            self._drain()
        except Exception as exc:  # e.g. a HELLO the model does not match: run() raises it
            self._ingest_error = exc
            self.transport.set_sink(None)
            self.transport.end_recv()

    def _room(self) -> Awaitable[None] | None:
        """Asked by a paced replay after each direct delivery: ``None`` (go on) or what to await first
        (the lockstep backpressure)."""
        if self.lockstep and self._n_waiting > self.config.max_pending:
            return self._backpressure()
        return None

    async def _backpressure(self) -> None:
        """Lockstep: stop reading the transport while too many samples wait for the headset."""
        while self.lockstep and self._n_waiting > self.config.max_pending:
            holds, _ = self._headset_holds(time.monotonic())
            if not holds:
                self._drain()
                return
            self._progress.clear()
            with contextlib.suppress(TimeoutError):
                await asyncio.wait_for(self._progress.wait(), 0.05)
            self._drain()


class _TransportEnded(Exception):
    pass


__all__ = ["SOURCE_HOOV", "PinchOut", "Pipeline", "PipelineConfig", "PipelineStats"]
