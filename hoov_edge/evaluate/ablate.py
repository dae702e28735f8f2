"""Input ablation: which of the network's per-sample inputs its positions depend on (evaluation only).

An :class:`InputAblation` wraps any predictor and changes column groups of X (``features.X_SLICES``:
``acc``, ``gyro``, ``head_pos``, ``head_rot``, ``wrist_rot``) before the prediction:

* ``GROUP:zero`` -- the group's columns are 0 on every sample (``acc:zero``: no linear acceleration,
  ``gyro:zero``: no angular rate);
* ``GROUP:freeze`` -- every sample carries the hand-off sample's value (``wrist_rot:freeze``: the wrist
  never turns after hand-off).

S (the tracked poses before hand-off) is left alone. ``hoov-edge evaluate --ablate SPEC`` scores the
ablated predictor next to the plain one, so the error each change costs or saves reads off one table.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hoov_edge.data.dataset import WindowSet
from hoov_edge.fusion.features import X_SLICES

if TYPE_CHECKING:
    from hoov_edge.evaluate.runner import Predictor

MODES = ("zero", "freeze")


def parse_ablation(text: str) -> tuple[tuple[str, str], ...]:
    """``"acc:zero,wrist_rot:freeze"`` -> ``(("acc", "zero"), ("wrist_rot", "freeze"))``; ValueError
    naming the groups and modes on anything else."""
    out = []
    for part in text.split(","):
        group, _, mode = part.strip().partition(":")
        if group not in X_SLICES or mode not in MODES:
            raise ValueError(
                f"ablation {part!r}: GROUP:MODE with GROUP one of {', '.join(X_SLICES)} and MODE zero or "
                "freeze (several joined by commas)"
            )
        out.append((group, mode))
    return tuple(out)


def ablate_x(
    x: NDArray[np.float32], x_off: NDArray[np.int64], spec: tuple[tuple[str, str], ...]
) -> NDArray[np.float32]:
    """A copy of the concatenated X rows (windows at ``x_off``) with ``spec`` applied per window."""
    out = np.array(x, np.float32, copy=True)
    off = np.asarray(x_off, np.int64)
    starts = off[:-1]
    lengths = off[1:] - off[:-1]
    first = np.repeat(starts, lengths)  # each row's window's first row (the hand-off sample)
    for group, mode in spec:
        cols = X_SLICES[group]
        if mode == "zero":
            out[:, cols] = 0.0
        else:
            out[:, cols] = out[first, cols]
    return out


class InputAblation:
    def __init__(self, inner: Predictor, spec: str, name: str | None = None) -> None:
        self.inner = inner
        self.spec = parse_ablation(spec)
        self.name = name or f"{getattr(inner, 'name', 'model')}, {spec}"

    def __call__(self, x: NDArray[np.float32], s: NDArray[np.float32]) -> NDArray[np.float64]:
        xa = ablate_x(np.asarray(x, np.float32), np.array([0, len(x)], np.int64), self.spec)
        return np.asarray(self.inner(xa, s), np.float64)

    def predict_many(self, ws: WindowSet) -> list[NDArray[np.float64]]:
        from hoov_edge.evaluate.runner import predict_all

        return predict_all(self.inner, dataclasses.replace(ws, x=ablate_x(ws.x, ws.x_off, self.spec)))
