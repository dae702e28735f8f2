"""Headset <-> runtime WebSocket protocol (JSON text messages), version 1. See ``PROTOCOL.md``.

Every message is one JSON object with ``"v": 1`` and a ``"type"``; ``frame`` and ``pose`` also have a
fixed-size binary form (``encode_frame_binary``, ``encode_pose_binary``). Positions are metres, quaternions
``[w, x, y, z]`` body -> world, world right-handed **y up** (OpenXR). Times are float seconds.

This module only parses, validates and serialises; it has no I/O. ``parse_message`` raises
``ProtocolError`` with a human-readable reason for anything malformed.
"""

from __future__ import annotations

import json
import math
import struct
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge.geometry import quat_conj, quat_mul

PROTOCOL_VERSION = 1
MAX_MESSAGE_BYTES = 64 * 1024  # larger messages get an ``error`` reply; the connection stays
MAX_FRAME_BYTES = 1024 * 1024  # larger WebSocket messages close the connection (1009, message too big)
MAX_ABS_TIME_S = 1e9  # |t| above this is rejected (31 years of a monotonic clock; doubles keep us there)
MAX_INT_DIGITS = 20  # JSON integers with more digits are rejected before Python converts them
MAX_ABS_POS_M = 1e4  # |p| coordinates above this are rejected (the features are float32: 1e39 overflows)

# Runtime states (``status.state``; PROTOCOL.md, *States*)
STATE_NO_WRISTBAND = "NO_WRISTBAND"  # no wristband stream: no HELLO yet, or its link is down
STATE_NO_HEADSET = "NO_HEADSET"  # the wristband streams; no headset has sent a head pose yet
STATE_IN_VIEW = "IN_VIEW"  # the headset tracks the band's hand: its poses are forwarded
STATE_OUT_OF_VIEW = "OUT_OF_VIEW"  # the hand is out of the headset's view: HOOV poses
STATE_LOST = "LOST"  # out of view but not trackable (gap, NaN sample, no model): no poses until seen
STATE_HEADSET_GONE = "HEADSET_GONE"  # the streaming headset left (closed, end, silent): no HOOV poses
STATES = (
    STATE_NO_WRISTBAND, STATE_NO_HEADSET, STATE_IN_VIEW, STATE_OUT_OF_VIEW, STATE_LOST, STATE_HEADSET_GONE,
)  # fmt: skip

# Binary messages (WebSocket binary frames; PROTOCOL.md, *Binary messages*): little-endian, fixed size,
# told apart from JSON by their first byte (no JSON text starts with it: it is not valid UTF-8 there).
BINARY_FRAME = 0xB1  # headset -> server: frame
BINARY_POSE = 0xB2  # server -> headset: pose
BIN_FLAG_HEAD = 0x01  # frame: the head pose is present
BIN_FLAG_HAND = 0x02  # frame: the hand is tracked (its wrist pose is present)
BIN_FLAG_SINCE = 0x01  # pose: since_handoff is present
_FRAME_BIN = struct.Struct("<BBHd7d7d")  # type, flags, reserved, t, head p q, hand p q: 124 bytes
_POSE_BIN = struct.Struct("<BBBxd3d4d3dd")  # type, source, flags, t, p, q, pinch point, since: 100 bytes
_SOURCE_CODE = {"headset": 0, "hoov": 1}
_SOURCE_NAME = {v: k for k, v in _SOURCE_CODE.items()}

SOURCE_HEADSET = "headset"
SOURCE_HOOV = "hoov"


class ProtocolError(ValueError):
    """A message that does not follow the protocol (the reason is the exception text)."""


class Rejected(ValueError):
    """A well-formed message the runtime does not take; ``code`` goes into the ``error`` reply
    (``slot_taken``, ``time_not_increasing``, ``time_jump``)."""

    def __init__(self, code: str, text: str) -> None:
        super().__init__(text)
        self.code = code


