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
from collections.abc import Callable
from typing import Protocol, overload

import numpy as np

from hoov_edge._types import F64, Lane, Mask

# the library functions each mode binds, typed at the lane signatures used here (checked against their
# stubs: numpy's overloads and ufuncs, the builtins' protocols)
_Unary = Callable[[Lane], Lane]


class _Abs(Protocol):
    @overload
    def __call__(self, a: float, /) -> float: ...
    @overload
    def __call__(self, a: F64, /) -> F64: ...


_sqrt: _Unary = math.sqrt
_abs: _Abs = abs
_np_where: Callable[[Mask, Lane, Lane], Lane] = np.where
_np_sqrt: _Unary = np.sqrt
_np_abs: _Abs = np.abs
_np_land: Callable[[Mask, Mask], Mask] = np.logical_and
_np_lor: Callable[[Mask, Mask], Mask] = np.logical_or
_np_lnot: Callable[[Mask], Mask] = np.logical_not
_np_isfinite: Callable[[Lane], Mask] = np.isfinite


class Ops:
    """Primitive operations of one evaluation mode.

    Values are lanes (:data:`~hoov_edge._types.Lane`: a float on the scalar path, a float64 array on the
    vector path) and conditions :data:`~hoov_edge._types.Mask`; parameters are positional-only, as in the
    numpy functions the vector mode binds directly."""

    vector: bool = False

    @staticmethod
    def where(c: Mask, a: Lane, b: Lane, /) -> Lane:
        return a if c else b

    sqrt = staticmethod(_sqrt)

    @staticmethod
    def maximum(a: Lane, b: Lane, /) -> Lane:
        return a if a >= b else b

    @staticmethod
    def minimum(a: Lane, b: Lane, /) -> Lane:
        return a if a <= b else b

    absolute = staticmethod(_abs)

    @staticmethod
    def land(a: Mask, b: Mask, /) -> Mask:
        return a and b

    @staticmethod
    def lor(a: Mask, b: Mask, /) -> Mask:
        return a or b

    @staticmethod
    def lnot(a: Mask, /) -> Mask:
        return not a

    @staticmethod
    def isfinite(a: Lane, /) -> Mask:
        return math.isfinite(a)

    @staticmethod
    def any(a: Mask, /) -> bool:
        return bool(a)

    @staticmethod
    def selt(c: Mask, a: tuple[Lane, ...], b: tuple[Lane, ...], /) -> tuple[Lane, ...]:
        """Select whole tuples (elementwise for arrays)."""
        return a if c else b


class _VectorOps(Ops):
    vector = True
    where = staticmethod(_np_where)
    sqrt = staticmethod(_np_sqrt)

    @staticmethod
    def maximum(a: Lane, b: Lane, /) -> Lane:
        # same selection rule as the scalar form (a >= b -> a), also for NaN-free equal values
        return np.where(a >= b, a, b)

    @staticmethod
    def minimum(a: Lane, b: Lane, /) -> Lane:
        return np.where(a <= b, a, b)

    absolute = staticmethod(_np_abs)
    land = staticmethod(_np_land)
    lor = staticmethod(_np_lor)
    lnot = staticmethod(_np_lnot)
    isfinite = staticmethod(_np_isfinite)

    @staticmethod
    def any(a: Mask, /) -> bool:
        return bool(np.any(a))

    @staticmethod
    def selt(c: Mask, a: tuple[Lane, ...], b: tuple[Lane, ...], /) -> tuple[Lane, ...]:
        return tuple(np.where(c, x, y) for x, y in zip(a, b, strict=True))


SCALAR = Ops()
VECTOR = _VectorOps()
