"""Train/val/test splits keep bodies (users) apart and are stable."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest

from hoov_edge.data import SessionWriter, split_for_body, split_paths
from hoov_edge.data.splits import body_id_of


def test_split_is_a_pure_function_of_the_body_id() -> None:
    ids = [f"body-{i}" for i in range(3000)]
    a = [split_for_body(i) for i in ids]
    assert a == [split_for_body(i) for i in ids]
    c = Counter(a)
    assert abs(c["train"] / 3000 - 0.8) < 0.03 and abs(c["val"] / 3000 - 0.1) < 0.02
    assert abs(c["test"] / 3000 - 0.1) < 0.02
    # another salt gives another (but equally sized) partition
    b = [split_for_body(i, salt="other") for i in ids]
    assert a != b
    assert split_for_body("x", (1.0, 0.0, 0.0)) == "train"
    assert split_for_body("x", (0.0, 0.0, 1.0)) == "test"


def test_bad_fractions_are_rejected() -> None:
    for bad in ((0.5, 0.5), (0.9, 0.2, -0.1), (0.5, 0.2, 0.2)):
        with pytest.raises(ValueError, match="fractions"):
            split_for_body("b", bad)
    with pytest.raises(ValueError, match=r"body\.id"):
        body_id_of({"seed": 1})


def test_split_paths_groups_sessions_of_one_body_together(tmp_path: Path) -> None:
    paths = []
    for i in range(40):
        p = tmp_path / f"s{i:03d}.mcap"
        with SessionWriter(p, {"body": {"id": f"body-{i // 4}"}}):
            pass
        paths.append(p)
    groups = split_paths(paths)
    assert sum(len(v) for v in groups.values()) == 40
    where: dict[str, set[str]] = {}
    for split, ps in groups.items():
        for p in ps:
            where.setdefault(f"body-{int(p.stem[1:]) // 4}", set()).add(split)
    assert all(len(s) == 1 for s in where.values())
    assert len(groups["train"]) > 0
