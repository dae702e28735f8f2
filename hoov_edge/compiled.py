"""Optional compiled extensions and when they are used.

An extension (``setup.py`` builds each where a C compiler is found) replaces some Python code with the
same results. It is handed out only if it was built, ``HOOV_EDGE_NATIVE`` is not ``0``, and it passes its
self-check against the Python code on first use (once per process); otherwise the Python code runs and
:meth:`CompiledExtension.status` says why. Used by ``hoov_edge.fusion.native`` (the per-sample fusion
kernels) and ``hoov_edge.transport.codec`` (the serial decoder). Standard library only.
"""

from __future__ import annotations

import importlib
import os
from collections.abc import Callable
from types import ModuleType


class CompiledExtension:
    """One optional extension module: ``module()`` is it or None, ``status()`` one line saying which and
    why. ``self_check(module)`` returns '' when the module agrees with the Python code, else what
    differs; an exception from it counts as a failure (a broken build must not take the runtime down)."""

    def __init__(self, name: str, self_check: Callable[[ModuleType], str], in_use: str) -> None:
        self.name = name
        self._self_check = self_check
        self._in_use = in_use
        self._checked = False
        self._module: ModuleType | None = None
        self._reason = "not checked yet"

    def module(self) -> ModuleType | None:
        if not self._checked:
            self._checked = True  # (a use from inside the self-check gets None, not a second check)
            self._module, self._reason = self._load()
        return self._module

    def status(self) -> str:
        self.module()
        return self._reason

    def _load(self) -> tuple[ModuleType | None, str]:
        if os.environ.get("HOOV_EDGE_NATIVE", "1").strip() == "0":
            return None, "disabled by HOOV_EDGE_NATIVE=0"
        try:
            mod = importlib.import_module(self.name)
        except ImportError as exc:
            return None, f"not built ({exc})"
        try:
            bad = self._self_check(mod)
        except Exception as exc:
            return None, f"self-check raised {type(exc).__name__}: {exc}"
        if bad:
            return None, f"self-check failed: {bad}"
        return mod, self._in_use
