"""Headset streams: head pose at ~72 Hz, hand (wrist) tracking only inside the tracking FOV.

Tracking FOV model (an assumption, documented in docs/sim.md): a box in the head frame's azimuth /
elevation of the hand centre (wrist + R (0, -0.08, 0)): ``|az| <= H/2`` and ``-0.5 H <= el <= 0.36 H``
for a horizontal FOV ``H`` (deg); 'full' is the Quest 2-like H = 140 deg (> 120). Within ``edge_deg``
of the border the hand is tracked with probability falling linearly to 0 at the border (drop-outs near
the edge, drawn from a temporally correlated uniform variate ``edge_u`` so drop-outs come in bursts);
after being lost the tracker needs ``reacquire_s`` of visibility to report the hand again; hands closer
than 12 cm to the headset are not tracked.

Everything that depends on the FOV is re-derived from the stored per-frame ``azimuth``, ``elevation``
and ``edge_u`` by :func:`tracked_for_fov`, so FOV augmentation needs no re-simulation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as geo
from hoov_edge.data.session import HandStream, PoseStream, Session

F64 = NDArray[np.float64]

FULL_FOV_DEG = 140.0
FOV_PRESETS: dict[str, float] = {"full": FULL_FOV_DEG, "120": 120.0, "90": 90.0}
FOV_RANGE = (40.0, 180.0)
HAND_CENTRE = np.array([0.0, -0.08, 0.0])  # wrist frame, m
HEADSET_RATE = 72.0  # Hz


@dataclass(frozen=True)
class FovSpec:
    horizontal_deg: float
    up_deg: float
    down_deg: float
    edge_deg: float = 6.0
    reacquire_s: float = 0.08
    min_dist_m: float = 0.12

    def to_meta(self) -> dict[str, object]:
        return {
            "horizontal_deg": self.horizontal_deg,
            "up_deg": self.up_deg,
            "down_deg": self.down_deg,
            "edge_deg": self.edge_deg,
            "reacquire_s": self.reacquire_s,
        }


def fov_spec(fov: float | str) -> FovSpec:
    """'full' (= 140 deg), '120', '90', or a horizontal FOV in degrees within [40, 180]."""
    if isinstance(fov, str):
        key = fov.strip().lower()
        if key in FOV_PRESETS:
            h = FOV_PRESETS[key]
        else:
            try:
                h = float(key)
            except ValueError:
                raise ValueError(f"FOV must be 'full' or degrees in {FOV_RANGE}, got {fov!r}") from None
    else:
        h = float(fov)
    if not math.isfinite(h) or not FOV_RANGE[0] <= h <= FOV_RANGE[1]:
        raise ValueError(
            f"FOV must be 'full' or degrees in [{FOV_RANGE[0]:g}, {FOV_RANGE[1]:g}], got {fov!r}"
        )
    return FovSpec(h, 0.36 * h, 0.5 * h)


def hand_angles(head_pos: F64, head_quat: F64, hand_pos: F64) -> tuple[F64, F64, F64]:
    """Azimuth (+ = right), elevation (+ = up) in rad, and distance of points in the head frame."""
    v = geo.quat_rotate(geo.quat_conj(head_quat), hand_pos - head_pos)
    az = np.arctan2(v[:, 0], -v[:, 2])
    el = np.arctan2(v[:, 1], np.hypot(v[:, 0], v[:, 2]))
    return az, el, np.linalg.norm(v, axis=1)


def visible(az: F64, el: F64, edge_u: F64, spec: FovSpec, dist: F64 | None = None) -> NDArray[np.bool_]:
    """Per-frame visibility (before the re-acquisition delay)."""
    a, e = np.degrees(az), np.degrees(el)
    margin = np.minimum(np.minimum(spec.horizontal_deg / 2 - np.abs(a), spec.up_deg - e), e + spec.down_deg)
    p = np.clip(margin / spec.edge_deg, 0.0, 1.0)
    vis = edge_u < p
    if dist is not None:
        vis &= dist >= spec.min_dist_m
    return vis


def _reacquire(vis: NDArray[np.bool_], t: F64, delay: float) -> NDArray[np.bool_]:
    """A frame is tracked when it and every frame of the last ``delay`` seconds were visible (the
    hand is tracked from the start if visible there)."""
    if vis.size == 0 or delay <= 0:
        return vis.copy()
    idx = np.arange(vis.size)
    last_false = np.maximum.accumulate(np.where(~vis, idx, -1))
    since = np.where(last_false >= 0, t - t[np.maximum(last_false, 0)], np.inf)
    return vis & (since >= delay)


def tracked_from_angles(
    t: F64, az: F64, el: F64, edge_u: F64, fov: float | str | FovSpec, dist: F64 | None = None
) -> NDArray[np.bool_]:
    spec = fov if isinstance(fov, FovSpec) else fov_spec(fov)
    return _reacquire(visible(az, el, edge_u, spec, dist), t, spec.reacquire_s)


def tracked_for_fov(session: Session, fov: float | str) -> NDArray[np.bool_]:
    """The hand stream's tracked flags for another tracking FOV, from the same motion (cheap)."""
    h = session.hand
    if h.azimuth is None or h.elevation is None or h.edge_u is None:
        raise ValueError("session has no hand azimuth/elevation/edge_u (not a simulated session)")
    return tracked_from_angles(h.t, h.azimuth, h.elevation, h.edge_u, fov)