# ----------------------------------------------------------------------------------------- messages
@dataclass(frozen=True)
class Pose:
    """A rigid pose: position (m) and unit quaternion (w, x, y, z), world frame."""

    p: tuple[float, float, float]
    q: tuple[float, float, float, float]

    def to_json(self) -> dict[str, object]:
        """Exact, as headset frames go out (the server's pose messages, rounded, are ``encode_pose``'s)."""
        return {"p": [float(v) for v in self.p], "q": [float(v) for v in self.q]}


@dataclass(frozen=True)
class Hello:
    """Headset -> server, optional first message.

    ``clock``: ``"headset"`` (times are the headset's own clock; the server aligns them) or
    ``"stream"`` (times are already on the runtime's stream timeline, e.g. a session replay).
    ``binary``: send this client its ``pose`` messages as binary (``encode_pose_binary``).
    """

    client: str = ""
    clock: str = "headset"
    binary: bool = False
    takeover: bool = False  # take the streaming slot from whichever client holds it
    type: str = field(default="hello", init=False)


@dataclass(frozen=True)
class Frame:
    """Headset -> server: one headset frame: head pose and/or the hand's tracked flag (+ wrist pose)."""

    t: float
    head: Pose | None
    hand_tracked: bool
    hand: Pose | None
    type: str = field(default="frame", init=False)


@dataclass(frozen=True)
class End:
    """Headset -> server: the client's stream has ended (a replay finished); it may stay connected."""

    type: str = field(default="end", init=False)


@dataclass(frozen=True)
class PoseEstimate:
    """Server -> headset: the wrist pose estimate and its pinch point."""

    t: float
    source: str  # "headset" | "hoov"
    wrist: Pose
    pinch_point: tuple[float, float, float]
    since_handoff: float | None  # seconds out of view, None while the headset tracks the hand
    type: str = field(default="pose", init=False)


@dataclass(frozen=True)
class PinchEvent:
    """Server -> headset: a detected pinch (one per haptic knock)."""

    t: float
    point: tuple[float, float, float]
    source: str
    score: float
    type: str = field(default="pinch", init=False)


@dataclass(frozen=True)
class Status:
    """Server -> headset: runtime health, sent about once per second and in reply to ``hello``."""

    t: float
    state: str
    rate_hz: float
    loss: float
    latency_ms: float
    transport: str = ""
    model: str = ""
    clients: int = 0
    type: str = field(default="status", init=False)


@dataclass(frozen=True)
class HeadOut:
    """Server -> viewers (every client but the streaming one), ~30 Hz: the head pose the runtime uses."""

    t: float
    p: tuple[float, float, float]
    q: tuple[float, float, float, float]
    type: str = field(default="head", init=False)


@dataclass(frozen=True)
class Truth:
    """Server -> viewer, replays of sessions with ground truth only: the true wrist position at ``t``
    (the viewer plots the error of the predicted wrist against it)."""

    t: float
    p: tuple[float, float, float]
    type: str = field(default="truth", init=False)


@dataclass(frozen=True)
class ErrorReply:
    """Server -> headset: a message was rejected (the connection stays open).

    ``code``: a stable machine-readable reason (PROTOCOL.md, *Errors*); ``msg``: the 1-based index of
    the offending message on this connection (every text or binary message counts); ``msg_type`` and
    ``t``: its ``type`` and ``t`` where they could be read."""

    error: str
    code: str = "bad_message"
    msg: int = 0
    msg_type: str | None = None
    t: float | None = None
    type: str = field(default="error", init=False)


Inbound = Hello | Frame | End
Outbound = PoseEstimate | PinchEvent | Status | ErrorReply | Truth | HeadOut


# ------------------------------------------------------------------------------------------ helpers
def _r(v: float) -> float:
    """Round for the wire (0.1 mm / 1e-6) so messages stay short; exact enough for tracking."""
    return round(float(v), 6)


_JSON_NUMBER = (int, float)  # what ``json.loads`` gives for a number (``bool`` is not one of them)


