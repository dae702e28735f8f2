"""Streaming equivalence of the step functions (reference and RMT) with their full forwards."""

from __future__ import annotations

import pytest
import torch

from hoov_edge.model import HoovConfig, HoovReference, HoovRMT, rmt_from_reference

torch.set_num_threads(1)
ATOL = 1e-5


def _stream(net: torch.nn.Module, x: torch.Tensor, s: torch.Tensor) -> tuple[torch.Tensor, dict]:
    state = net.init_state(s)
    spec = net.state_spec()
    net.check_state(state)
    outs = []
    for i in range(x.shape[1] // 8):
        pose, state = net.step(x[:, 8 * i : 8 * i + 8], state)
        assert pose.shape == (1, 9)
        assert set(state) == set(spec)
        net.check_state(state)
        outs.append(pose)
    return torch.stack(outs, dim=1), state


def _inputs(n_tok: int, seed: int) -> tuple[torch.Tensor, torch.Tensor]:
    g = torch.Generator().manual_seed(seed)
    x = torch.randn(1, 8 * n_tok, 21, generator=g) * 3.0 + 1.0
    s = torch.randn(1, 5, 18, generator=g) * 2.0
    return x, s


def _with_stats(net: torch.nn.Module, seed: int) -> torch.nn.Module:
    g = torch.Generator().manual_seed(seed)
    net.set_normalisation(
        x_mean=torch.randn(21, generator=g),
        x_std=torch.rand(21, generator=g) * 3 + 0.5,
        s_mean=torch.randn(18, generator=g),
        s_std=torch.rand(18, generator=g) + 0.5,
        y_mean=torch.randn(9, generator=g),
        y_std=torch.rand(9, generator=g) + 0.1,
    )
    return net.eval()


@torch.no_grad()
def test_reference_step_equals_full_within_window() -> None:
    torch.manual_seed(0)
    cfg = HoovConfig.tiny(window_tokens=12)
    net = _with_stats(HoovReference(cfg), 1)
    x, s = _inputs(cfg.window_tokens - 1, 2)
    full = net(x, s)
    stream, state = _stream(net, x, s)
    assert full.shape == (1, cfg.window_tokens - 1, 9)
    assert (stream - full).abs().max() < ATOL
    assert int(state["t"]) == cfg.window_tokens - 1


@torch.no_grad()
def test_reference_step_beyond_window_equals_banded_full() -> None:
    torch.manual_seed(3)
    cfg = HoovConfig.tiny(window_tokens=6, pe_rows=40)  # 50 tokens also runs past the position table
    net = _with_stats(HoovReference(cfg), 4)
    x, s = _inputs(50, 5)
    banded = net(x, s, window_tokens=cfg.window_tokens)
    full = net(x, s)
    stream, _ = _stream(net, x, s)
    assert (stream - banded).abs().max() < ATOL
    # identical while the window holds everything, different after (the window really drops tokens)
    n_in = cfg.window_tokens - 1
    assert (stream[:, :n_in] - full[:, :n_in]).abs().max() < ATOL
    assert (stream[:, n_in:] - full[:, n_in:]).abs().max() > 1e-3


@torch.no_grad()
def test_reference_step_does_not_mutate_state() -> None:
    net = HoovReference(HoovConfig.tiny()).eval()
    x, s = _inputs(3, 6)
    st0 = net.init_state(s)
    copy = {k: v.clone() for k, v in st0.items()}
    _, st1 = net.step(x[:, :8], st0)
    for k in st0:
        assert torch.equal(st0[k], copy[k]), k
    assert not torch.equal(st1["k0"], st0["k0"])


@torch.no_grad()
def test_normalisation_lives_in_the_network() -> None:
    """A net with stats on raw features == the same weights without stats on normalised features."""
    torch.manual_seed(7)
    cfg = HoovConfig.tiny()
    a = _with_stats(HoovReference(cfg), 8)
    b = HoovReference(cfg).eval()
    b.load_state_dict({k: v for k, v in a.state_dict().items()})
    b.set_normalisation(
        x_mean=torch.zeros(21),
        x_std=torch.ones(21),
        s_mean=torch.zeros(18),
        s_std=torch.ones(18),
        y_mean=torch.zeros(9),
        y_std=torch.ones(9),
    )
    x, s = _inputs(5, 9)
    ya = a(x, s)
    yb = b((x - a.x_mean) / a.x_std, (s - a.s_mean) / a.s_std) * a.y_std + a.y_mean
    assert (ya - yb).abs().max() < ATOL
    assert (ya - b(x, s)).abs().max() > 1e-3
    with pytest.raises(ValueError, match="x_std"):
        a.set_normalisation(x_std=torch.zeros(21))
    with pytest.raises(ValueError, match="expected"):
        a.set_normalisation(y_mean=torch.zeros(3))


def test_bad_inputs_raise() -> None:
    net = HoovReference(HoovConfig.tiny()).eval()
    x, s = _inputs(2, 0)
    with pytest.raises(ValueError, match="multiple of 8"):
        net(x[:, :12], s)
    with pytest.raises(ValueError, match=r"x must be"):
        net(x[..., :20], s)
    with pytest.raises(ValueError, match=r"s must be"):
        net(x, s[:, :4])
    bad = x.clone()
    bad[0, 3, 2] = float("nan")
    with pytest.raises(ValueError, match="NaN"):
        net(bad, s)
    with pytest.raises(ValueError, match=r"s must be"):
        net.init_state(torch.zeros(2, 5, 18))
    st = net.init_state(s)
    st["k0"] = st["k0"][:, :, :3]
    with pytest.raises(ValueError, match="state k0"):
        net.check_state(st)


@torch.no_grad()
def test_rmt_step_equals_segment_forward() -> None:
    torch.manual_seed(10)
    cfg = HoovConfig.tiny("rmt", rmt_segment=4, rmt_memory=3)
    net = _with_stats(HoovRMT(cfg), 11)
    n_tok = 3 * cfg.rmt_segment + 2  # 3 full segments and a partial one
    x, s = _inputs(n_tok, 12)
    full = net(x, s)
    stream, state = _stream(net, x, s)
    assert full.shape == (1, n_tok, 9)
    assert (stream - full).abs().max() < ATOL
    assert int(state["p"]) == 2 and int(state["t"]) == n_tok
    # at a segment boundary the carried memory equals the segment-wise forward's memory
    n_b = 3 * cfg.rmt_segment
    _, mem = net(x[:, : 8 * n_b], s, return_memory=True)
    _, st_b = _stream(net, x[:, : 8 * n_b], s)
    assert (st_b["mem"] - mem).abs().max() < ATOL
    assert int(st_b["p"]) == 0


@torch.no_grad()
def test_rmt_split_step_equals_step() -> None:
    """step_token every step + segment_end only when p reaches L (the two-graph host loop) == step."""
    torch.manual_seed(40)
    cfg = HoovConfig.tiny("rmt", rmt_segment=4, rmt_memory=3)
    net = _with_stats(HoovRMT(cfg), 41)
    n_tok = 3 * cfg.rmt_segment + 3
    x, s = _inputs(n_tok, 42)
    full = net(x, s)
    a = net.init_state(s)
    b = net.init_state(s)
    boundaries = 0
    for i in range(n_tok):
        x8 = x[:, 8 * i : 8 * i + 8]
        pa, a = net.step(x8, a)
        pb, b = net.step_token(x8, b)
        assert int(b["p"]) == (i % cfg.rmt_segment) + 1  # counts up to L, never wraps by itself
        if int(b["p"]) == cfg.rmt_segment:
            b = net.segment_end(b)
            boundaries += 1
        assert (pa - pb).abs().max() < ATOL
        assert (pb - full[:, i]).abs().max() < ATOL
        assert list(a) == list(b)
        for k in a:
            assert torch.allclose(a[k].float(), b[k].float(), atol=ATOL), k
    assert boundaries == 3


@torch.no_grad()
def test_rmt_memory_carries_information_across_segments() -> None:
    """Outputs in segment 3 depend on inputs from segment 1 (only through the memory)."""
    torch.manual_seed(13)
    cfg = HoovConfig.tiny("rmt", rmt_segment=4, rmt_memory=2)
    net = HoovRMT(cfg).eval()
    x, s = _inputs(12, 14)
    x2 = x.clone()
    x2[:, :32] += 2.0  # change only segment 1 (tokens 0..3)
    y, y2 = net(x, s), net(x2, s)
    assert (y[:, 8:] - y2[:, 8:]).abs().max() > 1e-4
    # the first segment's memory depends on S (the RNN token)
    assert (net(x, s + 1.0)[:, 8:] - y[:, 8:]).abs().max() > 1e-4


def test_rmt_detach_every_truncates_bptt() -> None:
    torch.manual_seed(15)
    cfg = HoovConfig.tiny("rmt", rmt_segment=4, rmt_memory=2)
    net = HoovRMT(cfg).train()
    x, s = _inputs(8, 16)  # 2 segments
    # loss on the second segment only
    net(x, s)[:, 4:].abs().sum().backward()
    assert net.mem_init.grad is not None and net.mem_init.grad.abs().max() > 0
    net.zero_grad(set_to_none=True)
    net(x, s, detach_every=1)[:, 4:].abs().sum().backward()
    g = net.mem_init.grad
    assert g is None or g.abs().max() == 0
    with pytest.raises(ValueError, match="detach_every"):
        net(x, s, detach_every=0)


@torch.no_grad()
def test_rmt_state_is_constant_size() -> None:
    cfg = HoovConfig.tiny("rmt")
    net = HoovRMT(cfg).eval()
    x, s = _inputs(30, 17)
    state = net.init_state(s)
    sizes = {k: tuple(v.shape) for k, v in state.items()}
    for i in range(30):
        _, state = net.step(x[:, 8 * i : 8 * i + 8], state)
        assert {k: tuple(v.shape) for k, v in state.items()} == sizes
    assert state["mem"].shape == (1, cfg.rmt_memory, cfg.d_model)
    js = net.state_spec_json()
    assert [d["name"] for d in js] == list(state)
    assert {d["name"]: d["dtype"] for d in js}["p"] == "int32"
    assert {d["name"]: tuple(d["shape"]) for d in js} == sizes


@torch.no_grad()
def test_rmt_from_reference_copies_weights() -> None:
    torch.manual_seed(18)
    ref = _with_stats(HoovReference(HoovConfig.tiny()), 19)
    rmt = rmt_from_reference(ref, HoovConfig.tiny("rmt", rmt_segment=6))
    assert rmt.cfg.variant == "rmt" and rmt.cfg.rmt_segment == 6
    rsd = ref.state_dict()
    for k, v in rmt.state_dict().items():
        if k in rsd:
            assert torch.equal(v, rsd[k]), k
    assert float(rmt.mem_init.std()) > 0
    x, s = _inputs(4, 20)
    assert (rmt(x, s) - rmt_from_reference(ref)(x, s)).abs().max() > 0  # fresh memory each time
    with pytest.raises(ValueError, match="shared sizes"):
        rmt_from_reference(ref, HoovConfig.tiny("rmt", d_model=32))


@torch.no_grad()
@pytest.mark.parametrize("variant", ["reference", "rmt"])
def test_paper_size_step_parity(variant: str) -> None:
    """The same equivalence at the paper's sizes (d 256, ff 2048, 8 heads), where float error is larger."""
    torch.manual_seed(21)
    cfg = HoovConfig.paper(variant, window_tokens=8)
    net = _with_stats(HoovReference(cfg) if variant == "reference" else HoovRMT(cfg), 22)
    n_tok = 20 if variant == "reference" else cfg.rmt_segment + 3
    x, s = _inputs(n_tok, 23)
    want = net(x, s, window_tokens=cfg.window_tokens) if variant == "reference" else net(x, s)
    stream, _ = _stream(net, x, s)
    assert (stream - want).abs().max() < ATOL


@pytest.mark.parametrize("variant", ["reference", "rmt"])
def test_every_parameter_is_trained(variant: str) -> None:
    torch.manual_seed(24)
    cfg = HoovConfig.tiny(variant, dropout=0.1)
    net = HoovReference(cfg) if variant == "reference" else HoovRMT(cfg)
    net.train()
    x, s = _inputs(10, 25)
    x = x.repeat(2, 1, 1)
    s = s.repeat(2, 1, 1)
    net(x, s).abs().mean().backward()
    no_grad = [n for n, p in net.named_parameters() if p.grad is None or p.grad.abs().max() == 0]
    assert no_grad == []
