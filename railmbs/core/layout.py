"""Declared row layouts: the slots of a packed parameter row or record, named once.

Kernels index packed float/int rows by integer constants; a :class:`Layout` declares the fields
of such a row once, in order, with their sizes (and units in their descriptions), and derives
the slot indices, the width and the Python-side packing from that one declaration::

    HEAD = Layout("contact header", [("side", 1, "+1 right, -1 left"), ("place", 13, "...")])
    H_SIDE, H_PLACE = HEAD.side, HEAD.place          # module constants for the kernels
    row = HEAD.pack(side=1.0, place=np.zeros(13))    # every field, checked by name and size

Module-level integer constants are what numba compiles in (globals are frozen at compile time),
so modules keep ``NAME = LAYOUT.field`` lines; their values come from the declaration.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from railmbs.core.errors import InputError


class Layout:
    """Ordered named fields of a packed row.

    Parameters
    ----------
    what : str
        Names the row in error messages (e.g. ``"contact-patch record"``).
    fields : sequence of (name, size) or (name, size, description)
        In slot order; ``size`` >= 1 floats or ints. The attribute ``layout.<name>`` is the
        field's first slot.
    """

    def __init__(self, what: str, fields: Iterable[Sequence[Any]]):
        self.what = what
        self._start: dict[str, int] = {}
        self._size: dict[str, int] = {}
        self.descriptions: dict[str, str] = {}
        n = 0
        for item in fields:
            name, size = str(item[0]), int(item[1])
            if not name.isidentifier() or name in self._start:
                raise ValueError(f"{what}: bad or repeated field name {name!r}")
            if size < 1:
                raise ValueError(f"{what}: field {name!r} needs size >= 1, got {size}")
            self._start[name] = n
            self._size[name] = size
            self.descriptions[name] = str(item[2]) if len(item) > 2 else ""
            n += size
        self.width = n

    @property
    def names(self) -> list[str]:
        """Field names in slot order."""
        return list(self._start)

    def __getattr__(self, name: str) -> int:
        start = self.__dict__.get("_start", {})
        if name in start:
            return start[name]
        raise AttributeError(f"{self.__dict__.get('what', 'layout')}: no field {name!r}")

    def size(self, name: str) -> int:
        """Number of slots of field ``name``."""
        return self._size[name]

    def slice(self, name: str) -> slice:
        """The slots of field ``name``."""
        s = self._start[name]
        return slice(s, s + self._size[name])

    def pack(self, dtype: Any = float, **values: Any) -> np.ndarray:
        """One row with every field given by name (scalars or arrays of the field's size)."""
        missing = [n for n in self._start if n not in values]
        unknown = sorted(set(values) - set(self._start))
        if unknown:
            raise InputError(f"{self.what}: unknown field '{unknown[0]}'; fields: {self.names}")
        if missing:
            raise InputError(f"{self.what}: field '{missing[0]}' is not set")
        row = np.zeros(self.width, dtype=dtype)
        for name, value in values.items():
            arr = np.asarray(value, dtype=dtype).reshape(-1)
            if arr.size != self._size[name]:
                raise InputError(
                    f"{self.what}: field '{name}' needs {self._size[name]} values, got {arr.size}"
                )
            row[self.slice(name)] = arr
        return row

    def unpack(self, row: Sequence[float]) -> dict[str, Any]:
        """Field name -> value (float or array) of one row (for inspection and tests)."""
        arr = np.asarray(row).reshape(-1)
        out: dict[str, Any] = {}
        for name in self._start:
            part = arr[self.slice(name)]
            out[name] = part[0].item() if part.size == 1 else part.copy()
        return out

    def constants(self, prefix: str = "") -> Mapping[str, int]:
        """``PREFIX + NAME.upper() -> first slot`` of every field (for checks and docs)."""
        return {prefix + n.upper(): s for n, s in self._start.items()}

    def __repr__(self) -> str:
        return f"Layout({self.what!r}, {self.width} slots: {', '.join(self.names)})"


__all__ = ["Layout"]
