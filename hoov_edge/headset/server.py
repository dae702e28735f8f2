"""The runtime's WebSocket server for headset apps (``websockets``' Sans-I/O protocol on asyncio).

* Any number of clients. Inbound messages are parsed with :mod:`hoov_edge.headset.protocol` and handed
  to ``on_message(client, msg, recv_time)`` from the socket's read callback; a malformed message gets
  an ``error`` reply and the connection stays open.
* ``publish(msg)`` writes a server message to every open connection without awaiting any of them, so a
  slow or vanished client costs nothing else (keepalive pings close dead ones; a connection whose
  unsent data passes ``max_buffer`` bytes is dropped).

Why Sans-I/O: ``websockets``' own asyncio connection hands every message to a per-connection task
through a queue, one more event-loop pass per headset frame; here the WebSocket protocol (handshake,
framing, masking, ping/pong, closing handshake, size limits) is still ``websockets.server.
ServerProtocol``, fed straight from ``asyncio.Protocol.data_received``: ~150 -> ~110 us of CPU per
received frame on the development VM (the runtime takes ~72 a second).
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from websockets.frames import CloseCode, Opcode
from websockets.http11 import Request
from websockets.protocol import State
from websockets.server import ServerProtocol

from hoov_edge.headset.protocol import (
    MAX_MESSAGE_BYTES,
    ErrorReply,
    Hello,
    Inbound,
    Outbound,
    ProtocolError,
    encode,
    encode_pose,
    encode_pose_binary,
    parse_message,
)

log = logging.getLogger(__name__)


@dataclass
class ClientInfo:
    """One connected headset app."""

    id: int
    remote: str
    name: str = ""
    clock: str = "headset"  # "headset" (align its clock) | "stream" (already on the stream timeline)
    binary: bool = False  # its hello asked for binary pose messages
    received: int = 0
    rejected: int = 0
    connected_at: float = field(default_factory=time.monotonic)


@dataclass
class ServerStats:
    connections: int = 0  # total accepted
    disconnects: int = 0
    received: int = 0
    rejected: int = 0
    published: int = 0


MessageHandler = Callable[[ClientInfo, Inbound, float], None]
ConnectionHandler = Callable[[ClientInfo, bool], None]


class HeadsetServer:
    """WebSocket server; ``await start()`` then ``publish()``; ``await stop()`` at the end."""

    def __init__(
        self,
        host: str = "127.0.0.1",
        port: int = 8765,
        on_message: MessageHandler | None = None,
        on_connection: ConnectionHandler | None = None,
        clock: Callable[[], float] = time.monotonic,
        ping_interval: float = 5.0,
        ping_timeout: float = 10.0,
        max_buffer: int = 4 * 2**20,
    ) -> None:
        self.host = host
        self.port = port
        self.on_message = on_message
        self.on_connection = on_connection
        self.clock = clock
        self.ping_interval = ping_interval
        self.ping_timeout = ping_timeout
        self.max_buffer = max_buffer
        self.stats = ServerStats()
        self._server: asyncio.Server | None = None
        self._conns: dict[_Connection, ClientInfo] = {}
        self._all: set[_Connection] = set()  # also those still in the opening handshake
        self._next_id = 1
        self._keepalive: asyncio.Task[None] | None = None
        self._queued: set[_Connection] = set()  # connections holding unflushed pose messages
        self._dispatching = False  # handing one socket read's messages to on_message

    # ------------------------------------------------------------------------------ lifecycle
    async def start(self) -> int:
        """Start listening; returns the bound port (``port=0`` picks a free one)."""
        loop = asyncio.get_running_loop()
        self._server = await loop.create_server(lambda: _Connection(self), self.host, self.port)
        sock = next(iter(self._server.sockets))
        self.port = int(sock.getsockname()[1])
        self._keepalive = loop.create_task(self._keepalive_loop())
        log.info("headset server listening on ws://%s:%d", self.host, self.port)
        return self.port

    async def stop(self) -> None:
        """Stop listening and close every connection (close code 1001, going away)."""
        if self._server is None:
            return
        self._server.close()
        if self._keepalive is not None:
            self._keepalive.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._keepalive
        for c in list(self._all):
            c.close(CloseCode.GOING_AWAY, "server shutting down")
        deadline = time.monotonic() + 1.0
        while self._all and time.monotonic() < deadline:
            await asyncio.sleep(0.01)
        for c in list(self._all):
            c.abort()
        await self._server.wait_closed()
        self._server = None

    @property
    def url(self) -> str:
        return f"ws://{self.host}:{self.port}"

    @property
    def has_clients(self) -> bool:
        return bool(self._conns)

    @property
    def clients(self) -> list[ClientInfo]:
        return list(self._conns.values())

    # ------------------------------------------------------------------------------ outbound
    def publish(self, msg: Outbound | str) -> None:
        """Send to every connected client; never blocks, never raises for a broken client."""
        if not self._conns:
            return
        data = (msg if isinstance(msg, str) else encode(msg)).encode()
        for c in list(self._conns):
            c.send_text(data)
        self.stats.published += 1

    def publish_pose(
        self,
        t: float,
        source: str,
        p: tuple[float, ...],
        q: tuple[float, ...],
        pinch_point: tuple[float, ...],
        since_handoff: float | None,
        flush: bool = True,
    ) -> None:
        """A ``pose`` message to every client, as JSON or as binary (``Hello.binary``), each form encoded
        once and only if some client takes it. ``flush=False`` leaves it queued on each connection for
        :meth:`flush` (a replay as fast as possible writes many poses with one system call)."""
        if not self._conns:
            return
        text: bytes | None = None
        binary: bytes | None = None
        for c, info in list(self._conns.items()):
            if info.binary:
                if binary is None:
                    binary = encode_pose_binary(t, source, p, q, pinch_point, since_handoff)
                c.send_binary(binary, flush)
            else:
                if text is None:
                    text = encode_pose(t, source, p, q, pinch_point, since_handoff).encode()
                c.send_text(text, flush)
            if not flush:
                self._queued.add(c)
        self.stats.published += 1

    def flush(self) -> None:
        """Write what ``publish_pose(..., flush=False)`` left queued; while the server is handing one
        socket read's messages to ``on_message``, at the end of that read instead."""
        if self._dispatching or not self._queued:
            return
        queued, self._queued = self._queued, set()
        for c in queued:
            c._flush()

    # ------------------------------------------------------------------------------- inbound
    def _opened(self, c: _Connection) -> None:
        peer = c.peer
        info = ClientInfo(id=self._next_id, remote=f"{peer[0]}:{peer[1]}" if peer else "?")
        self._next_id += 1
        self._conns[c] = info
        self.stats.connections += 1
        self._notify_connection(info, True)

    def _closed(self, c: _Connection) -> None:
        self._all.discard(c)
        self._queued.discard(c)
        info = self._conns.pop(c, None)
        if info is not None:
            self.stats.disconnects += 1
            self._notify_connection(info, False)

    def _message(self, c: _Connection, raw: bytes, now: float) -> None:
        info = self._conns.get(c)
        if info is None:
            return
        try:
            msg = parse_message(raw)
        except ProtocolError as exc:
            self._reject(c, info, str(exc))
            return
        info.received += 1
        self.stats.received += 1
        if isinstance(msg, Hello):
            info.name = msg.client
            info.clock = msg.clock
            info.binary = msg.binary
        if self.on_message is not None:
            try:
                self.on_message(info, msg, now)
            except Exception as exc:  # the runtime rejected it (e.g. a time going backwards)
                log.debug("message from client %d rejected: %s", info.id, exc)
                self._reject(c, info, f"rejected: {exc}")

    def _reject(self, c: _Connection, info: ClientInfo, text: str) -> None:
        """Count a rejected message and tell its client why (an ``error`` reply; the connection stays)."""
        info.rejected += 1
        self.stats.rejected += 1
        c.send_text(encode(ErrorReply(error=text[:300])).encode())

    async def _keepalive_loop(self) -> None:
        """Ping every open connection each ``ping_interval``; drop those that leave a ping unanswered
        for ``ping_timeout`` (a vanished client: its unsent data would otherwise grow)."""
        while True:
            await asyncio.sleep(self.ping_interval)
            now = time.monotonic()
            for c in list(self._conns):
                c.keepalive(now, self.ping_timeout)

    def _notify_connection(self, info: ClientInfo, connected: bool) -> None:
        if self.on_connection is not None:
            try:
                self.on_connection(info, connected)
            except Exception:  # pragma: no cover - a callback bug must not kill the server
                log.exception("on_connection callback failed")


