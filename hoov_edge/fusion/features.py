"""Network features X (per IMU sample) and S (last tracked frames), all in the hand-off frame.

Layout version 1 (``FEATURE_LAYOUT_VERSION``):

X (``X_DIM`` = 21) per IMU sample, in the hand-off frame ``L`` (origin = head position at hand-off, axes =
the head's yaw-only heading frame at hand-off, y up)::

    0:3   acc        gravity-compensated specific force rotated into L:  R_L^T (R_imu a - [0, g, 0])  (m/s^2)
    3:6   gyro       angular velocity rotated into L:                   R_L^T R_imu w               (rad/s)
    6:9   head_pos   R_L^T (p_head - origin)                                                        (m)
    9:15  head_rot   6D of R_L^T R_head
    15:21 wrist_rot  6D of R_L^T R_wrist,  R_wrist = R(q_imu * conj(q_mount))  (EKF, mount-corrected)

S (``S_LEN`` = 5 rows, oldest first, ``S_DIM`` = 18) = the last five headset-tracked frames before
hand-off::

    0:3   wrist_pos  3:9 wrist_rot 6D   9:12 head_pos   12:18 head_rot 6D    (same transforms as above)

Why accel/gyro are rotated (not raw sensor-frame): the raw values depend on how the strap sits (q_mount
differs per wearer and per wearing) and on the absolute heading; rotated by the EKF orientation they are
independent of the strap and of the heading, and the gravity-compensated acceleration is directly the
second derivative of the wrist position the network regresses. The price is that EKF tilt error leaks
gravity (0.5 deg -> 0.09 m/s^2), small next to arm accelerations.

The per-sample kernel :func:`x_row_lanes` is written once on component tuples (floats or arrays, see
``geometry`` lane forms): :func:`build_x` evaluates it on whole arrays, the streaming runtime on Python
floats, and both give bit-identical float32 rows.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge import geometry as g
from hoov_edge._types import Lane

FEATURE_LAYOUT_VERSION = 1
X_DIM = 21
S_DIM = 18
S_LEN = 5
GRAVITY = 9.80665  # m/s^2, standard gravity; the EKF uses the same constant

X_SLICES: dict[str, slice] = {
    "acc": slice(0, 3),
    "gyro": slice(3, 6),
    "head_pos": slice(6, 9),
    "head_rot": slice(9, 15),
    "wrist_rot": slice(15, 21),
}
S_SLICES: dict[str, slice] = {
    "wrist_pos": slice(0, 3),
    "wrist_rot": slice(3, 9),
    "head_pos": slice(9, 12),
    "head_rot": slice(12, 18),
}
DEFAULT_PINCH_OFFSET = (0.0, -0.15, 0.0)  # m, wrist frame: y along the forearm towards the shoulder


def _vec(a: ArrayLike, n: int, name: str) -> NDArray[np.float64]:
    a = np.asarray(a, dtype=np.float64)
    if a.shape[-1:] != (n,):
        raise ValueError(f"{name}: expected last dimension {n}, got shape {a.shape}")
    return a


@dataclass(frozen=True)
class HandoffFrame:
    """The local frame of one out-of-view segment: ``origin`` (3,) m and yaw-only ``q`` (4,) local->world."""

    origin: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    q: NDArray[np.float64] = field(default_factory=lambda: g.quat_identity())

    def __post_init__(self) -> None:
        o = _vec(self.origin, 3, "origin").reshape(3)
        q = g.quat_normalize(_vec(self.q, 4, "q").reshape(4))
        if abs(q[1]) > 1e-9 or abs(q[3]) > 1e-9:
            raise ValueError(f"HandoffFrame: q must be a rotation about world y (yaw only), got {q}")
        q = g.quat_canonical(g.quat_normalize(np.array([q[0], 0.0, q[2], 0.0])))
        if not (np.all(np.isfinite(o)) and np.all(np.isfinite(q))):
            raise ValueError("HandoffFrame: origin and q must be finite")
        object.__setattr__(self, "origin", o)
        object.__setattr__(self, "q", q)

    # component forms for the lane kernels
    def lanes(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """(origin 3-tuple, (cos yaw, sin yaw, q_w, q_y)) as Python floats; ``q`` is yaw-only."""
        w, y = float(self.q[0]), float(self.q[2])
        return tuple(float(v) for v in self.origin), (1.0 - 2.0 * y * y, 2.0 * w * y, w, y)

    def pos_to_local(self, p: ArrayLike) -> NDArray[np.float64]:
        p = _vec(p, 3, "p")
        return g.quat_rotate(g.quat_conj(self.q), p - self.origin)

    def pos_to_world(self, p: ArrayLike) -> NDArray[np.float64]:
        p = _vec(p, 3, "p")
        return g.quat_rotate(self.q, p) + self.origin

    def quat_to_local(self, q: ArrayLike) -> NDArray[np.float64]:
        return g.quat_mul(g.quat_conj(self.q), _vec(q, 4, "q"))

    def quat_to_world(self, q: ArrayLike) -> NDArray[np.float64]:
        return g.quat_mul(self.q, _vec(q, 4, "q"))

    def vec_to_local(self, v: ArrayLike) -> NDArray[np.float64]:
        """Free vectors (velocity, acceleration): rotation only."""
        return g.quat_rotate(g.quat_conj(self.q), _vec(v, 3, "v"))

    def to_dict(self) -> dict[str, object]:
        return {"origin": [float(v) for v in self.origin], "q": [float(v) for v in self.q]}

    @classmethod
    def from_dict(cls, d: dict[str, object]) -> HandoffFrame:
        try:
            return cls(origin=np.asarray(d["origin"], float), q=np.asarray(d["q"], float))
        except (KeyError, TypeError) as exc:
            raise ValueError(f"HandoffFrame.from_dict: bad dict {d!r}") from exc


def handoff_frame(head_pos: ArrayLike, head_quat: ArrayLike) -> HandoffFrame:
    """Frame at hand-off: origin = head position, axes = the head's yaw-only heading frame."""
    p = _vec(head_pos, 3, "head_pos").reshape(3)
    q = _vec(head_quat, 4, "head_quat").reshape(4)
    return HandoffFrame(origin=p, q=g.heading_quat(q))  # exactly yaw-only: x = z = 0


