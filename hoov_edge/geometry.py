"""Rotation maths: the only home of quaternions, rotation matrices and the 6D representation.

Conventions (the project's contract; every module converts through this one):

* Quaternions are ``(w, x, y, z)``, Hamilton product, unit norm. ``q`` maps body (sensor) coordinates to
  world coordinates: ``v_world = q * v_body * conj(q)`` and ``R(q) @ v_body``.
* Rotation matrices are ``(..., 3, 3)`` with the same meaning (body -> world, column vectors).
* The continuous 6D representation (Zhou et al., CVPR 2019) is the first two *columns* of the matrix,
  laid out as ``(..., 6) = [R[:, 0], R[:, 1]] = [R00, R10, R20, R01, R11, R21]``. Back to a matrix by
  Gram-Schmidt.
* World frame right-handed, **y up** (OpenXR); "heading" (yaw) is the rotation about world +y.

Every function is vectorised over any leading batch dimensions and accepts array-likes.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]

_EPS = 1e-12
UP = np.array([0.0, 1.0, 0.0])
# z-up (ENU, most motion-capture systems) -> the project's y-up world: -90 deg about x (x stays x,
# z up becomes +y, y north becomes -z): p_yup = R(Q_ZUP_TO_YUP) p_zup, q_yup = Q_ZUP_TO_YUP * q_zup.
Q_ZUP_TO_YUP = np.array([math.sqrt(0.5), -math.sqrt(0.5), 0.0, 0.0])


def _f(a: ArrayLike) -> Array:
    return np.asarray(a, dtype=np.float64)


# --------------------------------------------------------------------------------------------- quaternions
def quat_identity(shape: tuple[int, ...] = ()) -> Array:
    q = np.zeros((*shape, 4))
    q[..., 0] = 1.0
    return q


def quat_normalize(q: ArrayLike) -> Array:
    """Unit quaternion; a zero quaternion becomes the identity instead of NaN."""
    q = _f(q)
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    out = q / np.maximum(n, _EPS)
    bad = (n[..., 0] < _EPS) | ~np.isfinite(n[..., 0])
    if np.any(bad):
        out = np.where(bad[..., None], quat_identity(q.shape[:-1]), out)
    return out


def quat_canonical(q: ArrayLike) -> Array:
    """The representative of ``q``/``-q`` with ``w >= 0`` (double cover resolved)."""
    q = _f(q)
    return np.where(q[..., :1] < 0.0, -q, q)


def quat_conj(q: ArrayLike) -> Array:
    q = _f(q)
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def quat_mul(a: ArrayLike, b: ArrayLike) -> Array:
    """Hamilton product ``a * b`` (apply ``b`` first, then ``a``)."""
    a = _f(a)
    b = _f(b)
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack(
        (
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ),
        axis=-1,
    )


def quat_rotate(q: ArrayLike, v: ArrayLike) -> Array:
    """Rotate vectors ``v`` (..., 3) by unit quaternions ``q`` (..., 4): ``R(q) v``."""
    q = _f(q)
    v = _f(v)
    w = q[..., :1]
    u = q[..., 1:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def quat_to_matrix(q: ArrayLike) -> Array:
    q = quat_normalize(q)
    w, x, y, z = np.moveaxis(q, -1, 0)
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    m = np.stack(
        (
            1 - 2 * (yy + zz), 2 * (xy - wz), 2 * (xz + wy),
            2 * (xy + wz), 1 - 2 * (xx + zz), 2 * (yz - wx),
            2 * (xz - wy), 2 * (yz + wx), 1 - 2 * (xx + yy),
        ),
        axis=-1,
    )  # fmt: skip
    return m.reshape((*q.shape[:-1], 3, 3))


def matrix_to_quat(m: ArrayLike) -> Array:
    """Rotation matrix -> unit quaternion with ``w >= 0`` (Shepperd's method, branch-free selection)."""
    m = _f(m)
    m00, m01, m02 = m[..., 0, 0], m[..., 0, 1], m[..., 0, 2]
    m10, m11, m12 = m[..., 1, 0], m[..., 1, 1], m[..., 1, 2]
    m20, m21, m22 = m[..., 2, 0], m[..., 2, 1], m[..., 2, 2]
    # Four candidate (unnormalised) quaternions; pick the numerically best one per element.
    cands = np.stack(
        (
            np.stack((1 + m00 + m11 + m22, m21 - m12, m02 - m20, m10 - m01), -1),
            np.stack((m21 - m12, 1 + m00 - m11 - m22, m01 + m10, m02 + m20), -1),
            np.stack((m02 - m20, m01 + m10, 1 - m00 + m11 - m22, m12 + m21), -1),
            np.stack((m10 - m01, m02 + m20, m12 + m21, 1 - m00 - m11 + m22), -1),
        ),
        axis=-2,
    )
    diag = np.stack((m00 + m11 + m22, m00, m11, m22), -1)
    idx = np.argmax(diag, axis=-1)
    q = np.take_along_axis(cands, idx[..., None, None], axis=-2)[..., 0, :]
    return quat_canonical(quat_normalize(q))


def quat_from_axis_angle(axis: ArrayLike, angle: ArrayLike) -> Array:
    axis = _f(axis)
    angle = _f(angle)
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    u = axis / np.maximum(n, _EPS)
    half = 0.5 * angle[..., None]
    return np.concatenate((np.cos(half), np.sin(half) * u), axis=-1)


def quat_from_rotvec(rv: ArrayLike) -> Array:
    """Rotation vector (axis * angle, rad) -> quaternion; exact near zero."""
    rv = _f(rv)
    theta = np.linalg.norm(rv, axis=-1, keepdims=True)
    half = 0.5 * theta
    # sin(theta/2)/theta with its Taylor series near 0
    small = theta < 1e-6
    k = np.where(small, 0.5 - theta * theta / 48.0, np.sin(half) / np.where(small, 1.0, theta))
    return np.concatenate((np.cos(half), k * rv), axis=-1)


def quat_to_rotvec(q: ArrayLike) -> Array:
    """Quaternion -> rotation vector with angle in [0, pi]."""
    q = quat_canonical(quat_normalize(q))
    w = np.clip(q[..., :1], -1.0, 1.0)
    s = np.linalg.norm(q[..., 1:], axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2(s, w)
    small = s < 1e-9
    k = np.where(small, 2.0 / np.maximum(w, _EPS), angle / np.where(small, 1.0, s))
    return k * q[..., 1:]


def quat_angle(q1: ArrayLike, q2: ArrayLike) -> Array:
    """Angle between rotations (rad): the paper's MAD, ``theta = 2 arccos |q1 . q2|``."""
    d = np.abs(np.sum(quat_normalize(q1) * quat_normalize(q2), axis=-1))
    return 2.0 * np.arccos(np.clip(d, 0.0, 1.0))


def slerp(q0: ArrayLike, q1: ArrayLike, t: ArrayLike) -> Array:
    """Spherical linear interpolation along the shorter arc; ``t`` broadcasts over the batch."""
    q0 = quat_normalize(q0)
    q1 = quat_normalize(q1)
    t = _f(t)[..., None]
    d = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(d < 0.0, -q1, q1)
    d = np.abs(d)
    theta = np.arccos(np.clip(d, -1.0, 1.0))
    sin_t = np.sin(theta)
    lin = sin_t < 1e-6
    safe = np.where(lin, 1.0, sin_t)
    w0 = np.where(lin, 1.0 - t, np.sin((1.0 - t) * theta) / safe)
    w1 = np.where(lin, t, np.sin(t * theta) / safe)
    return quat_normalize(w0 * q0 + w1 * q1)


# ---------------------------------------------------------------------------------------------------- 6D
def matrix_to_6d(m: ArrayLike) -> Array:
    """First two columns, ``[R[:,0], R[:,1]]`` -> (..., 6)."""
    m = _f(m)
    return np.concatenate((m[..., :, 0], m[..., :, 1]), axis=-1)


def sixd_to_matrix(d6: ArrayLike) -> Array:
    """Gram-Schmidt: (..., 6) -> the nearest-by-construction rotation matrix (..., 3, 3)."""
    d6 = _f(d6)
    a1 = d6[..., 0:3]
    a2 = d6[..., 3:6]
    b1 = a1 / np.maximum(np.linalg.norm(a1, axis=-1, keepdims=True), _EPS)
    a2p = a2 - np.sum(b1 * a2, axis=-1, keepdims=True) * b1
    b2 = a2p / np.maximum(np.linalg.norm(a2p, axis=-1, keepdims=True), _EPS)
    b3 = np.cross(b1, b2)
    return np.stack((b1, b2, b3), axis=-1)


def quat_to_6d(q: ArrayLike) -> Array:
    return matrix_to_6d(quat_to_matrix(q))


def sixd_to_quat(d6: ArrayLike) -> Array:
    return matrix_to_quat(sixd_to_matrix(d6))


# ----------------------------------------------------------------------------------------------- heading
def yaw_of_quat(q: ArrayLike) -> Array:
    """Heading angle (rad, in [-pi, pi)) about world +y: the angle of the twist of ``q`` about up."""
    q = quat_normalize(q)
    ang = 2.0 * np.arctan2(q[..., 2], q[..., 0])
    return (ang + np.pi) % (2.0 * np.pi) - np.pi


def heading_quat(q: ArrayLike) -> Array:
    """Yaw-only rotation about world +y that is the twist of ``q`` about the up axis.

    Used to build heading-invariant frames: ``conj(heading_quat(q_head)) * x`` rotates world data into
    the head's yaw-only frame. For a rotation exactly 180 deg about a horizontal axis the twist is
    undefined; the identity is returned there.
    """
    q = quat_normalize(q)
    t = np.zeros_like(q)
    t[..., 0] = q[..., 0]
    t[..., 2] = q[..., 2]
    return quat_canonical(quat_normalize(t))


def quat_from_yaw(yaw: ArrayLike) -> Array:
    yaw = _f(yaw)
    return quat_from_axis_angle(np.broadcast_to(UP, (*yaw.shape, 3)), yaw)


def quat_from_vectors(u: ArrayLike, v: ArrayLike) -> Array:
    """Shortest rotation taking direction ``u`` onto direction ``v``."""
    u = _f(u)
    v = _f(v)
    u = u / np.maximum(np.linalg.norm(u, axis=-1, keepdims=True), _EPS)
    v = v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), _EPS)
    d = np.sum(u * v, axis=-1, keepdims=True)
    c = np.cross(u, v)
    q = np.concatenate((1.0 + d, c), axis=-1)
    # antiparallel: any axis orthogonal to u
    anti = d[..., 0] < -1.0 + 1e-9
    if np.any(anti):
        alt = np.cross(u, np.array([1.0, 0.0, 0.0]))
        weak = np.linalg.norm(alt, axis=-1) < 1e-6
        alt = np.where(weak[..., None], np.cross(u, np.array([0.0, 0.0, 1.0])), alt)
        q = np.where(anti[..., None], np.concatenate((np.zeros_like(d), alt), axis=-1), q)
    return quat_normalize(q)


