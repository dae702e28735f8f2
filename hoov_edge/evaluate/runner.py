"""Scoring predictors (torch checkpoints, ONNX exports, baselines) on out-of-view windows.

A **predictor** is any callable ``predict(X (T, 21) float32, S (5, 18) float32) -> poses (T/8, 9)``
([wrist position 3 m, rotation 6D] in the hand-off frame, one pose per 8 IMU samples), optionally with a
``name`` and a batched ``predict_many(window_set) -> list of (T_i/8, 9)``. Provided here:

* :class:`TorchPredictor` (``net``: a HOOV network; torch imported lazily), batched by length;
* :class:`OnnxFullPredictor` (an exported ``full`` graph, onnxruntime; static-T graphs are padded at the
  end, which is exact for the causal networks, longer windows are cut and counted);
* :class:`OnnxStepPredictor` (an exported init + step pair; the runtime's own ``StepEngine``);
* the baselines of :mod:`hoov_edge.evaluate.baselines`.

:func:`evaluate` scores several predictors on window sets per FOV and returns a strict-JSON report;
:func:`format_table` prints it as the paper's table.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hoov_edge._types import F32, F64
from hoov_edge.data.dataset import STEP, WindowSet
from hoov_edge.evaluate import metrics as M
from hoov_edge.fusion.handoff_filter import HandoffFilter, HandoffFilterConfig

if TYPE_CHECKING:
    import torch


class Predictor(Protocol):
    def __call__(self, x: F32, s: F32) -> F64: ...


def predict_all(pred: Predictor, ws: WindowSet) -> list[NDArray[np.float64]]:
    """One (T_i/8, 9) array per window (``predict_many`` when the predictor has it)."""
    many = getattr(pred, "predict_many", None)
    if many is not None:
        out = list(many(ws))
    else:
        out = []
        for i in range(len(ws)):
            xs, xe = int(ws.x_off[i]), int(ws.x_off[i + 1])
            out.append(np.asarray(pred(ws.x[xs:xe], ws.s[i]), np.float64))
    return out


class Filtered:
    """A predictor behind the hand-off filter (:mod:`hoov_edge.fusion.handoff_filter`), as the runtime
    publishes it: the same ``HandoffFilter.step`` over each window's steps."""

    def __init__(self, inner: Predictor, config: HandoffFilterConfig | None = None, name: str | None = None):
        self.inner = inner
        self.filter = HandoffFilter(config)
        self.name = name or f"{getattr(inner, 'name', 'model')} + hand-off filter"

    def __call__(self, x: F32, s: F32) -> F64:
        return self.filter.run(x, s, self.inner(x, s))

    def predict_many(self, ws: WindowSet) -> list[NDArray[np.float64]]:
        out = []
        for i, p in enumerate(predict_all(self.inner, ws)):
            xs, xe = int(ws.x_off[i]), int(ws.x_off[i + 1])
            out.append(self.filter.run(ws.x[xs:xe], ws.s[i], p))
        return out


