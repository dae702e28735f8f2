"""Pinch transients on the wrist accelerometer, and the HOOV score used to calibrate them.

Model (stated in docs/sim.md): a thumb-index pinch (contact at a grab, separation at a release) sends
a short mechanical transient through the wrist. In the sensor frame it is a damped sinusoid

    a_i(t) = A w_i exp(-(t - t0) / tau) sin(2 pi f (t - t0) + phi_i),   t >= t0,  i = x, y, z,

with f ~ U(30, 80) Hz, duration (to 5 %, = 3 tau) ~ U(10, 30) ms, axis weights w = (0.6, 0.6, 1.0)
(strongest along the skin normal, sensor z; each axis rings with its own phase phi_i ~ U(0, 2 pi), so
the change of |a| that the score sees does not vanish in any posture), and amplitude A lognormal
(median ``PINCH_AMP_MEDIAN`` m/s^2, sigma ``PINCH_AMP_SIGMA``) calibrated so that the HOOV score
(c_t = c_{t-1}/D + | |a_t| - |a_{t-1}| |, D = 1.07, threshold 4.9 m/s^2) detects about 95 % of pinches
(the paper's pinch recall: 94.85 %). Releases are weaker than grabs (x0.8). The transient is added to
the specific force only: its displacement (tens of micrometres) is not part of the ground-truth pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

F64 = NDArray[np.float64]

PINCH_AMP_MEDIAN = 17.0  # m/s^2
PINCH_AMP_SIGMA = 0.3
RELEASE_FACTOR = 0.8
PINCH_HZ = (30.0, 80.0)  # the band the transients ring in (f uniform in it)
HOOV_D = 1.07
HOOV_THRESHOLD = 4.9  # m/s^2


@dataclass(frozen=True)
class Transient:
    t0: float
    amp: float  # m/s^2
    freq: float  # Hz
    tau: float  # s
    phases: tuple[float, float, float]  # rad, per sensor axis


AXIS_WEIGHTS = np.array([0.6, 0.6, 1.0])


def sample_transient(
    rng: np.random.Generator, t0: float, phase: str, freq_hz: tuple[float, float] = PINCH_HZ
) -> Transient:
    """One pinch transient at ``t0``; its frequency uniform in ``freq_hz`` (the model's 30-80 Hz by
    default; another band for sensitivity studies: the same draws, so the rest of a session is equal)."""
    ph = rng.uniform(0, 2 * np.pi, 3)
    amp = float(np.exp(rng.normal(np.log(PINCH_AMP_MEDIAN), PINCH_AMP_SIGMA)))
    if phase == "release":
        amp *= RELEASE_FACTOR
    return Transient(
        t0=float(t0),
        amp=amp,
        freq=float(rng.uniform(freq_hz[0], freq_hz[1])),
        tau=float(rng.uniform(0.010, 0.030) / 3.0),
        phases=(float(ph[0]), float(ph[1]), float(ph[2])),
    )


def render(t: F64, transients: list[Transient]) -> F64:
    """Sum of transients at sample times ``t`` -> (N, 3) m/s^2 (sensor frame)."""
    out = np.zeros((t.shape[0], 3))
    for tr in transients:
        lo = np.searchsorted(t, tr.t0)
        hi = np.searchsorted(t, tr.t0 + 8 * tr.tau)
        dt = t[lo:hi] - tr.t0
        env = tr.amp * np.exp(-dt / tr.tau)
        osc = np.sin(2 * np.pi * tr.freq * dt[:, None] + np.asarray(tr.phases)[None, :])
        out[lo:hi] += env[:, None] * AXIS_WEIGHTS[None, :] * osc
    return out


def hoov_score(acc: F64, d: float = HOOV_D) -> F64:
    """The paper's pinch score over specific-force samples (reference for calibration and checks;
    the runtime detector lives in hoov_edge.fusion)."""
    m = np.linalg.norm(acc, axis=1)
    inc = np.abs(np.diff(m, prepend=m[:1]))
    c = np.empty_like(m)
    acc_c = 0.0
    for i, x in enumerate(inc):
        acc_c = acc_c / d + x
        c[i] = acc_c
    return c
