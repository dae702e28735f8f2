"""Baselines with the predictor interface ``predict(X (T, 21), S (5, 18)) -> poses (T/8, 9)`` (numpy only).

All work in the hand-off frame from the same features as the network, emit one pose per 8 samples at the
token's last sample (``8j + 7``) and take the rotation from the EKF wrist orientation in X (columns
15:21), which is what the live runtime can output without a model:

* :class:`HoldLast` -- the last headset-tracked wrist position (S row 4).
* :class:`Kinematic` -- the elbow is fixed where it was at hand-off (last tracked wrist position plus the
  forearm vector ``R_wrist (0, L, 0)``, wrist frame y along the forearm towards the shoulder, with the EKF
  orientation at hand-off), the forearm then rotates with the EKF wrist orientation:
  ``p(t) = elbow - R_wrist(t) (0, L, 0)``; ``L`` = ``forearm`` (default 0.26 m, an adult forearm).
* :class:`DoubleIntegration` -- the gravity-compensated acceleration in X (columns 0:3) integrated twice
  from the last tracked position, starting with the velocity of the last two tracked frames (at the
  nominal headset rate ``headset_rate``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge import geometry as g
from hoov_edge.fusion.features import S_LEN, S_SLICES, X_DIM, X_SLICES

STEP = 8


def _check(x: ArrayLike, s: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    x = np.asarray(x, np.float64)
    s = np.asarray(s, np.float64)
    if x.ndim != 2 or x.shape[1] != X_DIM:
        raise ValueError(f"X must be (T, {X_DIM}), got {x.shape}")
    if s.shape != (S_LEN, 18):
        raise ValueError(f"S must be ({S_LEN}, 18), got {s.shape}")
    k = x.shape[0] // STEP
    return x, s, k


def _emit(k: int) -> NDArray[np.int64]:
    return STEP * np.arange(k) + STEP - 1


class HoldLast:
    name = "hold-last"

    def __call__(self, x: ArrayLike, s: ArrayLike) -> NDArray[np.float64]:
        x, s, k = _check(x, s)
        out = np.empty((k, 9))
        out[:, :3] = s[-1, S_SLICES["wrist_pos"]]
        out[:, 3:] = x[_emit(k), X_SLICES["wrist_rot"]]
        return out


class Kinematic:
    name = "kinematic"

    def __init__(self, forearm: float = 0.26) -> None:
        if not (0.05 <= forearm <= 0.6):
            raise ValueError(f"forearm length {forearm} m is not plausible (0.05..0.6)")
        self.forearm = float(forearm)

    def __call__(self, x: ArrayLike, s: ArrayLike) -> NDArray[np.float64]:
        x, s, k = _check(x, s)
        out = np.empty((k, 9))
        if k == 0:
            return out
        arm = np.array([0.0, self.forearm, 0.0])
        r0 = g.sixd_to_matrix(x[0, X_SLICES["wrist_rot"]])
        elbow = s[-1, S_SLICES["wrist_pos"]] + r0 @ arm
        rot = x[_emit(k), X_SLICES["wrist_rot"]]
        out[:, :3] = elbow - g.sixd_to_matrix(rot) @ arm
        out[:, 3:] = rot
        return out


class DoubleIntegration:
    name = "double-integration"

    def __init__(self, sample_rate: float = 427.0, headset_rate: float = 72.0) -> None:
        if sample_rate <= 0 or headset_rate <= 0:
            raise ValueError("rates must be > 0")
        self.dt = 1.0 / float(sample_rate)
        self.headset_rate = float(headset_rate)

    def __call__(self, x: ArrayLike, s: ArrayLike) -> NDArray[np.float64]:
        x, s, k = _check(x, s)
        p0 = s[-1, S_SLICES["wrist_pos"]]
        v0 = (p0 - s[-2, S_SLICES["wrist_pos"]]) * self.headset_rate
        a = x[:, X_SLICES["acc"]]
        v = v0 + np.cumsum(a, axis=0) * self.dt
        p = p0 + np.cumsum(v, axis=0) * self.dt
        e = _emit(k)
        out = np.empty((k, 9))
        out[:, :3] = p[e]
        out[:, 3:] = x[e, X_SLICES["wrist_rot"]]
        return out


def all_baselines() -> dict[str, object]:
    return {b.name: b for b in (HoldLast(), Kinematic(), DoubleIntegration())}