# ------------------------------------------------------------------------------------------ lane kernels
def _yaw_t(fr: tuple, v0: Lane, v1: Lane, v2: Lane) -> tuple:
    """R_L^T v for the yaw-only frame rotation (c, s) = (cos, sin) of its yaw."""
    c, sn = fr[0], fr[1]
    return (c * v0 - sn * v2, v1, sn * v0 + c * v2)


def _local_rot6(fr: tuple, q: tuple) -> tuple:
    """6D of R_L^T R(q) via the quaternion conj(q_L) * normalize(q) (q_L = (fw, 0, fy, 0))."""
    w, x, y, z = g.lq_normalize(q)
    aw, ay = fr[2], -fr[3]
    lw = aw * w - ay * y
    lx = aw * x + ay * z
    ly = aw * y + ay * w
    lz = aw * z - ay * x
    xx, yy, zz = lx * lx, ly * ly, lz * lz
    xy, xz, yz = lx * ly, lx * lz, ly * lz
    wx, wy, wz = lw * lx, lw * ly, lw * lz
    return (
        1.0 - 2.0 * (yy + zz), 2.0 * (xy + wz), 2.0 * (xz - wy),
        2.0 * (xy - wz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz + wx),
    )  # fmt: skip


def x_row_lanes(
    origin: tuple, fr: tuple, acc: tuple, gyro: tuple, head_pos: tuple, head_quat: tuple, imu_quat: tuple,
    wrist_quat: tuple,
) -> tuple:  # fmt: skip
    """The 21 X components for one sample (or one array of samples per component); ``fr`` from
    :meth:`HandoffFrame.lanes`."""
    ri = g.lq_matrix(g.lq_normalize(imu_quat))
    aw = g.lm_apply(ri, acc)
    ww = g.lm_apply(ri, gyro)
    return (
        *_yaw_t(fr, aw[0], aw[1] - GRAVITY, aw[2]),
        *_yaw_t(fr, ww[0], ww[1], ww[2]),
        *_yaw_t(fr, head_pos[0] - origin[0], head_pos[1] - origin[1], head_pos[2] - origin[2]),
        *_local_rot6(fr, head_quat),
        *_local_rot6(fr, wrist_quat),
    )


def s_row_lanes(
    origin: tuple, fr: tuple, wrist_pos: tuple, wrist_quat: tuple, head_pos: tuple, head_quat: tuple
) -> tuple:
    return (
        *_yaw_t(fr, wrist_pos[0] - origin[0], wrist_pos[1] - origin[1], wrist_pos[2] - origin[2]),
        *_local_rot6(fr, wrist_quat),
        *_yaw_t(fr, head_pos[0] - origin[0], head_pos[1] - origin[1], head_pos[2] - origin[2]),
        *_local_rot6(fr, head_quat),
    )


