"""End to end on a tiny network: ``hoov-edge export`` writes init/step/full graphs with the contract's
names and metadata, fp32 parity against PyTorch, step (closed loop) == full graph, the runtime engine runs
them; int8 dynamic / QDQ / fp16 conversions stay accurate; the QNN HTP backend accepts the whole QDQ step
graph with CPU fallback disabled and agrees with the CPU provider; bad inputs fail cleanly.

One tiny export (module fixture) feeds most tests; conversions reuse its fp32 step graph."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import onnx
import pytest
import torch
from helpers import FP32_PROFILE

from hoov_edge.cli import main
from hoov_edge.export.evalset import WindowSet, accuracy, simulated_windows
from hoov_edge.export.profiles import PACKAGE_PROFILES, load_profile, parse_profile
from hoov_edge.export.quantize import (
    CalibrationError,
    FeedReader,
    collect_step_feeds,
    quantize_int8_dynamic,
    quantize_qdq,
    to_fp16,
)
from hoov_edge.export.report import ExportFailed, ort_full_poses, ort_step_poses, run_export, torch_poses
from hoov_edge.model import HoovConfig, build_network
from hoov_edge.model.checkpoint import load_checkpoint, save_checkpoint

torch.set_num_threads(1)

CONTRACT_KEYS = {
    "hoov.graph",
    "hoov.variant",
    "hoov.precision",
    "hoov.feature_layout",
    "hoov.sample_rate",
    "hoov.step_samples",
    "hoov.state",
    "hoov.window_tokens",
    "hoov.checkpoint_sha256",
    "hoov.config",
    "hoov.version",
}


def _meta(path: Path) -> dict[str, str]:
    return {p.key: p.value for p in onnx.load(str(path), load_external_data=False).metadata_props}


def _tiny_checkpoint(path: Path) -> Path:
    torch.manual_seed(0)
    net = build_network(HoovConfig.tiny()).eval()
    g = torch.Generator().manual_seed(5)
    net.set_normalisation(
        x_mean=0.2 * torch.randn(21, generator=g),
        x_std=torch.rand(21, generator=g) + 0.5,
        s_mean=0.2 * torch.randn(18, generator=g),
        s_std=torch.rand(18, generator=g) + 0.5,
        y_mean=0.1 * torch.randn(9, generator=g),
        y_std=0.3 * torch.rand(9, generator=g) + 0.2,
    )
    save_checkpoint(path, net, provenance={"trained": False, "note": "UNTRAINED test network"}, scores={})
    return path


def _profile_text(tmp: Path, name: str, body: str) -> Path:
    p = tmp / f"{name}.toml"
    p.write_text(body)
    return p


@pytest.fixture(scope="module")
def work(tmp_path_factory: pytest.TempPathFactory) -> dict:
    tmp = tmp_path_factory.mktemp("export")
    ckpt = _tiny_checkpoint(tmp / "tiny.safetensors")
    prof = _profile_text(tmp, "test-fp32", FP32_PROFILE)
    out = tmp / "out"
    rc = main(["export", "--checkpoint", str(ckpt), "--target", str(prof), "--out", str(out), "--quiet"])
    windows = simulated_windows(1, 3, duration=14.0, max_tokens=40)
    return {"tmp": tmp, "ckpt": ckpt, "out": out, "rc": rc, "windows": windows}


def test_cli_export_writes_graphs_and_report(work: dict) -> None:
    out = work["out"]
    assert work["rc"] == 0
    assert sorted(p.name for p in out.iterdir()) == ["full.onnx", "init.onnx", "report.json", "step.onnx"]
    assert not list(out.parent.glob(".out.tmp-*")), "temporary directory left behind"
    rep = json.loads((out / "report.json").read_text())
    assert rep["passed"] is True
    par = rep["parity_fp32"]
    for key in ("init_vs_torch", "step_vs_torch", "full_vs_torch", "step_vs_full"):
        assert par[key] <= 1e-4, key
    assert rep["graphs"]["step"]["size_mb"] > 0 and rep["graphs"]["step"]["macs"]["total"] > 0
    assert (
        rep["latency"]["step"]["median_ms"] > 0
        and rep["latency"]["step"]["p99_ms"] >= rep["latency"]["step"]["median_ms"]
    )
    assert abs(rep["accuracy"]["mean_pos_delta_cm"]) < 0.01
    assert {c["name"] for c in rep["thresholds"]} >= {"mean position error change (cm)"}


def test_graph_io_and_metadata_follow_the_contract(work: dict) -> None:
    out = work["out"]
    net, meta = load_checkpoint(work["ckpt"])
    names = list(net.state_spec())
    spec = json.loads(_meta(out / "step.onnx")["hoov.state"])
    for g in ("init", "step", "full"):
        m = onnx.load(str(out / f"{g}.onnx"))
        md = {p.key: p.value for p in m.metadata_props}
        assert CONTRACT_KEYS <= set(md), CONTRACT_KEYS - set(md)
        assert md["hoov.graph"] == g and md["hoov.precision"] == "fp32" and md["hoov.step_samples"] == "8"
        assert md["hoov.checkpoint_sha256"] == meta["weights_sha256"]
        assert [e["name"] for e in json.loads(md["hoov.state"])] == names
        assert json.loads(md["hoov.state"]) == spec
        assert json.loads(md["hoov.config"]) == net.cfg.to_dict()
        assert m.opset_import[0].version == 18 or any(o.version == 18 for o in m.opset_import)
        ops = {n.op_type for n in m.graph.node}
        assert not ops & {"Loop", "If", "Scan"}
    step = onnx.load(str(out / "step.onnx"))
    ins = [i.name for i in step.graph.input]
    outs = [o.name for o in step.graph.output]
    assert ins == ["x", *[f"state_in.{n}" for n in names]]
    assert outs == ["pose", *[f"state_out.{n}" for n in names]]
    declared = {e["name"]: e["shape"] for e in spec}
    for vi in [*step.graph.input, *step.graph.output]:  # static shapes matching hoov.state
        dims = [d.dim_value for d in vi.type.tensor_type.shape.dim]
        assert all(d > 0 for d in dims), vi.name
        name = vi.name.split(".", 1)[-1]
        if name in declared:
            assert dims == declared[name], vi.name
        else:
            assert dims[0] == 1, vi.name
    # NPU-safe step (FIFO profile): no Where / Mod / ScatterND and no -inf anywhere
    assert not {n.op_type for n in step.graph.node} & {"Where", "Mod", "ScatterND", "ScatterElements"}
    for init in step.graph.initializer:
        arr = onnx.numpy_helper.to_array(init)
        if arr.dtype.kind == "f":
            assert np.all(np.isfinite(arr)) and arr.min() > -1e3, init.name
    init = onnx.load(str(out / "init.onnx"))
    assert [i.name for i in init.graph.input] == ["s"]
    assert [o.name for o in init.graph.output] == [f"state_out.{n}" for n in names]
    full = onnx.load(str(out / "full.onnx"))
    assert [o.name for o in full.graph.output] == ["poses"]


def test_step_graph_reproduces_full_graph_and_torch(work: dict) -> None:
    out = work["out"]
    net, _ = load_checkpoint(work["ckpt"])
    ws = work["windows"]
    assert max(w.tokens for w in ws.windows) > net.cfg.window_tokens  # the window wraps (W = 8)
    for w in ws.windows:
        sp, _ = ort_step_poses(out / "init.onnx", out / "step.onnx", w)
        fp = ort_full_poses(out / "full.onnx", w)
        tp = torch_poses(net, w, net.cfg.window_tokens)
        assert sp.shape == fp.shape == tp.shape == (w.tokens, 9)
        assert np.abs(sp - fp).max() <= 1e-4
        assert np.abs(sp - tp).max() <= 1e-4
    # the full graph takes any length (dynamic T)
    w = ws.windows[0]
    short = type(w)(x=w.x[:16], s=w.s, target=w.target[:2], seed=0, start=0)
    assert ort_full_poses(out / "full.onnx", short).shape == (2, 9)


def test_runtime_engine_runs_the_exported_graphs(work: dict) -> None:
    from hoov_edge.runtime.engine import StepEngine, offline_step_poses, run_full_graph

    out = work["out"]
    eng = StepEngine.from_dir(out)
    w = max(work["windows"].windows, key=lambda w: w.tokens)
    poses = offline_step_poses(eng, w.x, w.s)
    sp, _ = ort_step_poses(out / "init.onnx", out / "step.onnx", w)
    assert np.abs(poses - sp).max() < 1e-6
    assert np.abs(run_full_graph(out / "full.onnx", w.x, w.s) - sp).max() <= 1e-4


@pytest.fixture(scope="module")
def cal_feeds(work: dict) -> list[dict]:
    out = work["out"]
    cal = simulated_windows(1, 11, duration=20.0, max_tokens=40)
    feeds, poses = collect_step_feeds(out / "init.onnx", out / "step.onnx", cal.windows, 120, seed=1)
    assert len(feeds) == min(120, cal.tokens) and len(poses) == cal.tokens
    # every window's first steps are in (fresh caches), the rest sampled
    assert sum(int(f["state_in.t"][0]) == 0 for f in feeds) == len(cal)
    return feeds


def test_int8_and_fp16_conversions_stay_accurate(work: dict, cal_feeds: list[dict]) -> None:
    out, tmp = work["out"], work["tmp"]
    ws = work["windows"].windows
    feeds = cal_feeds
    net, _ = load_checkpoint(work["ckpt"])
    ref = accuracy([torch_poses(net, w, net.cfg.window_tokens) for w in ws], ws)
    variants = {
        "dyn": lambda d: quantize_int8_dynamic(out / "step.onnx", d),
        "qdq8": lambda d: quantize_qdq(out / "step.onnx", d, feeds, activation="u8", weight="s8"),
        "fp16": lambda d: to_fp16(out / "step.onnx", d),
    }
    # tiny random network: its int8 error is larger than the paper-size one; the bounds still catch
    # broken quantisation (garbage attention, clipped heads give tens of cm)
    limits = {"dyn": 2.0, "qdq8": 2.0, "fp16": 0.05}
    for name, make in variants.items():
        dst = tmp / f"step_{name}.onnx"
        make(dst)
        acc = accuracy([ort_step_poses(out / "init.onnx", dst, w)[0] for w in ws], ws)
        assert abs(acc["mean_pos_cm"] - ref["mean_pos_cm"]) < limits[name], (name, acc, ref)
    ops = {n.op_type for n in onnx.load(str(tmp / "step_dyn.onnx")).graph.node}
    assert "MatMulInteger" in ops or "DynamicQuantizeLinear" in ops
    assert "ConvInteger" not in ops  # convs stay float (no CPU kernel for dynamic ConvInteger)
    ops = {n.op_type for n in onnx.load(str(tmp / "step_qdq8.onnx")).graph.node}
    assert {"QuantizeLinear", "DequantizeLinear"} <= ops


def _activation_scales(path: Path) -> dict[str, float]:
    """Scale of every activation QuantizeLinear (scalar, non-initialiser input) of a QDQ graph."""
    m = onnx.load(str(path))
    inits = {t.name: onnx.numpy_helper.to_array(t) for t in m.graph.initializer}
    out = {}
    for n in m.graph.node:
        if n.op_type == "QuantizeLinear" and n.input[0] not in inits and n.input[1] in inits:
            sc = inits[n.input[1]]
            if sc.size == 1:
                out[n.input[0]] = float(sc)
    return out


def test_percentile_calibration_narrows_activation_ranges(work: dict, cal_feeds: list[dict]) -> None:
    out, tmp = work["out"], work["tmp"]
    ws = work["windows"].windows
    mm, pc = tmp / "step_mm.onnx", tmp / "step_pc.onnx"
    quantize_qdq(out / "step.onnx", mm, cal_feeds, op_types=["Gemm", "MatMul", "Gather"])
    quantize_qdq(
        out / "step.onnx",
        pc,
        cal_feeds,
        op_types=["Gemm", "MatMul", "Gather"],
        calibration="percentile",
        percentile=99.0,
    )
    a, b = _activation_scales(mm), _activation_scales(pc)
    common = sorted(set(a) & set(b))
    assert len(common) >= 5
    # the central 99 % never spans more than the extremes, and cuts some tensor's outliers
    assert all(b[k] <= a[k] * (1 + 1e-6) for k in common)
    assert any(b[k] < 0.9 * a[k] for k in common)
    net, _ = load_checkpoint(work["ckpt"])
    ref = accuracy([torch_poses(net, w, net.cfg.window_tokens) for w in ws], ws)
    acc = accuracy([ort_step_poses(out / "init.onnx", pc, w)[0] for w in ws], ws)
    assert abs(acc["mean_pos_cm"] - ref["mean_pos_cm"]) < 2.0, (acc, ref)
    with pytest.raises(ValueError, match="calibration must be one of"):
        quantize_qdq(out / "step.onnx", tmp / "x.onnx", cal_feeds, calibration="entropy")


def test_qnn_htp_accepts_whole_step_graph_and_matches_cpu(work: dict, cal_feeds: list[dict]) -> None:
    pytest.importorskip("onnxruntime_qnn")
    from hoov_edge.export.qnn import check_qnn_step, qnn_session

    out, tmp = work["out"], work["tmp"]
    feeds = cal_feeds
    dst = tmp / "step_qnn.onnx"
    quantize_qdq(
        out / "step.onnx",
        dst,
        feeds,
        activation="u16",
        weight="u8",
        scheme="qnn",
        per_channel=False,
        output_range=(-2.0, 2.0),
    )
    ctx = tmp / "step_qnn_ctx.onnx"
    res = check_qnn_step(dst, feeds[:3], tolerance=0.02, fp32_step=out / "step.onnx", context_path=ctx)
    assert res.accepted, res.error
    assert res.providers[0] == "QNNExecutionProvider"
    assert res.steps == 3 and res.max_abs_pose_vs_cpu <= 0.02 and res.passed
    assert res.closed_loop_max_abs_pose_vs_cpu <= 0.02
    assert res.max_abs_state_vs_cpu < 0.5  # the states HTP writes are the states the CPU writes
    # the saved QNN context binary (EPContext model) loads and gives the same pose
    assert res.context_binary == str(ctx) and ctx.is_file()
    sess_ctx, sess = qnn_session(ctx), qnn_session(dst)
    outs = [o.name for o in sess.get_outputs()]
    assert np.allclose(sess_ctx.run(outs, feeds[1])[0], sess.run(outs, feeds[1])[0], atol=1e-6)
    assert res.max_abs_pose_vs_fp32 < 0.05
    # the fp32 graph is not an HTP graph: with CPU fallback disabled the session must refuse it
    with pytest.raises(Exception):  # noqa: B017 - onnxruntime raises its own exception types
        qnn_session(out / "step.onnx", provider_options={"enable_htp_fp16_precision": "0"})


def test_wrong_kind_of_checkpoint_is_a_clear_error(
    work: dict, tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    bad = tmp_path / "model.safetensors"
    bad.write_bytes(b"\x80\x04\x95this is a pickle, not a checkpoint" * 4)
    out = tmp_path / "o"
    rc = main(["export", "--checkpoint", str(bad), "--target", "cpu-fp32", "--out", str(out), "--quiet"])
    assert rc == 2
    assert "bad checkpoint" in capsys.readouterr().err
    assert not out.exists() and not list(tmp_path.glob(".o.tmp-*"))
    rc = main(["export", "--checkpoint", str(work["ckpt"]), "--target", "no-such-target", "--out", str(out)])
    assert rc == 2 and "unknown target" in capsys.readouterr().err


def test_empty_calibration_set_is_a_clear_error(work: dict, tmp_path: Path) -> None:
    with pytest.raises(CalibrationError, match="empty calibration set"):
        FeedReader([])
    prof = load_profile(PACKAGE_PROFILES / "cpu-qdq.toml")
    out = tmp_path / "q"
    with pytest.raises(CalibrationError, match="empty calibration set"):
        run_export(work["ckpt"], prof, out, quiet=True, windows=work["windows"], calib_windows=WindowSet([]))
    assert not out.exists() and not list(tmp_path.glob(".q.tmp-*"))
    with pytest.raises(CalibrationError, match="empty"):
        collect_step_feeds(work["out"] / "init.onnx", work["out"] / "step.onnx", [], 10)


def test_step_latency_is_flat_and_bench_table_prints(work: dict) -> None:
    from hoov_edge.bench.export import format_bench
    from hoov_edge.export.timing import pinned, time_full, time_step

    out = work["out"]
    w = max(work["windows"].windows, key=lambda w: w.tokens)
    with pinned():
        total, by = time_step(
            out / "init.onnx",
            out / "step.onnx",
            w.s,
            w.x,
            marks_s=(0.5, 2.0),
            passes=2,
            warmup=5,
            mark_window=20,
        )
        full = time_full(out / "full.onnx", w.s, 100, w.x, runs=3)
    assert set(by) == {0.5, 2.0} and total.n == 2 * 107
    for t in (*by.values(), full):
        assert 0 < t.p10_ms <= t.median_ms <= t.p99_ms and len(t.pass_medians_ms) >= 1
    row = {
        "target": "t",
        "precision": "fp32",
        "cache": "fifo",
        "size_mb": 0.1,
        "macs": 20000,
        "marks": {"0.5": by[0.5].to_dict(), "2": by[2.0].to_dict()},
    }
    table = format_bench([row], {"0.5": full.to_dict()}, [0.5, 2.0], "tiny")
    assert "| step t (fifo) | fp32 | 0.10 | 0.02 |" in table and "full (per update)" in table


def test_rmt_export_and_missed_thresholds_leave_no_valid_looking_output(work: dict, tmp_path: Path) -> None:
    """An RMT checkpoint exports through the generic step wrapper; a missed threshold (an impossible step
    size) raises ExportFailed naming it, leaves OUT absent and the files + report in OUT.failed."""
    torch.manual_seed(1)
    net = build_network(HoovConfig.tiny("rmt")).eval()
    ckpt = tmp_path / "rmt.safetensors"
    save_checkpoint(ckpt, net, provenance={"trained": False}, scores={})
    text = FP32_PROFILE.replace('graphs = ["init", "step", "full"]', 'graphs = ["init", "step"]').replace(
        "mean_pos_delta_cm = 0.01", "mean_pos_delta_cm = 0.01\nstep_size_mb = 0.001"
    )
    prof = parse_profile(__import__("tomllib").loads(text), "strict.toml")
    out = tmp_path / "strict"
    with pytest.raises(ExportFailed) as ei:
        run_export(ckpt, prof, out, quiet=True, windows=work["windows"], latency=False)
    assert "step graph size (MB)" in str(ei.value)
    assert not out.exists() and not list(tmp_path.glob(".strict.tmp-*"))
    failed = tmp_path / "strict.failed"
    rep = json.loads((failed / "report.json").read_text())
    assert rep["passed"] is False and rep["variant"] == "rmt"
    assert [c["name"] for c in rep["thresholds"] if not c["passed"]] == ["step graph size (MB)"]
    assert rep["parity_fp32"]["step_vs_torch"] <= 1e-4 and rep["parity_fp32"]["init_vs_torch"] <= 1e-4
    md = _meta(failed / "step.onnx")
    assert md["hoov.variant"] == "rmt" and md["hoov.step_impl"] == "fused-onegraph-convgemm"
    assert md["hoov.window_tokens"] == str(net.cfg.rmt_memory + net.cfg.rmt_segment)
    assert "p" in [e["name"] for e in json.loads(md["hoov.state"])]


def test_checkpoint_argument_takes_a_path_or_a_shipped_name(
    tmp_path: Path, capsys: pytest.CaptureFixture
) -> None:
    from hoov_edge import models

    for name in models.names():
        p = models.resolve_checkpoint(name)
        assert p.is_file() and p.stem == name
        assert models.resolve_checkpoint(p) == p  # an existing path is taken as it is
    with pytest.raises(FileNotFoundError, match="not a shipped checkpoint"):
        models.resolve_checkpoint(tmp_path / "missing.safetensors")
    rc = main(["export", "--checkpoint", "no-such-net", "--target", "cpu-int8", "--out", str(tmp_path / "o")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "no-such-net" in err and "hoov-reference" in err
    assert not (tmp_path / "o").exists()  # nothing written for a bad argument
