"""Stress motions for the orientation filter: fast reaches and throws up to saturation, shaking, wrist
flicks and long fast oscillations, each bout followed by a rest, with exact ground truth.

``simulate_stress(seed, StressConfig(kind=..., duration=...)) -> Session`` (``hoov_edge.data.Session``
with ``gt.imu_quat`` and one ``Label("stress", t0, t1, {"motion": kind, ...})`` per bout). The sensor is
moved directly (no arm model): its position and its orientation ``R = R0 Rx(a) Ry(b) Rz(c)`` are sums of
primitives with analytic first and second derivatives (minimum-jerk steps and sinusoids under
minimum-jerk envelopes), so ``gyro = w_body`` and ``acc = R^T (p'' - g)`` are exact; the LSM6DSOX-like error
model of :mod:`hoov_edge.sim.imu` then adds noise, bias, scale and cross-axis errors and **clips at the
int16 full scale** (+-8 g, +-2000 dps). Bout strength is drawn so that part of the bouts saturate.

Kinds (peaks before the error model):

* ``reach``: minimum-jerk reaches and throws (out and back) of 0.2-0.8 m in 0.12-0.4 s, peak linear
  acceleration 20-130 m/s^2, with up to +-120 deg of rotation per move;
* ``shake``: 3-8 Hz shaking, peak acceleration 15-120 m/s^2, +-5-40 deg of rotation at the same rate;
* ``flick``: wrist flicks of 40-120 deg and back at a peak rate of 600-2400 dps;
* ``oscillation``: long (15-40 s) 1-3.5 Hz oscillations of 0.05-0.3 m and +-15-80 deg;
* ``mixed``: bouts of all four in random order.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as geo
from hoov_edge.data.session import FORMAT_VERSION, GroundTruth, ImuStream, Label, Session
from hoov_edge.sim import imu
from hoov_edge.sim.body import sample_body

F64 = NDArray[np.float64]
STRESS_KINDS: tuple[str, ...] = ("reach", "shake", "flick", "oscillation", "mixed")
_BOUT = {"reach": (3.0, 8.0), "shake": (3.0, 10.0), "flick": (2.0, 5.0), "oscillation": (15.0, 40.0)}


@dataclass
class StressConfig:
    kind: str = "mixed"
    duration: float = 60.0  # s
    rest: tuple[float, float] = (2.5, 5.0)  # s of rest after each bout (uniform)
    imu_rate: float = imu.ODR_NOMINAL
    ideal: bool = False  # no sensor errors (and no clipping)

    def validate(self) -> None:
        if self.kind not in STRESS_KINDS:
            raise ValueError(f"unknown stress kind {self.kind!r}; choose from {', '.join(STRESS_KINDS)}")
        if not (math.isfinite(self.duration) and 5.0 <= self.duration <= 3600.0):
            raise ValueError(f"duration must be within [5, 3600] s, got {self.duration}")
        lo, hi = self.rest
        if not 0.0 <= lo <= hi <= 60.0:
            raise ValueError(f"rest must be 0 <= lo <= hi <= 60 s, got {self.rest}")


class _Channel:
    """One scalar signal as a sum of primitives, evaluated with its first two derivatives."""

    def __init__(self) -> None:
        self.steps: list[tuple[float, float, float]] = []  # (t0, T, amplitude)
        self.waves: list[tuple[float, float, float, float, float, float]] = []  # t0, t1, ramp, A, f, phase

    def step(self, t0: float, dur: float, amp: float) -> None:
        self.steps.append((t0, dur, amp))

    def wave(self, t0: float, t1: float, ramp: float, amp: float, freq: float, phase: float) -> None:
        self.waves.append((t0, t1, ramp, amp, freq, phase))

    def eval(self, t: F64) -> tuple[F64, F64, F64]:
        x, v, a = np.zeros_like(t), np.zeros_like(t), np.zeros_like(t)
        for t0, dur, amp in self.steps:
            s, sd, sdd = _minjerk((t - t0) / dur)
            x += amp * s
            v += amp * sd / dur
            a += amp * sdd / (dur * dur)
        for t0, t1, ramp, amp, f, ph in self.waves:
            m = (t > t0) & (t < t1)
            if not np.any(m):
                continue
            tt = t[m]
            e1, e1d, e1dd = _minjerk((tt - t0) / ramp)
            e2, e2d, e2dd = _minjerk((t1 - tt) / ramp)
            e = e1 * e2
            ed = e1d / ramp * e2 - e1 * e2d / ramp
            edd = e1dd / ramp**2 * e2 - 2.0 * e1d * e2d / ramp**2 + e1 * e2dd / ramp**2
            w = 2.0 * math.pi * f
            u, ud, udd = np.sin(w * tt + ph), w * np.cos(w * tt + ph), -w * w * np.sin(w * tt + ph)
            x[m] += amp * e * u
            v[m] += amp * (ed * u + e * ud)
            a[m] += amp * (edd * u + 2.0 * ed * ud + e * udd)
        return x, v, a


def _minjerk(tau: F64) -> tuple[F64, F64, F64]:
    """Minimum-jerk profile s(tau) (0 before 0, 1 after 1) and its derivatives in tau."""
    c = np.clip(tau, 0.0, 1.0)
    inside = (tau > 0.0) & (tau < 1.0)
    s = c**3 * (10.0 - 15.0 * c + 6.0 * c * c)
    sd = np.where(inside, 30.0 * c * c * (1.0 - c) ** 2, 0.0)
    sdd = np.where(inside, 60.0 * c * (1.0 - c) * (1.0 - 2.0 * c), 0.0)
    return s, sd, sdd


def _unit(rng: np.random.Generator) -> F64:
    v = rng.normal(size=3)
    return np.asarray(v / np.linalg.norm(v), np.float64)


def _plan(rng: np.random.Generator, cfg: StressConfig) -> tuple[list[_Channel], list[_Channel], list[Label]]:
    pos = [_Channel() for _ in range(3)]
    ang = [_Channel() for _ in range(3)]
    labels: list[Label] = []
    t = 2.0  # initial rest
    kinds = ("reach", "shake", "flick", "oscillation")
    while t < cfg.duration - 3.0:
        kind = str(rng.choice(kinds)) if cfg.kind == "mixed" else cfg.kind
        lo, hi = _BOUT[kind]
        t1 = min(t + float(rng.uniform(lo, hi)), cfg.duration - 2.0)
        peak_acc = _bout(rng, kind, t, t1, pos, ang)
        labels.append(Label("stress", t, t1, {"motion": kind, "peak_linear_acc": peak_acc}))
        t = t1 + float(rng.uniform(*cfg.rest))
    return pos, ang, labels


def _bout(rng: np.random.Generator, kind: str, t0: float, t1: float, pos: list, ang: list) -> float:
    r = math.radians
    peak = 0.0
    if kind in ("reach", "flick"):
        t = t0
        while True:
            if kind == "reach":
                dur = float(rng.uniform(0.12, 0.4))
                a_pk = float(rng.uniform(20.0, 130.0))
                dist = min(0.8, a_pk * dur * dur / 5.77)  # min-jerk peak acceleration 5.77 D / T^2
                rot = rng.uniform(-r(120), r(120), 3) * rng.uniform(0.2, 1.0)
            else:
                th = r(float(rng.uniform(40, 120)))
                dur = min(0.3, max(0.05, 1.875 * th / r(float(rng.uniform(600, 2400)))))  # peak rate
                dist = float(rng.uniform(0.0, 0.05))
                rot = np.zeros(3)
                rot[int(rng.integers(3))] = th * float(rng.choice([-1.0, 1.0]))
            throw = kind == "flick" or rng.uniform() < 0.5  # out and back
            if t + dur * (2.2 if throw else 1.0) > t1:
                break
            d = _unit(rng) * dist
            peak = max(peak, 5.77 * dist / (dur * dur))
            for k in range(3):
                pos[k].step(t, dur, float(d[k]))
                ang[k].step(t, dur, float(rot[k]))
            t += dur
            if throw:
                t += float(rng.uniform(0.0, 0.2))
                back = dur * float(rng.uniform(0.9, 1.4))
                for k in range(3):
                    pos[k].step(t, back, -float(d[k]))
                    ang[k].step(t, back, -float(rot[k]))
                t += back
            t += float(rng.uniform(0.05, 0.5))
        return peak
    if kind == "shake":
        f = float(rng.uniform(3.0, 8.0))
        a_pk = float(rng.uniform(15.0, 120.0))
        amp, rot_amp = a_pk / (2.0 * math.pi * f) ** 2, r(float(rng.uniform(5, 40)))
    else:  # oscillation
        f = float(rng.uniform(1.0, 3.5))
        amp, rot_amp = float(rng.uniform(0.05, 0.3)), r(float(rng.uniform(15, 80)))
        a_pk = amp * (2.0 * math.pi * f) ** 2
    d, ax = _unit(rng), np.abs(_unit(rng))
    ramp = min(0.5, 0.25 * (t1 - t0))
    for k in range(3):
        pos[k].wave(t0, t1, ramp, amp * float(d[k]), f, float(rng.uniform(0, 2 * math.pi)))
        fk = f * float(rng.uniform(0.8, 1.25))
        ang[k].wave(t0, t1, ramp, rot_amp * float(ax[k]), fk, float(rng.uniform(0, 6.3)))
    return a_pk


def _axis_rot(k: int, a: F64) -> F64:
    c, s = np.cos(a), np.sin(a)
    m = np.zeros((a.shape[0], 3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][k]
    m[:, k, k] = 1.0
    m[:, i, i] = c
    m[:, j, j] = c
    m[:, j, i] = s
    m[:, i, j] = -s
    return m


def stress_kinematics(pos: list[_Channel], ang: list[_Channel], r0: F64, t: F64) -> tuple[F64, F64, F64]:
    """Sensor orientation (N, 3, 3) sensor->world, body angular velocity (N, 3) rad/s and specific force
    (N, 3) m/s^2 at times ``t``."""
    pv = [c.eval(t) for c in pos]
    av = [c.eval(t) for c in ang]
    acc_w = np.stack([p[2] for p in pv], axis=1)
    rx, ry, rz = (_axis_rot(k, av[k][0]) for k in range(3))
    rm = np.einsum("ij,njk,nkl,nlm->nim", r0, rx, ry, rz)
    e = np.eye(3)
    # w_body = Rz^T Ry^T e_x a' + Rz^T e_y b' + e_z c'
    wx = np.einsum("nji,nkj,k->ni", rz, ry, e[0]) * av[0][1][:, None]
    wy = np.einsum("nji,j->ni", rz, e[1]) * av[1][1][:, None]
    w = wx + wy + e[2][None, :] * av[2][1][:, None]
    f = np.einsum("nji,nj->ni", rm, acc_w - imu.GRAVITY)
    return rm, w, f


def _draw(
    seed: int, cfg: StressConfig
) -> tuple[np.random.Generator, list[_Channel], list[_Channel], list[Label], F64, imu.ImuDevice]:
    """A session's draws before its sampling, in their order: (the rng after them, the position and
    angle channels, the labels, the start rotation, the sensor)."""
    cfg.validate()
    seed = int(seed)
    rng = np.random.default_rng(np.random.SeedSequence([seed & 0xFFFFFFFF, seed >> 32, 0x57E5]))
    pos, ang, labels = _plan(rng, cfg)
    r0 = geo.quat_to_matrix(geo.quat_from_rotvec(_unit(rng) * float(rng.uniform(0.0, math.pi))))
    dev = imu.sample_device(rng, sample_body(seed), ideal=cfg.ideal, odr=cfg.imu_rate)
    return rng, pos, ang, labels, r0, dev


def simulate_stress(
    seed: int, config: StressConfig | None = None, device: imu.ImuDevice | None = None
) -> Session:
    """One stress session (see the module docstring); deterministic for (seed, config). ``device``: this
    sensor instead of the session's own draw (the motion and the noise stay those of ``seed``), e.g. the
    device of another seed (:func:`stress_device`) for a calibration session of the same sensor."""
    cfg = config or StressConfig()
    seed = int(seed)
    rng, pos, ang, labels, r0, dev = _draw(seed, cfg)
    if device is not None:
        dev = device
    meta_cfg: dict[str, object] = {**asdict(cfg), "rest": list(cfg.rest)}
    return _record(rng, pos, ang, labels, r0, dev, cfg.duration, "sim-stress", seed, meta_cfg)


def _record(
    rng: np.random.Generator,
    pos: list[_Channel],
    ang: list[_Channel],
    labels: list[Label],
    r0: F64,
    dev: imu.ImuDevice,
    duration: float,
    source: str,
    seed: int,
    config: dict[str, object],
) -> Session:
    """The session of a planned motion: sampled, through the sensor's error model, with ground truth."""
    t_true, t_rep = imu.sample_times(rng, dev, 0.0, duration)
    rm, w, f = stress_kinematics(pos, ang, r0, t_true)
    acc_m, gyro_m, raw_a, raw_g = imu.apply_errors(rng, t_true, f, w, dev)
    q = geo.quat_canonical(geo.matrix_to_quat(rm))
    p = np.stack([c.eval(t_true)[0] for c in pos], axis=1) + np.array([0.3, 1.0, -0.3])
    gt = GroundTruth(t=t_true, wrist_pos=p, wrist_quat=q, imu_pos=p, imu_quat=q)
    clip_a = 0 if raw_a is None else int(np.sum(np.any(np.abs(raw_a.astype(np.int32)) >= 32767, axis=1)))
    clip_g = 0 if raw_g is None else int(np.sum(np.any(np.abs(raw_g.astype(np.int32)) >= 32767, axis=1)))
    meta: dict[str, object] = {
        "format": "hoov-session",
        "format_version": FORMAT_VERSION,
        "source": source,
        "seed": seed,
        "config": config,
        "device": {**dev.to_meta(), "mount_quat_wrist": [1.0, 0.0, 0.0, 0.0]},
        "duration_s": duration,
        "clipped_samples": {"acc": clip_a, "gyro": clip_g},
        "peak_true": {
            "acc_m_s2": float(np.max(np.abs(f))) if len(f) else 0.0,
            "gyro_dps": float(np.degrees(np.max(np.abs(w)))) if len(w) else 0.0,
        },
    }
    return Session(imu=ImuStream(t_rep, acc_m, gyro_m, raw_a, raw_g, None), gt=gt, labels=labels, meta=meta)


