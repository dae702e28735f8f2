"""Train/val/test splits that keep users (bodies) apart.

A session's split is a pure function of its body id (``meta['body']['id']``, or ``meta['user']`` for
live recordings): a salted SHA-256 of the id mapped to [0, 1). All sessions of one body therefore land
in the same split, whatever other sessions exist, and adding sessions never moves old ones.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterable, Sequence
from pathlib import Path

SPLITS = ("train", "val", "test")
DEFAULT_FRACTIONS = (0.8, 0.1, 0.1)
SALT = "hoov-edge-split-v1"


def _unit(body_id: str | int, salt: str) -> float:
    h = hashlib.sha256(f"{salt}:{body_id}".encode()).digest()
    return int.from_bytes(h[:8], "big") / 2.0**64


def split_for_body(
    body_id: str | int, fractions: Sequence[float] = DEFAULT_FRACTIONS, salt: str = SALT
) -> str:
    """'train', 'val' or 'test' for a body id; ``fractions`` (3 non-negative numbers summing to 1)."""
    if len(fractions) != 3 or any(f < 0 for f in fractions) or abs(sum(fractions) - 1.0) > 1e-9:
        raise ValueError(f"fractions must be 3 non-negative numbers summing to 1, got {list(fractions)}")
    u = _unit(body_id, salt)
    if u < fractions[0]:
        return "train"
    if u < fractions[0] + fractions[1]:
        return "val"
    return "test"


def body_id_of(meta: dict[str, object]) -> str:
    """The id that decides the split: ``meta['body']['id']`` (simulation) or ``meta['user']``."""
    body = meta.get("body")
    if isinstance(body, dict) and "id" in body:
        return str(body["id"])
    if "user" in meta:
        return str(meta["user"])
    raise ValueError("session meta has neither body.id nor user; cannot assign a split")


def split_paths(
    paths: Iterable[str | os.PathLike[str]],
    fractions: Sequence[float] = DEFAULT_FRACTIONS,
    salt: str = SALT,
) -> dict[str, list[Path]]:
    """Group session files by split, reading only each file's metadata record."""
    from hoov_edge.data.session import read_meta

    out: dict[str, list[Path]] = {s: [] for s in SPLITS}
    for p in sorted(Path(x) for x in paths):
        out[split_for_body(body_id_of(read_meta(p)), fractions, salt)].append(p)
    return out
