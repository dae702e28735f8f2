"""Error vs time since hand-off (the paper's figure): mean, median and 5-95 % band per predictor, with the
histogram of out-of-view interval durations underneath (matplotlib, Agg backend, imported lazily)."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np


def _arr(v: Sequence[float | None]) -> np.ndarray:
    return np.array([np.nan if a is None else float(a) for a in v])


def plot_error_vs_time(
    report: Mapping[str, Any],
    path: str | os.PathLike[str],
    *,
    fov: str | None = None,
    predictors: Sequence[str] | None = None,
    band: Sequence[str] | None = None,
    t_max: float | None = None,
    title: str | None = None,
) -> Path:
    """Write the figure for one FOV of an :func:`~hoov_edge.evaluate.runner.evaluate` report to ``path``
    (PNG). ``band``: predictors drawn with the 5-95 % band (default: the first). Returns the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fovs = report["fovs"]
    if not fovs:
        raise ValueError("report has no FOVs to plot")
    fov = fov if fov is not None else next(iter(fovs))
    if fov not in fovs:
        raise ValueError(f"FOV {fov!r} not in the report ({sorted(fovs)})")
    curves = fovs[fov]["curves"]
    names = list(predictors) if predictors is not None else list(curves)
    band = list(band) if band is not None else names[:1]
    fig, (ax, axh) = plt.subplots(
        2, 1, figsize=(8, 6), sharex=True, gridspec_kw={"height_ratios": [3, 1]}, constrained_layout=True
    )
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    first = curves[names[0]]
    t = np.array(first["t"])
    keep = t <= (t_max if t_max is not None else np.inf)
    for i, name in enumerate(names):
        c = curves[name]
        col = colours[i % len(colours)]
        mean, med = _arr(c["mean"]), _arr(c["median"])
        ax.plot(t[keep], mean[keep], color=col, lw=1.8, label=f"{name} mean")
        ax.plot(t[keep], med[keep], color=col, lw=1.0, ls="--", label=f"{name} median")
        if name in band:
            ax.fill_between(
                t[keep],
                _arr(c["p5"])[keep],
                _arr(c["p95"])[keep],
                color=col,
                alpha=0.15,
                label=f"{name} 5-95 %",
            )
    ax.set_ylabel("wrist position error (cm)")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    ax.set_title(title or f"error vs time since hand-off (FOV {fov})")
    w = float(first["bin_s"])
    axh.bar(t[keep], np.array(first["durations"])[keep], width=w * 0.9, color="0.5")
    axh.set_xlabel("time since the hand left the tracking FOV (s)")
    axh.set_ylabel("intervals\n(by duration)")
    axh.grid(alpha=0.3)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
