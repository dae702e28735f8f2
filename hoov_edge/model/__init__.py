"""HOOV networks (reference and recurrent-memory), their streaming step functions and checkpoint I/O.

This is the training side and needs torch; runtime code must not import it. The names below are loaded
lazily (PEP 562) so that importing a submodule that needs no torch — ``hoov_edge.model.cli``, which the
``hoov-edge`` command line loads for every command — does not import torch.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from hoov_edge.model.config import MASK_VALUE, STEP_SAMPLES, VARIANTS, HoovConfig
    from hoov_edge.model.layers import HoovBase
    from hoov_edge.model.reference import HoovReference
    from hoov_edge.model.rmt import HoovRMT, rmt_from_reference

__all__ = [
    "MASK_VALUE",
    "STEP_SAMPLES",
    "VARIANTS",
    "HoovBase",
    "HoovConfig",
    "HoovRMT",
    "HoovReference",
    "build_network",
    "count_parameters",
    "rmt_from_reference",
]

_LAZY = {
    "MASK_VALUE": "hoov_edge.model.config",
    "STEP_SAMPLES": "hoov_edge.model.config",
    "VARIANTS": "hoov_edge.model.config",
    "HoovConfig": "hoov_edge.model.config",
    "HoovBase": "hoov_edge.model.layers",
    "HoovReference": "hoov_edge.model.reference",
    "HoovRMT": "hoov_edge.model.rmt",
    "rmt_from_reference": "hoov_edge.model.rmt",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'hoov_edge.model' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def build_network(cfg: HoovConfig) -> HoovBase:
    """The network of ``cfg.variant`` (fresh weights)."""
    from hoov_edge.model.reference import HoovReference
    from hoov_edge.model.rmt import HoovRMT

    if cfg.variant == "reference":
        return HoovReference(cfg)
    if cfg.variant == "rmt":
        return HoovRMT(cfg)
    raise ValueError(f"unknown variant {cfg.variant!r}")


def count_parameters(net: HoovBase) -> int:
    return sum(p.numel() for p in net.parameters())
