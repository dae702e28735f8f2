"""The one paper-size export in the suite (untrained weights: numerics and size, not accuracy): the fp32
step graph run closed loop for 300 steps (past the 255-token KV window) reproduces PyTorch within 1e-4,
and the INT8 step graph fits in 5 MB."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from hoov_edge.export.evalset import Window
from hoov_edge.export.onnx_export import count_macs, export_graph
from hoov_edge.export.quantize import quantize_int8_dynamic
from hoov_edge.export.report import ort_step_poses, torch_poses
from hoov_edge.model import HoovConfig, build_network

torch.set_num_threads(1)


@pytest.mark.slow
def test_paper_size_step_graph_parity_and_int8_size(tmp_path: Path) -> None:
    torch.manual_seed(0)
    net = build_network(HoovConfig.paper()).eval()
    g = torch.Generator().manual_seed(2)
    net.set_normalisation(y_mean=[0.15, -0.35, -0.35, 1, 0, 0, 0, 1, 0], y_std=[0.15] * 3 + [0.3] * 6)
    export_graph(net, "init", tmp_path / "init.onnx", cache="scatter")
    export_graph(net, "step", tmp_path / "step.onnx", cache="scatter")
    n = 300  # > W - 1 = 255: the ring wraps, attention is banded
    x = torch.randn(n * 8, 21, generator=g).numpy()
    s = torch.randn(5, 18, generator=g).numpy()
    w = Window(x=x, s=s, target=np.zeros((n, 9)), seed=0, start=0)
    sp, _ = ort_step_poses(tmp_path / "init.onnx", tmp_path / "step.onnx", w)
    tp = torch_poses(net, w, net.cfg.window_tokens)
    assert np.abs(sp - tp).max() <= 1e-4
    macs = count_macs(tmp_path / "step.onnx")
    # convs 1,015,296 (as Gemms here) + weight MatMuls 3,478,016 + attention 2 layers x 2 x 8 x 32 x 256
    assert macs["conv"] + macs["matmul_weight"] == 1_015_296 + 3_478_016
    assert macs["matmul_act"] == 262_144 and macs["total"] == 4_755_456
    quantize_int8_dynamic(tmp_path / "step.onnx", tmp_path / "step_int8.onnx")
    size_mb = (tmp_path / "step_int8.onnx").stat().st_size / 1e6
    assert size_mb <= 5.0, size_mb
    qp, _ = ort_step_poses(tmp_path / "init.onnx", tmp_path / "step_int8.onnx", w)
    assert np.abs(qp - sp).max() < 0.05  # int8 drift stays small closed loop (m / 6D units)
