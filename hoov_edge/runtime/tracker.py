"""The hand-off state machine: headset tracking while the hand is in view, HOOV while it is not.

Fusion (EKF, mount, causal head resampling, features, pinch) is ``hoov_edge.fusion.pipeline.
StreamingFusion`` - the same code as training. The tracker only decides *when* to hand off and runs the
model. States:

* ``NO_HEADSET`` - no head pose yet.
* ``IN_VIEW`` - the headset tracks the hand: each tracked frame's wrist pose is forwarded
  (``source="headset"``); fusion keeps the S history and applies the orientation update.
* ``OUT_OF_VIEW`` - from the first IMU sample whose fusion result says the hand is no longer tracked
  (the frame rule of ``fusion.pipeline``): ``begin_out_of_view_at()`` gives the hand-off frame and S,
  the init graph the state; the X rows (of the hand-off sample, then one per sample) go to the step
  graph every ``STEP_SAMPLES`` rows. Between steps a pose goes out every ``pose_every``
  samples with the last model position and the EKF wrist orientation (before the first step: the last
  tracked position). The published position is the step's output through the hand-off filter
  (``hoov_edge.fusion.handoff_filter``; ``TrackerConfig.handoff_filter = None``: the raw output), which
  the evaluation applies the same way; ``PoseOut.model_pose`` stays the raw output.
* ``LOST`` - out of view but not trackable (no model, a NaN/inf sample, a long stream gap, a non-finite
  model output): no HOOV poses until the headset sees the hand again.
* ``HEADSET_GONE`` - the streaming headset left (``headset_gone()``: closed, ``end`` live, silent): no
  poses at all; its next frame starts over as ``NO_HEADSET``.

Re-acquisition clears the model state and blends from the last estimate to the headset's pose over
``blend_s`` (smoothstep), so the pose never jumps. :func:`offline_segments` / :func:`offline_poses`
apply the same rule to a batch ``fuse_session`` result: the offline evaluation of the same graph.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hoov_edge import geometry as geo
from hoov_edge.data.segments import may_hand_off, out_of_view_segments
from hoov_edge.fusion import features as F
from hoov_edge.fusion.handoff_filter import HandoffFilter, HandoffFilterConfig
from hoov_edge.fusion.pipeline import (
    COL_HEAD_FLAG,
    COL_HEAD_P,
    COL_HEAD_Q,
    COL_PINCH_EVENT,
    COL_PINCH_SCORE,
    COL_WRIST_Q,
    FUSED_COLS,
    FusedStream,
    FusionConfig,
    ImuBlock,
    StreamingFusion,
    segment_features,
)
from hoov_edge.fusion.resample import FLAG_NONE
from hoov_edge.headset.protocol import (
    SOURCE_HEADSET,
    SOURCE_HOOV,
    STATE_HEADSET_GONE,
    STATE_IN_VIEW,
    STATE_LOST,
    STATE_NO_HEADSET,
    STATE_OUT_OF_VIEW,
)
from hoov_edge.runtime.engine import STEP_SAMPLES, X_DIM, ModelMismatchError

NO_HEADSET, IN_VIEW, OUT_OF_VIEW, LOST = STATE_NO_HEADSET, STATE_IN_VIEW, STATE_OUT_OF_VIEW, STATE_LOST
HEADSET_GONE = STATE_HEADSET_GONE


@dataclass
class TrackerConfig:
    pose_every: int = 4  # out of view: a pose every k IMU samples (427/4 = 107 Hz) besides model steps
    blend_s: float = 0.2  # s to blend from the HOOV estimate to the headset pose on re-acquisition
    max_gap_s: float = 0.25  # a stream gap longer than this while out of view -> LOST
    rate_tolerance: float = 0.10  # stream vs model rate mismatch that is an error (below: resampled)
    fusion: FusionConfig = field(default_factory=FusionConfig)
    # the published position: the model's fused with the IMU's double integration (None: the model's)
    handoff_filter: HandoffFilterConfig | None = field(default_factory=HandoffFilterConfig)


@dataclass
class PoseOut:
    """One pose message. ``pos``/``quat``/``pinch_point`` are float tuples (world frame, m, w x y z)."""

    t: float
    source: str
    pos: tuple
    quat: tuple
    pinch_point: tuple
    since_handoff: float | None
    model_pose: NDArray[np.float64] | None = None  # raw step-graph output (hand-off frame), at steps
    segment: int = -1
    step: int = -1
    publish: bool = True


@dataclass
class PinchHit:
    t: float
    point: tuple
    source: str
    score: float


@dataclass
class TrackerStats:
    handoffs: int = 0
    reacquired: int = 0
    steps: int = 0
    nan_resets: int = 0
    gap_resets: int = 0
    bad_outputs: int = 0
    bad_handoffs: int = 0  # hand-offs whose network input S was not finite (float32): LOST, no step
    lost_no_model: int = 0
    nonfinite_frames: int = 0


class Tracker:
    def __init__(self, engine: Any = None, config: TrackerConfig | None = None) -> None:
        self.engine = engine
        self.config = config or TrackerConfig()
        self.fusion = StreamingFusion(self.config.fusion)
        self.stats = TrackerStats()
        self.state = NO_HEADSET
        self.sample_rate = 427.0
        self._tracked = False  # fusion's tracked flag at the previous IMU sample
        self._t_handoff = 0.0
        self._x8 = np.zeros((STEP_SAMPLES, X_DIM), np.float32)  # the X rows of the next step
        self._fused = np.empty((STEP_SAMPLES, FUSED_COLS))  # push_block's rows of the current block
        self._nx = 0  # rows in _x8
        self._n_since_pose = 0
        self._segment = -1
        self._last_pos: tuple | None = None  # last emitted wrist pose (world)
        self._last_quat: tuple | None = None
        self._model_pos: tuple | None = None
        self._frame: F.HandoffFrame | None = None
        self._frame_lanes: tuple = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0))
        self._blend_from: tuple[tuple, tuple, float] | None = None
        hf = self.config.handoff_filter
        self._hf = HandoffFilter(hf) if hf is not None else None
        if engine is not None:
            engine.info.check_stream(F.FEATURE_LAYOUT_VERSION, None, STEP_SAMPLES)

    @property
    def frame_latency(self) -> float:
        """Seconds after its timestamp that a headset frame becomes visible to IMU samples."""
        return float(self.config.fusion.resample.latency)

    def state_name(self) -> str:
        return self.state

    def set_stream_rate(self, hz: float) -> None:
        """The wristband's true sample rate (HELLO). A model trained for another rate is an error."""
        if not (math.isfinite(hz) and hz > 0):
            raise ModelMismatchError(f"wristband reports an invalid sample rate {hz!r}")
        if self.engine is not None:
            self.engine.info.check_stream(
                F.FEATURE_LAYOUT_VERSION, hz, STEP_SAMPLES, self.config.rate_tolerance
            )
        self.sample_rate = float(hz)

    def set_imu_ranges(self, acc_fs_g: float | None, gyro_fs_dps: float | None) -> None:
        """The band's full scales (HELLO): the fusion's rails follow it."""
        self.fusion.set_imu_ranges(acc_fs_g, gyro_fs_dps)

    # ================================================================================ headset
    def on_frame(self, t: float, head: Any, tracked: bool, hand: Any) -> list[PoseOut]:
        """One headset frame (already on the stream timeline). Returns the headset pose to forward."""
        if self.state == HEADSET_GONE:
            self.state = NO_HEADSET
        if head is not None:
            self.fusion.push_head(t, head.p, head.q)
        if hand is not None or not tracked:
            if tracked and hand is not None:
                self.fusion.push_hand(t, hand.p, hand.q, True)
            else:
                self.fusion.push_hand(t, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), False)
        hist = self.fusion.history
        if len(hist) > 256:  # only the last S_LEN matter live; StreamingFusion keeps them all (a leak)
            del hist[: -F.S_LEN]
        if not (tracked and hand is not None):
            return []
        p = tuple(float(v) for v in hand.p)
        q = tuple(float(v) for v in hand.q)
        if not all(math.isfinite(v) for v in (*p, *q)) or sum(v * v for v in q) < 1e-12:
            self.stats.nonfinite_frames += 1
            return []
        if self.state in (OUT_OF_VIEW, LOST) and self._blend_from is None:
            if self.state == OUT_OF_VIEW and self._last_pos is not None and self._last_quat is not None:
                self._blend_from = (self._last_pos, self._last_quat, t)
        return [self._headset_pose(t, p, geo.lq_normalize(q))]

    def _headset_pose(self, t: float, p: tuple, q: tuple) -> PoseOut:
        if self._blend_from is not None:
            p0, q0, t0 = self._blend_from
            w = (t - t0) / self.config.blend_s if self.config.blend_s > 0 else 1.0
            if w >= 1.0:
                self._blend_from = None
            else:
                w = max(w, 0.0)
                w = w * w * (3.0 - 2.0 * w)  # smoothstep: no velocity jump at either end
                p = tuple(a + w * (b - a) for a, b in zip(p0, p, strict=True))
                q = tuple(float(v) for v in geo.slerp(q0, q, w))
        return self._out(t, SOURCE_HEADSET, p, q, None)

    # =================================================================================== IMU
    def on_imu(self, t: float, acc: tuple, gyro: tuple) -> tuple[PoseOut | None, PinchHit | None]:
        """One IMU sample (:meth:`on_block` of a one-sample block): (pose or None, pinch or None)."""
        outs, hits = self.on_block(ImuBlock.of([t], [acc], [gyro]), 0, 1)
        return (outs[0][1] if outs else None), (hits[0][1] if hits else None)

    def on_block(
        self, blk: ImuBlock, i0: int, i1: int
    ) -> tuple[list[tuple[int, PoseOut]], list[tuple[int, PinchHit]]]:
        """Samples ``i0..i1-1`` of ``blk``: the poses and pinch hits they produce, each with its sample
        index, in sample order (at one sample the hit comes before the pose), exactly as one
        :meth:`on_imu` per sample would give them."""
        outs: list[tuple[int, PoseOut]] = []
        hits: list[tuple[int, PinchHit]] = []
        fused = self._fused
        if len(fused) < len(blk):
            fused = self._fused = np.empty((len(blk), FUSED_COLS))
        k = i0
        while k < i1:
            n = self.fusion.push_block(blk, k, i1, fused)
            self._run(blk, fused, k, k + n, outs, hits)
            k += n
        return outs, hits

    def _run(
        self,
        blk: ImuBlock,
        fused: NDArray[np.float64],
        a: int,
        b: int,
        outs: list[tuple[int, PoseOut]],
        hits: list[tuple[int, PinchHit]],
    ) -> None:
        """Samples ``a..b-1`` fused by one ``push_block`` call: the tracked flag is the same for all of
        them, so a state change other than LOST can only happen at sample ``a``."""
        t = blk.t
        evk: list[int] = []
        if self.fusion.block_events:
            evk = (np.flatnonzero(fused[a:b, COL_PINCH_EVENT]) + a).tolist()
        if evk and evk[0] == a:
            hits.append((a, self._pinch(t[a], float(fused[a, COL_PINCH_SCORE]))))
            evk.pop(0)
        was, now = self._tracked, self.fusion.hand_tracked
        self._tracked = now
        if self.state == NO_HEADSET and int(fused[a, COL_HEAD_FLAG]) != FLAG_NONE:
            self.state = IN_VIEW
        if self.state in (NO_HEADSET, HEADSET_GONE):
            pass  # NO_HEADSET: no head frame applied, none is before sample b either
        elif now:
            if self.state in (OUT_OF_VIEW, LOST):
                self._reacquire()
        elif was and self.state == IN_VIEW:
            self._handoff(
                t[a], int(fused[a, COL_HEAD_FLAG]), tuple(fused[a, COL_HEAD_P].tolist()),
                tuple(fused[a, COL_HEAD_Q].tolist()),
            )  # fmt: skip
        if self.state != OUT_OF_VIEW:
            for k in evk:  # nothing else changes before sample b
                hits.append((k, self._pinch(t[k], float(fused[k, COL_PINCH_SCORE]))))
            return
        fin = blk.finite
        x8, every = self._x8, self.config.pose_every
        k = a
        while k < b and self.state == OUT_OF_VIEW:
            # the next rows up to the step boundary, straight into the step's input rows
            m = min(STEP_SAMPLES - self._nx, b - k)
            if fin is not None:
                m = 1  # a non-finite sample among these: one by one
            if fin is None or fin[k]:
                self.fusion.x_rows(blk, fused, k, k + m, x8[self._nx : self._nx + m])
            for j in range(k, k + m):
                if evk and evk[0] == j:
                    evk.pop(0)
                    hits.append((j, self._pinch(t[j], float(fused[j, COL_PINCH_SCORE]))))
                if fin is not None and not fin[j]:
                    self._nan_reset()
                    break
                self._nx += 1
                if self._nx == STEP_SAMPLES:
                    out = self._step(t[j], fused, j)
                    if out is not None:
                        outs.append((j, out))
                    continue
                self._n_since_pose += 1  # a pose between steps every pose_every samples
                if self._n_since_pose >= every and self._model_pos is not None and self._blend_from is None:
                    self._n_since_pose = 0
                    wq = tuple(fused[j, COL_WRIST_Q].tolist())
                    outs.append(
                        (j, self._out(t[j], SOURCE_HOOV, self._model_pos, wq, t[j] - self._t_handoff))
                    )
            k += m
        for j in evk:  # after a reset (LOST): nothing else changes before sample b
            hits.append((j, self._pinch(t[j], float(fused[j, COL_PINCH_SCORE]))))

    def _step(self, t: float, fused: NDArray[np.float64], k: int) -> PoseOut | None:
        """The model step on the eight rows collected (the last one: sample ``k``)."""
        assert self.engine is not None and self._frame is not None
        self._nx = 0
        pose9 = self.engine.step(self._x8)  # the engine copies the rows into its bound input
        isf = math.isfinite
        if not all(isf(v) for v in pose9.tolist()):
            self.stats.bad_outputs += 1
            self._lose()
            return None
        self.stats.steps += 1
        # model_position reads the position only: the filter's (3,) output or the step's own
        p = pose9 if self._hf is None else self._hf.step(self._x8[:, _ACC], pose9[:3])
        self._model_pos = model_position(self._frame_lanes, p)
        self._n_since_pose = 0
        if self._blend_from is not None:  # a tracked frame is already out: do not publish HOOV over it
            return None
        wq = tuple(fused[k, COL_WRIST_Q].tolist())
        out = self._out(t, SOURCE_HOOV, self._model_pos, wq, t - self._t_handoff)
        out.model_pose = pose9
        out.step = self.engine.steps - 1
        return out

    def _handoff(self, t: float, head_flag: int, head_pos: tuple, head_quat: tuple) -> None:
        """The hand left the view at the sample stamped ``t`` (its head flag and pose)."""
        if not may_hand_off(len(self.fusion.history), head_flag):
            return
        self.stats.handoffs += 1
        self._segment += 1
        self._t_handoff = t
        self._nx = 0
        self._n_since_pose = 0
        self._blend_from = None
        self._model_pos = tuple(float(v) for v in self.fusion.history[-1][1])
        if self.engine is None:
            self.stats.lost_no_model += 1
            self.state = LOST
            return
        self._frame, s = self.fusion.begin_out_of_view_at(head_pos, head_quat)
        self._frame_lanes = frame_rotation(self._frame)
        if not np.isfinite(s).all():  # e.g. poses beyond float32's range: no model input, no crash
            self.stats.bad_handoffs += 1
            self._lose()
            return
        self.engine.reset(s)
        if self._hf is not None:
            self._hf.start(s)
        self.state = OUT_OF_VIEW

    def _reacquire(self) -> None:
        self.stats.reacquired += 1
        if self.engine is not None:
            self.engine.clear()
        self.fusion.end_out_of_view()
        self._frame = None
        self._nx = 0
        self.state = IN_VIEW

    def _nan_reset(self) -> None:
        self.stats.nan_resets += 1
        self._lose()

    def _lose(self) -> None:
        if self.engine is not None:
            self.engine.clear()
        self.fusion.end_out_of_view()
        self._frame = None
        self._nx = 0
        self.state = LOST

    def _pinch(self, t: float, score: float) -> PinchHit:
        if self._last_pos is not None and self._last_quat is not None:
            point = pinch_point_lanes(self._last_pos, self._last_quat)
        else:
            point = (0.0, 0.0, 0.0)
        src = SOURCE_HOOV if self.state == OUT_OF_VIEW else SOURCE_HEADSET
        return PinchHit(t=t, point=point, source=src, score=float(score))

    def _out(self, t: float, source: str, p: tuple, q: tuple, since: float | None) -> PoseOut:
        self._last_pos, self._last_quat = p, q
        return PoseOut(
            t=t,
            source=source,
            pos=p,
            quat=q,
            pinch_point=pinch_point_lanes(p, q),
            since_handoff=since,
            segment=self._segment,
        )

    # ============================================================================ stream events
    def gap(self, n_lost: int) -> None:
        """``n_lost`` samples were lost on the link just before the next sample."""
        if self.state == OUT_OF_VIEW and n_lost / self.sample_rate > self.config.max_gap_s:
            self.stats.gap_resets += 1
            self._lose()

    def headset_gone(self) -> None:
        """The streaming headset left: no more poses (HOOV needs the head for its features)."""
        if self.state in (OUT_OF_VIEW, LOST):
            self._lose()
        self._blend_from = None
        self._tracked = False
        self.state = HEADSET_GONE

    def link_lost(self) -> None:
        if self.state == OUT_OF_VIEW:
            self.stats.gap_resets += 1
            self._lose()


