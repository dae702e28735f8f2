"""LiteRT and Core ML targets (optional packages: ``hoov-edge[litert]``, ``hoov-edge[coreml]``; these tests
skip with the reason when a package is absent, and skipped is not passed).

* ``litert``: the step as .tflite through litert-torch in fp32, dynamic-range INT8 and full INT8 (calibrated
  on closed-loop states of real BROAD recordings), run with ai-edge-litert's interpreter: fp32 equals the
  ONNX step, every precision's accuracy change within the profile's limit on simulated and on held-out real
  (other BROAD trial) windows.
* ``coreml``: an ML Program (.mlpackage, fp16) whose inputs and outputs are the ONNX step's; its numbers
  need macOS (coremltools cannot run a model on Linux), so the test checks the program, not its outputs.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from hoov_edge.export.evalset import broad_windows, simulated_windows
from hoov_edge.export.profiles import resolve_profile
from hoov_edge.export.report import run_export
from hoov_edge.model import HoovConfig, build_network
from hoov_edge.model.checkpoint import save_checkpoint

REPO = Path(__file__).resolve().parent.parent
torch.set_num_threads(1)


def _ckpt(path: Path) -> Path:
    torch.manual_seed(0)
    net = build_network(HoovConfig.tiny()).eval()
    save_checkpoint(path, net, provenance={"trained": False, "note": "UNTRAINED test network"}, scores={})
    return path


def _litert_export(tmp_path: Path, profile: str) -> tuple[dict, Path, object]:
    """Export the tiny untrained network with ``profile`` on small real and simulated sets; returns
    (report, output folder, evaluation windows). An export that misses a threshold raises ExportFailed."""
    pytest.importorskip(
        "litert_torch", reason="litert-torch is not installed (pip install 'hoov-edge[litert]')"
    )
    pytest.importorskip("ai_edge_litert", reason="ai-edge-litert is not installed")
    trials = sorted((REPO / "data" / "broad").glob("*.npz"))
    assert len(trials) >= 2, "the BROAD trials of the repository are missing"
    real = (broad_windows(trials[:1], max_tokens=40), broad_windows(trials[1:2], max_tokens=40))
    assert len(real[0]) > 0 and len(real[1]) > 0
    windows = simulated_windows(1, 3, duration=14.0, max_tokens=40)
    calib = simulated_windows(1, 7, duration=14.0, max_tokens=40)
    out = tmp_path / profile
    rep = run_export(
        _ckpt(tmp_path / "t.safetensors"),
        resolve_profile(profile),
        out,
        quiet=True,
        windows=windows,
        calib_windows=calib,
        real_windows=real,
        latency=False,
    )
    return rep, out, windows


@pytest.mark.slow
@pytest.mark.timeout(2400)  # two litert-torch conversions and closed-loop interpreter runs
def test_litert_profile_writes_fp32_and_dynamic_int8_that_track_the_onnx_step(tmp_path: Path) -> None:
    rep, out, windows = _litert_export(tmp_path, "litert")
    from hoov_edge.export.litert import TfliteStepper

    lt = rep["litert"]
    assert set(lt["precisions"]) == {"fp32", "int8-dynamic"}
    fp32, dyn = (lt["precisions"][p] for p in ("fp32", "int8-dynamic"))
    assert fp32["max_abs_pose_vs_onnx_fp32"] <= 1e-4
    for row in (fp32, dyn):
        assert (out / row["file"]).is_file()
        assert abs(row["mean_pos_delta_cm"]) <= 0.5 and abs(row["mean_pos_delta_cm_real"]) <= 0.5
        assert row["x86_step_ms"] > 0
    assert dyn["size_mb"] < fp32["size_mb"] and "CONV_2D" in fp32["ops"]
    assert "feeds" not in lt["calibration"]  # no full INT8, no calibration pass
    assert rep["passed"]
    # independently of the report: the written fp32 .tflite gives the ONNX step's poses
    from hoov_edge.export.report import ort_step_poses

    w = max(windows.windows, key=lambda w: w.tokens)
    a = TfliteStepper(out / "init.onnx", out / "step_fp32.tflite").poses(w)
    b, _ = ort_step_poses(out / "init.onnx", out / "step.onnx", w)
    assert np.abs(a - b).max() <= 1e-4
    assert json.loads((out / "report.json").read_text())["litert"]["precisions"]["fp32"]["file"] == (
        "step_fp32.tflite"
    )


@pytest.mark.slow
@pytest.mark.timeout(2400)  # three litert-torch conversions, a calibration pass and interpreter runs
def test_litert_int8_profile_writes_calibrated_integer_steps_that_track_fp32(tmp_path: Path) -> None:
    """Full INT8 and int16x8 run end to end (calibrated on real and simulated windows, the interpreter
    accepts every step) and, on this tiny network, stay within the 0.5 cm limit on simulated and real
    windows, so the export passes. (On the shipped reference full INT8 misses it: docs/export.md.)"""
    rep, out, _ = _litert_export(tmp_path, "litert-int8")
    lt = rep["litert"]
    assert set(lt["precisions"]) == {"fp32", "int8-dynamic", "int8", "int16x8"}
    fp32, dyn, full, a16 = (lt["precisions"][p] for p in ("fp32", "int8-dynamic", "int8", "int16x8"))
    for row in (fp32, dyn, full, a16):
        assert (out / row["file"]).is_file()
        assert abs(row["mean_pos_delta_cm"]) <= 0.5 and abs(row["mean_pos_delta_cm_real"]) <= 0.5
    assert full["size_mb"] < fp32["size_mb"] and a16["size_mb"] < fp32["size_mb"]
    assert "QUANTIZE" in full["ops"] and lt["calibration"]["feeds"] > 0
    # 16-bit activations: the same int8 weights, closer to the fp32 step than 8-bit activations
    assert a16["max_abs_pose_vs_onnx_fp32"] < full["max_abs_pose_vs_onnx_fp32"]
    assert rep["passed"]


class _OutputAlsoRead(torch.nn.Module):
    """``h`` is a graph output that a Concat also reads (with a wider-ranged tensor), like the step's deep
    conv buffers, which the next conv's buffer Concat reads."""

    def __init__(self) -> None:
        super().__init__()
        torch.manual_seed(1)
        self.a, self.b = torch.nn.Linear(8, 16), torch.nn.Linear(24, 4)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        h = torch.relu(self.a(x))
        return self.b(torch.cat([5.0 * x, h], dim=1)), h


