"""Building blocks of the HOOV networks: RNN unrolling, causal conv streaming, masks, config."""

from __future__ import annotations

import math

import pytest
import torch

from hoov_edge.model import HoovConfig, HoovReference, HoovRMT, build_network, count_parameters
from hoov_edge.model.layers import CausalDownsampler, ElmanRNN, causal_band_bias, sink_bias_table

torch.set_num_threads(1)


def test_explicit_rnn_matches_nn_rnn() -> None:
    torch.manual_seed(1)
    rnn = ElmanRNN(18, 24, 2)
    s = torch.randn(3, 5, 18) * 2.0
    with torch.no_grad():
        a = rnn(s)
        b = rnn.forward_torch(s)
    assert a.shape == (3, 24)
    assert torch.allclose(a, b, atol=1e-6)
    # and it depends on every time step (not just the last)
    s2 = s.clone()
    s2[:, 0] += 1.0
    with torch.no_grad():
        assert not torch.allclose(rnn(s2), a, atol=1e-4)


def test_downsampler_streaming_is_exact_and_causal() -> None:
    torch.manual_seed(2)
    ds = CausalDownsampler(21, (5, 6, 7, 8, 9, 10), 3)
    x = torch.randn(1, 8 * 9, 21)
    with torch.no_grad():
        full = ds(x)
        states = [torch.zeros(s) for s in ds.state_shapes()]
        toks = []
        for i in range(9):
            tok, states = ds.step(x[:, 8 * i : 8 * i + 8], states)
            toks.append(tok)
        stream = torch.cat(toks, dim=1)
        assert full.shape == (1, 9, 10)
        assert torch.allclose(full, stream, atol=1e-6)
        # causality: changing the future leaves the past tokens unchanged
        x2 = x.clone()
        x2[:, 40:] += 3.0
        full2 = ds(x2)
        assert torch.allclose(full2[:, :5], full[:, :5], atol=1e-6)
        assert not torch.allclose(full2[:, 5:], full[:, 5:], atol=1e-4)


def test_sink_bias_reproduces_masked_softmax() -> None:
    torch.manual_seed(3)
    n_fixed, n_slots = 3, 5
    table = sink_bias_table(n_fixed, n_slots)
    assert table.shape == (n_slots + 1, n_fixed + n_slots)
    for c in range(n_slots + 1):
        scores = torch.randn(n_fixed + n_slots)
        # copies of slot 0 in the n_slots - c oldest FIFO slots
        scores[n_fixed : n_fixed + n_slots - c] = scores[0]
        got = torch.softmax(scores + table[c], 0)
        keep = torch.cat([scores[:n_fixed], scores[n_fixed + n_slots - c :]])
        want = torch.softmax(keep, 0)
        # probability mass of slot 0 is spread over its copies
        mass0 = got[0] + got[n_fixed : n_fixed + n_slots - c].sum()
        assert math.isclose(float(mass0), float(want[0]), rel_tol=1e-5)
        assert torch.allclose(got[1:n_fixed], want[1:n_fixed], atol=1e-6)
        assert torch.allclose(got[n_fixed + n_slots - c :], want[n_fixed:], atol=1e-6)


def test_band_bias() -> None:
    b = causal_band_bias(6, 3)
    allowed = b == 0
    # query 5 sees key 0 and keys 4, 5
    assert allowed[5].tolist() == [True, False, False, False, True, True]
    assert allowed[1].tolist() == [True, True, False, False, False, False]
    assert (causal_band_bias(4, None) == 0).tolist() == [[j <= i for j in range(4)] for i in range(4)]


def test_paper_parameter_count() -> None:
    net = HoovReference(HoovConfig.paper())
    n = count_parameters(net)
    print(f"reference paper-size parameters: {n:,} (paper 4,408,199)")
    # the prototype's architecture count; within 7 % of the paper's figure
    assert n == 4_142_921
    assert abs(n - 4_408_199) / 4_408_199 < 0.07
    rmt = HoovRMT(HoovConfig.paper("rmt"))
    assert count_parameters(rmt) == n + 3 * 8 * 256


def test_config_roundtrip_and_validation() -> None:
    cfg = HoovConfig.tiny("rmt", notes={"a": 1})
    assert HoovConfig.from_dict(cfg.to_dict()) == cfg
    assert isinstance(build_network(cfg), HoovRMT)
    with pytest.raises(ValueError, match="unknown HoovConfig fields"):
        HoovConfig.from_dict({**cfg.to_dict(), "bogus": 1})
    with pytest.raises(ValueError, match="not divisible"):
        HoovConfig.tiny(d_model=15)
    with pytest.raises(ValueError, match="variant"):
        HoovConfig(variant="lstm")
    with pytest.raises(ValueError, match="window_tokens"):
        HoovConfig.tiny(window_tokens=1)


def test_config_dims_match_fusion_features() -> None:
    """The network does not import fusion; this test holds the two together."""
    from hoov_edge.fusion import features as F

    cfg = HoovConfig.paper()
    assert (cfg.x_dim, cfg.s_dim, cfg.s_len) == (F.X_DIM, F.S_DIM, F.S_LEN)
    assert cfg.feature_layout == F.FEATURE_LAYOUT_VERSION
