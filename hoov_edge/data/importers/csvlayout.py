"""The documented CSV layout (``hoov-edge import csv DIR``) and a streaming CSV reader.

A recording is a folder with up to four comma-separated files, each with a header row naming its
columns (any order; further columns are ignored, whatever they hold) and its **own timestamps** ``t``:

==========  ==================================================  ===========================================
file        columns                                             notes
==========  ==================================================  ===========================================
imu.csv     t, ax, ay, az, gx, gy, gz                           required; specific force, rate, sensor frame
gt.csv      t, px, py, pz, qw, qx, qy, qz [, movement]          ground-truth pose; empty/NaN = not seen
head.csv    t, px, py, pz, qw, qx, qy, qz                       headset head pose (OpenXR view: -z forward)
hand.csv    t, tracked, px, py, pz, qw, qx, qy, qz              headset wrist pose, tracked 0/1
==========  ==================================================  ===========================================

Units: time ``--time-unit`` (s, ms, us, ns), acc ``--acc-unit`` (m/s2, g), gyro ``--gyro-unit``
(rad/s, deg/s), positions ``--length-unit`` (m, cm, mm), world frame ``--world`` (yup, zup).

The reader streams: it parses ``block_rows`` lines at a time (a fast C parse of the whole block, falling
back to line by line when the block has a malformed line or a non-numeric extra column), so memory stays
bounded whatever the file size. A line with the wrong number of fields or a non-number in a wanted
column is skipped and counted (``bad_lines``, reported per stream); a missing column is an error before
anything is written. Damage (a NUL byte, bytes that are not UTF-8, a line longer than
:attr:`CsvStream.max_line`) ends the stream after the rows before it with
:class:`~hoov_edge.data.importers.core.InputDamaged`: the import stops there.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hoov_edge.data.importers import frames as fr
from hoov_edge.data.importers.core import Block, ImportFailed, InputDamaged

COLUMNS: dict[str, tuple[str, ...]] = {
    "imu": ("t", "ax", "ay", "az", "gx", "gy", "gz"),
    "gt": ("t", "px", "py", "pz", "qw", "qx", "qy", "qz"),
    "head": ("t", "px", "py", "pz", "qw", "qx", "qy", "qz"),
    "hand": ("t", "tracked", "px", "py", "pz", "qw", "qx", "qy", "qz"),
}
OPTIONAL: dict[str, tuple[str, ...]] = {"gt": ("movement",)}
HEADER_MAX = 1 << 20  # bytes: the longest header line read


class CsvStream:
    """Blocks ``(t, values)`` of one CSV file, in the order of ``columns`` (+ optional ones present).

    Read as bytes, at most :attr:`max_line` bytes per line (``max(4096, 64 * columns)``): a longer line, a
    NUL byte or bytes that are not UTF-8 are **damage**: the rows before it come out, then the next block
    raises :class:`~hoov_edge.data.importers.core.InputDamaged` naming the line and byte offset."""

    def __init__(
        self,
        path: str | Path,
        columns: Sequence[str],
        optional: Sequence[str] = (),
        block_rows: int = 1 << 16,
        delimiter: str = ",",
        header_lines: int = 0,
    ) -> None:
        self.path = Path(path)
        self.block_rows = int(block_rows)
        self.delimiter = delimiter
        self.bad_lines = 0
        self.lines = 0
        self._f = open(self.path, "rb")  # closed by blocks() (or here on a bad header)
        self._pos = 0
        for _ in range(header_lines):
            self._pos += len(self._f.readline(HEADER_MAX))
        raw = self._f.readline(HEADER_MAX)
        self._pos += len(raw)
        self._line0 = header_lines + 1  # lines before the first data line
        header = raw.decode("utf-8", errors="replace").lstrip("\ufeff")
        names = [h.strip().strip('"').lower() for h in header.strip().split(delimiter)]
        missing = [c for c in columns if c not in names]
        if missing:
            self._f.close()
            raise ImportFailed(
                f"{self.path.name}: missing column(s) {', '.join(missing)} (header has: {', '.join(names)})"
            )
        want = list(columns) + [c for c in optional if c in names]
        self.columns = tuple(want)
        self.index = np.array([names.index(c) for c in want])
        self.width = len(names)
        self.max_line = max(4096, 64 * self.width)
        self.damage: str | None = None

    def _parse_lines(self, lines: list[str]) -> NDArray[np.float64]:
        """Line by line (a block with a malformed line): only the wanted columns are converted, so other
        columns may hold anything; an empty cell is NaN."""
        d, w = self.delimiter, self.width
        good = [ln for ln in lines if ln.count(d) == w - 1]
        self.bad_lines += sum(1 for ln in lines if ln.count(d) != w - 1 and ln.strip())
        if not good:
            return np.zeros((0, len(self.index)))
        try:  # fast (C) when only unwanted columns are not numbers
            return np.loadtxt(good, delimiter=d, usecols=self.index.tolist(), ndmin=2, dtype=np.float64)
        except ValueError:
            pass
        idx = self.index.tolist()
        rows = []
        for line in good:
            parts = line.split(d)
            try:
                rows.append([float(parts[i]) if parts[i].strip() else np.nan for i in idx])
            except ValueError:
                self.bad_lines += 1
        return np.asarray(rows, np.float64).reshape(-1, len(idx))

    def _parse(self, text: str, raw: list[bytes]) -> NDArray[np.float64]:
        n = len(raw)
        if text.count(self.delimiter) == n * (self.width - 1) and text.count("\n") >= n - 1:
            with warnings.catch_warnings():
                warnings.simplefilter("error", DeprecationWarning)
                try:
                    flat = np.fromstring(text.replace("\n", self.delimiter), sep=self.delimiter)
                except (ValueError, DeprecationWarning):
                    flat = None
            if flat is not None and flat.size == n * self.width:
                return flat.reshape(n, self.width)[:, self.index]
        # a malformed line or a non-number somewhere
        return self._parse_lines([r.decode("utf-8") for r in raw])

    def _read(self) -> tuple[str, list[bytes]]:
        """The next up to ``block_rows`` lines (decoded text, raw lines); stops before damage, which it
        describes in :attr:`damage`."""
        raw: list[bytes] = []
        readline, cap = self._f.readline, self.max_line
        for _ in range(self.block_rows):
            line = readline(cap + 1)
            if not line:
                break
            if len(line) > cap:
                self.damage = ("NUL bytes in " if b"\x00" in line else "") + f"a line longer than {cap} bytes"
                break
            raw.append(line)
        data = b"".join(raw)
        bad = data.find(b"\x00")
        what = "NUL bytes"
        try:
            text = data.decode("utf-8") if bad < 0 else ""
        except UnicodeDecodeError as exc:
            bad, what = exc.start, "bytes that are not UTF-8"
        if bad >= 0:
            k = int(np.searchsorted(np.cumsum([len(r) for r in raw]), bad, side="right"))
            raw, self.damage = raw[:k], what
            data = b"".join(raw)
            text = data.decode("utf-8")
        if self.damage is not None:
            line_no = self._line0 + self.lines + len(raw) + 1
            self.damage = (
                f"{self.path.name}: line {line_no} (byte {self._pos + len(data)}): {self.damage} "
                "(damaged input)"
            )
        self._pos += len(data)
        self.lines += len(raw)
        return text, raw

    def blocks(self) -> Iterator[NDArray[np.float64]]:
        try:
            while self.damage is None:
                text, raw = self._read()
                if raw:
                    yield self._parse(text, raw)
                elif self.damage is None:
                    return
            raise InputDamaged(self.damage)
        finally:
            self._f.close()


class CsvBlocks(Iterator[Block]):
    """The stream of one CSV file (an iterator of blocks) that also shows its reader's ``bad_lines``."""

    def __init__(self, cs: CsvStream, blocks: Iterator[Block]) -> None:
        self.reader = cs
        self._it = blocks

    def __iter__(self) -> CsvBlocks:
        return self

    def __next__(self) -> Block:
        return next(self._it)

    @property
    def bad_lines(self) -> int:
        return self.reader.bad_lines


