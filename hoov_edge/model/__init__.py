"""HOOV networks (reference and recurrent-memory), their streaming step functions and checkpoint I/O.

This is the training side and imports torch; runtime code must not import it.
"""

from __future__ import annotations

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


def build_network(cfg: HoovConfig) -> HoovBase:
    """The network of ``cfg.variant`` (fresh weights)."""
    if cfg.variant == "reference":
        return HoovReference(cfg)
    if cfg.variant == "rmt":
        return HoovRMT(cfg)
    raise ValueError(f"unknown variant {cfg.variant!r}")


def count_parameters(net: HoovBase) -> int:
    return sum(p.numel() for p in net.parameters())