def stress_device(seed: int, config: StressConfig | None = None) -> imu.ImuDevice:
    """The sensor :func:`simulate_stress` draws for ``seed`` (its errors: scale, cross-axis, offsets)."""
    return _draw(seed, config or StressConfig())[5]


@dataclass
class GyroCalibrationRecording:
    """A calibration recording of one sensor: its raw IMU stream and a reference orientation of a rigid
    body carrying it (as an optical motion-capture system gives it)."""

    imu_t: F64
    gyro: F64
    ref_t: F64
    ref_quat: F64
    true_correction: F64  # the symmetric factor P of the sensor's M^-1 (what a fit should find)


def simulate_gyro_calibration(
    seed: int,
    device: imu.ImuDevice,
    duration: float = 180.0,
    ref_rate: float = 120.0,
    ref_noise_deg: float = 0.1,
    ref_latency: float = 0.01,
) -> GyroCalibrationRecording:
    """``duration`` s of the ``mixed`` stress motion recorded by ``device`` (clipping included), with a
    reference orientation at ``ref_rate`` Hz: the true orientation ``ref_latency`` s before each frame
    time, seen through a random fixed rotation (the marker body's frame) with white noise of
    ``ref_noise_deg`` per axis (BROAD's optical reference leaves ~0.1 deg of residual against its IMU)."""
    s = simulate_stress(seed, StressConfig(kind="mixed", duration=duration), device=device)
    assert s.gt is not None and s.gt.imu_quat is not None
    rng = np.random.default_rng(np.random.SeedSequence([int(seed) & 0xFFFFFFFF, 0xCA11B]))
    gt_t, gq = s.gt.t, s.gt.imu_quat
    ft = np.arange(gt_t[0] + 0.1, gt_t[-1] - 0.1, 1.0 / ref_rate)
    k = np.clip(np.searchsorted(gt_t, ft - ref_latency), 1, len(gt_t) - 1)
    u = np.clip((ft - ref_latency - gt_t[k - 1]) / (gt_t[k] - gt_t[k - 1]), 0.0, 1.0)
    q = geo.slerp(gq[k - 1], gq[k], u)
    body = geo.quat_from_rotvec(_unit(rng) * float(rng.uniform(0.0, math.pi)))
    noise = geo.quat_from_rotvec(rng.normal(0.0, math.radians(ref_noise_deg), (len(ft), 3)))
    ref = geo.quat_mul(geo.quat_mul(q, body), noise)
    return GyroCalibrationRecording(s.imu.t, s.imu.gyro, ft, ref, polar_factor(device.gyro_M))