# ------------------------------------------------------------------------------------------- lane forms
# Component-wise forms used by the per-sample fusion kernels (hoov_edge.fusion). A "lane" value is either a
# Python float (one stream, the fast streaming path) or a numpy array (a batch of streams or samples).
# They use only + - * / and a correctly rounded sqrt, so evaluating them on floats or on arrays gives
# bit-identical results. Quaternions are 4-tuples (w, x, y, z), vectors 3-tuples.
def _lsqrt(x):
    return math.sqrt(x) if isinstance(x, float) else np.sqrt(x)


def lq_mul(a: tuple, b: tuple) -> tuple:
    """Hamilton product ``a * b`` on component tuples."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def lq_conj(q: tuple) -> tuple:
    return (q[0], -q[1], -q[2], -q[3])


def lq_normalize(q: tuple) -> tuple:
    """Unit quaternion (the caller guarantees a non-zero input)."""
    w, x, y, z = q
    n = _lsqrt(w * w + x * x + y * y + z * z)
    return (w / n, x / n, y / n, z / n)


def lq_angle(a: tuple, b: tuple) -> float:
    """:func:`quat_angle` on component tuples (unit quaternions, either sign), rad."""
    d = abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3])
    return 2.0 * math.acos(min(1.0, d))


def lq_matrix(q: tuple) -> tuple:
    """Row-major 9-tuple of R(q) (q unit)."""
    w, x, y, z = q
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    return (
        1.0 - 2.0 * (yy + zz), 2.0 * (xy - wz), 2.0 * (xz + wy),
        2.0 * (xy + wz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz - wx),
        2.0 * (xz - wy), 2.0 * (yz + wx), 1.0 - 2.0 * (xx + yy),
    )  # fmt: skip


def lm_apply(m: tuple, v: tuple) -> tuple:
    """``M v`` for a row-major 9-tuple matrix."""
    return (
        m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
        m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
        m[6] * v[0] + m[7] * v[1] + m[8] * v[2],
    )


def lm_apply_t(m: tuple, v: tuple) -> tuple:
    """``M^T v`` for a row-major 9-tuple matrix."""
    return (
        m[0] * v[0] + m[3] * v[1] + m[6] * v[2],
        m[1] * v[0] + m[4] * v[1] + m[7] * v[2],
        m[2] * v[0] + m[5] * v[1] + m[8] * v[2],
    )


def lm_6d(m: tuple) -> tuple:
    """The 6D representation ``[R00, R10, R20, R01, R11, R21]`` of a row-major 9-tuple matrix."""
    return (m[0], m[3], m[6], m[1], m[4], m[7])


def lq_from_rotvec_small(rx, ry, rz) -> tuple:
    """exp of a rotation vector (rad) by the Taylor series of cos(θ/2) and sin(θ/2)/θ to θ^8, normalised.

    Exact to < 1e-9 rad for |θ| < 1 rad (a 2000 dps gyro over 8 ms is 0.28 rad); no transcendental
    functions, so float and array evaluation agree bit for bit.
    """
    t2 = rx * rx + ry * ry + rz * rz
    h2 = 0.25 * t2  # (θ/2)^2
    c = 1.0 - h2 * (0.5 - h2 * (1.0 / 24.0 - h2 * (1.0 / 720.0 - h2 * (1.0 / 40320.0))))
    s = 0.5 * (1.0 - h2 * (1.0 / 6.0 - h2 * (1.0 / 120.0 - h2 * (1.0 / 5040.0 - h2 * (1.0 / 362880.0)))))
    return lq_normalize((c, s * rx, s * ry, s * rz))
