"""The one transport interface the pipeline sees: an asyncio stream of decoded wristband messages.

Why asyncio (not threads) at the interface: the headset WebSocket server (``websockets``) and BLE
(``bleak``) are asyncio-native, so the runtime is one event loop that runs the server, the transport
and the pipeline without locks. Links whose library is blocking (pyserial) read in one background
thread - portable to Windows/macOS, where ``loop.add_reader`` on a serial port does not exist - stamp
the receive time there (closest to the bytes' arrival), decode there, and hand the messages to the loop
with ``call_soon_threadsafe``.

Every transport yields ``Received(msg, host_time)``: ``msg`` is a codec message (``DeviceHello``,
``ImuBatch``, ``DeviceStatus``, ``Ack``) or a ``LinkEvent`` (connected / disconnected, so the pipeline can
reset its timeline); ``host_time`` is ``time.monotonic()`` at arrival (replay: the stream timeline).
"""

from __future__ import annotations

import asyncio
import time
from abc import ABC, abstractmethod
from collections.abc import AsyncIterator, Awaitable, Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from hoov_edge.transport.codec import Message

if TYPE_CHECKING:
    from hoov_edge.fusion.acccal import AccCorrection
    from hoov_edge.fusion.gyrocal import Matrix3


@dataclass(frozen=True)
class LinkEvent:
    """The link came up (``connected=True``) or went away; ``detail`` says why."""

    connected: bool
    detail: str = ""
    KIND = "link"


@dataclass(frozen=True)
class Received:
    msg: Message | LinkEvent
    host_time: float


@dataclass
class TransportStats:
    """Health counters of one transport (since it was created)."""

    connected: bool = False
    connects: int = 0
    disconnects: int = 0
    bytes_in: int = 0
    messages_in: int = 0
    decode_errors: dict[str, int] = field(default_factory=dict)
    commands_sent: int = 0
    send_errors: int = 0
    queue_drops: int = 0  # messages dropped because the pipeline fell behind (bounded queue)
    rssi_dbm: int | None = None  # BLE: RSSI seen in the last advertisement
    last_rx: float = 0.0

    @property
    def errors(self) -> int:
        return sum(self.decode_errors.values())

    def count_error(self, reason: str) -> None:
        self.decode_errors[reason] = self.decode_errors.get(reason, 0) + 1

    def as_dict(self) -> dict[str, object]:
        return {
            "connected": self.connected,
            "connects": self.connects,
            "disconnects": self.disconnects,
            "bytes_in": self.bytes_in,
            "messages_in": self.messages_in,
            "decode_errors": dict(self.decode_errors),
            "commands_sent": self.commands_sent,
            "send_errors": self.send_errors,
            "queue_drops": self.queue_drops,
            "rssi_dbm": self.rssi_dbm,
        }


