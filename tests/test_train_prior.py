"""Training with the kinematic prior: converting an initial network (starts exactly at the prior, residual
statistics), --init-from + --kinematic-prior + --keep-best end to end (tiny config, a few steps)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from helpers import split_windows

from hoov_edge import geometry as g
from hoov_edge.data.dataset import STEP, WindowSet
from hoov_edge.model.checkpoint import load_checkpoint, read_checkpoint_meta
from hoov_edge.model.train import TrainConfig, enable_kinematic_prior, make_batch, residual_stats, train

torch.set_num_threads(1)


@pytest.fixture(scope="module")
def data() -> tuple[WindowSet, WindowSet]:
    return split_windows((31, 32))


def _numpy_prior(ws: WindowSet, w: int, forearm: float) -> np.ndarray:
    xs = ws.x[ws.x_off[w] : ws.x_off[w + 1]].astype(np.float64)
    s = ws.s[w].astype(np.float64)
    arm = np.array([0.0, forearm, 0.0])
    elbow = s[-1, 0:3] + g.sixd_to_matrix(s[-1, 3:9]) @ arm
    rot = xs[STEP - 1 :: STEP, 15:21]
    return np.concatenate([elbow - g.sixd_to_matrix(rot) @ arm, rot], axis=1)


def _cfg(**kw) -> TrainConfig:  # type: ignore[no-untyped-def]
    base = dict(
        model="tiny", steps=4, lr=3e-3, warmup_steps=2, batch_tokens=256, max_tokens=32, progress=False,
        val_every_steps=2, threads=1,
    )  # fmt: skip
    base.update(kw)
    return TrainConfig(**base)  # type: ignore[arg-type]


def test_residual_stats_and_conversion_start_at_the_prior(data, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    tr, _ = data
    res = train(_cfg(steps=2), tr, None, tmp_path / "plain.safetensors")
    src = res.net
    net, info = enable_kinematic_prior(src, tr, 0.27)
    assert net.cfg.kinematic_prior and net.cfg.forearm_m == 0.27 and "kinematic_prior" in info
    # the residual statistics, recomputed by hand
    priors = [_numpy_prior(tr, w, 0.27) for w in range(len(tr))]
    r = np.concatenate([tr.y[tr.y_off[w] : tr.y_off[w + 1]] - priors[w] for w in range(len(tr))])
    ym, ys = residual_stats(net, tr)
    assert np.abs(ym - r.mean(0)).max() < 1e-5 and np.abs(ys - r.std(0)).max() < 1e-5
    assert np.allclose(net.y_mean.numpy(), ym) and np.allclose(net.y_std.numpy(), ys)
    # the converted network outputs exactly the prior; the source network did not
    x, s, _, mask = make_batch(tr, np.arange(len(tr)), 10_000)
    with torch.no_grad():
        out, before = net.eval()(x, s).numpy(), src.eval()(x, s).numpy()
    for w in range(len(tr)):
        k = int(mask[w].sum())
        assert np.abs(out[w, :k] - priors[w]).max() < 1e-4
    assert np.abs(before[0, :5] - priors[0][:5]).max() > 1e-3
    # everything but the last head layers and y statistics is the source's
    same = {k for k in src.state_dict() if "linears.2" not in k and not k.startswith("y_")}
    for k in same:
        assert torch.equal(src.state_dict()[k], net.state_dict()[k]), k


def test_train_init_from_with_prior_keeps_best(data, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    tr, va = data
    base = tmp_path / "base.safetensors"
    train(_cfg(steps=2), tr, va, base)
    out = tmp_path / "prior.safetensors"
    res = train(_cfg(kinematic_prior=True, keep_best=True), tr, va, out, init_from=str(base))
    meta = read_checkpoint_meta(out)
    assert meta["config"]["kinematic_prior"] is True
    hist = meta["provenance"]["history"]
    assert hist[0]["step"] == 0 and "val_pos_cm" in hist[0]  # the initial (= prior) network is scored
    best = out.with_name("prior.best.safetensors")
    assert best.is_file()
    bnet, bmeta = load_checkpoint(best)
    vals = [h["val_pos_cm"] for h in hist if "val_pos_cm" in h]
    best_step = min((h for h in hist if "val_pos_cm" in h), key=lambda h: h["val_pos_cm"])["step"]
    assert bmeta["provenance"]["steps"] == best_step and bnet.cfg.kinematic_prior
    assert res.steps == 4 and len(vals) >= 3
    # an RMT from the prior reference carries the prior
    rmt = train(_cfg(variant="rmt", steps=2), tr, va, tmp_path / "rmt.safetensors", init_from=str(best))
    assert rmt.net.cfg.kinematic_prior
