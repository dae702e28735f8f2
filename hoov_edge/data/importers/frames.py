"""Frame and unit conversions of imported recordings: the one place that states them.

Session files use the project's world: right-handed, metres, **y up**, the user facing -z at rest
(OpenXR). Rotations are (w, x, y, z), body -> world (:mod:`hoov_edge.geometry`).

* ``world="yup"``: the input is already y up (OpenXR, Unity after handedness conversion, OptiTrack
  Motive's default "Y up" export): unchanged.
* ``world="zup"``: the input is z up (ENU, BROAD, Vicon, Qualisys, C3D files as usually written):
  ``p_yup = R(Q_ZUP_TO_YUP) p_zup``, ``q_yup = Q_ZUP_TO_YUP * q_zup`` with ``Q_ZUP_TO_YUP`` the -90 deg
  rotation about x (:data:`hoov_edge.geometry.Q_ZUP_TO_YUP`: x stays x, up becomes +y, north becomes -z).

Sensor and wrist frames: ``q_sensor = q_wrist * mount`` (``mount`` = wrist -> sensor rotation, the
session meta's ``device.mount_quat_wrist``), so ``q_wrist = q_sensor * conj(mount)``. Named mounts:

* ``box``: the wrist frame is the sensor's own (box) frame, ``mount`` = identity;
* ``forearm``: the simulator's nominal strap mount (sensor x towards the hand, z out of the back of the
  wrist; wrist y along the forearm towards the shoulder, z out through the palm).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge import geometry as g
from hoov_edge.fusion.mount import NOMINAL_MOUNT

F64 = NDArray[np.float64]

WORLDS: dict[str, F64] = {"yup": g.quat_identity(), "zup": g.Q_ZUP_TO_YUP}
LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": 0.001}
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}
ACC_UNITS = {"m/s2": 1.0, "g": 9.80665}
GYRO_UNITS = {"rad/s": 1.0, "deg/s": math.pi / 180.0}

# forearm: the band's nominal wearing (hoov_edge.fusion.mount.NOMINAL_MOUNT; the simulator's devices are
# it with a strap rotation and a misalignment)
MOUNTS: dict[str, F64] = {"box": g.quat_identity(), "forearm": np.array(NOMINAL_MOUNT, np.float64)}


def unit(table: dict[str, float], name: str, what: str) -> float:
    if name not in table:
        raise ValueError(f"unknown {what} unit {name!r} (one of {', '.join(table)})")
    return table[name]


def world_rotation(world: str) -> F64:
    if world not in WORLDS:
        raise ValueError(f"unknown world frame {world!r} (one of {', '.join(WORLDS)})")
    return WORLDS[world]


def to_world(pos: ArrayLike | None, quat: ArrayLike | None, world: str, length_unit: str = "m") -> tuple:
    """Positions (N, 3) in ``length_unit`` and rotations (N, 4) of the input frame -> the y-up world (m).
    NaN rows stay NaN."""
    qw = world_rotation(world)
    p = None
    if pos is not None:
        p = g.quat_rotate(qw, np.asarray(pos, np.float64) * unit(LENGTH_UNITS, length_unit, "length"))
    q = None
    if quat is not None:
        q = np.asarray(quat, np.float64)
        seen = np.all(np.isfinite(q), axis=-1, keepdims=True)  # quat_normalize would give the identity
        q = np.where(seen, g.quat_mul(qw, g.quat_normalize(np.where(seen, q, 1.0))), np.nan)
    return p, q


def parse_mount(text: str) -> F64:
    """``box``, ``forearm`` or ``w,x,y,z`` (wrist -> sensor rotation)."""
    if text in MOUNTS:
        return MOUNTS[text].copy()
    try:
        v = np.array([float(x) for x in text.split(",")], np.float64)
    except ValueError as exc:
        raise ValueError(f"mount {text!r}: not box, forearm or w,x,y,z") from exc
    if v.shape != (4,) or not np.all(np.isfinite(v)) or np.linalg.norm(v) < 1e-6:
        raise ValueError(f"mount {text!r}: need four finite numbers w,x,y,z (not all zero)")
    return g.quat_normalize(v)


def wrist_from_sensor(q_sensor: ArrayLike, mount: ArrayLike) -> F64:
    """Wrist orientation from the sensor's: ``q_sensor * conj(mount)``."""
    return g.quat_mul(np.asarray(q_sensor, np.float64), g.quat_conj(np.asarray(mount, np.float64)))
