"""BleTransport through bleak's interfaces with the radio FAKED.

``FakeRadio`` / ``FakeBleakScanner`` / ``FakeBleakClient`` are thin fakes of the parts of bleak's
``BleakScanner`` / ``BleakClient`` the transport calls (no Bluetooth adapter in CI). Devices and
advertisements are bleak's own ``BLEDevice`` / ``AdvertisementData`` objects.
"""

from __future__ import annotations

import asyncio
import time
from typing import Any

import numpy as np
from bleak.backends.device import BLEDevice
from bleak.backends.scanner import AdvertisementData

from hoov_edge.transport.base import LinkEvent, Received
from hoov_edge.transport.ble import BleTransport
from hoov_edge.transport.codec import (
    BLE_COMMAND_UUID,
    BLE_DATA_UUID,
    BLE_INFO_UUID,
    BLE_SERVICE_UUID,
    DeviceHello,
    HapticCommand,
    ImuBatch,
    decode,
    encode,
)

HELLO = DeviceHello(
    protocol_version=1, fw_major=0, fw_minor=1, fw_patch=0, device_id=42, accel_fs_g=8, gyro_fs_dps=2000,
    accel_sens_ng=244000, gyro_sens_udps=70000, odr_code=6, freq_fine=0, sample_rate_mhz=427000,
    tick_ns=1000, samples_per_frame=4, link_flags=3,
)  # fmt: skip


def _batch(i: int) -> ImuBatch:
    s = np.full((4, 6), i, dtype=np.int16)
    return ImuBatch(flags=0, seq=i, first_sample_index=4 * i, t0=i * 9368, period_ns=2341920, samples=s)


class FakeRadio:
    """The fake air: which peripherals advertise, and the one connected peripheral's GATT server."""

    def __init__(self) -> None:
        self.adverts: list[tuple[BLEDevice, AdvertisementData]] = []
        self.client: FakeBleakClient | None = None
        self.writes: list[tuple[str, bytes, bool | None]] = []
        self.connects = 0

    def advertise(self, address: str, name: str | None, uuids: list[str], rssi: int) -> None:
        self.adverts.append(
            (BLEDevice(address, name, None), AdvertisementData(name, {}, {}, uuids, None, rssi, ()))
        )

    def notify(self, payload: bytes) -> None:
        assert self.client is not None and self.client.notify_cb is not None
        self.client.notify_cb(None, bytearray(payload))

    def drop_link(self) -> None:
        assert self.client is not None
        c, self.client = self.client, None
        c.connected = False
        c.notify_cb = None
        if c.disconnected_callback is not None:
            c.disconnected_callback(c)


class FakeBleakScanner:
    radio: FakeRadio

    @classmethod
    async def find_device_by_filter(cls, filterfunc: Any, timeout: float = 10.0, **kw: Any) -> Any:
        await asyncio.sleep(0.01)
        for dev, adv in cls.radio.adverts:
            if filterfunc(dev, adv):
                return dev
        return None


class FakeBleakClient:
    radio: FakeRadio

    def __init__(self, device: BLEDevice, disconnected_callback: Any = None, **kw: Any) -> None:
        self.device = device
        self.disconnected_callback = disconnected_callback
        self.connected = False
        self.notify_cb: Any = None

    async def connect(self, **kw: Any) -> bool:
        self.connected = True
        self.radio.client = self
        self.radio.connects += 1
        return True

    async def disconnect(self) -> bool:
        self.connected = False
        return True

    async def read_gatt_char(self, uuid: str, **kw: Any) -> bytearray:
        assert uuid == BLE_INFO_UUID
        return bytearray(encode(HELLO))

    async def start_notify(self, uuid: str, callback: Any, **kw: Any) -> None:
        assert uuid == BLE_DATA_UUID
        self.notify_cb = callback

    async def write_gatt_char(self, uuid: str, data: Any, response: bool | None = None) -> None:
        if not self.connected:
            raise OSError("not connected")
        self.radio.writes.append((uuid, bytes(data), response))


def _fakes() -> tuple[FakeRadio, type, type]:
    radio = FakeRadio()
    scanner = type("Scanner", (FakeBleakScanner,), {"radio": radio})
    client = type("Client", (FakeBleakClient,), {"radio": radio})
    return radio, scanner, client


async def _until(tr: BleTransport, pred: Any, timeout: float = 2.0) -> list[Received]:
    got: list[Received] = []
    end = time.monotonic() + timeout
    while time.monotonic() < end and not pred(got):
        r = await tr.recv(timeout=0.02)
        if r is not None:
            got.append(r)
    return got


def _is_up(g: list[Received]) -> bool:
    return any(isinstance(r.msg, LinkEvent) and r.msg.connected for r in g)


def test_scan_by_service_uuid_stream_and_write_without_response() -> None:
    radio, scanner, client = _fakes()
    radio.advertise("11:11", "Other", [], -40)
    radio.advertise("22:22", None, [BLE_SERVICE_UUID], -63)

    async def body() -> None:
        tr = BleTransport(scanner=scanner, client_factory=client, reconnect_s=0.01)
        await tr.start()
        got = await _until(tr, _is_up)
        assert _is_up(got) and tr.stats.rssi_dbm == -63
        for i in range(20):
            radio.notify(encode(_batch(i)))
        radio.notify(b"\x02\x00garbage")  # a damaged notification: counted, nothing else lost
        radio.notify(encode(_batch(20)))
        got += await _until(tr, lambda g: sum(isinstance(r.msg, ImuBatch) for r in g) >= 21)
        assert any(isinstance(r.msg, DeviceHello) for r in got)  # read from the info characteristic
        assert [r.msg for r in got if isinstance(r.msg, ImuBatch)] == [_batch(i) for i in range(21)]
        assert tr.stats.decode_errors == {"length": 1}
        assert await tr.send(HapticCommand(id=3))
        uuid, data, response = radio.writes[-1]
        assert uuid == BLE_COMMAND_UUID and response is False and decode(data) == HapticCommand(id=3)
        await tr.close()

    asyncio.run(body())


