"""The shipped checkpoints and their default CPU exports, found as package resources.

``hoov_edge/models/`` holds the training checkpoints (``<name>.safetensors``, with a model card
``<name>.md`` each) and, under ``onnx/<name>/cpu-int8/``, their ``cpu-int8`` exports made by
``hoov-edge export`` (init and step graphs, the RMT's segment graph, ``report.json``). The runtime needs
only the exports, so a runtime-only install (no torch, no onnx) runs the shipped networks.

A model is named by its checkpoint's stem (``hoov-reference``, ``hoov-rmt``); ``DEFAULT`` is the one the
runtime commands use when no ``--model`` is given.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path

DEFAULT = "hoov-reference"
DEFAULT_TARGET = "cpu-int8"
# the graphs a runtime export directory needs (the full graph is for evaluation and is not shipped)
RUNTIME_GRAPHS = ("init.onnx", "step.onnx")


def root() -> Path:
    """This package's folder (a real directory: the package is installed unzipped)."""
    return Path(str(resources.files(__name__)))


def names() -> list[str]:
    """The shipped checkpoints' names, sorted."""
    return sorted(p.stem for p in root().glob("*.safetensors"))


def checkpoint(name: str = DEFAULT) -> Path:
    """Path of a shipped checkpoint by name (``hoov-reference``) or file name."""
    stem = name.removesuffix(".safetensors")
    path = root() / f"{stem}.safetensors"
    if not path.is_file():
        raise FileNotFoundError(f"no shipped checkpoint {name!r}; shipped: {', '.join(names()) or 'none'}")
    return path


def resolve_checkpoint(spec: str | os.PathLike[str]) -> Path:
    """A ``--checkpoint`` argument -> checkpoint file: an existing file path as it is, else the name of a
    shipped checkpoint (``hoov-reference``, ``hoov-rmt``)."""
    p = Path(spec)
    if p.is_file():
        return p
    try:
        return checkpoint(str(spec))
    except FileNotFoundError:
        raise FileNotFoundError(
            f"checkpoint {str(spec)!r}: no such file and not a shipped checkpoint ({', '.join(names())})"
        ) from None


def export_dir(name: str = DEFAULT, target: str = DEFAULT_TARGET) -> Path:
    """The shipped export directory of a checkpoint for a target (only ``cpu-int8`` is shipped)."""
    path = root() / "onnx" / name.removesuffix(".safetensors") / target
    if not all((path / g).is_file() for g in RUNTIME_GRAPHS):
        shipped = sorted(
            str(p.parent.relative_to(root() / "onnx")) for p in root().glob("onnx/*/*/step.onnx")
        )
        raise FileNotFoundError(
            f"no shipped export {name}/{target}; shipped: {', '.join(shipped) or 'none'} "
            "(make one with: hoov-edge export --checkpoint CKPT --target TARGET --out DIR)"
        )
    return path


def resolve_model(spec: str | None) -> Path:
    """A runtime ``--model`` argument -> export directory: a directory path as it is, else the name of a
    shipped model (``hoov-reference``, ``hoov-rmt``, optionally ``NAME/TARGET``); None -> the default."""
    if spec is None:
        return export_dir()
    p = Path(spec)
    if p.is_dir():
        return p
    name, _, target = spec.partition("/")
    if name in names() and "/" not in target:
        return export_dir(name, target or DEFAULT_TARGET)
    raise FileNotFoundError(
        f"--model {spec!r}: not a directory and not a shipped model ({', '.join(names())})"
    )
