"""LSM6DSOX-like IMU on the dorsal wrist: placement, ideal signals, error model, int16 output.

Ideal signals are exact functions of the motion (see :mod:`hoov_edge.sim.arm`): for the sensor at
lever arm ``r`` on the distal forearm frame F,
``gyro = R_s^T w_F`` and ``acc = R_s^T (a_F + al_F x r + w_F x (w_F x r) - g)`` with
``g = (0, -9.80665, 0)`` (specific force: a still sensor reads +g on its up axis).

Error model (per axis, per session; typical figures quoted from ST's LSM6DSOX datasheet DS13091: rate
noise density 3.8 mdps/sqrt(Hz), zero-rate level +-1 dps, acceleration noise density 110 ug/sqrt(Hz) at
+-16 g):

* gyro: white noise 3.8 mdps/sqrt(Hz) (sigma = ND sqrt(ODR/2)), turn-on zero-rate offset U(+-1 dps),
  slow drift = warm-up exponential N(0, 0.1 dps) with tau U(30, 120) s + random walk, scale +-1 %,
  cross-axis +-1 %, full scale +-2000 dps (70 mdps/LSB);
* accel: white noise U(70, 110) ug/sqrt(Hz), zero-g offset U(+-20 mg), scale +-1 %, cross-axis +-1 %,
  full scale +-8 g (0.244 mg/LSB);
* both saturate at the int16 range and are quantised; SI floats are ``raw * sensitivity``.
* timing: true ODR = 427 Hz * (1 + e), e ~ N(0, 1 %) clipped to +-2.5 % (per device); reported
  timestamps = true instants + N(0, 20 us) jitter, quantised to the 32768 Hz RTC tick.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as geo
from hoov_edge.sim.arm import Frame
from hoov_edge.sim.body import Body

F64 = NDArray[np.float64]

G = 9.80665
GRAVITY = np.array([0.0, -G, 0.0])
ODR_NOMINAL = 427.0  # Hz
ACC_SENS_8G = 0.244e-3 * G  # m/s^2 per LSB at +-8 g
GYRO_SENS_2000 = np.radians(70e-3)  # rad/s per LSB at +-2000 dps
RTC_TICK = 1.0 / 32768.0  # s


@dataclass
class ImuDevice:
    """One wristband: placement on the forearm and its sensor's error parameters (SI units)."""

    odr_true: float
    offset_forearm: F64  # sensor position in the distal-forearm frame (m)
    mount_quat: F64  # forearm frame -> sensor frame rotation (R_sensor = R_forearm R(mount))
    strap_rotation: float  # rad about the forearm axis
    gyro_bias0: F64  # rad/s
    gyro_warm: F64  # rad/s, warm-up drift amplitude
    gyro_tau: float  # s
    gyro_rw: float  # rad/s/sqrt(s)
    gyro_M: F64  # (3,3) I + scale + cross-axis
    gyro_sigma: float  # rad/s per sample
    acc_bias: F64  # m/s^2
    acc_M: F64
    acc_sigma: float  # m/s^2 per sample
    acc_sens: float = ACC_SENS_8G
    gyro_sens: float = GYRO_SENS_2000
    ts_jitter: float = 20e-6
    ideal: bool = False

    def to_meta(self) -> dict[str, object]:
        return {
            "model": "LSM6DSOX-like (simulated)",
            "odr_nominal_hz": ODR_NOMINAL,
            "odr_true_hz": self.odr_true,
            "mount_offset_forearm_m": self.offset_forearm.tolist(),
            "mount_quat_forearm": self.mount_quat.tolist(),
            "strap_rotation_rad": self.strap_rotation,
            "acc_sensitivity": self.acc_sens,
            "gyro_sensitivity": self.gyro_sens,
            "acc_full_scale_g": 8,
            "gyro_full_scale_dps": 2000,
            "gyro_bias0_rad_s": self.gyro_bias0.tolist(),
            "acc_bias_m_s2": self.acc_bias.tolist(),
            "gyro_noise_sigma_rad_s": self.gyro_sigma,
            "acc_noise_sigma_m_s2": self.acc_sigma,
            "ideal": self.ideal,
        }


def _misalign(rng: np.random.Generator, scale: float, cross: float) -> F64:
    m = np.eye(3) + np.diag(rng.uniform(-scale, scale, 3))
    off = rng.uniform(-cross, cross, (3, 3))
    np.fill_diagonal(off, 0.0)
    return m + off


