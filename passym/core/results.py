"""What every result object offers: ``to_dict()``, a short ``repr`` and a notebook table.

A result (a design, a cycle search, a simulation, a fit, a walk, a study...) is a frozen
dataclass that inherits :class:`Result` and implements ``to_dict()``: plain JSON types
(str, int, float, bool, None, lists and dicts; SI values, keys that name their unit where
it is not SI-obvious). The CLI's ``--json`` prints exactly ``to_dict()``. Tabular results
also offer ``to_frame()`` (a pandas DataFrame). Declare result dataclasses with
``repr=False`` so that the short :meth:`Result.__repr__` here is used, not the field dump.

Statuses are :class:`enum.StrEnum` members (``"ok"``, ``"infeasible"``...): they compare
equal to their strings and serialise as them.
"""

from __future__ import annotations

import dataclasses
import enum
import html
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

_SUMMARY_ITEMS = 8


def jsonable(value: Any) -> Any:
    """``value`` as plain JSON types (arrays → lists, enums → values, paths → str).

    Parameters
    ----------
    value : Any
        A number, string, enum, path, NumPy scalar or array, mapping, sequence, or an
        object with ``to_dict()``.

    Returns
    -------
    Any
        The same content in JSON types; non-finite floats stay floats (``json`` writes
        ``NaN``), as the CLI has always printed them.
    """
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, (str, bool, int)) or value is None:
        return value
    if isinstance(value, float):
        return float(value)
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "to_dict"):
        return jsonable(value.to_dict())
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, set, frozenset)):
        return [jsonable(v) for v in value]
    return value


def _short(value: Any) -> str:
    if isinstance(value, enum.Enum):
        return str(value.value)
    if isinstance(value, float):
        return f"{value:.6g}" if math.isfinite(value) else str(value)
    if isinstance(value, (list, tuple)):
        return f"[{len(value)} items]"
    if isinstance(value, dict):
        return f"{{{len(value)} entries}}"
    text = str(value)
    return text if len(text) <= 40 else text[:37] + "..."


class Result:
    """Mixin of result objects: ``to_dict()``, a short ``repr``, ``_repr_html_``."""

    def to_dict(self) -> dict[str, Any]:
        """The result as plain JSON types (what ``--json`` prints).

        Returns
        -------
        dict of str to Any
            Field names to JSON values; the default is every dataclass field, made JSON.
        """
        if dataclasses.is_dataclass(self):
            return {
                f.name: jsonable(getattr(self, f.name)) for f in dataclasses.fields(self) if f.repr
            }
        raise NotImplementedError(f"{type(self).__name__} must implement to_dict()")

    def summary(self) -> dict[str, Any]:
        """The few headline values a ``repr`` and a notebook show.

        Returns
        -------
        dict of str to Any
            By default the scalar entries of :meth:`to_dict` (status first), at most eight.
        """
        data = self.to_dict()
        scalars = {
            k: v
            for k, v in data.items()
            if isinstance(v, (str, int, float, bool, enum.Enum)) or v is None
        }
        if "status" in scalars:
            scalars = {"status": scalars.pop("status"), **scalars}
        return dict(list(scalars.items())[:_SUMMARY_ITEMS])

    def __repr__(self) -> str:
        items = ", ".join(f"{k}={_short(v)}" for k, v in self.summary().items())
        return f"{type(self).__name__}({items})"

    def _repr_html_(self) -> str:
        rows = "".join(
            f"<tr><th style='text-align:left'>{html.escape(str(k))}</th>"
            f"<td>{html.escape(_short(v))}</td></tr>"
            for k, v in self.summary().items()
        )
        return f"<table><caption>{html.escape(type(self).__name__)}</caption>{rows}</table>"
