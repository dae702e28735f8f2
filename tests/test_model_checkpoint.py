"""Checkpoint format: round trip and one clear CheckpointError for each kind of bad file."""

from __future__ import annotations

import struct
from pathlib import Path

import pytest
import torch
from helpers import rewrite_checkpoint
from safetensors.torch import save_file

from hoov_edge.model import HoovConfig, HoovReference, HoovRMT
from hoov_edge.model.checkpoint import (
    FORMAT_VERSION,
    CheckpointError,
    load_checkpoint,
    read_checkpoint_meta,
    save_checkpoint,
    weights_sha256,
)

torch.set_num_threads(1)
PROV = {"dataset": "unit-test", "epochs": 0, "seed": 3}
SCORES = {"wrist_mae_cm": 12.5}


def _net(variant: str = "reference") -> torch.nn.Module:
    torch.manual_seed(0)
    cls = HoovReference if variant == "reference" else HoovRMT
    net = cls(HoovConfig.tiny(variant)).eval()
    net.set_normalisation(x_mean=torch.arange(21.0), x_std=torch.full((21,), 2.0), y_mean=torch.ones(9))
    return net


@pytest.mark.parametrize("variant", ["reference", "rmt"])
def test_roundtrip(tmp_path: Path, variant: str) -> None:
    net = _net(variant)
    p = tmp_path / "a.safetensors"
    header = save_checkpoint(p, net, provenance=PROV, scores=SCORES)
    net2, meta = load_checkpoint(p)
    assert type(net2) is type(net) and not net2.training
    assert meta["format_version"] == FORMAT_VERSION
    assert meta["variant"] == variant and meta["config"] == net.cfg.to_dict()
    assert meta["provenance"] == PROV and meta["scores"] == SCORES
    assert meta["sample_rate"] == 427.0 and meta["feature_layout"] == 1 and meta["step_samples"] == 8
    assert meta["normalisation"]["x_mean"] == [float(i) for i in range(21)]
    assert meta["weights_sha256"] == header["weights_sha256"] == weights_sha256(net.state_dict())
    assert read_checkpoint_meta(p) == meta
    x = torch.randn(1, 32, 21)
    s = torch.randn(1, 5, 18)
    with torch.no_grad():
        assert torch.equal(net(x, s), net2(x, s))
        st, st2 = net.init_state(s), net2.init_state(s)
        assert torch.equal(net.step(x[:, :8], st)[0], net2.step(x[:, :8], st2)[0])


def _saved(tmp_path: Path) -> Path:
    p = tmp_path / "good.safetensors"
    save_checkpoint(p, _net(), provenance=PROV, scores=SCORES)
    return p


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(CheckpointError, match="no such checkpoint"):
        load_checkpoint(tmp_path / "nope.safetensors")


def test_truncated_file(tmp_path: Path) -> None:
    p = _saved(tmp_path)
    data = p.read_bytes()
    bad = tmp_path / "trunc.safetensors"
    bad.write_bytes(data[: len(data) - 100])
    with pytest.raises(CheckpointError, match="truncated"):
        load_checkpoint(bad)
    tiny = tmp_path / "tiny.safetensors"
    tiny.write_bytes(data[:5])
    with pytest.raises(CheckpointError, match="not a safetensors file"):
        load_checkpoint(tiny)


def test_flipped_weight_bytes(tmp_path: Path) -> None:
    p = _saved(tmp_path)
    data = bytearray(p.read_bytes())
    data[-7] ^= 0x40  # inside the last tensor's data
    bad = tmp_path / "flip.safetensors"
    bad.write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match="sha256 mismatch"):
        load_checkpoint(bad)