def _finite(x: Any) -> float | None:
    """``float(x)`` for a finite JSON number, else ``None`` (a bool, a string, NaN/inf, an int too
    large for a float: ``json`` reads ``1e999`` as inf and a 400-digit integer as an ``int``)."""
    if type(x) not in _JSON_NUMBER:  # also a _BigInt: an integer too long to be a coordinate
        return None
    try:
        f = float(x)
    except OverflowError:
        return None
    return f if f - f == 0.0 else None  # NaN and +-inf give NaN


class _BigInt(int):
    """A JSON integer with more than ``MAX_INT_DIGITS`` digits, kept unconverted (``json`` would turn a
    5,000-digit one into a ``ValueError`` that is not a ``JSONDecodeError``; converting long ones is
    quadratic). Any use as a number is rejected."""


def _parse_int(text: str) -> int:
    if len(text) - text.startswith("-") > MAX_INT_DIGITS:
        return _BigInt(0)
    return int(text)


def _time(t: float) -> float:
    if not -MAX_ABS_TIME_S <= t <= MAX_ABS_TIME_S:
        raise ProtocolError(f"frame: 't' = {t!r} is out of range (|t| <= {MAX_ABS_TIME_S:g} s)")
    return t


def _num(obj: dict[str, object], key: str, where: str) -> float:
    if key not in obj:
        raise ProtocolError(f"{where}: missing '{key}'")
    v = obj[key]
    if type(v) is _BigInt:
        raise ProtocolError(
            f"{where}: '{key}' is not finite (an integer of more than {MAX_INT_DIGITS} digits)"
        )
    if type(v) not in _JSON_NUMBER:
        raise ProtocolError(f"{where}: '{key}' must be a number, got {type(v).__name__}")
    fv = _finite(v)
    if fv is None:
        raise ProtocolError(f"{where}: '{key}' is not finite")
    return fv


def _vec(obj: dict[str, object], key: str, n: int, where: str) -> tuple[float, ...]:
    if key not in obj:
        raise ProtocolError(f"{where}: missing '{key}'")
    v = obj[key]
    if type(v) is not list or len(v) != n:
        raise ProtocolError(f"{where}: '{key}' must be a list of {n} numbers")
    out = tuple(map(_finite, v))
    if None in out:
        raise ProtocolError(f"{where}: '{key}' must hold {n} finite numbers")
    return out  # type: ignore[return-value]


def _pose(obj: object, where: str) -> Pose:
    if type(obj) is not dict:
        raise ProtocolError(f"{where}: must be an object with 'p' and 'q'")
    p = _position(_vec(obj, "p", 3, where), where)
    return Pose(p=p, q=_unit_quat(_vec(obj, "q", 4, where), where))


def _position(p: tuple[float, ...], where: str) -> tuple[float, float, float]:
    """Three finite floats -> a position within ``MAX_ABS_POS_M`` of the origin (else a ProtocolError)."""
    if not (abs(p[0]) <= MAX_ABS_POS_M and abs(p[1]) <= MAX_ABS_POS_M and abs(p[2]) <= MAX_ABS_POS_M):
        raise ProtocolError(f"{where}: 'p' is out of range (|coordinate| <= {MAX_ABS_POS_M:g} m)")
    return (p[0], p[1], p[2])


def _unit_quat(q: tuple[float, ...], where: str) -> tuple[float, float, float, float]:
    """Four finite floats -> the unit quaternion (a zero or overflowing norm is a ProtocolError)."""
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if not n >= 1e-6:
        raise ProtocolError(f"{where}: quaternion 'q' has zero norm")
    if n - n != 0.0:  # finite components whose squares overflow
        raise ProtocolError(f"{where}: quaternion 'q' is too large to normalise")
    return (q[0] / n, q[1] / n, q[2] / n, q[3] / n)


