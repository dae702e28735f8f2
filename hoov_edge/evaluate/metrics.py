"""The paper's metrics over out-of-view windows (numpy only).

Per IMU token (one pose per 8 samples) of every window:

* position error = Euclidean distance between predicted and true wrist position (m; the hand-off frame is
  a rigid transform of the world, so this is the world distance);
* rotation error = the angle between predicted (6D, Gram-Schmidt) and true wrist orientation
  (``geometry.quat_angle``, the paper's MAD).

Aggregates (:func:`summarize`): mean and median over all tokens; the **within-user std** = the standard
deviation of the token errors of each user (body), averaged over users; the error at GRAB / DROP /
COMPOUND pinch events (the token at or after each event); the mean error per out-of-view **interval
duration** (<= 5 s, 5-10 s, > 10 s: what the hand-off lasted, all its tokens) and per **time since
hand-off** bin; and the error-vs-time curve (:func:`error_curve`) with the duration histogram.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as g
from hoov_edge.data.dataset import EVENT_KINDS, WindowSet

DURATION_EDGES = (5.0, 10.0)  # s: interval-duration buckets
SINCE_EDGES = (1.0, 3.0, 5.0, 10.0)  # s: time-since-hand-off buckets

#: The paper's results (Streli et al., CHI 2023) for the model cards' comparison columns.
PAPER = {
    "pos_mean_cm": {"full": 7.77, "120": 9.28, "90": 10.16},
    "pos_median_cm": {"full": 7.00},
    "rot_mean_deg": {"full": 6.50},
}


@dataclass
class TokenErrors:
    """Errors of every token of a window set (concatenated), with what they are grouped by."""

    pos: NDArray[np.float64]  # (K,) m
    rot: NDArray[np.float64]  # (K,) rad
    t_since: NDArray[np.float64]  # (K,) s since hand-off
    window: NDArray[np.int64]  # (K,) window index
    duration: NDArray[np.float64]  # (K,) s, duration of the token's window
    body: NDArray[np.str_]  # (K,)
    event_pos: dict[str, NDArray[np.float64]]  # kind -> (E_kind,) m
    n_windows: int


def token_errors(ws: WindowSet, preds: Sequence[NDArray[np.float64]]) -> TokenErrors:
    """Errors of ``preds`` (one (T/8, 9) array per window of ``ws``) against the window targets."""
    if len(preds) != len(ws):
        raise ValueError(f"{len(preds)} predictions for {len(ws)} windows")
    k = ws.n_tokens
    for i, p in enumerate(preds):
        p = np.asarray(p)
        if p.shape != (int(k[i]), 9):
            raise ValueError(f"window {i}: prediction shape {p.shape}, expected ({int(k[i])}, 9)")
    if len(ws) == 0:
        z = np.zeros(0)
        return TokenErrors(
            z, z, z, np.zeros(0, np.int64), z, np.zeros(0, str), {e: z for e in EVENT_KINDS}, 0
        )
    pred = np.concatenate([np.asarray(p, np.float64) for p in preds])
    y = ws.y.astype(np.float64)
    if not np.all(np.isfinite(pred)):
        raise ValueError("predictions contain NaN/inf")
    pos = np.linalg.norm(pred[:, :3] - y[:, :3], axis=1)
    rot = g.quat_angle(g.sixd_to_quat(pred[:, 3:9]), g.sixd_to_quat(y[:, 3:9]))
    win = np.repeat(np.arange(len(ws)), k)
    dur_w = np.array([float(ws.t_tok[ws.y_off[i + 1] - 1]) if k[i] else 0.0 for i in range(len(ws))])
    body_w = np.array([str(d.get("body", "")) for d in ws.info])
    ev: dict[str, list[float]] = {e: [] for e in EVENT_KINDS}
    for w, j, kind in ws.events.tolist():
        ev[EVENT_KINDS[kind]].append(float(pos[int(ws.y_off[w]) + j]))
    return TokenErrors(
        pos=pos,
        rot=rot,
        t_since=ws.t_tok.astype(np.float64),
        window=win,
        duration=dur_w[win],
        body=body_w[win],
        event_pos={e: np.array(v) for e, v in ev.items()},
        n_windows=len(ws),
    )


def _bucket_names(edges: Sequence[float]) -> list[str]:
    names = [f"<= {edges[0]:g} s"]
    names += [f"{a:g}-{b:g} s" for a, b in itertools.pairwise(edges)]
    return [*names, f"> {edges[-1]:g} s"]


def _buckets(v: NDArray[np.float64], edges: Sequence[float]) -> NDArray[np.int64]:
    return np.searchsorted(np.asarray(edges), v, side="left")


def _cm(v: float) -> float:
    return round(100.0 * v, 3)


def summarize(e: TokenErrors) -> dict[str, Any]:
    """The table row (cm / deg) of one predictor on one window set (strict JSON; NaN-free: empty -> None)."""
    out: dict[str, object] = {"windows": e.n_windows, "tokens": int(e.pos.size)}
    if e.pos.size == 0:
        out.update(pos_mean_cm=None, pos_median_cm=None, pos_within_user_std_cm=None, rot_mean_deg=None)
        return out
    users = np.unique(e.body)
    within = [float(np.std(e.pos[e.body == u])) for u in users]
    out.update(
        pos_mean_cm=_cm(float(np.mean(e.pos))),
        pos_median_cm=_cm(float(np.median(e.pos))),
        pos_within_user_std_cm=_cm(float(np.mean(within))),
        users=int(users.size),
        rot_mean_deg=round(float(np.degrees(np.mean(e.rot))), 3),
        rot_median_deg=round(float(np.degrees(np.median(e.rot))), 3),
    )
    out["by_user"] = {
        str(u): {
            "pos_mean_cm": _cm(float(np.mean(e.pos[e.body == u]))),
            "first_1s_cm": _cm(float(np.mean(e.pos[(e.body == u) & (e.t_since <= 1.0)])))
            if np.any((e.body == u) & (e.t_since <= 1.0))
            else None,
            "tokens": int(np.sum(e.body == u)),
            "first_1s_tokens": int(np.sum((e.body == u) & (e.t_since <= 1.0))),
        }
        for u in users
    }
    out["events_cm"] = {k: (_cm(float(np.mean(v))) if v.size else None) for k, v in e.event_pos.items()}
    out["events_n"] = {k: int(v.size) for k, v in e.event_pos.items()}
    for key, vals, edges in (
        ("by_duration", e.duration, DURATION_EDGES),
        ("by_time_since_handoff", e.t_since, SINCE_EDGES),
    ):
        b = _buckets(vals, edges)
        rows = {}
        for i, name in enumerate(_bucket_names(edges)):
            m = b == i
            rows[name] = {
                "tokens": int(m.sum()),
                "windows": int(np.unique(e.window[m]).size),
                "pos_mean_cm": _cm(float(np.mean(e.pos[m]))) if m.any() else None,
                "rot_mean_deg": round(float(np.degrees(np.mean(e.rot[m]))), 3) if m.any() else None,
            }
        out[key] = rows
    return out


def error_curve(e: TokenErrors, bin_s: float = 0.25, t_max: float | None = None) -> dict[str, object]:
    """Position error (cm) vs time since hand-off in bins of ``bin_s``: mean, median, 5th and 95th
    percentile, token count per bin; plus the histogram of interval durations (windows per bin)."""
    if bin_s <= 0:
        raise ValueError("bin_s must be > 0")
    if e.pos.size == 0:
        return {
            "bin_s": bin_s,
            "t": [],
            "mean": [],
            "median": [],
            "p5": [],
            "p95": [],
            "n": [],
            "durations": [],
        }
    top = float(t_max if t_max is not None else np.max(e.t_since))
    nb = max(1, int(np.ceil(top / bin_s + 1e-9)))
    idx = np.minimum((e.t_since / bin_s).astype(np.int64), nb - 1)
    keep = e.t_since <= top + 1e-9
    mean: list[float | None] = []
    med: list[float | None] = []
    p5: list[float | None] = []
    p95: list[float | None] = []
    n: list[int] = []
    for b in range(nb):
        v = e.pos[(idx == b) & keep] * 100.0
        n.append(int(v.size))
        if v.size:
            mean.append(float(np.mean(v)))
            med.append(float(np.median(v)))
            p5.append(float(np.percentile(v, 5)))
            p95.append(float(np.percentile(v, 95)))
        else:
            mean.append(None)
            med.append(None)
            p5.append(None)
            p95.append(None)
    first = np.r_[True, e.window[1:] != e.window[:-1]]
    durs = e.duration[first]
    dh = np.bincount(np.minimum((durs / bin_s).astype(np.int64), nb - 1), minlength=nb)[:nb]
    return {
        "bin_s": bin_s,
        "t": [round((b + 0.5) * bin_s, 6) for b in range(nb)],
        "mean": mean,
        "median": med,
        "p5": p5,
        "p95": p95,
        "n": n,
        "durations": [int(v) for v in dh],
    }
