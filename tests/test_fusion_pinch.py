"""Pinch detector: the paper's score, rate conversion, refractory, streaming == batch, BROAD taps."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hoov_edge.fusion import broad
from hoov_edge.fusion.pinch import PAPER_RATE, PinchConfig, PinchDetector, detect_pinches
from hoov_edge.fusion.pinch_eval import evaluate, reference_taps

BROAD = Path(__file__).resolve().parents[1] / "data" / "broad"
G = 9.80665


def test_reference_score_is_the_papers_recursion_at_427hz() -> None:
    rng = np.random.default_rng(0)
    n = 2000
    t = np.arange(n) / PAPER_RATE
    acc = np.array([0.0, G, 0.0]) + rng.normal(0, 0.3, (n, 3))
    score, _ = detect_pinches(t, acc, PinchConfig(mode="reference"))
    m = np.linalg.norm(acc, axis=1)
    c = np.zeros(n)
    for i in range(1, n):
        c[i] = c[i - 1] / 1.07 + abs(m[i] - m[i - 1])
    np.testing.assert_allclose(score, c, rtol=1e-9, atol=1e-12)


def _tap_signal(
    fs: float, taps: list[float], dur: float = 4.0, amp: float = 30.0
) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(int(dur * fs)) / fs
    acc = np.tile([0.0, G, 0.0], (len(t), 1))
    for tt in taps:  # damped 60 Hz ringing, like a finger tap on the housing
        k = t >= tt
        acc[k, 1] += amp * np.exp(-(t[k] - tt) / 0.01) * np.sin(2 * np.pi * 60 * (t[k] - tt))
    return t, acc


@pytest.mark.parametrize("mode", ["reference", "gated", "transient"])
def test_one_event_per_tap_and_refractory(mode: str) -> None:
    t, acc = _tap_signal(427.0, [1.0, 1.1, 2.0])  # 1.1 s is inside the 150 ms refractory of 1.0 s
    _, ev = detect_pinches(t, acc, PinchConfig(mode=mode))
    times = t[ev]
    assert len(times) == 2
    assert abs(times[0] - 1.0) < 0.02 and abs(times[1] - 2.0) < 0.02


def test_rate_conversion_keeps_the_score_comparable() -> None:
    """Leak converted per second: the peak score of the same smooth transient at 286 Hz and 427 Hz agree."""
    peaks = []
    for fs in (285.7, 427.0):
        t = np.arange(int(2 * fs)) / fs
        acc = np.tile([0.0, G, 0.0], (len(t), 1))
        acc[:, 1] += 8.0 * np.exp(-(((t - 1.0) / 0.03) ** 2))  # a smooth 30 ms bump
        s, _ = detect_pinches(t, acc, PinchConfig(mode="reference"))
        peaks.append(s.max())
    assert peaks[0] == pytest.approx(peaks[1], rel=0.05)


@pytest.mark.parametrize("mode", ["reference", "gated", "transient"])
def test_streaming_equals_batch_and_vector(mode: str) -> None:
    rng = np.random.default_rng(1)
    b, n = 3, 3000
    t = np.cumsum(rng.uniform(1 / 480, 1 / 380, (b, n)), axis=1)
    acc = np.array([0.0, G, 0.0]) + rng.normal(0, 0.05, (b, n, 3))
    acc[:, 1000:1004, 1] += 40.0
    acc[1, 500] = np.nan
    t[2, 700] = t[2, 699]
    cfg = PinchConfig(mode=mode)
    sv, ev = detect_pinches(t, acc, cfg)  # numpy lanes over the 3 streams
    for k in range(b):
        det = PinchDetector(cfg)
        res = [det.push(t[k, i], acc[k, i]) for i in range(n)]
        np.testing.assert_array_equal(np.array([r[0] for r in res]), sv[k])
        np.testing.assert_array_equal(np.array([r[1] for r in res]), ev[k])
        assert det.events == int(ev[k].sum()) >= 1
    assert np.all(np.isfinite(sv))


def test_bad_mode() -> None:
    with pytest.raises(ValueError, match="mode"):
        PinchDetector(PinchConfig(mode="fancy"))
    bad: dict[str, float]
    for bad in (
        {"tr_stages": 0},
        {"tr_stages": 7},
        {"tr_stages": 2.0},
        {"tr_cutoff": 0.0},
        {"tr_tau": np.nan},
    ):
        with pytest.raises(ValueError, match="PinchConfig"):
            PinchConfig(**bad)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="push_acc"):
        PinchDetector(PinchConfig(mode="transient")).push_norm(0.0, 9.8)
    with pytest.raises(ValueError, match="push_acc"):
        PinchDetector(PinchConfig(mode="transient"), native=False).push_norm(0.0, 9.8)


def test_transient_mode_sees_a_pinch_across_gravity_and_not_a_flick() -> None:
    """The transient mode high-passes the vector: a ringing across gravity (x, where |a| barely moves) is
    kept, and a large 8 Hz swing (the band of wrist flicks and fast reaches) is not an event; the gated
    mode's first-order high-pass of |a| misses the first and fires on the second."""
    fs = 427.0
    t = np.arange(int(3 * fs)) / fs
    rest = np.tile([0.0, G, 0.0], (len(t), 1))
    across = rest.copy()
    k = t >= 1.0
    across[k, 0] += 16.0 * np.exp(-(t[k] - 1.0) / 0.006) * np.sin(2 * np.pi * 55 * (t[k] - 1.0))
    flick = rest.copy()
    w = (t >= 1.0) & (t < 1.0 + 1 / 8)
    flick[w, 1] += 25.0 * np.sin(2 * np.pi * 8 * (t[w] - 1.0))
    tr, gt = PinchConfig(mode="transient"), PinchConfig(mode="gated")
    # peaks 1.03 against 0.75 (transient) and 4.5 against 6 m/s^2 (gated): neither is a near miss
    assert detect_pinches(t, across, tr)[1].sum() == 1 and detect_pinches(t, across, gt)[1].sum() == 0
    assert detect_pinches(t, flick, tr)[1].sum() == 0 and detect_pinches(t, flick, gt)[1].sum() >= 1


