"""Proof on the Qualcomm HTP backend (onnxruntime-qnn; on x86-64 Linux it emulates the Hexagon NPU).

The whole graph must be accepted with ``session.disable_cpu_ep_fallback=1`` (a session that cannot place
every node on QNN fails to create), and its outputs must agree with the CPU provider running the same QDQ
model, closed-loop for a few steps (emulation costs ~150-330 ms per step). Emulated speed says nothing
about real NPU speed.
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import onnxruntime as ort

_REGISTERED: dict[str, bool] = {}


class QnnUnavailable(RuntimeError):
    """onnxruntime-qnn is not installed or its EP library cannot be registered."""


def qnn_available() -> bool:
    try:
        _register()
    except QnnUnavailable:
        return False
    return True


def _register() -> tuple[str, str]:
    try:
        import onnxruntime_qnn as q
    except ImportError as exc:
        raise QnnUnavailable("onnxruntime-qnn is not installed (pip install onnxruntime-qnn)") from exc
    name = q.get_ep_name() if hasattr(q, "get_ep_name") else "QNNExecutionProvider"
    if not _REGISTERED.get(name):
        try:
            ort.register_execution_provider_library(name, q.get_library_path())
        except Exception as exc:  # already registered in this process is fine
            if "already" not in str(exc).lower():
                raise QnnUnavailable(f"cannot register the QNN EP library: {exc}") from exc
        _REGISTERED[name] = True
    return name, q.get_qnn_htp_path()


def qnn_session(
    path: str | os.PathLike[str],
    *,
    provider_options: dict[str, str] | None = None,
    context_path: str | os.PathLike[str] | None = None,
) -> ort.InferenceSession:
    """A session on QNN HTP with CPU fallback disabled (raises if any node cannot run on HTP)."""
    ep_name, htp = _register()
    devs = [d for d in ort.get_ep_devices() if d.ep_name == ep_name]
    if not devs:
        raise QnnUnavailable(f"no {ep_name} device listed by onnxruntime")
    so = ort.SessionOptions()
    so.intra_op_num_threads = 1
    so.log_severity_level = 3
    so.add_session_config_entry("session.disable_cpu_ep_fallback", "1")
    if context_path is not None:
        so.add_session_config_entry("ep.context_enable", "1")
        so.add_session_config_entry("ep.context_file_path", str(context_path))
        so.add_session_config_entry("ep.context_embed_mode", "1")
    opts = {"backend_path": htp}
    opts.update(provider_options or {})
    so.add_provider_for_devices(devs[:1], opts)
    return ort.InferenceSession(str(path), sess_options=so)


@dataclass
class QnnCheck:
    accepted: bool
    steps: int = 0
    max_abs_pose_vs_cpu: float = float("nan")
    max_abs_pose_vs_fp32: float = float("nan")
    max_abs_state_vs_cpu: float = float("nan")
    closed_loop_max_abs_pose_vs_cpu: float = float("nan")  # each provider carries its own state
    emulated_ms_median: float = float("nan")
    tolerance: float = float("nan")
    passed: bool = False
    error: str = ""
    context_binary: str = ""
    # the EP-context model (compiled HTP graph embedded) reloaded on HTP with CPU fallback disabled, against
    # the QDQ ONNX graph on HTP over the same feeds (every output)
    context_accepted: bool = False
    context_ops: dict[str, int] = field(default_factory=dict)
    context_max_abs_vs_onnx: float = float("nan")
    context_mb: float = float("nan")
    context_error: str = ""
    providers: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


def check_qnn_step(
    qdq_step: str | os.PathLike[str],
    feeds: Sequence[dict[str, np.ndarray]],
    *,
    tolerance: float,
    fp32_step: str | os.PathLike[str] | None = None,
    context_path: str | os.PathLike[str] | None = None,
    provider_options: dict[str, str] | None = None,
) -> QnnCheck:
    """Run ``qdq_step`` on HTP and on the CPU EP over ``feeds`` (teacher-forced: each step gets the same
    state feed; then closed loop: each provider carries its own state) and compare the poses (and
    states). ``passed`` = accepted and max |HTP - CPU| of the pose <= ``tolerance`` in both runs."""
    from hoov_edge.export.quantize import cpu_session

    try:
        sess = qnn_session(qdq_step, provider_options=provider_options, context_path=context_path)
    except QnnUnavailable:
        raise
    except Exception as exc:
        return QnnCheck(accepted=False, error=str(exc).splitlines()[0][:500] if str(exc) else repr(exc))
    res = QnnCheck(accepted=True, tolerance=float(tolerance), providers=list(sess.get_providers()))
    if context_path is not None and Path(context_path).is_file():
        res.context_binary = str(context_path)
    cpu = cpu_session(qdq_step, exact=True)  # the QDQ arithmetic as written (no MatMulNBits rewrite)
    ref = cpu_session(fp32_step) if fp32_step is not None else None
    outs = [o.name for o in cpu.get_outputs()]
    times: list[float] = []
    d_cpu = d_fp = d_state = 0.0
    for feed in feeds:
        t0 = time.perf_counter()
        q = sess.run(outs, feed)
        times.append((time.perf_counter() - t0) * 1e3)
        c = cpu.run(outs, feed)
        d_cpu = max(d_cpu, float(np.max(np.abs(q[0] - c[0]))))
        for a, b in zip(q[1:], c[1:], strict=True):
            if np.issubdtype(a.dtype, np.floating):
                d_state = max(d_state, float(np.max(np.abs(a - b))))
            elif not np.array_equal(a, b):
                d_state = float("inf")
        if ref is not None:
            r = ref.run(["pose"], feed)[0]
            d_fp = max(d_fp, float(np.max(np.abs(q[0] - r))))
    # closed loop: both providers start from the first feed's state and carry their own states
    if feeds:
        names = [o for o in outs if o.startswith("state_out.")]
        fq, fc = dict(feeds[0]), dict(feeds[0])
        d_cl = 0.0
        for feed in feeds:
            fq["x"] = fc["x"] = feed["x"]
            q = sess.run(outs, fq)
            c = cpu.run(outs, fc)
            d_cl = max(d_cl, float(np.max(np.abs(q[0] - c[0]))))
            for i, name in enumerate(outs):
                if name in names:
                    key = "state_in." + name.removeprefix("state_out.")
                    fq[key], fc[key] = q[i], c[i]
        res.closed_loop_max_abs_pose_vs_cpu = d_cl
    res.steps = len(feeds)
    res.max_abs_pose_vs_cpu = d_cpu
    res.max_abs_state_vs_cpu = d_state
    res.max_abs_pose_vs_fp32 = d_fp if ref is not None else float("nan")
    res.emulated_ms_median = float(np.median(times)) if times else float("nan")
    res.passed = bool(
        res.accepted
        and res.steps > 0
        and d_cpu <= tolerance
        and res.closed_loop_max_abs_pose_vs_cpu <= tolerance
    )
    if res.context_binary and context_path is not None:
        check_context_model(res, context_path, sess, feeds, outs, metadata_from=qdq_step)
    return res


def check_context_model(
    res: QnnCheck,
    context_path: str | os.PathLike[str],
    onnx_sess: ort.InferenceSession,
    feeds: Sequence[dict[str, np.ndarray]],
    outs: Sequence[str],
    metadata_from: str | os.PathLike[str] | None = None,
) -> None:
    """Reload the EP-context model ``context_path`` on HTP with CPU fallback disabled and compare every
    output with the ONNX graph's session ``onnx_sess`` over ``feeds`` (fills ``res.context_*``). The
    graph's ``hoov.*`` metadata is copied onto the context model first (onnxruntime writes none)."""
    import onnx

    from hoov_edge.export.onnx_export import op_counts, read_metadata, save_model, set_metadata

    model = onnx.load(str(context_path))
    if metadata_from is not None:
        meta = read_metadata(metadata_from)
        meta["hoov.qnn_context"] = "embedded"
        set_metadata(model, meta)
        save_model(model, context_path)
    res.context_ops = op_counts(model)
    res.context_mb = Path(context_path).stat().st_size / 1e6
    try:
        sctx = qnn_session(context_path)
    except Exception as exc:
        res.context_accepted = False
        res.context_error = str(exc).splitlines()[0][:500] if str(exc) else repr(exc)
        return
    res.context_accepted = True
    d = 0.0
    for feed in feeds:
        a = sctx.run(list(outs), feed)
        b = onnx_sess.run(list(outs), feed)
        for x, y in zip(a, b, strict=True):
            if np.issubdtype(x.dtype, np.floating):
                d = max(d, float(np.max(np.abs(x.astype(np.float64) - y))))
            elif not np.array_equal(x, y):
                d = float("inf")
    res.context_max_abs_vs_onnx = d
