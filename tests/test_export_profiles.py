"""Target profiles: every shipped profile loads, the package copies equal the top-level export/ ones, and
unknown keys / wrong types / impossible settings give one clear ProfileError naming the problem."""

from __future__ import annotations

from pathlib import Path

import pytest
import tomllib

from hoov_edge.export.profiles import (
    PACKAGE_PROFILES,
    ProfileError,
    available_profiles,
    load_profile,
    parse_profile,
    resolve_profile,
)

REPO = Path(__file__).resolve().parent.parent
REQUIRED = {"cpu-fp32", "cpu-int8", "qnn-htp", "fp16"}


def test_shipped_profiles_load_and_match_top_level_copies() -> None:
    pkg = {p.stem: p for p in PACKAGE_PROFILES.glob("*.toml")}
    top = {p.stem: p for p in (REPO / "export").glob("*.toml")}
    assert REQUIRED <= set(pkg)
    assert set(pkg) == set(top), (
        "export/*.toml and hoov_edge/export/profiles/*.toml must list the same targets"
    )
    for name, path in pkg.items():
        assert path.read_bytes() == top[name].read_bytes(), f"{name}: the two copies differ"
        prof = load_profile(path)
        assert prof.name == name
        assert prof.graphs and "step" in prof.graphs


def test_profile_contents_follow_the_brief() -> None:
    qnn = resolve_profile("qnn-htp")
    assert qnn.precision == "qdq" and qnn.quantization.scheme == "qnn"
    assert (qnn.quantization.activation, qnn.quantization.weight) == ("u16", "u8")
    assert qnn.export.cache == "fifo" and qnn.qnn.check and qnn.opset <= 21
    assert qnn.precision_tag == "qdq-u16"
    assert resolve_profile("cpu-int8").precision_tag == "int8-dynamic"
    assert resolve_profile("fp16").thresholds.mean_pos_delta_cm == pytest.approx(0.1)
    assert resolve_profile("cpu-fp32").converted_graphs() == ()
    assert "cpu-qdq" in available_profiles()


def test_resolve_by_path(tmp_path: Path) -> None:
    src = (PACKAGE_PROFILES / "cpu-int8.toml").read_text()
    p = tmp_path / "mine.toml"
    p.write_text(src.replace('name = "cpu-int8"', 'name = "mine"'))
    assert resolve_profile(str(p)).name == "mine"


def _base() -> dict:
    return tomllib.loads((PACKAGE_PROFILES / "cpu-int8.toml").read_text())


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (lambda d: d.update(colour="red"), "unknown top-level keys ['colour']"),
        (lambda d: d["thresholds"].update(mean_pos_cm=0.5), "unknown keys in [thresholds]: ['mean_pos_cm']"),
        (lambda d: d.update(precision="int4"), "precision 'int4'"),
        (lambda d: d.update(opset=23), "opset 23 impossible"),
        (lambda d: d.update(opset=13), "opset 13 impossible"),
        (lambda d: d.update(graphs=["step"]), "needs its init graph"),
        (lambda d: d.update(graphs=["step", "init", "step"]), "graphs must be distinct"),
        (lambda d: d["export"].update(cache="lru"), "export.cache"),
        (lambda d: d["thresholds"].update(mean_pos_delta_cm=-1.0), "must be > 0"),
        (lambda d: d["thresholds"].update(mean_pos_delta_cm="small"), "must be a number"),
        (lambda d: d["export"].update(fused="yes"), "must be true/false"),
        (lambda d: d.update(evaluation={"sessions": 0}), "sessions >= 1"),
        (lambda d: d.pop("precision"), "missing required key 'precision'"),
        # QNN checks only make sense for QNN QDQ graphs with the FIFO cache
        (lambda d: d.update(qnn={"check": True}), "qnn.check needs precision = 'qdq'"),
        (
            lambda d: d.update(
                precision="qdq", quantization={"scheme": "qnn", "activation": "s8", "weight": "u8"}
            ),
            "unsigned",
        ),
        (
            lambda d: d.update(
                precision="qdq",
                quantization={"scheme": "qnn", "activation": "u16", "weight": "u8"},
                qnn={"check": True},
            ),
            "export.cache = 'fifo'",
        ),
        (lambda d: d.update(precision="qdq", quantization={"calibration_steps": 0}), "calibration_steps"),
        (lambda d: d.update(precision="qdq", quantization={"graphs": ["init", "step"]}), "step graph only"),
        (lambda d: d.update(quantization={"output_range": [0.1, 2.0]}), "output_range"),
    ],
)
def test_bad_profiles_raise_clear_errors(edit, needle: str) -> None:
    d = _base()
    edit(d)
    with pytest.raises(ProfileError) as ei:
        parse_profile(d, "test.toml")
    assert needle in str(ei.value)
    assert "test.toml" in str(ei.value)


def test_missing_and_broken_files(tmp_path: Path) -> None:
    with pytest.raises(ProfileError, match="no such profile file"):
        load_profile(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("name = 'x\nprecision = ")
    with pytest.raises(ProfileError, match="not valid TOML"):
        load_profile(bad)
    with pytest.raises(ProfileError, match="unknown target 'gpu-int3'"):
        resolve_profile("gpu-int3")