@pytest.mark.skipif(not (BROAD / "24_disturbed_tapping_A.npz").exists(), reason="BROAD data missing")
def test_broad_taps_and_motion_false_events() -> None:
    t, _, acc, _, mask = broad.read_broad(BROAD / "24_disturbed_tapping_A.npz")
    assert len(reference_taps(t, acc)) == 23  # the visible taps, found by high-pass peaks
    for mode in ("reference", "gated"):
        s = evaluate(t, acc, mask, PinchConfig(mode=mode))
        assert s.hits == 23 == s.taps, mode
    # motion without taps (fast rotation): gated mode cuts false events by >= 10x
    t, _, acc, _, mask = broad.read_broad(BROAD / "07_undisturbed_fast_rotation_B.npz")
    ref = evaluate(t, acc, mask, PinchConfig(mode="reference"), taps=False)
    gat = evaluate(t, acc, mask, PinchConfig(mode="gated"), taps=False)
    assert ref.false_events > 100
    assert gat.false_events * 10 <= ref.false_events


def _burst_trial(name: str, fs: float, bursts: list[tuple[float, float]], has_taps: bool, seed: int):  # type: ignore[no-untyped-def]
    """30 s at ``fs`` of a still sensor (gravity + 0.05 m/s^2 noise), damped 60 Hz bursts (t, amplitude)."""
    from hoov_edge.fusion.pinch_eval import Trial

    rng = np.random.default_rng(seed)
    t = np.arange(int(30 * fs)) / fs
    acc = np.tile([0.0, 0.0, 9.81], (len(t), 1)) + rng.normal(0, 0.05, (len(t), 3))
    for t0, amp in bursts:
        d = t - t0
        on = (d >= 0) & (d < 0.08)
        acc[on] += (
            amp * np.exp(-d[on] / 0.015)[:, None] * np.sin(2 * np.pi * 60 * d[on])[:, None] * [0.6, 0.6, 1.0]
        )
    return Trial(name, t, acc, np.ones(len(t), bool), has_taps)


