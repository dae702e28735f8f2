"""The out-of-view rule: when HOOV takes over from the headset and when it hands back (numpy only).

One home for the rule that the live tracker (``hoov_edge.runtime.tracker.Tracker``), its offline twin
(``tracker.offline_segments``) and the training / evaluation windows (``hoov_edge.data.dataset``) apply:

* nothing happens before the first IMU sample that has a head pose (the tracker's ``NO_HEADSET`` state);
* an out-of-view interval **starts** at an IMU sample whose applied hand frame is untracked while the
  previous sample's was tracked, provided at least one tracked hand frame is in the history
  (``n_hist > 0``) and the sample has a head pose (:func:`may_hand_off`);
* it **ends** at the first tracked sample again (exclusive), or at the end of the stream.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge.fusion.resample import FLAG_NONE  # no head pose yet

if TYPE_CHECKING:
    from hoov_edge.fusion.pipeline import FusedStream


def may_hand_off(n_hist: ArrayLike, head_flag: ArrayLike) -> bool | NDArray[np.bool_]:
    """Whether a tracked -> untracked transition at a sample may start an out-of-view interval: a tracked
    hand frame in the history and a head pose at that sample. Scalars give a bool, arrays a bool array."""
    ok = (np.asarray(n_hist) > 0) & (np.asarray(head_flag) != FLAG_NONE)
    return bool(ok) if ok.ndim == 0 else ok


def segments_from_flags(tracked: ArrayLike, head_flag: ArrayLike, n_hist: ArrayLike) -> list[tuple[int, int]]:
    """Out-of-view intervals ``[start, end)`` of IMU samples from per-sample tracked flags, head flags and
    history counts (the columns of a ``FusedStream``)."""
    tr = np.asarray(tracked, bool).reshape(-1)
    n = tr.shape[0]
    if n == 0:
        return []
    flag = np.asarray(head_flag).reshape(-1)
    has_head = flag != FLAG_NONE
    first = int(np.argmax(has_head)) if has_head.any() else n
    prev = np.concatenate(([False], tr[:-1]))
    ok: NDArray[np.bool_] = prev & ~tr & may_hand_off(np.asarray(n_hist).reshape(-1), flag)
    ok[:first] = False
    rises = np.flatnonzero(tr)
    out: list[tuple[int, int]] = []
    for s in np.flatnonzero(ok).tolist():
        j = int(np.searchsorted(rises, s))
        out.append((s, int(rises[j]) if j < len(rises) else n))
    return out


def out_of_view_segments(fused: FusedStream) -> list[tuple[int, int]]:
    """:func:`segments_from_flags` of a ``hoov_edge.fusion.pipeline.FusedStream``."""
    return segments_from_flags(fused.hand_tracked, fused.head_flag, fused.n_hist)


__all__ = ["FLAG_NONE", "may_hand_off", "out_of_view_segments", "segments_from_flags"]
