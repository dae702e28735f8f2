"""In-place KV caches: declared by the exporter (ScatterND caches only), verified and used by the engine."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import onnx
import pytest
import torch

from hoov_edge.export.onnx_export import export_graph, inplace_states, read_metadata
from hoov_edge.export.quantize import copy_metadata, quantize_int8_dynamic
from hoov_edge.model import HoovConfig, HoovReference
from hoov_edge.runtime.engine import StepEngine

KV = ["k0", "v0", "k1", "v1"]


@pytest.fixture(scope="module")
def exports(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    torch.set_num_threads(1)
    torch.manual_seed(5)
    net = HoovReference(HoovConfig.tiny(window_tokens=12)).eval()
    out = {}
    for cache in ("scatter", "fifo"):
        d = tmp_path_factory.mktemp(cache)
        for g in ("init", "step"):
            export_graph(net, g, d / f"{g}.onnx", cache=cache)
        out[cache] = d
    return out


def _poses(eng: StepEngine, n: int = 40) -> np.ndarray:
    rng = np.random.default_rng(1)
    eng.reset(rng.normal(size=(5, 18)))
    return np.stack([eng.step(rng.normal(size=(8, 21))) for _ in range(n)])  # 40 > window: slots wrap


def test_scatter_cache_is_declared_and_used_in_place(exports: dict[str, Path], tmp_path: Path) -> None:
    d = exports["scatter"]
    assert json.loads(read_metadata(d / "step.onnx")["hoov.inplace_state"]) == KV
    eng = StepEngine.from_dir(d)
    assert eng.inplace == frozenset(KV)
    # the same graph without the declaration: copied state, the same poses bit for bit
    plain = tmp_path / "plain"
    plain.mkdir()
    m = onnx.load(str(d / "step.onnx"))
    keep = [p for p in m.metadata_props if p.key != "hoov.inplace_state"]
    del m.metadata_props[:]
    m.metadata_props.extend(keep)
    onnx.save(m, str(plain / "step.onnx"))
    (plain / "init.onnx").write_bytes((d / "init.onnx").read_bytes())
    ref = StepEngine.from_dir(plain)
    assert ref.inplace == frozenset()
    np.testing.assert_array_equal(_poses(eng), _poses(ref))
    st_a, st_b = eng.state(), ref.state()
    for k in st_a:
        np.testing.assert_array_equal(st_a[k], st_b[k])


def test_int8_keeps_the_declaration_and_fifo_has_none(exports: dict[str, Path], tmp_path: Path) -> None:
    d = exports["scatter"]
    q = tmp_path / "step.onnx"
    quantize_int8_dynamic(d / "step.onnx", q)
    copy_metadata(d / "step.onnx", q, "int8-dynamic")
    assert inplace_states(onnx.load(str(q))) == KV
    assert json.loads(read_metadata(q)["hoov.inplace_state"]) == KV
    assert "hoov.inplace_state" not in read_metadata(exports["fifo"] / "step.onnx")


def test_an_unsafe_alias_is_caught_at_load(exports: dict[str, Path]) -> None:
    """If the aliased run differs from the copied one in any bit, the engine keeps copying. Simulated by
    an engine whose in-place binding drops the cache update (writes it to a scratch buffer)."""
    import onnxruntime as ort

    class DropsUpdate(StepEngine):
        def _bind(self, sess: object, inplace: frozenset[str], *args: object, **kw: object) -> list:
            bindings = super()._bind(sess, inplace, *args, **kw)  # type: ignore[arg-type]
            if inplace:
                self._scratch = {n: np.zeros_like(self._bufs[0][n]) for n in inplace}
                for b in bindings:
                    for n in inplace:
                        b.bind_ortvalue_output(
                            f"state_out.{n}", ort.OrtValue.ortvalue_from_numpy(self._scratch[n])
                        )
            return bindings

    eng = DropsUpdate.from_dir(exports["scatter"])
    assert eng.inplace == frozenset()
    np.testing.assert_array_equal(_poses(eng), _poses(StepEngine.from_dir(exports["scatter"])))


def test_weight_floors_cover_every_weight_matrix(exports: dict[str, Path]) -> None:
    from hoov_edge.bench.floors import format_floors, measure_floors, weight_shapes

    step = exports["scatter"] / "step.onnx"
    shapes = weight_shapes(step)
    m = onnx.load(str(step))
    consts = {i.name for i in m.graph.initializer if len(i.dims) == 2}
    n_weight = sum(1 for n in m.graph.node if n.op_type in ("MatMul", "Gemm") and n.input[1] in consts)
    assert len(shapes) == n_weight > 0
    f = measure_floors(step, runs=5)
    assert f["macs"] == sum(a * b for a, b in shapes)
    assert f["gemv_fp32_ms"] > 0 and f["ort_fp32_ms"] > 0 and f["ort_int8_ms"] > 0
    assert "MB fp32" in format_floors(f)


def test_attention_floor_reads_every_kv_cache_in_float(exports: dict[str, Path], tmp_path: Path) -> None:
    """The attention floor is the step's own cache shapes, one query row per layer, and stays float in the
    INT8 chain (as the step's attention does)."""
    from hoov_edge.bench.floors import (
        _chain_graphs,
        cache_shapes,
        format_floors,
        measure_floors,
        optimized_ops,
        weight_shapes,
    )

    step = exports["scatter"] / "step.onnx"
    m = onnx.load(str(step))
    dims = {i.name: [d.dim_value for d in i.type.tensor_type.shape.dim] for i in m.graph.input}
    caches = cache_shapes(step)
    n_layers = sum(1 for n in dims if n.startswith("state_in.k"))
    assert len(caches) == n_layers > 0
    assert [list((1, *c)) for c in caches] == [dims[f"state_in.k{i}"] for i in range(n_layers)]
    shapes = weight_shapes(step)
    _, i8 = _chain_graphs(shapes, tmp_path, caches, "_attn")
    ops = optimized_ops(i8)
    assert ops["DynamicQuantizeMatMul"] == len(shapes)  # the weights, and nothing else, in INT8
    assert ops.get("FusedMatMul", 0) + ops.get("MatMul", 0) == 2 * len(caches)  # q K^T and p V per layer
    assert ops["Softmax"] == len(caches)
    f = measure_floors(step, runs=5)
    assert f["caches"] == len(caches)
    assert f["cache_mb_fp32"] == pytest.approx(sum(2 * h * n * d * 4 for h, n, d in caches) / 1e6)
    assert min(f["attention_ms"], f["ort_fp32_attn_ms"], f["ort_int8_attn_ms"]) > 0
    assert f"KV caches of the step's {len(caches)} layers" in format_floors(f)
    assert cache_shapes(exports["scatter"] / "init.onnx") == []  # no KV state inputs: no attention floor
