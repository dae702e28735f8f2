"""Realism statistics of simulated sessions (``hoov-edge sim-stats``): reaches, out-of-view intervals,
tracking, pinch score, and the fusion EKF's orientation error next to its error on BROAD.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hoov_edge.data.session import Session, orientation_eval_arrays
from hoov_edge.sim.headset import tracked_for_fov
from hoov_edge.sim.pinch import HOOV_THRESHOLD, hoov_score

F64 = NDArray[np.float64]
OOV_BINS = (0.0, 1.0, 2.0, 3.0, 5.0, 10.0, 30.0, np.inf)


def runs(mask: NDArray[np.bool_], t: F64) -> F64:
    """Durations (s) of the runs of True in ``mask`` sampled at times ``t`` (runs cut by the ends are
    included)."""
    if mask.size == 0:
        return np.zeros(0)
    m = np.concatenate([[False], mask, [False]]).astype(np.int8)
    d = np.diff(m)
    starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    return t[ends] - t[starts] + dt


def reach_table(s: Session) -> list[dict[str, float]]:
    """Per reach label: planned duration, straight distance, peak and mean wrist speed, the peak/mean
    ratio and the time of the peak as a fraction of the duration (ground truth, world frame)."""
    if s.gt is None:
        return []
    t, p = s.gt.t, s.gt.wrist_pos
    v = np.linalg.norm(np.gradient(p, t, axis=0), axis=1)
    out = []
    for lab in s.labels:
        if lab.kind != "reach" or lab.t1 > t[-1]:
            continue
        i0, i1 = np.searchsorted(t, lab.t0), np.searchsorted(t, lab.t1)
        if i1 - i0 < 10:
            continue
        seg = v[i0:i1]
        k = int(np.argmax(seg))
        out.append(
            {
                "duration": lab.t1 - lab.t0,
                "distance": float(np.linalg.norm(p[i1] - p[i0])),
                "peak_speed": float(seg[k]),
                "mean_speed": float(np.mean(seg)),
                "peak_over_mean": float(seg[k] / max(np.mean(seg), 1e-9)),
                "t_peak_frac": float((t[i0 + k] - t[i0]) / (t[i1] - t[i0])),
                "fast": float(bool(lab.data.get("fast", False))),
            }
        )
    return out


def out_of_view(s: Session, fov: float | str) -> F64:
    """Durations of the intervals the hand is not tracked under ``fov``."""
    return runs(~tracked_for_fov(s, fov), s.hand.t)


def _detector(t: F64, acc: F64, mode: str = "reference") -> tuple[F64, NDArray[np.bool_], str]:
    try:
        from hoov_edge.fusion.pinch import PinchConfig, detect_pinches
    except ImportError:  # fusion absent: the paper's bare score with a 0.2 s refractory period
        c = hoov_score(acc)
        above = c > HOOV_THRESHOLD
        ev = above & ~np.concatenate([[False], above[:-1]])
        return c, ev, "hoov_edge.sim.pinch.hoov_score"
    c, ev = detect_pinches(t, acc, PinchConfig().with_mode(mode))
    return c, ev, f"hoov_edge.fusion.pinch.detect_pinches, mode {mode}"


@dataclass
class PinchCounts:
    pinches: int = 0
    hits: int = 0
    events: int = 0
    false_events: int = 0
    false_in_negatives: int = 0
    negatives: int = 0
    negatives_fired: int = 0
    minutes: float = 0.0
    detector: str = ""
    scores: list[float] = field(default_factory=list)


def pinch_counts(
    s: Session, acc: F64 | None = None, counts: PinchCounts | None = None, mode: str = "reference"
) -> PinchCounts:
    c = counts or PinchCounts()
    t = s.imu.t
    score, ev, c.detector = _detector(t, s.imu.acc if acc is None else acc, mode)
    ev_t = t[ev]
    pin = [lab.t0 for lab in s.labels if lab.kind == "pinch" and lab.t0 < t[-1] - 0.2]
    matched = np.zeros(ev_t.shape[0], bool)
    for tp in pin:
        w = (ev_t >= tp - 0.02) & (ev_t <= tp + 0.12)
        c.hits += int(w.any())
        matched |= w
        i0, i1 = np.searchsorted(t, tp), np.searchsorted(t, tp + 0.08)
        c.scores.append(float(score[i0:i1].max()) if i1 > i0 else 0.0)
    c.pinches += len(pin)
    c.events += int(ev_t.shape[0])
    c.false_events += int((~matched).sum())
    for lab in s.labels:
        if lab.kind == "negative" and lab.t1 < t[-1]:
            inside = (ev_t >= lab.t0) & (ev_t <= lab.t1 + 0.05) & ~matched
            c.negatives += 1
            c.negatives_fired += int(inside.any())
            c.false_in_negatives += int(inside.sum())
    c.minutes += (t[-1] - t[0]) / 60.0
    return c


def ekf_errors(s: Session) -> dict[str, float] | None:
    """The fusion EKF's BROAD-style errors on a session (None where hoov_edge.fusion is absent)."""
    try:
        from hoov_edge.fusion.broad import orientation_errors
        from hoov_edge.fusion.ekf import quat_seq
    except ImportError:
        return None
    t, g, a, q, m = orientation_eval_arrays(s)
    return orientation_errors(quat_seq(t, g, a), q, m).to_dict()


