"""Training / evaluation windows from sessions (numpy only, no torch).

A *window* is one out-of-view interval of a session, exactly as the live runtime sees it:

* the session's streams go through :func:`hoov_edge.fusion.pipeline.fuse_session` (the same fusion the
  runtime's ``StreamingFusion`` runs sample by sample);
* out-of-view intervals follow the runtime tracker's hand-off rule, whose one home is
  :mod:`hoov_edge.data.segments` (an interval starts at the first IMU sample whose applied hand frame is
  untracked after a tracked one, with a head pose and at least one tracked frame in the history, and
  ends at the first tracked sample again or the end of the session);
* :func:`hoov_edge.fusion.pipeline.segment_features` gives the hand-off frame, X (T, 21) and S (5, 18);
  X is cut to a multiple of 8 samples;
* the target of IMU token ``j`` (samples ``8j .. 8j+7`` of the window) is the ground-truth wrist pose at
  the token's last sample ``8j + 7`` -- the sample at which the streaming step emits that pose -- encoded
  in the hand-off frame by :func:`hoov_edge.fusion.features.encode_target` ([pos 3 m, rot 6D]).

FOV augmentation: a simulated session stores the per-frame hand angles, so the tracked flags for any
tracking FOV (40..180 deg, or 'full') are re-derived from the *same motion*
(:func:`hoov_edge.sim.session_for_fov`) and the session is fused again with those flags.

Fusing a 60 s session costs seconds of pure-Python EKF, so the windows of each (session, FOV, fusion
config) are cached as one ``.npz`` file (no pickles: JSON strings and plain arrays, loaded with
``allow_pickle=False``); the cache key covers the session source, the FOV, the fusion config, the feature
layout and :data:`DATASET_VERSION`.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import zipfile
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from hoov_edge.data.segments import out_of_view_segments
from hoov_edge.fusion import features as F
from hoov_edge.fusion.pipeline import (
    FUSION_VERSION,
    FusionConfig,
    fuse_config_for,
    fuse_session,
    segment_features,
)

if TYPE_CHECKING:
    from hoov_edge.data.session import Session

DATASET_VERSION = 1
STEP = 8  # IMU samples per token (the network's downsampling factor)
EVENT_KINDS: tuple[str, ...] = ("grab", "drop", "compound")  # the paper's GRAB / DROP / COMPOUND tasks
FOV_AUG_RANGE = (40.0, 120.0)  # deg, FOV augmentation range


class DatasetError(ValueError):
    """A data folder / session / cache file that cannot be used (with the reason)."""


# ------------------------------------------------------------------------------------------- windows
@dataclass(frozen=True)
class Window:
    """One out-of-view interval: X (T, 21), S (5, 18), targets (T/8, 9) [pos m, rot 6D] in the hand-off
    frame; the project's one window type (training, evaluation, export calibration and parity).

    ``frame`` is the hand-off frame, ``t_tok`` (T/8,) the time since hand-off (s) at which each pose is
    due, ``events`` lists ``(token index, kind)`` of GRAB / DROP / COMPOUND pinch events inside the
    interval, ``meta`` the window's info (source, body, FOV, ...). ``seed`` / ``start``: the simulated
    session's seed and the hand-off sample, where the maker knows them (``meta`` otherwise).
    """

    x: NDArray[np.float32]
    s: NDArray[np.float32]
    target: NDArray[np.float32] | NDArray[np.float64]
    frame: F.HandoffFrame | None = None
    t_tok: NDArray[np.float32] | None = None
    events: tuple[tuple[int, str], ...] = ()
    meta: dict[str, object] = field(default_factory=dict)
    seed: int | None = None
    start: int | None = None

    @property
    def n_tokens(self) -> int:
        return int(self.target.shape[0])

    @property
    def tokens(self) -> int:
        """Whole tokens of X (``T // 8``)."""
        return int(self.x.shape[0]) // STEP

    @property
    def duration(self) -> float:
        """Seconds out of view covered by the window's tokens."""
        return float(self.t_tok[-1]) if self.t_tok is not None and self.n_tokens else 0.0


@dataclass
class WindowSet:
    """Many windows, concatenated (cheap to cache, slice and batch).

    ``x`` (sum T, 21) with offsets ``x_off`` (n+1,); ``y`` / ``t_tok`` (sum T/8, ...) with ``y_off``;
    ``s`` (n, 5, 18); ``frames`` (n, 7) = origin (3) + q (4); ``events`` (E, 3) int64 rows
    ``(window, token, kind index in EVENT_KINDS)``; ``info`` one JSON-able dict per window (source, body,
    split key, FOV, hand-off time, start sample, ...); ``stats`` counts of what was skipped and why.
    """

    x: NDArray[np.float32]
    x_off: NDArray[np.int64]
    s: NDArray[np.float32]
    y: NDArray[np.float32]
    y_off: NDArray[np.int64]
    t_tok: NDArray[np.float32]
    frames: NDArray[np.float64]
    events: NDArray[np.int64]
    info: list[dict[str, Any]]
    stats: dict[str, int] = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.s.shape[0])

    @staticmethod
    def empty() -> WindowSet:
        return WindowSet(
            x=np.zeros((0, F.X_DIM), np.float32),
            x_off=np.zeros(1, np.int64),
            s=np.zeros((0, F.S_LEN, F.S_DIM), np.float32),
            y=np.zeros((0, 9), np.float32),
            y_off=np.zeros(1, np.int64),
            t_tok=np.zeros(0, np.float32),
            frames=np.zeros((0, 7), np.float64),
            events=np.zeros((0, 3), np.int64),
            info=[],
            stats={},
        )

    @property
    def n_tokens(self) -> NDArray[np.int64]:
        return np.diff(self.y_off)

    @property
    def total_tokens(self) -> int:
        return int(self.y_off[-1])

    def window(self, i: int) -> Window:
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"window {i} out of range ({n} windows)")
        i %= n
        xs, xe = int(self.x_off[i]), int(self.x_off[i + 1])
        ys, ye = int(self.y_off[i]), int(self.y_off[i + 1])
        ev = self.events[self.events[:, 0] == i] if len(self.events) else self.events
        return Window(
            x=self.x[xs:xe],
            s=self.s[i],
            target=self.y[ys:ye],
            frame=F.HandoffFrame(origin=self.frames[i, :3], q=self.frames[i, 3:7]),
            t_tok=self.t_tok[ys:ye],
            events=tuple((int(r[1]), EVENT_KINDS[int(r[2])]) for r in ev),
            meta=dict(self.info[i]),
            seed=self.info[i].get("seed"),
            start=self.info[i].get("start"),
        )

    def __iter__(self):
        return (self.window(i) for i in range(len(self)))

    def subset(self, idx: Iterable[int] | NDArray[np.bool_]) -> WindowSet:
        """The windows ``idx`` (indices, or a boolean mask), in that order."""
        idx = np.asarray(list(idx) if not isinstance(idx, np.ndarray) else idx)
        if idx.dtype == bool:
            idx = np.flatnonzero(idx)
        return concat([self._one(int(i)) for i in idx], stats=dict(self.stats))

    def _one(self, i: int) -> WindowSet:
        xs, xe = int(self.x_off[i]), int(self.x_off[i + 1])
        ys, ye = int(self.y_off[i]), int(self.y_off[i + 1])
        ev = self.events[self.events[:, 0] == i].copy() if len(self.events) else self.events.copy()
        ev[:, 0] = 0
        return WindowSet(
            x=self.x[xs:xe],
            x_off=np.array([0, xe - xs], np.int64),
            s=self.s[i : i + 1],
            y=self.y[ys:ye],
            y_off=np.array([0, ye - ys], np.int64),
            t_tok=self.t_tok[ys:ye],
            frames=self.frames[i : i + 1],
            events=ev,
            info=[dict(self.info[i])],
        )

    # --- (de)serialisation -------------------------------------------------------------------------
    def save(self, path: str | os.PathLike[str], key: dict[str, object] | None = None) -> None:
        """Write an uncompressed ``.npz`` (atomic); ``key`` (JSON) is stored to validate cache hits."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + f".tmp{os.getpid()}")
        header = {
            "format": "hoov-edge-windows",
            "dataset_version": DATASET_VERSION,
            "feature_layout": F.FEATURE_LAYOUT_VERSION,
            "key": key or {},
            "info": self.info,
            "stats": self.stats,
        }
        with tmp.open("wb") as f:
            np.savez(
                f,
                header=np.frombuffer(json.dumps(header, default=_json_default).encode(), np.uint8),
                x=self.x,
                x_off=self.x_off,
                s=self.s,
                y=self.y,
                y_off=self.y_off,
                t_tok=self.t_tok,
                frames=self.frames,
                events=self.events,
            )
        os.replace(tmp, path)

    @staticmethod
    def load(path: str | os.PathLike[str], key: dict[str, object] | None = None) -> WindowSet:
        """Read a file written by :meth:`save`; ``DatasetError`` if damaged, of another version, or
        (with ``key``) made from other inputs."""
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                header = json.loads(bytes(z["header"]).decode())
                arrs = {k: z[k] for k in ("x", "x_off", "s", "y", "y_off", "t_tok", "frames", "events")}
        except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError, json.JSONDecodeError) as exc:
            raise DatasetError(f"{path}: not a readable window file ({exc})") from exc
        if header.get("format") != "hoov-edge-windows":
            raise DatasetError(f"{path}: not a hoov-edge window file")
        if header.get("dataset_version") != DATASET_VERSION or header.get("feature_layout") != (
            F.FEATURE_LAYOUT_VERSION
        ):
            raise DatasetError(
                f"{path}: window file of dataset version {header.get('dataset_version')} / feature layout "
                f"{header.get('feature_layout')}; this build uses {DATASET_VERSION} / "
                f"{F.FEATURE_LAYOUT_VERSION}"
            )
        if key is not None and header.get("key") != json.loads(json.dumps(key, default=_json_default)):
            raise DatasetError(f"{path}: cache key does not match (made from other inputs)")
        ws = WindowSet(info=list(header.get("info", [])), stats=dict(header.get("stats", {})), **arrs)
        ws.check()
        return ws

    def check(self) -> None:
        """Consistency of shapes and offsets (``DatasetError``)."""
        n = len(self)
        ok = (
            self.x.ndim == 2
            and self.x.shape[1] == F.X_DIM
            and self.s.shape[1:] == (F.S_LEN, F.S_DIM)
            and self.y.ndim == 2
            and self.y.shape[1] == 9
            and self.x_off.shape == (n + 1,)
            and self.y_off.shape == (n + 1,)
            and self.frames.shape == (n, 7)
            and len(self.info) == n
            and int(self.x_off[-1]) == self.x.shape[0]
            and int(self.y_off[-1]) == self.y.shape[0] == self.t_tok.shape[0]
            and bool(np.all(np.diff(self.x_off) == STEP * np.diff(self.y_off)))
            and self.events.ndim == 2
            and self.events.shape[1] == 3
        )
        if not ok:
            raise DatasetError("window set arrays are inconsistent (shapes / offsets)")


def _json_default(o: object) -> object:
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(f"not JSON-serialisable: {type(o).__name__}")


def concat(sets: Sequence[WindowSet], stats: dict[str, int] | None = None) -> WindowSet:
    """One window set from many (offsets re-based; stats summed unless ``stats`` is given)."""
    sets = [w for w in sets if w is not None]
    if not sets:
        out = WindowSet.empty()
        out.stats = dict(stats or {})
        return out
    xo, yo, ev = [np.zeros(1, np.int64)], [np.zeros(1, np.int64)], []
    bx = by = bw = 0
    for w in sets:
        xo.append(w.x_off[1:] + bx)
        yo.append(w.y_off[1:] + by)
        e = w.events.copy()
        e[:, 0] += bw
        ev.append(e)
        bx += int(w.x_off[-1])
        by += int(w.y_off[-1])
        bw += len(w)
    if stats is None:
        stats = {}
        for w in sets:
            for k, v in w.stats.items():
                stats[k] = stats.get(k, 0) + int(v)
    return WindowSet(
        x=np.concatenate([w.x for w in sets]).astype(np.float32, copy=False),
        x_off=np.concatenate(xo),
        s=np.concatenate([w.s for w in sets]).astype(np.float32, copy=False),
        y=np.concatenate([w.y for w in sets]).astype(np.float32, copy=False),
        y_off=np.concatenate(yo),
        t_tok=np.concatenate([w.t_tok for w in sets]).astype(np.float32, copy=False),
        frames=np.concatenate([w.frames for w in sets]),
        events=np.concatenate(ev).astype(np.int64).reshape(-1, 3),
        info=[d for w in sets for d in w.info],
        stats=stats,
    )


# ----------------------------------------------------------------------------------- segmentation
def _events_in(session: Session, t0: float, t1: float) -> list[tuple[float, str]]:
    """Pinch events of GRAB / DROP / COMPOUND tasks in [t0, t1) (true time)."""
    tasks = [lab for lab in session.labels if lab.kind == "task" and lab.data.get("task") in EVENT_KINDS]
    out = []
    for lab in session.labels:
        if lab.kind != "pinch" or not (t0 <= lab.t0 < t1):
            continue
        for tk in tasks:
            if tk.t0 <= lab.t0 <= tk.t1:
                out.append((float(lab.t0), str(tk.data["task"])))
                break
    return out


RECORDED = "recorded"  # FOV name: the session's own tracked / untracked stream
IMPOSED = "imposed"  # FOV name prefix: an imposed out-of-view schedule ("imposed" or "imposed:SEED")
RATE_TOLERANCE = 0.025  # IMU rate vs the model's beyond which windows are resampled (as the runtime does)
MODEL_RATE = 427.0  # Hz (hoov_edge.model.config.ModelConfig.sample_rate)


def check_fov(fov: str | None) -> None:
    """``ValueError`` unless ``fov`` is None, 'recorded', 'imposed[:SEED]' or a simulator FOV."""
    if fov is None or fov == RECORDED:
        return
    if fov == IMPOSED or fov.startswith(IMPOSED + ":"):
        _imposed_seed(fov)
        return
    from hoov_edge.sim import fov_spec

    try:
        fov_spec(fov)
    except ValueError as exc:
        raise ValueError(f"{exc}, 'recorded' or 'imposed[:SEED]'") from None


def _imposed_seed(fov: str) -> int:
    tail = fov[len(IMPOSED) + 1 :] if fov.startswith(IMPOSED + ":") else "0"
    try:
        return int(tail)
    except ValueError:
        raise ValueError(f"FOV {fov!r}: imposed schedules are 'imposed' or 'imposed:SEED'") from None


def impose_schedule(session: Session, seed: int = 0) -> Session:
    """A copy of ``session`` whose hand stream is also untracked inside an imposed schedule of out-of-view
    intervals (U(1, 5) s out after U(2, 4) s tracked, starting only at tracked frames; seeded): the
    recorded hand poses stay, the flags drop (consumers honour ``tracked``)."""
    from dataclasses import replace

    from hoov_edge.data.importers.core import Schedule

    sched = Schedule(seed)
    tracked = np.asarray(session.hand.tracked, bool)
    new = sched.tracked(np.asarray(session.hand.t, np.float64), tracked) & tracked
    meta = dict(session.meta, fov={"name": f"{IMPOSED}:{seed}", "imposed_intervals": len(sched.intervals)})
    return replace(session, hand=replace(session.hand, tracked=new), meta=meta)


def imu_rate(session: Session) -> float:
    """The IMU's sample rate (Hz) from the median sample interval (nan with fewer than 2 samples)."""
    t = np.asarray(session.imu.t, np.float64)
    if len(t) < 2:
        return math.nan
    return float(1.0 / np.median(np.diff(t)))


