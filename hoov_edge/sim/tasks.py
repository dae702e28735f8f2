"""Task planner: the HOOV study's GRAB / DROP / COMPOUND trials, free reaches and long holds.

The user stands at the world origin facing -z (right = +x, up = +y). Targets: 17 positions to the right
(3 rows x 3 columns x 2 lateral layers; the closer layer's middle-row target behind the shoulder is
left out), grid centred at shoulder height, spacing and distance from the arm length and the T-pose
neck-wrist distance. The drop zone is in front of the chest, in view.

Every movement is a keyframe of the joint tracks (arm + torso, and the neck separately): rest-to-rest
segments are minimum-jerk in joint space; durations follow Fitts' law MT = a + b log2(D/W + 1) scaled
per movement (a lognormal speed factor plus a share of fast movements); movements around the body get
a via-point that keeps velocity. Labels record tasks, reaches, holds, pinches and hard negatives.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from hoov_edge.data.session import Label
from hoov_edge.sim import arm
from hoov_edge.sim.body import Body

F64 = NDArray[np.float64]

TASKS: tuple[str, ...] = ("grab", "drop", "compound", "free", "hold")
CONDITIONS: tuple[str, ...] = ("proprioceptive", "visual", "mixed")

FITTS_A = 0.30  # s
FITTS_B = 0.15  # s/bit
TARGET_W = 0.08  # m, effective target width
N_BODY = 12  # torso (3) + arm (9) channels of the body track


@dataclass
class TaskParams:
    tasks: tuple[str, ...] = TASKS
    condition: str = "mixed"  # per-trial draw in "mixed": visual with probability visual_fraction
    visual_fraction: float = 0.25
    fast_fraction: float = 0.15  # share of movements at 0.5-0.7x the Fitts duration
    flick_rate: float = 0.08  # hard-negative wrist flicks per second of free task
    hold_max: float = 30.0  # s
    speed_sd: float = 0.2  # lognormal sd of the per-movement duration factor


def target_grid(body: Body) -> F64:
    """The 17 study targets (17, 3) in world coordinates (user at rest, facing -z)."""
    s = 0.3 * body.arm_length  # spacing
    far = 0.85 * body.tpose_neck_wrist
    layers = (far - s, far)
    pts = []
    for li, lx in enumerate(layers):
        for row in (-1, 0, 1):
            for col in (-1, 0, 1):  # -1 front, 0 centre, +1 behind
                if li == 0 and row == 0 and col == 1:
                    continue
                pts.append([lx, body.shoulder_height + row * s, col * s * 0.9 + 0.05])
    return np.array(pts)


def drop_zone(body: Body, rng: np.random.Generator) -> F64:
    base = np.array([0.12, body.shoulder_height - 0.22, -0.40])
    return base + rng.uniform(-0.05, 0.05, 3) * np.array([1.0, 0.6, 0.8])


def rest_position(body: Body, rng: np.random.Generator) -> F64:
    """Arm hanging by the side (out of the tracking FOV, below)."""
    return np.array(
        [body.shoulder_half_width + 0.07, body.shoulder_height - 0.96 * body.arm_length, -0.04]
    ) + rng.normal(0, 0.01, 3)


@dataclass
class Plan:
    body_t: list[float] = field(default_factory=list)
    body_q: list[F64] = field(default_factory=list)
    body_via: list[bool] = field(default_factory=list)
    body_warp: list[float] = field(default_factory=list)  # skew of the segment ending at each knot
    neck_t: list[float] = field(default_factory=list)
    neck_q: list[F64] = field(default_factory=list)
    labels: list[Label] = field(default_factory=list)
    wrist_targets: list[F64] = field(default_factory=list)

    def tracks(self) -> list[tuple[slice, arm.Track]]:
        return [
            (slice(0, N_BODY), _track(self.body_t, self.body_q, self.body_via, self.body_warp[1:])),
            (slice(N_BODY, N_BODY + 3), _track(self.neck_t, self.neck_q, [False] * len(self.neck_t))),
        ]


def _track(ts: list[float], qs: list[F64], via: list[bool], warp: list[float] | None = None) -> arm.Track:
    t = np.asarray(ts, dtype=np.float64)
    q = np.asarray(qs, dtype=np.float64)
    v = np.zeros_like(q)
    for k in range(1, len(t) - 1):
        if via[k]:
            v[k] = 0.9 * (q[k + 1] - q[k - 1]) / (t[k + 1] - t[k - 1])
    return arm.Track(t, q, v, None if warp is None else np.asarray(warp, dtype=np.float64))


class Planner:
    """Builds the keyframes and labels of one session."""

    def __init__(self, body: Body, rng: np.random.Generator, params: TaskParams, duration: float) -> None:
        self.body = body
        self.rng = rng
        self.p = params
        self.duration = duration
        self.plan = Plan()
        self.targets = target_grid(body)
        self.zone = drop_zone(body, rng)
        self.t = 0.0
        self.torso = np.zeros(3)
        self.wrist = self.zone.copy()
        self.pose_params = self._hand_params(in_front=True)
        q, w = arm.solve_arm(body, self.torso, arm.ArmPose(self.wrist, *self.pose_params))
        self.wrist = w
        self.arm_q = q
        self._key(self.t)
        self.neck = np.array([0.0, np.radians(-10), 0.0])
        self.plan.neck_t.append(0.0)
        self.plan.neck_q.append(self.neck.copy())
        self.visual = False

    # ------------------------------------------------------------------ primitives
    def _hand_params(self, in_front: bool) -> tuple[float, float, float, float]:
        r = self.rng
        swivel = np.radians(r.uniform(5, 35))
        pron = np.radians(r.uniform(0, 60) if in_front else r.uniform(-30, 60))
        return swivel, pron, np.radians(r.normal(0, 12)), np.radians(r.normal(0, 7))

    def _key(self, t: float, via: bool = False, warp: float = 0.0) -> None:
        if self.plan.body_t and t <= self.plan.body_t[-1] + 1e-4:
            t = self.plan.body_t[-1] + 1e-3
        self.plan.body_t.append(t)
        self.plan.body_q.append(np.concatenate([self.torso, self.arm_q]))
        self.plan.body_via.append(via)
        self.plan.body_warp.append(warp)
        self.plan.wrist_targets.append(self.wrist.copy())
        self.t = t

    def _neck_key(self, t: float, q: F64) -> None:
        lo = [arm.LIMITS[n][0] for n in ("neck_yaw", "neck_pitch", "neck_roll")]
        hi = [arm.LIMITS[n][1] for n in ("neck_yaw", "neck_pitch", "neck_roll")]
        q = np.clip(q, lo, hi)
        if self.plan.neck_t and t <= self.plan.neck_t[-1] + 0.05:
            return
        self.plan.neck_t.append(t)
        self.plan.neck_q.append(q)
        self.neck = q

    def fitts(self, dist: float, fast: bool | None = None) -> tuple[float, bool, float]:
        """Movement time: Fitts (Shannon form) times a per-movement factor, with the planned
        minimum-jerk peak speed 1.875 D / T capped at 1.5 m/s (normal) or U(2.0, 2.8) m/s (fast)."""
        mt = FITTS_A + FITTS_B * np.log2(dist / TARGET_W + 1.0)
        if fast is None:
            fast = bool(self.rng.random() < self.p.fast_fraction)
        k = self.rng.uniform(0.5, 0.7) if fast else float(np.exp(self.rng.normal(0.0, self.p.speed_sd)))
        v_cap = self.rng.uniform(2.0, 2.8) if fast else 1.5
        return max(0.2, float(mt * k), 1.875 * dist / v_cap), fast, float(v_cap)

    def dwell(self, d: float) -> None:
        self._key(self.t + max(d, 0.02))

    def _torso_for(self, target: F64) -> F64:
        """Torso twist/lean that helps reach ``target`` (behind -> turn right, low -> lean)."""
        rel = target - np.array([0.0, self.body.shoulder_height, 0.0])
        az = np.arctan2(rel[2], rel[0])  # + = behind the frontal plane
        yaw = -np.clip(0.35 * max(0.0, az), 0.0, np.radians(35)) + self.rng.normal(0, np.radians(3))
        lean = np.clip(-1.2 * min(0.0, rel[1] + 0.35), 0.0, np.radians(25)) + self.rng.normal(
            0, np.radians(2)
        )
        roll = np.clip(-0.4 * min(0.0, rel[1] + 0.25), 0.0, np.radians(10))
        return np.array([yaw, lean, roll])

    def reach(
        self, target: F64, kind: str, in_front: bool = False, fast: bool | None = None
    ) -> tuple[float, float]:
        """Move the wrist to ``target`` (world). Returns (t_start, t_end)."""
        t0 = self.t
        dist = float(np.linalg.norm(target - self.wrist))
        T, is_fast, v_cap = self.fitts(dist, fast)
        start_q = np.concatenate([self.torso, self.arm_q])
        knots: list[tuple[float, F64, bool, float]] = []  # (fraction of T, body q, via, warp)
        torso_new = self._torso_for(target) if not in_front else self.rng.normal(0, np.radians(2), 3)
        torso_new = np.clip(
            torso_new,
            [arm.LIMITS[n][0] for n in ("torso_yaw", "torso_lean", "torso_roll")],
            [arm.LIMITS[n][1] for n in ("torso_yaw", "torso_lean", "torso_roll")],
        )
        # via-point for movements that swing around the body (front <-> behind)
        behind_now, behind_new = self.wrist[2] > 0.05, target[2] > 0.05
        if behind_now != behind_new and dist > 0.3 and self.rng.random() < 0.8:
            mid = 0.5 * (self.wrist + target)
            mid[0] = max(mid[0], self.body.shoulder_half_width + 0.4 * self.body.arm_length)
            mid[1] += self.rng.uniform(-0.03, 0.08)
            self.torso = 0.5 * (self.torso + torso_new)
            q_mid, _ = arm.solve_arm(self.body, self.torso, arm.ArmPose(mid, *self._hand_params(in_front)))
            knots.append((0.5, np.concatenate([self.torso, q_mid]), True, 0.0))
        self.torso = torso_new
        self.pose_params = self._hand_params(in_front)
        self.arm_q, self.wrist = arm.solve_arm(self.body, self.torso, arm.ArmPose(target, *self.pose_params))
        # skewed speed profile: peak at ~40-45 % of the movement time (longer deceleration)
        warp = float(self.rng.uniform(0.0, 2.0) if is_fast else self.rng.uniform(1.2, 4.4))
        knots.append((1.0, np.concatenate([self.torso, self.arm_q]), False, warp))
        # joint-space paths are longer than the straight line: stretch T so that the *actual* peak
        # wrist speed respects the cap (speed scales exactly with 1/T)
        peak = self._peak_speed(start_q, knots, T)
        if peak > 1.1 * v_cap:
            T *= peak / (1.1 * v_cap)
        for frac, q, via, wp in knots:
            self.plan.body_t.append(t0 + frac * T)
            self.plan.body_q.append(q)
            self.plan.body_via.append(via)
            self.plan.body_warp.append(wp)
            self.plan.wrist_targets.append(self.wrist.copy())
        self.t = t0 + T
        data: dict[str, object] = {"to": kind, "distance": dist, "fast": is_fast}
        self.plan.labels.append(Label("reach", t0, t0 + T, data))
        if is_fast:
            self.plan.labels.append(Label("negative", t0, t0 + T, {"type": "fast_reach"}))
        if self.visual:
            self._look_at(target, t0, T)
        return t0, t0 + T

    def _peak_speed(self, q0: F64, knots: list[tuple[float, F64, bool, float]], T: float) -> float:
        """Peak wrist speed (m/s, analytic) of a planned movement (sway excluded)."""
        ts = [0.0] + [f * T for f, *_ in knots]
        qs = [q0] + [q for _, q, _, _ in knots]
        tr = _track(ts, qs, [False] + [v for _, _, v, _ in knots], [w for *_, w in knots])
        tt = np.linspace(0.0, T, 32)
        full = np.zeros((tt.size, len(arm.JOINTS)))
        q, qd, qdd = tr.eval(tt)
        qa, qda, qdda = full.copy(), full.copy(), full.copy()
        qa[:, :N_BODY], qda[:, :N_BODY], qdda[:, :N_BODY] = q, qd, qdd
        kin = arm.forward(self.body, tt, qa, qda, qdda)
        return float(np.max(np.linalg.norm(kin.wrist.v, axis=1)))

    def _look_at(self, target: F64, t0: float, T: float) -> None:
        eye = np.array([0.0, self.body.eye_height, -0.05])
        d = target - eye
        yaw = np.clip(np.arctan2(-d[0], -d[2]) - self.torso[0], -np.radians(65), np.radians(65))
        pitch = np.clip(np.arctan2(d[1], np.hypot(d[0], d[2])), -np.radians(45), np.radians(35))
        self._neck_key(t0 + 0.05, self.neck)
        lead = self.rng.uniform(0.4, 0.8)
        self._neck_key(t0 + lead * T + 0.1, np.array([yaw, pitch, self.rng.normal(0, np.radians(2))]))

    def look_forward(self, t: float) -> None:
        r = self.rng
        self._neck_key(
            t,
            np.array(
                [
                    r.normal(0, np.radians(6)),
                    r.normal(np.radians(-8), np.radians(5)),
                    r.normal(0, np.radians(2)),
                ]
            ),
        )

    def pinch(self, phase: str) -> None:
        self.dwell(self.rng.uniform(0.08, 0.35))
        self.plan.labels.append(Label("pinch", self.t, self.t, {"phase": phase}))
        self.dwell(self.rng.uniform(0.1, 0.4))

    def flick(self) -> None:
        """Hard negative: a fast wrist flick (pronation + flexion twitch) without a pinch."""
        t0 = self.t
        base = self.arm_q.copy()
        up = self.rng.uniform(0.06, 0.11)
        amp = np.radians(self.rng.uniform(15, 35)) * self.rng.choice([-1.0, 1.0])
        q = base.copy()
        q[arm.J["pronation"] - 3] += amp
        q[arm.J["wrist_flex"] - 3] += np.radians(self.rng.uniform(10, 30))
        q[arm.J["elbow"] - 3] += np.radians(self.rng.uniform(-4, 4))
        self.arm_q = q
        self._key(t0 + up)
        self.arm_q = base
        self._key(t0 + up + self.rng.uniform(0.08, 0.16))
        self.plan.labels.append(Label("negative", t0, self.t, {"type": "flick"}))

    # ------------------------------------------------------------------ trials
    def _begin(self, task: str) -> float:
        if task in ("free", "hold"):  # visual control applies to the study's target tasks
            self.visual = False
        elif self.p.condition == "mixed":
            self.visual = bool(self.rng.random() < self.p.visual_fraction)
        else:
            self.visual = self.p.condition == "visual"
        if not self.visual:
            self.look_forward(self.t + 0.05)
        return self.t

    def _end(self, task: str, t0: float) -> None:
        cond = "visual" if self.visual else "proprioceptive"
        self.plan.labels.append(Label("task", t0, self.t, {"task": task, "condition": cond}))
        if self.visual:
            self._neck_key(self.t + 0.05, self.neck)
        self.visual = False
        self.look_forward(self.t + 0.4)

    def to_zone(self) -> None:
        zone = self.zone + self.rng.normal(0, 0.02, 3)
        self.reach(zone, "dropzone", in_front=True)

    def trial(self, task: str) -> None:
        r = self.rng
        if float(np.linalg.norm(self.wrist - self.zone)) > 0.08:
            self.to_zone()
        self.dwell(r.uniform(0.3, 1.2))
        t0 = self._begin(task)
        if task == "grab":
            self.reach(self.targets[r.integers(len(self.targets))], "target")
            self.pinch("grab")
            self.to_zone()
            self.pinch("release")
        elif task == "drop":
            self.pinch("grab")
            self.reach(self.targets[r.integers(len(self.targets))], "target")
            self.pinch("release")
            self.to_zone()
        elif task == "compound":
            a, b = r.choice(len(self.targets), 2, replace=False)
            self.reach(self.targets[a], "target")
            self.pinch("grab")
            self.reach(self.targets[b], "target")
            self.pinch("release")
            self.to_zone()
        elif task == "free":
            for _ in range(int(r.integers(3, 7))):
                self.reach(self.free_point(), "free", fast=bool(r.random() < 0.3))
                u = r.random()
                if u < 0.4:
                    self.pinch(r.choice(["grab", "release"]))
                elif u < 0.4 + self.p.flick_rate * 6:
                    self.dwell(r.uniform(0.1, 0.3))
                    self.flick()
                self.dwell(r.uniform(0.1, 0.8))
            self.to_zone()
        elif task == "hold":
            self.reach(self.free_point(out_of_view=True), "hold")
            hold = float(min(self.p.hold_max, r.exponential(7.0) + 2.0))
            h0 = self.t
            end = h0 + hold
            while self.t < end - 0.5:  # slow postural drift of a few cm while holding
                step = min(r.uniform(1.5, 4.0), end - self.t)
                tgt = self.wrist + r.normal(0, 0.012, 3)
                self.arm_q, self.wrist = arm.solve_arm(
                    self.body, self.torso, arm.ArmPose(tgt, *self.pose_params)
                )
                self._key(self.t + step)
            self.plan.labels.append(Label("hold", h0, self.t, {}))
            if r.random() < 0.5:
                self.pinch("grab")
            self.to_zone()
        else:
            raise ValueError(f"unknown task {task!r}")
        self._end(task, t0)

    def free_point(self, out_of_view: bool = False) -> F64:
        """A reachable wrist position around the body (right arm), optionally outside any FOV."""
        r = self.rng
        b = self.body
        S = np.array([b.shoulder_half_width, b.shoulder_height, 0.0])
        for _ in range(100):
            az = np.radians(r.uniform(-50, 170))  # 0 = lateral, 90 = forward, 180 = behind? (see below)
            el = np.radians(r.uniform(-75, 70))
            d = r.uniform(0.45, 0.95) * b.arm_length
            # az measured from lateral (+x) towards the front (-z) for az in (0, 90], behind for az < 0
            v = np.array([np.cos(el) * np.cos(az), np.sin(el), -np.cos(el) * np.sin(az)])
            p = S + d * v
            if p[0] < 0.05 and p[2] > -0.25:  # inside the torso / behind the back medially
                continue
            if p[2] > 0.05 and d < 0.65 * b.arm_length:  # close behind the shoulder: contorted
                continue
            if out_of_view:
                fwd = np.array([0.0, 0.0, -1.0])
                rel = p - np.array([0.0, b.eye_height, -0.05])
                ang = np.degrees(np.arccos(np.dot(rel, fwd) / np.linalg.norm(rel)))
                if ang < 75:
                    continue
            return p
        return S + np.array([0.2, -0.3, 0.1])

    def idle(self) -> None:
        r = self.rng
        if r.random() < 0.2:
            t0 = self.t
            self.reach(rest_position(self.body, r), "rest", in_front=True)
            self.dwell(r.uniform(1.0, 4.0))
            self.plan.labels.append(Label("rest", t0, self.t, {}))
        else:
            self.dwell(r.uniform(0.2, 1.0))

    def run(self) -> Plan:
        r = self.rng
        tasks = list(self.p.tasks)
        while self.t < self.duration:
            self.trial(tasks[int(r.integers(len(tasks)))])
            self.idle()
            if self.plan.neck_t[-1] < self.t - 2.0:
                self.look_forward(self.t)
        self.dwell(1.0)
        # keep head keyframes inside the body time range and moving now and then
        t_end = self.plan.body_t[-1]
        tt = self.plan.neck_t[-1]
        while tt < t_end:
            tt += r.uniform(1.5, 4.0)
            self.look_forward(tt)
        return self.plan