def test_pinch_leave_one_out_chooses_on_the_other_trials() -> None:
    """``pinch-eval --loo``: each trial is scored with the setting chosen on the others; a choice never
    drops a tap of the tap trials it was fitted on; the held-out scores are the chosen setting's."""
    from dataclasses import replace

    from hoov_edge.fusion.pinch_eval import LOO_GRID, leave_one_out

    fs = 286.0
    taps = _burst_trial("24_taps", fs, [(2.0 + 2.5 * i, 60.0) for i in range(10)], True, 1)
    # bursts that about half of the grid's settings fire on (4 m/s^2), and fewer (3 m/s^2)
    weak = _burst_trial("02_weak", fs, [(1.0 + 3.0 * i, 3.0) for i in range(9)], False, 2)
    strong = _burst_trial("03_strong", fs, [(1.5 + 3.0 * i, 4.0) for i in range(9)], False, 3)
    trials = [taps, weak, strong]
    out = leave_one_out(trials)
    rows = out["rows"]
    assert isinstance(rows, list) and [r["file"] for r in rows] == ["24_taps", "02_weak", "03_strong"]
    names = list(LOO_GRID)
    for h, r in enumerate(rows):
        vals = dict(zip(names, (float(v) for v in r["chosen"].split(",")), strict=True))
        for n, v in vals.items():
            assert v in LOO_GRID[n]
        cfg = replace(PinchConfig(mode="gated"), **vals)
        tr = trials[h]
        s = evaluate(tr.t, tr.acc, tr.mask, cfg, taps=tr.has_taps)
        assert s.to_dict() == r["loo"]  # the held-out score is the chosen setting's on that trial
    # fitted with the tap trial in: every one of its 10 taps is kept, and in-sample too
    assert out["in_sample"]["hits"] == out["in_sample"]["taps"] == 10  # type: ignore[index]
    for h in (1, 2):
        chosen = dict(zip(names, (float(v) for v in rows[h]["chosen"].split(",")), strict=True))
        s = evaluate(taps.t, taps.acc, taps.mask, replace(PinchConfig(mode="gated"), **chosen))
        assert s.hits == s.taps == 10
    # a trial's own data never enter its choice: change it and its chosen setting stays (not the others')
    busy = _burst_trial("02_weak", fs, [(0.5 + 0.7 * i, 30.0) for i in range(40)], False, 4)
    out2 = leave_one_out([taps, busy, strong])
    rows2 = out2["rows"]
    assert isinstance(rows2, list) and rows2[1]["chosen"] == rows[1]["chosen"]
    assert rows2[1]["loo"]["false_events"] > rows[1]["loo"]["false_events"]
    # and the choice does depend on the trials it is fitted on: fitted with "strong", a setting quiet on its
    # 4 m/s^2 bursts (so on the weaker held-out ones too); fitted without it, one that fires on them
    assert rows[2]["chosen"] != rows[1]["chosen"] and rows[1]["loo"]["false_events"] == 0
    assert rows[2]["loo"]["false_events"] > 0
    # held out, the tap trial is scored with a setting chosen without any taps: it may lose them, and the
    # pooled LOO figure says so rather than the in-sample one
    assert out["loo"]["taps"] == 10  # type: ignore[index]


def test_transient_leave_one_out_and_the_simulated_floors() -> None:
    """``pinch-eval --loo --mode transient``: the same procedure over the transient mode's settings (a small
    grid here); with simulated sessions, a precision floor keeps only the settings that reach it there."""
    from hoov_edge.fusion.pinch_eval import evaluate_simulated, grid_config, leave_one_out

    fs = 286.0
    taps = _burst_trial("24_taps", fs, [(2.0 + 2.5 * i, 60.0) for i in range(10)], True, 1)
    weak = _burst_trial("02_weak", fs, [(1.0 + 3.0 * i, 3.0) for i in range(9)], False, 2)
    strong = _burst_trial("03_strong", fs, [(1.5 + 3.0 * i, 6.0) for i in range(9)], False, 3)
    trials = [taps, weak, strong]
    grid = {"tr_stages": (2.0, 4.0), "tr_threshold": (0.05, 1.0, 4.0)}
    out = leave_one_out(trials, mode="transient", grid=grid)
    assert out["mode"] == "transient" and out["order"] == ["tr_stages", "tr_threshold"]
    base = PinchConfig(mode="transient")
    for h, r in enumerate(out["rows"]):
        vals = dict(zip(out["order"], (float(v) for v in r["chosen"].split(",")), strict=True))
        assert all(v in grid[n] for n, v in vals.items())
        cfg = grid_config(base, vals)
        assert isinstance(cfg.tr_stages, int)
        tr = trials[h]
        assert evaluate(tr.t, tr.acc, tr.mask, cfg, taps=tr.has_taps).to_dict() == r["loo"]
    assert out["in_sample"]["hits"] == out["in_sample"]["taps"] == 10
    # the floors: one short simulated session; every chosen setting meets the precision floor where any does
    seeds = [30]
    cfgs = {f"{s:g},{th:g}": grid_config(base, {"tr_stages": s, "tr_threshold": th}) for s in (2.0, 4.0)
            for th in (0.05, 1.0, 4.0)}  # fmt: skip
    sim = evaluate_simulated(seeds, cfgs, duration=20.0)
    assert all(v.events > 0 for v in sim.values())  # every precision defined
    pmin = sorted(v.precision for v in sim.values())[2]  # some settings below it, some at or above
    out2 = leave_one_out(trials, mode="transient", grid=grid, sim_seeds=seeds, sim_duration=20.0,
                         min_sim_precision=pmin)  # fmt: skip
    assert out2["allowed"] == sum(v.precision >= pmin for v in sim.values()) < len(sim)
    for k, v in out2["simulated"].items():
        assert v["precision"] >= pmin and v == sim[k].to_dict()
    with pytest.raises(ValueError, match="no grid"):
        leave_one_out(trials, mode="reference")


