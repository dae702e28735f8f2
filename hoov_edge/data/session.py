"""Session files: one on-disk format for synthetic sessions and live recordings.

The container is **MCAP** (https://mcap.dev), written and read here with numpy and the standard library
only (no ``mcap`` package needed at run time; the ``mcap`` package and robotics tools such as Foxglove
open the files). See ``docs/session-format.md`` for the byte-level description and the reasons.

Layout of a file::

    magic, Header, Metadata "hoov-session" (meta JSON),
    { Schema, Channel (first use of a topic) | Chunk (one per flush, CRC-32 protected) |
      Metadata "hoov-session-update" }*,
    DataEnd, Footer, magic                       <- only when closed cleanly

Topics (message encoding ``hoov-array-v1`` = little-endian numpy structured array bytes, the dtype is in
the channel's schema as JSON; labels are JSON):

* ``/imu``  t (device timestamp, s, host-aligned), [t_host], acc (3, m/s^2), gyro (3, rad/s),
  [raw_acc, raw_gyro (3, int16 LSB)], [haptic (u1: the wristband's actuator was driving)]
* ``/head`` t, pos (3, m), quat (4, w x y z head->world)
* ``/hand`` t, pos, quat, tracked (u1), [azimuth, elevation (rad), edge_u] (simulation extras)
* ``/gt``   t, wrist_pos (3), wrist_quat (4), [imu_pos (3), imu_quat (4)] at the IMU sample times
* ``/labels`` JSON ``{"kind", "t0", "t1", "data"}``

Files are append-only: every :meth:`SessionWriter.flush` writes one self-contained, CRC-checked Chunk
and flushes the OS buffer, so a crash loses at most the data written since the last flush.
:func:`read_session` reads a damaged or unfinished file up to the damage, warns, and records where it
stopped in ``session.meta['truncated_at']`` (byte offset) and ``meta['truncated_reason']``.
"""

from __future__ import annotations

import io
import itertools
import json
import math
import os
import struct
import warnings
import zlib
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, DTypeLike, NDArray

from hoov_edge import geometry as geo

FORMAT_NAME = "hoov-session"
FORMAT_VERSION = 1
MAGIC = b"\x89MCAP0\r\n"
PROFILE = "hoov-session"
ARRAY_ENCODING = "hoov-array-v1"
SCHEMA_ENCODING = "hoov-dtype-v1"

_OP_HEADER, _OP_FOOTER, _OP_SCHEMA, _OP_CHANNEL, _OP_MESSAGE, _OP_CHUNK = 0x01, 0x02, 0x03, 0x04, 0x05, 0x06
_OP_METADATA, _OP_DATA_END = 0x0C, 0x0F

F64 = NDArray[np.float64]


class SessionFormatError(ValueError):
    """A session file (or a Session object) is malformed in a way that cannot be read past."""


# ---------------------------------------------------------------------------------------------- streams
@dataclass
class ImuStream:
    """IMU samples. ``t``: device timestamps (s) on the host-aligned clock; ``t_host``: host receive
    time of live recordings (None for simulations). ``acc`` specific force (m/s^2; a still sensor reads
    +g on its up axis), ``gyro`` (rad/s), both in the sensor frame. ``raw_*``: int16 register values
    (LSB); multiply by ``meta['device']['acc_sensitivity']`` / ``['gyro_sensitivity']`` for SI.
    ``haptic``: per sample, the wristband's HAPTIC_ACTIVE batch flag (its own knock was shaking the
    sensor; live recordings), None when not recorded."""

    t: F64
    acc: F64
    gyro: F64
    raw_acc: NDArray[np.int16] | None = None
    raw_gyro: NDArray[np.int16] | None = None
    t_host: F64 | None = None
    haptic: NDArray[np.bool_] | None = None

    def __len__(self) -> int:
        return int(self.t.shape[0])


@dataclass
class PoseStream:
    """Headset head pose: ``t`` (s, host clock), ``pos`` (N,3) m, ``quat`` (N,4) w,x,y,z head->world.
    Head frame: OpenXR view convention, -z forward, +y up, +x right."""

    t: F64
    pos: F64
    quat: F64

    def __len__(self) -> int:
        return int(self.t.shape[0])


@dataclass
class HandStream:
    """Headset hand (wrist) tracking, one row per headset frame.

    ``tracked`` says whether the headset reported the hand in that frame. In **live recordings**
    ``pos``/``quat`` are NaN where ``tracked`` is false. In **simulations** they hold what the tracker
    would have reported (latency + noise) for every frame, so that the FOV can be changed afterwards
    (:func:`hoov_edge.sim.tracked_for_fov`); consumers must honour ``tracked``.
    ``azimuth``/``elevation`` (rad): direction of the hand centre in the head frame at capture time;
    ``edge_u``: the per-frame uniform variate of the edge drop-out model (simulation only).
    """

    t: F64
    pos: F64
    quat: F64
    tracked: NDArray[np.bool_]
    azimuth: F64 | None = None
    elevation: F64 | None = None
    edge_u: F64 | None = None

    def __len__(self) -> int:
        return int(self.t.shape[0])


@dataclass
class GroundTruth:
    """Ground truth at the IMU sample times (``Session.imu.t`` rows; the true sampling instants are
    ``t``). ``wrist_pos``/``wrist_quat``: the wrist joint frame (y along the forearm towards the
    shoulder, z out through the palm; pinch point = pos + R (0, -0.15, 0)). ``imu_quat``: the sensor's
    orientation (sensor->world), ``imu_pos``: its position."""

    t: F64
    wrist_pos: F64
    wrist_quat: F64
    imu_pos: F64 | None = None
    imu_quat: F64 | None = None

    def __len__(self) -> int:
        return int(self.t.shape[0])