def parse_message(data: str | bytes) -> Inbound:
    """Parse one headset -> server message (JSON text, or a binary ``frame``); ``ProtocolError`` says
    what is wrong."""
    if isinstance(data, (bytes, bytearray, memoryview)):
        if len(data) and data[0] == BINARY_FRAME:
            return _parse_binary_frame(data)
        if len(data) > MAX_MESSAGE_BYTES:
            raise ProtocolError(f"message too large ({len(data)} bytes > {MAX_MESSAGE_BYTES})")
        try:
            data = bytes(data).decode("utf-8")
        except UnicodeDecodeError as exc:
            raise ProtocolError("message is not UTF-8 text") from exc
    if len(data) > MAX_MESSAGE_BYTES:
        raise ProtocolError(f"message too large ({len(data)} chars > {MAX_MESSAGE_BYTES})")
    try:
        obj = json.loads(data, parse_int=_parse_int)
    except (ValueError, RecursionError) as exc:  # JSONDecodeError is a ValueError
        raise ProtocolError(f"not JSON: {exc}") from exc
    if not isinstance(obj, dict):
        raise ProtocolError("message must be a JSON object")
    v = obj.get("v")
    if type(v) is not int or v != PROTOCOL_VERSION:  # strictly the integer: not true, not 1.0
        raise ProtocolError(f"unsupported protocol version {v!r} (this server speaks v{PROTOCOL_VERSION})")
    kind = obj.get("type")
    if kind == "frame":
        t = _time(_num(obj, "t", "frame"))
        head = None if obj.get("head") is None else _pose(obj.get("head"), "frame.head")
        hand_obj = obj.get("hand")
        if hand_obj is None:
            if head is None:
                raise ProtocolError("frame: needs 'head' and/or 'hand'")
            return Frame(t=t, head=head, hand_tracked=False, hand=None)
        if not isinstance(hand_obj, dict):
            raise ProtocolError("frame.hand: must be an object")
        tracked = hand_obj.get("tracked")
        if not isinstance(tracked, bool):
            raise ProtocolError("frame.hand: 'tracked' must be true or false")
        hand = _pose(hand_obj, "frame.hand") if tracked else None
        return Frame(t=t, head=head, hand_tracked=tracked, hand=hand)
    if kind == "hello":
        client = obj.get("client", "")
        clock = obj.get("clock", "headset")
        if not isinstance(client, str):
            raise ProtocolError("hello: 'client' must be a string")
        if clock not in ("headset", "stream"):
            raise ProtocolError("hello: 'clock' must be 'headset' or 'stream'")
        binary = obj.get("binary", False)
        if not isinstance(binary, bool):
            raise ProtocolError("hello: 'binary' must be true or false")
        takeover = obj.get("takeover", False)
        if not isinstance(takeover, bool):
            raise ProtocolError("hello: 'takeover' must be true or false")
        return Hello(client=client[:64], clock=clock, binary=binary, takeover=takeover)
    if kind == "end":
        return End()
    raise ProtocolError(f"unknown message type {kind!r}")


def describe_message(data: str | bytes) -> tuple[str | None, float | None]:
    """Best effort, for an ``error`` reply: the ``type`` and ``t`` of a message that failed to parse
    (``None`` where they cannot be read). Never raises."""
    try:
        if isinstance(data, (bytes, bytearray, memoryview)):
            if len(data) == _FRAME_BIN.size and data[0] == BINARY_FRAME:
                t = _FRAME_BIN.unpack_from(data)[3]
                return "frame", (t if t - t == 0.0 else None)
            if len(data) and data[0] == BINARY_FRAME:
                return "frame", None
            if len(data) > MAX_MESSAGE_BYTES:
                return None, None
            data = bytes(data).decode("utf-8")
        if len(data) > MAX_MESSAGE_BYTES:
            return None, None
        obj = json.loads(data, parse_int=_parse_int)
    except (ValueError, RecursionError):
        return None, None
    if not isinstance(obj, dict):
        return None, None
    kind = obj.get("type")
    t = obj.get("t")
    tf = _finite(t) if type(t) in _JSON_NUMBER else None
    return (kind[:32] if isinstance(kind, str) else None), tf