def _blocks(cs: CsvStream, t_scale: float, scales: NDArray[np.float64] | None) -> Iterator[Block]:
    for a in cs.blocks():
        v = a[:, 1:]
        if scales is not None:
            v = v * scales
        yield a[:, 0] * t_scale, v


def _stream(cs: CsvStream, t_scale: float, scales: NDArray[np.float64] | None) -> CsvBlocks:
    return CsvBlocks(cs, _blocks(cs, t_scale, scales))


def csv_streams(
    folder: str | Path,
    *,
    time_unit: str = "s",
    acc_unit: str = "m/s2",
    gyro_unit: str = "rad/s",
    block_rows: int = 1 << 16,
) -> tuple[dict[str, Iterator[Block]], dict[str, CsvStream]]:
    """The streams of a recording folder in the documented layout (and the readers, for their counts)."""
    d = Path(folder)
    if not d.is_dir():
        raise ImportFailed(
            f"{d}: not a folder (the csv layout is a folder with imu.csv [gt.csv head.csv hand.csv])"
        )
    if not (d / "imu.csv").is_file():
        raise ImportFailed(f"{d}: no imu.csv")
    ts = fr.unit(fr.TIME_UNITS, time_unit, "time")
    sa = fr.unit(fr.ACC_UNITS, acc_unit, "acceleration")
    sg = fr.unit(fr.GYRO_UNITS, gyro_unit, "angular rate")
    readers: dict[str, CsvStream] = {}
    streams: dict[str, Iterator[Block]] = {}
    for name in ("imu", "gt", "head", "hand"):
        p = d / f"{name}.csv"
        if not p.is_file():
            continue
        readers[name] = CsvStream(p, COLUMNS[name], OPTIONAL.get(name, ()), block_rows)
    for name, cs in readers.items():
        scales = np.array([sa] * 3 + [sg] * 3) if name == "imu" else None
        streams[name] = _stream(cs, ts, scales)
    return streams, readers
