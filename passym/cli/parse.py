"""Parsers for option values with units (``"90 deg,30 deg"``, ``"m=1 g..80 g"``, torques)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..core.errors import InputError
from ..core.units import to_si

if TYPE_CHECKING:
    from collections.abc import Sequence

    from ..chains.torques import TorqueModel


def split_list(text: str) -> list[str]:
    return [part.strip() for part in text.split(",") if part.strip()]


def quantity_list(text: str, kind: str, option: str) -> list[float]:
    """``"90 deg, 30 deg"`` -> [1.5708, 0.5236] (SI)."""
    return [to_si(v, kind, source=option, field="") for v in split_list(text)]


def quantity_range(text: str, kind: str, option: str, field: str = "") -> tuple[float, float]:
    """``"1 g..80 g"`` -> (0.001, 0.08); refuses an empty or reversed range."""
    if ".." not in text:
        raise InputError(option, field, f"expected LOW..HIGH, got {text!r}")
    lo_s, hi_s = text.split("..", 1)
    lo = to_si(lo_s, kind, source=option, field=field)
    hi = to_si(hi_s, kind, source=option, field=field)
    if not lo < hi:
        raise InputError(option, field, f"empty range {text!r}: LOW must be below HIGH")
    return lo, hi


_KIND_OF_PARAM = {"m": "mass", "l": "length", "c": "length"}


def design_assignments(items: list[str], option: str) -> dict[str, str]:
    """``["m1,2=30 g", ...]`` -> {"m1,2": "30 g"}."""
    out = {}
    for item in items:
        if "=" not in item:
            raise InputError(option, item, "expected NAME=VALUE, e.g. m1,2=30 g")
        name, value = item.split("=", 1)
        out[name.strip()] = value.strip()
    return out


def param_kind(name: str) -> str:
    return _KIND_OF_PARAM.get(name.strip()[:1], "length")


_TORQUE_KINDS = {
    "viscous": ("viscous", "viscous"),
    "coulomb": ("coulomb", "torque"),
    "drag": ("drag", "drag"),
    "constant": ("constant", "torque"),
}


def torque_model(items: list[str], n: int, option: str = "--torque") -> TorqueModel:
    """Build a :class:`TorqueModel` from ``KIND[:JOINT]=VALUE`` items.

    Kinds: ``viscous`` (N·m·s/rad), ``coulomb`` (N·m), ``drag`` (N·m·s², per link),
    ``constant`` (N·m) and ``sine`` (``AMPLITUDE,FREQUENCY[,PHASE]``). JOINT is 1-based;
    without it the value applies to every joint.
    """
    from ..chains.torques import TorqueModel

    fields: dict[str, list[float]] = {
        k: [0.0] * n
        for k in ("viscous", "coulomb", "drag", "constant", "amplitude", "frequency", "phase")
    }
    for item in items:
        if "=" not in item:
            raise InputError(
                option, item, "expected KIND[:JOINT]=VALUE, e.g. viscous=1e-4 N*m*s/rad"
            )
        head, value = (s.strip() for s in item.split("=", 1))
        kind, _, joint = head.partition(":")
        joints: Sequence[int] = range(n)
        if joint:
            if not joint.isdigit() or not 1 <= int(joint) <= n:
                raise InputError(option, item, f"joint must be 1..{n}")
            joints = [int(joint) - 1]
        if kind == "sine":
            parts = split_list(value)
            if len(parts) not in (2, 3):
                raise InputError(option, item, "sine needs AMPLITUDE,FREQUENCY[,PHASE]")
            amp = to_si(parts[0], "torque", source=option, field=item)
            freq = to_si(parts[1], "frequency", source=option, field=item)
            ph = to_si(parts[2], "angle", source=option, field=item) if len(parts) == 3 else 0.0
            for j in joints:
                fields["amplitude"][j], fields["frequency"][j], fields["phase"][j] = amp, freq, ph
            continue
        if kind not in _TORQUE_KINDS:
            raise InputError(
                option,
                item,
                f"unknown torque kind {kind!r} (use {', '.join([*_TORQUE_KINDS, 'sine'])})",
            )
        name, unit_kind = _TORQUE_KINDS[kind]
        v = to_si(value, unit_kind, source=option, field=item)
        if kind != "constant" and v < 0:
            raise InputError(option, item, f"{kind} coefficient must not be negative")
        for j in joints:
            fields[name][j] = v
    return TorqueModel(
        viscous=tuple(fields["viscous"]),
        coulomb=tuple(fields["coulomb"]),
        drag=tuple(fields["drag"]),
        constant=tuple(fields["constant"]),
        amplitude=tuple(fields["amplitude"]),
        frequency=tuple(fields["frequency"]),
        phase=tuple(fields["phase"]),
    )
