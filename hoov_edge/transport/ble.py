"""BLE wristband link via bleak (firmware/PROTOCOL.md section 5): one message per notification.

Scan by device name or by the HOOV service UUID in the advertisement, connect, read the *info*
characteristic (HELLO), subscribe to the *data* characteristic and write commands to the *command*
characteristic without response. On disconnect it reports ``LinkEvent(False)`` and goes back to
scanning until ``close()``. BLE has no COBS/CRC (the link layer has both); ``seq`` and
``first_sample_index`` in the payloads expose what the firmware dropped. RSSI comes from the last
advertisement (bleak has no portable RSSI of a live connection).

``scanner`` / ``client_factory`` default to bleak's ``BleakScanner`` / ``BleakClient``; tests pass thin
fakes of those two classes (the radio is the only thing faked).
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import time
from collections.abc import Callable
from typing import TYPE_CHECKING

from hoov_edge.transport.base import LinkEvent, Transport
from hoov_edge.transport.codec import (
    BLE_COMMAND_UUID,
    BLE_DATA_UUID,
    BLE_INFO_UUID,
    BLE_SERVICE_UUID,
    Message,
    ProtocolError,
    encode,
    payload_decoder,
)

if TYPE_CHECKING:
    from bleak import BleakClient, BleakScanner
    from bleak.backends.device import BLEDevice
    from bleak.backends.scanner import AdvertisementData

log = logging.getLogger(__name__)
DEFAULT_NAME = "HOOV"


class BleTransport(Transport):
    name = "ble"

    def __init__(
        self,
        name: str | None = None,
        address: str | None = None,
        scan_timeout_s: float = 5.0,
        reconnect_s: float = 1.0,
        scanner: type[BleakScanner] | None = None,
        client_factory: Callable[..., BleakClient] | None = None,
        max_queue: int = 4096,
    ) -> None:
        super().__init__(max_queue=max_queue)
        self.want_name = name
        self.address = address
        self.scan_timeout_s = scan_timeout_s
        self.reconnect_s = reconnect_s
        if scanner is None or client_factory is None:
            from bleak import BleakClient, BleakScanner

            scanner = scanner or BleakScanner
            client_factory = client_factory or BleakClient
        self._scanner = scanner
        self._client_factory = client_factory
        self._client: BleakClient | None = None
        self._task: asyncio.Task[None] | None = None
        self._disconnected = asyncio.Event()
        self.device_name: str | None = None
        # intact IMU batches in C where built (codec.native_decoder); commands from the device rejected
        self._decode = payload_decoder(from_device=True)

    def describe(self) -> str:
        return f"ble {self.device_name or self.want_name or self.address or '(scan)'}"

    # ----------------------------------------------------------------------------- scanning
    def _matches(self, device: BLEDevice, adv: AdvertisementData) -> bool:
        if self.address is not None:
            return str(device.address).lower() == self.address.lower()
        name = (getattr(adv, "local_name", None) or getattr(device, "name", None) or "").strip()
        if self.want_name:
            return name == self.want_name or name.startswith(self.want_name)
        uuids = [u.lower() for u in (getattr(adv, "service_uuids", None) or [])]
        return BLE_SERVICE_UUID in uuids or name.startswith(DEFAULT_NAME)

    async def _find(self) -> BLEDevice | None:
        seen: dict[str, int] = {}

        def filt(device: BLEDevice, adv: AdvertisementData) -> bool:
            ok = self._matches(device, adv)
            if ok:
                seen[str(device.address)] = int(getattr(adv, "rssi", 0) or 0)
            return ok

        device = await self._scanner.find_device_by_filter(filt, timeout=self.scan_timeout_s)
        if device is not None:
            self.stats.rssi_dbm = seen.get(str(device.address))
            self.device_name = getattr(device, "name", None) or str(device.address)
        return device

    # ------------------------------------------------------------------------------- lifecycle
    async def start(self) -> None:
        self._bind_loop()
        self._task = asyncio.create_task(self._run())

    async def close(self) -> None:
        if self._task is not None:
            self._task.cancel()
            with contextlib.suppress(asyncio.CancelledError, Exception):
                await self._task
        client, self._client = self._client, None
        if client is not None:
            with contextlib.suppress(Exception):
                await client.disconnect()
        await super().close()

    def _on_disconnect(self, _client: BleakClient) -> None:
        self._disconnected.set()

    def _on_notify(self, _sender: object, data: bytearray) -> None:
        now = time.monotonic()
        self.stats.bytes_in += len(data)
        try:
            msg = self._decode(data)
        except ProtocolError as err:
            self.stats.count_error(err.reason)
            return
        self._deliver(msg, now)

    async def refresh_hello(self) -> bool:
        """Read the *info* characteristic again and deliver the HELLO it holds (after an accepted CONFIG:
        at an ATT MTU below 39 the band cannot notify its new HELLO, PROTOCOL.md section 5)."""
        client = self._client
        if client is None:
            return False
        try:
            info = await client.read_gatt_char(BLE_INFO_UUID)
        except Exception:  # bleak: BleakError, OSError; the disconnect callback follows
            self.stats.send_errors += 1
            return False
        self._on_notify(None, info)
        return True

    async def _session(self, device: BLEDevice) -> None:
        self._disconnected.clear()
        client = self._client_factory(device, disconnected_callback=self._on_disconnect)
        await client.connect()
        self._client = client
        self.stats.connected = True
        self.stats.connects += 1
        self._deliver(LinkEvent(True, f"connected {self.device_name}"))
        try:
            try:
                info = await client.read_gatt_char(BLE_INFO_UUID)
                self._on_notify(None, info)
            except ProtocolError as err:  # pragma: no cover - decode errors are caught in _on_notify
                self.stats.count_error(err.reason)
            await client.start_notify(BLE_DATA_UUID, self._on_notify)
            await self._disconnected.wait()
        finally:
            self._client = None
            self.stats.connected = False
            self.stats.disconnects += 1
            self._deliver(LinkEvent(False, f"disconnected {self.device_name}"))
            with contextlib.suppress(Exception):
                await client.disconnect()

    async def _run(self) -> None:
        while True:
            try:
                device = await self._find()
                if device is None:
                    await asyncio.sleep(self.reconnect_s)
                    continue
                await self._session(device)
            except asyncio.CancelledError:
                raise
            except Exception as exc:  # bleak raises BleakError / OSError / TimeoutError on a bad radio day
                log.info("BLE: %s; retrying in %.1f s", exc, self.reconnect_s)
            await asyncio.sleep(self.reconnect_s)

    # ---------------------------------------------------------------------------------- send
    async def send(self, msg: Message) -> bool:
        client = self._client
        if client is None:
            self.stats.send_errors += 1
            return False
        try:
            await client.write_gatt_char(BLE_COMMAND_UUID, encode(msg), response=False)
        except Exception:  # bleak: BleakError, OSError; the disconnect callback follows
            self.stats.send_errors += 1
            return False
        self.stats.commands_sent += 1
        return True