def vqf_errors(s: Session) -> dict[str, float] | None:
    """The same measures for VQF 6D (Laidig & Seel; dev dependency ``vqf``) as a reference filter."""
    try:
        from vqf import VQF

        from hoov_edge import geometry as geo
        from hoov_edge.fusion.broad import orientation_errors
    except ImportError:
        return None
    t, g, a, q, m = orientation_eval_arrays(s)
    out = VQF(float(np.median(np.diff(t)))).updateBatch(np.ascontiguousarray(g), np.ascontiguousarray(a))
    q_est = geo.quat_mul(geo.Q_ZUP_TO_YUP, out["quat6D"])  # VQF's reference frame is z up
    return orientation_errors(q_est, q, m).to_dict()


def broad_errors(paths: Iterable[Path]) -> list[tuple[str, dict[str, float]]]:
    try:
        from hoov_edge.fusion.broad import orientation_errors, read_broad
        from hoov_edge.fusion.ekf import quat_seq
    except ImportError:
        return []
    out = []
    for p in sorted(paths):
        t, g, a, q, m = read_broad(p)
        out.append((p.name, orientation_errors(quat_seq(t, g, a), q, m).to_dict()))
    return out


def _pct(x: Sequence[float] | F64, q: float) -> float:
    return float(np.percentile(np.asarray(x, dtype=np.float64), q)) if len(x) else float("nan")


def report(sessions: Sequence[Session], broad: Sequence[Path] = (), ekf: bool = True) -> str:
    """The realism figures as text (see docs/sim.md)."""
    lines: list[str] = []
    reaches = [r for s in sessions for r in reach_table(s)]
    minutes = sum(s.duration for s in sessions) / 60.0
    lines.append(f"sessions: {len(sessions)}, {minutes:.1f} min, {len(reaches)} reaches")
    if reaches:
        arr = {k: np.array([r[k] for r in reaches]) for k in reaches[0]}
        norm = arr["fast"] == 0
        lines.append("reaches (normal | fast):")
        for k in ("duration", "distance", "peak_speed", "peak_over_mean", "t_peak_frac"):
            a, b = arr[k][norm], arr[k][~norm]
            lines.append(
                f"  {k:15s} median {_pct(a, 50):6.3f} [p10 {_pct(a, 10):6.3f}, p90 {_pct(a, 90):6.3f}]"
                f" | median {_pct(b, 50):6.3f} [p90 {_pct(b, 90):6.3f}]"
            )
        d, mt = arr["distance"][norm], arr["duration"][norm]
        sel = d > 0.05
        if sel.sum() > 5:
            idx = np.log2(d[sel] / 0.08 + 1.0)
            b, a = np.polyfit(idx, mt[sel], 1)
            lines.append(f"  Fitts fit MT = {a:.3f} + {b:.3f} log2(D/0.08+1) s (normal reaches, D > 5 cm)")
    speeds = np.concatenate(
        [
            np.linalg.norm(np.gradient(s.gt.wrist_pos, s.gt.t, axis=0), axis=1)
            for s in sessions
            if s.gt is not None
        ]
    )
    lines.append(
        f"wrist speed over all samples: median {_pct(speeds, 50):.3f}, p95 {_pct(speeds, 95):.3f},"
        f" max {np.max(speeds):.2f} m/s"
    )
    lines.append("out-of-view intervals (hand untracked), share of intervals per duration bin [s]:")
    head = "  FOV    n    tracked  " + " ".join(
        f"{lo:g}-{hi:g}".rjust(7) if np.isfinite(hi) else f">{lo:g}".rjust(7)
        for lo, hi in itertools.pairwise(OOV_BINS)
    )
    lines.append(head + "   <3 s  median")
    for fov in ("full", 120, 90):
        d = np.concatenate([out_of_view(s, fov) for s in sessions])
        d = d[d > 0.05]  # single-frame drop-outs are not interactions
        tracked = float(np.mean(np.concatenate([tracked_for_fov(s, fov) for s in sessions])))
        hist = np.histogram(d, bins=np.asarray(OOV_BINS))[0] / max(1, d.size)
        lines.append(
            f"  {fov!s:5s} {d.size:4d}  {tracked:7.3f}  "
            + " ".join(f"{h:7.3f}" for h in hist)
            + f"  {np.mean(d < 3.0):5.3f}  {_pct(d, 50):5.2f}"
        )
    for mode in ("reference", "gated", "transient"):
        pc = PinchCounts()
        for s in sessions:
            pinch_counts(s, counts=pc, mode=mode)
        if not pc.pinches:
            continue
        lines.append(f"pinch detector ({pc.detector}) on the simulated accelerometer:")
        lines.append(
            f"  recall {pc.hits}/{pc.pinches} = {pc.hits / pc.pinches:.3f}; events {pc.events}, not at a"
            f" pinch {pc.false_events} ({pc.false_events / max(pc.minutes, 1e-9):.2f}/min), precision"
            f" {1 - pc.false_events / max(pc.events, 1):.3f}"
        )
        lines.append(
            f"  hard negatives (fast reaches, flicks): {pc.negatives_fired}/{pc.negatives} fired"
            f" ({pc.false_in_negatives} events); score at pinches median {_pct(pc.scores, 50):.1f},"
            f" p10 {_pct(pc.scores, 10):.1f} m/s^2"
        )

    if ekf:
        errs = [e for s in sessions if (e := ekf_errors(s)) is not None]
        if errs:
            inc = np.array([e["inclination_rms_deg"] for e in errs])
            hd = np.array([e["heading_rms_deg"] for e in errs])
            lines.append("fusion EKF (hoov_edge.fusion.ekf.quat_seq), BROAD error measures, RMS deg:")
            lines.append(
                f"  simulated sessions: inclination median {_pct(inc, 50):.2f} (p90 {_pct(inc, 90):.2f}),"
                f" heading median {_pct(hd, 50):.2f} (p90 {_pct(hd, 90):.2f})"
            )
            ref = [e for s in sessions if (e := vqf_errors(s)) is not None]
            if ref:
                inc = np.array([e["inclination_rms_deg"] for e in ref])
                hd = np.array([e["heading_rms_deg"] for e in ref])
                lines.append(
                    f"  (reference VQF 2.1.2 on the same sessions: inclination median {_pct(inc, 50):.2f},"
                    f" heading median {_pct(hd, 50):.2f})"
                )
            for name, e in broad_errors(broad):
                lines.append(
                    f"  BROAD {name:48s} inclination {e['inclination_rms_deg']:6.2f} heading"
                    f" {e['heading_rms_deg']:6.2f}"
                )
        else:
            lines.append("fusion EKF: hoov_edge.fusion not importable, skipped")
    return "\n".join(lines)


