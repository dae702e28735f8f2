"""Hand-off guards: a network's position may depart from the last tracked pose only as far as the IMU
justifies (inference-time, no training; numpy only).

A guard wraps any predictor (``predict(X, S) -> (T/8, 9)``) and rewrites its positions as
``p = p_hold + w * (p_net - p_hold)`` with ``p_hold`` the last headset-tracked wrist position (S row 4):

* ``clamp:GAIN,FLOOR`` -- ``w = min(1, D / |p_net - p_hold|)`` with the allowed displacement
  ``D(t) = FLOOR + GAIN * |p_di(t) - p_hold|``: the double integration of the gravity-compensated
  acceleration (X columns 0:3, from the headset velocity at hand-off; :class:`~hoov_edge.evaluate.
  baselines.DoubleIntegration`) says how far the IMU has moved the hand at most; a still IMU keeps the
  pose, a moving one lets the network go;
* ``energy:E0`` -- ``w = min(1, rms(|a|) / E0)`` over the samples since hand-off (m/s^2): a blend
  towards hold-last gated by the IMU's motion energy.

Rotations are the wrapped predictor's. :func:`sweep` scores a grid of guards on a window set and picks
the most conservative one whose error stays within ``tolerance`` of the unguarded predictor's: the rule
for choosing parameters on simulated sessions only (never on the real-motion set that is scored).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, TypedDict

import numpy as np
from numpy.typing import NDArray

from hoov_edge._types import F32, F64
from hoov_edge.data.dataset import WindowSet
from hoov_edge.evaluate.baselines import STEP, DoubleIntegration, HoldLast
from hoov_edge.fusion.features import X_SLICES

if TYPE_CHECKING:
    from hoov_edge.evaluate.runner import Predictor

CLAMP_GRID: tuple[tuple[float, float], ...] = tuple(
    (g, f) for g in (0.5, 1.0, 2.0, 4.0, 8.0) for f in (0.0, 0.02, 0.05, 0.1)
)
ENERGY_GRID: tuple[float, ...] = (0.25, 0.5, 1.0, 2.0, 4.0)


def parse_guard(text: str) -> tuple[str, tuple[float, ...]]:
    kind, _, rest = text.partition(":")
    try:
        vals = tuple(float(v) for v in rest.split(",")) if rest else ()
    except ValueError:
        raise ValueError(f"guard {text!r}: clamp:GAIN,FLOOR or energy:E0") from None
    if kind == "clamp" and len(vals) == 2 and all(v >= 0 for v in vals):
        return kind, vals
    if kind == "energy" and len(vals) == 1 and vals[0] > 0:
        return kind, vals
    raise ValueError(f"guard {text!r}: clamp:GAIN,FLOOR (>= 0) or energy:E0 (> 0)")


class HandoffGuard:
    def __init__(self, inner: Predictor, spec: str, name: str | None = None) -> None:
        self.inner = inner
        self.kind, self.params = parse_guard(spec)
        self.spec = spec
        self.name = name or f"{getattr(inner, 'name', 'model')} + guard {spec}"
        self._hold = HoldLast()
        self._di = DoubleIntegration()

    def weights(self, x: F32, s: F32, disp: NDArray[np.float64]) -> NDArray[np.float64]:
        k = disp.shape[0]
        if self.kind == "clamp":
            gain, floor = self.params
            di = self._di(x, s)[:, :3] - np.asarray(s, np.float64)[-1, :3]
            bound = floor + gain * np.linalg.norm(di, axis=1)
            norm = np.linalg.norm(disp, axis=1)
            return np.minimum(1.0, bound / np.maximum(norm, 1e-9))
        (e0,) = self.params
        a2 = np.sum(np.asarray(x, np.float64)[: k * STEP, X_SLICES["acc"]] ** 2, axis=1)
        rms = np.sqrt(np.cumsum(a2) / np.arange(1, len(a2) + 1))[STEP - 1 :: STEP]
        return np.minimum(1.0, rms / e0)

    def apply(self, x: F32, s: F32, pred: F64) -> F64:
        pred = np.asarray(pred, np.float64).copy()
        if pred.shape[0] == 0:
            return pred
        hold = self._hold(x, s)[:, :3]
        disp = pred[:, :3] - hold
        pred[:, :3] = hold + self.weights(x, s, disp)[:, None] * disp
        return pred

    def __call__(self, x: F32, s: F32) -> NDArray[np.float64]:
        return self.apply(x, s, self.inner(x, s))

    def predict_many(self, ws: WindowSet) -> list[NDArray[np.float64]]:
        from hoov_edge.evaluate.runner import predict_all

        raw = predict_all(self.inner, ws)
        return [self.apply(*_xs(ws, i), raw[i]) for i in range(len(ws))]


def _xs(ws: WindowSet, i: int) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
    return ws.x[int(ws.x_off[i]) : int(ws.x_off[i + 1])], ws.s[i]


def _mean_cm(ws: WindowSet, preds: Sequence[NDArray[np.float64]]) -> float:
    err = np.concatenate(
        [
            np.linalg.norm(p[:, :3] - ws.y[int(ws.y_off[i]) : int(ws.y_off[i + 1]), :3], axis=1)
            for i, p in enumerate(preds)
        ]
    )
    return float(100.0 * err.mean())


class _GuardRow(TypedDict):
    guard: str
    pos_mean_cm: float
    mean_weight: float


def sweep(inner: Predictor, ws: WindowSet, tolerance: float = 0.05) -> dict[str, object]:
    """Every guard of the grids on ``ws``: mean position error (cm), and the chosen guard = the most
    conservative (smallest allowed departure) whose error is within ``tolerance`` of the unguarded one."""
    from hoov_edge.evaluate.runner import predict_all

    raw = predict_all(inner, ws)
    base = _mean_cm(ws, raw)
    rows: list[_GuardRow] = []
    specs = [f"clamp:{g:g},{f:g}" for g, f in CLAMP_GRID] + [f"energy:{e:g}" for e in ENERGY_GRID]
    for spec in specs:
        gd = HandoffGuard(inner, spec)
        preds = [gd.apply(*_xs(ws, i), raw[i]) for i in range(len(ws))]
        w = np.concatenate(
            [gd.weights(*_xs(ws, i), raw[i][:, :3] - gd._hold(*_xs(ws, i))[:, :3]) for i in range(len(ws))]
        )
        rows.append(
            {"guard": spec, "pos_mean_cm": round(_mean_cm(ws, preds), 3), "mean_weight": float(w.mean())}
        )
    ok = [r for r in rows if float(r["pos_mean_cm"]) <= (1.0 + tolerance) * base]
    chosen = min(ok, key=lambda r: float(r["mean_weight"])) if ok else None
    return {"unguarded_cm": round(base, 3), "tolerance": tolerance, "rows": rows, "chosen": chosen}