@dataclass
class Label:
    """A labelled interval ``[t0, t1]`` (s) or event (``t0 == t1``). Kinds used by the simulator:
    ``task`` (data: task grab/drop/compound/free/hold, condition), ``reach``, ``hold``, ``pinch``
    (data: phase grab/release), ``negative`` (data: type fast_reach/flick)."""

    kind: str
    t0: float
    t1: float
    data: dict[str, object] = field(default_factory=dict)

    def to_json(self) -> dict[str, object]:
        return {"kind": self.kind, "t0": float(self.t0), "t1": float(self.t1), "data": self.data}

    @staticmethod
    def from_json(d: Mapping[str, Any]) -> Label:
        return Label(str(d["kind"]), float(d["t0"]), float(d["t1"]), dict(d.get("data", {})))


def _empty_pose() -> PoseStream:
    return PoseStream(np.zeros(0), np.zeros((0, 3)), np.zeros((0, 4)))


def _empty_hand() -> HandStream:
    return HandStream(np.zeros(0), np.zeros((0, 3)), np.zeros((0, 4)), np.zeros(0, bool))


@dataclass
class Session:
    """One session in memory. ``gt`` is None for live recordings. ``meta`` holds body, device, FOV,
    seed, format version, ... (JSON-serialisable)."""

    imu: ImuStream
    head: PoseStream = field(default_factory=_empty_pose)
    hand: HandStream = field(default_factory=_empty_hand)
    gt: GroundTruth | None = None
    labels: list[Label] = field(default_factory=list)
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def duration(self) -> float:
        return float(self.imu.t[-1] - self.imu.t[0]) if len(self.imu) > 1 else 0.0

    def labels_of(self, kind: str) -> list[Label]:
        return [lab for lab in self.labels if lab.kind == kind]

    def validate(self) -> None:
        """Raise :class:`SessionFormatError` on wrong shapes or non-finite timestamps."""
        _check_stream("imu", len(self.imu), {"acc": (self.imu.acc, 3), "gyro": (self.imu.gyro, 3)})
        for name, arr in (("raw_acc", self.imu.raw_acc), ("raw_gyro", self.imu.raw_gyro)):
            if arr is not None:
                _check_stream("imu", len(self.imu), {name: (arr, 3)})
        if self.imu.t_host is not None:
            _check_stream("imu", len(self.imu), {"t_host": (self.imu.t_host, 0)})
        if self.imu.haptic is not None:
            _check_stream("imu", len(self.imu), {"haptic": (self.imu.haptic, 0)})
        _check_stream("head", len(self.head), {"pos": (self.head.pos, 3), "quat": (self.head.quat, 4)})
        _check_stream(
            "hand",
            len(self.hand),
            {"pos": (self.hand.pos, 3), "quat": (self.hand.quat, 4), "tracked": (self.hand.tracked, 0)},
        )
        if self.gt is not None:
            if len(self.gt) != len(self.imu):
                raise SessionFormatError(f"gt has {len(self.gt)} rows but imu has {len(self.imu)}")
            _check_stream(
                "gt",
                len(self.gt),
                {"wrist_pos": (self.gt.wrist_pos, 3), "wrist_quat": (self.gt.wrist_quat, 4)},
            )
        for name, t in (("imu", self.imu.t), ("head", self.head.t), ("hand", self.hand.t)):
            if t.ndim != 1 or not np.all(np.isfinite(t)):
                raise SessionFormatError(f"{name}.t must be 1-D and finite")


def _check_stream(name: str, n: int, arrays: Mapping[str, tuple[np.ndarray, int]]) -> None:
    for key, (arr, width) in arrays.items():
        want = (n,) if width == 0 else (n, width)
        if tuple(np.shape(arr)) != want:
            raise SessionFormatError(f"{name}.{key} has shape {np.shape(arr)}, expected {want}")


# ------------------------------------------------------------------------------------ record encoding
def _str(s: str) -> bytes:
    b = s.encode("utf-8")
    return struct.pack("<I", len(b)) + b


def _map(m: Mapping[str, str]) -> bytes:
    body = b"".join(_str(k) + _str(v) for k, v in m.items())
    return struct.pack("<I", len(body)) + body


def _record(op: int, content: bytes) -> bytes:
    return struct.pack("<BQ", op, len(content)) + content


def _dtype_json(dt: np.dtype) -> str:
    fields = []
    for name in dt.names or ():
        sub, _ = dt.fields[name]  # type: ignore[index]
        base = sub.base if sub.shape else sub
        fields.append([name, base.str, list(sub.shape)])
    return json.dumps({"fields": fields})


def _dtype_from_json(text: str) -> np.dtype:
    spec = json.loads(text)
    return np.dtype([(n, s, tuple(shape)) if shape else (n, s) for n, s, shape in spec["fields"]])


def _ns(t: float) -> int:
    if not math.isfinite(t):
        return 0
    return max(0, min(round(t * 1e9), 2**64 - 1))


_ARRAY_TOPICS = ("/imu", "/head", "/hand", "/gt")
_IMU_FIELDS = {"t": ("<f8", ()), "t_host": ("<f8", ()), "acc": ("<f8", (3,)), "gyro": ("<f8", (3,))}
_IMU_EXTRA_FIELDS = {"raw_acc": ("<i2", (3,)), "raw_gyro": ("<i2", (3,)), "haptic": ("u1", ())}


def _as2d(name: str, a: ArrayLike, n: int, width: int, dtype: DTypeLike = np.float64) -> np.ndarray:
    arr = np.asarray(a, dtype=dtype)
    want = (n,) if width == 0 else (n, width)
    if arr.shape != want:
        raise ValueError(f"{name}: shape {arr.shape}, expected {want}")
    return arr