def _bin_pose(v: tuple[float, ...], where: str) -> Pose:
    """Seven floats (p, q) of a binary frame -> Pose, with the JSON path's checks and normalisation."""
    if not all(x - x == 0.0 for x in v):
        raise ProtocolError(f"{where}: 'p' and 'q' must be finite numbers")
    return Pose(p=_position(v[0:3], where), q=_unit_quat(v[3:7], where))


def _parse_binary_frame(data: bytes | bytearray | memoryview) -> Frame:
    if len(data) != _FRAME_BIN.size:
        raise ProtocolError(f"binary frame: {len(data)} bytes, want {_FRAME_BIN.size}")
    vals = _FRAME_BIN.unpack_from(data)
    flags, t = vals[1], vals[3]
    if t - t != 0.0:
        raise ProtocolError("frame: 't' is not finite")
    _time(t)
    head = _bin_pose(vals[4:11], "frame.head") if flags & BIN_FLAG_HEAD else None
    tracked = bool(flags & BIN_FLAG_HAND)
    hand = _bin_pose(vals[11:18], "frame.hand") if tracked else None
    return Frame(t=t, head=head, hand_tracked=tracked, hand=hand)


_NO_POSE = (0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)


def encode_frame_binary(frame: Frame) -> bytes:
    """A ``frame`` as its binary message (the same values as ``encode``'s JSON, not rounded)."""
    flags = (BIN_FLAG_HEAD if frame.head is not None else 0) | (
        BIN_FLAG_HAND if frame.hand_tracked and frame.hand is not None else 0
    )
    head = (*frame.head.p, *frame.head.q) if frame.head is not None else _NO_POSE
    hand = (*frame.hand.p, *frame.hand.q) if flags & BIN_FLAG_HAND and frame.hand is not None else _NO_POSE
    return _FRAME_BIN.pack(BINARY_FRAME, flags, 0, float(frame.t), *head, *hand)


def encode_pose_binary(
    t: float,
    source: str,
    p: tuple[float, ...],
    q: tuple[float, ...],
    pinch_point: tuple[float, ...],
    since_handoff: float | None,
) -> bytes:
    """The ``pose`` message as binary (full doubles, no rounding); ``ValueError`` for NaN/inf or an
    unknown source, as ``encode_pose``."""
    since = math.nan if since_handoff is None else float(since_handoff)
    nums = (float(t), *p, *q, *pinch_point)
    if (
        len(nums) != 11
        or not all(v - v == 0.0 for v in nums)
        or not (since_handoff is None or since - since == 0.0)
    ):
        raise ValueError(f"pose message needs finite numbers (p 3, q 4, pinch_point 3), got {nums}, {since}")
    code = _SOURCE_CODE.get(source)
    if code is None:
        raise ValueError(f"binary pose: unknown source {source!r}")
    flags = BIN_FLAG_SINCE if since_handoff is not None else 0
    return _POSE_BIN.pack(BINARY_POSE, code, flags, *nums, since)


def _parse_binary_pose(data: bytes | bytearray | memoryview) -> dict[str, object]:
    if len(data) != _POSE_BIN.size:
        raise ProtocolError(f"binary pose: {len(data)} bytes, want {_POSE_BIN.size}")
    v = _POSE_BIN.unpack_from(data)
    source = _SOURCE_NAME.get(v[1])
    if source is None:
        raise ProtocolError(f"binary pose: unknown source code {v[1]}")
    return {
        "v": PROTOCOL_VERSION, "type": "pose", "t": v[3], "source": source,
        "wrist": {"p": list(v[4:7]), "q": list(v[7:11])}, "pinch_point": list(v[11:14]),
        "since_handoff": v[14] if v[2] & BIN_FLAG_SINCE else None,
    }  # fmt: skip


_JSON_STR = {SOURCE_HOOV: '"hoov"', SOURCE_HEADSET: '"headset"'}


