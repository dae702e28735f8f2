"""``hoov-edge train --recipe FILE``: the shipped recipes parse into the train command's options; explicit
options override a recipe; an unknown key or a bad value is a clear error. Parsing only, no training."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pytest

from hoov_edge import models
from hoov_edge.cli import build_parser

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

RECIPES = models.root() / "recipes"
SHIPPED = ("hoov-reference", "hoov-rmt")


def _parse(*argv: str) -> argparse.Namespace:
    return build_parser().parse_args(["train", *argv])


def _train_actions() -> dict[str, argparse.Action]:
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    train = sub.choices["train"]
    return {o[2:]: a for a in train._actions for o in a.option_strings if o.startswith("--")}


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_recipe_parses_into_the_train_options(name: str, tmp_path: Path) -> None:
    path = RECIPES / f"{name}.toml"
    table = tomllib.loads(path.read_text(encoding="utf-8"))
    assert table["config"] == "paper" and table["variant"] == name.removeprefix("hoov-")
    out = str(tmp_path / "out.safetensors")
    ns = _parse("--recipe", str(path), "--windows", "W", "--out", out)
    actions = _train_actions()
    for key, value in table.items():
        act = actions[key]
        got = getattr(ns, act.dest)
        if act.metavar == "CKPT":  # relative to the recipe file
            assert Path(got).resolve() == (path.parent / value).resolve()
        else:
            assert got == value, (key, got, value)
    assert ns.windows == "W" and ns.out == out and ns.recipe == str(path)
    assert ns.func.__name__ == "_train"


def test_rmt_recipe_is_its_fine_tuning_stage() -> None:
    """The RMT recipe is its last stage: the init (the previous RMT) is given on the command line, no
    teacher, 256-token segments with 8 memory tokens, windows of 1024 tokens."""
    ns = _parse("--recipe", str(RECIPES / "hoov-rmt.toml"), "--windows", "W", "--out", "o.safetensors")
    assert ns.init_from is None and ns.distill is None and ns.variant == "rmt"
    assert (ns.rmt_segment, ns.rmt_memory, ns.max_tokens, ns.minutes, ns.steps) == (256, 8, 1024, 45.0, None)


@pytest.mark.parametrize("before", [True, False])
def test_options_given_explicitly_override_the_recipe(before: bool) -> None:
    recipe = ["--recipe", str(RECIPES / "hoov-reference.toml")]
    explicit = ["--lr", "1e-3", "--seed", "9", "--init-from", "stage3.safetensors"]
    argv = [*explicit, *recipe] if before else [*recipe, *explicit]
    ns = _parse(*argv, "--windows", "W", "--out", "o.safetensors")
    assert (ns.lr, ns.seed, ns.init_from) == (1e-3, 9, "stage3.safetensors")
    assert (ns.warmup, ns.ema, ns.kinematic_prior) == (30, 0.998, True)  # the rest from the recipe


def test_explicit_member_of_an_exclusive_group_replaces_the_recipes(tmp_path: Path) -> None:
    f = tmp_path / "r.toml"
    f.write_text('windows = "cache"\nminutes = 70\nlr = 2e-4\n')
    ns = _parse("--recipe", str(f), "--steps", "5", "--data", "sessions", "--out", "o.safetensors")
    assert (ns.steps, ns.minutes, ns.data, ns.windows, ns.lr) == (5, None, "sessions", None, 2e-4)
    ns = _parse("--recipe", str(f), "--out", "o.safetensors")
    assert (ns.minutes, ns.steps, ns.windows) == (70.0, None, str(tmp_path / "cache"))


def test_without_a_recipe_nothing_changes() -> None:
    ns = _parse("--simulate", "2", "--steps", "1", "--out", "o.safetensors")
    assert ns.recipe is None and ns.lr == 3e-4 and ns.kinematic_prior is False


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("lr = 2e-4\nlearning-rate = 1e-3\n", "unknown key 'learning-rate'"),
        ("batch_tokens = 1024\n", "unknown key 'batch_tokens'"),
        ("recipe = 'other.toml'\n", "unknown key 'recipe'"),
        ("kinematic-prior = 1\n", "kinematic-prior must be true or false"),
        ("lr = [1, 2]\n", "lr must be a string or a number"),
        ("seed = true\n", "seed must be a string or a number"),
        ("lr = \n", "not valid TOML"),
        ("lr = 'fast'\n", "invalid float value: 'fast'"),
    ],
)
def test_a_bad_recipe_is_one_clear_error(
    text: str, message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(SystemExit) as exc:
        _parse("--recipe", str(f), "--windows", "W", "--steps", "1", "--out", "o.safetensors")
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert message in err, err
    assert "Traceback" not in err


def test_a_missing_recipe_or_missing_required_options_fail(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit):
        _parse("--recipe", str(tmp_path / "nope.toml"), "--windows", "W", "--steps", "1", "--out", "o")
    assert "cannot read it" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # the shipped recipes name no data and no output
        _parse("--recipe", str(RECIPES / "hoov-rmt.toml"), "--out", "o.safetensors")
    assert "--windows" in capsys.readouterr().err
