"""``hoov-edge record``: the raw wristband and headset streams written with the session format's
``SessionWriter`` while the runtime runs (one CRC-protected chunk per flush, so a crash loses < 0.5 s).

IMU rows: ``t`` = sample time on the host timeline (clock model), ``t_host`` = receive time of its batch,
SI ``acc``/``gyro`` plus the raw int16 values and ``haptic`` (the batch's HAPTIC_ACTIVE flag, so a
replay suppresses the same knock-shaken samples the live run did); head rows from every headset frame
with a head pose; one hand row per frame (NaN pose where not tracked, the live-recording convention
of docs/session-format.md).
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from hoov_edge._types import F64
from hoov_edge.data.session import SessionWriter

if TYPE_CHECKING:
    from hoov_edge.fusion.acccal import AccCorrection
    from hoov_edge.fusion.gyrocal import Matrix3
    from hoov_edge.headset.protocol import Frame
    from hoov_edge.transport.codec import DeviceHello

NAN3 = (math.nan, math.nan, math.nan)
NAN4 = (math.nan, math.nan, math.nan, math.nan)


class Recorder:
    def __init__(self, path: str | os.PathLike[str], meta: dict[str, object] | None = None) -> None:
        m: dict[str, object] = {"source": "hoov-edge record", "kind": "live"}
        m.update(meta or {})
        self.writer = SessionWriter(path, m)
        self.imu_rows = 0
        self.frame_rows = 0
        self._device_written = False
        self._ranges: tuple[float | None, float | None] | None = None
        self._changes = 0
        # the gyro calibration the runtime reads the band through (meta.device.gyro_correction), or None
        self.gyro_correction: Matrix3 | None = None
        # the accelerometer calibration it reads the band through (meta.device.acc_correction), or None
        self.acc_correction: AccCorrection | None = None

    def device(
        self, hello: DeviceHello | None, ranges: tuple[float | None, float | None] | None = None
    ) -> None:
        """Record the wristband's HELLO (scales) in the session meta: its sensitivities, and as its full
        scales ``ranges``, the fusion's rails (default: the HELLO's; None each: none stated). A later
        HELLO with other full scales (a CONFIG: ``--imu-full-scale``, whose samples before the switch the
        pipeline drops) replaces them and is counted (``full_scale_changes``)."""
        if hello is None:
            return
        if ranges is None:
            ranges = (int(hello.accel_fs_g), int(hello.gyro_fs_dps))
        if self._device_written and ranges == self._ranges:
            return
        g0 = 9.80665
        device: dict[str, object] = {
            "firmware": hello.firmware_version,
            "device_id": int(hello.device_id),
            "acc_sensitivity": hello.accel_sens_ng * 1e-9 * g0,
            "gyro_sensitivity": hello.gyro_sens_udps * 1e-6 * math.pi / 180.0,
            "odr_true_hz": hello.sample_rate_hz,
        }
        for key, v in zip(("acc_full_scale_g", "gyro_full_scale_dps"), ranges, strict=True):
            if v is not None:
                device[key] = int(v) if float(v).is_integer() else float(v)
        if self.gyro_correction is not None or self.acc_correction is not None:
            from hoov_edge.fusion.pipeline import correction_meta

            device.update(correction_meta(self.gyro_correction, self.acc_correction))
        if self._device_written:
            self._changes += 1
            device["full_scale_changes"] = self._changes
        self._ranges = ranges
        self.writer.update_meta({"device": device})
        self._device_written = True

    def imu(
        self, t: F64, acc: F64, gyro: F64, raw: ArrayLike, recv_wall: float, haptic: bool = False
    ) -> None:
        raw = np.asarray(raw)
        n = len(t)
        self.writer.write_imu(
            t, acc, gyro, raw[:, :3], raw[:, 3:], np.full(n, recv_wall), np.full(n, haptic, np.uint8)
        )
        self.imu_rows += n

    def frame(self, fr: Frame) -> None:
        if fr.head is not None:
            self.writer.write_head([fr.t], [fr.head.p], [fr.head.q])
        if fr.hand_tracked and fr.hand is not None:
            self.writer.write_hand([fr.t], [fr.hand.p], [fr.hand.q], [True])
        else:
            self.writer.write_hand([fr.t], [NAN3], [NAN4], [False])
        self.frame_rows += 1

    def link(self, counts: dict[str, object]) -> None:
        """The wristband link's counters at the end (``Pipeline.link_counts``) as the meta's ``link``."""
        self.writer.update_meta({"link": counts})

    def close(self) -> None:
        self.writer.close()
