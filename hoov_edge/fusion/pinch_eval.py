"""Pinch-detector evaluation on BROAD (used by ``hoov-edge pinch-eval``).

Reference taps are found independently of the detectors: the accelerometer is high-passed at 30 Hz
(zero-phase, FFT brick-wall), its magnitude's peaks above 15 m/s^2 are taken and peaks closer than 0.3 s
are merged into one tap (a finger tap rings for ~0.1 s). On BROAD trial 24 this gives the 23 visible taps.
A detector event within +-0.15 s of a reference tap is a hit (one per tap); every other event is false.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hoov_edge.fusion.pinch import PinchConfig, detect_pinches

TAP_HP_HZ = 30.0
TAP_MIN_PEAK = 15.0  # m/s^2
TAP_MERGE_S = 0.3
HIT_WINDOW_S = 0.15


def reference_taps(t: NDArray, acc: NDArray) -> NDArray:
    """Times (s) of taps in ``acc`` (N, 3) sampled at ``t`` (uniform), by high-pass peaks."""
    fs = 1.0 / float(np.median(np.diff(t)))
    x = np.asarray(acc, np.float64) - np.mean(acc, axis=0)
    spec = np.fft.rfft(x, axis=0)
    f = np.fft.rfftfreq(len(x), 1.0 / fs)
    spec[f < TAP_HP_HZ] = 0.0
    hp = np.linalg.norm(np.fft.irfft(spec, n=len(x), axis=0), axis=1)
    # local maxima above the threshold
    mid = hp[1:-1]
    pk = np.flatnonzero((mid > TAP_MIN_PEAK) & (mid >= hp[:-2]) & (mid > hp[2:])) + 1
    taps: list[int | np.intp] = []
    for p in pk:
        if taps and t[p] - t[taps[-1]] < TAP_MERGE_S:
            if hp[p] > hp[taps[-1]]:
                taps[-1] = p
            continue
        taps.append(int(p))
    return t[np.array(taps, dtype=np.int64)] if taps else np.zeros(0)


@dataclass
class PinchScore:
    taps: int
    events: int
    hits: int
    false_events: int
    minutes: float

    @property
    def false_per_min(self) -> float:
        return self.false_events / self.minutes if self.minutes > 0 else float("nan")

    def to_dict(self) -> dict[str, float]:
        d = dict(self.__dict__)
        d["false_per_min"] = self.false_per_min
        return d


def score_events(t: NDArray, event: NDArray, taps: NDArray, mask: NDArray) -> PinchScore:
    """Match detector events (inside ``mask``) to reference taps."""
    ev_t = t[event & mask]
    used = np.zeros(len(taps), bool)
    hits = 0
    for te in ev_t:
        if len(taps):
            j = int(np.argmin(np.abs(taps - te)))
            if abs(taps[j] - te) <= HIT_WINDOW_S and not used[j]:
                used[j] = True
                hits += 1
    minutes = float(mask.sum()) * float(np.median(np.diff(t))) / 60.0
    return PinchScore(len(taps), len(ev_t), hits, len(ev_t) - hits, minutes)


def evaluate(t: NDArray, acc: NDArray, mask: NDArray, config: PinchConfig, taps: bool = True) -> PinchScore:
    _, ev = detect_pinches(t, acc, config)
    ref = reference_taps(t, acc) if taps else np.zeros(0)
    ref = ref[np.isin(np.searchsorted(t, ref), np.flatnonzero(mask))] if len(ref) else ref
    return score_events(t, ev, ref, mask)


@dataclass
class SimPinchScore:
    sessions: int
    pinches: int
    events: int
    hits: int
    false_on_negatives: int  # false events inside a labelled hard negative (fast reach, wrist flick)

    @property
    def recall(self) -> float:
        return self.hits / self.pinches if self.pinches else float("nan")

    @property
    def precision(self) -> float:
        return self.hits / self.events if self.events else float("nan")

    def to_dict(self) -> dict[str, float]:
        d = dict(self.__dict__)
        d["recall"], d["precision"] = self.recall, self.precision
        return d


def evaluate_simulated(
    seeds: list[int], configs: dict[str, PinchConfig], duration: float = 60.0
) -> dict[str, SimPinchScore]:
    """Every detector in ``configs`` on simulated sessions (``hoov_edge.sim``; labelled pinches and hard
    negatives): an event within ``HIT_WINDOW_S`` of a labelled pinch is a hit (one per pinch)."""
    from hoov_edge.sim.generator import SimConfig, simulate_session

    tot = {k: [0, 0, 0, 0] for k in configs}
    for seed in seeds:
        s = simulate_session(seed, SimConfig(duration=duration))
        t = s.imu.t
        pin = np.array([lab.t0 for lab in s.labels if lab.kind == "pinch" and lab.t0 <= t[-1]])
        neg = [(lab.t0, lab.t1) for lab in s.labels if lab.kind == "negative"]
        for name, cfg in configs.items():
            _, ev = detect_pinches(t, s.imu.acc, cfg)
            used = np.zeros(len(pin), bool)
            hits = fneg = 0
            et = t[ev]
            for te in et:
                j = int(np.argmin(np.abs(pin - te))) if len(pin) else -1
                if j >= 0 and abs(pin[j] - te) <= HIT_WINDOW_S and not used[j]:
                    used[j] = True
                    hits += 1
                elif any(a - 0.05 <= te <= b + 0.05 for a, b in neg):
                    fneg += 1
            c = tot[name]
            c[0], c[1], c[2], c[3] = c[0] + len(pin), c[1] + len(et), c[2] + hits, c[3] + fneg
    return {k: SimPinchScore(len(seeds), *v) for k, v in tot.items()}