def session_for_fov(session: Session, fov: float | str) -> Session:
    """A copy of ``session`` whose hand stream and meta describe tracking FOV ``fov``."""
    spec = fov_spec(fov)
    hand = replace(session.hand, tracked=tracked_for_fov(session, fov))
    meta = dict(session.meta)
    meta["fov"] = {"name": str(fov), **spec.to_meta()}
    return replace(session, hand=hand, meta=meta)


def correlated_uniform(rng: np.random.Generator, n: int, tau_frames: float = 8.0) -> F64:
    """AR(1) Gaussian (unit variance) mapped through the normal CDF: uniform marginals, bursts."""
    if n == 0:
        return np.zeros(0)
    a = math.exp(-1.0 / tau_frames)
    e = rng.normal(0, math.sqrt(1 - a * a), n)
    z = np.empty(n)
    z[0] = rng.normal()
    for i in range(1, n):  # n ~ 72 per second: cheap
        z[i] = a * z[i - 1] + e[i]
    erf = np.frompyfunc(math.erf, 1, 1)
    u = erf(z / math.sqrt(2.0))
    assert isinstance(u, np.ndarray)  # an array in, an object array out
    return 0.5 * (1.0 + u.astype(np.float64))


@dataclass
class HeadsetParams:
    rate: float = HEADSET_RATE
    ts_jitter: float = 0.6e-3  # s, host timestamp jitter
    drop_prob: float = 0.005  # lost headset frames
    head_pos_noise: float = 0.0005  # m
    head_rot_noise: float = float(np.radians(0.05))
    hand_latency: tuple[float, float] = (0.02, 0.045)  # s, per-session range
    hand_latency_jitter: float = 0.004  # s
    hand_pos_noise: float = 0.003  # m, white
    hand_pos_drift: float = 0.003  # m, slow
    hand_rot_noise: float = float(np.radians(1.5))


def frame_times(
    rng: np.random.Generator, t0: float, t1: float, p: HeadsetParams, ideal: bool
) -> tuple[F64, F64]:
    """(true frame instants, reported timestamps) at ~``p.rate`` with jitter and drop-outs."""
    n = int(np.floor((t1 - t0) * p.rate))
    t = t0 + (np.arange(n) + 0.5) / p.rate
    if ideal:
        return t, t.copy()
    keep = rng.random(n) >= p.drop_prob
    t = t[keep]
    rep = np.maximum.accumulate(t + rng.normal(0, p.ts_jitter, t.shape[0]))
    return t, rep


def noisy_pose(rng: np.random.Generator, pos: F64, quat: F64, sp: float, sr: float) -> tuple[F64, F64]:
    n = pos.shape[0]
    p = pos + rng.normal(0, sp, (n, 3))
    q = geo.quat_normalize(geo.quat_mul(quat, geo.quat_from_rotvec(rng.normal(0, sr, (n, 3)))))
    return p, q


def make_head_stream(
    rng: np.random.Generator, t_rep: F64, pos: F64, quat: F64, p: HeadsetParams, ideal: bool
) -> PoseStream:
    if ideal:
        return PoseStream(t_rep, pos.copy(), geo.quat_canonical(quat))
    pp, qq = noisy_pose(rng, pos, quat, p.head_pos_noise, p.head_rot_noise)
    return PoseStream(t_rep, pp, geo.quat_canonical(qq))


def make_hand_stream(
    rng: np.random.Generator,
    t_rep: F64,
    wrist_pos: F64,
    wrist_quat: F64,
    az: F64,
    el: F64,
    dist: F64,
    spec: FovSpec,
    p: HeadsetParams,
    ideal: bool,
) -> HandStream:
    """Hand stream from the wrist pose and angles at capture time (frame time - latency)."""
    n = t_rep.shape[0]
    edge_u = correlated_uniform(rng, n) if not ideal else np.full(n, 0.5)
    if ideal:
        pos, quat = wrist_pos.copy(), wrist_quat.copy()
    else:
        drift = np.cumsum(rng.normal(0, 1, (n, 3)), axis=0)
        drift -= np.linspace(0, 1, n)[:, None] * drift[-1:]  # bridge: bounded slow error
        drift *= p.hand_pos_drift / max(1e-9, float(np.std(drift))) if n > 2 else 0.0
        pos, quat = noisy_pose(rng, wrist_pos + drift, wrist_quat, p.hand_pos_noise, p.hand_rot_noise)
    del dist  # not part of the re-derivable model: tracked_for_fov must reproduce these flags
    tracked = tracked_from_angles(t_rep, az, el, edge_u, spec)
    return HandStream(t_rep, pos, geo.quat_canonical(quat), tracked, az, el, edge_u)
