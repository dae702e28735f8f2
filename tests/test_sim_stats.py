"""Realism statistics helpers and the ``sim-stats`` command."""

from __future__ import annotations

import numpy as np
import pytest

from hoov_edge.cli import main
from hoov_edge.sim import SimConfig, simulate_session
from hoov_edge.sim.stats import out_of_view, pinch_counts, reach_table, runs


def test_runs_measures_true_stretches() -> None:
    t = np.arange(10) * 0.1
    m = np.array([1, 1, 0, 0, 1, 1, 1, 0, 0, 1], bool)
    np.testing.assert_allclose(runs(m, t), [0.2, 0.3, 0.1])
    assert runs(np.zeros(0, bool), np.zeros(0)).size == 0


@pytest.fixture(scope="module")
def sess():
    return simulate_session(40, SimConfig(duration=30.0))


def test_reach_table_matches_minimum_jerk_shape(sess) -> None:
    rows = reach_table(sess)
    assert len(rows) >= 5
    ratio = np.median([r["peak_over_mean"] for r in rows if not r["fast"]])
    assert 1.7 < ratio < 2.3  # min-jerk: 1.875; skewed profiles a little higher
    tpk = np.median([r["t_peak_frac"] for r in rows if not r["fast"]])
    assert 0.3 < tpk < 0.55
    assert max(r["peak_speed"] for r in rows) < 4.0


def test_out_of_view_and_pinch_counts(sess) -> None:
    full, narrow = out_of_view(sess, "full"), out_of_view(sess, 60)
    assert narrow.sum() > full.sum()
    c = pinch_counts(sess)
    assert c.pinches > 0 and 0 <= c.hits <= c.pinches and c.false_events <= c.events


def test_sim_stats_command(capsys) -> None:
    assert main(["sim-stats", "--sessions", "1", "--duration", "15", "--no-ekf"]) == 0
    out = capsys.readouterr().out
    assert "out-of-view intervals" in out and "reaches" in out and "recall" in out
