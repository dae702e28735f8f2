"""Fusion speed benchmark (``hoov-edge bench fusion``): prints figures, asserts nothing."""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from hoov_edge import geometry as g
from hoov_edge._types import F64
from hoov_edge.fusion import features as F
from hoov_edge.fusion import native
from hoov_edge.fusion.ekf import OrientationEKF, run_batch
from hoov_edge.fusion.pinch import PinchDetector
from hoov_edge.fusion.pipeline import FUSED_COLS, FusionConfig, ImuBlock, StreamingFusion

FS = 427.0


def _clock() -> float:
    """CPU time of this process: on a shared machine wall time mostly measures the other processes."""
    return time.process_time()


def _signals(n: int, seed: int = 0) -> tuple[list, list, list]:
    rng = np.random.default_rng(seed)
    t = np.arange(n) / FS
    gyro = np.stack([np.sin(2 * np.pi * f * t + p) for f, p in ((0.7, 0), (0.4, 1), (1.1, 2))], 1) * 1.5
    gyro += 0.003 * rng.standard_normal((n, 3))
    acc = np.array([0.0, 9.81, 0.0]) + 0.5 * rng.standard_normal((n, 3))
    return t.tolist(), [tuple(v) for v in gyro.tolist()], [tuple(v) for v in acc.tolist()]


def run_bench(samples: int = 20000, batch: int = 4096, batch_steps: int = 200) -> dict[str, object]:
    t, gyro, acc = _signals(samples)
    out: dict[str, object] = {"cpu_count": os.cpu_count() or 0, "load_avg_1min": float(os.getloadavg()[0])}
    out["kernels"] = native.status()
    # the streaming (per-sample) kernels: compiled where available (the default), and the Python forms
    for prefix, nat in (("stream", True), ("python_stream", False)):
        if nat and native.kernels() is None:
            continue
        out.update(_stream_bench(prefix, nat, t, gyro, acc))
        out.update(_block_bench(prefix, nat, t, gyro, acc))
    # batch EKF: B streams, one after the other (compiled where built)
    rng = np.random.default_rng(1)
    tb = np.tile(np.arange(batch_steps) / FS, (batch, 1))
    gb = rng.normal(0.0, 1.0, (batch, batch_steps, 3))
    ab = np.array([0.0, 9.81, 0.0]) + rng.normal(0.0, 0.5, (batch, batch_steps, 3))
    t0 = _clock()
    run_batch(tb, gb, ab)
    dt = _clock() - t0
    out["batch_streams"] = batch
    out["batch_ekf_samples_per_s"] = batch * batch_steps / dt
    out.update(fuse_session_speed(duration=min(20.0, max(2.0, samples / FS))))
    return out


# a gyro and an accelerometer calibration of the LSM6DSOX class (per-mille scale and cross-axis, 10-20 mg)
_GYRO_P = ((1.006, 0.004, -0.002), (0.004, 0.993, 0.001), (-0.002, 0.001, 0.991))
_ACC_C = (((0.995, 0.003, 0.0), (0.003, 1.004, -0.002), (0.0, -0.002, 1.001)), (0.15, -0.08, 0.19))