@pytest.mark.slow
@pytest.mark.timeout(600)
def test_full_int8_signature_returns_outputs_that_other_ops_also_read(tmp_path: Path) -> None:
    pytest.importorskip(
        "litert_torch", reason="litert-torch is not installed (pip install 'hoov-edge[litert]')"
    )
    pytest.importorskip("ai_edge_quantizer", reason="ai-edge-quantizer is not installed")
    from ai_edge_quantizer import quantizer

    from hoov_edge.export import litert

    m = _OutputAlsoRead().eval()
    fp32 = litert.convert_module(m, (torch.zeros(1, 8),), tmp_path / "m.tflite")
    rng = np.random.default_rng(0)
    feeds = [{"args_0": rng.normal(size=(1, 8)).astype(np.float32)} for _ in range(64)]
    rec = litert._static_recipe()
    raw = tmp_path / "raw.tflite"
    with litert._quiet():
        q = quantizer.Quantizer(str(fp32), rec)
        q.quantize(litert._calibrate_extremes(fp32, rec, feeds)).export_model(str(raw), overwrite=True)
    # the quantiser left the signature naming the inner tensor of the output that ``b`` also reads
    assert litert.repair_signature_outputs(raw) == ["output_1"]
    assert litert.repair_signature_outputs(raw) == []  # repaired: nothing left to re-point
    _, run = litert._interpreter(raw, xnnpack=False)
    qin = litert._qparams(run.get_input_details()["args_0"])
    qout = {k: litert._qparams(v) for k, v in run.get_output_details().items()}
    for f in feeds[:4]:  # every call: the values of h for this input, not the bytes of another tensor
        got = run(args_0=litert._quantise(f["args_0"], qin))
        h = litert._dequantise(got["output_1"], qout["output_1"])
        with torch.no_grad():
            want = m(torch.from_numpy(f["args_0"]))[1].numpy()
        # within half a step of the Concat's int8 grid (0.137 here; another tensor's bytes are off by > 1)
        assert np.abs(h - want).max() <= 0.1
    # quantize_tflite repairs its own output
    full = litert.quantize_tflite(fp32, tmp_path / "full.tflite", "int8", feeds)
    assert litert.repair_signature_outputs(full) == []


