"""Orientation evaluation on BROAD-style recordings (used by ``hoov-edge orientation-eval``).

Filters: ``ekf`` (this package), ``vqf`` (vqf 2.1.2, 6D, defaults) and ``imufusion`` (1.3.3, defaults);
the last two are optional dev dependencies, imported only when asked for.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TypedDict

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as g
from hoov_edge.fusion import broad
from hoov_edge.fusion.ekf import EKFConfig, OrientationEKF, run_batch

FILTERS = ("ekf", "vqf", "imufusion")


def run_filter(
    name: str,
    t: NDArray,
    gyro: NDArray,
    acc: NDArray,
    gt: NDArray | None = None,
    orientation_hz: float = 0.0,
    orientation_sigma_deg: float = 1.0,
    seed: int = 0,
    config: EKFConfig | None = None,
) -> NDArray:
    """Orientation (N, 4) in the y-up world for every sample.

    ``orientation_hz > 0`` (ekf only) feeds noisy ground truth (``orientation_sigma_deg`` per axis) as
    absolute orientation updates at that rate, where the ground truth is finite.
    """
    if name == "ekf":
        if orientation_hz > 0:
            if gt is None:
                raise ValueError("orientation updates need ground truth")
            return _ekf_with_updates(t, gyro, acc, gt, orientation_hz, orientation_sigma_deg, seed, config)
        return run_batch(t, gyro, acc, config).quat[0]
    if orientation_hz > 0:
        raise ValueError(f"--orientation-updates is only supported by the ekf filter, not {name}")
    fs = 1.0 / float(np.median(np.diff(t)))
    if name == "vqf":
        from vqf import VQF

        v = VQF(1.0 / fs)
        out = v.updateBatch(np.ascontiguousarray(gyro), np.ascontiguousarray(acc))
        q = np.asarray(out["quat6D"], np.float64)
    elif name == "imufusion":
        import imufusion

        a = imufusion.Ahrs()
        a.set_sample_period(1.0 / fs)
        q = np.empty((len(t), 4))
        gd = np.degrees(gyro)
        ag = acc / 9.80665
        for i in range(len(t)):
            a.update_no_magnetometer(gd[i], ag[i])
            q[i] = a.get_quaternion()
    else:
        raise ValueError(f"unknown filter {name!r} (choose from {', '.join(FILTERS)})")
    return g.quat_mul(g.Q_ZUP_TO_YUP, q)  # both estimate in a z-up earth frame


def _ekf_with_updates(
    t: NDArray, gyro: NDArray, acc: NDArray, gt: NDArray, hz: float, sigma_deg: float, seed: int,
    config: EKFConfig | None,
) -> NDArray:  # fmt: skip
    rng = np.random.default_rng(seed)
    ekf = OrientationEKF(config)
    out = np.empty((len(t), 4))
    period = 1.0 / hz
    next_t = t[0]
    sig = math.radians(sigma_deg)
    fin = np.all(np.isfinite(gt), axis=1).tolist()
    noisy = g.quat_mul(g.quat_from_rotvec(rng.normal(0.0, sig, (len(t), 3))), np.nan_to_num(gt)).tolist()
    tl, gl, al = t.tolist(), gyro.tolist(), acc.tolist()
    for i in range(len(t)):
        ekf.step_lanes(tl[i], tuple(gl[i]), tuple(al[i]))
        if tl[i] >= next_t and fin[i] and ekf.initialized:
            # ground truth of sample i refers to the state after sample i
            ekf.update_orientation(noisy[i], sig)
            next_t = tl[i] + period
        out[i] = ekf.q_lanes
    return out


def evaluate_file(
    path: str | Path,
    filt: str = "ekf",
    orientation_hz: float = 0.0,
    orientation_sigma_deg: float = 1.0,
    config: EKFConfig | None = None,
    gyro_correction: object = None,
    acc_correction: object = None,
) -> tuple[broad.OrientationErrors, NDArray]:
    """A file's orientation errors; the EKF of a session file (``.mcap``, read once) has its rails at the
    full scale the session states (``fusion.pipeline.fuse_config_for``, on the meta with its updates:
    ``record`` writes the HELLO's scales as one), as every other offline path, and its gyro is read
    and accelerometer through the calibrations the session states; ``gyro_correction`` (a 3x3 P) and
    ``acc_correction`` (``(P, offset)``, :mod:`hoov_edge.fusion.acccal`) replace those and apply to every
    file."""
    if Path(path).suffix.lower() == ".mcap":
        from hoov_edge.data.session import orientation_eval_arrays, read_session
        from hoov_edge.fusion.pipeline import FusionConfig, fuse_config_for

        session = read_session(path)
        t, gyro, acc, gt, mask = orientation_eval_arrays(session)
        fc = fuse_config_for(session.meta, FusionConfig(ekf=config or EKFConfig()))
        if filt == "ekf":
            config = fc.ekf
        if gyro_correction is None:
            gyro_correction = fc.gyro_correction
        if acc_correction is None:
            acc_correction = fc.acc_correction
    else:
        t, gyro, acc, gt, mask = broad.read_any(path)
    if gyro_correction is not None:
        from hoov_edge.fusion import gyrocal

        gyro = gyrocal.apply(gyrocal.check_matrix(gyro_correction), gyro)
    if acc_correction is not None:
        from hoov_edge.fusion import acccal

        acc = acccal.apply(acccal.check_correction(acc_correction), acc)
    q = run_filter(filt, t, gyro, acc, gt, orientation_hz, orientation_sigma_deg, config=config)
    return broad.orientation_errors(q, gt, mask, t), q


class StressRow(TypedDict):
    """One simulated stress session's inclination errors (deg) from :func:`stress_eval`."""

    kind: str
    seed: int
    finite: bool
    p99_motion_deg: float
    max_after_deg: float
    acc_floor_deg: float
    max_deg: float
    last_10s_mean_deg: float
    clipped_acc: int
    clipped_gyro: int
    # gyro_calibrated: the fit's largest entry error against the sensor's true correction, and its
    # standard error (NaN when not calibrated); the failure message when the fit refused
    gyro_cal_error: float
    gyro_cal_std: float
    gyro_cal_failed: str
    # acc_calibrated: the fit's largest offset error (mg) and entry error of P against the sensor's
    # true ones (NaN when not calibrated); the failure message when the fit refused
    acc_cal_offset_error_mg: float
    acc_cal_matrix_error: float
    acc_cal_failed: str


#: the calibration recording of a stress seed's sensor is simulated with this seed offset (other motion)
CAL_SEED_OFFSET = 7919


class LooResult(TypedDict):
    """:func:`leave_one_out`'s result: the grid, the in-sample choice and one row per held-out trial."""

    grid: dict[str, list[float]]
    in_sample_choice: dict[str, float]
    trials: list[dict[str, object]]


def stress_eval(
    seeds: list[int],
    kinds: tuple[str, ...],
    duration: float = 60.0,
    filt: str = "ekf",
    config: EKFConfig | None = None,
    settle: float = 2.0,
    ideal: bool = False,
    gyro_calibrated: bool = False,
    acc_calibrated: bool = False,
) -> list[StressRow]:
    """Inclination error of a filter on simulated stress sessions (``hoov_edge.sim.stress``), per session:
    p99 during the bouts, the largest error at rest from ``settle`` s after a bout, and the
    accelerometer floor there (median angle between the measured specific force, offset included, and
    the true up direction: what any accelerometer-based tilt estimate is limited to at rest).
    ``ideal``: the same motion without the sensor error model, so only the filter's own error is left.
    ``gyro_calibrated``: each session's gyro is read through the calibration
    (:func:`hoov_edge.fusion.gyrocal.fit`) of a simulated calibration recording of the same sensor
    (:func:`hoov_edge.sim.stress.simulate_gyro_calibration`: 180 s of other motion, an optical reference);
    where the fit refuses, the session runs uncalibrated and the row says why. ``acc_calibrated``: the
    same for the accelerometer, fitted (:func:`hoov_edge.fusion.acccal.fit_rests`) on a simulated recording
    of the sensor rested in 24 poses (:func:`hoov_edge.sim.stress.simulate_acc_calibration`); the
    accelerometer floor is then that of the corrected accelerometer."""
    from hoov_edge.fusion import acccal, gyrocal
    from hoov_edge.sim.stress import (
        StressConfig,
        motion_masks,
        simulate_acc_calibration,
        simulate_gyro_calibration,
        simulate_stress,
        stress_device,
    )

    rows: list[StressRow] = []
    for kind in kinds:
        for seed in seeds:
            scfg = StressConfig(kind=kind, duration=duration, ideal=ideal)
            s = simulate_stress(seed, scfg)
            assert s.gt is not None and s.gt.imu_quat is not None
            t, gyro, acc, gt = s.imu.t, s.imu.gyro, s.imu.acc, s.gt.imu_quat
            # the session's sensor, for its calibration recordings
            dev = stress_device(seed, scfg) if gyro_calibrated or acc_calibrated else None
            cal_err, cal_std, cal_failed = math.nan, math.nan, ""
            if dev is not None and gyro_calibrated:
                rec = simulate_gyro_calibration(seed + CAL_SEED_OFFSET, dev)
                try:
                    cal = gyrocal.fit(rec.imu_t, rec.gyro, rec.ref_t, rec.ref_quat)
                except gyrocal.CalibrationFailed as exc:
                    cal_failed = str(exc)
                else:
                    cal_err = float(np.max(np.abs(cal.array - rec.true_correction)))
                    cal_std = cal.std_max
                    gyro = gyrocal.apply(cal.array, gyro)
            acc_off_err, acc_m_err, acc_failed = math.nan, math.nan, ""
            if dev is not None and acc_calibrated:
                arec = simulate_acc_calibration(seed + CAL_SEED_OFFSET, dev)
                a_s = arec.session.imu
                try:
                    acal = acccal.fit_rests(acccal.find_rests(a_s.t, a_s.acc, a_s.gyro)[0])
                except acccal.CalibrationFailed as exc:
                    acc_failed = str(exc)
                else:
                    acc_off_err = float(np.max(np.abs(np.array(acal.offset) - arec.true_offset)))
                    acc_off_err *= 1000.0 / acccal.G
                    acc_m_err = float(np.max(np.abs(np.array(acal.matrix) - arec.true_matrix)))
                    acc = acccal.apply(acal.correction, acc)
            q = run_filter(filt, t, gyro, acc, config=config)
            e = g.quat_canonical(g.quat_mul(gt, g.quat_conj(q)))
            incl = np.degrees(2.0 * np.arccos(np.clip(np.sqrt(e[:, 0] ** 2 + e[:, 2] ** 2), 0.0, 1.0)))
            during, after = motion_masks(s, settle)
            up = g.quat_rotate(g.quat_conj(gt[after]), np.array([0.0, 1.0, 0.0]))
            an = acc[after] / np.maximum(np.linalg.norm(acc[after], axis=1, keepdims=True), 1e-9)
            floor = np.degrees(np.arccos(np.clip(np.sum(up * an, axis=1), -1.0, 1.0)))
            clip = s.meta["clipped_samples"]
            rows.append(
                {
                    "kind": kind,
                    "seed": seed,
                    "finite": bool(np.all(np.isfinite(q))),
                    "p99_motion_deg": float(np.percentile(incl[during], 99)) if during.any() else math.nan,
                    "max_after_deg": float(np.max(incl[after])) if after.any() else math.nan,
                    "acc_floor_deg": float(np.median(floor)) if after.any() else math.nan,
                    "max_deg": float(np.max(incl)),
                    "last_10s_mean_deg": float(np.mean(incl[t >= t[-1] - 10.0])),
                    "clipped_acc": int(clip["acc"]),
                    "clipped_gyro": int(clip["gyro"]),
                    "gyro_cal_error": cal_err,
                    "gyro_cal_std": cal_std,
                    "gyro_cal_failed": cal_failed,
                    "acc_cal_offset_error_mg": acc_off_err,
                    "acc_cal_matrix_error": acc_m_err,
                    "acc_cal_failed": acc_failed,
                }
            )
    return rows


LOO_GRID: dict[str, tuple[float, ...]] = {"acc_dyn_gain": (0.0, 0.25, 0.5, 1.0), "acc_tau": (2.0, 3.0)}


def leave_one_out(
    files: list[Path],
    grid: dict[str, tuple[float, ...]] | None = None,
    stress_seeds: tuple[int, ...] = (100, 101),
    stress_weight: float = 0.1,
) -> LooResult:
    """Leave-one-trial-out choice of EKF defaults over ``grid`` (every combination, other fields at their
    defaults). Criterion on the training trials: mean inclination + mean heading RMS (deg), plus
    ``stress_weight`` x the mean p99 inclination error in motion on the simulated stress ``stress_seeds``
    (all kinds, 60 s). Returns per trial the fold's choice and its held-out errors, the in-sample choice
    and vqf's errors on the same metric."""
    import itertools
    from dataclasses import replace

    grid = grid or LOO_GRID
    keys = list(grid)
    combos = itertools.product(*grid.values())
    configs = [replace(EKFConfig(), **dict(zip(keys, v, strict=True))) for v in combos]
    trials = [broad.read_any(f) for f in files]
    err = np.empty((len(configs), len(files), 2))
    stress = np.zeros(len(configs))
    kinds = ("reach", "shake", "flick", "oscillation", "mixed")
    for c, cfg in enumerate(configs):
        for k, (t, gyro, acc, gt, mask) in enumerate(trials):
            e = broad.orientation_errors(run_filter("ekf", t, gyro, acc, config=cfg), gt, mask)
            err[c, k] = (e.inclination_rms_deg, e.heading_rms_deg)
        if stress_weight > 0 and stress_seeds:
            rows = stress_eval(list(stress_seeds), kinds, 60.0, "ekf", cfg)
            stress[c] = float(np.mean([r["p99_motion_deg"] for r in rows]))
    vq = []
    for t, gyro, acc, gt, mask in trials:
        e = broad.orientation_errors(run_filter("vqf", t, gyro, acc), gt, mask)
        vq.append((e.inclination_rms_deg, e.heading_rms_deg))

    def pick(idx: list[int]) -> int:
        return int(np.argmin(err[:, idx, 0].mean(1) + err[:, idx, 1].mean(1) + stress_weight * stress))

    def cfg_dict(c: int) -> dict[str, float]:
        return {k: float(getattr(configs[c], k)) for k in keys}

    rows_out: list[dict[str, object]] = []
    for k, f in enumerate(files):
        c = pick([i for i in range(len(files)) if i != k])
        rows_out.append(
            {
                "file": Path(f).name,
                "choice": cfg_dict(c),
                "loo_inclination_deg": float(err[c, k, 0]),
                "loo_heading_deg": float(err[c, k, 1]),
                "vqf_inclination_deg": vq[k][0],
                "vqf_heading_deg": vq[k][1],
            }
        )
    c_all = pick(list(range(len(files))))
    for k, r in enumerate(rows_out):
        r["in_sample_inclination_deg"] = float(err[c_all, k, 0])
        r["in_sample_heading_deg"] = float(err[c_all, k, 1])
    grid_out = {k: list(v) for k, v in grid.items()}
    return {"grid": grid_out, "in_sample_choice": cfg_dict(c_all), "trials": rows_out}
