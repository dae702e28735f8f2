"""Clock model (lower-envelope offset + drift) and the device timeline's loss accounting."""

from __future__ import annotations

import numpy as np
import pytest

from hoov_edge.transport.clock import ClockModel, DeviceTimeline

RATE = 427.0
PERIOD_NS = round(1e9 / RATE)


def _stream(seconds: float, drift: float, offset: float, jitter_ms: float, seed: int = 0, n: int = 4):
    """Yield (index, t0_ticks, host_recv, true_host_times) for batches of a drifting device."""
    rng = np.random.default_rng(seed)
    nb = int(seconds * RATE / n)
    for b in range(nb):
        idx = b * n
        dev_t0 = 12.0 + idx * PERIOD_NS * 1e-9  # device seconds, starts at an arbitrary 12 s
        dev = dev_t0 + np.arange(n) * PERIOD_NS * 1e-9
        true_host = offset + (1.0 + drift) * dev
        # receive: after the last sample, + 0.3 ms minimum + exponential jitter (+ rare 30 ms stalls)
        delay = 3e-4 + rng.exponential(jitter_ms * 1e-3)
        if rng.random() < 0.01:
            delay += 0.03
        yield idx, round(dev_t0 * 1e6) % (1 << 32), float(true_host[-1] + delay), true_host


def test_clock_follows_lower_envelope_with_drift() -> None:
    cm = ClockModel()
    drift, offset = 150e-6, 1000.0
    errs = []
    for i, (_, t0, recv, true_host) in enumerate(_stream(60.0, drift, offset, jitter_ms=4.0)):
        dev_last = t0 * 1e-6 + 3 * PERIOD_NS * 1e-9
        cm.observe(dev_last, recv)
        if i > 400:  # after ~4 s
            errs.append(cm.to_host(dev_last) - true_host[-1])
    errs = np.asarray(errs)
    # the model sits at the minimum delay (0.3 ms) above the truth, never below by more than noise
    assert np.median(np.abs(errs - 3e-4)) < 2e-4, np.median(errs)
    assert np.max(np.abs(errs)) < 2e-3
    assert cm.drift == pytest.approx(drift, abs=20e-6)


def test_one_late_packet_does_not_move_the_model() -> None:
    cm = ClockModel()
    for k in range(2000):
        cm.observe(k * 0.01, 5.0 + k * 0.01 + 0.001)
    before = cm.to_host(20.0)
    cm.observe(20.0, 5.0 + 20.0 + 0.5)  # half a second late
    assert cm.to_host(20.0) == pytest.approx(before, abs=1e-9)


def test_timeline_counts_losses_duplicates_and_unwraps() -> None:
    tl = DeviceTimeline(tick_ns=1000)
    n = 4
    # device time close to the u32 wrap (71.6 min of us) and sample index close to 2^32
    t_ticks = (1 << 32) - 20_000
    idx = (1 << 32) - 10
    host = 100.0
    outs = []
    seq = 65530
    for b in range(30):
        if b == 10:  # two batches lost on the link (8 samples, 2 seq numbers)
            idx = (idx + 2 * n) % (1 << 32)
            t_ticks = (t_ticks + 2 * n * PERIOD_NS // 1000) % (1 << 32)
            seq = (seq + 2) % 65536
        out = tl.add_batch(idx, n, t_ticks, PERIOD_NS, host + b * n / RATE + 0.001, seq=seq)
        assert out is not None
        outs.append(out)
        if b == 20:  # a duplicate of the same batch
            assert tl.add_batch(idx, n, t_ticks, PERIOD_NS, host + b * n / RATE + 0.002, seq=seq) is None
        idx = (idx + n) % (1 << 32)
        t_ticks = (t_ticks + n * PERIOD_NS // 1000) % (1 << 32)
        seq = (seq + 1) % 65536
    h = tl.health
    assert h.lost_samples == 8 and h.lost_frames == 2 and h.duplicates == 1
    assert h.samples == 30 * n
    all_idx = np.concatenate([o.index for o in outs])
    assert np.all(np.diff(all_idx) >= 1) and all_idx[-1] - all_idx[0] == 30 * n - 1 + 8
    host_t = np.concatenate([o.host_t for o in outs])
    assert np.all(np.diff(host_t) > 0)
    dev_t = np.concatenate([o.device_t for o in outs])
    assert np.all(np.diff(dev_t) > 0)  # unwrapped across the 2^32 us wrap
    assert tl.sample_rate_host == pytest.approx(RATE, rel=1e-3)
    assert h.loss == pytest.approx(8 / (30 * n + 8))


def test_stream_start_and_large_gap_restart_the_timeline() -> None:
    tl = DeviceTimeline()
    for b in range(10):
        tl.add_batch(b * 4, 4, b * 4 * 2342, PERIOD_NS, 10.0 + b * 0.0094)
    out = tl.add_batch(0, 4, 5_000_000, PERIOD_NS, 20.0, stream_start=True)
    assert out is not None and tl.health.restarts == 1 and out.gap == 0
    # a 100 s jump in the index is not "loss", it is a new stream
    out = tl.add_batch(4 + int(100 * RATE), 4, 5_000_000 + 100_000_000, PERIOD_NS, 120.0)
    assert out is not None and tl.health.restarts == 2 and tl.health.lost_samples == 0


@pytest.mark.parametrize("identity", [False, True])
def test_timeline_host_times_equal_the_array_formula(identity: bool) -> None:
    """The per-batch float path gives bit for bit what the array form of the same rule gives:
    host = max(min(clock(t0 + k period), receive time), previous + 1 us (k + 1))."""
    from hoov_edge.transport.clock import IdentityClock

    clock = IdentityClock(3.25) if identity else ClockModel()
    twin = IdentityClock(3.25) if identity else ClockModel()
    tl = DeviceTimeline(tick_ns=1000, clock=clock)
    last = -np.inf
    rng = np.random.default_rng(4)
    for b, (idx, t0, recv, _) in enumerate(_stream(20.0, 90e-6, 50.0, jitter_ms=3.0, seed=2)):
        if b % 97 == 5:
            recv -= 0.004  # early: the cap at the receive time bites
        if b % 131 == 7:
            recv += rng.uniform(0.05, 0.2)  # a stall
        out = tl.add_batch(idx, 4, t0, PERIOD_NS, recv)
        assert out is not None
        k = np.arange(4, dtype=np.float64)
        dev = t0 * tl.tick_s + k * (PERIOD_NS * 1e-9)  # the old array form, verbatim
        twin.observe(float(dev[-1]), recv)
        want = np.asarray(twin.to_host(dev), dtype=np.float64)
        if not identity:
            want = np.minimum(want, recv)
        want = np.maximum(want, last + 1e-6 * (k + 1))
        last = float(want[-1])
        assert np.array_equal(out.device_t, dev) and np.array_equal(out.host_t, want), b
        assert np.array_equal(out.index, np.arange(idx, idx + 4)) and out.n == 4