@pytest.mark.slow
@pytest.mark.timeout(600)
def test_int16x8_ranges_keep_headroom_beyond_the_calibration_extremes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """int16x8 quantises with twice the calibrated ranges, full INT8 with the ranges themselves: an input
    twice as large as any calibration feed enters the int16x8 step unclipped and is clipped by int8."""
    pytest.importorskip(
        "litert_torch", reason="litert-torch is not installed (pip install 'hoov-edge[litert]')"
    )
    pytest.importorskip("ai_edge_quantizer", reason="ai-edge-quantizer is not installed")
    from hoov_edge.export import litert

    assert litert.RANGE_HEADROOM == {"int8": 1.0, "int16x8": 2.0}
    m = _OutputAlsoRead().eval()
    fp32 = litert.convert_module(m, (torch.zeros(1, 8),), tmp_path / "m.tflite")
    rng = np.random.default_rng(0)
    feeds = [{"args_0": rng.uniform(-1, 1, size=(1, 8)).astype(np.float32)} for _ in range(64)]
    big = np.linspace(-1.9, 1.9, 8, dtype=np.float32).reshape(1, 8)  # beyond every feed (|x| < 1)
    seen = {}
    for prec in ("int8", "int16x8"):
        path = litert.quantize_tflite(fp32, tmp_path / f"{prec}.tflite", prec, feeds)
        _, run = litert._interpreter(path, xnnpack=False)
        qin = litert._qparams(run.get_input_details()["args_0"])
        assert qin is not None
        seen[prec] = litert._dequantise(litert._quantise(big, qin), qin)
        run(args_0=litert._quantise(big, qin))  # the interpreter takes it
    # the calibrator's progress bar (it forces tqdm on for larger models) stays out of the export's output
    assert "Calibration" not in capsys.readouterr().err
    # int8: clipped at about the feeds' extremes; int16x8: every value within a few of its fine steps
    assert np.abs(seen["int8"]).max() <= 1.05 and np.abs(seen["int8"] - big).max() > 0.8
    assert np.abs(seen["int16x8"] - big).max() <= 1e-3


def test_coreml_profile_writes_an_ml_program_with_the_step_contract(tmp_path: Path) -> None:
    pytest.importorskip(
        "coremltools", reason="coremltools is not installed (pip install 'hoov-edge[coreml]')"
    )
    windows = simulated_windows(1, 3, duration=14.0, max_tokens=40)
    out = tmp_path / "coreml"
    rep = run_export(
        _ckpt(tmp_path / "t.safetensors"),
        resolve_profile("coreml"),
        out,
        quiet=True,
        windows=windows,
        latency=False,
    )
    c = rep["coreml"]
    assert c["format"] == "mlProgram" and c["compute_precision"] == "float16"
    assert c["shapes_ok"], c["problems"]
    assert c["inputs"]["x"] == [1, 8, 21] and "state_out_t" in c["outputs"]
    assert c["ops"].get("conv", 0) >= 1 and c["ops"].get("softmax", 0) >= 1
    assert "need macOS" in c["numbers"]
    assert (out / "step.mlpackage").is_dir() and rep["passed"]


def test_calibration_keeps_only_the_picked_feeds() -> None:
    """Full-INT8 calibration samples its step feeds before running the windows and copies only those (each
    feed holds the whole step state): the first 3 steps of each window plus a seeded sample of the rest."""
    from hoov_edge.export.litert import calibration_feeds

    class Stepper:  # a stand-in for TfliteStepper's feed/step contract: the state counts the steps
        copies = 0

        def reset(self, s: np.ndarray) -> None:
            self.c = float(s)

        def feed(self, x8: np.ndarray) -> dict[str, np.ndarray]:
            Stepper.copies += 1
            return {"args_0": np.array([self.c, float(x8.sum())])}

        def step(self, x8: np.ndarray) -> None:
            self.c += 1.0

    class W:
        def __init__(self, tokens: int, s: float) -> None:
            self.tokens, self.s = tokens, np.float64(s)
            self.x = np.random.default_rng(tokens).normal(size=(8 * tokens, 2))

    ws = [W(n, 100.0 * i) for i, n in enumerate([1, 2, 5, 40, 3, 17, 0, 60])]
    n_early = sum(min(3, w.tokens) for w in ws)
    feeds = calibration_feeds(Stepper(), ws, 30, seed=7)
    assert len(feeds) == 30 and Stepper.copies == 30  # nothing else was recorded
    states = [f["args_0"][0] for f in feeds]
    starts = {w.s + k for w in ws for k in range(min(3, w.tokens))}
    assert set(states[:n_early]) == starts  # every window's first steps
    rest = states[n_early:]
    assert len(set(rest)) == len(rest) and not set(rest) & starts  # distinct later steps
    again = calibration_feeds(Stepper(), ws, 30, seed=7)
    assert all(np.array_equal(a["args_0"], b["args_0"]) for a, b in zip(feeds, again, strict=True))
    assert len(calibration_feeds(Stepper(), ws, 1000, seed=7)) == sum(w.tokens for w in ws)
