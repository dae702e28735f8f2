"""Body kinematics: joint trajectories with analytic derivatives, the chain, forward kinematics, IK.

Chain (right arm; frames body->world, world y up, user facing -z, right = +x)::

    root (lumbar pivot, translating: postural sway)
     torso_yaw (y) - torso_lean (-x, + = forward) - torso_roll (-z, + = to the right)
      clavicle_elev (z) - clavicle_prot (y)            [2 DoF, at the sternoclavicular joint]
       shoulder (ball joint, exponential coordinates about a mid-range rest pose)   [3 DoF]
        elbow (x, flexion)                                                           [1 DoF]
         pronation (y, forearm long axis; joint angle = anatomical pronation - 90 deg) [1 DoF]
          wrist_flex (-x) - wrist_dev (-z)                                           [2 DoF]
      neck_yaw (y) - neck_pitch (x, + = up) - neck_roll (-z)  -> HMD

Segment frames: y along the segment towards its proximal joint, x the elbow flexion axis (lateral in
the rest pose), z = x cross y. The last frame is the ground-truth *wrist* frame: y along the forearm
towards the shoulder, z out through the palm, so the pinch point is ``p + R (0, -0.15, 0)``.

Every joint angle is a quintic Hermite spline through keyframes (rest-to-rest segments are exactly
minimum-jerk, Flash & Hogan 1985; via-points carry velocity) plus sums of sinusoids (sway, tremor), so
angle, rate and acceleration are analytic. The recursion below propagates angular velocity and
acceleration and linear velocity and acceleration exactly, which is what the IMU model needs.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as geo
from hoov_edge.sim.body import Body

F64 = NDArray[np.float64]

# Joint names in the order of the joint-variable vector (the shoulder takes 3 slots).
JOINTS: tuple[str, ...] = (
    "torso_yaw",
    "torso_lean",
    "torso_roll",
    "clav_elev",
    "clav_prot",
    "sh_x",
    "sh_y",
    "sh_z",
    "elbow",
    "pronation",
    "wrist_flex",
    "wrist_dev",
    "neck_yaw",
    "neck_pitch",
    "neck_roll",
)
J = {n: i for i, n in enumerate(JOINTS)}
ARM = slice(J["clav_elev"], J["wrist_dev"] + 1)

# Joint limits (rad), AAOS-style active ranges (an assumption, see docs/sim.md). The shoulder ball is
# limited through the IK (reach clamp, swivel range), not per coordinate.
LIMITS: dict[str, tuple[float, float]] = {
    "torso_yaw": (np.radians(-45), np.radians(45)),
    "torso_lean": (np.radians(-10), np.radians(30)),
    "torso_roll": (np.radians(-15), np.radians(15)),
    "clav_elev": (0.0, np.radians(40)),
    "clav_prot": (np.radians(-15), np.radians(30)),
    "elbow": (0.0, np.radians(150)),
    "pronation": (np.radians(-80), np.radians(80)),
    "wrist_flex": (np.radians(-70), np.radians(80)),
    "wrist_dev": (np.radians(-20), np.radians(30)),
    "neck_yaw": (np.radians(-75), np.radians(75)),
    "neck_pitch": (np.radians(-55), np.radians(45)),
    "neck_roll": (np.radians(-20), np.radians(20)),
}

# Shoulder rest pose of the exponential chart: humerus elevated 60 deg in the scapular plane (30 deg
# forward of lateral). Anatomical poses stay < ~150 deg from it, far from the chart's singularity (180).
SHOULDER_REST = geo.quat_from_axis_angle(
    np.array([np.sin(np.radians(30)), 0.0, np.cos(np.radians(30))]), np.radians(60)
)
_PRON_OFFSET = -np.pi / 2  # joint angle = anatomical pronation + this (0 anatomical = thumb up)


# ------------------------------------------------------------------------------------- trajectories
@dataclass
class Track:
    """Quintic Hermite spline through knots (zero knot accelerations) for D channels.

    ``warp`` (K-1,) optionally skews each segment in time, ``u = s + k s^3 (1 - s)^3`` (s the segment's
    normalised time; ``du/ds = 1`` and ``d2u/ds2 = 0`` at both ends, so knot velocities are kept and the
    acceleration stays continuous through via-points): k > 0 moves the speed peak earlier, giving the
    longer deceleration phase of human reaches. 0 <= k < 18 keeps u monotone.
    """

    t: F64  # (K,) strictly increasing
    q: F64  # (K, D)
    v: F64  # (K, D)
    warp: F64 | None = None  # (K-1,)

    def eval(self, t: F64) -> tuple[F64, F64, F64]:
        t = np.asarray(t, dtype=np.float64)
        k = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2)
        t0, t1 = self.t[k], self.t[k + 1]
        h = (t1 - t0)[:, None]
        s = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)[:, None]
        ws: F64 | float
        wss: F64 | float
        if self.warp is not None:
            kw = self.warp[k][:, None]
            sm = s * (1 - s)
            ws = 1 + 3 * kw * sm * sm * (1 - 2 * s)
            wss = 6 * kw * sm * ((1 - 2 * s) ** 2 - sm)
            s = s + kw * sm**3
        else:
            ws, wss = 1.0, 0.0
        inside = ((t >= self.t[0]) & (t <= self.t[-1]))[:, None]
        p0, p1, v0, v1 = self.q[k], self.q[k + 1], self.v[k], self.v[k + 1]
        s2, s3, s4, s5 = s * s, s**3, s**4, s**5
        h0 = 1 - 10 * s3 + 15 * s4 - 6 * s5
        h1 = s - 6 * s3 + 8 * s4 - 3 * s5
        h4 = -4 * s3 + 7 * s4 - 3 * s5
        d0 = -30 * s2 + 60 * s3 - 30 * s4
        d1 = 1 - 18 * s2 + 32 * s3 - 15 * s4
        d4 = -12 * s2 + 28 * s3 - 15 * s4
        dd0 = -60 * s + 180 * s2 - 120 * s3
        dd1 = -36 * s + 96 * s2 - 60 * s3
        dd4 = -24 * s + 84 * s2 - 60 * s3
        dp = p1 - p0
        q = p0 + (1 - h0) * dp + h * (h1 * v0 + h4 * v1)
        qd_u = -d0 * dp / h + d1 * v0 + d4 * v1  # dq/du / h
        qdd_u = -dd0 * dp / (h * h) + (dd1 * v0 + dd4 * v1) / h
        qd = qd_u * ws
        qdd = qdd_u * ws * ws + qd_u * wss / h
        # outside the knot range: hold the end values
        qd = np.where(inside, qd, 0.0)
        qdd = np.where(inside, qdd, 0.0)
        return q, qd, qdd


@dataclass
class SineBank:
    """sum_m amp[d, m] sin(2 pi f[m] t + phase[d, m]) for D channels."""

    f: F64  # (M,)
    amp: F64  # (D, M)
    phase: F64  # (D, M)

    def eval(self, t: F64) -> tuple[F64, F64, F64]:
        n, d = t.shape[0], self.amp.shape[0]
        q, qd, qdd = np.zeros((n, d)), np.zeros((n, d)), np.zeros((n, d))
        live = np.flatnonzero(np.any(self.amp != 0.0, axis=1))
        if live.size == 0:
            return q, qd, qdd
        w = 2 * np.pi * self.f
        amp = self.amp[live]
        # sin/cos of t*w once, then the phase by the angle-sum identities
        st, ct = np.sin(t[:, None] * w[None, :]), np.cos(t[:, None] * w[None, :])
        sp, cp = np.sin(self.phase[live]), np.cos(self.phase[live])
        s = st[:, None, :] * cp[None] + ct[:, None, :] * sp[None]
        c = ct[:, None, :] * cp[None] - st[:, None, :] * sp[None]
        q[:, live] = np.einsum("ndm,dm->nd", s, amp)
        qd[:, live] = np.einsum("ndm,dm->nd", c, amp * w)
        qdd[:, live] = -np.einsum("ndm,dm->nd", s, amp * w * w)
        return q, qd, qdd


@dataclass
class Motion:
    """The whole body's motion: joint tracks + additive sine banks + root translation."""

    body: Body
    tracks: list[tuple[slice, Track]]  # keyframed joint groups (slice into JOINTS)
    joint_noise: list[SineBank] = field(default_factory=list)  # each (len(JOINTS), M)
    root: SineBank | None = None  # (3, M) translation sway of the lumbar pivot, m
    t_end: float = 0.0

    def joint_state(self, t: F64) -> tuple[F64, F64, F64]:
        n = t.shape[0]
        q, qd, qdd = (np.zeros((n, len(JOINTS))) for _ in range(3))
        for sl, tr in self.tracks:
            a, b, c = tr.eval(t)
            q[:, sl], qd[:, sl], qdd[:, sl] = a, b, c
        for bank in self.joint_noise:
            a, b, c = bank.eval(t)
            q, qd, qdd = q + a, qd + b, qdd + c
        return q, qd, qdd

    def kinematics(self, t: F64) -> Kinematics:
        return forward(self.body, t, *self.joint_state(t), self.root)