def sample_device(
    rng: np.random.Generator, body: Body, ideal: bool = False, odr: float = ODR_NOMINAL
) -> ImuDevice:
    """Placement: 1-3 cm proximal of the wrist joint on the dorsal side, strap rotation U(+-25 deg)
    about the forearm axis, +-3 deg fixed misalignment. Nominal axes: x towards the hand, z out of the
    back of the wrist."""
    strap = float(np.radians(rng.uniform(-25, 25)))
    q_strap = geo.quat_from_axis_angle(np.array([0.0, 1.0, 0.0]), strap)
    nominal = geo.matrix_to_quat(np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]).T)
    mis = geo.quat_from_rotvec(np.radians(rng.uniform(-3, 3, 3)))
    mount = geo.quat_normalize(geo.quat_mul(geo.quat_mul(q_strap, nominal), mis))
    offset = geo.quat_rotate(
        q_strap, np.array([rng.uniform(-0.005, 0.005), rng.uniform(0.01, 0.03), -(body.wrist_radius + 0.006)])
    )
    odr_true = float(odr * (1.0 + np.clip(rng.normal(0, 0.01), -0.025, 0.025)))
    bw = odr_true / 2.0
    return ImuDevice(
        odr_true=odr_true,
        offset_forearm=offset,
        mount_quat=mount,
        strap_rotation=strap,
        gyro_bias0=np.radians(rng.uniform(-1.0, 1.0, 3)),
        gyro_warm=np.radians(rng.normal(0, 0.1, 3)),
        gyro_tau=float(rng.uniform(30, 120)),
        gyro_rw=float(np.radians(rng.uniform(0.5, 2.0) * 1e-3)),
        gyro_M=_misalign(rng, 0.01, 0.01),
        gyro_sigma=float(np.radians(3.8e-3) * np.sqrt(bw)),
        acc_bias=rng.uniform(-0.02, 0.02, 3) * G,
        acc_M=_misalign(rng, 0.01, 0.01),
        acc_sigma=float(rng.uniform(70e-6, 110e-6) * G * np.sqrt(bw)),
        ideal=ideal,
    )


def sample_times(rng: np.random.Generator, dev: ImuDevice, t0: float, t1: float) -> tuple[F64, F64]:
    """True sampling instants in [t0, t1) and the device's reported timestamps."""
    n = int(np.floor((t1 - t0) * dev.odr_true))
    t_true = t0 + np.arange(n) / dev.odr_true
    if dev.ideal:
        return t_true, t_true.copy()
    t_rep = np.round((t_true + rng.normal(0, dev.ts_jitter, n)) / RTC_TICK) * RTC_TICK
    # a reported clock never runs backwards
    t_rep = np.maximum.accumulate(t_rep)
    return t_true, t_rep


@dataclass
class IdealImu:
    pos: F64  # sensor position (world)
    quat: F64  # sensor orientation (sensor->world)
    acc: F64  # specific force, sensor frame
    gyro: F64  # rad/s, sensor frame


def ideal_signals(forearm: Frame, dev: ImuDevice) -> IdealImu:
    r = np.einsum("nij,j->ni", forearm.R, dev.offset_forearm)
    pos = forearm.p + r
    acc_w = forearm.a + np.cross(forearm.al, r) + np.cross(forearm.w, np.cross(forearm.w, r))
    Rs = forearm.R @ geo.quat_to_matrix(dev.mount_quat)
    quat = geo.matrix_to_quat(Rs)
    f = np.einsum("nji,nj->ni", Rs, acc_w - GRAVITY)
    g = np.einsum("nji,nj->ni", Rs, forearm.w)
    return IdealImu(pos, quat, f, g)


def apply_errors(
    rng: np.random.Generator, t: F64, acc: F64, gyro: F64, dev: ImuDevice
) -> tuple[F64, F64, NDArray[np.int16] | None, NDArray[np.int16] | None]:
    """Measured SI values and raw int16 registers (None, None for an ideal device)."""
    if dev.ideal:
        return acc.copy(), gyro.copy(), None, None
    n = t.shape[0]
    dt = np.diff(t, prepend=t[0])
    rw = np.cumsum(rng.normal(0, 1, (n, 3)) * np.sqrt(dt)[:, None], axis=0) * dev.gyro_rw
    tt = (t - t[0])[:, None]
    bias = dev.gyro_bias0 + dev.gyro_warm * (1 - np.exp(-tt / dev.gyro_tau)) + rw
    g = gyro @ dev.gyro_M.T + bias + rng.normal(0, dev.gyro_sigma, (n, 3))
    a = acc @ dev.acc_M.T + dev.acc_bias + rng.normal(0, dev.acc_sigma, (n, 3))
    raw_a = np.clip(np.round(a / dev.acc_sens), -32768, 32767).astype(np.int16)
    raw_g = np.clip(np.round(g / dev.gyro_sens), -32768, 32767).astype(np.int16)
    return raw_a * dev.acc_sens, raw_g * dev.gyro_sens, raw_a, raw_g
