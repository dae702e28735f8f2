"""Evaluation (hoov_edge.evaluate): the paper's metrics on known errors, the baselines, the runner, plot."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hoov_edge import geometry as g
from hoov_edge.data.dataset import STEP, WindowSet, concat, session_windows
from hoov_edge.evaluate.baselines import DoubleIntegration, HoldLast, Kinematic, all_baselines
from hoov_edge.evaluate.metrics import error_curve, summarize, token_errors
from hoov_edge.evaluate.plots import plot_error_vs_time
from hoov_edge.evaluate.runner import best_baseline, evaluate, format_table, predict_all
from hoov_edge.fusion.features import X_SLICES
from hoov_edge.sim import SimConfig, simulate_session


def _synthetic(n_win: int = 4, k: int = 40, seed: int = 0) -> WindowSet:
    """Windows with random X/S and targets on a known rotation (identity 6D)."""
    rng = np.random.default_rng(seed)
    parts = []
    for i in range(n_win):
        y = np.zeros((k, 9), np.float32)
        y[:, :3] = rng.normal(0, 0.2, (k, 3))
        y[:, 3:] = g.quat_to_6d(g.quat_identity())
        parts.append(
            WindowSet(
                x=rng.normal(0, 1, (k * STEP, 21)).astype(np.float32),
                x_off=np.array([0, k * STEP]),
                s=rng.normal(0, 1, (1, 5, 18)).astype(np.float32),
                y=y,
                y_off=np.array([0, k]),
                t_tok=((np.arange(k) + 1) * STEP / 427.0).astype(np.float32),
                frames=np.array([[0, 0, 0, 1, 0, 0, 0]], float),
                events=np.array([[0, 5, i % 3]]),
                info=[{"body": f"b{i % 2}", "source": f"w{i}"}],
            )
        )
    return concat(parts)


def test_metrics_on_known_errors() -> None:
    ws = _synthetic()
    perfect = [ws.window(i).target.astype(np.float64) for i in range(len(ws))]
    r = summarize(token_errors(ws, perfect))
    assert r["pos_mean_cm"] == 0 and r["rot_mean_deg"] < 1e-3 and r["pos_within_user_std_cm"] == 0
    # 10 cm along x everywhere, rotation 20 deg about y
    q = g.quat_from_axis_angle(np.array([0.0, 1.0, 0.0]), np.radians(20.0))
    off = []
    for p in perfect:
        p = p.copy()
        p[:, 0] += 0.10
        p[:, 3:] = g.quat_to_6d(q)
        off.append(p)
    e = token_errors(ws, off)
    r = summarize(e)
    assert r["pos_mean_cm"] == pytest.approx(10.0, abs=1e-3) and r["pos_median_cm"] == pytest.approx(
        10.0, abs=1e-3
    )
    assert r["rot_mean_deg"] == pytest.approx(20.0, abs=1e-3)
    assert r["events_cm"]["grab"] == pytest.approx(10.0, abs=1e-3) and r["events_n"]["drop"] == 1
    assert r["by_duration"]["<= 5 s"]["windows"] == 4 and r["by_duration"]["> 10 s"]["pos_mean_cm"] is None
    # within-user std: one user with errors 0 and 0.2 m -> std 10 cm; the other user 0
    grow = [p.copy() for p in perfect]
    grow[0][:, 0] += 0.2  # body b0 (windows 0, 2): window 0 off by 20 cm, window 2 exact
    r = summarize(token_errors(ws, grow))
    assert r["pos_within_user_std_cm"] == pytest.approx((10.0 + 0.0) / 2, abs=1e-3)
    c = error_curve(e, bin_s=0.25)
    assert sum(c["n"]) == ws.total_tokens and sum(c["durations"]) == len(ws)
    assert all(m is None or m == pytest.approx(10.0, abs=1e-3) for m in c["mean"])
    with pytest.raises(ValueError, match="prediction shape"):
        token_errors(ws, [p[:-1] for p in perfect])
    with pytest.raises(ValueError, match="NaN"):
        token_errors(ws, [p * np.nan for p in perfect])


@pytest.fixture(scope="module")
def real_windows() -> WindowSet:
    return session_windows(simulate_session(31, SimConfig(duration=14.0)), source="s31")


@pytest.fixture(scope="module")
def ideal_windows() -> WindowSet:
    return session_windows(simulate_session(32, SimConfig(duration=14.0, ideal=True)), source="s32")


def test_baselines_sanity(real_windows: WindowSet, ideal_windows: WindowSet) -> None:
    ws = real_windows
    hold = predict_all(HoldLast(), ws)
    kin = predict_all(Kinematic(), ws)
    di = predict_all(DoubleIntegration(), ws)
    for i, w in enumerate(ws):
        assert hold[i].shape == kin[i].shape == di[i].shape == (w.n_tokens, 9)
        np.testing.assert_allclose(hold[i][:, :3], np.broadcast_to(w.s[-1, :3], (w.n_tokens, 3)), atol=1e-6)
        # rotation of every baseline = the EKF wrist orientation at the token's last sample
        np.testing.assert_allclose(hold[i][:, 3:], w.x[STEP - 1 :: STEP, X_SLICES["wrist_rot"]], atol=1e-6)
    # hold-last is ~exact right after the hand-off on ideal data (no latency / noise): the first token
    first = [
        np.linalg.norm(p[0, :3] - w.target[0, :3])
        for p, w in zip(predict_all(HoldLast(), ideal_windows), ideal_windows, strict=True)
    ]
    assert np.median(first) < 0.03
    # kinematic starts at the last tracked position (the elbow is fixed so that p(0) = p0)
    x0 = real_windows.window(0)
    z = x0.x.copy()
    z[:, X_SLICES["wrist_rot"]] = z[0, X_SLICES["wrist_rot"]]  # no rotation -> the wrist stays put
    np.testing.assert_allclose(
        Kinematic()(z, x0.s)[:, :3], np.broadcast_to(x0.s[-1, :3], (x0.n_tokens, 3)), atol=1e-6
    )
    # double integration with zero acceleration and a still start = hold-last
    z[:, X_SLICES["acc"]] = 0.0
    s_still = x0.s.copy()
    s_still[-2] = s_still[-1]
    np.testing.assert_allclose(
        DoubleIntegration()(z, s_still)[:, :3], HoldLast()(z, s_still)[:, :3], atol=1e-9
    )
    with pytest.raises(ValueError):
        HoldLast()(np.zeros((16, 20)), x0.s)
    with pytest.raises(ValueError):
        Kinematic(forearm=3.0)


def test_evaluate_report_table_and_plot(real_windows: WindowSet, tmp_path: Path) -> None:
    base = all_baselines()
    sets = {"full": real_windows, "90": real_windows.subset(range(min(2, len(real_windows))))}
    rep = evaluate(base, sets)
    import json

    json.dumps(rep, allow_nan=False)  # strict JSON
    res = rep["fovs"]["full"]["results"]
    assert set(res) == {"hold-last", "kinematic", "double-integration"}
    assert res["hold-last"]["pos_mean_cm"] > 0 and res["hold-last"]["windows"] == len(real_windows)
    bb = best_baseline(res, list(base))
    assert bb is not None and bb[1] == min(r["pos_mean_cm"] for r in res.values())
    table = format_table(rep, list(base))
    assert "| hold-last |" in table and "paper (HOOV, real data) | 7.77" in table and "FOV 90" in table
    png = plot_error_vs_time(rep, tmp_path / "p.png", fov="full", predictors=["hold-last", "kinematic"])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000
    with pytest.raises(ValueError, match="not in the report"):
        plot_error_vs_time(rep, tmp_path / "q.png", fov="60")