def test_wrong_kind_of_file(tmp_path: Path) -> None:
    txt = tmp_path / "notes.safetensors"
    txt.write_text("hello, this is not a checkpoint at all\n" * 10)
    with pytest.raises(CheckpointError, match="not a safetensors file"):
        load_checkpoint(txt)
    # a pickle (torch.save) must be refused without ever being unpickled
    marker = tmp_path / "pwned"

    class Evil:
        def __reduce__(self):
            return (marker.write_text, ("executed",))

    pt = tmp_path / "model.pt"
    torch.save({"evil": Evil(), "w": torch.zeros(3)}, pt)
    with pytest.raises(CheckpointError, match="not a safetensors file"):
        load_checkpoint(pt)
    assert not marker.exists()
    # a plain safetensors file without our header
    plain = tmp_path / "plain.safetensors"
    save_file({"w": torch.zeros(3)}, str(plain))
    with pytest.raises(CheckpointError, match="not a hoov-edge checkpoint"):
        load_checkpoint(plain)


def test_corrupt_header_json(tmp_path: Path) -> None:
    p = _saved(tmp_path)
    data = p.read_bytes()
    (n,) = struct.unpack("<Q", data[:8])
    header = bytearray(data[8 : 8 + n])
    header[n // 2] = ord("{")  # break the JSON somewhere in the middle
    bad = tmp_path / "json.safetensors"
    bad.write_bytes(data[:8] + bytes(header) + data[8 + n :])
    with pytest.raises(CheckpointError, match=r"JSON|corrupt"):
        load_checkpoint(bad)


def test_other_format_version(tmp_path: Path) -> None:
    p = _saved(tmp_path)
    bad = tmp_path / "v2.safetensors"
    rewrite_checkpoint(p, bad, meta_fn=lambda m: {**m, "format_version": 2})
    with pytest.raises(CheckpointError, match="format version 2 is not supported"):
        load_checkpoint(bad)


def test_invalid_config(tmp_path: Path) -> None:
    p = _saved(tmp_path)
    bad = tmp_path / "cfg.safetensors"
    rewrite_checkpoint(p, bad, meta_fn=lambda m: {**m, "config": {**m["config"], "n_heads": 5}})
    with pytest.raises(CheckpointError, match="config in the header is invalid"):
        load_checkpoint(bad)


def test_missing_extra_misshaped_tensors(tmp_path: Path) -> None:
    p = _saved(tmp_path)

    def drop(t):
        t = dict(t)
        del t["embed.weight"]
        return t

    cases = {
        "missing": (drop, r"missing \['embed.weight'\]"),
        "extra": (lambda t: {**t, "bogus.weight": torch.zeros(2)}, r"extra \['bogus.weight'\]"),
        "shape": (lambda t: {**t, "embed.bias": torch.zeros(7)}, r"tensor 'embed.bias' is \(7,\)"),
        "dtype": (lambda t: {**t, "embed.bias": t["embed.bias"].double()}, "float64"),
    }
    for name, (fn, msg) in cases.items():
        bad = tmp_path / f"{name}.safetensors"
        rewrite_checkpoint(p, bad, tensors_fn=fn)
        with pytest.raises(CheckpointError, match=msg):
            load_checkpoint(bad)


def test_altered_weights_with_stale_hash(tmp_path: Path) -> None:
    p = _saved(tmp_path)
    bad = tmp_path / "alt.safetensors"
    rewrite_checkpoint(p, bad, tensors_fn=lambda t: {**t, "embed.bias": t["embed.bias"] + 1.0})
    with pytest.raises(CheckpointError, match="sha256 mismatch"):
        load_checkpoint(bad)


def test_header_normalisation_must_match(tmp_path: Path) -> None:
    p = _saved(tmp_path)
    bad = tmp_path / "norm.safetensors"

    def edit(m):
        m["normalisation"]["x_std"][0] = 99.0
        return m

    rewrite_checkpoint(p, bad, meta_fn=edit)
    with pytest.raises(CheckpointError, match="normalisation 'x_std'"):
        load_checkpoint(bad)


def test_save_rejects_bad_metadata(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="JSON"):
        save_checkpoint(tmp_path / "x.safetensors", _net(), provenance={"when": object()}, scores={})
    with pytest.raises(ValueError, match="JSON"):
        save_checkpoint(tmp_path / "x.safetensors", _net(), provenance={}, scores={"mae": float("nan")})
    assert not (tmp_path / "x.safetensors").exists()
