"""``hoov_edge.compiled.CompiledExtension``: the one gate both compiled extensions pass through (the
fusion kernels and the serial decoder)."""

from __future__ import annotations

from types import ModuleType

import pytest

from hoov_edge.compiled import CompiledExtension


def test_a_module_that_passes_its_self_check_is_used_once_checked(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("HOOV_EDGE_NATIVE", raising=False)
    seen: list[ModuleType] = []

    def check(mod: ModuleType) -> str:
        seen.append(mod)
        assert ext.module() is None  # a use from inside the check gets None, not a second check
        return ""

    ext = CompiledExtension("json", check, "in use")
    assert ext.status() == "in use"
    mod = ext.module()
    assert mod is not None and mod.__name__ == "json" and ext.module() is mod
    assert [m.__name__ for m in seen] == ["json"]  # checked once per process


@pytest.mark.parametrize(
    ("name", "check", "want"),
    [
        (
            "hoov_edge._no_such_extension",
            lambda m: "",
            "not built (No module named 'hoov_edge._no_such_extension')",
        ),
        ("json", lambda m: "X row differs", "self-check failed: X row differs"),
        ("json", lambda m: 1 / 0, "self-check raised ZeroDivisionError: division by zero"),
    ],
)
def test_the_python_code_runs_and_status_says_why(monkeypatch: pytest.MonkeyPatch, name, check, want) -> None:  # type: ignore[no-untyped-def]
    monkeypatch.delenv("HOOV_EDGE_NATIVE", raising=False)
    ext = CompiledExtension(name, check, "in use")
    assert ext.module() is None and ext.status() == want


def test_hoov_edge_native_0_turns_it_off_before_the_import(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HOOV_EDGE_NATIVE", " 0 ")
    calls: list[ModuleType] = []
    ext = CompiledExtension("json", lambda m: calls.append(m) or "", "in use")  # type: ignore[func-returns-value]
    assert ext.module() is None and ext.status() == "disabled by HOOV_EDGE_NATIVE=0" and not calls
