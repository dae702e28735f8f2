"""The few functions of the public API that are not a class elsewhere (see ``hoov_edge.__init__``)."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

from hoov_edge.data.session import Session
from hoov_edge.runtime.demo import ReplayScore

if TYPE_CHECKING:
    from hoov_edge.runtime.engine import StepEngine


def export_checkpoint(
    checkpoint: str | os.PathLike[str],
    target: str = "cpu-int8",
    out: str | os.PathLike[str] = "export",
    *,
    latency: bool = False,
    quiet: bool = True,
) -> dict[str, object]:
    """Export a checkpoint (a path, or a shipped name such as ``hoov-reference``) for a target profile
    (``hoov-edge export --list-targets``) into ``out``; returns the report (``out/report.json``).

    Needs the ``export`` extra (torch, onnx). Raises ``hoov_edge.export.report.ExportFailed`` when the
    profile's acceptance thresholds are missed (the files are then in ``out.failed``)."""
    from hoov_edge import models
    from hoov_edge.export.profiles import resolve_profile
    from hoov_edge.export.report import run_export

    return run_export(
        models.resolve_checkpoint(checkpoint), resolve_profile(target), out, quiet=quiet, latency=latency
    )


def simulate(seed: int = 0, duration: float = 60.0, **options: Any) -> Session:
    """One simulated session with ground truth (``hoov_edge.sim.generator.SimConfig`` takes ``options``)."""
    from hoov_edge.sim.generator import SimConfig, simulate_session

    return simulate_session(seed, SimConfig(duration=duration, **options))


def replay(
    session: Session, model: StepEngine | str | None = None, *, speed: float | None = None
) -> ReplayScore:
    """Run ``session`` through the whole runtime (transport, fusion, tracker, onnxruntime, WebSocket to the
    example headset client) as fast as possible (or at ``speed`` x real time) and score it against its
    ground truth, as ``hoov-edge demo`` does. ``model``: an engine, export directory or shipped name."""
    from hoov_edge.runtime import loop
    from hoov_edge.runtime.demo import replay_through_runtime, score_replay
    from hoov_edge.runtime.engine import StepEngine
    from hoov_edge.runtime.live import load_engine

    engine = model if isinstance(model, StepEngine) else load_engine(model)
    result = loop.run(replay_through_runtime(session, engine, speed=speed))
    return score_replay(session, result)
