#!/usr/bin/env python3
"""Render firmware/protocol/vectors.json as a C header for the core's test suite.

Usage: vectors_to_c.py vectors.json out.h. The JSON stays the single source of truth; CMake runs
this at build time, so the C tests always see the same vectors as the Python tests.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

TYPES = {
    "hello": "HOOV_MSG_HELLO",
    "imu_batch": "HOOV_MSG_IMU_BATCH",
    "status": "HOOV_MSG_STATUS",
    "ack": "HOOV_MSG_ACK",
    "haptic": "HOOV_MSG_HAPTIC",
    "config": "HOOV_MSG_CONFIG",
    "ping": "HOOV_MSG_PING",
}
UNION = {"imu_batch": "imu"}
TYPE_BYTES = {"hello": 1, "imu_batch": 2, "status": 3, "ack": 4, "haptic": 0x81, "config": 0x82, "ping": 0x83}
STATS = ("frames_ok", "crc", "cobs", "length", "unknown_type", "value", "version", "oversized")


def arr(name: str, data: bytes) -> str:
    body = ", ".join(f"0x{b:02x}" for b in data) if data else "0"
    return f"static const uint8_t {name}[] = {{{body}}};\n"


def c_int(v: int) -> str:
    if v < 0:
        return f"({v})"
    return f"{v}u" if v <= 0xFFFFFFFF else f"{v}ull"


def msg_init(kind: str, fields: dict[str, Any]) -> str:
    member = UNION.get(kind, kind)
    parts = []
    for key, val in fields.items():
        if key == "samples":
            rows = ", ".join("{" + ", ".join(str(x) for x in row) + "}" for row in val)
            parts.append(f".n = {len(val)}u")
            parts.append(f".samples = {{{rows}}}")
        else:
            parts.append(f".{key} = {c_int(val)}")
    return f"{{.type = {TYPES[kind]}, .u.{member} = {{{', '.join(parts)}}}}}"


def main() -> int:
    src, dst = Path(sys.argv[1]), Path(sys.argv[2])
    v = json.loads(src.read_text())
    out = [
        f"/* Generated from {src.name} by vectors_to_c.py; do not edit. */\n",
        "#ifndef HOOV_VECTORS_H\n#define HOOV_VECTORS_H\n#include <stddef.h>\n#include <stdint.h>\n",
        '#include "hoov/protocol.h"\n\n',
    ]
    out.append("typedef struct { const uint8_t *data; size_t len; uint16_t crc; } crc_vec_t;\n")
    crc_rows = []
    for i, c in enumerate(v["crc16"]):
        data = c["ascii"].encode() if "ascii" in c else bytes.fromhex(c["hex"])
        out.append(arr(f"crc_d{i}", data))
        crc_rows.append(f"{{crc_d{i}, {len(data)}u, 0x{c['crc']:04x}u}}")
    out.append(f"static const crc_vec_t CRC_VECS[] = {{{', '.join(crc_rows)}}};\n\n")

    out.append(
        "typedef struct { const uint8_t *dec; size_t dec_len; const uint8_t *enc; size_t enc_len; }"
        " cobs_vec_t;\n"
    )
    rows = []
    for i, c in enumerate(v["cobs"]):
        d, e = bytes.fromhex(c["decoded_hex"]), bytes.fromhex(c["encoded_hex"])
        out.append(arr(f"cobs_d{i}", d) + arr(f"cobs_e{i}", e))
        rows.append(f"{{cobs_d{i}, {len(d)}u, cobs_e{i}, {len(e)}u}}")
    out.append(f"static const cobs_vec_t COBS_VECS[] = {{{', '.join(rows)}}};\n\n")

    out.append(
        "typedef struct { const char *name; const uint8_t *payload; size_t payload_len;\n"
        "  const uint8_t *framed; size_t framed_len; hoov_msg_t msg; } msg_vec_t;\n"
    )
    rows = []
    for i, m in enumerate(v["messages"]):
        p, f = bytes.fromhex(m["payload_hex"]), bytes.fromhex(m["framed_hex"])
        out.append(arr(f"msg_p{i}", p) + arr(f"msg_f{i}", f))
        rows.append(
            f'{{"{m["name"]}", msg_p{i}, {len(p)}u, msg_f{i}, {len(f)}u, {msg_init(m["kind"], m["fields"])}}}'
        )
    out.append("static const msg_vec_t MSG_VECS[] = {\n  " + ",\n  ".join(rows) + "\n};\n\n")

    out.append(
        "typedef struct { const char *name; const uint8_t *payload; size_t len; const char *reason; }"
        " bad_vec_t;\n"
    )
    rows = []
    for i, b in enumerate(v["invalid_payloads"]):
        p = bytes.fromhex(b["payload_hex"])
        out.append(arr(f"bad_p{i}", p))
        rows.append(f'{{"{b["name"]}", bad_p{i}, {len(p)}u, "{b["reason"]}"}}')
    out.append(f"static const bad_vec_t BAD_VECS[] = {{\n  {', '.join(rows)}\n}};\n\n")

    out.append(
        "typedef struct { const char *name; const uint8_t *data; size_t len; const uint8_t *types;\n"
        "  size_t n_types; hoov_rx_stats_t stats; int any_error; } stream_vec_t;\n"
    )
    rows = []
    for i, s in enumerate(v["streams"]):
        d = bytes.fromhex(s["stream_hex"])
        types = bytes(TYPE_BYTES[t] for t in s["expect_types"])
        out.append(arr(f"st_d{i}", d) + arr(f"st_t{i}", types))
        stats = ", ".join(f".{k} = {s['expect_stats'].get(k, 0)}u" for k in STATS)
        rows.append(
            f'{{"{s["name"]}", st_d{i}, {len(d)}u, st_t{i}, {len(types)}u, {{{stats}}}, '
            f"{s.get('expect_stats_any_error', 0)}}}"
        )
    out.append("static const stream_vec_t STREAM_VECS[] = {\n  " + ",\n  ".join(rows) + "\n};\n")
    out.append("#define N_VECS(a) (sizeof(a) / sizeof((a)[0]))\n#endif\n")
    dst.write_text("".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