# ---------------------------------------------------------------------------------- rotation helpers
def _rot(axis: F64, ang: F64) -> F64:
    return geo.quat_to_matrix(geo.quat_from_axis_angle(np.broadcast_to(axis, (*ang.shape, 3)), ang))


def _exp(phi: F64) -> F64:
    return geo.quat_to_matrix(geo.quat_from_rotvec(phi))


def _log(m: F64) -> F64:
    return geo.quat_to_rotvec(geo.matrix_to_quat(m))


def _ball_rates(phi: F64, phid: F64, phidd: F64) -> tuple[F64, F64]:
    """Body-frame angular velocity and acceleration of Exp(phi(t)) (right Jacobian and its rate)."""
    th2 = np.sum(phi * phi, axis=-1)
    th = np.sqrt(th2)
    small = th < 1e-4
    ths = np.where(small, 1.0, th)
    a = np.where(small, 0.5 - th2 / 24.0, (1 - np.cos(ths)) / ths**2)
    b = np.where(small, 1.0 / 6.0 - th2 / 120.0, (ths - np.sin(ths)) / ths**3)
    ap = np.sin(ths) / ths**2 - 2 * (1 - np.cos(ths)) / ths**3
    bp = (1 - np.cos(ths)) / ths**3 - 3 * (ths - np.sin(ths)) / ths**4
    a1 = np.where(small, -1.0 / 12.0 + th2 / 180.0, ap / ths)  # a'(th)/th
    b1 = np.where(small, -1.0 / 60.0 + th2 / 1260.0, bp / ths)
    pd = np.sum(phi * phid, axis=-1)  # th * th_dot
    c1 = np.cross(phi, phid)
    c2 = np.cross(phi, c1)
    w = phid - a[:, None] * c1 + b[:, None] * c2
    acc = (
        phidd
        - (a1 * pd)[:, None] * c1
        - a[:, None] * np.cross(phi, phidd)
        + (b1 * pd)[:, None] * c2
        + b[:, None] * (np.cross(phid, c1) + np.cross(phi, np.cross(phi, phidd)))
    )
    return w, acc


