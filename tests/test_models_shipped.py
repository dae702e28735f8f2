"""The shipped checkpoints in hoov_edge/models/: they load, are the paper's size, fit the size budget, and on
a small fixed simulated set of held-out users (generated here from a fixed seed the training never used)
they meet error thresholds relative to the baselines that a broken model does not (checked below with the
reference's heads re-initialised).

Thresholds: mean position error on this set relative to the hold-last and the kinematic baselines' must be
< 0.70 / 0.90 for both networks (the shipped ones score 0.528 / 0.815, reference, and 0.538 / 0.831, RMT,
with FUSION_VERSION 4).
A reference with re-initialised heads (a random residual on its prior) must fail both bounds (asserted; it
scores 0.758 / 1.217). The networks' own prior alone (residual zeroed) scores 0.734 / 0.943, so the bounds
also fail a network that adds nothing to its prior."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from hoov_edge.data.dataset import build_windows, sim_sources, source_split
from hoov_edge.evaluate.baselines import HoldLast, Kinematic
from hoov_edge.evaluate.metrics import summarize, token_errors
from hoov_edge.evaluate.runner import TorchPredictor, predict_all
from hoov_edge.model import count_parameters
from hoov_edge.model.checkpoint import load_checkpoint

torch.set_num_threads(1)

MODELS = Path(__file__).resolve().parent.parent / "hoov_edge" / "models"
SHIPPED = {"reference": MODELS / "hoov-reference.safetensors", "rmt": MODELS / "hoov-rmt.safetensors"}
MAX_BYTES = 20 * 1024 * 1024
RATIO = {"reference": 0.70, "rmt": 0.70}  # mean position error / the hold-last baseline's, upper bounds
KIN_RATIO = {"reference": 0.90, "rmt": 0.90}  # ... / the kinematic baseline's, upper bounds


@pytest.fixture(scope="module")
def heldout():  # type: ignore[no-untyped-def]
    """Three 30 s sessions of test-split bodies from run seed 7 (training used run seed 1)."""
    cands = sim_sources(80, seed=7, sessions_per_body=1, duration=30.0)
    srcs = [s for s in cands if source_split(s) == "test"][:3]
    assert len(srcs) == 3
    ws = build_windows(srcs, ["full"])
    assert len(ws) >= 5, ws.stats
    return ws


@pytest.mark.parametrize("variant", ["reference", "rmt"])
def test_shipped_checkpoint(variant: str, heldout) -> None:  # type: ignore[no-untyped-def]
    path = SHIPPED[variant]
    assert path.is_file(), f"{path} is missing"
    assert path.stat().st_size < MAX_BYTES
    net, meta = load_checkpoint(path)
    cfg = net.cfg
    assert meta["variant"] == variant == cfg.variant
    assert (cfg.d_model, cfg.ff, cfg.n_heads, cfg.n_layers) == (256, 2048, 8, 2)
    assert count_parameters(net) > 4_000_000
    assert meta["provenance"]["steps"] > 0 and meta["provenance"]["train_seconds"] > 0
    if variant == "rmt":
        assert meta["provenance"].get("init_from")  # fine-tuned from a reference checkpoint
    model = summarize(token_errors(heldout, predict_all(TorchPredictor(net), heldout)))
    hold = summarize(token_errors(heldout, predict_all(HoldLast(), heldout)))
    kin = summarize(token_errors(heldout, predict_all(Kinematic(), heldout)))
    assert np.isfinite(model["pos_mean_cm"])
    assert model["pos_mean_cm"] < RATIO[variant] * hold["pos_mean_cm"], (
        model["pos_mean_cm"],
        hold["pos_mean_cm"],
    )
    assert model["pos_mean_cm"] < KIN_RATIO[variant] * kin["pos_mean_cm"], (
        model["pos_mean_cm"],
        kin["pos_mean_cm"],
    )


def test_thresholds_catch_a_broken_model(heldout) -> None:  # type: ignore[no-untyped-def]
    net, _ = load_checkpoint(SHIPPED["reference"])
    torch.manual_seed(0)
    with torch.no_grad():
        for head in (net.pos_head, net.rot_head):
            for m in head.modules():
                if isinstance(m, torch.nn.Linear):
                    m.reset_parameters()
    model = summarize(token_errors(heldout, predict_all(TorchPredictor(net), heldout)))
    hold = summarize(token_errors(heldout, predict_all(HoldLast(), heldout)))
    kin = summarize(token_errors(heldout, predict_all(Kinematic(), heldout)))
    assert model["pos_mean_cm"] > max(RATIO.values()) * hold["pos_mean_cm"]
    assert model["pos_mean_cm"] > max(KIN_RATIO.values()) * kin["pos_mean_cm"]