def physics_check(seed: int = 5, duration: float = 12.0) -> dict[str, float]:
    """Consistency figures on a noise-free session: gyro integration (trapezoid + coning correction)
    from the true start orientation vs the true orientation after 10 s (deg), and the double integral
    of the specific force (+ gravity, rotated to the world) vs the true position after 1 s (mm, worst
    of several 1 s windows), and the still-sensor reading."""
    from hoov_edge import geometry as geo
    from hoov_edge.sim.generator import SimConfig, simulate_motion, simulate_session
    from hoov_edge.sim.imu import GRAVITY

    cfg = SimConfig(duration=duration, ideal=True, pinch_transients=False)
    s = simulate_session(seed, cfg)
    _, motion, _ = simulate_motion(seed, cfg)
    assert s.gt is not None and s.gt.imu_quat is not None and s.gt.imu_pos is not None
    t, w = s.imu.t, s.imu.gyro
    n = int(np.searchsorted(t, 10.0))
    q = s.gt.imu_quat[0]
    for k in range(n):
        dt = t[k + 1] - t[k]
        rv = 0.5 * (w[k] + w[k + 1]) * dt + np.cross(w[k], w[k + 1]) * dt * dt / 12.0
        q = geo.quat_mul(q, geo.quat_from_rotvec(rv))
    gyro_err = float(np.degrees(geo.quat_angle(q, s.gt.imu_quat[n])))
    device = s.meta["device"]
    assert isinstance(device, dict)
    r = np.array(device["mount_offset_forearm_m"])
    worst = 0.0
    for t0 in np.arange(0.5, duration - 1.5, 1.0):
        i0, i1 = int(np.searchsorted(t, t0)), int(np.searchsorted(t, t0 + 1.0))
        kin = motion.kinematics(t[i0 : i0 + 1])
        v0 = kin.forearm.v[0] + np.cross(kin.forearm.w[0], kin.forearm.R[0] @ r)
        aw = np.einsum("nij,nj->ni", geo.quat_to_matrix(s.gt.imu_quat[i0 : i1 + 1]), s.imu.acc[i0 : i1 + 1])
        aw = aw + GRAVITY
        dt = np.diff(t[i0 : i1 + 1])[:, None]
        v = np.vstack([v0, v0 + np.cumsum(0.5 * (aw[1:] + aw[:-1]) * dt, axis=0)])
        dp = 0.5 * (v[1:] + v[:-1]) * dt - (aw[1:] - aw[:-1]) * dt**2 / 12.0
        p = s.gt.imu_pos[i0] + np.sum(dp, axis=0)
        worst = max(worst, float(np.linalg.norm(p - s.gt.imu_pos[i1])))
    return {
        "gyro_integration_error_deg_10s": gyro_err,
        "max_gyro_rad_s": float(np.abs(w).max()),
        "double_integration_error_mm_1s_worst": 1e3 * worst,
    }