def encode_pose(
    t: float,
    source: str,
    p: tuple[float, ...],
    q: tuple[float, ...],
    pinch_point: tuple[float, ...],
    since_handoff: float | None,
) -> str:
    """The ``pose`` message's JSON text, written directly (the runtime sends ~100 a second; the generic
    dataclass + dict + ``json.dumps`` path took ~59 us here, this ~45 us): the same text as
    ``encode(PoseEstimate(...))`` byte for byte (floats by ``float.__repr__`` as ``json`` writes them),
    and a ``ValueError`` for NaN/inf as ``json.dumps(allow_nan=False)`` gives."""
    nums = [float(t)]
    nums += [_r(v) for v in (*p, *q, *pinch_point)]
    if since_handoff is not None:
        nums.append(_r(since_handoff))
    isf = math.isfinite
    if len(nums) != 11 + (since_handoff is not None) or not all(isf(v) for v in nums):
        raise ValueError(f"pose message needs finite numbers (p 3, q 4, pinch_point 3), got {nums}")
    src = _JSON_STR.get(source) or json.dumps(source)
    f = [v.__repr__() for v in nums]
    since = f[11] if since_handoff is not None else "null"
    return (
        f'{{"v":{PROTOCOL_VERSION},"type":"pose","t":{f[0]},"source":{src},"wrist":{{"p":[{f[1]},{f[2]},'
        f'{f[3]}],"q":[{f[4]},{f[5]},{f[6]},{f[7]}]}},"pinch_point":[{f[8]},{f[9]},{f[10]}],'
        f'"since_handoff":{since}}}'
    )


def encode(msg: Inbound | Outbound) -> str:
    """Serialise any protocol message to its JSON text."""
    out: dict[str, object] = {"v": PROTOCOL_VERSION, "type": msg.type}
    if isinstance(msg, Frame):
        out["t"] = float(msg.t)
        if msg.head is not None:
            out["head"] = msg.head.to_json()
        hand: dict[str, object] = {"tracked": bool(msg.hand_tracked)}
        if msg.hand_tracked and msg.hand is not None:
            hand.update(msg.hand.to_json())
        out["hand"] = hand
    elif isinstance(msg, Hello):
        out["client"] = msg.client
        out["clock"] = msg.clock
        if msg.binary:
            out["binary"] = True
        if msg.takeover:
            out["takeover"] = True
    elif isinstance(msg, End):
        pass
    elif isinstance(msg, PoseEstimate):
        w = msg.wrist
        return encode_pose(msg.t, msg.source, w.p, w.q, msg.pinch_point, msg.since_handoff)
    elif isinstance(msg, PinchEvent):
        out["t"] = float(msg.t)
        out["point"] = [_r(v) for v in msg.point]
        out["source"] = msg.source
        out["score"] = _r(msg.score)
    elif isinstance(msg, Status):
        out.update(
            t=float(msg.t),
            state=msg.state,
            rate_hz=_r(msg.rate_hz),
            loss=_r(msg.loss),
            latency_ms=_r(msg.latency_ms),
            transport=msg.transport,
            model=msg.model,
            clients=int(msg.clients),
        )
    elif isinstance(msg, HeadOut):
        out["t"] = float(msg.t)
        out["p"] = [_r(v) for v in msg.p]
        out["q"] = [_r(v) for v in msg.q]
    elif isinstance(msg, Truth):
        out["t"] = float(msg.t)
        out["p"] = [_r(v) for v in msg.p]
    elif isinstance(msg, ErrorReply):
        out["error"] = msg.error
        out["code"] = msg.code
        out["msg"] = int(msg.msg)
        if msg.msg_type is not None:
            out["msg_type"] = msg.msg_type
        if msg.t is not None and math.isfinite(msg.t):
            out["t"] = float(msg.t)
    else:  # pragma: no cover - typing guards this
        raise TypeError(f"not a protocol message: {msg!r}")
    return json.dumps(out, separators=(",", ":"), allow_nan=False)


