"""The kinematic prior inside both networks (``HoovConfig.kinematic_prior``): geometry, streaming, training
conversion and backward compatibility of checkpoints without it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from helpers import rewrite_checkpoint

from hoov_edge import geometry as g
from hoov_edge.evaluate.baselines import Kinematic
from hoov_edge.fusion import features as F
from hoov_edge.model import HoovConfig, HoovReference, HoovRMT, build_network, rmt_from_reference
from hoov_edge.model.checkpoint import load_checkpoint, save_checkpoint
from hoov_edge.model.layers import (
    S_WRIST_POS,
    S_WRIST_ROT,
    X_WRIST_ROT,
    kinematic_elbow,
    sixd_to_matrix_torch,
)

torch.set_num_threads(1)
ATOL = 1e-5


def _rot6(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    return g.quat_to_6d(q / np.linalg.norm(q, axis=-1, keepdims=True))


def _inputs(n_tok: int, seed: int, same_rot: bool = False) -> tuple[torch.Tensor, torch.Tensor]:
    """Random raw features whose rotation columns are real (scaled, non-orthogonal) 6D vectors."""
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(1, 8 * n_tok, 21)) * 2.0
    s = rng.normal(size=(1, 5, 18)) * 0.3
    x[0, :, X_WRIST_ROT] = _rot6(rng, 8 * n_tok) * 1.3 + rng.normal(size=(8 * n_tok, 6)) * 0.05
    s[0, :, S_WRIST_ROT] = _rot6(rng, 5)
    if same_rot:
        s[0, -1, S_WRIST_ROT] = x[0, 0, X_WRIST_ROT]
    return torch.tensor(x, dtype=torch.float32), torch.tensor(s, dtype=torch.float32)


def _stats(net: torch.nn.Module, seed: int) -> torch.nn.Module:
    gen = torch.Generator().manual_seed(seed)
    net.set_normalisation(
        x_mean=torch.randn(21, generator=gen),
        x_std=torch.rand(21, generator=gen) * 3 + 0.5,
        s_mean=torch.randn(18, generator=gen),
        s_std=torch.rand(18, generator=gen) + 0.5,
        y_mean=torch.randn(9, generator=gen) * 0.1,
        y_std=torch.rand(9, generator=gen) * 0.1 + 0.05,
    )
    return net.eval()


def _zero_residual(net: torch.nn.Module) -> None:
    """Zero the last layer of both heads and y_mean: the residual is exactly 0."""
    with torch.no_grad():
        for head in (net.pos_head, net.rot_head):
            head.linears[-1].weight.zero_()
            head.linears[-1].bias.zero_()
        net.y_mean.zero_()


def _stream(net: torch.nn.Module, x: torch.Tensor, s: torch.Tensor) -> torch.Tensor:
    state = net.init_state(s)
    net.check_state(state)
    outs = []
    for i in range(x.shape[1] // 8):
        pose, state = net.step(x[:, 8 * i : 8 * i + 8], state)
        net.check_state(state)
        outs.append(pose)
    return torch.stack(outs, dim=1)


def test_feature_columns_match_fusion_layout() -> None:
    assert X_WRIST_ROT == F.X_SLICES["wrist_rot"]
    assert S_WRIST_POS == F.S_SLICES["wrist_pos"]
    assert S_WRIST_ROT == F.S_SLICES["wrist_rot"]


def test_sixd_torch_matches_geometry() -> None:
    rng = np.random.default_rng(0)
    d6 = rng.normal(size=(50, 6))
    d6[0] = [1e-3, 0, 0, 0, 2e-3, 0]  # tiny but valid
    ours = sixd_to_matrix_torch(torch.tensor(d6)).numpy()
    assert np.abs(ours - g.sixd_to_matrix(d6)).max() < 1e-12
    # orthonormal with det +1
    eye = np.einsum("nij,nik->njk", ours, ours)
    assert np.abs(eye - np.eye(3)).max() < 1e-9
    assert np.abs(np.linalg.det(ours) - 1).max() < 1e-9


def test_config_defaults_off_and_validates() -> None:
    cfg = HoovConfig.paper()
    assert cfg.kinematic_prior is False and cfg.forearm_m == 0.26
    old = cfg.to_dict()
    del old["kinematic_prior"], old["forearm_m"]  # a config written before the flag existed
    assert HoovConfig.from_dict(old) == cfg
    with pytest.raises(ValueError, match="forearm_m"):
        HoovConfig.tiny(kinematic_prior=True, forearm_m=2.0)
    assert "elbow" not in HoovReference(HoovConfig.tiny()).state_spec()
    assert "elbow" not in HoovRMT(HoovConfig.tiny("rmt")).state_spec()


@pytest.mark.parametrize("variant", ["reference", "rmt"])
@torch.no_grad()
def test_zero_residual_gives_the_prior_and_the_kinematic_baseline(variant: str) -> None:
    torch.manual_seed(1)
    net = _stats(build_network(HoovConfig.tiny(variant, kinematic_prior=True, forearm_m=0.3)), 2)
    _zero_residual(net)
    x, s = _inputs(9, 3, same_rot=True)
    out = net(x, s)[0].double().numpy()
    # the prior, written out with the numpy geometry
    arm = np.array([0.0, 0.3, 0.0])
    xs, ss = x[0].double().numpy(), s[0].double().numpy()
    elbow = ss[-1, 0:3] + g.sixd_to_matrix(ss[-1, 3:9]) @ arm
    rot = xs[7::8, 15:21]
    want = np.concatenate([elbow - g.sixd_to_matrix(rot) @ arm, rot], axis=1)
    assert np.abs(out - want).max() < 1e-5
    # = the Kinematic baseline when S's last wrist rotation is X[0]'s EKF rotation
    assert np.abs(out - Kinematic(forearm=0.3)(xs, ss)).max() < 1e-5
    # and the streaming step gives the same
    assert (_stream(net, x, s)[0].double() - torch.from_numpy(want)).abs().max() < 1e-5
    # with S's rotation different from X[0]'s the prior's elbow is S's, not the baseline's
    x2, s2 = _inputs(9, 3, same_rot=False)
    assert np.abs(net(x2, s2)[0].numpy() - Kinematic(forearm=0.3)(x2[0].numpy(), s2[0].numpy())).max() > 1e-2


@torch.no_grad()
def test_residual_is_added_to_the_prior() -> None:
    torch.manual_seed(4)
    cfg = HoovConfig.tiny(kinematic_prior=True)
    net = _stats(HoovReference(cfg), 5)
    plain = HoovReference(cfg.replace(kinematic_prior=False))
    plain.load_state_dict(net.state_dict())
    plain.eval()
    x, s = _inputs(7, 6)
    prior = net.prior(x, kinematic_elbow(s, cfg.forearm_m))
    assert (net(x, s) - (plain(x, s) + prior)).abs().max() < ATOL
    assert (net(x, s) - plain(x, s)).abs().max() > 1e-2


@torch.no_grad()
def test_reference_step_equals_full_with_prior() -> None:
    torch.manual_seed(7)
    cfg = HoovConfig.tiny(window_tokens=6, pe_rows=40, kinematic_prior=True)
    net = _stats(HoovReference(cfg), 8)
    x, s = _inputs(20, 9)
    assert net.state_spec()["elbow"] == ((1, 3), torch.float32)
    full = net(x, s, window_tokens=cfg.window_tokens)
    assert (_stream(net, x, s) - full).abs().max() < ATOL
    st = net.init_state(s)
    assert (st["elbow"] - kinematic_elbow(s, cfg.forearm_m)).abs().max() == 0


@torch.no_grad()
def test_rmt_step_equals_full_with_prior() -> None:
    torch.manual_seed(10)
    ref = _stats(HoovReference(HoovConfig.tiny(kinematic_prior=True, rmt_segment=4)), 11)
    net = rmt_from_reference(ref).eval()
    assert net.cfg.kinematic_prior and "elbow" in net.state_spec()
    x, s = _inputs(11, 12)  # two full segments and a partial one
    assert (_stream(net, x, s) - net(x, s)).abs().max() < ATOL


@pytest.mark.parametrize("variant", ["reference", "rmt"])
@torch.no_grad()
def test_old_checkpoint_loads_unchanged(tmp_path: Path, variant: str) -> None:
    """A checkpoint whose config has no kinematic_prior field (as the ones written before it) loads into a
    network without the prior and gives the same outputs and state as the network that wrote it."""
    torch.manual_seed(13)
    net = _stats(build_network(HoovConfig.tiny(variant)), 14)
    path = tmp_path / "new.safetensors"
    save_checkpoint(path, net, provenance={}, scores={})
    old = tmp_path / "old.safetensors"
    drop = ("kinematic_prior", "forearm_m")
    rewrite_checkpoint(
        path,
        old,
        meta_fn=lambda m: {**m, "config": {k: v for k, v in m["config"].items() if k not in drop}},
    )
    loaded, _ = load_checkpoint(old)
    assert loaded.cfg.kinematic_prior is False
    assert set(loaded.state_spec()) == set(net.state_spec())
    x, s = _inputs(6, 15)
    assert torch.equal(loaded(x, s), net(x, s))
    assert torch.equal(_stream(loaded, x, s), _stream(net, x, s))


@torch.no_grad()
def test_prior_checkpoint_round_trip(tmp_path: Path) -> None:
    net = _stats(HoovReference(HoovConfig.tiny(kinematic_prior=True, forearm_m=0.28)), 16)
    path = tmp_path / "p.safetensors"
    save_checkpoint(path, net, provenance={}, scores={})
    loaded, meta = load_checkpoint(path)
    assert meta["config"]["kinematic_prior"] is True and loaded.cfg.forearm_m == 0.28
    x, s = _inputs(5, 17)
    assert torch.equal(loaded(x, s), net(x, s))