class Transport(ABC):
    """``await start()``; ``async for r in transport``; ``await send(cmd)``; ``await close()``."""

    name: str = "transport"
    #: True when ``host_time`` is already the stream timeline (replay), so no clock fit is wanted.
    stream_timeline: bool = False
    #: The sensor's full scales (+-g, +-dps; None each: the fusion's default) where the HELLO's are only the
    #: wire's (a replay: the session's stated ones, ``fusion.pipeline.imu_ranges_of``); None: a band, whose
    #: HELLO states them. The fusion's rails follow these.
    imu_ranges: tuple[float | None, float | None] | None = None
    #: The gyro calibration the stream states (a replay: the session's ``meta.device.gyro_correction``,
    #: ``fusion.pipeline.gyro_correction_of``); the runtime reads the gyro through it unless given its own.
    gyro_correction: Matrix3 | None = None
    #: The accelerometer calibration the stream states (a replay: ``meta.device.acc_correction``), as above.
    acc_correction: AccCorrection | None = None

    def __init__(self, max_queue: int = 4096) -> None:
        self.stats = TransportStats()
        self._queue: asyncio.Queue[Received | None] = asyncio.Queue(maxsize=max_queue)
        self._loop: asyncio.AbstractEventLoop | None = None
        self._closed = False
        self._sink: Callable[[Received], None] | None = None
        self._room: Callable[[], Awaitable[None] | None] | None = None

    # ----------------------------------------------------------------------------- interface
    @abstractmethod
    async def start(self) -> None:
        """Begin connecting and reading in the background (returns at once)."""

    @abstractmethod
    async def send(self, msg: Message) -> bool:
        """Send one command; ``False`` (and ``stats.send_errors``) when the link is down."""

    async def close(self) -> None:
        """Stop reading; the iterator ends after the messages already queued."""
        if not self._closed:
            self._closed = True
            self._put(None)

    def describe(self) -> str:
        return self.name

    def set_sink(
        self,
        sink: Callable[[Received], None] | None,
        room: Callable[[], Awaitable[None] | None] | None = None,
    ) -> None:
        """Hand each message to ``sink(r)`` on the loop thread as it arrives instead of queueing it for
        ``recv`` (one event-loop pass less per message); the end (``None`` after ``close``) still comes
        through ``recv``. ``room()``: asked after each delivery by transports that can wait (a replay):
        ``None`` to go on, or an awaitable to wait for first, so the consumer can hold them back; live
        links cannot wait and ignore it. ``sink=None``: queue again.
        A replay as fast as possible keeps its queue (the consumer merges what is queued in bulk)."""
        self._sink = sink
        self._room = room if sink is not None else None

    # ------------------------------------------------------------------------------- reading
    async def recv(self, timeout: float | None = None) -> Received | None:
        """The next message, or ``None`` when closed (or on timeout)."""
        try:
            if timeout is None:
                return await self._queue.get()
            return await asyncio.wait_for(self._queue.get(), timeout)
        except TimeoutError:
            return None

    def recv_nowait(self) -> Received | bool | None:
        """Next message without waiting; ``False`` when none is queued (``None`` = closed)."""
        try:
            return self._queue.get_nowait()
        except asyncio.QueueEmpty:
            return False

    async def __aiter__(self) -> AsyncIterator[Received]:
        while True:
            r = await self._queue.get()
            if r is None:
                return
            yield r

    # ---------------------------------------------------------------- for implementations
    def _bind_loop(self) -> None:
        self._loop = asyncio.get_running_loop()

    def end_recv(self) -> None:
        """Make a waiting ``recv`` return ``None`` now (the consumer stops; ``close`` still follows)."""
        self._put(None)

    def _put(self, item: Received | None) -> None:
        sink = self._sink
        if sink is not None and item is not None:
            sink(item)
            return
        try:
            self._queue.put_nowait(item)
        except asyncio.QueueFull:
            if item is None:  # make room for the end marker
                self._queue.get_nowait()
                self._queue.put_nowait(None)
            else:
                self.stats.queue_drops += 1

    def _deliver(self, msg: Message | LinkEvent, host_time: float | None = None) -> None:
        """Loop thread: queue one message."""
        if self._closed:
            return
        self.stats.messages_in += 0 if isinstance(msg, LinkEvent) else 1
        self.stats.last_rx = time.monotonic()
        self._put(Received(msg, time.monotonic() if host_time is None else host_time))

    def _deliver_threadsafe(self, items: list[Received]) -> None:
        """Reader thread: queue messages on the loop."""
        loop = self._loop
        if loop is None or loop.is_closed():
            return

        def put_all() -> None:
            if self._closed:
                return
            for it in items:
                if not isinstance(it.msg, LinkEvent):
                    self.stats.messages_in += 1
                self._put(it)
            self.stats.last_rx = time.monotonic()

        try:
            loop.call_soon_threadsafe(put_all)
        except RuntimeError:  # loop closed while the thread was reading
            pass