def _block_bench(prefix: str, nat: bool, t: list, gyro: list, acc: list, rounds: int = 3) -> dict[str, float]:
    """``push_block`` over 4-sample blocks (a wristband frame) without and with both sensor calibrations,
    alternating ``rounds`` times, best of each: what reading the IMU through the calibrations costs."""
    imu = np.concatenate([np.array(acc), np.array(gyro)], axis=1)
    best = {"plain": math.inf, "calibrated": math.inf}
    configs = {
        "plain": FusionConfig(),
        "calibrated": FusionConfig(gyro_correction=_GYRO_P, acc_correction=_ACC_C),
    }
    n = (len(t) // 4) * 4
    for _ in range(rounds):
        for name, cfg in configs.items():
            sf = StreamingFusion(cfg, native=nat)
            blocks = [ImuBlock(t[a : a + 4], imu[a : a + 4]) for a in range(0, n, 4)]
            out = np.empty((4, FUSED_COLS))
            t0 = _clock()
            for b in blocks:
                k = 0
                while k < 4:
                    k += sf.push_block(b, k, 4, out)
            best[name] = min(best[name], (_clock() - t0) / n * 1e6)
    return {
        f"{prefix}_block_us_per_sample": best["plain"],
        f"{prefix}_block_calibrated_us_per_sample": best["calibrated"],
    }


def _stream_bench(prefix: str, nat: bool, t: list, gyro: list, acc: list) -> dict[str, float]:
    samples = len(t)
    out: dict[str, float] = {}
    ekf = OrientationEKF(native=nat)
    t0 = _clock()
    qs = []
    for i in range(samples):
        qs.append(ekf.step_lanes(t[i], gyro[i], acc[i]))
    out[f"{prefix}_ekf_us_per_sample"] = (_clock() - t0) / samples * 1e6

    frame = F.handoff_frame([0.1, 1.6, 0.2], g.quat_from_yaw(0.3))
    o, rl = frame.lanes()
    hp, hq = (0.1, 1.6, 0.2), (math.cos(0.15), 0.0, math.sin(0.15), 0.0)
    mod = native.kernels() if nat else None
    x_row = F.x_row_lanes if mod is None else mod.x_row
    t0 = _clock()
    for i in range(samples):
        np.array(x_row(o, rl, acc[i], gyro[i], hp, hq, qs[i], qs[i]), dtype=np.float32)
    out[f"{prefix}_features_us_per_sample"] = (_clock() - t0) / samples * 1e6

    pd = PinchDetector(native=nat)
    t0 = _clock()
    for i in range(samples):
        pd.push_acc(t[i], acc[i])
    out[f"{prefix}_pinch_us_per_sample"] = (_clock() - t0) / samples * 1e6

    # whole pipeline while out of view: head frames at 72 Hz, resampling, mount, EKF, pinch, X rows
    sf = StreamingFusion(native=nat)
    next_head = 0.0
    tr_end = 2.0
    t0 = _clock()
    for i in range(samples):
        ti = t[i]
        if ti >= next_head:
            yaw = 0.2 * math.sin(ti)
            sf.push_head(ti, (0.0, 1.6, 0.1 * math.sin(ti)), (math.cos(yaw / 2), 0.0, math.sin(yaw / 2), 0.0))
            if ti < tr_end:
                sf.push_hand(ti, (0.3, 1.2, -0.3), qs[i], True)
            next_head += 1.0 / 72.0
        sf.push_imu(ti, acc[i], gyro[i])
        if i > 0 and t[i - 1] < tr_end <= ti:
            sf.begin_out_of_view()
    out[f"{prefix}_total_pipeline_us_per_sample"] = (_clock() - t0) / samples * 1e6
    return out


def fuse_session_speed(seed: int = 11, duration: float = 20.0, repeats: int = 3) -> dict[str, float]:
    """``fuse_session`` (the training-data form) on the runtime's view of a simulated session: best of
    ``repeats`` on the process CPU clock."""
    from hoov_edge.fusion.pipeline import fuse_session
    from hoov_edge.runtime.offline import runtime_inputs
    from hoov_edge.sim.generator import SimConfig, simulate_session

    t, acc, gyro, head, hand = runtime_inputs(simulate_session(seed, SimConfig(duration=duration)))
    best = math.inf
    for _ in range(repeats):
        t0 = _clock()
        fuse_session(t, acc, gyro, *head, *hand)
        best = min(best, _clock() - t0)
    return {"fuse_session_us_per_sample": best / len(t) * 1e6, "fuse_session_samples_per_s": len(t) / best}


def synthetic_head(
    dur: float = 60.0, rate: float = 72.0, jitter: float = 0.002, drop: float = 0.02, seed: int = 0
) -> tuple[Callable[[ArrayLike], tuple[F64, F64]], F64, F64, F64]:
    """Synthetic head motion (VR-like: yaw sweeps up to ~+-60 deg, pitch nods, cm-level sway) sampled by a
    jittery headset: returns (true-pose function, frame stamps, frame positions, frame quaternions)."""
    rng = np.random.default_rng(seed)
    fy = rng.uniform(0.15, 0.35, 3)
    ph = rng.uniform(0, 2 * np.pi, 8)

    def pose(t: ArrayLike) -> tuple[F64, F64]:
        t = np.asarray(t, np.float64)
        yaw = 0.7 * np.sin(2 * np.pi * fy[0] * t + ph[0]) + 0.3 * np.sin(2 * np.pi * 0.9 * t + ph[1])
        pitch = 0.25 * np.sin(2 * np.pi * fy[1] * t + ph[2]) + 0.1 * np.sin(2 * np.pi * 1.7 * t + ph[3])
        roll = 0.08 * np.sin(2 * np.pi * fy[2] * t + ph[4])
        q = g.quat_mul(g.quat_from_yaw(yaw), g.quat_from_rotvec(np.stack([pitch, 0 * t, roll], -1)))
        p = np.stack(
            [0.15 * np.sin(2 * np.pi * 0.2 * t + ph[5]), 1.65 + 0.03 * np.sin(2 * np.pi * 0.5 * t + ph[6]),
             0.1 * np.sin(2 * np.pi * 0.13 * t + ph[7])], -1,
        )  # fmt: skip
        return p, q

    n = int(dur * rate)
    tf = np.arange(n) / rate + rng.normal(0.0, jitter, n)
    tf = np.sort(tf)
    keep = rng.uniform(size=n) > drop
    keep[int(0.5 * n) : int(0.5 * n) + 15] = False  # one ~200 ms gap
    tf = tf[keep]
    p, q = pose(tf)
    p = p + rng.normal(0, 0.0005, p.shape)  # tracking noise 0.5 mm
    q = g.quat_mul(g.quat_from_rotvec(rng.normal(0, np.radians(0.1), (len(tf), 3))), q)
    return pose, tf, p, q


def resample_study(imu_rate: float = 427.0, seed: int = 0) -> list[dict[str, object]]:
    """Causal head resampling: fixed delay vs extrapolation, errors against the true head pose."""
    from hoov_edge.fusion.resample import FLAG_HELD, FLAG_OK, ResampleConfig, resample_causal

    pose, tf, fp, fq = synthetic_head(seed=seed)
    ti = np.arange(1.0, tf[-1] - 0.5, 1.0 / imu_rate)
    rows = []
    # errors are taken where no mode holds a pose (the ~200 ms gap is held by all of them)
    near_gap = np.zeros(len(ti), bool)
    big = np.flatnonzero(np.diff(tf) > 0.1)
    for k in big:
        near_gap |= (ti > tf[k]) & (ti < tf[k + 1] + 0.1)
    for name, cfg in (
        ("extrapolate, latency 0", ResampleConfig(delay=0.0, latency=0.0, max_extrapolation=0.05)),
        ("extrapolate, latency 20 ms", ResampleConfig(delay=0.0, latency=0.02, max_extrapolation=0.07)),
        ("delay 14 ms, latency 0", ResampleConfig(delay=0.014, latency=0.0)),
        ("delay 28 ms, latency 0", ResampleConfig(delay=0.028, latency=0.0)),
        ("delay 55 ms, latency 20 ms (default)", ResampleConfig()),
    ):
        p, q, flag = resample_causal(tf, fp, fq, ti, cfg)
        p_at_tau, q_at_tau = pose(ti - cfg.delay)
        p_at_t, q_at_t = pose(ti)
        ok = ~near_gap & (flag != FLAG_HELD)
        e_pos_tau = np.linalg.norm(p - p_at_tau, axis=1)[ok] * 1e3
        e_rot_tau = np.degrees(g.quat_angle(q, q_at_tau))[ok]
        e_pos_t = np.linalg.norm(p - p_at_t, axis=1)[ok] * 1e3
        e_rot_t = np.degrees(g.quat_angle(q, q_at_t))[ok]
        rows.append(
            {
                "mode": name,
                "pos_rms_mm_vs_t_minus_delay": float(np.sqrt(np.mean(e_pos_tau**2))),
                "rot_rms_deg_vs_t_minus_delay": float(np.sqrt(np.mean(e_rot_tau**2))),
                "rot_p99_deg_vs_t_minus_delay": float(np.percentile(e_rot_tau, 99)),
                "pos_rms_mm_vs_t": float(np.sqrt(np.mean(e_pos_t**2))),
                "rot_rms_deg_vs_t": float(np.sqrt(np.mean(e_rot_t**2))),
                "frac_spline": float(np.mean(flag == FLAG_OK)),
                "frac_held": float(np.mean(flag == FLAG_HELD)),
            }
        )
    return rows