class _Connection(asyncio.Protocol):
    """One TCP connection: bytes -> ``ServerProtocol`` -> events; ``ServerProtocol`` output -> socket."""

    def __init__(self, server: HeadsetServer) -> None:
        self.server = server
        self.ws = ServerProtocol(max_size=4 * MAX_MESSAGE_BYTES)  # no extensions: no compression
        self.transport: asyncio.Transport | None = None
        self.peer: tuple | None = None
        self._parts: list[bytes] = []  # a fragmented message so far
        self._ping: tuple[bytes, float] | None = None  # outstanding keepalive ping (data, sent at)
        self._close_timer: asyncio.TimerHandle | None = None

    # asyncio.Protocol ---------------------------------------------------------------------
    def connection_made(self, transport: asyncio.BaseTransport) -> None:
        self.transport = transport  # type: ignore[assignment]
        self.peer = transport.get_extra_info("peername")
        self.server._all.add(self)

    def data_received(self, data: bytes) -> None:
        server = self.server
        outer, server._dispatching = server._dispatching, True
        try:
            self._events(data)
        finally:
            server._dispatching = outer
        server.flush()  # the poses queued while this read's messages were handled, in one write each
        self._flush()

    def _events(self, data: bytes) -> None:
        now = self.server.clock()
        ws = self.ws
        ws.receive_data(data)
        for ev in ws.events_received():
            if isinstance(ev, Request):
                ws.send_response(ws.accept(ev))
                if ws.state is State.OPEN:
                    self.server._opened(self)
                continue
            op = ev.opcode
            # text and binary payloads both go to parse_message as bytes: text that is not UTF-8 gets
            # an error reply like any other malformed message (RFC 6455 would fail the connection)
            if op is Opcode.TEXT or op is Opcode.BINARY:
                if ev.fin:
                    self.server._message(self, ev.data, now)
                else:
                    self._parts = [ev.data]
            elif op is Opcode.CONT:
                self._parts.append(ev.data)
                if ev.fin:
                    raw = b"".join(self._parts)
                    self._parts = []
                    self.server._message(self, raw, now)
            elif op is Opcode.PONG and self._ping is not None and ev.data == self._ping[0]:
                self._ping = None

    def eof_received(self) -> bool | None:
        self.ws.receive_eof()
        self._flush()
        return None

    def connection_lost(self, exc: Exception | None) -> None:
        if self._close_timer is not None:
            self._close_timer.cancel()
        self.ws.receive_eof()  # idempotent; the protocol's state goes to CLOSED
        self.server._closed(self)

    # server side --------------------------------------------------------------------------
    def send_text(self, data: bytes, flush: bool = True) -> None:
        if self._writable():
            self.ws.send_text(data)
            if flush:
                self._flush()

    def send_binary(self, data: bytes, flush: bool = True) -> None:
        if self._writable():
            self.ws.send_binary(data)
            if flush:
                self._flush()

    def _writable(self) -> bool:
        """Open, and reading what we send (a client that stopped reading is dropped)."""
        if self.ws.state is not State.OPEN:
            return False
        tr = self.transport
        if tr is not None and tr.get_write_buffer_size() > self.server.max_buffer:
            log.warning("headset client %s is not reading: dropping it", self.peer)
            self.abort()
            return False
        return True

    def keepalive(self, now: float, timeout: float) -> None:
        if self.ws.state is not State.OPEN:
            return
        if self._ping is not None:
            if now - self._ping[1] > timeout:  # presumed gone: no closing handshake to wait for
                self.ws.fail(CloseCode.INTERNAL_ERROR, "keepalive ping timeout")
                self._flush()
                if self.transport is not None:
                    self.transport.close()
            return
        data = os.urandom(4)
        self._ping = (data, now)
        self.ws.send_ping(data)
        self._flush()

    def close(self, code: int, reason: str) -> None:
        if self.ws.state is State.OPEN:
            self.ws.send_close(code, reason)
            self._flush()
        elif self.transport is not None and self.ws.state is State.CONNECTING:
            self.transport.close()

    def abort(self) -> None:
        if self.transport is not None:
            self.transport.abort()

    def _flush(self) -> None:
        tr = self.transport
        if tr is None or tr.is_closing():
            self.ws.data_to_send()
            return
        chunks = self.ws.data_to_send()
        if len(chunks) == 1 and chunks[0]:
            tr.write(chunks[0])
        elif chunks:  # several frames queued: one write for the run of them before an end-of-stream marker
            data: list[bytes] = []
            for d in chunks:
                if d:
                    data.append(d)
                    continue
                if data:
                    tr.writelines(data)
                    data = []
                if tr.can_write_eof():
                    tr.write_eof()
                else:
                    tr.close()
            if data:
                tr.writelines(data)
        if self.ws.close_expected() and self._close_timer is None:
            # the peer closes the TCP connection after the closing handshake; if it does not, we do
            self._close_timer = asyncio.get_running_loop().call_later(2.0, tr.close)
