"""Optical motion capture exports -> the ground-truth stream (the IMU comes from an ``imu.csv``).

* **Motive CSV** (OptiTrack, format 1.2x rigid-body export, quaternion rotation): the first line holds
  ``key,value`` pairs (``Rotation Type``, ``Length Units``, ``Export Frame Rate``...); the rows above the
  ``Frame,Time (Seconds),...`` row carry per column the type (``Rigid Body``), the name, and the kind
  (``Rotation`` X Y Z W / ``Position`` X Y Z). The rigid body ``--rigid-body NAME`` is read; an empty
  cell (occluded) is "not seen". Motive exports y up by default (``--world yup``).
* **C3D** (marker trajectories; our own reader of the C3D.org format: Intel byte order, integer or
  float data): the wrist pose comes from three markers on one rigid cluster ``--markers O,X,P``:
  origin ``O``, x axis towards ``X``, z = x cross (P - O), y = z cross x. A marker with a negative
  residual (or exactly at 0,0,0) is "not seen". Units from ``POINT:UNITS`` (mm by default); C3D files
  are usually z up (``--world zup``).
"""

from __future__ import annotations

import struct
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as g
from hoov_edge.data.importers.core import Block, ImportFailed, InputDamaged
from hoov_edge.data.importers.csvlayout import CsvBlocks, CsvStream

MOTIVE_UNITS = {"meters": "m", "millimeters": "mm", "centimeters": "cm"}


# ----------------------------------------------------------------------------------------------- Motive
def motive_stream(
    path: str | Path, rigid_body: str, block_rows: int = 1 << 16
) -> tuple[Iterator[Block], dict[str, object]]:
    p = Path(path)
    with open(p, encoding="utf-8", errors="replace") as f:
        head: list[list[str]] = []
        for _ in range(64):
            line = f.readline()
            if not line:
                break
            head.append([c.strip() for c in line.rstrip("\r\n").split(",")])
            if head[-1] and head[-1][0].lower() == "frame":
                break
    if not head or not head[-1] or head[-1][0].lower() != "frame":
        raise ImportFailed(f"{p.name}: no 'Frame,Time (Seconds),...' header row: not a Motive CSV export")
    info = {head[0][i]: head[0][i + 1] for i in range(0, len(head[0]) - 1, 2)}
    if info.get("Rotation Type", "Quaternion").lower() != "quaternion":
        raise ImportFailed(f"{p.name}: rotation type {info.get('Rotation Type')!r}; export with Quaternion")
    unit = MOTIVE_UNITS.get(info.get("Length Units", "Meters").lower())
    if unit is None:
        raise ImportFailed(f"{p.name}: unknown length units {info.get('Length Units')!r}")
    axes = head[-1]
    kind = head[-2] if len(head) >= 2 else []
    names = next((r for r in head[1:-1] if len(r) > 1 and r[1].lower() == "name"), None)
    types = next((r for r in head[1:-1] if len(r) > 1 and r[1].lower() == "type"), None)
    if names is None:
        raise ImportFailed(f"{p.name}: no 'Name' header row")
    bodies = sorted({names[i] for i in range(2, len(names)) if (types is None or types[i] == "Rigid Body")})
    want: dict[tuple[str, str], int] = {}
    for i in range(2, len(axes)):
        if i < len(names) and names[i] == rigid_body and (types is None or types[i] == "Rigid Body"):
            k = kind[i] if i < len(kind) else ""
            if k in ("Rotation", "Position"):
                want.setdefault((k, axes[i]), i)
    order = [("Position", "X"), ("Position", "Y"), ("Position", "Z"), ("Rotation", "W"), ("Rotation", "X")]
    order += [("Rotation", "Y"), ("Rotation", "Z")]
    missing = [f"{k} {a}" for k, a in order if (k, a) not in want]
    if missing:
        raise ImportFailed(
            f"{p.name}: rigid body {rigid_body!r}: missing {', '.join(missing)} "
            f"(rigid bodies: {', '.join(bodies)})"
        )
    cs = CsvStream(p, ("frame",), block_rows=block_rows, header_lines=len(head) - 1)
    cs.index = np.array([1] + [want[o] for o in order])
    cs.columns = ("t", "px", "py", "pz", "qw", "qx", "qy", "qz")

    def blocks() -> Iterator[Block]:
        for a in cs.blocks():
            yield a[:, 0], a[:, 1:]

    meta: dict[str, object] = {
        "format": "motive-csv",
        "file": p.name,
        "rigid_body": rigid_body,
        "length_unit": unit,
        "header": info,
    }
    return CsvBlocks(cs, blocks()), meta  # CsvBlocks: the reader's bad_lines reach the report


