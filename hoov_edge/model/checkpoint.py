"""Checkpoint format: one ``.safetensors`` file, the JSON header in its metadata.

Layout (format version 1):

* tensors: the network's ``state_dict`` (parameters and the normalisation buffers ``x_mean, x_std,
  s_mean, s_std, y_mean, y_std``; constant tables such as the position table are rebuilt from the
  config and not stored), float32;
* ``__metadata__["hoov_edge"]``: a JSON object with ``format`` ("hoov-edge-checkpoint"),
  ``format_version`` (1), ``hoov_edge_version``, ``variant``, ``config`` (``HoovConfig.to_dict()``),
  ``feature_layout``, ``sample_rate`` (Hz), ``step_samples`` (8), ``normalisation`` (the six statistics
  as lists, equal to the tensors), ``provenance`` and ``scores`` (free JSON objects from training /
  evaluation), ``weights_sha256`` and ``created_utc``.

``weights_sha256`` is the SHA-256 over the tensors sorted by name, each contributing
``name NUL dtype NUL shape NUL`` and its little-endian bytes; it does not depend on the file layout.

Loading never executes pickled code (safetensors holds raw arrays; the header is JSON). Anything wrong
with a file raises one :class:`CheckpointError` that names the file and the problem.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import math
import os
import struct
from pathlib import Path
from typing import TYPE_CHECKING, Any

import torch
from torch import Tensor

from hoov_edge import __version__
from hoov_edge.model.config import STEP_SAMPLES, HoovConfig

if TYPE_CHECKING:
    from hoov_edge.model.layers import HoovBase

FORMAT_NAME = "hoov-edge-checkpoint"
FORMAT_VERSION = 1
METADATA_KEY = "hoov_edge"
_MAX_HEADER = 100 * 1024 * 1024


class CheckpointError(Exception):
    """A checkpoint file is missing, damaged, of the wrong kind or does not match its network."""


def weights_sha256(tensors: dict[str, Tensor]) -> str:
    """Canonical SHA-256 of a tensor dict (sorted by name; name, dtype, shape and raw bytes)."""
    h = hashlib.sha256()
    for name in sorted(tensors):
        t = tensors[name].detach().cpu().contiguous()
        h.update(name.encode("utf-8") + b"\0")
        h.update(str(t.dtype).removeprefix("torch.").encode() + b"\0")
        h.update(",".join(str(s) for s in t.shape).encode() + b"\0")
        h.update(t.reshape(-1).view(torch.uint8).numpy().tobytes())
    return h.hexdigest()


def _json_dumps(obj: object, what: str) -> str:
    try:
        return json.dumps(obj, sort_keys=True, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what} is not JSON-serialisable (finite numbers, str, list, dict): {exc}") from exc


def save_checkpoint(
    path: str | os.PathLike[str],
    net: HoovBase,
    *,
    provenance: dict[str, object],
    scores: dict[str, object],
) -> dict[str, object]:
    """Write ``net`` (a HoovReference / HoovRMT) to ``path`` (.safetensors); returns the header written."""
    from safetensors.torch import save_file

    cfg = getattr(net, "cfg", None)
    if not isinstance(cfg, HoovConfig):
        raise TypeError("save_checkpoint needs a HOOV network (with a HoovConfig .cfg)")
    if not isinstance(provenance, dict) or not isinstance(scores, dict):
        raise TypeError("provenance and scores must be dicts")
    tensors = {k: v.detach().cpu().contiguous().clone() for k, v in net.state_dict().items()}
    for name, t in tensors.items():
        if t.is_floating_point() and not torch.isfinite(t).all():
            raise ValueError(f"tensor {name} has non-finite values; refusing to save")
    header: dict[str, object] = {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "hoov_edge_version": __version__,
        "variant": cfg.variant,
        "config": cfg.to_dict(),
        "feature_layout": cfg.feature_layout,
        "sample_rate": cfg.sample_rate,
        "step_samples": STEP_SAMPLES,
        "normalisation": net.normalisation(),
        "provenance": provenance,
        "scores": scores,
        "weights_sha256": weights_sha256(tensors),
        "created_utc": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }
    text = _json_dumps(header, "checkpoint header (config / provenance / scores)")
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    save_file(tensors, str(tmp), metadata={"format": "pt", METADATA_KEY: text})
    os.replace(tmp, path)
    return header


def _read_safetensors_header(path: Path) -> dict[str, object]:
    """Parse the safetensors JSON header by hand (8-byte little-endian length + JSON), with checks."""
    try:
        size = path.stat().st_size
        with path.open("rb") as f:
            head = f.read(8)
            if len(head) < 8:
                raise CheckpointError(f"{path}: not a safetensors file (only {len(head)} bytes)")
            (n,) = struct.unpack("<Q", head)
            if n == 0 or n > _MAX_HEADER or 8 + n > size:
                raise CheckpointError(
                    f"{path}: not a safetensors file (header length {n} exceeds the file, {size} bytes)"
                )
            raw = f.read(n)
    except OSError as exc:
        raise CheckpointError(f"{path}: cannot read ({exc})") from exc
    try:
        header = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise CheckpointError(f"{path}: not a safetensors file (header is not JSON: {exc})") from exc
    if not isinstance(header, dict):
        raise CheckpointError(f"{path}: not a safetensors file (header is not a JSON object)")
    # Every tensor's data must lie inside the file.
    data_len = size - 8 - n
    for name, info in header.items():
        if name == "__metadata__":
            continue
        offs = info.get("data_offsets") if isinstance(info, dict) else None
        if not (isinstance(offs, list) and len(offs) == 2 and 0 <= offs[0] <= offs[1] <= data_len):
            raise CheckpointError(f"{path}: damaged file (tensor {name!r} lies outside the data, truncated?)")
    return header


def read_checkpoint_meta(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The checkpoint's JSON header (validated format and version), without loading any tensor."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"{path}: no such checkpoint file")
    header = _read_safetensors_header(path)
    md = header.get("__metadata__")
    if not isinstance(md, dict) or METADATA_KEY not in md:
        raise CheckpointError(
            f"{path}: a safetensors file but not a hoov-edge checkpoint (no {METADATA_KEY!r} metadata)"
        )
    try:
        meta = json.loads(md[METADATA_KEY])
    except (TypeError, json.JSONDecodeError) as exc:
        raise CheckpointError(f"{path}: checkpoint header JSON is corrupt ({exc})") from exc
    if not isinstance(meta, dict) or meta.get("format") != FORMAT_NAME:
        raise CheckpointError(f"{path}: not a hoov-edge checkpoint (format {meta.get('format')!r})")
    version = meta.get("format_version")
    if version != FORMAT_VERSION:
        raise CheckpointError(
            f"{path}: checkpoint format version {version!r} is not supported "
            f"(this build reads {FORMAT_VERSION})"
        )
    for key in ("config", "weights_sha256", "normalisation", "provenance", "scores"):
        if key not in meta:
            raise CheckpointError(f"{path}: checkpoint header lacks {key!r}")
    return meta


def load_checkpoint(path: str | os.PathLike[str]) -> tuple[torch.nn.Module, dict[str, object]]:
    """Load a checkpoint -> (network in eval mode, header dict). Raises CheckpointError on any problem."""
    from safetensors import SafetensorError
    from safetensors.torch import load_file

    from hoov_edge.model import build_network

    path = Path(path)
    meta = read_checkpoint_meta(path)
    try:
        cfg = HoovConfig.from_dict(meta["config"])
    except (ValueError, TypeError) as exc:
        raise CheckpointError(f"{path}: config in the header is invalid ({exc})") from exc
    if meta.get("variant", cfg.variant) != cfg.variant:
        raise CheckpointError(
            f"{path}: header variant {meta.get('variant')!r} != config variant {cfg.variant!r}"
        )
    try:
        tensors = load_file(str(path))
    except (SafetensorError, OSError, ValueError, RuntimeError) as exc:
        raise CheckpointError(f"{path}: damaged safetensors data ({exc})") from exc

    net = build_network(cfg)
    expected = net.state_dict()
    missing = sorted(set(expected) - set(tensors))
    extra = sorted(set(tensors) - set(expected))
    if missing or extra:
        raise CheckpointError(
            f"{path}: tensors do not match the {cfg.variant} network: missing {missing}, extra {extra}"
        )
    for name, ref in expected.items():
        t = tensors[name]
        if tuple(t.shape) != tuple(ref.shape) or t.dtype != ref.dtype:
            raise CheckpointError(
                f"{path}: tensor {name!r} is {tuple(t.shape)} {t.dtype}, "
                f"the network needs {tuple(ref.shape)} {ref.dtype}"
            )
    digest = weights_sha256(tensors)
    if digest != meta["weights_sha256"]:
        raise CheckpointError(
            f"{path}: weights sha256 mismatch (header {meta['weights_sha256']}, "
            f"tensors {digest}): damaged or altered"
        )
    for name, t in tensors.items():
        if t.is_floating_point() and not torch.isfinite(t).all():
            raise CheckpointError(f"{path}: tensor {name!r} has non-finite values")
    net.load_state_dict(tensors, strict=True)
    norm = meta["normalisation"]
    for name, values in net.normalisation().items():
        hv = norm.get(name) if isinstance(norm, dict) else None
        if (
            not isinstance(hv, list)
            or len(hv) != len(values)
            or any(
                not math.isclose(float(a), b, rel_tol=1e-6, abs_tol=1e-12)
                for a, b in zip(hv, values, strict=True)
            )
        ):
            raise CheckpointError(f"{path}: header normalisation {name!r} does not match the stored tensor")
    net.eval()
    return net, meta
