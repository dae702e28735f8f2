"""Training loop (tiny config, a few steps): loss decreases, determinism, resume, DDP world size 1 (gloo),
RMT from a reference with distillation, normalisation from the data, bad input."""

from __future__ import annotations

import os
import socket
from pathlib import Path

import numpy as np
import pytest
import torch
from helpers import split_windows

from hoov_edge.data.dataset import WindowSet
from hoov_edge.model.checkpoint import CheckpointError, load_checkpoint, read_checkpoint_meta
from hoov_edge.model.train import (
    TrainConfig,
    epoch_batches,
    make_batch,
    pose_l1,
    train,
    trainstate_path,
)

torch.set_num_threads(1)


@pytest.fixture(scope="module")
def data() -> tuple[WindowSet, WindowSet]:
    return split_windows((21, 22))


def _cfg(**kw) -> TrainConfig:  # type: ignore[no-untyped-def]
    base = dict(
        model="tiny", steps=8, lr=3e-3, warmup_steps=2, batch_tokens=256, max_tokens=32, progress=False,
        val_every_steps=4, threads=1,
    )  # fmt: skip
    base.update(kw)
    return TrainConfig(**base)  # type: ignore[arg-type]


def _weights(path: Path) -> dict[str, torch.Tensor]:
    net, _ = load_checkpoint(path)
    return {k: v.clone() for k, v in net.state_dict().items()}


def _loss(net, ws: WindowSet) -> float:  # type: ignore[no-untyped-def]
    x, s, y, m = make_batch(ws, np.arange(len(ws)), 32)
    with torch.no_grad():
        return float(pose_l1(net.eval()(x, s), y, m, 1.0)[0])


