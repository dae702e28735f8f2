"""The export rewrites are the same maths as the model: the fused reference step (folded normalisation,
fused q/k/v and heads, 2-D rows; FIFO and ring caches) equals ``HoovReference.step`` closed loop, past the
KV window, and its state maps back to the model's state."""

from __future__ import annotations

import math

import pytest
import torch
from helpers import fused_closed_loop

from hoov_edge.export.graphs import (
    CACHE_MODES,
    FusedReferenceInit,
    FusedReferenceStep,
    InitGraph,
    StepGraph,
    ring_bias_table,
    to_model_state,
)
from hoov_edge.model import HoovConfig, build_network

torch.set_num_threads(1)


def _net(**changes: object) -> torch.nn.Module:
    torch.manual_seed(0)
    net = build_network(HoovConfig.tiny(**changes)).eval()
    g = torch.Generator().manual_seed(5)
    net.set_normalisation(
        x_mean=torch.randn(21, generator=g),
        x_std=torch.rand(21, generator=g) + 0.5,
        s_mean=torch.randn(18, generator=g),
        s_std=torch.rand(18, generator=g) + 0.5,
        y_mean=torch.randn(9, generator=g),
        y_std=torch.rand(9, generator=g) + 0.5,
    )
    return net


@pytest.mark.parametrize("cache", CACHE_MODES)
@pytest.mark.parametrize("head_layers", [3, 1])
def test_fused_step_equals_model_step(cache: str, head_layers: int) -> None:
    net = _net(head_layers=head_layers)
    fs, fi = FusedReferenceStep(net, cache), FusedReferenceInit(net)
    g = torch.Generator().manual_seed(1)
    # well past the window: FIFO/ring wrap-around
    r = fused_closed_loop(net, fs, fi, 3 * net.cfg.window_tokens + 1, g)
    st, names, fst = r["st"], r["names"], r["fst"]
    with torch.no_grad():
        mapped = to_model_state(net, dict(zip(names, fst, strict=True)), True, cache)
    assert r["worst"] < 1e-5
    for n in names:
        assert torch.allclose(mapped[n].float(), st[n].float(), atol=1e-5), n
    assert fst[names.index("t")].dtype == torch.int32


def test_generic_wrappers_follow_state_spec() -> None:
    net = _net()
    s = torch.randn(1, 5, 18)
    spec = net.state_spec()
    with torch.no_grad():
        init = InitGraph(net)(s)
        out = StepGraph(net)(torch.randn(1, 8, 21), *init)
    assert len(init) == len(spec) and out[0].shape == (1, 9)
    for t, (shape, dtype) in zip(out[1:], spec.values(), strict=True):
        assert tuple(t.shape) == shape and t.dtype == dtype


def test_ring_bias_table_is_the_masked_softmax() -> None:
    w = 6
    tab = ring_bias_table(w)
    assert tab.shape == (w, w) and float(tab.min()) == pytest.approx(-math.log(w)) and float(tab.max()) == 0.0
    g = torch.Generator().manual_seed(3)
    for c in range(w):
        # slot 0 = sink, slots 1..c real, the rest copies of the sink's score
        real = torch.randn(c, generator=g)
        s0 = torch.randn(1, generator=g)
        scores = torch.cat([s0, real, s0.expand(w - 1 - c)])
        p = torch.softmax(scores + tab[c], 0)
        ref = torch.softmax(torch.cat([s0, real]), 0)
        sink_mass = p[0] + p[1 + c :].sum()
        assert torch.allclose(sink_mass, ref[0], atol=1e-6)
        assert torch.allclose(p[1 : 1 + c], ref[1:], atol=1e-6)


def test_fused_step_rejects_bad_settings() -> None:
    with pytest.raises(ValueError, match="cache must be one of"):
        FusedReferenceStep(_net(), "lru")
    with pytest.raises(TypeError, match="HoovReference"):
        FusedReferenceStep(build_network(HoovConfig.tiny("rmt")), "fifo")  # type: ignore[arg-type]