def polar_factor(m: F64) -> F64:
    """The symmetric factor ``P`` of ``m^-1 = U P`` (``U`` a rotation): what a calibration against
    gravity or a reference of unknown frame can find."""
    _, s_, vt = np.linalg.svd(np.linalg.inv(m))
    return np.asarray(vt.T @ np.diag(s_) @ vt, np.float64)


@dataclass
class AccCalibrationRecording:
    """A recording of one sensor rested in many poses, with what a fit should find."""

    session: Session
    true_matrix: F64  # the symmetric factor P of the accelerometer's M^-1
    true_offset: F64  # its zero-g offset, m/s^2


def simulate_acc_calibration(
    seed: int,
    device: imu.ImuDevice,
    poses: int = 24,
    hold: tuple[float, float] = (2.5, 4.0),
    turn: tuple[float, float] = (0.8, 1.5),
) -> AccCalibrationRecording:
    """The band set down in ``poses`` orientations drawn uniformly over all of them, each held still for
    ``hold`` s (uniform) after a minimum-jerk turn of ``turn`` s from the last, recorded by ``device``
    (its offsets, scale and cross-axis errors, noise). ``meta.source`` is ``"sim-acc-calibration"``."""
    seed = int(seed)
    rng = np.random.default_rng(np.random.SeedSequence([seed & 0xFFFFFFFF, seed >> 32, 0xACCA1]))
    pos = [_Channel() for _ in range(3)]
    ang = [_Channel() for _ in range(3)]
    cur = np.zeros(3)
    t = float(rng.uniform(*hold))
    labels: list[Label] = []
    for _ in range(poses):
        # uniform over rotations: R = Rx(a) Ry(b) Rz(c) with a, c uniform and sin(b) uniform
        a, b = rng.uniform(-math.pi, math.pi), math.asin(rng.uniform(-1.0, 1.0))
        tgt = np.array([a, b, rng.uniform(-math.pi, math.pi)])
        d = (tgt - cur + math.pi) % (2.0 * math.pi) - math.pi
        dur = float(rng.uniform(*turn))
        for k in range(3):
            ang[k].step(t, dur, float(d[k]))
        cur = cur + d
        t1 = t + dur + float(rng.uniform(*hold))
        labels.append(Label("acc-calibration-pose", t + dur, t1, {}))
        t = t1
    duration = t + 0.5
    r0 = np.eye(3)
    s = _record(rng, pos, ang, labels, r0, device, duration, "sim-acc-calibration", seed, {"poses": poses})
    return AccCalibrationRecording(s, polar_factor(device.acc_M), np.array(device.acc_bias, np.float64))


def motion_masks(session: Session, settle: float = 2.0) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """(during a bout, at rest at least ``settle`` s after a bout) per IMU sample."""
    t = session.imu.t
    during = np.zeros(t.shape, bool)
    after = np.zeros(t.shape, bool)
    bouts = sorted((lab.t0, lab.t1) for lab in session.labels if lab.kind == "stress")
    for k, (t0, t1) in enumerate(bouts):
        during |= (t >= t0) & (t <= t1)
        nxt = bouts[k + 1][0] if k + 1 < len(bouts) else float(t[-1]) + 1.0
        after |= (t >= t1 + settle) & (t < nxt)
    return during, after