def _cols(a: NDArray[np.float64]) -> tuple:
    return tuple(np.ascontiguousarray(a[:, j]) for j in range(a.shape[1]))


def _rows2d(a: ArrayLike, n: int, name: str) -> NDArray[np.float64]:
    a = _vec(a, n, name)
    if a.ndim == 1:
        a = a[None, :]
    if a.ndim != 2:
        raise ValueError(f"{name}: expected (N, {n}), got {a.shape}")
    return a


def build_x(
    frame: HandoffFrame,
    acc: ArrayLike,
    gyro: ArrayLike,
    head_pos: ArrayLike,
    head_quat: ArrayLike,
    imu_quat: ArrayLike,
    wrist_quat: ArrayLike,
) -> NDArray[np.float32]:
    """X (N, 21) float32 from raw sensor-frame ``acc`` (m/s^2) / ``gyro`` (rad/s), world head pose, the EKF
    IMU orientation ``imu_quat`` (sensor->world) and the mount-corrected wrist orientation ``wrist_quat``."""
    arrs = [
        _rows2d(acc, 3, "acc"),
        _rows2d(gyro, 3, "gyro"),
        _rows2d(head_pos, 3, "head_pos"),
        _rows2d(head_quat, 4, "head_quat"),
        _rows2d(imu_quat, 4, "imu_quat"),
        _rows2d(wrist_quat, 4, "wrist_quat"),
    ]
    n = arrs[0].shape[0]
    if any(a.shape[0] != n for a in arrs):
        raise ValueError(f"build_x: inconsistent lengths {[a.shape[0] for a in arrs]}")
    if n == 0:
        return np.zeros((0, X_DIM), np.float32)
    origin, rl = frame.lanes()
    cols = x_row_lanes(origin, rl, *(_cols(a) for a in arrs))
    return np.stack(cols, axis=1).astype(np.float32)


def build_s(
    frame: HandoffFrame,
    wrist_pos: ArrayLike,
    wrist_quat: ArrayLike,
    head_pos: ArrayLike,
    head_quat: ArrayLike,
) -> NDArray[np.float32]:
    """S (5, 18) float32 from the last k >= 1 tracked frames (oldest first, world frame).

    With k > 5 only the last five are used; with k < 5 the oldest frame is repeated at the front.
    """
    arrs = [
        _rows2d(wrist_pos, 3, "wrist_pos"),
        _rows2d(wrist_quat, 4, "wrist_quat"),
        _rows2d(head_pos, 3, "head_pos"),
        _rows2d(head_quat, 4, "head_quat"),
    ]
    k = arrs[0].shape[0]
    if any(a.shape[0] != k for a in arrs):
        raise ValueError(f"build_s: inconsistent lengths {[a.shape[0] for a in arrs]}")
    if k == 0:
        raise ValueError("build_s: needs at least one tracked frame")
    idx = np.clip(np.arange(k - S_LEN, k), 0, k - 1)
    arrs = [a[idx] for a in arrs]
    origin, rl = frame.lanes()
    cols = s_row_lanes(origin, rl, *(_cols(a) for a in arrs))
    return np.stack(cols, axis=1).astype(np.float32)


# --------------------------------------------------------------------------------------- targets / decode
def encode_target(frame: HandoffFrame, wrist_pos_world: ArrayLike, wrist_quat_world: ArrayLike) -> NDArray:
    """World wrist pose -> (..., 9) = [pos 3, rot 6D] in the hand-off frame (float64)."""
    p = frame.pos_to_local(wrist_pos_world)
    r = g.quat_to_6d(frame.quat_to_local(wrist_quat_world))
    return np.concatenate((p, r), axis=-1)


def decode_pose(frame: HandoffFrame, pred: ArrayLike) -> tuple[NDArray, NDArray]:
    """(..., 9) prediction [pos 3, rot 6D] in the hand-off frame -> (pos_world (..., 3), quat_world (..., 4)).

    ``quat_world`` is canonical (w >= 0)."""
    pred = _vec(pred, 9, "pred")
    pos = frame.pos_to_world(pred[..., :3])
    quat = g.quat_canonical(frame.quat_to_world(g.sixd_to_quat(pred[..., 3:9])))
    return pos, quat


def pinch_point(pos: ArrayLike, quat: ArrayLike, offset: ArrayLike = DEFAULT_PINCH_OFFSET) -> NDArray:
    """Pinch point = wrist position + R_wrist offset (m, wrist frame: y towards the shoulder, z palm down)."""
    return _vec(pos, 3, "pos") + g.quat_rotate(_vec(quat, 4, "quat"), _vec(offset, 3, "offset"))
