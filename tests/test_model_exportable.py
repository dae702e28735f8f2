"""The step functions trace with torch.export at static shapes (no data-dependent Python branching) and
the traced program gives the eager results; the traced graph holds no control-flow operators."""

from __future__ import annotations

import pytest
import torch

from hoov_edge.model import HoovConfig, build_network

torch.set_num_threads(1)


class _Step(torch.nn.Module):
    def __init__(self, net: torch.nn.Module) -> None:
        super().__init__()
        self.net = net
        self.names = list(net.state_spec())

    def forward(self, x: torch.Tensor, *states: torch.Tensor) -> tuple[torch.Tensor, ...]:
        pose, new = self.net.step(x, dict(zip(self.names, states, strict=True)))
        return (pose, *[new[n] for n in self.names])


@pytest.mark.parametrize("prior", [False, True])
@pytest.mark.parametrize("variant", ["reference", "rmt"])
def test_step_traces_and_matches_eager(variant: str, prior: bool) -> None:
    torch.manual_seed(0)
    net = build_network(HoovConfig.tiny(variant, kinematic_prior=prior)).eval()
    wrap = _Step(net).eval()
    g = torch.Generator().manual_seed(1)
    s = torch.randn(1, 5, 18, generator=g)
    xs = torch.randn(1, 8 * 11, 21, generator=g)
    with torch.no_grad():
        st = net.init_state(s)
        args = (xs[:, :8], *[st[n] for n in wrap.names])
        ep = torch.export.export(wrap, args, strict=False)
    targets = {str(n.target) for n in ep.graph.nodes if n.op == "call_function"}
    assert not any(("cond" in t) or ("while_loop" in t) or ("nonzero" in t) for t in targets), targets
    mod = ep.module()
    with torch.no_grad():
        state_e = dict(st)
        flat = [st[n] for n in wrap.names]
        for i in range(11):  # runs across RMT segment boundaries and past the reference window
            x8 = xs[:, 8 * i : 8 * i + 8]
            pose_e, state_e = net.step(x8, state_e)
            out = mod(x8, *flat)
            flat = list(out[1:])
            assert torch.allclose(out[0], pose_e, atol=1e-6)
        for n, t in zip(wrap.names, flat, strict=True):
            assert t.dtype == state_e[n].dtype and torch.allclose(t.float(), state_e[n].float(), atol=1e-6), n