# ----------------------------------------------------------------------------------- forward chain
@dataclass
class Frame:
    R: F64  # (N,3,3) body->world
    p: F64  # (N,3) origin, world
    w: F64  # (N,3) angular velocity, world
    al: F64  # (N,3) angular acceleration, world
    v: F64  # (N,3)
    a: F64  # (N,3)


@dataclass
class Kinematics:
    t: F64
    wrist: Frame  # ground-truth wrist joint frame (after wrist flex/dev)
    forearm: Frame  # distal forearm (after pronation, at the wrist joint centre): carries the IMU
    head: Frame  # HMD frame (OpenXR view: -z forward)
    shoulder: F64  # (N,3) shoulder joint centre
    elbow: F64  # (N,3)


def _child(parent: Frame, offset: F64, const: F64 | None, rot: F64, w_rel: F64, al_rel: F64) -> Frame:
    """Joint located at ``offset`` (parent frame), constant rotation ``const``, then joint rotation
    ``rot`` with body-frame relative rates ``w_rel``, ``al_rel`` (child frame)."""
    r = (
        np.einsum("nij,j->ni", parent.R, offset)
        if offset.ndim == 1
        else np.einsum("nij,nj->ni", parent.R, offset)
    )
    p = parent.p + r
    v = parent.v + np.cross(parent.w, r)
    a = parent.a + np.cross(parent.al, r) + np.cross(parent.w, np.cross(parent.w, r))
    Rb = parent.R if const is None else parent.R @ const
    R = Rb @ rot
    wr = np.einsum("nij,nj->ni", R, w_rel)
    w = parent.w + wr
    al = parent.al + np.cross(parent.w, wr) + np.einsum("nij,nj->ni", R, al_rel)
    return Frame(R, p, w, al, v, a)


