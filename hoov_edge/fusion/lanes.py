"""Two evaluation modes for the per-sample fusion kernels.

Every stateful kernel in ``hoov_edge.fusion`` (EKF, mount estimator, pinch score, spline evaluation) is
written once against an ``Ops`` object. ``SCALAR`` evaluates it on Python floats (one stream, the cheap
streaming path: no numpy call overhead); ``VECTOR`` evaluates the same expressions on numpy arrays (a batch
of B independent streams advancing one sample per call, or N samples of a stateless kernel). Only
``+ - * /``, comparisons, a correctly rounded sqrt and selections are used, so both modes give
bit-identical results (tests assert it).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


class Ops:
    """Primitive operations of one evaluation mode."""

    vector: bool = False

    @staticmethod
    def where(c: Any, a: Any, b: Any) -> Any:
        return a if c else b

    sqrt = staticmethod(math.sqrt)

    @staticmethod
    def maximum(a: Any, b: Any) -> Any:
        return a if a >= b else b

    @staticmethod
    def minimum(a: Any, b: Any) -> Any:
        return a if a <= b else b

    absolute = staticmethod(abs)

    @staticmethod
    def land(a: Any, b: Any) -> Any:
        return a and b

    @staticmethod
    def lor(a: Any, b: Any) -> Any:
        return a or b

    @staticmethod
    def lnot(a: Any) -> Any:
        return not a

    @staticmethod
    def isfinite(a: Any) -> Any:
        return math.isfinite(a)

    @staticmethod
    def any(a: Any) -> bool:
        return bool(a)

    @staticmethod
    def selt(c: Any, a: tuple, b: tuple) -> tuple:
        """Select whole tuples (elementwise for arrays)."""
        return a if c else b


class _VectorOps(Ops):
    vector = True
    where = staticmethod(np.where)
    sqrt = staticmethod(np.sqrt)

    @staticmethod
    def maximum(a: Any, b: Any) -> Any:
        # same selection rule as the scalar form (a >= b -> a), also for NaN-free equal values
        return np.where(a >= b, a, b)

    @staticmethod
    def minimum(a: Any, b: Any) -> Any:
        return np.where(a <= b, a, b)

    absolute = staticmethod(np.abs)
    land = staticmethod(np.logical_and)
    lor = staticmethod(np.logical_or)
    lnot = staticmethod(np.logical_not)
    isfinite = staticmethod(np.isfinite)

    @staticmethod
    def any(a: Any) -> bool:
        return bool(np.any(a))

    @staticmethod
    def selt(c: Any, a: tuple, b: tuple) -> tuple:
        return tuple(np.where(c, x, y) for x, y in zip(a, b, strict=True))


SCALAR = Ops()
VECTOR = _VectorOps()
