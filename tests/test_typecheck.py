"""The type-check ratchet: CI runs mypy on the package (.ci/run); this keeps the escape hatches from growing.

The modules whose errors mypy still ignores (pyproject.toml), the ``# type: ignore`` comments and the
``Any`` annotations may only go down; lower the numbers here when you remove some.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

PKG = Path(__file__).resolve().parent.parent / "hoov_edge"
MAX_IGNORED_MODULES = 11
MAX_TYPE_IGNORES = 42
MAX_ANY = 176


def _sources() -> list[Path]:
    return sorted(PKG.rglob("*.py"))


def test_ignored_modules_do_not_grow() -> None:
    cfg = tomllib.loads((PKG.parent / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["mypy"]
    ignored = [m for o in cfg.get("overrides", []) if o.get("ignore_errors") for m in o["module"]]
    assert len(ignored) <= MAX_IGNORED_MODULES, ignored
    for m in ignored:  # every name is a real module (a typo would silently ignore nothing)
        assert (PKG.parent / (m.replace(".", "/") + ".py")).is_file(), m


def test_type_ignores_and_any_do_not_grow() -> None:
    ignores = sum(len(re.findall(r"# type: ignore", p.read_text(encoding="utf-8"))) for p in _sources())
    anys = sum(len(re.findall(r"\bAny\b", p.read_text(encoding="utf-8"))) for p in _sources())
    assert ignores <= MAX_TYPE_IGNORES, f"{ignores} '# type: ignore' comments (at most {MAX_TYPE_IGNORES})"
    assert anys <= MAX_ANY, f"{anys} uses of Any (at most {MAX_ANY})"