def test_loss_decreases_and_checkpoint_is_complete(data, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    tr, va = data
    out = tmp_path / "a.safetensors"
    r0 = train(_cfg(steps=1, lr=1e-9), tr, va, tmp_path / "z.safetensors")
    before = _loss(r0.net, tr)
    r = train(_cfg(steps=40), tr, va, out)
    after = _loss(r.net, tr)
    assert after < 0.8 * before, (before, after)
    meta = read_checkpoint_meta(out)
    prov = meta["provenance"]
    assert prov["steps"] == 40 and prov["final"] and prov["train_windows"] == len(tr)
    assert prov["history"][-1]["val_pos_cm"] > 0 and "hardware" in prov
    # normalisation statistics from the training windows, stored in the network buffers
    np.testing.assert_allclose(meta["normalisation"]["x_mean"], tr.x.mean(0), rtol=1e-4, atol=1e-5)
    assert trainstate_path(out).is_file()


def test_same_seed_same_weights_and_resume(data, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    tr, va = data
    a, b, c = (tmp_path / f"{n}.safetensors" for n in "abc")
    train(_cfg(steps=6), tr, va, a)
    train(_cfg(steps=6), tr, va, b)
    wa, wb = _weights(a), _weights(b)
    assert all(torch.equal(wa[k], wb[k]) for k in wa)
    train(_cfg(steps=6, seed=1), tr, va, c)
    assert not all(torch.equal(wa[k], _weights(c)[k]) for k in wa)
    # 3 steps, then resume to 6: the same weights as 6 straight
    d = tmp_path / "d.safetensors"
    train(_cfg(steps=6), tr, va, d, pause_after=3)
    assert read_checkpoint_meta(d)["provenance"]["steps"] == 3
    assert not read_checkpoint_meta(d)["provenance"]["final"]
    train(_cfg(steps=6), tr, va, d, resume=True)
    wd = _weights(d)
    for k in wa:
        torch.testing.assert_close(wd[k], wa[k], rtol=0, atol=0)
    assert read_checkpoint_meta(d)["provenance"]["steps"] == 6


def test_batches_are_a_pure_function_of_seed_and_epoch() -> None:
    k = np.array([5, 40, 12, 3, 90, 33, 7, 64] * 5)
    a = epoch_batches(k, 3, 0, 128, 64, 8, 4)
    b = epoch_batches(k, 3, 0, 128, 64, 8, 4)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert sorted(np.concatenate(a).tolist()) == list(range(len(k)))
    for bt in a:
        assert len(bt) <= 8 and len(bt) * min(64, int(k[bt].max())) <= max(128, min(64, int(k[bt].max())))
    c = epoch_batches(k, 3, 1, 128, 64, 8, 4)
    assert not all(np.array_equal(x, y) for x, y in zip(a, c, strict=False))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_ddp_world_size_one_gloo(data, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:  # type: ignore[no-untyped-def]
    import torch.distributed as dist

    tr, va = data
    single = tmp_path / "single.safetensors"
    train(_cfg(steps=4), tr, va, single)
    for k, v in {"WORLD_SIZE": "1", "RANK": "0", "LOCAL_RANK": "0", "MASTER_ADDR": "127.0.0.1"}.items():
        monkeypatch.setenv(k, v)
    monkeypatch.setenv("MASTER_PORT", str(_free_port()))
    ddp = tmp_path / "ddp.safetensors"
    train(_cfg(steps=4), tr, va, ddp, ddp=True)
    assert not dist.is_initialized()  # the loop tears down the group it created
    ws, wd = _weights(single), _weights(ddp)
    for k in ws:
        torch.testing.assert_close(wd[k], ws[k], rtol=1e-5, atol=1e-6)


def test_rmt_from_reference_with_distillation(data, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    tr, va = data
    ref = tmp_path / "ref.safetensors"
    train(_cfg(steps=4), tr, va, ref)
    rmt = tmp_path / "rmt.safetensors"
    r = train(_cfg(steps=4, variant="rmt", detach_every=2), tr, va, rmt, init_from=str(ref), distill=str(ref))
    meta = read_checkpoint_meta(rmt)
    assert meta["variant"] == "rmt" and meta["provenance"]["distill_from"] == str(ref)
    assert meta["provenance"]["init_from_sha256"] == read_checkpoint_meta(ref)["weights_sha256"]
    assert meta["normalisation"] == read_checkpoint_meta(ref)["normalisation"]
    assert r.steps == 4
    # the RMT's sizes can be set when it is made from a reference (tiny preset: segment 4, memory 2) ...
    big = tmp_path / "rmt_big.safetensors"
    train(_cfg(steps=2, variant="rmt", rmt_segment=6, rmt_memory=3), tr, va, big, init_from=str(ref))
    cfg = read_checkpoint_meta(big)["config"]
    assert (cfg["rmt_segment"], cfg["rmt_memory"]) == (6, 3)
    assert read_checkpoint_meta(rmt)["config"]["rmt_segment"] == 4
    # ... but an RMT checkpoint keeps its own (its memory weights have that shape)
    with pytest.raises(CheckpointError, match="keeps its sizes"):
        x = tmp_path / "x.safetensors"
        train(_cfg(steps=1, variant="rmt", rmt_segment=8), tr, va, x, init_from=str(big))
    with pytest.raises(ValueError, match="rmt_segment needs variant rmt"):
        train(_cfg(steps=1, rmt_segment=8), tr, va, tmp_path / "y.safetensors")


def test_bad_input(data, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    tr, va = data
    with pytest.raises(ValueError, match="no training windows"):
        train(_cfg(), WindowSet.empty(), va, tmp_path / "e.safetensors")
    with pytest.raises(ValueError, match="exactly one"):
        train(_cfg(minutes=1.0), tr, va, tmp_path / "e.safetensors")
    with pytest.raises(FileNotFoundError):
        train(_cfg(), tr, va, tmp_path / "missing.safetensors", resume=True)
    bad = tmp_path / "bad.safetensors"
    bad.write_bytes(b"not a checkpoint at all")
    with pytest.raises(CheckpointError):
        train(_cfg(), tr, va, tmp_path / "o.safetensors", init_from=str(bad))
    ok = tmp_path / "ok.safetensors"
    train(_cfg(steps=2), tr, va, ok)
    trainstate_path(ok).write_bytes(b"garbage")
    with pytest.raises(CheckpointError, match="training state"):
        train(_cfg(steps=4), tr, va, ok, resume=True)
    with pytest.raises(CheckpointError, match="cannot initialise"):
        train(
            _cfg(steps=2, variant="reference"),
            tr,
            va,
            tmp_path / "p.safetensors",
            init_from=str(_rmt(tmp_path, tr, va, ok)),
        )
    assert os.path.exists(ok)


def _rmt(tmp_path: Path, tr: WindowSet, va: WindowSet, ref: Path) -> Path:
    p = tmp_path / "r.safetensors"
    # the reference's training state is damaged above; init from its weights only
    train(_cfg(steps=1, variant="rmt"), tr, va, p, init_from=str(ref))
    return p


def test_ema_ships_the_weight_average_and_resumes(data, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    tr, va = data
    z = tmp_path / "z.safetensors"
    train(_cfg(steps=1, lr=1e-9), tr, va, z)
    w0 = _weights(z)
    one, two, avg = (tmp_path / f"{n}.safetensors" for n in ("one", "two", "avg"))
    train(_cfg(steps=2), tr, va, one, init_from=str(z), pause_after=1)  # raw weights after step 1 of 2
    train(_cfg(steps=2), tr, va, two, init_from=str(z))
    r = train(_cfg(steps=2, ema=0.5), tr, va, avg, init_from=str(z))
    w1, w2, wa = _weights(one), _weights(two), _weights(avg)
    d1, d2 = 2 / 11, min(0.5, 3 / 12)  # the ramped decay at steps 1 and 2
    for k in w0:
        if not w0[k].is_floating_point() or torch.equal(w0[k], w2[k]):
            continue  # buffers (normalisation) are copied, not averaged
        want = d2 * (d1 * w0[k] + (1 - d1) * w1[k]) + (1 - d2) * w2[k]
        torch.testing.assert_close(wa[k], want, rtol=1e-5, atol=1e-7)
    assert not all(torch.equal(wa[k], w2[k]) for k in w2)
    # the average is what train() returns and validates; the raw weights follow the same trajectory
    assert all(torch.equal(r.net.state_dict()[k].cpu(), wa[k]) for k in wa)
    raw = torch.load(trainstate_path(avg), weights_only=True)["raw_weights"]
    assert all(torch.equal(raw[k], w2[k]) for k in w2)
    # pause after step 1, resume: the same average as the straight run
    p = tmp_path / "p.safetensors"
    train(_cfg(steps=2, ema=0.5), tr, va, p, init_from=str(z), pause_after=1)
    train(_cfg(steps=2, ema=0.5), tr, va, p, resume=True)
    wp = _weights(p)
    for k in wa:
        torch.testing.assert_close(wp[k], wa[k], rtol=0, atol=0)
    with pytest.raises(CheckpointError, match="trained with ema"):
        train(_cfg(steps=3), tr, va, p, resume=True)
    with pytest.raises(CheckpointError, match="not trained with ema"):
        train(_cfg(steps=3, ema=0.5), tr, va, two, resume=True)
    with pytest.raises(ValueError, match="ema must be"):
        train(_cfg(ema=1.0), tr, va, tmp_path / "e.safetensors")


def test_progress_bar_runs_with_the_train_extra(data, tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    """``hoov-edge train`` shows a progress bar by default; its package (tqdm) is part of the train extra,
    so the default run works on a ``pip install -e .[train]`` (it once failed with ModuleNotFoundError)."""
    tr, va = data
    res = train(_cfg(steps=2, progress=True), tr, va, tmp_path / "p.safetensors")
    assert res.steps == 2
    assert "step" in capsys.readouterr().err  # the bar's own line on stderr