# ---------------------------------------------------------------------------------------------- writer
class SessionWriter:
    """Append-only session writer (also used by ``hoov-edge record`` for live recordings).

    ``meta`` is written at once (so even an empty crashed file says what it was). Samples are buffered
    and written as one CRC-protected chunk per :meth:`flush`; a flush happens automatically whenever
    ``flush_every_s`` seconds of IMU data (or ``max_buffer_rows`` rows in any stream) have accumulated.
    Use as a context manager; :meth:`close` writes the end records. Array arguments are validated;
    non-finite timestamps raise ``ValueError``.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        meta: Mapping[str, object] | None = None,
        *,
        flush_every_s: float = 0.5,
        max_buffer_rows: int = 8192,
        fsync: bool = False,
    ) -> None:
        self.path = Path(path)
        self._meta = dict(meta or {})
        self._meta.setdefault("format", FORMAT_NAME)
        self._meta["format_version"] = FORMAT_VERSION
        try:
            meta_json = json.dumps(self._meta, allow_nan=True)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"session meta must be JSON-serialisable: {exc}") from exc
        self._f: io.BufferedWriter | None = open(self.path, "wb")
        self._flush_every_s = float(flush_every_s)
        self._max_rows = int(max_buffer_rows)
        self._fsync = fsync
        self._channels: dict[str, tuple[int, np.dtype]] = {}
        self._buffers: dict[str, list[np.ndarray]] = {}
        self._json_times: dict[str, list[int]] = {}  # log times of buffered JSON-schema messages
        self._rows: dict[str, int] = {}
        self._seq = 0
        self._imu_buffer_t0: float | None = None
        self._last_imu_t: float | None = None
        self.chunks_written = 0
        self._f.write(MAGIC)
        self._f.write(_record(_OP_HEADER, _str(PROFILE) + _str("hoov_edge.data.session")))
        self._f.write(_record(_OP_METADATA, _str("hoov-session") + _map({"json": meta_json})))
        self._f.flush()

    # ----------------------------------------------------------------- public API
    def write_imu(
        self,
        t: ArrayLike,
        acc: ArrayLike,
        gyro: ArrayLike,
        raw_acc: ArrayLike | None = None,
        raw_gyro: ArrayLike | None = None,
        t_host: ArrayLike | None = None,
        haptic: ArrayLike | None = None,
    ) -> None:
        """Append IMU samples: ``t`` (N,) s, ``acc`` (N,3) m/s^2, ``gyro`` (N,3) rad/s, optional raw
        int16 (N,3), host receive times (N,) and the wristband's haptic-active flag (N,) bool. Whether
        raw/t_host/haptic are present is fixed by the first call."""
        tt = np.atleast_1d(np.asarray(t, dtype=np.float64))
        n = tt.shape[0]
        cols: dict[str, np.ndarray] = {
            "t": _as2d("t", tt, n, 0),
            "acc": _as2d("acc", acc, n, 3),
            "gyro": _as2d("gyro", gyro, n, 3),
        }
        if not np.all(np.isfinite(tt)):
            raise ValueError("write_imu: timestamps must be finite")
        if t_host is not None:
            cols["t_host"] = _as2d("t_host", t_host, n, 0)
        if (raw_acc is None) != (raw_gyro is None):
            raise ValueError("write_imu: give both raw_acc and raw_gyro or neither")
        if raw_acc is not None:
            cols["raw_acc"] = _as2d("raw_acc", raw_acc, n, 3, np.int16)
            cols["raw_gyro"] = _as2d("raw_gyro", raw_gyro, n, 3, np.int16)
        if haptic is not None:
            cols["haptic"] = _as2d("haptic", haptic, n, 0, np.uint8)
        spec = _IMU_FIELDS | _IMU_EXTRA_FIELDS
        fields = [(k, *spec[k]) for k in ("t", "t_host", "acc", "gyro", *_IMU_EXTRA_FIELDS)]
        dtype = np.dtype([(k, s, sh) for k, s, sh in fields if k in cols])
        self._append("/imu", dtype, cols, n)
        if n:
            if self._imu_buffer_t0 is None:
                self._imu_buffer_t0 = float(tt[0])
            self._last_imu_t = float(tt[-1])
        self._maybe_flush()

    def write_head(self, t: ArrayLike, pos: ArrayLike, quat: ArrayLike) -> None:
        """Append head poses: ``t`` (N,) s, ``pos`` (N,3) m, ``quat`` (N,4) w,x,y,z head->world."""
        tt = np.atleast_1d(np.asarray(t, dtype=np.float64))
        n = tt.shape[0]
        if not np.all(np.isfinite(tt)):
            raise ValueError("write_head: timestamps must be finite")
        cols = {"t": tt, "pos": _as2d("pos", pos, n, 3), "quat": _as2d("quat", quat, n, 4)}
        dtype = np.dtype([("t", "<f8"), ("pos", "<f8", (3,)), ("quat", "<f8", (4,))])
        self._append("/head", dtype, cols, n)
        self._maybe_flush()

    def write_hand(
        self,
        t: ArrayLike,
        pos: ArrayLike,
        quat: ArrayLike,
        tracked: ArrayLike,
        azimuth: ArrayLike | None = None,
        elevation: ArrayLike | None = None,
        edge_u: ArrayLike | None = None,
    ) -> None:
        """Append hand (wrist) tracking rows; ``tracked`` (N,) bool. The simulation extras
        (azimuth, elevation, edge_u) are all given or all omitted, fixed by the first call."""
        tt = np.atleast_1d(np.asarray(t, dtype=np.float64))
        n = tt.shape[0]
        if not np.all(np.isfinite(tt)):
            raise ValueError("write_hand: timestamps must be finite")
        cols = {
            "t": tt,
            "pos": _as2d("pos", pos, n, 3),
            "quat": _as2d("quat", quat, n, 4),
            "tracked": _as2d("tracked", tracked, n, 0, np.bool_).astype(np.uint8),
        }
        spec = [("t", "<f8"), ("pos", "<f8", (3,)), ("quat", "<f8", (4,)), ("tracked", "u1")]
        extras = {"azimuth": azimuth, "elevation": elevation, "edge_u": edge_u}
        given = [v is not None for v in extras.values()]
        if any(given) and not all(given):
            raise ValueError("write_hand: give azimuth, elevation and edge_u together or none")
        if all(given):
            for k, v in extras.items():
                cols[k] = _as2d(k, v, n, 0)
                spec.append((k, "<f8"))
        self._append("/hand", np.dtype(spec), cols, n)
        self._maybe_flush()

    def write_gt(
        self,
        t: ArrayLike,
        wrist_pos: ArrayLike,
        wrist_quat: ArrayLike,
        imu_pos: ArrayLike | None = None,
        imu_quat: ArrayLike | None = None,
    ) -> None:
        """Append ground truth rows (one per IMU sample, same order as :meth:`write_imu`)."""
        tt = np.atleast_1d(np.asarray(t, dtype=np.float64))
        n = tt.shape[0]
        cols = {"t": tt, "wrist_pos": _as2d("wrist_pos", wrist_pos, n, 3)}
        cols["wrist_quat"] = _as2d("wrist_quat", wrist_quat, n, 4)
        spec = [("t", "<f8"), ("wrist_pos", "<f8", (3,)), ("wrist_quat", "<f8", (4,))]
        if (imu_pos is None) != (imu_quat is None):
            raise ValueError("write_gt: give imu_pos and imu_quat together or neither")
        if imu_pos is not None:
            cols["imu_pos"] = _as2d("imu_pos", imu_pos, n, 3)
            cols["imu_quat"] = _as2d("imu_quat", imu_quat, n, 4)
            spec += [("imu_pos", "<f8", (3,)), ("imu_quat", "<f8", (4,))]
        self._append("/gt", np.dtype(spec), cols, n)
        self._maybe_flush()

    def write_label(self, kind: str, t0: float, t1: float | None = None, **data: object) -> None:
        """Append a label (``t1`` defaults to ``t0``: an event)."""
        lab = Label(str(kind), float(t0), float(t0 if t1 is None else t1), dict(data))
        if not (math.isfinite(lab.t0) and math.isfinite(lab.t1)) or lab.t1 < lab.t0:
            raise ValueError(f"write_label: bad interval [{lab.t0}, {lab.t1}]")
        payload = json.dumps(lab.to_json()).encode("utf-8")
        self._ensure_channel("/labels", None)
        self._buffers["/labels"].append(np.frombuffer(payload, np.uint8))
        self._rows["/labels"] += 1

    def write_json(
        self, topic: str, schema_name: str, schema: str, t: float, message: Mapping[str, object]
    ) -> None:
        """Append one JSON message (log time ``t`` s) on a channel whose schema is a JSON Schema, e.g.
        Foxglove's ``foxglove.FrameTransform`` (:mod:`hoov_edge.data.foxglove`). Readers of this format
        skip such channels."""
        if topic == "/labels" or topic in _ARRAY_TOPICS:
            raise ValueError(f"write_json: {topic} is a session topic")
        if not math.isfinite(t):
            raise ValueError("write_json: the log time must be finite")
        self._require_open()
        assert self._f is not None
        if topic not in self._channels:
            cid = len(self._channels) + 1
            sj = schema.encode("utf-8")
            rec = (
                struct.pack("<H", cid)
                + _str(schema_name)
                + _str("jsonschema")
                + struct.pack("<I", len(sj))
                + sj
            )
            chan = struct.pack("<HH", cid, cid) + _str(topic) + _str("json") + _map({})
            self._f.write(_record(_OP_SCHEMA, rec) + _record(_OP_CHANNEL, chan))
            self._channels[topic] = (cid, np.dtype(np.uint8))
            self._buffers[topic] = []
            self._rows[topic] = 0
            self._json_times[topic] = []
        payload = json.dumps(message, allow_nan=False, separators=(",", ":")).encode("utf-8")
        self._buffers[topic].append(np.frombuffer(payload, np.uint8))
        self._json_times[topic].append(_ns(float(t)))
        self._rows[topic] += 1

    def update_meta(self, update: Mapping[str, object]) -> None:
        """Append a metadata update (merged over the initial meta on reading), e.g. the duration."""
        self._require_open()
        self.flush()
        text = json.dumps(dict(update), allow_nan=True)
        self._meta.update(update)
        assert self._f is not None
        self._f.write(_record(_OP_METADATA, _str("hoov-session-update") + _map({"json": text})))
        self._f.flush()

    def flush(self) -> None:
        """Write everything buffered as one CRC-checked chunk and flush it to the OS."""
        self._require_open()
        assert self._f is not None
        inner = bytearray()
        t_min, t_max = None, None
        for topic, parts in self._buffers.items():
            if not parts:
                continue
            cid, _ = self._channels[topic]
            if topic in self._json_times:
                for p, ns in zip(parts, self._json_times[topic], strict=True):
                    inner += _record(_OP_MESSAGE, struct.pack("<HIQQ", cid, self._seq, ns, ns) + bytes(p))
                    self._seq += 1
                    t_min = ns if t_min is None else min(t_min, ns)
                    t_max = ns if t_max is None else max(t_max, ns)
                self._json_times[topic] = []
            elif topic == "/labels":
                for p in parts:
                    lab = json.loads(bytes(p))
                    ns = _ns(lab["t0"])
                    inner += _record(_OP_MESSAGE, struct.pack("<HIQQ", cid, self._seq, ns, ns) + bytes(p))
                    self._seq += 1
                    t_min = ns if t_min is None else min(t_min, ns)
                    t_max = ns if t_max is None else max(t_max, ns)
            else:
                block = np.concatenate(parts)
                if block.shape[0]:
                    ns0, ns1 = _ns(float(block["t"][0])), _ns(float(block["t"][-1]))
                    head = struct.pack("<HIQQ", cid, self._seq, ns0, ns0)
                    inner += _record(_OP_MESSAGE, head + block.tobytes())
                    self._seq += 1
                    t_min = ns0 if t_min is None else min(t_min, ns0)
                    t_max = ns1 if t_max is None else max(t_max, ns1)
            self._buffers[topic] = []
            self._rows[topic] = 0
        self._imu_buffer_t0 = None
        if inner:
            data = bytes(inner)
            content = (
                struct.pack("<QQQI", t_min or 0, t_max or 0, len(data), zlib.crc32(data))
                + _str("")
                + struct.pack("<Q", len(data))
                + data
            )
            self._f.write(_record(_OP_CHUNK, content))
            self.chunks_written += 1
        self._f.flush()
        if self._fsync:
            os.fsync(self._f.fileno())

    def close(self) -> None:
        if self._f is None:
            return
        self.flush()
        self._f.write(_record(_OP_DATA_END, struct.pack("<I", 0)))
        self._f.write(_record(_OP_FOOTER, struct.pack("<QQI", 0, 0, 0)))
        self._f.write(MAGIC)
        self._f.close()
        self._f = None

    def __enter__(self) -> SessionWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ----------------------------------------------------------------- internals
    def _require_open(self) -> None:
        if self._f is None:
            raise ValueError(f"session writer for {self.path} is closed")

    def _ensure_channel(self, topic: str, dtype: np.dtype | None) -> None:
        self._require_open()
        assert self._f is not None
        if topic in self._channels:
            have = self._channels[topic][1]
            if dtype is not None and have != dtype:
                raise ValueError(f"{topic}: fields {dtype.names} differ from the first write {have.names}")
            return
        cid = len(self._channels) + 1
        if dtype is None:
            schema = _record(_OP_SCHEMA, struct.pack("<H", cid) + _str("hoov.Label") + _str("") + _str(""))
            chan = struct.pack("<HH", cid, cid) + _str(topic) + _str("json") + _map({})
            store_dtype = np.dtype(np.uint8)
        else:
            sj = _dtype_json(dtype).encode("utf-8")
            schema = _record(
                _OP_SCHEMA,
                struct.pack("<H", cid) + _str(f"hoov{topic.replace('/', '.')}") + _str(SCHEMA_ENCODING)
                + struct.pack("<I", len(sj)) + sj,
            )  # fmt: skip
            chan = struct.pack("<HH", cid, cid) + _str(topic) + _str(ARRAY_ENCODING) + _map({})
            store_dtype = dtype
        # Channel definitions go to the data section, before the chunk that first uses them.
        self._f.write(schema + _record(_OP_CHANNEL, chan))
        self._channels[topic] = (cid, store_dtype)
        self._buffers[topic] = []
        self._rows[topic] = 0

    def _append(self, topic: str, dtype: np.dtype, cols: Mapping[str, np.ndarray], n: int) -> None:
        self._ensure_channel(topic, dtype)
        if n == 0:
            return
        rec = np.empty(n, dtype=dtype)
        for k in dtype.names or ():
            rec[k] = cols[k]
        self._buffers[topic].append(rec)
        self._rows[topic] += n

    def _maybe_flush(self) -> None:
        too_many = any(r >= self._max_rows for r in self._rows.values())
        long_enough = (
            self._imu_buffer_t0 is not None
            and self._last_imu_t is not None
            and self._last_imu_t - self._imu_buffer_t0 >= self._flush_every_s
        )
        if too_many or long_enough:
            self.flush()


def write_session(
    path: str | os.PathLike[str],
    session: Session,
    *,
    block_s: float = 5.0,
    foxglove: Mapping[str, tuple[F64, F64, F64]] | None = None,
    foxglove_rate: float = 30.0,
) -> int:
    """Write a whole :class:`Session` (validated first) in blocks of ``block_s`` seconds of IMU data.

    ``foxglove``: name -> (t, pos, quat) world poses also written as Foxglove channels
    (:mod:`hoov_edge.data.foxglove`, names ``head``, ``wrist_tracked``, ``wrist_gt``, ``wrist_hoov``).
    Returns the number of Foxglove messages written."""
    session.validate()
    imu, gt = session.imu, session.gt
    fox = None
    with SessionWriter(path, session.meta, flush_every_s=1e30, max_buffer_rows=1 << 30) as w:
        if foxglove:
            from hoov_edge.data.foxglove import FoxgloveWriter

            fox = FoxgloveWriter(w, foxglove_rate)
        n = len(imu)
        edges = [0, n]
        if n > 1:
            cut = np.searchsorted(imu.t, np.arange(imu.t[0] + block_s, imu.t[-1], block_s))
            edges = [0, *[int(c) for c in cut], n]
        h_t, hd_t = session.hand.t, session.head.t
        for a, b in itertools.pairwise(edges):
            if b <= a:
                continue
            sl = slice(a, b)
            w.write_imu(
                imu.t[sl],
                imu.acc[sl],
                imu.gyro[sl],
                None if imu.raw_acc is None else imu.raw_acc[sl],
                None if imu.raw_gyro is None else imu.raw_gyro[sl],
                None if imu.t_host is None else imu.t_host[sl],
                None if imu.haptic is None else imu.haptic[sl],
            )
            if gt is not None:
                w.write_gt(
                    gt.t[sl],
                    gt.wrist_pos[sl],
                    gt.wrist_quat[sl],
                    None if gt.imu_pos is None else gt.imu_pos[sl],
                    None if gt.imu_quat is None else gt.imu_quat[sl],
                )
            lo = -np.inf if a == 0 else imu.t[a]
            hi = np.inf if b == n else imu.t[b]
            hs = (hd_t >= lo) & (hd_t < hi)
            if np.any(hs):
                w.write_head(hd_t[hs], session.head.pos[hs], session.head.quat[hs])
            hs = (h_t >= lo) & (h_t < hi)
            if np.any(hs):
                hand = session.hand
                extras = hand.azimuth is not None and hand.elevation is not None and hand.edge_u is not None
                w.write_hand(
                    h_t[hs],
                    hand.pos[hs],
                    hand.quat[hs],
                    hand.tracked[hs],
                    hand.azimuth[hs] if extras else None,  # type: ignore[index]
                    hand.elevation[hs] if extras else None,  # type: ignore[index]
                    hand.edge_u[hs] if extras else None,  # type: ignore[index]
                )
            if fox is not None and foxglove:
                for name, (ft, fp, fq) in foxglove.items():
                    ft = np.asarray(ft, np.float64)
                    m = (ft >= lo) & (ft < hi)
                    if np.any(m):
                        fox.poses(name, ft[m], np.asarray(fp)[m], np.asarray(fq)[m])
            w.flush()
        if n == 0:
            if len(session.head):
                w.write_head(session.head.t, session.head.pos, session.head.quat)
            if len(session.hand):
                w.write_hand(session.hand.t, session.hand.pos, session.hand.quat, session.hand.tracked)
        for lab in session.labels:
            w.write_label(lab.kind, lab.t0, lab.t1, **lab.data)
        w.flush()
    return 0 if fox is None else fox.messages


# ---------------------------------------------------------------------------------------------- reader
class _Truncated(Exception):
    def __init__(self, offset: int, reason: str) -> None:
        super().__init__(reason)
        self.offset = offset
        self.reason = reason


def _iter_records(buf: memoryview, start: int, end: int, base: int) -> Iterator[tuple[int, memoryview, int]]:
    """Yield (opcode, content, absolute offset) for records in buf[start:end]."""
    pos = start
    while pos < end:
        if end - pos < 9:
            raise _Truncated(base + pos, f"incomplete record header at byte {base + pos}")
        op, length = struct.unpack_from("<BQ", buf, pos)
        if length > end - pos - 9:
            raise _Truncated(base + pos, f"record at byte {base + pos} (opcode 0x{op:02x}) is cut short")
        yield op, buf[pos + 9 : pos + 9 + length], base + pos
        pos += 9 + length


def _read_str(mv: memoryview, off: int) -> tuple[str, int]:
    (n,) = struct.unpack_from("<I", mv, off)
    if off + 4 + n > len(mv):
        raise ValueError("string overruns its record")
    return bytes(mv[off + 4 : off + 4 + n]).decode("utf-8"), off + 4 + n


def _read_map(mv: memoryview, off: int) -> tuple[dict[str, str], int]:
    (n,) = struct.unpack_from("<I", mv, off)
    end = off + 4 + n
    off += 4
    out: dict[str, str] = {}
    while off < end:
        k, off = _read_str(mv, off)
        v, off = _read_str(mv, off)
        out[k] = v
    return out, end


def read_session(path: str | os.PathLike[str]) -> Session:
    """Read a session file. A damaged or unfinished file is read up to the damage: a warning is issued
    and ``meta['truncated_at']`` (byte offset of the first unreadable record) and
    ``meta['truncated_reason']`` are set. A file that is not a session file at all raises
    :class:`SessionFormatError`."""
    path = Path(path)
    data = path.read_bytes()
    if len(data) < len(MAGIC) or data[: len(MAGIC)] != MAGIC:
        raise SessionFormatError(f"{path}: not an MCAP session file (bad magic)")
    mv = memoryview(data)
    meta: dict[str, object] = {}
    have_meta = False
    schemas: dict[int, tuple[str, str, bytes]] = {}
    channels: dict[int, tuple[str, str, np.dtype | None]] = {}
    parts: dict[str, list[np.ndarray]] = {}
    labels: list[Label] = []
    closed = False
    truncated: _Truncated | None = None

    def on_record(op: int, content: memoryview, off: int) -> None:
        nonlocal have_meta, closed
        try:
            if op == _OP_HEADER:
                profile, _ = _read_str(content, 0)
                if profile != PROFILE:
                    raise SessionFormatError(f"{path}: MCAP profile {profile!r} is not {PROFILE!r}")
            elif op == _OP_METADATA:
                name, o = _read_str(content, 0)
                m, _ = _read_map(content, o)
                if name in ("hoov-session", "hoov-session-update") and "json" in m:
                    meta.update(json.loads(m["json"]))
                    have_meta = have_meta or name == "hoov-session"
            elif op == _OP_SCHEMA:
                (sid,) = struct.unpack_from("<H", content, 0)
                name, o = _read_str(content, 2)
                enc, o = _read_str(content, o)
                (n,) = struct.unpack_from("<I", content, o)
                schemas[sid] = (name, enc, bytes(content[o + 4 : o + 4 + n]))
            elif op == _OP_CHANNEL:
                cid, sid = struct.unpack_from("<HH", content, 0)
                topic, o = _read_str(content, 4)
                enc, o = _read_str(content, o)
                dt = None
                if enc == ARRAY_ENCODING:
                    if sid not in schemas:
                        raise ValueError(f"channel {topic} refers to unknown schema {sid}")
                    dt = _dtype_from_json(schemas[sid][2].decode("utf-8"))
                channels[cid] = (topic, enc, dt)
            elif op == _OP_CHUNK:
                _t0, _t1, usize, crc = struct.unpack_from("<QQQI", content, 0)
                comp, o = _read_str(content, 28)
                if comp != "":
                    raise ValueError(f"unsupported chunk compression {comp!r}")
                (n,) = struct.unpack_from("<Q", content, o)
                inner = content[o + 8 : o + 8 + n]
                if len(inner) != n or n != usize:
                    raise ValueError("chunk length fields disagree")
                if crc and zlib.crc32(inner) != crc:
                    raise ValueError("chunk CRC mismatch (corrupt data)")
                staged: list[tuple[int, memoryview, int]] = list(_iter_records(inner, 0, n, off + 9 + o + 8))
                decoded: list[tuple[str, Any]] = []
                for iop, ic, ioff in staged:
                    if iop == _OP_MESSAGE:
                        decoded.append(_decode_message(ic, channels, ioff))
                    elif iop in (_OP_SCHEMA, _OP_CHANNEL, _OP_METADATA):
                        on_record(iop, ic, ioff)
                for topic, val in decoded:  # only commit a chunk that decoded completely
                    if topic == "/labels":
                        labels.append(val)
                    elif topic:
                        parts.setdefault(topic, []).append(val)
            elif op == _OP_MESSAGE:
                topic, val = _decode_message(content, channels, off)
                if topic == "/labels":
                    labels.append(val)
                elif topic:
                    parts.setdefault(topic, []).append(val)
            elif op == _OP_FOOTER:
                closed = True
        except SessionFormatError:
            raise
        except _Truncated:
            raise
        except (ValueError, KeyError, struct.error, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise _Truncated(off, f"record at byte {off} (opcode 0x{op:02x}) is corrupt: {exc}") from exc

    try:
        for op, content, off in _iter_records(mv, len(MAGIC), len(data), 0):
            if op == _OP_FOOTER:
                on_record(op, content, off)
                break
            if op == 0x89 and bytes(mv[off : off + len(MAGIC)]) == MAGIC:
                break
            on_record(op, content, off)
    except _Truncated as exc:
        truncated = exc
    if not have_meta:
        if truncated is not None:
            raise SessionFormatError(f"{path}: damaged before the session metadata: {truncated.reason}")
        raise SessionFormatError(f"{path}: no hoov-session metadata record")
    version = meta.get("format_version")
    if not isinstance(version, int) or version < 1:
        raise SessionFormatError(f"{path}: session metadata has no valid format_version ({version!r})")
    if version > FORMAT_VERSION:
        raise SessionFormatError(
            f"{path}: format version {version} is newer than this hoov-edge reads ({FORMAT_VERSION})"
        )
    if truncated is None and not closed:
        truncated = _Truncated(len(data), "file ends without the closing footer (writer did not close)")
    if truncated is not None:
        meta["truncated_at"] = int(truncated.offset)
        meta["truncated_reason"] = truncated.reason
        warnings.warn(f"{path}: read up to byte {truncated.offset}: {truncated.reason}", stacklevel=2)
    return _assemble(parts, labels, meta)


def _decode_message(content: memoryview, channels: Mapping[int, Any], off: int) -> tuple[str, Any]:
    cid, _seq, _lt, _pt = struct.unpack_from("<HIQQ", content, 0)
    payload = content[22:]
    if cid not in channels:
        raise ValueError(f"message on unknown channel {cid}")
    topic, enc, dt = channels[cid]
    if enc == "json":
        if topic != "/labels":
            return "", None  # a JSON-schema channel (e.g. Foxglove poses): not part of the session
        return topic, Label.from_json(json.loads(bytes(payload)))
    if enc == ARRAY_ENCODING:
        if len(payload) % dt.itemsize:
            raise ValueError(f"{topic}: payload of {len(payload)} bytes is not a whole number of rows")
        return topic, np.frombuffer(bytes(payload), dtype=dt)
    return "", None  # foreign channel: ignored


def _cat(parts: Mapping[str, list[np.ndarray]], topic: str) -> np.ndarray | None:
    p = parts.get(topic)
    if not p:
        return None
    return np.concatenate(p)


def _col(rec: np.ndarray, name: str, dtype: DTypeLike = np.float64) -> np.ndarray | None:
    if rec.dtype.names is None or name not in rec.dtype.names:
        return None
    return np.ascontiguousarray(rec[name], dtype=dtype)


def _assemble(parts: Mapping[str, list[np.ndarray]], labels: list[Label], meta: dict[str, object]) -> Session:
    imu = _cat(parts, "/imu")
    if imu is None:
        imu_s = ImuStream(np.zeros(0), np.zeros((0, 3)), np.zeros((0, 3)))
    else:
        imu_s = ImuStream(
            t=_col(imu, "t"),  # type: ignore[arg-type]
            acc=_col(imu, "acc"),  # type: ignore[arg-type]
            gyro=_col(imu, "gyro"),  # type: ignore[arg-type]
            raw_acc=_col(imu, "raw_acc", np.int16),
            raw_gyro=_col(imu, "raw_gyro", np.int16),
            t_host=_col(imu, "t_host"),
            haptic=_col(imu, "haptic", np.bool_),
        )
    head = _cat(parts, "/head")
    head_s = (
        _empty_pose() if head is None else PoseStream(_col(head, "t"), _col(head, "pos"), _col(head, "quat"))
    )
    hand = _cat(parts, "/hand")
    if hand is None:
        hand_s = _empty_hand()
    else:
        hand_s = HandStream(
            t=_col(hand, "t"),  # type: ignore[arg-type]
            pos=_col(hand, "pos"),  # type: ignore[arg-type]
            quat=_col(hand, "quat"),  # type: ignore[arg-type]
            tracked=np.asarray(hand["tracked"], dtype=bool),
            azimuth=_col(hand, "azimuth"),
            elevation=_col(hand, "elevation"),
            edge_u=_col(hand, "edge_u"),
        )
    gt = _cat(parts, "/gt")
    gt_s = None
    if gt is not None:
        n = min(len(gt), len(imu_s))  # a truncated file may cut the two streams at different rows
        gt = gt[:n]
        if len(imu_s) != n:
            imu_s = ImuStream(
                imu_s.t[:n],
                imu_s.acc[:n],
                imu_s.gyro[:n],
                None if imu_s.raw_acc is None else imu_s.raw_acc[:n],
                None if imu_s.raw_gyro is None else imu_s.raw_gyro[:n],
                None if imu_s.t_host is None else imu_s.t_host[:n],
                None if imu_s.haptic is None else imu_s.haptic[:n],
            )
        gt_s = GroundTruth(
            t=_col(gt, "t"),  # type: ignore[arg-type]
            wrist_pos=_col(gt, "wrist_pos"),  # type: ignore[arg-type]
            wrist_quat=_col(gt, "wrist_quat"),  # type: ignore[arg-type]
            imu_pos=_col(gt, "imu_pos"),
            imu_quat=_col(gt, "imu_quat"),
        )
    labels = sorted(labels, key=lambda lab: (lab.t0, lab.t1, lab.kind))
    return Session(imu=imu_s, head=head_s, hand=hand_s, gt=gt_s, labels=labels, meta=meta)


def read_meta(path: str | os.PathLike[str]) -> dict[str, object]:
    """Only the session metadata (initial record), reading just the start of the file."""
    path = Path(path)
    with open(path, "rb") as f:
        head = f.read(1 << 16)
    if head[: len(MAGIC)] != MAGIC:
        raise SessionFormatError(f"{path}: not an MCAP session file (bad magic)")
    mv = memoryview(head)
    pos = len(MAGIC)
    for _ in range(4):
        if len(head) - pos < 9:
            break
        op, length = struct.unpack_from("<BQ", mv, pos)
        content = mv[pos + 9 : pos + 9 + length]
        if op == _OP_METADATA and len(content) == length:
            name, o = _read_str(content, 0)
            m, _ = _read_map(content, o)
            if name == "hoov-session":
                return dict(json.loads(m["json"]))
        pos += 9 + length
    raise SessionFormatError(f"{path}: no hoov-session metadata record at the start")


# ------------------------------------------------------------------------------------- consumer helpers
def orientation_eval_arrays(session: Session) -> tuple[F64, F64, F64, F64, NDArray[np.bool_]]:
    """Arrays for ``hoov-edge orientation-eval``: ``(t, gyro, acc, gt_quat, mask)``.

    ``t`` (N,) s, ``gyro`` (N,3) rad/s, ``acc`` (N,3) m/s^2 in the sensor frame; ``gt_quat`` (N,4) the
    sensor's true orientation (sensor->world, world y up) = wrist quat * mount, or the stored
    ``gt.imu_quat``, NaN where the truth was not seen; ``mask`` (N,) samples to score (ground truth seen:
    finite rotation and position, and no saturated axis).
    Raises ``ValueError`` for a session without ground truth (a live recording)."""
    if session.gt is None:
        raise ValueError("session has no ground truth (live recording?); orientation-eval needs it")
    gt = session.gt
    if gt.imu_quat is not None:
        q = gt.imu_quat
    else:
        mount = session.meta.get("device", {}).get("mount_quat_wrist")
        if mount is None:
            raise ValueError("session has neither gt.imu_quat nor meta['device']['mount_quat_wrist']")
        q = geo.quat_mul(gt.wrist_quat, np.asarray(mount, dtype=np.float64))
    fin = np.all(np.isfinite(q), axis=1)  # before normalising: quat_normalize maps NaN to the identity
    # not seen = no position (older imports wrote a filler rotation there: not scored either)
    fin &= np.all(np.isfinite(gt.wrist_pos), axis=1)
    q = np.where(fin[:, None], geo.quat_normalize(np.where(fin[:, None], q, 1.0)), np.nan)
    mask = fin & np.all(np.isfinite(session.imu.acc), axis=1)
    mask &= np.all(np.isfinite(session.imu.gyro), axis=1)
    if session.imu.raw_acc is not None and session.imu.raw_gyro is not None:
        sat = np.any(np.abs(session.imu.raw_acc.astype(np.int32)) >= 32767, axis=1)
        sat |= np.any(np.abs(session.imu.raw_gyro.astype(np.int32)) >= 32767, axis=1)
        mask &= ~sat
    return session.imu.t, session.imu.gyro, session.imu.acc, q, mask


def orientation_eval_file(
    path: str | os.PathLike[str],
) -> tuple[F64, F64, F64, F64, NDArray[np.bool_]]:
    """Reader hook for ``hoov-edge orientation-eval`` (e.g. ``hoov_edge.fusion.broad.READERS['.mcap']``):
    :func:`orientation_eval_arrays` of the session file at ``path``."""
    return orientation_eval_arrays(read_session(path))


def handoffs(hand: HandStream) -> tuple[F64, F64]:
    """Times the hand leaves the tracked state (``t_out``) and re-enters it (``t_in``)."""
    tr = hand.tracked.astype(np.int8)
    d = np.diff(tr)
    return hand.t[1:][d < 0], hand.t[1:][d > 0]


def with_hand(session: Session, hand: HandStream) -> Session:
    """A shallow copy of ``session`` with another hand stream (e.g. another FOV)."""
    return replace(session, hand=hand)
