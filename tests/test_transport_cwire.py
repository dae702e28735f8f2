"""The compiled serial decoder (``hoov_edge.transport._cwire``) against the Python decoder.

``SerialFrameDecoder(native=True)`` hands intact IMU_BATCH frames to C and everything else back to the
Python codec; the two must give the same messages, counters and last error on any byte stream, however
it is cut into reads.
"""

from __future__ import annotations

import itertools
import json
import struct
import types
from pathlib import Path

import numpy as np
import pytest
from helpers import check_extension_source, python_output

from hoov_edge.transport import codec
from hoov_edge.transport.codec import (
    MAX_ENCODED,
    ImuBatch,
    Ping,
    SerialFrameDecoder,
    encode,
    frame_payload,
    frame_serial,
)

MOD = codec.native_decoder()


def test_compiled_decoder_is_built_and_in_use() -> None:
    """CI builds the extension (`pip install -e .` with build-essential): it must be in use there."""
    assert MOD is not None, codec.native_decoder_status()
    assert codec.native_decoder_status() == "compiled decoder in use (self-check passed)"
    assert SerialFrameDecoder().native and not SerialFrameDecoder(native=False).native


ROOT = Path(__file__).resolve().parents[1]
VECTORS = json.loads((ROOT / "firmware" / "protocol" / "vectors.json").read_text())
# every message of the shared test vectors, framed (HELLO, STATUS, ACK, the commands, IMU batches)
VECTOR_FRAMES = [frame_payload(bytes.fromhex(m["payload_hex"])) for m in VECTORS["messages"]]


def _random_frames(rng: np.random.Generator, count: int) -> list[bytes]:
    """Serial bytes: good frames of every type and size, and damage of every kind the link can do."""
    out: list[bytes] = []
    good: list[bytes] = []
    for _ in range(count):
        r = rng.random()
        if r < 0.55:
            n = int(rng.integers(1, 9))
            smp = rng.integers(-32768, 32768, (n, 6)).astype(np.int16)
            smp[rng.random((n, 6)) < 0.15] = 0  # zero bytes in the payload: COBS blocks of all lengths
            b = ImuBatch(
                int(rng.integers(0, 32)), int(rng.integers(0, 2**16)), int(rng.integers(0, 2**32)),
                int(rng.integers(0, 2**32)), int(rng.integers(1, 2**32)), smp,
            )  # fmt: skip
            f = frame_serial(b)
            good.append(f)
            out.append(f)
        elif r < 0.72:
            out.append(VECTOR_FRAMES[int(rng.integers(0, len(VECTOR_FRAMES)))])
        elif good and r < 0.80:  # a copy of a good frame with a byte flipped / cut / lengthened
            f = bytearray(good[int(rng.integers(0, len(good)))])
            k = int(rng.integers(0, len(f) - 1))
            how = rng.integers(0, 3)
            if how == 0:
                f[k] ^= 1 << int(rng.integers(0, 8))
                out.append(bytes(f))
            elif how == 1:
                out.append(bytes(f[:k]) + b"\x00")
            else:
                out.append(
                    bytes(f[:-1]) + bytes(rng.integers(1, 256, int(rng.integers(1, 20)), np.uint8)) + b"\x00"
                )
        elif r < 0.86:  # IMU payloads whose fields are wrong, with a valid CRC
            n = int(rng.integers(0, 10))
            head = struct.pack(ImuBatch.HEADER, 2, 0, 1, 2, 3, int(rng.integers(0, 2)), n)
            extra = int(rng.integers(-12, 13)) if rng.random() < 0.5 else 0
            body = bytes(rng.integers(0, 256, max(0, 12 * n + extra), np.uint8))
            out.append(frame_payload((head + body)[: codec.MAX_PAYLOAD]))
        elif r < 0.92:
            out.append(bytes(rng.integers(0, 256, int(rng.integers(1, 40)), np.uint8)))  # garbage
        elif r < 0.96:
            out.append(
                bytes(rng.integers(1, 256, int(rng.integers(MAX_ENCODED - 2, 3 * MAX_ENCODED)), np.uint8))
            )
        else:
            out.append(b"\x00" * int(rng.integers(1, 4)))  # idle delimiters
    return out


def _feed_both(stream: bytes, cuts: list[int]) -> tuple[SerialFrameDecoder, SerialFrameDecoder, list, list]:
    py, cc = SerialFrameDecoder(native=False), SerialFrameDecoder(native=True)
    assert cc.native
    got_py: list[codec.Message] = []
    got_cc: list[codec.Message] = []
    for a, b in itertools.pairwise(cuts):
        got_py += py.feed(stream[a:b])
        got_cc += cc.feed(memoryview(stream)[a:b] if a % 2 else stream[a:b])  # any bytes-like
        assert cc._c.pending == len(py._buf)
        assert str(cc.last_error) == str(py.last_error)
    return py, cc, got_py, got_cc


@pytest.mark.skipif(MOD is None, reason="compiled decoder not built")
@pytest.mark.parametrize("seed", range(12))
def test_compiled_decoder_equals_python_on_random_streams(seed: int) -> None:
    rng = np.random.default_rng(seed)
    stream = b"".join(_random_frames(rng, 300))
    cuts = sorted({0, len(stream), *rng.integers(0, len(stream), int(rng.integers(1, 400))).tolist()})
    py, cc, got_py, got_cc = _feed_both(stream, cuts)
    assert len(got_cc) == len(got_py) > 50
    for x, y in zip(got_cc, got_py, strict=True):
        assert type(x) is type(y) and x == y
        if isinstance(x, ImuBatch):
            assert x.samples.dtype == np.int16 and x.samples.shape == (x.n, 6)
            assert not x.samples.flags.writeable and x.samples.flags.c_contiguous
    assert cc.stats == py.stats
    # the streams reach every outcome: good frames, and each reason a frame is dropped
    stats = py.stats.as_dict()
    for reason in ("frames_ok", "crc", "cobs", "length", "value", "oversized"):
        assert stats[reason] > 0, (reason, stats)


