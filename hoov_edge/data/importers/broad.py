"""BROAD-style trials (.npz as in ``data/broad/``, or BROAD's original .mat) -> streams.

BROAD (Laidig, Caruso, Cereatti, Seel, Data 6(7):72, 2021, CC BY 4.0): a hand-held IMU box with
optical markers. Keys: ``imu_acc`` (m/s^2), ``imu_gyr`` (rad/s), ``opt_quat`` (w x y z, IMU -> ENU world,
NaN where occluded), ``opt_pos`` (m, the marker body's origin), ``movement`` (bool), ``sampling_rate``
(Hz). IMU and optical data are already synchronised and on one sample clock (``t = i / rate``), so the
clock alignment runs as a check (it should find ~0 s).

Choices stated once (the defaults of ``hoov-edge import broad``):

* world ``zup`` (ENU), converted by :mod:`hoov_edge.data.importers.frames`;
* the ground-truth rotation is the sensor's (markers on the IMU box); the wrist position is the
  marker body's origin (no lever arm); the wrist frame is ``--mount forearm`` (the simulator's nominal
  strap mount; ``box`` uses the IMU box frame itself);
* BROAD has no headset: a synthetic static head 0.35 m above and 0.45 m behind the mean hand position
  looking at it, a 72 Hz hand stream of the ground truth, imposed out-of-view intervals of U(1, 5) s
  starting inside the movement phases after U(2, 4) s tracked (seeded).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hoov_edge.data.importers.core import Block, ImportFailed

KEYS = ("imu_acc", "imu_gyr", "opt_quat", "opt_pos", "movement", "sampling_rate")


def load_broad(path: str | Path) -> dict[str, NDArray[np.generic]]:
    p = Path(path)
    if p.suffix == ".npz":
        try:
            with np.load(p, allow_pickle=False) as z:
                d = {k: np.asarray(z[k]) for k in z.files}
        except (OSError, ValueError) as exc:
            raise ImportFailed(f"{p}: not a readable .npz ({exc})") from exc
    elif p.suffix == ".mat":
        try:
            from scipy.io import loadmat
        except ImportError as exc:
            raise ImportFailed("reading .mat needs scipy (pip install 'hoov-edge[import]')") from exc
        try:
            d = {
                k: np.asarray(v)
                for k, v in loadmat(str(p), squeeze_me=False).items()
                if not k.startswith("__")
            }
        except (OSError, ValueError, NotImplementedError) as exc:
            raise ImportFailed(f"{p}: not a readable MATLAB v5 .mat ({exc}; v7.3 files are HDF5)") from exc
    else:
        raise ImportFailed(f"{p}: a BROAD trial is .npz or .mat")
    missing = [k for k in KEYS if k not in d]
    if missing:
        raise ImportFailed(f"{p.name}: missing key(s) {', '.join(missing)}")
    return d


def broad_streams(
    path: str | Path, block_rows: int = 1 << 16
) -> tuple[dict[str, Iterator[Block]], dict[str, object]]:
    d = load_broad(path)
    acc = np.asarray(d["imu_acc"], np.float64).reshape(-1, 3)
    gyr = np.asarray(d["imu_gyr"], np.float64).reshape(-1, 3)
    q = np.asarray(d["opt_quat"], np.float64).reshape(-1, 4)
    pos = np.asarray(d["opt_pos"], np.float64).reshape(-1, 3)
    mov = np.asarray(d["movement"]).reshape(-1).astype(np.float64)
    fs = float(np.asarray(d["sampling_rate"]).reshape(-1)[0])
    n = len(acc)
    if not (len(gyr) == len(q) == len(pos) == len(mov) == n) or n < 2:
        raise ImportFailed(f"{Path(path).name}: arrays of different lengths")
    if not (np.isfinite(fs) and fs > 0):
        raise ImportFailed(f"{Path(path).name}: bad sampling_rate {fs}")
    t = np.arange(n) / fs
    imu_v = np.concatenate([acc, gyr], axis=1)
    gt_v = np.concatenate([pos, q, mov[:, None]], axis=1)

    def blocks(v: np.ndarray) -> Iterator[Block]:
        for i in range(0, n, block_rows):
            yield t[i : i + block_rows], v[i : i + block_rows]

    info = str(np.asarray(d.get("info", "")).reshape(-1)[0]) if "info" in d else ""
    meta: dict[str, object] = {
        "recording": {"format": "broad", "file": Path(path).name, "rate_hz": fs, "info": info[:400]}
    }
    return {"imu": blocks(imu_v), "gt": blocks(gt_v)}, meta