def resample_session(session: Session, rate: float = MODEL_RATE) -> Session:
    """``session`` with the IMU on a uniform ``rate`` grid (the runtime's resampler) and the ground truth
    interpolated at the new samples (linear position, slerp rotation)."""
    from dataclasses import replace

    from hoov_edge.data.importers.core import _interp_gt
    from hoov_edge.data.session import GroundTruth, ImuStream
    from hoov_edge.runtime.resample_imu import resample_imu

    t, acc, gyro = resample_imu(session.imu.t, session.imu.acc, session.imu.gyro, rate)
    gt = session.gt
    if gt is not None:
        v = np.concatenate([gt.wrist_pos, gt.wrist_quat], axis=1)
        w = _interp_gt(t, np.asarray(session.imu.t, np.float64), v, 0.1)
        gt = GroundTruth(t=t.copy(), wrist_pos=w[:, :3], wrist_quat=w[:, 3:7])
    meta = dict(session.meta, resampled_from_hz=imu_rate(session))
    return replace(session, imu=ImuStream(t, acc, gyro), gt=gt, meta=meta)


def session_windows(
    session: Session,
    *,
    fov: float | str | None = None,
    fusion: FusionConfig | None = None,
    source: str = "",
    min_tokens: int = 1,
    rate_policy: str = "resample",
) -> WindowSet:
    """All out-of-view windows of one session (with ground truth): as recorded (``fov`` None or
    'recorded'), under an imposed schedule ('imposed[:SEED]'), or for another simulated FOV.

    The IMU rate is checked: more than :data:`RATE_TOLERANCE` away from 427 Hz, the session is resampled
    (``rate_policy='resample'``, counted in ``stats['resampled']``) or refused (``'error'``)."""
    from hoov_edge.data.splits import body_id_of

    name = source or "session"
    if session.gt is None:
        raise DatasetError(f"{name}: no ground truth (a live recording?); cannot make targets")
    rate = imu_rate(session)
    resampled = 0
    if math.isfinite(rate) and abs(rate / MODEL_RATE - 1.0) > RATE_TOLERANCE:
        if rate_policy == "error":
            raise DatasetError(
                f"{name}: IMU at {rate:.1f} Hz, the model runs at {MODEL_RATE:g} Hz (resample it)"
            )
        session = resample_session(session)
        resampled = 1
    if fov == RECORDED:
        fov = None
    if isinstance(fov, str) and (fov == IMPOSED or fov.startswith(IMPOSED + ":")):
        if not np.any(session.hand.tracked):
            raise DatasetError(f"{name}: no tracked hand frame to impose an out-of-view schedule on")
        session = impose_schedule(session, _imposed_seed(fov))
        fov_label: str | None = str(session.meta["fov"]["name"])
    elif fov is not None:
        if session.hand.azimuth is None:
            raise DatasetError(
                f"{name}: FOV {fov!r} needs the simulator's hand angles; this is a recording "
                f"(use --fov recorded or imposed[:SEED])"
            )
        from hoov_edge.sim import session_for_fov

        try:
            session = session_for_fov(session, fov)
        except ValueError as exc:
            raise DatasetError(f"{name}: cannot re-derive FOV {fov!r}: {exc}") from exc
        fov_label = str(fov)
    else:
        fov_label = None
    gt = session.gt
    assert gt is not None  # checked above; resampling and re-deriving the FOV keep it
    n_imu = len(session.imu)
    if len(gt) != n_imu:
        raise DatasetError(f"{source}: ground truth has {len(gt)} rows for {n_imu} IMU samples")
    fused = fuse_session(
        session.imu.t,
        session.imu.acc,
        session.imu.gyro,
        session.head.t,
        session.head.pos,
        session.head.quat,
        session.hand.t,
        session.hand.pos,
        session.hand.quat,
        session.hand.tracked,
        fuse_config_for(session.meta, fusion),
    )
    try:
        body = body_id_of(session.meta)
    except ValueError:
        body = source or "unknown"
    fov_name = str(session.meta.get("fov", {}).get("name", RECORDED)) if fov_label is None else fov_label
    if fov is None and session.meta.get("source") != "sim":
        fov_name = RECORDED
    stats = {"segments": 0, "windows": 0, "skipped_short": 0, "skipped_nonfinite": 0, "resampled": resampled}
    parts: list[WindowSet] = []
    t_imu = session.imu.t
    for start, end in out_of_view_segments(fused):
        stats["segments"] += 1
        k = (end - start) // STEP
        if k < max(1, min_tokens):
            stats["skipped_short"] += 1
            continue
        end = start + k * STEP
        frame, x, s = segment_features(fused, start, end)
        emit = start + STEP * np.arange(k) + STEP - 1
        y = F.encode_target(frame, gt.wrist_pos[emit], gt.wrist_quat[emit]).astype(np.float32)
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(s)) and np.all(np.isfinite(y))):
            stats["skipped_nonfinite"] += 1
            continue
        t_tok = (t_imu[emit] - t_imu[start]).astype(np.float32)
        ev = []
        for te, kind in _events_in(session, float(gt.t[start]), float(gt.t[end - 1])):
            i = int(np.searchsorted(gt.t, te))  # first sample at/after the event
            j = min(max((i - start) // STEP, 0), k - 1)
            ev.append((0, j, EVENT_KINDS.index(kind)))
        info = {
            "source": source,
            "body": body,
            "fov": fov_name,
            "seed": session.meta.get("seed"),
            "start": int(start),
            "n_samples": int(k * STEP),
            "t_handoff": float(t_imu[start]),
            "mount_calibrated": bool(fused.mount_calibrated[start]),
        }
        if session.meta.get("split") in ("train", "val", "test"):
            info["split"] = str(session.meta["split"])
        parts.append(
            WindowSet(
                x=x,
                x_off=np.array([0, x.shape[0]], np.int64),
                s=s[None],
                y=y,
                y_off=np.array([0, k], np.int64),
                t_tok=t_tok,
                frames=np.concatenate((frame.origin, frame.q))[None],
                events=np.array(ev, np.int64).reshape(-1, 3),
                info=[info],
            )
        )
        stats["windows"] += 1
    stats["sessions"] = 1
    return concat(parts, stats=stats)


# ----------------------------------------------------------------------------------------- sources
@dataclass(frozen=True)
class SimSource:
    """A session simulated on the fly: ``simulate_session(seed, SimConfig(**config))``."""

    seed: int
    config: tuple[tuple[str, Any], ...] = ()

    @property
    def name(self) -> str:
        return f"sim:{self.seed}"

    def load(self) -> Session:
        from hoov_edge.sim import SimConfig, simulate_session

        return simulate_session(self.seed, SimConfig(**dict(self.config)))

    def key(self) -> dict[str, object]:
        from hoov_edge.sim.generator import SIM_VERSION

        return {"sim": self.seed, "config": dict(self.config), "sim_version": SIM_VERSION}


@dataclass(frozen=True)
class FileSource:
    """A session file (``.mcap``, read with :func:`hoov_edge.data.read_session`)."""

    path: str

    @property
    def name(self) -> str:
        return Path(self.path).name

    def load(self) -> Session:
        from hoov_edge.data.session import SessionFormatError, read_session

        try:
            return read_session(self.path)
        except (SessionFormatError, OSError) as exc:
            raise DatasetError(f"{self.path}: cannot read session ({exc})") from exc

    def key(self) -> dict[str, object]:
        st = Path(self.path).stat()
        return {"file": str(Path(self.path).resolve()), "size": st.st_size, "mtime_ns": st.st_mtime_ns}


Source = SimSource | FileSource


def find_sessions(data_dir: str | os.PathLike[str]) -> list[FileSource]:
    """The session files (``*.mcap``) of a folder, sorted; ``DatasetError`` if none."""
    d = Path(data_dir)
    if not d.is_dir():
        raise DatasetError(f"{d}: no such data folder")
    files = sorted(p for p in d.glob("*.mcap") if p.is_file())
    if not files:
        raise DatasetError(f"{d}: no session files (*.mcap) in the data folder")
    return [FileSource(str(p)) for p in files]


def source_split(src: Source, fractions: Sequence[float] | None = None) -> str:
    """'train' / 'val' / 'test' of a source by its body id (:mod:`hoov_edge.data.splits`)."""
    from hoov_edge.data.splits import DEFAULT_FRACTIONS, body_id_of, split_for_body

    fr = fractions or DEFAULT_FRACTIONS
    if isinstance(src, FileSource):
        from hoov_edge.data.session import SessionFormatError, read_meta

        try:
            meta = read_meta(src.path)
        except (SessionFormatError, OSError) as exc:
            raise DatasetError(f"{src.path}: cannot read session metadata ({exc})") from exc
        if meta.get("split") in ("train", "val", "test"):  # given explicitly (hoov-edge import --split)
            return str(meta["split"])
        try:
            return split_for_body(body_id_of(meta), fr)
        except ValueError as exc:
            raise DatasetError(f"{src.path}: {exc}") from exc
    from hoov_edge.sim.body import sample_body

    cfg = dict(src.config)
    body_seed = cfg.get("body_seed")
    body = sample_body(int(src.seed if body_seed is None else body_seed))
    body_id = body.to_meta()["id"]
    assert isinstance(body_id, (str, int))
    return split_for_body(body_id, fr)


def sim_sources(n: int, seed: int = 0, sessions_per_body: int = 2, **config: Any) -> list[SimSource]:
    """``n`` simulated sessions with the ``hoov-edge simulate`` seeding rule (session ``i``: seed
    ``seed * 1000003 + i``, body seed ``seed * 1000003 + i // sessions_per_body``)."""
    if n < 0 or sessions_per_body < 1:
        raise ValueError("n must be >= 0 and sessions_per_body >= 1")
    base = int(seed) * 1000003
    out = []
    for i in range(n):
        cfg = dict(config, body_seed=base + i // sessions_per_body)
        out.append(SimSource(base + i, tuple(sorted(cfg.items()))))
    return out


def augment_fovs(
    src: Source,
    n_aug: int,
    seed: int = 0,
    include_full: bool = True,
    fov_range: tuple[float, float] = FOV_AUG_RANGE,
) -> list[str]:
    """FOVs for one training source: 'full' and ``n_aug`` draws uniform in ``fov_range`` (whole degrees),
    deterministic in (source, seed)."""
    h = hashlib.sha256(f"{src.name}:{seed}".encode()).digest()
    rng = np.random.default_rng(int.from_bytes(h[:8], "little"))
    out = ["full"] if include_full else []
    for _ in range(n_aug):
        out.append(str(round(rng.uniform(*fov_range))))
    return out


EVAL_FOVS: tuple[str, ...] = ("full", "120", "90")


def fovs_for_split(src: Source, split: str, n_aug: int = 1, seed: int = 0) -> list[str | None]:
    """The FOVs a source is fused at for training: 'train' sources at 'full' + ``n_aug`` random FOVs
    (augmentation), validation sources at 'full'; recorded sessions (no hand angles) as recorded (None).
    (Evaluation picks its FOVs itself, e.g. :data:`EVAL_FOVS`.)"""
    if isinstance(src, FileSource) and not _has_angles(src):
        return [None]
    if split == "train":
        return list(augment_fovs(src, n_aug, seed))
    return ["full"]


def _has_angles(src: FileSource) -> bool:
    from hoov_edge.data.session import SessionFormatError, read_meta

    try:
        return str(read_meta(src.path).get("source")) == "sim"
    except (SessionFormatError, OSError):
        return False


# -------------------------------------------------------------------------------------------- cache
def _cache_key(src: Source, fov: str | None, fusion: FusionConfig) -> dict[str, object]:
    return {
        "source": src.key(),
        "fov": fov,
        "fusion": fusion.to_dict(),
        "fusion_version": FUSION_VERSION,
        "dataset_version": DATASET_VERSION,
        "feature_layout": F.FEATURE_LAYOUT_VERSION,
    }


def _cache_path(cache_dir: Path, src: Source, key: dict[str, object]) -> Path:
    digest = hashlib.sha256(json.dumps(key, sort_keys=True, default=_json_default).encode()).hexdigest()[:16]
    stem = "".join(c if c.isalnum() or c in "-_" else "_" for c in src.name.removesuffix(".mcap"))
    return cache_dir / f"{stem}_{key['fov'] or 'asis'}_{digest}.npz"


def windows_for(
    src: Source,
    fov: str | None,
    *,
    fusion: FusionConfig | None = None,
    cache_dir: str | os.PathLike[str] | None = None,
    session: Session | None = None,
    rate_policy: str = "resample",
) -> WindowSet:
    """Windows of one (source, FOV), from the cache when present (a damaged cache file is rebuilt)."""
    fusion = fusion or FusionConfig()
    key = _cache_key(src, fov, fusion)
    path = _cache_path(Path(cache_dir), src, key) if cache_dir is not None else None
    if path is not None and path.is_file():
        try:
            ws = WindowSet.load(path, key=key)
            ws.stats = dict(ws.stats, cache_hits=1)
            return ws
        except DatasetError:
            pass  # stale or damaged: rebuild below
    sess = session if session is not None else src.load()
    ws = session_windows(sess, fov=fov, fusion=fusion, source=src.name, rate_policy=rate_policy)
    if path is not None:
        ws.save(path, key=key)
    return ws


def _job(
    args: tuple[Source, list[str | None], FusionConfig, str | None, bool, str],
) -> tuple[list[WindowSet], str | None]:
    src, fovs, fusion, cache_dir, cache_only, rate_policy = args
    try:
        sess = None
        out = []
        for fov in fovs:
            key = _cache_key(src, fov, fusion)
            if cache_dir is not None and _cache_path(Path(cache_dir), src, key).is_file():
                out.append(windows_for(src, fov, fusion=fusion, cache_dir=cache_dir, rate_policy=rate_policy))
                continue
            if cache_only:
                miss = WindowSet.empty()
                miss.stats = {"not_cached": 1}
                out.append(miss)
                continue
            if sess is None:
                sess = src.load()
            out.append(
                windows_for(
                    src, fov, fusion=fusion, cache_dir=cache_dir, session=sess, rate_policy=rate_policy
                )
            )
        return out, None
    except (DatasetError, ValueError) as exc:
        msg = str(exc)  # (most already name the file: not twice)
        return [], msg if msg.startswith(f"{src.name}:") else f"{src.name}: {msg}"


FusionChoice = FusionConfig | Callable[[Source], FusionConfig] | None


def recorded_mount(src: Source) -> tuple[float, float, float, float] | None:
    """The wrist -> sensor mount a recording states (``meta.device.mount_quat_wrist``, e.g. the mount an
    importer defined its wrist frame with), or None (simulated sources, recordings that do not state it)."""
    if not isinstance(src, FileSource):
        return None
    from hoov_edge.data.session import SessionFormatError, read_meta

    try:
        dev = read_meta(src.path).get("device")
    except (SessionFormatError, OSError):
        return None
    m = dev.get("mount_quat_wrist") if isinstance(dev, dict) else None
    if not isinstance(m, list) or len(m) != 4 or not all(isinstance(v, (int, float)) for v in m):
        return None
    q = np.asarray(m, np.float64)
    n = float(np.linalg.norm(q))
    if not np.all(np.isfinite(q)) or n < 1e-6:
        return None
    w, x, y, z = (float(v) / n for v in q)
    return (w, x, y, z)


def mount_fusion(mount: str | None) -> FusionChoice:
    """The fusion config(s) for a ``--mount`` option: None (estimated), ``recorded`` (each recording's
    stated mount as a fixed mount, estimated where it states none: a function of the source), or a fixed
    mount for every source (``box``, ``forearm``, ``w,x,y,z``)."""
    if mount is None:
        return None
    if mount == "recorded":

        def per_source(src: Source) -> FusionConfig:
            q = recorded_mount(src)
            return FusionConfig() if q is None else FusionConfig(fixed_mount=q)

        return per_source
    from hoov_edge.data.importers.frames import parse_mount

    w, x, y, z = (float(v) for v in parse_mount(mount))
    return FusionConfig(fixed_mount=(w, x, y, z))


def build_windows(
    sources: Sequence[Source],
    fovs: Callable[[Source], list[str | None]] | Sequence[str | None] = (None,),
    *,
    fusion: FusionChoice = None,
    cache_dir: str | os.PathLike[str] | None = None,
    workers: int = 1,
    progress: Callable[[int, int], None] | None = None,
    cache_only: bool = False,
    rate_policy: str = "resample",
) -> WindowSet:
    """Windows of many sources for their FOVs (a list, or a function of the source), in source order.

    ``fusion`` is one config for every source or a function of the source (:func:`mount_fusion`).
    ``workers > 1`` fuses in a process pool (fork). A source that cannot be read or fused is skipped and
    counted in ``stats['bad_sources']`` (the reasons are in ``build_windows.last_errors``). With
    ``cache_only`` a (source, FOV) that is not in the cache is skipped (``stats['not_cached']``).
    """
    jobs = [
        (
            src,
            list(fovs(src) if callable(fovs) else fovs),
            (fusion(src) if callable(fusion) else fusion) or FusionConfig(),
            None if cache_dir is None else str(cache_dir),
            cache_only,
            rate_policy,
        )
        for src in sources
    ]
    results: list[tuple[list[WindowSet], str | None]] = []
    if workers > 1 and len(jobs) > 1:
        import multiprocessing as mp

        ctx = mp.get_context("fork")
        with ctx.Pool(min(workers, len(jobs))) as pool:
            for i, r in enumerate(pool.imap(_job, jobs)):
                results.append(r)
                if progress:
                    progress(i + 1, len(jobs))
    else:
        for i, job in enumerate(jobs):
            results.append(_job(job))
            if progress:
                progress(i + 1, len(jobs))
    sets = [w for ws, _ in results for w in ws]
    errors = [e for _, e in results if e]
    out = concat(sets)
    out.stats["bad_sources"] = len(errors)
    out.stats.pop("cache_hits", None)
    build_windows.last_errors = errors  # type: ignore[attr-defined]
    return out


# ------------------------------------------------------------------------------- statistics / crops
def normalisation_stats(ws: WindowSet) -> dict[str, NDArray[np.float32]]:
    """Mean / std of X (per column, over samples), S (per column, over rows) and the targets (over
    tokens), for the network's normalisation buffers. Stds are floored at 1e-3 of the largest std of
    their group (and 1e-6) so constant columns do not blow up."""
    if len(ws) == 0:
        raise DatasetError("no windows to compute normalisation statistics from")

    def ms(a: NDArray) -> tuple[NDArray[np.float32], NDArray[np.float32]]:
        a = np.asarray(a, np.float64)
        m = a.mean(axis=0)
        sd = a.std(axis=0)
        floor = max(1e-6, 1e-3 * float(sd.max()))
        return m.astype(np.float32), np.maximum(sd, floor).astype(np.float32)

    xm, xs = ms(ws.x)
    sm, ss = ms(ws.s.reshape(-1, F.S_DIM))
    ym, ys = ms(ws.y)
    return {"x_mean": xm, "x_std": xs, "s_mean": sm, "s_std": ss, "y_mean": ym, "y_std": ys}


def split_indices(ws: WindowSet, fractions: Sequence[float] | None = None) -> dict[str, NDArray[np.int64]]:
    """Window indices per split ('train' / 'val' / 'test') by body id (the split rule)."""
    from hoov_edge.data.splits import DEFAULT_FRACTIONS, SPLITS, split_for_body

    fr = fractions or DEFAULT_FRACTIONS
    cache: dict[str, str] = {}
    lab = []
    for d in ws.info:
        if d.get("split") in SPLITS:  # given explicitly for a recording
            lab.append(str(d["split"]))
            continue
        b = str(d.get("body"))
        if b not in cache:
            cache[b] = split_for_body(b, fr)
        lab.append(cache[b])
    arr = np.array(lab)
    return {s: np.flatnonzero(arr == s).astype(np.int64) for s in SPLITS}


__all__ = [
    "DATASET_VERSION",
    "EVAL_FOVS",
    "EVENT_KINDS",
    "FOV_AUG_RANGE",
    "IMPOSED",
    "RECORDED",
    "STEP",
    "DatasetError",
    "FileSource",
    "SimSource",
    "Source",
    "Window",
    "WindowSet",
    "augment_fovs",
    "build_windows",
    "check_fov",
    "concat",
    "find_sessions",
    "fovs_for_split",
    "impose_schedule",
    "imu_rate",
    "load_window_dir",
    "normalisation_stats",
    "out_of_view_segments",
    "resample_session",
    "session_windows",
    "sim_sources",
    "source_split",
    "split_indices",
    "split_sources",
    "training_windows",
    "windows_for",
]


# ------------------------------------------------------------------------------------- data loading
def split_sources(sources: Sequence[Source]) -> dict[str, list[Source]]:
    """Sources grouped by split ('train' / 'val' / 'test') of their body."""
    out: dict[str, list[Source]] = {"train": [], "val": [], "test": []}
    for s in sources:
        out[source_split(s)].append(s)
    return out


def training_windows(
    sources: Sequence[Source],
    *,
    cache_dir: str | os.PathLike[str] | None = None,
    workers: int = 1,
    n_aug: int = 1,
    aug_seed: int = 0,
    fusion: FusionConfig | None = None,
    progress: Callable[[int, int], None] | None = None,
    cache_only: bool = False,
) -> tuple[WindowSet, WindowSet]:
    """(train windows, validation windows): the train split at 'full' + ``n_aug`` augmented FOVs, the val
    split at 'full' (:func:`fovs_for_split`); the test split is left out."""
    groups = split_sources(sources)
    tv = groups["val"] + groups["train"]
    split = {id(s): ("val" if i < len(groups["val"]) else "train") for i, s in enumerate(tv)}
    ws = build_windows(
        tv,
        lambda s: fovs_for_split(s, split[id(s)], n_aug, aug_seed),
        fusion=fusion,
        cache_dir=cache_dir,
        workers=workers,
        progress=progress,
        cache_only=cache_only,
    )
    names_val = {s.name for s in groups["val"]}
    is_val = np.array([d["source"] in names_val for d in ws.info], bool)
    return ws.subset(~is_val), ws.subset(is_val)


def load_window_dir(cache_dir: str | os.PathLike[str]) -> tuple[WindowSet, dict[str, object]]:
    """Every window file (``*.npz``) of a cache folder, whatever fusion config made it, in name order, and
    a summary (files, unreadable files, the distinct fusion configs by SHA-256 of their JSON).

    For training on windows fused earlier (e.g. by a background job before a fusion change): the windows
    carry their source, body and FOV in ``info``; the fusion configs are reported so a model card can say
    which fusion made its training data."""
    d = Path(cache_dir)
    files = sorted(d.glob("*.npz")) if d.is_dir() else []
    if not files:
        raise DatasetError(f"{d}: no window files (*.npz)")
    sets: list[WindowSet] = []
    bad = 0
    configs: dict[str, object] = {}
    for f in files:
        try:
            ws = WindowSet.load(f)
            with np.load(f, allow_pickle=False) as z:
                fusion = json.loads(bytes(z["header"]).decode()).get("key", {}).get("fusion")
        except DatasetError:
            bad += 1
            continue
        text = json.dumps(fusion, sort_keys=True)
        configs.setdefault(hashlib.sha256(text.encode()).hexdigest()[:16], fusion)
        sets.append(ws)
    out = concat(sets)
    return out, {"files": len(sets), "unreadable": bad, "fusion_configs": configs}