def _rev(parent: Frame, offset: F64, axis: F64, q: F64, qd: F64, qdd: F64) -> Frame:
    axis = np.asarray(axis, dtype=np.float64)
    return _child(parent, offset, None, _rot(axis, q), qd[:, None] * axis, qdd[:, None] * axis)


def _translate(parent: Frame, offset: F64) -> Frame:
    z = np.zeros_like(parent.p)
    return _child(parent, offset, None, np.broadcast_to(np.eye(3), parent.R.shape).copy(), z, z)


X, Y, Z = np.eye(3)
_REST_M = geo.quat_to_matrix(SHOULDER_REST)


def torso_offsets(body: Body) -> dict[str, F64]:
    up = body.shoulder_height - body.hip_height
    return {
        "sc": np.array([0.02, up, -0.02]),  # sternoclavicular joint, torso frame
        "neck": np.array([0.0, up + 0.05, 0.01]),
        "hmd": np.array([0.0, body.eye_height - body.shoulder_height - 0.05, -body.eye_forward - 0.02]),
    }


def forward(body: Body, t: F64, q: F64, qd: F64, qdd: F64, root: SineBank | None = None) -> Kinematics:
    """Forward kinematics with exact first and second derivatives at times ``t`` (N,)."""
    n = t.shape[0]
    zero = np.zeros((n, 3))
    rp = np.tile([0.0, body.hip_height, 0.0], (n, 1))
    rv, ra = zero.copy(), zero.copy()
    if root is not None:
        a, b, c = root.eval(t)
        rp, rv, ra = rp + a, b, c
    base = Frame(np.broadcast_to(np.eye(3), (n, 3, 3)).copy(), rp, zero, zero, rv, ra)
    off = torso_offsets(body)
    o = np.zeros(3)

    def col(name: str) -> tuple[F64, F64, F64]:
        i = J[name]
        return q[:, i], qd[:, i], qdd[:, i]

    f = _rev(base, o, Y, *col("torso_yaw"))
    f = _rev(f, o, -X, *col("torso_lean"))
    torso = _rev(f, o, -Z, *col("torso_roll"))
    f = _rev(torso, off["sc"], Z, *col("clav_elev"))
    clav = _rev(f, o, Y, *col("clav_prot"))
    sh = slice(J["sh_x"], J["sh_z"] + 1)
    phi, phid, phidd = q[:, sh], qd[:, sh], qdd[:, sh]
    w_rel, al_rel = _ball_rates(phi, phid, phidd)
    hum = _child(clav, np.array([body.clavicle, 0.0, 0.0]), _REST_M, _exp(phi), w_rel, al_rel)
    fe = _rev(hum, np.array([0.0, -body.upper_arm, 0.0]), X, *col("elbow"))
    pq, pqd, pqdd = col("pronation")
    fp = _rev(fe, o, Y, pq + _PRON_OFFSET, pqd, pqdd)
    forearm = _translate(fp, np.array([0.0, -body.forearm, 0.0]))
    f = _rev(forearm, o, -X, *col("wrist_flex"))
    wrist = _rev(f, o, -Z, *col("wrist_dev"))
    f = _rev(torso, off["neck"], Y, *col("neck_yaw"))
    f = _rev(f, o, X, *col("neck_pitch"))
    f = _rev(f, o, -Z, *col("neck_roll"))
    head = _translate(f, off["hmd"])
    return Kinematics(t, wrist, forearm, head, hum.p, fe.p)


# ---------------------------------------------------------------------------------------------- IK
@dataclass
class ArmPose:
    """Inputs of the IK for one keyframe (angles in rad)."""

    target: F64  # wrist joint centre, world (m)
    swivel: float = np.radians(20)  # elbow rotation about the shoulder-wrist axis, + = lateral/up
    pronation: float = np.radians(20)
    wrist_flex: float = 0.0
    wrist_dev: float = 0.0


def torso_frame(body: Body, torso_q: F64) -> tuple[F64, F64]:
    """Rotation and lumbar-pivot position of the torso for (yaw, lean, roll) without sway."""
    Rt = _rot(Y, np.atleast_1d(torso_q[0]))[0] @ _rot(-X, np.atleast_1d(torso_q[1]))[0]
    Rt = Rt @ _rot(-Z, np.atleast_1d(torso_q[2]))[0]
    return Rt, np.array([0.0, body.hip_height, 0.0])


SHOULDER_MAX = np.radians(150)  # largest rotation from the shoulder rest pose the IK accepts
SWIVEL_RANGE = (np.radians(-40), np.radians(80))