def test_scan_by_name_and_reconnect_after_disconnect() -> None:
    radio, scanner, client = _fakes()
    radio.advertise("33:33", "HOOV-left", [], -70)
    radio.advertise("44:44", "HOOV-right", [], -50)

    async def body() -> None:
        tr = BleTransport(name="HOOV-right", scanner=scanner, client_factory=client, reconnect_s=0.01)
        await tr.start()
        await _until(tr, _is_up)
        assert radio.client is not None and radio.client.device.address == "44:44"
        radio.notify(encode(_batch(0)))
        radio.drop_link()
        got = await _until(tr, lambda g: any(isinstance(r.msg, LinkEvent) and not r.msg.connected for r in g))
        assert any(isinstance(r.msg, ImuBatch) for r in got)
        got = await _until(tr, _is_up)
        assert _is_up(got) and radio.connects == 2
        radio.notify(encode(_batch(1)))
        got = await _until(tr, lambda g: any(isinstance(r.msg, ImuBatch) for r in g))
        assert [r.msg.seq for r in got if isinstance(r.msg, ImuBatch)] == [1]
        assert tr.stats.connects == 2 and tr.stats.disconnects == 1
        await tr.close()

    asyncio.run(body())


def test_no_matching_device_keeps_scanning_without_error() -> None:
    radio, scanner, client = _fakes()
    radio.advertise("55:55", "Speaker", [], -30)

    async def body() -> None:
        tr = BleTransport(name="HOOV", scanner=scanner, client_factory=client, reconnect_s=0.01)
        await tr.start()
        got = await _until(tr, _is_up, timeout=0.2)
        assert not got and not tr.stats.connected
        assert not await tr.send(HapticCommand(id=1)) and tr.stats.send_errors == 1
        radio.advertise("66:66", "HOOV-7", [], -55)  # the band is switched on
        assert _is_up(await _until(tr, _is_up))
        await tr.close()

    asyncio.run(body())


def test_a_full_scale_config_over_a_small_mtu_reads_the_new_hello_from_the_info_characteristic() -> None:
    """``imu_full_scale`` over BLE at an ATT MTU below 39: the band (FAKE here) accepts the CONFIG and
    ACKs it, but its new HELLO does not fit a notification. The runtime reads the info characteristic
    after the ACK, so it learns the new scales: its SI conversion and the fusion's rails are +-16 g, and
    it stops dropping samples after one CONFIG."""
    from dataclasses import replace

    from hoov_edge.fusion.ekf import GRAVITY
    from hoov_edge.runtime.pipeline import Pipeline, PipelineConfig
    from hoov_edge.transport.codec import ACK_OK, Ack, ConfigCommand

    radio, scanner, base = _fakes()
    radio.advertise("44:44", "HOOV", [BLE_SERVICE_UUID], -50)
    info = {"hello": HELLO}

    class SmallMtuBand(base):  # type: ignore[misc, valid-type]
        async def read_gatt_char(self, uuid: str, **kw: Any) -> bytearray:
            assert uuid == BLE_INFO_UUID
            return bytearray(encode(info["hello"]))

        async def write_gatt_char(self, uuid: str, data: Any, response: bool | None = None) -> None:
            await super().write_gatt_char(uuid, data, response)
            cmd = decode(bytes(data))
            if isinstance(cmd, ConfigCommand):  # applied; the ACK fits, the HELLO does not
                info["hello"] = replace(HELLO, accel_fs_g=cmd.accel_fs_g, accel_sens_ng=488000)
                radio.notify(
                    encode(Ack(cmd_type=ConfigCommand.TYPE, cmd_id=cmd.id, status=ACK_OK, t_rx=0, t_start=0))
                )

    async def body() -> Pipeline:
        tr = BleTransport(scanner=scanner, client_factory=SmallMtuBand, reconnect_s=0.01)
        pipe = Pipeline(tr, config=PipelineConfig(imu_full_scale=(16, 2000)))
        stop = asyncio.Event()
        task = asyncio.create_task(pipe.run(stop=stop, headset_grace_s=0.0))
        end = time.monotonic() + 3.0
        while radio.client is None and time.monotonic() < end:
            await asyncio.sleep(0.01)
        for i in range(400):  # ~0.9 s of 4-sample batches at 427 Hz
            radio.notify(encode(_batch(i)))
            await asyncio.sleep(0.002)
        stop.set()
        await task
        return pipe

    pipe = asyncio.run(body())
    assert pipe.stats.configs_sent == 1 and pipe.stats.config_refused == 0
    assert pipe.device_hello is not None and pipe.device_hello.accel_fs_g == 16
    assert pipe.tracker.fusion.ekf.config.acc_range == 16 * GRAVITY
    assert (
        0
        < pipe.stats.samples_before_full_scale
        < pipe.stats.samples_before_full_scale + pipe.stats.imu_samples
    )
    assert pipe.stats.imu_samples > 0
