"""``hoov-edge bench model`` prints the per-update table (tiny config, short durations)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pytest
import torch

from hoov_edge.bench import cli

torch.set_num_threads(1)


def _run(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(prog="hoov-edge")
    cli.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(argv)
    return args.func(args)


def test_bench_model_tiny(capsys: pytest.CaptureFixture[str]) -> None:
    rc = _run(["bench", "model", "--tiny", "--seconds", "0.2", "0.6", "--repeats", "1", "--steps", "3"])
    out = capsys.readouterr().out
    assert rc == 0
    rows = [ln for ln in out.splitlines() if ln.startswith("| 0.")]
    assert len(rows) == 2
    assert rows[0].startswith("| 0.2 s | 11 |") and rows[1].startswith("| 0.6 s | 32 |")
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert float(cells[2]) > 0 and float(cells[3].split()[0]) > 0 and float(cells[4].split()[0]) > 0
    assert torch.get_num_threads() == 1


def test_bench_model_rejects_bad_args(capsys: pytest.CaptureFixture[str]) -> None:
    assert _run(["bench", "model", "--tiny", "--seconds", "-1"]) == 2
    assert _run(["bench", "model", "--tiny", "--window", "1", "--seconds", "0.1"]) == 2
    assert "window_tokens" in capsys.readouterr().out


def test_bench_export_side_by_side_times_the_floors_and_the_full_graph_per_round(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """``bench export --floors --side-by-side``: the attention floor and the full graph at each full mark
    are timed in the same rounds as the steps, and their ratios printed."""
    out_json = tmp_path / "b.json"
    argv = ["bench", "export", "--tiny", "--targets", "cpu-int8", "--marks", "0.1,0.5", "--full-marks", "0.5"]
    rc = _run([*argv, "--floors", "--side-by-side", "2", "--json", str(out_json)])
    out = capsys.readouterr().out
    assert rc == 0
    r = json.loads(out_json.read_text())
    ms = r["side_by_side"]["ms"]
    assert {"cpu-int8", "floor_int8", "floor_int8+attn", "full@0.5s"} <= set(ms)
    assert all(len(v) == 2 and min(v) > 0 for v in ms.values())
    assert r["floors"]["caches"] == 2 and r["floors"]["attention_ms"] > 0
    for pair in ("cpu-int8 / floor_int8:", "cpu-int8 / floor_int8+attn:", "full@0.5s / cpu-int8:"):
        assert pair in out
