"""Validated input: the schemas' base and the validation that turns errors into one line.

pydantic lives here, apart from :mod:`passym.core.files`, so that the CLI can write files
without loading pydantic at start.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError

from .errors import InputError


class StrictModel(BaseModel):
    """Base of passym's input-file schemas: unknown keys and loose types are errors.

    ``extra="forbid"`` (a misspelt key is reported, not ignored) and ``strict=True`` (``"3"``
    is not a number); :func:`validate` turns the first violation into a one-line
    :class:`~passym.core.errors.InputError` naming the file and the field.
    """

    model_config = ConfigDict(extra="forbid", strict=True)


def _loc_to_field(loc: tuple[Any, ...]) -> str:
    """Pydantic's error location to a dotted field with 1-based list indices: links[1].mass."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part + 1}]"
        elif part in ("str", "list[str]", "function-after[...]", "tagged-union"):
            continue
        else:
            out += ("." if out else "") + str(part)
    return out


_FRIENDLY = {
    "extra_forbidden": "unknown key",
    "missing": "required field is missing",
    "string_type": 'expected a quoted string such as a quantity with units, e.g. "35 g"',
}


def validate(model: type[BaseModel], data: Any, source: str) -> Any:
    """Validate ``data`` against a pydantic ``model``; the first problem becomes an InputError.

    Parameters
    ----------
    model : type of pydantic.BaseModel
        The schema to validate against.
    data : Any
        Parsed input, usually the dict from :func:`read_toml`.
    source : str
        Where the input came from (a file path), named in the error message.

    Returns
    -------
    Any
        The validated ``model`` instance (typed ``Any`` so callers may annotate it with the
        concrete model class).

    Raises
    ------
    InputError
        For the first validation error, naming the dotted field (1-based list indices).
    """
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        problem = _FRIENDLY.get(err["type"], err["msg"])
        if err["type"] not in _FRIENDLY and "input" in err:
            problem += f" (got {err['input']!r})"
        raise InputError(source, _loc_to_field(tuple(err["loc"])), problem) from None
