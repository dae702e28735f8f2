"""Shared type aliases for annotations (no runtime behaviour).

``F64`` is the float64 array every numeric kernel works on; ``Lane`` is a value of the scalar/vector
lanes in :mod:`hoov_edge.fusion.lanes` (a Python float on the scalar path, a float64 array on the vector
path) and ``Mask`` the matching condition; ``JSONValue`` a decoded JSON document.
"""

from __future__ import annotations

from typing import TypeAlias

import numpy as np
import numpy.typing as npt

F64: TypeAlias = npt.NDArray[np.float64]
F32: TypeAlias = npt.NDArray[np.float32]
I64: TypeAlias = npt.NDArray[np.int64]
BoolArray: TypeAlias = npt.NDArray[np.bool_]

Lane: TypeAlias = float | F64
Mask: TypeAlias = bool | BoolArray

JSONScalar: TypeAlias = str | int | float | bool | None
JSONValue: TypeAlias = JSONScalar | list["JSONValue"] | dict[str, "JSONValue"]
JSONDict: TypeAlias = dict[str, JSONValue]
