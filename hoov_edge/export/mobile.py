"""onnxruntime's mobile usability check on exported graphs: how NNAPI and Core ML would partition them.

Runs ``python -m onnxruntime.tools.check_onnx_model_mobile_usability`` (onnxruntime's own tool, in a
subprocess: it configures the root logger) and reads its verdict per EP: the number of partitions, the
nodes the EP takes, the unsupported operators and "Model should perform well with <EP> as is:
YES / MAYBE / NO". It checks operators and shapes against onnxruntime's published EP operator tables; it
does not run NNAPI or Core ML (that needs an Android or Apple device).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import asdict, dataclass, field

from hoov_edge.export.onnx_export import ExportError

#: the tool's EP names -> the profile's keys (``[mobile] require``)
EP_KEYS = {
    "NNAPI": "nnapi",
    "CoreML NeuralNetwork": "coreml-neuralnetwork",
    "CoreML MLProgram": "coreml-mlprogram",
}


class MobileCheckError(ExportError):
    """The usability tool failed or printed nothing this module can read."""


@dataclass
class EpVerdict:
    verdict: str  # YES | MAYBE | NO
    partitions: int
    supported_nodes: int
    nodes: int
    unsupported_ops: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, object]:
        return asdict(self)


_CHECKING = re.compile(r"Checking (NNAPI|CoreML NeuralNetwork|CoreML MLProgram)\s*$")
_PARTS = re.compile(r"(\d+) partitions with a total of (\d+)/(\d+) nodes")
_UNSUP = re.compile(r"Unsupported ops: (.*)$")
_VERDICT = re.compile(r"Model should perform well with (.+?) as is: (YES|MAYBE|NO)")


def parse_usability_log(text: str) -> dict[str, EpVerdict]:
    """The tool's log -> {ep key: verdict}; the "as is" verdict (the graphs have static shapes)."""
    out: dict[str, EpVerdict] = {}
    ep: str | None = None
    parts = (0, 0, 0)
    unsup: list[str] = []
    for line in text.splitlines():
        m = _CHECKING.search(line)
        if m:
            ep, parts, unsup = m.group(1), (0, 0, 0), []
            continue
        if ep is None:
            continue
        m = _PARTS.search(line)
        if m and parts == (0, 0, 0):
            parts = (int(m.group(1)), int(m.group(2)), int(m.group(3)))
            continue
        m = _UNSUP.search(line)
        if m and not unsup:
            unsup = sorted({o.strip().removeprefix("ai.onnx:") for o in m.group(1).split(",") if o.strip()})
            continue
        m = _VERDICT.search(line)
        if m and m.group(1) == ep:
            out[EP_KEYS[ep]] = EpVerdict(m.group(2), parts[0], parts[1], parts[2], unsup)
            ep = None
    return out


def mobile_usability(path: str | os.PathLike[str], timeout_s: float = 300.0) -> dict[str, EpVerdict]:
    """Run onnxruntime's usability check on one graph -> {``nnapi``, ``coreml-neuralnetwork``,
    ``coreml-mlprogram``: :class:`EpVerdict`}. Raises :class:`MobileCheckError` if the tool fails."""
    cmd = [sys.executable, "-m", "onnxruntime.tools.check_onnx_model_mobile_usability", os.fspath(path)]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s, check=False)
    except subprocess.TimeoutExpired as exc:
        raise MobileCheckError(f"the mobile usability check of {path} took over {timeout_s:.0f} s") from exc
    text = r.stdout + r.stderr
    res = parse_usability_log(text)
    if r.returncode != 0 or len(res) != len(EP_KEYS):
        tail = " | ".join(text.strip().splitlines()[-3:])
        raise MobileCheckError(f"the mobile usability check of {path} failed (rc {r.returncode}): {tail}")
    return res