def parse_outbound(data: str | bytes) -> dict[str, object]:
    """Client side: decode a server message to a dict (checked for version and type); a binary ``pose``
    gives the same keys as its JSON form."""
    if isinstance(data, (bytes, bytearray, memoryview)) and len(data) and data[0] == BINARY_POSE:
        return _parse_binary_pose(data)
    obj = json.loads(data)
    if not isinstance(obj, dict) or obj.get("v") != PROTOCOL_VERSION:
        raise ProtocolError(f"unexpected server message: {str(data)[:120]}")
    if obj.get("type") not in ("pose", "pinch", "status", "error", "truth", "head"):
        raise ProtocolError(f"unknown server message type {obj.get('type')!r}")
    return obj


def make_pose(p: ArrayLike, q: ArrayLike) -> Pose:
    pa = np.asarray(p, dtype=np.float64).reshape(3)
    qa = np.asarray(q, dtype=np.float64).reshape(4)
    return Pose(
        p=(float(pa[0]), float(pa[1]), float(pa[2])),
        q=(float(qa[0]), float(qa[1]), float(qa[2]), float(qa[3])),
    )


# ------------------------------------------------------------------------------ Unity conversion
def to_unity(p: ArrayLike, q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Protocol frame (right-handed, y up, -z forward) -> Unity (left-handed, y up, +z forward).

    The two frames differ by the mirror ``z -> -z``: ``p_u = (x, y, -z)``. A rotation ``R`` becomes
    ``M R M`` with ``M = diag(1, 1, -1)``; for a quaternion (w, x, y, z) that is ``(w, -x, -y, z)``.
    Returns ``(p_unity, q_unity)`` with ``q_unity`` still in (w, x, y, z) order; Unity's
    ``new Quaternion(x, y, z, w)`` takes ``(q[1], q[2], q[3], q[0])``.
    """
    pa = np.asarray(p, dtype=np.float64)
    qa = np.asarray(q, dtype=np.float64)
    return pa * np.array([1.0, 1.0, -1.0]), qa * np.array([1.0, -1.0, -1.0, 1.0])


def from_unity(p: ArrayLike, q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unity -> protocol frame; the mirror is its own inverse (see ``to_unity``)."""
    return to_unity(p, q)


# ------------------------------------------------------------------- hand-tracking joint frames
# The protocol's wrist frame (y along the forearm towards the elbow, z out of the palm, x = y x z)
# expressed in the OpenXR / WebXR wrist joint frame (-z towards the fingertips, +y out of the back of
# the hand): x_p = x_j, y_p = z_j, z_p = -y_j, i.e. a rotation of +90 deg about the joint's x axis.
# q_protocol = q_joint * Q_JOINT_TO_WRIST (PROTOCOL.md, *Hand-tracking joints*).
Q_JOINT_TO_WRIST = (math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0)


def webxr_wrist_to_protocol(q_joint: ArrayLike) -> NDArray[np.float64]:
    """A WebXR / OpenXR wrist joint orientation (w, x, y, z; reference space) -> the protocol's wrist
    frame. The joint position is the protocol's wrist position unchanged."""
    return quat_mul(q_joint, Q_JOINT_TO_WRIST)


def protocol_wrist_to_webxr(q: ArrayLike) -> NDArray[np.float64]:
    """The inverse of :func:`webxr_wrist_to_protocol` (a pose message's wrist -> a joint-frame rotation)."""
    return quat_mul(q, quat_conj(Q_JOINT_TO_WRIST))


def unity_wrist_to_protocol(
    p_unity: ArrayLike, q_unity_wxyz: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unity XR Hands' wrist joint pose (Unity world, left-handed; its joint +z to the fingertips, +y out
    of the back of the hand; q as w, x, y, z) -> the protocol's wrist pose: the z mirror
    (:func:`from_unity`) gives the OpenXR joint pose, then :func:`webxr_wrist_to_protocol`."""
    p, q = from_unity(p_unity, q_unity_wxyz)
    return p, webxr_wrist_to_protocol(q)
