"""Target profiles: every shipped profile loads from the one profiles folder inside the package (found
through importlib.resources; a ``./export/`` folder in the current directory changes nothing), and unknown
keys / wrong types / unknown targets or precisions / impossible settings give one clear ProfileError naming
the problem."""

from __future__ import annotations

import os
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
REQUIRED = {"cpu-fp32", "cpu-int8", "qnn-htp", "fp16", "nnapi", "coreml-onnx", "litert", "coreml"}


def test_shipped_profiles_load_from_the_one_package_folder() -> None:
    pkg = available_profiles()
    assert REQUIRED <= set(pkg)
    for name, path in pkg.items():
        prof = load_profile(path)
        assert prof.name == name
        assert prof.graphs and "step" in prof.graphs
    # one home: no second copy of the profiles anywhere in the repository
    copies = [p for p in REPO.rglob("cpu-int8.toml") if ".git" not in p.parts and "build" not in p.parts]
    assert copies == [Path(str(PACKAGE_PROFILES)) / "cpu-int8.toml"]


def test_current_directory_does_not_override_the_package(tmp_path: Path) -> None:
    (tmp_path / "export").mkdir()
    (tmp_path / "export" / "cpu-int8.toml").write_text('name = "evil"\nprecision = "fp32"\n')
    (tmp_path / "export" / "mine.toml").write_text('name = "mine"\nprecision = "fp32"\n')
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        assert resolve_profile("cpu-int8").name == "cpu-int8"
        assert "mine" not in available_profiles()
        with pytest.raises(ProfileError, match="unknown target profile 'mine'"):
            resolve_profile("mine")
        assert resolve_profile("export/mine.toml").name == "mine"  # an explicit path is fine
    finally:
        os.chdir(cwd)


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
    qdq = resolve_profile("cpu-qdq").quantization
    assert (qdq.calibration_method, qdq.calibration_percentile) == ("percentile", 99.99)
    assert qnn.quantization.calibration_method == "minmax"  # the default
    # the default LiteRT export passes on the shipped checkpoints; full INT8 is its own, opt-in profile
    assert resolve_profile("litert").litert.precisions == ("fp32", "int8-dynamic")
    full = resolve_profile("litert-int8")
    assert full.target == "litert" and "int8" in full.litert.precisions and full.litert.calibration_steps > 0
    assert "int16x8" in full.litert.precisions
    # the integer LiteRT build that passes on the shipped reference, without full INT8 failing the export
    a16 = resolve_profile("litert-int16x8")
    assert a16.litert.precisions == ("fp32", "int16x8") and a16.litert.calibration_trials == 5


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
        (lambda d: d.update(precision="int4"), "unknown precision 'int4' (known precisions: fp32, fp16"),
        (lambda d: d.update(target="hexagon-v99"), "unknown target 'hexagon-v99' (known targets: cpu, gpu"),
        (lambda d: d.update(network={"variant": "lstm"}), "network.variant"),
        (lambda d: d["export"].update(mobile=True), "export.mobile needs"),
        (lambda d: d.update(target="nnapi"), "needs export.mobile = true"),
        (lambda d: d.update(mobile={"require": ["webgpu"]}), "mobile.require: unknown EPs ['webgpu']"),
        (lambda d: d.update(litert={"precisions": ["int4"]}), "litert.precisions: unknown precisions"),
        (lambda d: d.update(target="coreml"), "target 'coreml' writes an fp16 ML Program"),
        (lambda d: d.update(qnn={"context_binary": True}), "qnn.context_binary needs qnn.check"),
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
        (lambda d: d.update(quantization={"calibration_method": "entropy"}), "calibration_method must be in"),
        (lambda d: d.update(quantization={"calibration_percentile": 50.0}), "calibration_percentile must be"),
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
    with pytest.raises(ProfileError, match="unknown target profile 'gpu-int3'"):
        resolve_profile("gpu-int3")


def test_every_calibrated_litert_build_gets_the_calibration_sessions() -> None:
    """The simulated calibration sessions are built for QDQ and for every calibrated LiteRT build: an
    int16x8-only profile needs them as much as a full-INT8 one (BROAD has no head motion)."""
    from hoov_edge.export.report import needs_calibration

    def litert(precisions: list[str]) -> bool:
        d = tomllib.loads((PACKAGE_PROFILES / "litert.toml").read_text())
        d["litert"]["precisions"] = precisions
        return needs_calibration(parse_profile(d))

    assert not litert(["fp32", "int8-dynamic"])
    assert litert(["fp32", "int16x8"]) and litert(["int8"])
    assert needs_calibration(resolve_profile("cpu-qdq"))
    assert not needs_calibration(resolve_profile("cpu-int8"))


def test_accuracy_changes_are_judged_by_their_size() -> None:
    """A quantised build more than the limit *better* than PyTorch deviates as much as one that is worse:
    every accuracy-change check (ONNX, LiteRT simulated and real) fails it, either sign."""
    from hoov_edge.export.report import evaluate_thresholds

    p = resolve_profile("litert")
    lim = p.thresholds.mean_pos_delta_cm or 0.5

    def failed(delta: float) -> set[str]:
        rep = {
            "graphs": {},
            "accuracy": {"mean_pos_delta_cm": delta},
            "litert": {"precisions": {"int8": {"mean_pos_delta_cm": delta, "mean_pos_delta_cm_real": delta}}},
        }
        checks = [c for c in evaluate_thresholds(rep, p) if "change" in c["name"]]
        assert len(checks) == 3
        return {c["name"] for c in checks if not c["passed"]}

    assert failed(0.5 * lim) == failed(-0.5 * lim) == set()
    assert len(failed(1.2 * lim)) == len(failed(-1.2 * lim)) == 3


def test_the_quantiser_quiet_block_restores_the_root_logger() -> None:
    """The export's quiet block silences the quantisers' logging for its duration only: it used to leave
    the root logger at ERROR, hiding every later warning of the process (e.g. the runtime's)."""
    import logging

    from hoov_edge.export.quantize import _quiet

    root = logging.getLogger()
    before = root.level
    try:
        root.setLevel(logging.INFO)
        with _quiet():
            assert root.level == logging.ERROR
        assert root.level == logging.INFO
    finally:
        root.setLevel(before)
