"""The compiled per-sample kernels (``hoov_edge.fusion._ckernels``) and when they are used.

Each per-sample kernel exists twice: once as the Python reference (``ekf._step`` / ``_measure`` /
``_ori_update``, ``pinch``, ``resample``, ``features.x_row_lanes``) and once compiled (``_ckernels.c``, a
line-by-line C transcription with the same IEEE operations in the same order and no fused
multiply-add), as vqf ships its C++ core next to ``PyVQF``. The choice is explicit: ``OrientationEKF``,
``PinchDetector``, ``CausalHeadResampler`` and ``StreamingFusion`` take ``native=True`` (the compiled
form where :func:`kernels` offers it) or ``native=False`` (the Python reference); their results do not
depend on it, which ``tests/test_fusion_native.py`` checks bit for bit.

:func:`kernels` returns the module only if it was built (``pip install`` compiles it where a C compiler is
found; without one the package still installs and runs on the Python kernels), ``HOOV_EDGE_NATIVE`` is not
``0`` and its ``ABI`` matches :data:`KERNEL_ABI` (a stale in-place build is refused); :func:`status` says
which and why. This module imports none of the kernels' modules (they import it).
"""

from __future__ import annotations

from types import ModuleType
from typing import Any

from hoov_edge.compiled import CompiledExtension

KERNEL_ABI = 9  # _ckernels.c KERNEL_ABI: bumped with every change of a kernel's state or config layout


def kernels() -> ModuleType | None:
    """The compiled kernel module, or None where the Python kernels are to be used."""
    return _EXT.module()  # (_EXT: below)


def status() -> str:
    """One line: whether the compiled kernels are in use, and if not, why."""
    return _EXT.status()


class CompiledBacked:
    """Mixin of the objects whose per-sample kernel may run compiled: ``_c`` is the compiled object or
    None; ``attach(module)`` moves the current state onto it. Copies and pickles carry the Python state
    (:meth:`_python_state`) and attach again on arrival where the kernels are available there."""

    _c: Any
    _transient: tuple[str, ...] = ()  # instance attributes bound to the compiled object (not copied)

    def attach(self, mod: ModuleType) -> None:
        raise NotImplementedError

    @property
    def native(self) -> bool:
        """True while the compiled kernel does the work."""
        return self._c is not None

    def _can_attach(self, mod: ModuleType) -> bool:
        return True

    def _python_state(self) -> dict[str, Any]:
        """The attributes that hold the compiled object's state in Python form (for a copy)."""
        return {}

    def _attach_default(self, native: bool) -> None:
        self._c = None
        mod = kernels() if native else None
        if mod is not None and self._can_attach(mod):
            self.attach(mod)

    def __getstate__(self) -> dict[str, Any]:
        d = dict(self.__dict__)
        for k in self._transient:
            d.pop(k, None)
        if self._c is not None:
            d.update(self._python_state())
            d["_c"] = True
        return d

    def __setstate__(self, d: dict[str, Any]) -> None:
        self.__dict__.update(d)
        self._attach_default(self._c is True)


def _abi_check(mod: ModuleType) -> str:
    """'' if ``mod`` was built from the kernel sources of this package version, else why not. The two
    kernel forms are compared bit for bit by ``tests/test_fusion_native.py``, not at import time."""
    abi = getattr(mod, "ABI", None)
    if abi != KERNEL_ABI:
        return f"built from other sources (ABI {abi}, expected {KERNEL_ABI}); rebuild the extension"
    return ""


_EXT = CompiledExtension("hoov_edge.fusion._ckernels", _abi_check, "compiled kernels in use")
