"""Parameter schemas: a type's parameters declared once, checked by one validator.

A :class:`Schema` lists the fields of a type's parameters with kind, default, allowed range
and unit; :meth:`Schema.validate` fills defaults, refuses unknown fields (naming the valid
ones), converts numbers and checks ranges and choices, each failure one line naming the item,
the field and the value (the project's bad-input rule). Types keep only the checks that need
more than one field or the build context.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from railmbs.core.errors import InputError


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


#: Default of a field that must be given.
REQUIRED = _Required()


@dataclass(frozen=True)
class Field:
    """One parameter: ``kind`` is ``"float"``, ``"int"``, ``"bool"``, ``"choice"`` or ``"any"``.

    ``lo``/``hi`` bound numbers (``lo_open``/``hi_open``: strict), ``choices`` the values of a
    ``"choice"``; ``unit`` and ``doc`` describe it (docs, error messages)."""

    name: str
    kind: str = "float"
    default: Any = REQUIRED
    lo: float = -math.inf
    hi: float = math.inf
    lo_open: bool = False
    hi_open: bool = False
    choices: tuple = ()
    unit: str = ""
    doc: str = ""

    def span(self) -> str:
        """The allowed range as an interval, e.g. ``(0, inf)``."""
        left = "(" if self.lo_open or self.lo == -math.inf else "["
        right = ")" if self.hi_open or self.hi == math.inf else "]"
        return f"{left}{self.lo:g}, {self.hi:g}{right}"

    def check(self, where: str, value: Any) -> Any:
        """The value converted and checked (``None`` passes for a field whose default is None)."""
        if value is None and self.default is None:
            return None
        key = self.name
        if self.kind in ("float", "int"):
            if isinstance(value, bool):
                raise InputError(f"{where}: field '{key}' must be a number, got {value!r}")
            try:
                num = float(value)
            except (TypeError, ValueError):
                raise InputError(
                    f"{where}: field '{key}' must be a number, got {value!r}"
                ) from None
            if not math.isfinite(num):
                raise InputError(f"{where}: field '{key}' must be finite, got {value!r}")
            if self.kind == "int":
                if num != int(num):
                    raise InputError(f"{where}: field '{key}' must be an integer, got {value!r}")
                num = int(num)
            ok_lo = num > self.lo if self.lo_open else num >= self.lo
            ok_hi = num < self.hi if self.hi_open else num <= self.hi
            if not (ok_lo and ok_hi):
                span = self.span()
                raise InputError(f"{where}: field '{key}' must be in {span}, got {value!r}")
            return num
        if self.kind == "bool":
            if not isinstance(value, bool):
                raise InputError(f"{where}: field '{key}' must be true or false, got {value!r}")
            return value
        if self.kind == "choice":
            if value not in self.choices:
                valid = " or ".join(repr(c) for c in self.choices)
                raise InputError(f"{where}: field '{key}' must be {valid}, got {value!r}")
            return value
        return value


class Schema:
    """The fields of a type's parameters (one validator for all of them).

    Parameters
    ----------
    fields : iterable of Field
    extra : iterable of str
        Further accepted names that the type checks itself (e.g. aliases); passed through when
        given, absent otherwise.
    """

    def __init__(self, fields: Iterable[Field], extra: Iterable[str] = ()):
        self.fields = {f.name: f for f in fields}
        self.extra = frozenset(extra)

    @property
    def names(self) -> list[str]:
        """Field names (without the extra ones)."""
        return sorted(self.fields)

    def validate(self, params: Mapping[str, Any], where: str, **defaults: Any) -> dict[str, Any]:
        """Checked parameters with defaults filled in; ``defaults`` override the declared
        defaults (e.g. a value from the build context)."""
        unknown = sorted(set(params) - set(self.fields) - self.extra)
        if unknown:
            raise InputError(f"{where}: unknown field '{unknown[0]}'; valid: {self.names}")
        out: dict[str, Any] = {}
        for name, f in self.fields.items():
            if name in params and not (params[name] is None and name in defaults):
                value = params[name]
            elif name in defaults:
                value = defaults[name]
            else:
                value = f.default
            if value is REQUIRED:
                what = f" ({f.doc})" if f.doc else ""
                raise InputError(f"{where}: missing field '{name}'{what}")
            out[name] = f.check(where, value)
        for name in self.extra:
            if name in params:
                out[name] = params[name]
        return out

    def table(self) -> list[dict[str, Any]]:
        """Rows ``name, kind, default, range, unit, doc`` (for documentation)."""
        rows = []
        for f in self.fields.values():
            rng = ""
            if f.kind in ("float", "int") and (f.lo > -math.inf or f.hi < math.inf):
                rng = f.span()
            if f.kind == "choice":
                rng = ", ".join(map(repr, f.choices))
            rows.append(
                {"name": f.name, "kind": f.kind, "default": f.default, "range": rng,
                 "unit": f.unit, "doc": f.doc}
            )  # fmt: skip
        return rows


__all__ = ["REQUIRED", "Field", "Schema"]