# ------------------------------------------------------------------------------------------ torch
class TorchPredictor:
    """A HOOV network (reference: full causal forward as the paper, re-run over the whole interval;
    RMT: its segment-wise forward, equal to streaming). Windows are batched by similar length and padded
    at the end (exact: both networks are causal)."""

    def __init__(
        self,
        net: torch.nn.Module,
        name: str | None = None,
        device: str | None = None,
        max_batch_tokens: int = 8192,
    ):
        import torch

        self.net = net.eval()
        self.name = name or str(getattr(net, "variant", "model"))
        self.device = torch.device(device) if device else next(net.parameters()).device
        self.max_batch_tokens = int(max_batch_tokens)

    def __call__(self, x: ArrayLike, s: ArrayLike) -> NDArray[np.float64]:
        import torch

        k = np.asarray(x).shape[0] // STEP
        if k == 0:
            return np.zeros((0, 9))
        xt = torch.as_tensor(np.asarray(x, np.float32)[: k * STEP][None], device=self.device)
        st = torch.as_tensor(np.asarray(s, np.float32).reshape(1, 5, 18), device=self.device)
        with torch.no_grad():
            return self.net(xt, st)[0].double().cpu().numpy()

    def predict_many(self, ws: WindowSet) -> list[NDArray[np.float64]]:
        import torch

        n = len(ws)
        k = ws.n_tokens
        order = np.argsort(-k, kind="stable")
        out: list[NDArray[np.float64] | None] = [None] * n
        i = 0
        while i < n:
            kmax = int(k[order[i]])
            b = max(1, self.max_batch_tokens // max(kmax, 1))
            idx = order[i : i + b]
            xb = np.zeros((len(idx), kmax * STEP, ws.x.shape[1]), np.float32)
            for r, w in enumerate(idx):
                xs, xe = int(ws.x_off[w]), int(ws.x_off[w + 1])
                xb[r, : xe - xs] = ws.x[xs:xe]
            with torch.no_grad():
                yb = self.net(
                    torch.from_numpy(xb).to(self.device), torch.from_numpy(ws.s[idx]).to(self.device)
                )
            yb = yb.double().cpu().numpy()
            for r, w in enumerate(idx):
                out[w] = yb[r, : int(k[w])]
            i += len(idx)
        return [o if o is not None else np.zeros((0, 9)) for o in out]


# ------------------------------------------------------------------------------------------- ONNX
class OnnxFullPredictor:
    """An exported full graph (``x`` (1, T, 21), ``s`` (1, 5, 18) -> ``poses`` (1, T/8, 9)) on onnxruntime."""

    def __init__(self, path: str | os.PathLike[str], name: str | None = None, threads: int = 1) -> None:
        from hoov_edge.runtime.engine import ModelError, _open

        self.path = Path(path)
        if self.path.is_dir():
            self.path = self.path / "full.onnx"
        self.sess = _open(self.path, threads)
        ins = {i.name: i for i in self.sess.get_inputs()}
        if set(ins) != {"x", "s"}:
            raise ModelError(f"{self.path}: inputs {sorted(ins)} != ['s', 'x'] (not a full graph?)")
        t = ins["x"].shape[1]
        self.static_t = int(t) if isinstance(t, int) else None
        self.x_dtype = np.float16 if ins["x"].type == "tensor(float16)" else np.float32
        self.s_dtype = np.float16 if ins["s"].type == "tensor(float16)" else np.float32
        self.name = name or f"onnx-full:{self.path.parent.name}"
        self.truncated = 0

    def __call__(self, x: ArrayLike, s: ArrayLike) -> NDArray[np.float64]:
        x = np.asarray(x, np.float32)
        k = x.shape[0] // STEP
        if k == 0:
            return np.zeros((0, 9))
        x = x[: k * STEP]
        n_in = k * STEP
        if self.static_t is not None:
            if n_in > self.static_t:
                self.truncated += 1
                raise ValueError(
                    f"{self.path}: window of {n_in} samples is longer than the graph's "
                    f"static T {self.static_t}"
                )
            x = np.concatenate([x, np.zeros((self.static_t - n_in, x.shape[1]), np.float32)])
        out = self.sess.run(
            ["poses"], {"x": x[None].astype(self.x_dtype), "s": np.asarray(s, self.s_dtype).reshape(1, 5, 18)}
        )[0]
        return np.asarray(out[0, :k], np.float64)


class OnnxStepPredictor:
    """An exported init + step pair (a model directory), run closed-loop by the runtime's ``StepEngine``."""

    def __init__(self, model_dir: str | os.PathLike[str], name: str | None = None, threads: int = 1) -> None:
        from hoov_edge.runtime.engine import StepEngine

        self.engine = StepEngine.from_dir(model_dir, threads)
        self.name = name or f"onnx-step:{Path(model_dir).name}"

    def __call__(self, x: ArrayLike, s: ArrayLike) -> NDArray[np.float64]:
        from hoov_edge.runtime.engine import offline_step_poses

        return offline_step_poses(self.engine, np.asarray(x, np.float32), np.asarray(s, np.float32))


# ------------------------------------------------------------------------------------- evaluation
def evaluate(
    predictors: Mapping[str, Predictor],
    sets: Mapping[str, WindowSet],
    *,
    curve_bin_s: float = 0.25,
    curve_t_max: float | None = None,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Score every predictor on every FOV's window set -> report (strict JSON)."""
    report: dict[str, Any] = {"fovs": {}, "paper": M.PAPER}
    for fov, ws in sets.items():
        entry: dict[str, Any] = {
            "windows": len(ws),
            "tokens": ws.total_tokens,
            "users": len({d.get("body") for d in ws.info}),
            "out_of_view_s": round(
                float(sum(float(ws.t_tok[ws.y_off[i + 1] - 1]) for i in range(len(ws)))), 3
            ),
            "results": {},
            "curves": {},
        }
        for name, pred in predictors.items():
            if progress:
                progress(f"{fov}: {name}")
            e = M.token_errors(ws, predict_all(pred, ws))
            entry["results"][name] = M.summarize(e)
            entry["curves"][name] = M.error_curve(e, curve_bin_s, curve_t_max)
        report["fovs"][fov] = entry
    return report


def _pool(cells: Sequence[Mapping[str, Any]], key: str, weight: str) -> float | None:
    """Weighted mean of ``key`` over per-user cells (None if any is missing)."""
    if not cells or any(c.get(key) is None for c in cells):
        return None
    n = sum(int(c.get(weight, 0)) for c in cells)
    return round(sum(float(c[key]) * int(c.get(weight, 0)) for c in cells) / n, 3) if n else None


def format_per_user(report: Mapping[str, Any], groups: Mapping[str, Sequence[str]] | None = None) -> str:
    """Per user (trial) and FOV: mean position error and the error in the first second after hand-off
    (cm) of every predictor (markdown); ``groups`` (name -> users) add pooled rows (token-weighted)."""
    lines: list[str] = []
    for fov, entry in report["fovs"].items():
        res = entry["results"]
        names = list(res)
        users = sorted({u for r in res.values() for u in r.get("by_user", {})})
        lines.append(f"### FOV {fov}: per user, pos mean / first 1 s after hand-off (cm)")
        lines.append("")
        lines.append("| user | " + " | ".join(names) + " |")
        lines.append("|---|" + "---:|" * len(names))
        rows = [(u, [res[n].get("by_user", {}).get(u, {}) for n in names]) for u in users]
        rows.append(
            (
                "pooled",
                [{"pos_mean_cm": res[n].get("pos_mean_cm"), "first_1s_cm": _first(res[n])} for n in names],
            )
        )
        for gname, members in (groups or {}).items():
            cells = []
            for n in names:
                bu = res[n].get("by_user", {})
                sel = [bu[m] for m in members if m in bu]
                cells.append(
                    {
                        "pos_mean_cm": _pool(sel, "pos_mean_cm", "tokens"),
                        "first_1s_cm": _pool(sel, "first_1s_cm", "first_1s_tokens"),
                    }
                )
            rows.append((f"{gname} ({len([m for m in members if m in users])} users)", cells))
        for u, cells in rows:
            txt = [f"{_f(c.get('pos_mean_cm'))} / {_f(c.get('first_1s_cm'))}" for c in cells]
            lines.append(f"| {u} | " + " | ".join(txt) + " |")
        lines.append("")
    return "\n".join(lines)


def _first(r: Mapping[str, Any]) -> float | None:
    v = r.get("by_time_since_handoff", {}).get("<= 1 s", {})
    return v.get("pos_mean_cm") if isinstance(v, Mapping) else None


def best_baseline(results: Mapping[str, Any], baselines: Sequence[str]) -> tuple[str, float] | None:
    vals = [(b, results[b]["pos_mean_cm"]) for b in baselines if b in results and results[b]["pos_mean_cm"]]
    return min(vals, key=lambda v: v[1]) if vals else None


def _f(v: float | None, nd: int = 2) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return f"{v:.{nd}f}"


def format_table(report: Mapping[str, Any], baselines: Sequence[str] = ()) -> str:
    """The paper's table per FOV (markdown), with the paper's numbers and the duration buckets."""
    lines: list[str] = []
    for fov, entry in report["fovs"].items():
        paper = M.PAPER["pos_mean_cm"].get(str(fov))
        lines.append(
            f"### FOV {fov}: {entry['windows']} out-of-view intervals, {entry['users']} held-out users, "
            f"{entry['out_of_view_s']:.0f} s out of view"
        )
        lines.append("")
        lines.append(
            "| predictor | pos mean (cm) | pos median (cm) | within-user std (cm) | rot mean (deg) | "
            "rot median (deg) | GRAB (cm) | DROP (cm) | COMPOUND (cm) | "
            "<= 5 s (cm) | 5-10 s (cm) | > 10 s (cm) |"
        )
        lines.append("|---|" + "---:|" * 11)
        res = entry["results"]
        for name, r in res.items():
            ev = r.get("events_cm", {})
            bd = r.get("by_duration", {})
            cells = [
                _f(r.get("pos_mean_cm")),
                _f(r.get("pos_median_cm")),
                _f(r.get("pos_within_user_std_cm")),
                _f(r.get("rot_mean_deg")),
                _f(r.get("rot_median_deg")),
                _f(ev.get("grab")),
                _f(ev.get("drop")),
                _f(ev.get("compound")),
                *(_f(bd.get(k, {}).get("pos_mean_cm")) for k in ("<= 5 s", "5-10 s", "> 10 s")),
            ]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        if paper is not None:
            med = M.PAPER["pos_median_cm"].get(str(fov))
            rot = M.PAPER["rot_mean_deg"].get(str(fov))
            lines.append(
                f"| paper (HOOV, real data) | {_f(paper)} | {_f(med)} | - | {_f(rot)} | "
                "- | - | - | - | - | - | - |"
            )
        first = next(iter(res.values()), None) if res else None
        n_ev = first.get("events_n", {}) if first else {}
        bb = best_baseline(res, baselines)
        lines.append("")
        if n_ev:
            lines.append(
                "events: "
                + ", ".join(f"{k.upper()} {v}" for k, v in n_ev.items())
                + "; interval durations: "
                + ", ".join(f"{k} {v['windows']}" for k, v in next(iter(res.values()))["by_duration"].items())
            )
        if bb is not None:
            for name, r in res.items():
                if name in baselines or r.get("pos_mean_cm") is None:
                    continue
                gain = 100.0 * (1.0 - r["pos_mean_cm"] / bb[1])
                lines.append(f"{name}: {gain:+.1f} % vs the best baseline ({bb[0]}, {bb[1]:.2f} cm)")
        lines.append("")
    return "\n".join(lines)