def solve_arm(body: Body, torso_q: F64, pose: ArmPose) -> tuple[F64, F64]:
    """Joint values (clav_elev .. wrist_dev, 9 numbers) that put the wrist at ``pose.target`` and the
    achieved wrist position (the target clamped to the reachable shell).

    Shoulder limit: if the requested swivel needs a shoulder rotation of more than 150 deg from the rest
    pose (contorted, with extreme humeral axial rotation), the swivel is searched over -40..80 deg and
    the solution with the smallest shoulder rotation is returned instead."""
    vals, w = _solve_arm(body, torso_q, pose)
    if np.linalg.norm(vals[2:5]) <= SHOULDER_MAX:
        return vals, w
    best = (float(np.linalg.norm(vals[2:5])), vals, w)
    for sw in np.linspace(*SWIVEL_RANGE, 13):
        v2, w2 = _solve_arm(body, torso_q, replace(pose, swivel=float(sw)))
        n2 = float(np.linalg.norm(v2[2:5]))
        if n2 < best[0]:
            best = (n2, v2, w2)
    return best[1], best[2]


def _solve_arm(body: Body, torso_q: F64, pose: ArmPose) -> tuple[F64, F64]:
    Rt, hip = torso_frame(body, torso_q)
    sc = hip + Rt @ torso_offsets(body)["sc"]
    L1, L2 = body.upper_arm, body.forearm
    down_t = -Rt[:, 1]
    lat_t = Rt[:, 0]
    ce, cp = 0.0, 0.0
    d_min = float(np.sqrt(L1 * L1 + L2 * L2 - 2 * L1 * L2 * np.cos(np.radians(30))))
    d_max = 0.985 * (L1 + L2)
    for it in range(5):
        Rc = Rt @ _rot(Z, np.array([ce]))[0] @ _rot(Y, np.array([cp]))[0]
        S = sc + Rc @ np.array([body.clavicle, 0.0, 0.0])
        D = np.asarray(pose.target, dtype=np.float64) - S
        d = float(np.linalg.norm(D))
        nvec = D / max(d, 1e-9)
        d = float(np.clip(d, d_min, d_max))
        cos_b = (L1 * L1 + d * d - L2 * L2) / (2 * L1 * d)
        beta = float(np.arccos(np.clip(cos_b, -1.0, 1.0)))
        u0 = down_t - np.dot(down_t, nvec) * nvec
        if np.linalg.norm(u0) < 1e-6:
            u0 = Rt[:, 2] - np.dot(Rt[:, 2], nvec) * nvec
        u0 /= np.linalg.norm(u0)
        ul = np.cross(nvec, u0)
        if np.dot(ul, lat_t) < 0:
            ul = -ul
        u = np.cos(pose.swivel) * u0 + np.sin(pose.swivel) * ul
        E = S + L1 * (np.cos(beta) * nvec + np.sin(beta) * u)
        h = (E - S) / L1
        # humeral elevation (angle from torso-down) drives the scapulohumeral rhythm (~2:1 above 30 deg)
        elev = float(np.arccos(np.clip(np.dot(h, down_t), -1.0, 1.0)))
        ht = Rt.T @ h
        az = float(np.arctan2(-ht[2], ht[0]))  # 0 lateral, +pi/2 forward
        if it == 4:
            break
        ce = float(np.clip(0.33 * max(0.0, elev - np.radians(30)), *LIMITS["clav_elev"]))
        cp = float(
            np.clip(0.2 * (az - np.radians(30)) * min(1.0, elev / np.radians(60)), *LIMITS["clav_prot"])
        )
    W = S + d * nvec
    f = (W - E) / L2
    xh = np.cross(u, nvec)
    xh /= np.linalg.norm(xh)
    yh = -h
    zh = np.cross(xh, yh)
    Rh = np.stack([xh, yh, zh], axis=1)
    phi = _log((Rc @ _REST_M).T @ Rh)
    elbow = float(np.arccos(np.clip(np.dot(h, f), -1.0, 1.0)))
    vals = np.array(
        [
            ce,
            cp,
            *phi,
            np.clip(elbow, *LIMITS["elbow"]),
            np.clip(pose.pronation, *LIMITS["pronation"]),
            np.clip(pose.wrist_flex, *LIMITS["wrist_flex"]),
            np.clip(pose.wrist_dev, *LIMITS["wrist_dev"]),
        ]
    )
    return vals, W
