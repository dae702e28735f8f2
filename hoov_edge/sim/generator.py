"""Synthetic session generator: ``simulate_session(seed, config) -> Session``.

Deterministic for a given (seed, config): every random draw comes from generators seeded by
``numpy.random.SeedSequence`` of the seed (and the body seed), in a fixed order.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as geo
from hoov_edge.data.session import FORMAT_VERSION, GroundTruth, ImuStream, Label, Session
from hoov_edge.sim import arm, headset, imu, pinch
from hoov_edge.sim.body import Body, sample_body
from hoov_edge.sim.tasks import CONDITIONS, TASKS, Planner, TaskParams

F64 = NDArray[np.float64]
SIM_VERSION = "2"


@dataclass
class SimConfig:
    """Options of one simulated session (all validated by :meth:`validate`)."""

    duration: float = 60.0  # s
    tasks: tuple[str, ...] = TASKS
    fov: float | str = "full"  # tracking FOV of the stored tracked flags
    condition: str = "mixed"  # proprioceptive | visual | mixed
    visual_fraction: float = 0.25
    fast_fraction: float = 0.15
    hold_max: float = 30.0
    body_seed: int | None = None  # None: the session seed (one body per session)
    ideal: bool = False  # no sensor/headset errors, no quantisation, no jitter
    pinch_transients: bool = True
    pinch_hz: tuple[float, float] = pinch.PINCH_HZ  # band of the pinch transients' ringing
    sway: bool = True  # postural sway, head sway and tremor
    imu_rate: float = imu.ODR_NOMINAL
    motion: str = "tasks"  # or a training motion of hoov_edge.sim.motions (MOTIONS)
    headset: headset.HeadsetParams = field(default_factory=headset.HeadsetParams)

    def __post_init__(self) -> None:
        # accept the JSON form stored in session meta (lists, a dict for the headset parameters)
        if isinstance(self.headset, dict):
            hp = dict(self.headset)
            if "hand_latency" in hp:
                hp["hand_latency"] = tuple(hp["hand_latency"])
            self.headset = headset.HeadsetParams(**hp)
        if isinstance(self.tasks, str):
            self.tasks = tuple(t.strip() for t in self.tasks.split(",") if t.strip())
        else:
            self.tasks = tuple(self.tasks)
        lo, hi = (float(v) for v in self.pinch_hz)
        self.pinch_hz = (lo, hi)

    @classmethod
    def from_meta(cls, d: dict[str, Any]) -> SimConfig:
        """Rebuild the config stored in ``session.meta['config']``."""
        return cls(**d)

    def validate(self) -> None:
        if not (isinstance(self.duration, int | float) and math.isfinite(self.duration)):
            raise ValueError(f"duration must be a finite number of seconds, got {self.duration!r}")
        if not 1.0 <= self.duration <= 3600.0:
            raise ValueError(f"duration must be within [1, 3600] s, got {self.duration}")
        if not self.tasks:
            raise ValueError("tasks must name at least one of " + ", ".join(TASKS))
        bad = [t for t in self.tasks if t not in TASKS]
        if bad:
            raise ValueError(f"unknown task(s) {bad}; choose from {', '.join(TASKS)}")
        if self.condition not in CONDITIONS:
            raise ValueError(f"condition must be one of {CONDITIONS}, got {self.condition!r}")
        headset.fov_spec(self.fov)
        for name in ("visual_fraction", "fast_fraction"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"{name} must be within [0, 1], got {v}")
        if not 1.0 <= self.hold_max <= 120.0:
            raise ValueError(f"hold_max must be within [1, 120] s, got {self.hold_max}")
        from hoov_edge.sim.motions import MOTIONS

        if self.motion not in MOTIONS:
            raise ValueError(f"motion must be one of {MOTIONS}, got {self.motion!r}")
        if not 50.0 <= self.imu_rate <= 2000.0:
            raise ValueError(f"imu_rate must be within [50, 2000] Hz, got {self.imu_rate}")
        lo, hi = self.pinch_hz
        if not 1.0 <= lo < hi <= 1000.0:
            raise ValueError(f"pinch_hz must be (lo, hi) with 1 <= lo < hi <= 1000 Hz, got {self.pinch_hz}")
        if not 20.0 <= self.headset.rate <= 240.0:
            raise ValueError(f"headset rate must be within [20, 240] Hz, got {self.headset.rate}")

    def to_meta(self) -> dict[str, object]:
        d = asdict(self)
        d["tasks"] = list(self.tasks)
        if d.get("motion") == "tasks":  # the default: meta of task sessions unchanged
            del d["motion"]
        if self.pinch_hz == pinch.PINCH_HZ:  # likewise
            del d["pinch_hz"]
        else:
            d["pinch_hz"] = list(self.pinch_hz)
        return d


def _sines(rng: np.random.Generator, d: int, fmin: float, fmax: float, m: int, amp: F64) -> arm.SineBank:
    """``m`` sinusoids per channel, frequencies log-uniform in [fmin, fmax], amplitude ~ 1/f."""
    f = np.exp(rng.uniform(np.log(fmin), np.log(fmax), m))
    w = 1.0 / f
    w = w / np.sqrt(np.sum(w * w))
    a = amp[:, None] * w[None, :] * rng.uniform(0.5, 1.5, (d, m))
    return arm.SineBank(f, a, rng.uniform(0, 2 * np.pi, (d, m)))


def _noise_banks(rng: np.random.Generator) -> tuple[list[arm.SineBank], arm.SineBank]:
    nj = len(arm.JOINTS)
    sway = np.zeros(nj)
    r = np.radians
    sway[arm.J["torso_yaw"]], sway[arm.J["torso_lean"]], sway[arm.J["torso_roll"]] = r(0.8), r(0.5), r(0.4)
    sway[arm.J["neck_yaw"]], sway[arm.J["neck_pitch"]], sway[arm.J["neck_roll"]] = r(2.0), r(1.5), r(0.7)
    arm_drift = np.zeros(nj)
    for n in ("sh_x", "sh_y", "sh_z"):
        arm_drift[arm.J[n]] = r(0.35)
    arm_drift[arm.J["elbow"]] = r(0.4)
    arm_drift[arm.J["pronation"]] = r(0.8)
    arm_drift[arm.J["wrist_flex"]], arm_drift[arm.J["wrist_dev"]] = r(1.0), r(0.6)
    tremor = np.zeros(nj)  # physiological tremor 8-12 Hz, ~0.02-0.1 m/s^2 at the wrist
    tremor[arm.J["elbow"]] = 1.2e-4
    tremor[arm.J["pronation"]] = 2.5e-4
    tremor[arm.J["sh_x"]] = tremor[arm.J["sh_z"]] = 0.6e-4
    tremor[arm.J["wrist_flex"]] = 4e-4
    banks = [
        _sines(rng, nj, 0.08, 0.6, 6, sway),
        _sines(rng, nj, 0.2, 2.0, 6, arm_drift),
        _sines(rng, nj, 8.0, 12.0, 4, tremor),
    ]
    root = _sines(rng, 3, 0.08, 0.5, 5, np.array([0.004, 0.0015, 0.005]))
    return banks, root


def simulate_motion(seed: int, config: SimConfig | None = None) -> tuple[Body, arm.Motion, list[Label]]:
    """The body, its analytic motion and the task labels for ``seed`` (the deterministic core)."""
    cfg = config or SimConfig()
    cfg.validate()
    body = sample_body(int(seed) if cfg.body_seed is None else int(cfg.body_seed))
    rng = np.random.default_rng(np.random.SeedSequence([int(seed) & 0xFFFFFFFF, int(seed) >> 32, 0x5E55]))
    params = TaskParams(
        tasks=tuple(cfg.tasks),
        condition=cfg.condition,
        visual_fraction=cfg.visual_fraction,
        fast_fraction=cfg.fast_fraction,
        hold_max=cfg.hold_max,
    )
    if cfg.motion != "tasks":
        from hoov_edge.sim.motions import training_motion

        banks, root = _noise_banks(rng) if cfg.sway else ([], None)
        return body, training_motion(cfg.motion, body, rng, cfg.duration, banks, root), []
    plan = Planner(body, rng, params, cfg.duration).run()
    banks, root = _noise_banks(rng)
    if not cfg.sway:
        banks, root = [], None
    motion = arm.Motion(body, plan.tracks(), banks, root, t_end=float(plan.body_t[-1]))
    labels = [lab for lab in plan.labels if lab.t0 < cfg.duration]
    for lab in labels:  # the plan finishes its last trial; the session is cut at the duration
        if lab.t1 > cfg.duration:
            lab.data["clipped_at"] = cfg.duration
    return body, motion, labels


def simulate_session(seed: int, config: SimConfig | None = None) -> Session:
    """One synthetic session with exact ground truth (see docs/sim.md)."""
    cfg = config or SimConfig()
    seed = int(seed)
    if seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed}")
    body, motion, labels = simulate_motion(seed, cfg)
    rng = np.random.default_rng(np.random.SeedSequence([seed & 0xFFFFFFFF, seed >> 32, 0x1A0]))
    dev = imu.sample_device(rng, body, ideal=cfg.ideal, odr=cfg.imu_rate)
    t_true, t_rep = imu.sample_times(rng, dev, 0.0, cfg.duration)
    from hoov_edge.sim.motions import HAND_HELD

    held = cfg.motion in HAND_HELD

    def carrier(k: arm.Kinematics) -> arm.Frame:
        """The frame the sensor is rigid with and the headset tracks as the wrist."""
        return k.wrist if held else k.forearm

    kin = motion.kinematics(t_true)
    ideal = imu.ideal_signals(carrier(kin), dev)
    acc = ideal.acc
    transients: list[pinch.Transient] = []
    if cfg.pinch_transients:
        for lab in labels:
            if lab.kind == "pinch":
                tr = pinch.sample_transient(rng, lab.t0, str(lab.data.get("phase", "grab")), cfg.pinch_hz)
                transients.append(tr)
                lab.data.update(amp=tr.amp, freq=tr.freq, tau=tr.tau)
        acc = acc + pinch.render(t_true, transients)
    acc_m, gyro_m, raw_a, raw_g = imu.apply_errors(rng, t_true, acc, ideal.gyro, dev)
    imu_s = ImuStream(t_rep, acc_m, gyro_m, raw_a, raw_g, None)
    gt = GroundTruth(
        t=t_true,
        wrist_pos=kin.wrist.p,
        # The tracked "wrist" frame is the distal forearm at the wrist joint centre (after pronation, before
        # wrist flexion/deviation): y along the forearm, the frame the band is rigid with (see docs/sim.md);
        # for a hand-held motion the hand frame at the same centre.
        wrist_quat=geo.quat_canonical(geo.matrix_to_quat(carrier(kin).R)),
        imu_pos=ideal.pos,
        imu_quat=geo.quat_canonical(ideal.quat),
    )
    # headset
    hp = cfg.headset
    spec = headset.fov_spec(cfg.fov)
    f_true, f_rep = headset.frame_times(rng, 0.0, cfg.duration, hp, cfg.ideal)
    hk = motion.kinematics(f_true)
    head_q = geo.matrix_to_quat(hk.head.R)
    head = headset.make_head_stream(rng, f_rep, hk.head.p, head_q, hp, cfg.ideal)
    lat0 = float(rng.uniform(*hp.hand_latency)) if not cfg.ideal else 0.0
    lat = lat0 + (rng.uniform(-1, 1, f_true.shape[0]) * hp.hand_latency_jitter if not cfg.ideal else 0.0)
    cap = motion.kinematics(np.maximum(f_true - lat, 0.0))
    cap_head_q = geo.matrix_to_quat(cap.head.R)
    cf = carrier(cap)
    centre = cf.p + np.einsum("nij,j->ni", cf.R, headset.HAND_CENTRE)
    az, el, dist = headset.hand_angles(cap.head.p, cap_head_q, centre)
    hand = headset.make_hand_stream(
        rng, f_rep, cf.p, geo.matrix_to_quat(cf.R), az, el, dist, spec, hp, cfg.ideal
    )
    meta: dict[str, object] = {
        "format": "hoov-session",
        "format_version": FORMAT_VERSION,
        "source": "sim",
        "sim_version": SIM_VERSION,
        "seed": seed,
        "body": body.to_meta(),
        "device": dev.to_meta(),
        "fov": {"name": str(cfg.fov), **spec.to_meta()},
        "headset": {
            "rate_hz": hp.rate,
            "hand_latency_s": lat0,
            "hand_centre_wrist_m": headset.HAND_CENTRE.tolist(),
        },
        "config": cfg.to_meta(),
        "duration_s": cfg.duration,
        "frames": {
            "world": "right-handed, y up, user faces -z at rest, metres",
            "wrist": "hand frame at the wrist joint centre (the sensor held in the hand: pronation, wrist "
            "flexion and deviation included)"
            if held
            else "distal forearm at the wrist joint centre: y along the forearm towards the shoulder, "
            "z out through the palm side (pronation included, wrist flexion/deviation not)",
            "imu": "sensor frame; specific force (+g up when still)",
            "head": "OpenXR view: -z forward, +y up",
        },
    }
    return Session(imu=imu_s, head=head, hand=hand, gt=gt, labels=labels, meta=meta)
