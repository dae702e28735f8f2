"""Pinch-detector evaluation on BROAD (used by ``hoov-edge pinch-eval``).

Reference taps are found independently of the detectors: the accelerometer is high-passed at 30 Hz
(zero-phase, FFT brick-wall), its magnitude's peaks above 15 m/s^2 are taken and peaks closer than 0.3 s
are merged into one tap (a finger tap rings for ~0.1 s). On BROAD trial 24 this gives the 23 visible taps.
A detector event within +-0.15 s of a reference tap is a hit (one per tap); every other event is false.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Literal, TypedDict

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
    seeds: list[int],
    configs: dict[str, PinchConfig],
    duration: float = 60.0,
    pinch_hz: tuple[float, float] | None = None,
) -> dict[str, SimPinchScore]:
    """Every detector in ``configs`` on simulated sessions (``hoov_edge.sim``; labelled pinches and hard
    negatives): an event within ``HIT_WINDOW_S`` of a labelled pinch is a hit (one per pinch).
    ``pinch_hz``: the band the simulated pinches ring in (None: the model's, ``sim.pinch.PINCH_HZ``)."""
    from hoov_edge.sim.generator import SimConfig, simulate_session

    sim_cfg = (
        SimConfig(duration=duration) if pinch_hz is None else SimConfig(duration=duration, pinch_hz=pinch_hz)
    )
    tot = {k: [0, 0, 0, 0] for k in configs}
    for seed in seeds:
        s = simulate_session(seed, sim_cfg)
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


#: the settings ``pinch-eval --loo`` chooses among, per mode. Gated: base threshold (m/s^2), adaptive gain,
#: high-pass cut-off (Hz); transient: stage corner (Hz), stages, envelope time constant (s), motion-band
#: gain, adaptive gain, threshold. The shipped defaults are the in-sample choices (docs/fusion.md).
LOO_GRIDS: dict[str, dict[str, tuple[float, ...]]] = {
    "gated": {
        "gated_threshold": (4.0, 5.0, 6.0, 8.0, 10.0),
        "adapt_gain": (0.0, 1.0, 2.0, 3.0),
        "hp_cutoff": (15.0, 30.0, 50.0),
    },
    "transient": {
        "tr_cutoff": (40.0, 50.0, 60.0),
        "tr_stages": (4.0, 5.0),
        "tr_tau": (0.01, 0.02),
        "tr_band_gain": (0.0, 0.1, 0.25),
        "tr_adapt_gain": (2.0, 3.0),
        "tr_threshold": (0.5, 0.75, 1.0),
    },
}
LOO_GRID = LOO_GRIDS["gated"]
_INT_FIELDS = {"tr_stages"}


def grid_config(base: PinchConfig, values: dict[str, float]) -> PinchConfig:
    """``base`` with one grid point's values (integer fields as ints)."""
    from dataclasses import asdict

    fields = asdict(base)
    fields.update({k: int(v) if k in _INT_FIELDS else float(v) for k, v in values.items()})
    return PinchConfig(**fields)


class LooRow(TypedDict):
    file: str
    tap_trial: bool
    chosen: str  # the setting chosen on the other trials, "threshold,gain,high-pass"
    loo: dict[str, float]  # PinchScore.to_dict of the held-out trial with it
    in_sample: dict[str, float]  # ... with the setting chosen on all trials


class LooPooled(TypedDict):
    motion_false_events: float
    motion_minutes: float
    motion_false_per_min: float
    taps: float
    hits: float
    false_on_tap_trials: float


class LooResult(TypedDict):
    mode: str
    grid: dict[str, list[float]]
    order: list[str]
    min_sim_recall: float | None
    min_sim_precision: float | None
    allowed: int
    simulated: dict[str, dict[str, float]]
    in_sample_choice: str
    rows: list[LooRow]
    loo: LooPooled
    in_sample: LooPooled


@dataclass
class Trial:
    """One recording for :func:`leave_one_out`: its name, samples, motion mask and whether it has taps."""

    name: str
    t: NDArray
    acc: NDArray
    mask: NDArray
    has_taps: bool


def _choose(scores: dict[str, list[PinchScore]], fit: list[int], tap: list[bool], keys: list[str]) -> str:
    """The setting with the fewest false events per minute of motion on the ``fit`` trials without taps,
    among ``keys`` that hit every tap of the ``fit`` tap trials (ties: the earlier in ``keys``)."""

    def taps_ok(k: str) -> bool:
        return all(scores[k][i].hits == scores[k][i].taps for i in fit if tap[i])

    def rate(k: str) -> float:
        fe = sum(scores[k][i].false_events for i in fit if not tap[i])
        mins = sum(scores[k][i].minutes for i in fit if not tap[i])
        return fe / mins if mins > 0 else 0.0

    ok = [k for k in keys if taps_ok(k)] or keys
    return min(ok, key=rate)


def leave_one_out(
    trials: list[Trial],
    base: PinchConfig | None = None,
    sim_seeds: list[int] | None = None,
    min_sim_recall: float | None = None,
    sim_duration: float = 60.0,
    mode: str = "gated",
    min_sim_precision: float | None = None,
    grid: dict[str, tuple[float, ...]] | None = None,
) -> LooResult:
    """Leave-one-trial-out choice of the ``mode`` detector's settings (``grid``, default
    :data:`LOO_GRIDS` [mode]): for each trial, the setting is chosen on the others (:func:`_choose`) and the
    held-out trial is scored with it; the in-sample choice uses all of them. With ``sim_seeds`` every
    setting is also scored on those simulated sessions (recall, precision), and ``min_sim_recall`` /
    ``min_sim_precision`` keep only the settings that reach them there (if none does: the one with the
    highest recall among those meeting the precision, or among all). Returns the per-trial rows and the
    pooled figures (false events per minute of motion over the trials without taps, taps hit on the tap
    trials), held-out and in-sample, and each chosen setting's simulated scores."""
    from dataclasses import replace

    if mode not in LOO_GRIDS:
        raise ValueError(f"leave_one_out: no grid for mode {mode!r} (known: {sorted(LOO_GRIDS)})")
    base = replace(base or PinchConfig(), mode=mode)
    table = grid if grid is not None else LOO_GRIDS[mode]
    names = list(table)
    combos = [dict(zip(names, vals, strict=True)) for vals in itertools.product(*(table[n] for n in names))]
    keys = [",".join(f"{c[n]:g}" for n in names) for c in combos]
    cfgs = {key: grid_config(base, c) for key, c in zip(keys, combos, strict=True)}
    scores = {
        k: [evaluate(tr.t, tr.acc, tr.mask, c, taps=tr.has_taps) for tr in trials] for k, c in cfgs.items()
    }
    sim = evaluate_simulated(sim_seeds, cfgs, sim_duration) if sim_seeds else {}
    allowed = keys
    if sim and (min_sim_recall is not None or min_sim_precision is not None):
        rmin = -1.0 if min_sim_recall is None else min_sim_recall
        pmin = -1.0 if min_sim_precision is None else min_sim_precision
        precise = [k for k in keys if sim[k].precision >= pmin] or keys
        allowed = [k for k in precise if sim[k].recall >= rmin] or [max(precise, key=lambda k: sim[k].recall)]
    tap = [tr.has_taps for tr in trials]
    n = len(trials)
    chosen_all = _choose(scores, list(range(n)), tap, allowed)
    rows: list[LooRow] = []
    chosen = {chosen_all}
    for h in range(n):
        k = _choose(scores, [i for i in range(n) if i != h], tap, allowed)
        s, s_in = scores[k][h], scores[chosen_all][h]
        chosen.add(k)
        rows.append(
            {
                "file": trials[h].name,
                "tap_trial": tap[h],
                "chosen": k,
                "loo": s.to_dict(),
                "in_sample": s_in.to_dict(),
            }
        )

    def pooled(which: Literal["loo", "in_sample"]) -> LooPooled:
        motion = [r[which] for r in rows if not r["tap_trial"]]
        taps = [r[which] for r in rows if r["tap_trial"]]
        fe = sum(m["false_events"] for m in motion)
        mins = sum(m["minutes"] for m in motion)
        return {
            "motion_false_events": fe,
            "motion_minutes": mins,
            "motion_false_per_min": fe / mins if mins > 0 else float("nan"),
            "taps": sum(x["taps"] for x in taps),
            "hits": sum(x["hits"] for x in taps),
            "false_on_tap_trials": sum(x["false_events"] for x in taps),
        }

    return {
        "mode": mode,
        "grid": {k: list(v) for k, v in table.items()},
        "order": names,
        "min_sim_recall": min_sim_recall,
        "min_sim_precision": min_sim_precision,
        "allowed": len(allowed),
        "simulated": {k: sim[k].to_dict() for k in sorted(chosen)} if sim else {},
        "in_sample_choice": chosen_all,
        "rows": rows,
        "loo": pooled("loo"),
        "in_sample": pooled("in_sample"),
    }
