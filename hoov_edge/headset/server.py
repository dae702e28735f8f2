"""The runtime's WebSocket server for headset apps (``websockets`` asyncio API).

* Any number of clients. Inbound messages are parsed with :mod:`hoov_edge.headset.protocol` and handed
  to ``on_message(client, msg, recv_time)``; a malformed message gets an ``error`` reply and the
  connection stays open.
* ``publish(msg)`` broadcasts a server message to every open connection without awaiting any of them
  (``websockets.asyncio.server.broadcast``), so a slow or vanished client costs nothing else.
"""

from __future__ import annotations

import asyncio
import logging
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from websockets.asyncio.server import Server, ServerConnection, broadcast, serve
from websockets.exceptions import ConnectionClosed

from hoov_edge.headset.protocol import (
    MAX_MESSAGE_BYTES,
    ErrorReply,
    Hello,
    Inbound,
    Outbound,
    ProtocolError,
    encode,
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
    ) -> None:
        self.host = host
        self.port = port
        self.on_message = on_message
        self.on_connection = on_connection
        self.clock = clock
        self.stats = ServerStats()
        self._server: Server | None = None
        self._conns: dict[ServerConnection, ClientInfo] = {}
        self._next_id = 1

    # ------------------------------------------------------------------------------ lifecycle
    async def start(self) -> int:
        """Start listening; returns the bound port (``port=0`` picks a free one)."""
        self._server = await serve(
            self._handle,
            self.host,
            self.port,
            compression=None,  # many tiny messages: deflate only costs CPU and latency
            max_size=4 * MAX_MESSAGE_BYTES,
            ping_interval=5,
            ping_timeout=10,
            write_limit=2**16,
        )
        sock = next(iter(self._server.sockets))
        self.port = int(sock.getsockname()[1])
        log.info("headset server listening on ws://%s:%d", self.host, self.port)
        return self.port

    async def stop(self) -> None:
        if self._server is not None:
            self._server.close()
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
        text = msg if isinstance(msg, str) else encode(msg)
        broadcast(list(self._conns), text)
        self.stats.published += 1

    # ------------------------------------------------------------------------------- inbound
    async def _handle(self, ws: ServerConnection) -> None:
        remote = ws.remote_address
        info = ClientInfo(id=self._next_id, remote=f"{remote[0]}:{remote[1]}" if remote else "?")
        self._next_id += 1
        self._conns[ws] = info
        self.stats.connections += 1
        self._notify_connection(info, True)
        try:
            async for raw in ws:
                now = self.clock()
                try:
                    msg = parse_message(raw)
                except ProtocolError as exc:
                    info.rejected += 1
                    self.stats.rejected += 1
                    await self._reply_error(ws, str(exc))
                    continue
                info.received += 1
                self.stats.received += 1
                if isinstance(msg, Hello):
                    info.name = msg.client
                    info.clock = msg.clock
                if self.on_message is not None:
                    try:
                        self.on_message(info, msg, now)
                    except Exception as exc:  # the runtime rejected it (e.g. a time going backwards)
                        info.rejected += 1
                        self.stats.rejected += 1
                        log.debug("message from client %d rejected: %s", info.id, exc)
                        await self._reply_error(ws, f"rejected: {exc}")
        except ConnectionClosed:
            pass
        finally:
            self._conns.pop(ws, None)
            self.stats.disconnects += 1
            self._notify_connection(info, False)

    async def _reply_error(self, ws: ServerConnection, text: str) -> None:
        try:
            await asyncio.wait_for(ws.send(encode(ErrorReply(error=text[:300]))), timeout=1.0)
        except (ConnectionClosed, TimeoutError):
            pass

    def _notify_connection(self, info: ClientInfo, connected: bool) -> None:
        if self.on_connection is not None:
            try:
                self.on_connection(info, connected)
            except Exception:  # pragma: no cover - a callback bug must not kill the server
                log.exception("on_connection callback failed")
