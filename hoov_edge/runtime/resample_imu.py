"""IMU resampling onto the model's sample rate, for a wristband whose true rate differs from it.

``hoov_edge.fusion.resample`` resamples *head poses* only; it has no IMU resampler, so this one lives
here (one implementation, streaming, with the batch form running the very same code).

Rule: output times form a uniform grid ``t_k = t_start + k / rate`` started at the first sample (and
restarted at the first sample after a gap longer than ``max_gap_s`` or a non-finite sample); each grid
point in ``(t_prev, t_cur]`` gets the linear interpolation of acc and gyro between the two samples
around it. A non-finite input sample is passed through unchanged (so the tracker's NaN handling sees
it) and restarts the grid. Linear interpolation of a 427 Hz stream changes it by far less than the
sensor noise for a rate difference of a few percent (motion content is below ~30 Hz).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

Sample = tuple[float, float, float, float, float, float, float]  # t, ax, ay, az, gx, gy, gz


class ImuResampler:
    def __init__(self, rate_hz: float, max_gap_s: float = 0.05) -> None:
        if not (math.isfinite(rate_hz) and rate_hz > 0):
            raise ValueError(f"rate_hz must be positive, got {rate_hz!r}")
        self.rate = float(rate_hz)
        self.period = 1.0 / self.rate
        self.max_gap_s = float(max_gap_s)
        self._prev: Sample | None = None
        self._t0 = 0.0  # grid origin
        self._k = 0  # index of the next grid point
        self.restarts = 0

    def _restart(self, s: Sample) -> list[Sample]:
        self._prev = s
        self._t0 = s[0]
        self._k = 1
        self.restarts += 1
        return [s]

    def push(self, s: Sample) -> list[Sample]:
        """One input sample -> the grid samples it completes (0, 1 or more)."""
        if not all(math.isfinite(v) for v in s):
            self._prev = None
            return [s]
        prev = self._prev
        if prev is None or s[0] <= prev[0] or s[0] - prev[0] > self.max_gap_s:
            if prev is not None and s[0] <= prev[0]:
                return []  # not after the previous sample: dropped
            return self._restart(s)
        out: list[Sample] = []
        t0, dt, t_prev, t_cur = self._t0, self.period, prev[0], s[0]
        span = t_cur - t_prev
        while True:
            tk = t0 + self._k * dt
            if tk > t_cur:
                break
            w = (tk - t_prev) / span
            out.append(
                (tk, *(a + w * (b - a) for a, b in zip(prev[1:], s[1:], strict=True)))  # type: ignore[arg-type]
            )
            self._k += 1
        self._prev = s
        return out


def resample_imu(
    t: ArrayLike, acc: ArrayLike, gyro: ArrayLike, rate_hz: float, max_gap_s: float = 0.05
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Batch form (runs :class:`ImuResampler`): (t (M,), acc (M, 3), gyro (M, 3)) on the rate's grid."""
    r = ImuResampler(rate_hz, max_gap_s)
    tt = np.asarray(t, np.float64).tolist()
    aa = np.asarray(acc, np.float64).tolist()
    gg = np.asarray(gyro, np.float64).tolist()
    rows: list[Sample] = []
    for i in range(len(tt)):
        rows += r.push((tt[i], *aa[i], *gg[i]))
    arr = np.asarray(rows, np.float64).reshape(-1, 7)
    return arr[:, 0], arr[:, 1:4], arr[:, 4:7]