def test_rate_warning_names_the_streams_the_transient_mode_cannot_see() -> None:
    from hoov_edge.fusion.pinch import rate_warning

    tr = PinchConfig(mode="transient")
    assert (
        rate_warning(tr, 427.0) is None
        and rate_warning(tr, 285.7) is None
        and rate_warning(tr, 200.0) is None
    )
    w = rate_warning(tr, 100.0)
    assert w is not None and "100 Hz" in w and "gated" in w
    assert rate_warning(PinchConfig(mode="gated"), 100.0) is None
    assert rate_warning(PinchConfig(mode="transient", tr_cutoff=30.0), 100.0) is None  # 100 >= 10/3 x 30


@pytest.mark.parametrize("mode", ["transient", "gated"])
@pytest.mark.parametrize("native", [True, False])
def test_inhibit_keeps_the_bands_own_knock_from_firing(mode: str, native: bool) -> None:
    """The MAX98357A knock (170 Hz, 4 cycles) shakes the accelerometer: it fires the detector unless the
    samples are inhibited (HAPTIC_ACTIVE); inhibited, it is counted as suppressed, and a pinch 300 ms
    later still fires."""
    fs = 427.0
    t = np.arange(int(1.5 * fs)) / fs
    acc = np.tile([0.0, G, 0.0], (len(t), 1))
    knock = (t >= 0.5) & (t < 0.5 + 4 / 170)
    acc[knock, 2] += 30.0 * np.sin(2 * np.pi * 170 * (t[knock] - 0.5))
    k = t >= 0.8
    acc[k, 1] += 30.0 * np.exp(-(t[k] - 0.8) / 0.01) * np.sin(2 * np.pi * 60 * (t[k] - 0.8))
    flagged = (t >= 0.49) & (t < 0.5 + 4 / 170 + 0.02)  # the knock + the firmware's 20 ms ring-down

    def run(inhibit: bool) -> tuple[list[float], int]:
        det = PinchDetector(PinchConfig(mode=mode), native=native)
        times = []
        for ti, a, f in zip(t.tolist(), acc.tolist(), flagged.tolist(), strict=True):
            det.inhibit = inhibit and f
            if det.push(ti, a)[1]:
                times.append(ti)
        return times, det.suppressed

    fired, held = run(False)
    assert held == 0 and len(fired) == 2 and abs(fired[0] - 0.5) < 0.03 and abs(fired[1] - 0.8) < 0.02
    fired, held = run(True)
    assert held == 1 and len(fired) == 1 and abs(fired[0] - 0.8) < 0.02


def test_inhibit_and_suppressed_survive_copy_and_pickle() -> None:
    import copy
    import pickle

    det = PinchDetector(PinchConfig())
    det.inhibit = True
    t, acc = _tap_signal(427.0, [1.0])
    for ti, a in zip(t.tolist(), acc.tolist(), strict=True):
        det.push(ti, a)
    assert det.suppressed == 1 and det.events == 0
    for clone in (copy.deepcopy(det), pickle.loads(pickle.dumps(det))):
        assert clone.inhibit and clone.suppressed == 1 and clone.events == 0
