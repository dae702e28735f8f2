"""The hand-off filter: the network's wrist position fused with the IMU's double integration (numpy only).

Out of view, the network gives one wrist position per model step (8 IMU samples) and the IMU gives the
gravity-compensated acceleration of every sample (X columns 0:3, hand-off frame). Right after the hand-off
the double integration from the last tracked pose is far better than the network (a few cm in the first
second on real motion, where the network's first pose is already ~4 cm off); after a second or two it
drifts by metres while the network stays bounded. This filter is the Kalman filter that says how much of
each to take, per axis, in the hand-off frame. Its state per axis is

    p   wrist position (m)
    v   wrist velocity (m/s)
    ba  the acceleration's error (m/s^2; gravity leaking through the orientation error, the sensor's
        offset), a Gauss-Markov process: stationary std ``acc_error``, time constant ``acc_error_tau``
    bn  the network's error (m), a Gauss-Markov process: stationary std ``net_error``, time constant
        ``net_error_tau`` (the network's error is slow, not white)

propagated with every sample's acceleration (white noise density ``acc_noise``) and updated with each
step's network position ``z = p + bn + white(net_noise)``. It starts at the last tracked wrist position
(std ``pos0``) with the velocity of a line through the last ``v0_frames`` tracked positions at the nominal
``headset_rate`` (std ``vel0``).

Every axis has the same model and the same measurement times, so the covariance and the gains do not
depend on the data: :class:`HandoffFilter` computes the gain of every step once (to ``horizon`` steps,
the steady-state gain after that), and a step is three small array operations. The runtime's tracker
(:class:`hoov_edge.runtime.tracker.Tracker`) runs it on each step's rows as they come; the evaluation
(:class:`hoov_edge.evaluate.runner.Filtered`) runs the same :meth:`HandoffFilter.step` over a window.
The defaults and how they were chosen: docs/training.md, "The hand-off filter".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from hoov_edge._types import F64
from hoov_edge.fusion.features import S_LEN, S_SLICES, X_SLICES

STEP = 8  # IMU samples per model step


@dataclass(frozen=True)
class HandoffFilterConfig:
    acc_noise: float = 1.0  # m/s^2/sqrt(Hz), white acceleration noise density
    acc_error: float = 1.0  # m/s^2, stationary std of the acceleration's slow error
    acc_error_tau: float = 2.0  # s
    net_error: float = 0.1  # m, stationary std of the network's slow error
    net_error_tau: float = 1.0  # s
    net_noise: float = 0.01  # m, white part of the network's error
    pos0: float = 0.03  # m, std of the last tracked position as the hand-off position
    vel0: float = 0.1  # m/s, std of the velocity from the last tracked frames
    v0_frames: int = 3  # tracked frames the start velocity is fitted on (2..S_LEN)
    headset_rate: float = 72.0  # Hz, the nominal rate of those frames

    def check(self) -> None:
        pos = (
            self.acc_noise, self.acc_error, self.acc_error_tau, self.net_error, self.net_error_tau,
            self.net_noise, self.pos0, self.vel0, self.headset_rate,
        )  # fmt: skip
        if not all(math.isfinite(v) and v > 0 for v in pos):
            raise ValueError(f"hand-off filter: every noise, time constant and rate must be > 0 ({self})")
        if not 2 <= self.v0_frames <= S_LEN:
            raise ValueError(f"hand-off filter: v0_frames must be 2..{S_LEN}, got {self.v0_frames}")


class HandoffFilter:
    """One filter per stream (``start`` at each hand-off, ``step`` per model step); see the module doc."""

    def __init__(
        self, config: HandoffFilterConfig | None = None, sample_rate: float = 427.0, horizon: int = 2048
    ) -> None:
        cfg = config or HandoffFilterConfig()
        cfg.check()
        if not (math.isfinite(sample_rate) and sample_rate > 0) or horizon < 1:
            raise ValueError("hand-off filter: sample_rate must be > 0 and horizon >= 1")
        self.config, self.sample_rate = cfg, float(sample_rate)
        dt = 1.0 / self.sample_rate
        fa, fn = math.exp(-dt / cfg.acc_error_tau), math.exp(-dt / cfg.net_error_tau)
        f1 = np.array(
            [[1.0, dt, -0.5 * dt * dt, 0.0], [0.0, 1.0, -dt, 0.0], [0.0, 0.0, fa, 0.0], [0.0, 0.0, 0.0, fn]]
        )
        g1 = np.array([0.5 * dt * dt, dt, 0.0, 0.0])
        q1 = np.zeros((4, 4))
        q1[:2, :2] = cfg.acc_noise**2 * np.array([[dt**3 / 3, dt**2 / 2], [dt**2 / 2, dt]])
        q1[2, 2] = cfg.acc_error**2 * (1.0 - fa * fa)
        q1[3, 3] = cfg.net_error**2 * (1.0 - fn * fn)
        q8 = np.zeros((4, 4))
        for _ in range(STEP):
            q8 = f1 @ q8 @ f1.T + q1
        self._f8t = np.linalg.matrix_power(f1, STEP).T  # rows of the state times F8^T
        # a step's input: sum over its 8 samples of F^(7-i) G a_i -> (8, 4) weights
        self._c = np.stack([np.linalg.matrix_power(f1, STEP - 1 - i) @ g1 for i in range(STEP)])
        h = np.array([1.0, 0.0, 0.0, 1.0])
        p = np.diag([cfg.pos0**2, cfg.vel0**2, cfg.acc_error**2, cfg.net_error**2])
        f8 = self._f8t.T
        gains = np.empty((horizon, 4))
        for j in range(horizon):
            p = f8 @ p @ f8.T + q8
            k = p @ h / (h @ p @ h + cfg.net_noise**2)
            gains[j] = k
            p = p - np.outer(k, h @ p)
        self.gains = gains
        t = np.arange(cfg.v0_frames, dtype=np.float64) / cfg.headset_rate
        t -= t.mean()
        self._vw = t / float(np.sum(t * t))  # least-squares slope weights over the last frames
        self._m = np.zeros((3, 4))
        self._j = 0

    def start(self, s: ArrayLike) -> None:
        """Hand-off: ``s`` = the network's S input (``S_LEN`` x 18, hand-off frame)."""
        pos = np.asarray(s, np.float64)[:, S_SLICES["wrist_pos"]]
        n = self.config.v0_frames
        self._m = np.zeros((3, 4))
        self._m[:, 0] = pos[-1]
        self._m[:, 1] = self._vw @ pos[-n:]
        self._j = 0

    def step(self, acc8: ArrayLike, z: ArrayLike) -> F64:
        """One model step: ``acc8`` = its 8 rows of X's acceleration (m/s^2, hand-off frame), ``z`` = the
        network's position (m, hand-off frame) -> the filtered position (3,)."""
        m = self._m @ self._f8t + np.asarray(acc8, np.float64).T @ self._c
        k = self.gains[min(self._j, self.gains.shape[0] - 1)]
        inn = np.asarray(z, np.float64)[:3] - m[:, 0] - m[:, 3]
        m += inn[:, None] * k[None, :]
        self._m = m
        self._j += 1
        return m[:, 0].copy()

    def run(self, x: ArrayLike, s: ArrayLike, poses: ArrayLike) -> F64:
        """A whole out-of-view window: ``x`` (T, 21), ``s``, the network's ``poses`` (T/8, 9) -> the poses
        with their positions filtered (rotations unchanged), step by step as the runtime does."""
        out = np.array(poses, np.float64, copy=True)
        acc = np.asarray(x, np.float64)[:, X_SLICES["acc"]]
        self.start(s)
        for j in range(out.shape[0]):
            out[j, :3] = self.step(acc[STEP * j : STEP * j + STEP], out[j, :3])
        return out