# -------------------------------------------------------------------------------------------------- C3D
class C3dFile:
    """Header and parameters of a C3D file; :meth:`frames` streams the 3D points."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        with open(self.path, "rb") as f:
            hdr = f.read(512)
            if len(hdr) < 512 or hdr[1] != 0x50:
                raise ImportFailed(f"{self.path.name}: not a C3D file (header key byte is not 0x50)")
            w = struct.unpack("<12H", hdr[:24])
            self.param_block = hdr[0]
            self.n_points = w[1]
            self.analog_per_frame = w[2]
            self.first, self.last = w[3], w[4]
            self.scale = struct.unpack("<f", hdr[12:16])[0]
            self.data_block = w[8]
            self.rate = struct.unpack("<f", hdr[20:24])[0]
            f.seek((self.param_block - 1) * 512)
            ph = f.read(4)
            if len(ph) < 4:
                raise ImportFailed(f"{self.path.name}: parameter section missing")
            if ph[3] != 84:
                raise ImportFailed(
                    f"{self.path.name}: processor type {ph[3]} (only Intel, 84, is read; not DEC/MIPS)"
                )
            body = f.read(max(ph[2], 1) * 512 - 4)
        self.params = _c3d_params(body)
        self.labels = [s.strip() for s in self.params.get(("POINT", "LABELS"), [])]
        units = self.params.get(("POINT", "UNITS"), ["mm"])
        self.units = (units[0] if isinstance(units, list) and units else str(units)).strip() or "mm"
        if not (self.rate > 0):
            raise ImportFailed(f"{self.path.name}: frame rate {self.rate} in the header")

    def frames(self, block_frames: int = 4096) -> Iterator[tuple[NDArray[np.float64], NDArray[np.float64]]]:
        """Blocks of (t (n,), points (n, n_points, 4) = x y z residual); residual < 0 = invalid."""
        is_float = self.scale < 0
        itemsize = 4 if is_float else 2
        per_frame = (4 * self.n_points + self.analog_per_frame) * itemsize
        n = self.last - self.first + 1
        dt = np.dtype("<f4" if is_float else "<i2")
        with open(self.path, "rb") as f:
            f.seek((self.data_block - 1) * 512)
            i = 0
            while i < n:
                k = min(block_frames, n - i)
                raw = f.read(k * per_frame)
                k = len(raw) // per_frame
                if k == 0:
                    if i < n:
                        raise InputDamaged(
                            f"{self.path.name}: data end after {i} of {n} frames (file cut short)"
                        )
                    return
                a = np.frombuffer(raw[: k * per_frame], dt).reshape(k, -1)[:, : 4 * self.n_points]
                pts = a.reshape(k, self.n_points, 4).astype(np.float64)
                if not is_float:
                    pts[..., :3] *= abs(self.scale)
                t = (self.first - 1 + i + np.arange(k)) / self.rate
                yield t, pts
                i += k


def _c3d_params(body: bytes) -> dict[tuple[str, str], Any]:
    groups: dict[int, str] = {}
    out: dict[tuple[str, str], Any] = {}
    pos = 0
    while pos + 2 <= len(body):
        nchar, gid = struct.unpack_from("<bb", body, pos)
        if nchar == 0:
            break
        nchar = abs(nchar)
        name = body[pos + 2 : pos + 2 + nchar].decode("ascii", "replace").upper()
        p = pos + 2 + nchar
        (nxt,) = struct.unpack_from("<h", body, p)
        if gid < 0:
            groups[-gid] = name
        else:
            dtype, nd = struct.unpack_from("<bb", body, p + 2)
            dims = list(body[p + 4 : p + 4 + nd])
            d0 = p + 4 + nd
            count = int(np.prod(dims)) if dims else 1
            size = abs(dtype)
            raw = body[d0 : d0 + count * size]
            val: Any
            if dtype == -1:
                if len(dims) >= 2:
                    w = dims[0]
                    val = [raw[i * w : (i + 1) * w].decode("ascii", "replace") for i in range(count // w)]
                else:
                    val = [raw.decode("ascii", "replace")]
            else:
                code = {1: "<u1", 2: "<i2", 4: "<f4"}.get(dtype)
                val = np.frombuffer(raw, code).tolist() if code else None
            out[(groups.get(gid, str(gid)), name)] = val
        if nxt == 0:
            break
        pos = p + nxt
    return out


def c3d_stream(
    path: str | Path, markers: tuple[str, str, str], block_frames: int = 4096
) -> tuple[Iterator[Block], dict[str, object]]:
    c = C3dFile(path)
    idx = []
    for m in markers:
        if m not in c.labels:
            raise ImportFailed(f"{c.path.name}: no marker {m!r} (markers: {', '.join(c.labels)})")
        idx.append(c.labels.index(m))
    unit = {"mm": "mm", "m": "m", "cm": "cm"}.get(c.units.lower())
    if unit is None:
        raise ImportFailed(f"{c.path.name}: POINT:UNITS {c.units!r} is not mm, cm or m")

    def blocks() -> Iterator[Block]:
        for t, pts in c.frames(block_frames):
            o, x, pl = (pts[:, i, :3] for i in idx)
            bad = np.zeros(len(t), bool)
            for i in idx:
                bad |= (pts[:, i, 3] < 0) | np.all(pts[:, i, :3] == 0, axis=1)
            ex = x - o
            ez = np.cross(ex, pl - o)
            ey = np.cross(ez, ex)
            with np.errstate(invalid="ignore", divide="ignore"):
                m = np.stack([v / np.linalg.norm(v, axis=1, keepdims=True) for v in (ex, ey, ez)], axis=2)
            bad |= ~np.all(np.isfinite(m.reshape(len(t), -1)), axis=1)
            q = np.full((len(t), 4), np.nan)
            if (~bad).any():
                q[~bad] = g.matrix_to_quat(m[~bad])
            p = np.where(bad[:, None], np.nan, o)
            yield t, np.concatenate([p, q], axis=1)

    meta = {
        "format": "c3d",
        "file": c.path.name,
        "markers": list(markers),
        "rate_hz": c.rate,
        "length_unit": unit,
    }
    return blocks(), meta
