"""Training motions the task planner does not make (numpy only): for training networks that meet real,
continuous motion (BROAD-like oscillations, in-hand rotations) and not only reach-and-hold tasks.

``SimConfig(motion=...)`` (default ``"tasks"``: the planner of :mod:`hoov_edge.sim.tasks`):

* ``oscillation`` -- continuous sinusoidal arm motion: shoulder (3 DoF) and elbow swing with 1-3
  components each at 0.2-1.5 Hz, amplitudes 0.15-0.7 rad, around a random mid-range posture;
* ``smooth`` -- random smooth trajectories: every joint follows a quintic Hermite spline through random
  knots 0.4-2.0 s apart (random knot velocities), within the joint limits;
* ``in_hand`` -- the arm nearly still (slow drift), the forearm rotating about its own axis
  (pronation +-20..50 deg at 0.3-2 Hz) and the wrist flexing/deviating: large rotation, little
  displacement of the band;
* ``held`` -- the sensor held in the hand (a handheld IMU, a controller, a BROAD-style box) rather than
  strapped to the forearm: the arm nearly still as in ``in_hand``, the hand turning about the wrist joint
  centre in all three axes (pronation up to +-60 deg, flexion up to +-80 deg, deviation up to +-30 deg,
  at 0.3-2 Hz: a held object turns further than the bare wrist's limits). The IMU and the tracked
  "wrist" frame are the hand frame (after wrist flexion/deviation), so the sensor's orientation changes
  in every axis while its position hardly moves -- what no strapped motion shows, and what a network
  that maps orientation to position must learn not to read as an arm swing;

each with head poses (neck yaw/pitch/roll random smooth trajectories) and a user placement (torso yaw
offset U(-40, 40) deg and lean), and the planner's sway/tremor banks. Other sampling rates:
``SimConfig(imu_rate=...)``. The motions carry no task labels (no pinch events).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hoov_edge.sim import arm
from hoov_edge.sim.body import Body

F64 = NDArray[np.float64]
MOTIONS: tuple[str, ...] = ("tasks", "oscillation", "smooth", "in_hand", "held")
# the motions whose sensor and tracked wrist frame is the hand frame, not the distal forearm
HAND_HELD: frozenset[str] = frozenset({"held"})
_SH = slice(arm.J["sh_x"], arm.J["sh_z"] + 1)


def _limits(name: str) -> tuple[float, float]:
    if name.startswith("sh_"):
        return (-1.1, 1.1)  # exponential coordinates about the rest pose (rad)
    lo, hi = arm.LIMITS[name]
    return float(lo), float(hi)


def _random_track(rng: np.random.Generator, names: list[str], t_end: float, spacing: tuple[float, float],
                  centre: F64, spread: F64) -> arm.Track:  # fmt: skip
    """A spline through random knots (per joint: centre + U(-1, 1) spread, clipped to the limits)."""
    ts = [0.0]
    while ts[-1] < t_end + 1.0:
        ts.append(ts[-1] + float(rng.uniform(*spacing)))
    k = len(ts)
    lo = np.array([_limits(n)[0] for n in names])
    hi = np.array([_limits(n)[1] for n in names])
    q = np.clip(centre + rng.uniform(-1, 1, (k, len(names))) * spread, lo, hi)
    v = np.zeros_like(q)
    dt = np.diff(ts)
    v[1:-1] = (q[2:] - q[:-2]) / (dt[1:] + dt[:-1])[:, None] * rng.uniform(0.3, 1.0, (k - 2, 1))
    return arm.Track(np.array(ts), q, v)


def _bank(
    rng: np.random.Generator, d: int, f: tuple[float, float], amp: tuple[float, float], m: int
) -> arm.SineBank:
    fr = rng.uniform(*f, m)
    a = rng.uniform(*amp, (d, m)) / np.sqrt(m)
    return arm.SineBank(fr, a, rng.uniform(0, 2 * np.pi, (d, m)))


def training_motion(
    kind: str,
    body: Body,
    rng: np.random.Generator,
    duration: float,
    noise: list[arm.SineBank] | None = None,
    root: arm.SineBank | None = None,
) -> arm.Motion:
    """The body's motion of one training-motion ``kind`` (not ``tasks``) over ``duration`` s."""
    if kind not in MOTIONS or kind == "tasks":
        raise ValueError(f"training motion {kind!r} is not one of {MOTIONS[1:]}")
    tracks: list[tuple[slice, arm.Track]] = []
    banks = list(noise or [])
    # user placement (facing, lean) and head poses
    body_names = ["torso_yaw", "torso_lean", "torso_roll"]
    place = np.array([np.radians(rng.uniform(-40, 40)), np.radians(rng.uniform(0, 15)), 0.0])
    tr = _random_track(rng, body_names, duration, (2.0, 5.0), place, np.radians([8.0, 4.0, 3.0]))
    tracks.append((slice(arm.J["torso_yaw"], arm.J["torso_roll"] + 1), tr))
    neck = ["neck_yaw", "neck_pitch", "neck_roll"]
    tr = _random_track(
        rng, neck, duration, (0.8, 3.0), np.radians([0.0, -10.0, 0.0]), np.radians([50, 30, 10])
    )
    tracks.append((slice(arm.J["neck_yaw"], arm.J["neck_roll"] + 1), tr))
    arm_names = list(arm.JOINTS[arm.ARM])
    posture = np.array(
        [
            np.radians(rng.uniform(5, 20)),  # clav_elev
            np.radians(rng.uniform(-5, 10)),  # clav_prot
            *rng.uniform(-0.5, 0.5, 3),  # shoulder about its rest pose
            np.radians(rng.uniform(40, 100)),  # elbow
            np.radians(rng.uniform(-30, 30)),  # pronation
            np.radians(rng.uniform(-10, 20)),  # wrist_flex
            0.0,  # wrist_dev
        ]
    )
    if kind == "smooth":
        spread = np.array([0.2, 0.2, 0.9, 0.9, 0.9, 1.0, 1.0, 0.8, 0.3])
        tracks.append((arm.ARM, _random_track(rng, arm_names, duration, (0.4, 2.0), posture, spread)))
    else:
        spread = np.array([0.05, 0.05, 0.15, 0.15, 0.15, 0.15, 0.1, 0.1, 0.05])
        tracks.append((arm.ARM, _random_track(rng, arm_names, duration, (3.0, 6.0), posture, spread)))
        if kind == "oscillation":
            b = _bank(rng, 4, (0.2, 1.5), (0.15, 0.7), int(rng.integers(1, 4)))
            amp = np.zeros((len(arm.JOINTS), b.f.size))
            amp[_SH] = b.amp[:3]
            amp[arm.J["elbow"]] = 0.6 * b.amp[3]
        elif kind == "in_hand":
            b = _bank(rng, 3, (0.3, 2.0), (0.35, 0.85), int(rng.integers(1, 3)))
            amp = np.zeros((len(arm.JOINTS), b.f.size))
            amp[arm.J["pronation"]] = b.amp[0]
            amp[arm.J["wrist_flex"]] = 0.7 * b.amp[1]
            amp[arm.J["wrist_dev"]] = 0.3 * b.amp[2]
        else:  # held: the same still arm, the hand (which carries the sensor) turning in all three axes
            b = _bank(rng, 3, (0.3, 2.0), (0.35, 0.85), int(rng.integers(1, 4)))
            amp = np.zeros((len(arm.JOINTS), b.f.size))
            amp[arm.J["pronation"]] = 1.2 * b.amp[0]
            amp[arm.J["wrist_flex"]] = 1.6 * b.amp[1]
            amp[arm.J["wrist_dev"]] = 0.6 * b.amp[2]
        ph = np.zeros_like(amp)
        ph[:] = b.phase[0]
        banks.append(arm.SineBank(b.f, amp, ph + rng.uniform(0, 2 * np.pi, amp.shape)))
    return arm.Motion(body, tracks, banks, root, t_end=float(duration))
