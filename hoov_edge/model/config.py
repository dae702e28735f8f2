"""Network configuration (``HoovConfig``): one dataclass that fully rebuilds either network variant."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

VARIANTS: tuple[str, ...] = ("reference", "rmt")

#: IMU samples consumed per streaming step (the downsampler's factor, 2**3).
STEP_SAMPLES = 8

#: Additive attention-mask value for disallowed keys in the *full* (training) forwards. Finite on purpose
#: (no -inf: it breaks quantisers and fp16); ``exp(-1e4)`` is exactly 0 in float32.
MASK_VALUE = -1.0e4


@dataclass(frozen=True)
class HoovConfig:
    """Sizes and constants of a HOOV network. The defaults are the paper-size reference network.

    Feature dimensions follow ``hoov_edge.fusion.features`` (X_DIM 21 per IMU sample, S (5, 18)); they are
    repeated here so that the network does not import the fusion package.
    """

    variant: str = "reference"
    # features
    x_dim: int = 21
    s_dim: int = 18
    s_len: int = 5
    feature_layout: int = 1
    sample_rate: float = 427.0
    # downsampler: 3 blocks of [conv k, conv k, max-pool 2], causal (left) padding
    conv_channels: tuple[int, ...] = (64, 64, 128, 128, 256, 256)
    conv_kernel: int = 3
    # transformer encoder (post-norm, ReLU FFN, explicit attention)
    d_model: int = 256
    n_heads: int = 8
    ff: int = 2048
    n_layers: int = 2
    dropout: float = 0.0
    # first token: 2-layer Elman RNN over S
    rnn_hidden: int = 256
    rnn_layers: int = 2
    # per-token MLP heads (position 3, rotation 6D 6): head_layers Linear layers
    head_hidden: int = 512
    head_layers: int = 3
    # positions: constant sinusoidal table, indexed by token position (row 0 = the RNN token)
    pe_rows: int = 2048
    # reference streaming: KV window in tokens, *including* the pinned RNN token (slot 0)
    window_tokens: int = 256
    # recurrent-memory variant
    rmt_segment: int = 16
    rmt_memory: int = 8
    # kinematic prior: the de-normalised head output is a residual added to the forearm-rotation prior
    # (elbow fixed at hand-off from S, forearm of ``forearm_m`` rotated by the EKF wrist orientation in X)
    kinematic_prior: bool = False
    forearm_m: float = 0.26
    # free-form notes (not used by the network)
    notes: dict[str, object] = field(default_factory=dict, compare=False, hash=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "conv_channels", tuple(int(c) for c in self.conv_channels))
        problems: list[str] = []
        if self.variant not in VARIANTS:
            problems.append(f"variant {self.variant!r} not in {VARIANTS}")
        if len(self.conv_channels) != 6:
            problems.append(
                f"conv_channels needs 6 entries (3 blocks x 2 convs), got {len(self.conv_channels)}"
            )
        for name in (
            "x_dim",
            "s_dim",
            "s_len",
            "conv_kernel",
            "d_model",
            "n_heads",
            "ff",
            "n_layers",
            "rnn_hidden",
            "rnn_layers",
            "head_hidden",
            "head_layers",
            "rmt_segment",
            "rmt_memory",
        ):
            if int(getattr(self, name)) < 1:
                problems.append(f"{name} must be >= 1")
        if any(c < 1 for c in self.conv_channels):
            problems.append("conv channels must be >= 1")
        if self.n_heads >= 1 and self.d_model % self.n_heads:
            problems.append(f"d_model {self.d_model} not divisible by n_heads {self.n_heads}")
        if self.window_tokens < 2:
            problems.append("window_tokens must be >= 2 (the RNN token plus at least one IMU token)")
        if self.pe_rows < max(2, self.rmt_segment + 1):
            problems.append("pe_rows must be >= 2 and cover an RMT segment (rmt_segment + 1 rows)")
        if not (0.0 <= self.dropout < 1.0):
            problems.append("dropout must be in [0, 1)")
        if not (math.isfinite(self.sample_rate) and self.sample_rate > 0):
            problems.append("sample_rate must be a positive number (Hz)")
        if not (math.isfinite(self.forearm_m) and 0.05 <= self.forearm_m <= 0.6):
            problems.append("forearm_m must be a plausible forearm length (0.05..0.6 m)")
        if self.kinematic_prior and (self.x_dim < 21 or self.s_dim < 9):
            problems.append("kinematic_prior needs feature layout 1 (X wrist_rot 15:21, S wrist pose 0:9)")
        if problems:
            raise ValueError("invalid HoovConfig: " + "; ".join(problems))

    # --- derived ---------------------------------------------------------------------------------
    @property
    def head_dim(self) -> int:
        return self.d_model // self.n_heads

    @property
    def step_samples(self) -> int:
        return STEP_SAMPLES

    @property
    def token_rate(self) -> float:
        """Tokens (poses) per second."""
        return self.sample_rate / STEP_SAMPLES

    # --- (de)serialisation -------------------------------------------------------------------------
    def to_dict(self) -> dict[str, object]:
        d = dataclasses.asdict(self)
        d["conv_channels"] = list(self.conv_channels)
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> HoovConfig:
        if not isinstance(d, dict):
            raise ValueError(f"config must be a dict, got {type(d).__name__}")
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(f"unknown HoovConfig fields: {unknown}")
        kw = dict(d)
        if "conv_channels" in kw:
            kw["conv_channels"] = tuple(kw["conv_channels"])
        return cls(**kw)

    def replace(self, **changes: Any) -> HoovConfig:
        return dataclasses.replace(self, **changes)

    # --- presets -----------------------------------------------------------------------------------
    @classmethod
    def paper(cls, variant: str = "reference", **changes: Any) -> HoovConfig:
        """The paper-size network (d 256, ff 2048, 8 heads, 2 layers)."""
        return cls(variant=variant, **changes)

    @classmethod
    def tiny(cls, variant: str = "reference", **changes: Any) -> HoovConfig:
        """A small network of the same code for tests (a few thousand parameters)."""
        base: dict[str, Any] = dict(
            variant=variant,
            conv_channels=(8, 8, 12, 12, 16, 16),
            d_model=16,
            n_heads=2,
            ff=32,
            n_layers=2,
            rnn_hidden=12,
            head_hidden=16,
            pe_rows=64,
            window_tokens=8,
            rmt_segment=4,
            rmt_memory=2,
        )
        base.update(changes)
        return cls(**base)