@pytest.mark.skipif(MOD is None, reason="compiled decoder not built")
def test_compiled_decoder_bytewise_and_reset() -> None:
    rng = np.random.default_rng(99)
    stream = b"".join(_random_frames(rng, 60))
    py, cc, got_py, got_cc = _feed_both(stream, list(range(len(stream) + 1)))
    assert got_cc == got_py and cc.stats == py.stats
    # reset drops a partial frame on both
    f = frame_serial(ImuBatch(0, 1, 2, 3, 4, np.ones((3, 6), np.int16)))
    for dec in (py, cc):
        assert dec.feed(f[:10]) == []
        dec.reset()
        assert dec.feed(f[10:]) == []  # the rest alone is no frame
        assert dec.feed(f) == [ImuBatch(0, 1, 2, 3, 4, np.ones((3, 6), np.int16))]
    assert cc.stats == py.stats


@pytest.mark.skipif(MOD is None, reason="compiled decoder not built")
@pytest.mark.parametrize("seed", range(4))
def test_payload_decoder_equals_decode_on_random_payloads(seed: int) -> None:
    """BLE notifications are unframed payloads: ``payload_decoder()`` gives what ``decode`` gives."""
    rng = np.random.default_rng(100 + seed)
    payloads = [bytes.fromhex(m["payload_hex"]) for m in VECTORS["messages"]]
    for _ in range(400):
        n = int(rng.integers(0, 10))
        head = struct.pack(ImuBatch.HEADER, 2, int(rng.integers(0, 256)), int(rng.integers(0, 2**16)),
                           int(rng.integers(0, 2**32)), int(rng.integers(0, 2**32)),
                           int(rng.integers(0, 2**32)) if rng.random() < 0.8 else 0, n)  # fmt: skip
        body = bytes(
            rng.integers(0, 256, max(0, 12 * n + int(rng.integers(-13, 14)) * (rng.random() < 0.3)), np.uint8)
        )
        p = (
            (head + body)[: int(rng.integers(0, len(head) + len(body) + 1))]
            if rng.random() < 0.1
            else head + body
        )
        payloads.append(p)
    fast, slow = codec.payload_decoder(), codec.payload_decoder(native=False)
    assert fast is not slow and slow is codec.decode
    kinds = set()
    for p in payloads:
        for data in (p, bytearray(p), memoryview(p)):
            try:
                want: object = slow(bytes(data))
            except codec.ProtocolError as err:
                want = ("error", err.reason, str(err))
            try:
                got: object = fast(data)
            except codec.ProtocolError as err:
                got = ("error", err.reason, str(err))
            assert type(got) is type(want) and got == want, p.hex()
        kinds.add(type(want).__name__ if not isinstance(want, tuple) else want[1])
    assert {"ImuBatch", "length", "value"} <= kinds


def test_self_check_catches_a_decoder_that_differs() -> None:
    real = MOD if MOD is not None else pytest.skip("compiled decoder not built")

    class OffByOne:
        def __init__(self) -> None:
            self._d = real.Decoder()

        def feed(self, data: bytes) -> list:
            return [(it[0], it[1] ^ 1, *it[2:]) if isinstance(it, tuple) else it for it in self._d.feed(data)]

        def reset(self) -> None:
            self._d.reset()

    fake = types.SimpleNamespace(**{k: getattr(real, k) for k in dir(real) if k.isupper()}, Decoder=OffByOne)
    assert codec._decoder_self_check(real) == ""
    assert codec._decoder_self_check(fake) == "messages differ"
    bad = types.SimpleNamespace(**{**vars(fake), "MAX_ENCODED": MAX_ENCODED + 1, "Decoder": real.Decoder})
    assert "MAX_ENCODED" in codec._decoder_self_check(bad)


def test_disabled_by_environment_decodes_in_python() -> None:
    code = (
        "from hoov_edge.transport import codec; d = codec.SerialFrameDecoder();"
        "f = codec.frame_serial(codec.Ping(id=2, flags=0));"
        "print(codec.native_decoder_status(), d.native, d.feed(f))"
    )
    out = python_output(code, HOOV_EDGE_NATIVE="0")
    assert out == "disabled by HOOV_EDGE_NATIVE=0 False [Ping(id=2, flags=0)]"


def test_bad_arguments_raise_clear_errors() -> None:
    if MOD is None:
        pytest.skip("compiled decoder not built")
    with pytest.raises(TypeError):
        MOD.Decoder(1)
    with pytest.raises(TypeError):
        MOD.Decoder().feed("text")
    assert MOD.crc16(b"123456789") == 0x29B1 == codec.crc16(b"123456789")
    assert MOD.Decoder().feed(encode(Ping(id=1, flags=0)) + b"\x00") != []  # unframed: returned raw


def test_decoder_source_builds_warning_free_and_cppcheck_clean(tmp_path: Path) -> None:
    check_extension_source(
        Path(codec.__file__).with_name("_cwire.c"), tmp_path, [ROOT / "firmware" / "core" / "include"]
    )