def finite6(acc: tuple, gyro: tuple) -> bool:
    """All six IMU values finite (the per-sample check, without building a generator)."""
    isf = math.isfinite
    return isf(acc[0]) and isf(acc[1]) and isf(acc[2]) and isf(gyro[0]) and isf(gyro[1]) and isf(gyro[2])


def frame_rotation(frame: F.HandoffFrame) -> tuple:
    """(origin 3-tuple, row-major R_L 9-tuple) of a hand-off frame (``q``: local -> world)."""
    return tuple(float(v) for v in frame.origin), geo.lq_matrix(tuple(float(v) for v in frame.q))


def model_position(frame_lanes: tuple, pose9: NDArray[np.float64]) -> tuple:
    """World wrist position of a step output: the position part of ``features.decode_pose`` on lane
    forms (origin + R_L p; ~1 us instead of ~100 us; a test checks it against ``decode_pose``).
    ``frame_lanes`` comes from :func:`frame_rotation`. Only ``pose9[:3]`` is read (a (3,) position does)."""
    origin, rl = frame_lanes
    pw = geo.lm_apply(rl, (float(pose9[0]), float(pose9[1]), float(pose9[2])))
    return (pw[0] + origin[0], pw[1] + origin[1], pw[2] + origin[2])


_PINCH_OFFSET = tuple(float(v) for v in F.DEFAULT_PINCH_OFFSET)
_ACC = F.X_SLICES["acc"]


def pinch_point_lanes(p: tuple, q: tuple) -> tuple:
    """``features.pinch_point`` on lane forms: ``p + R(q) (0, -0.15, 0)`` (checked against it in a test)."""
    d = geo.lm_apply(geo.lq_matrix(q), _PINCH_OFFSET)
    return (p[0] + d[0], p[1] + d[1], p[2] + d[2])


# ================================================================================ offline twin
def offline_segments(fused: FusedStream) -> list[tuple[int, int]]:
    """Out-of-view segments ``[start, end)`` of IMU samples by the tracker's rule (no model failures):
    :func:`hoov_edge.data.segments.out_of_view_segments`, the rule's one home."""
    return out_of_view_segments(fused)


def offline_poses(engine: Any, fused: FusedStream) -> list[NDArray[np.float64]]:
    """Step-graph outputs per out-of-view segment (the offline evaluation of the same graph)."""
    from hoov_edge.runtime.engine import offline_step_poses

    out = []
    for start, end in offline_segments(fused):
        _, x, s = segment_features(fused, start, end)
        out.append(offline_step_poses(engine, x, s))
    return out
