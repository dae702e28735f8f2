"""Helpers shared by several test modules (imported as ``helpers``: pytest puts ``tests/`` on sys.path)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import torch

from hoov_edge.model.checkpoint import METADATA_KEY

# A minimal fp32 export profile over one short simulated session (export tests of tiny networks).
FP32_PROFILE = """
name = "test-fp32"
precision = "fp32"
graphs = ["init", "step", "full"]
[export]
cache = "fifo"
[evaluation]
sessions = 1
seed = 3
duration = 14.0
max_tokens = 40
[latency]
steps = 40
warmup = 5
passes = 1
[thresholds]
parity_max_abs = 1e-4
step_vs_full_max_abs = 1e-4
mean_pos_delta_cm = 0.01
"""


def rewrite_checkpoint(
    path: Path,
    out: Path,
    *,
    tensors_fn: Callable[[dict[str, Any]], dict[str, Any]] | None = None,
    meta_fn: Callable[[dict[str, Any]], dict[str, Any]] | None = None,
) -> None:
    """Re-save a checkpoint with edited tensors and/or header (to build old, foreign or bad files)."""
    from safetensors import safe_open
    from safetensors.torch import save_file

    with safe_open(str(path), framework="pt") as f:
        md = dict(f.metadata())
        tensors = {k: f.get_tensor(k) for k in f.keys()}
    meta = json.loads(md[METADATA_KEY])
    if tensors_fn:
        tensors = tensors_fn(tensors)
    if meta_fn:
        meta = meta_fn(meta)
    md[METADATA_KEY] = json.dumps(meta)
    save_file(tensors, str(out), metadata=md)


def split_windows(seeds: Sequence[int], duration: float = 12.0) -> tuple[Any, Any]:
    """Out-of-view windows of simulated sessions ``seeds``: (all but the last two, the last two)."""
    from hoov_edge.data.dataset import concat, session_windows
    from hoov_edge.sim import SimConfig, simulate_session

    ws = concat(
        [session_windows(simulate_session(s, SimConfig(duration=duration)), source=f"s{s}") for s in seeds]
    )
    assert len(ws) >= 4
    n = len(ws)
    return ws.subset(range(n - 2)), ws.subset(range(n - 2, n))


@torch.no_grad()
def fused_closed_loop(
    net: torch.nn.Module, fs: torch.nn.Module, fi: torch.nn.Module, steps: int, g: torch.Generator
) -> dict[str, Any]:
    """Run ``net.step`` and the fused step ``fs`` (init ``fi``) closed loop on the same random inputs.

    Returns ``worst`` (max |pose difference|), ``s``, the last ``x``, the model state ``st``, its
    ``names`` and the fused state ``fst``."""
    s = torch.randn(1, 5, 18, generator=g)
    st = net.init_state(s)
    fst = fi(s)
    worst = 0.0
    x = torch.zeros(1, 8, 21)
    for _ in range(steps):
        x = 3.0 * torch.randn(1, 8, 21, generator=g)
        p, st = net.step(x, st)
        out = fs(x, *fst)
        fst = out[1:]
        worst = max(worst, float((p - out[0]).abs().max()))
    return {"worst": worst, "s": s, "x": x, "st": st, "names": list(st), "fst": fst}


def check_extension_source(src: Path, tmp_path: Path, include_dirs: Sequence[Path] = ()) -> None:
    """A CPython extension's C source must compile as C11 with -Werror -Wpedantic (setup.py builds with
    -Wall -Wextra only, so an unusual compiler cannot break an install) and pass cppcheck;
    ``include_dirs``: its other headers (setup.py's ``include_dirs``)."""
    inc = sysconfig.get_paths()["include"]
    extra = [f"-I{d}" for d in include_dirs]
    gcc = shutil.which("gcc") or shutil.which("cc")
    cppcheck = shutil.which("cppcheck")
    assert gcc and cppcheck, "CI installs build-essential and cppcheck (.ci/run)"
    res = subprocess.run(
        [gcc, "-std=c11", "-O2", "-Wall", "-Wextra", "-Werror", "-Wpedantic", "-ffp-contract=off", f"-I{inc}",
         *extra, "-fPIC", "-c", str(src), "-o", str(tmp_path / f"{src.stem}.o")],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr[-3000:]
    res = subprocess.run(
        [cppcheck, "--std=c11", "--enable=warning,style,performance,portability", "--error-exitcode=1", "-q",
         "--suppress=toomanyconfigs", f"-I{inc}", *extra, str(src)],
        capture_output=True, text=True, timeout=240,
    )  # fmt: skip
    assert res.returncode == 0 and not res.stderr.strip(), res.stderr[-3000:]


def python_output(code: str, **env: str) -> str:
    """stdout of ``python -c code`` in a fresh interpreter with ``env`` added (e.g. HOOV_EDGE_NATIVE=0)."""
    out = subprocess.run(
        [sys.executable, "-c", code], env={**os.environ, **env}, capture_output=True, text=True, check=True
    )
    return out.stdout.strip()
