"""The C3D file's structure, walked before ezc3d reads it, and its parameters.

ezc3d can crash on a file cut inside its parameter section and silently returns fewer frames
from a file cut inside its data: :func:`check_structure` walks the header and parameter
blocks and checks the data section's length, raising
:class:`~passym.core.errors.InputError` naming the file.
"""

from __future__ import annotations

import math
import struct
from typing import Any

import numpy as np

from ..core.errors import InputError
from ..core.units import ureg

PROC_LITTLE = {84: "<", 85: "<", 86: ">"}  # Intel, DEC (VAX floats), MIPS


def check_structure(path: str, blob: bytes) -> tuple[str, int]:
    """Walk the header and parameter section and check the data section's length.

    The frame count comes from the file itself (header first/last frame, or
    ``TRIAL:ACTUAL_*_FIELD`` for long files), because ezc3d rewrites both to the frames it
    managed to read.

    Parameters
    ----------
    path : str
        The file, for messages.
    blob : bytes
        The whole file.

    Returns
    -------
    endianness : str
        ``struct`` byte order, ``"<"`` or ``">"``.
    processor : int
        Processor type (84 Intel, 85 DEC, 86 MIPS).

    Raises
    ------
    InputError
        If the file is not a C3D file or is cut or damaged.
    """
    size = len(blob)
    if size < 512:
        raise InputError(
            path,
            "",
            f"truncated or not a C3D file: {size} bytes, shorter than the 512-byte C3D header",
        )
    if blob[1] != 0x50:
        raise InputError(path, "", f"not a C3D file (header byte 2 is {blob[1]}, expected 80)")
    pblock = blob[0]
    if pblock < 2:
        raise InputError(path, "", f"damaged C3D header: parameter block number {pblock}")
    pstart = (pblock - 1) * 512
    if pstart + 4 > size:
        raise InputError(
            path, "", f"truncated C3D file: {size} bytes, parameter section starts at byte {pstart}"
        )
    nblocks, proc = blob[pstart + 2], blob[pstart + 3]
    if proc not in PROC_LITTLE:
        raise InputError(path, "", f"damaged C3D parameter section: unknown processor type {proc}")
    end = PROC_LITTLE[proc]
    pend = pstart + nblocks * 512
    if nblocks == 0 or pend > size:
        raise InputError(
            path, "", f"truncated C3D file: {size} bytes but the parameter section needs {pend}"
        )
    pos = pstart + 4
    seen = 0
    group_names: dict[int, str] = {}
    trial_fields: dict[str, tuple[int, ...]] = {}
    while pos + 2 <= pend:
        nchar = struct.unpack_from("b", blob, pos)[0]
        if nchar == 0:
            break
        n = abs(nchar)
        noff = pos + 2 + n
        if noff + 2 > pend:
            raise InputError(path, "", f"damaged C3D parameter section at byte {pos}")
        name = blob[pos + 2 : noff]
        if not all(32 <= c < 127 for c in name):
            raise InputError(
                path, "", f"damaged C3D parameter section at byte {pos} (unreadable parameter name)"
            )
        offset = struct.unpack_from(end + "h", blob, noff)[0]
        gid = struct.unpack_from("b", blob, pos + 1)[0]
        if gid > 0:  # a parameter: type, dims, data, description must fit before the next entry
            q = noff + 2
            if q + 2 > pend:
                raise InputError(path, "", f"damaged C3D parameter section at byte {pos}")
            ptype, ndim = struct.unpack_from("bB", blob, q)
            if ptype not in (-1, 1, 2, 4):
                raise InputError(
                    path, "", f"damaged C3D parameter {name.decode()!r}: unknown data type {ptype}"
                )
            dims = blob[q + 2 : q + 2 + ndim]
            nbytes = abs(ptype) * (math.prod(dims) if ndim else 1)
            if q + 2 + ndim + nbytes > pend:
                raise InputError(
                    path,
                    "",
                    f"truncated or damaged C3D parameter "
                    f"{name.decode()!r} (its data run past the section)",
                )
            pname = name.decode().upper()
            if (
                group_names.get(gid) == "TRIAL"
                and pname in ("ACTUAL_START_FIELD", "ACTUAL_END_FIELD")
                and ptype == 2
                and nbytes >= 4
            ):
                trial_fields[pname] = struct.unpack_from(end + "HH", blob, q + 2 + ndim)
        else:
            group_names[-gid] = name.decode().upper()
        seen += 1
        if offset == 0:
            break
        nxt = noff + offset
        if nxt <= pos or nxt > pend:
            raise InputError(
                path,
                "",
                f"damaged C3D parameter section at byte {pos} (next-entry offset {offset})",
            )
        pos = nxt
    if seen == 0:
        raise InputError(path, "", "damaged C3D file: empty parameter section")
    check_data_length(path, blob, end, proc, trial_fields)
    return end, proc


def check_data_length(
    path: str, blob: bytes, end: str, proc: int, trial_fields: dict[str, tuple[int, ...]]
) -> None:
    """Raise when the data section is shorter than the header's frame count says.

    Parameters
    ----------
    path : str
        The file, for the message.
    blob : bytes
        The whole file.
    end : str
        ``struct`` byte order of the file (``"<"`` or ``">"``).
    proc : int
        Processor type (84 Intel, 85 DEC, 86 MIPS).
    trial_fields : dict of str to tuple of int
        The ``TRIAL`` group's ``ACTUAL_START_FIELD`` / ``ACTUAL_END_FIELD`` words, if any.

    Raises
    ------
    InputError
        If the file is cut inside its data.
    """
    n_points, analog_per_frame, first, last = struct.unpack_from(end + "HHHH", blob, 2)
    data_start = struct.unpack_from(end + "H", blob, 16)[0]
    sign_byte = {84: 15, 85: 13, 86: 12}[proc]
    is_float = bool(blob[sign_byte] & 0x80)
    n_frames = last - first + 1 if last >= first else 0
    if "ACTUAL_START_FIELD" in trial_fields and "ACTUAL_END_FIELD" in trial_fields:
        a = trial_fields["ACTUAL_START_FIELD"]
        b = trial_fields["ACTUAL_END_FIELD"]
        t_frames = (b[0] + 65536 * b[1]) - (a[0] + 65536 * a[1]) + 1
        if t_frames > n_frames and (last == 65535 or n_frames <= 0 or t_frames > 65535):
            n_frames = t_frames
    if data_start < 2 or n_frames <= 0:
        return
    word = 4 if is_float else 2
    need = (data_start - 1) * 512 + n_frames * (n_points * 4 + analog_per_frame) * word
    if len(blob) < need:
        have = max(0, len(blob) - (data_start - 1) * 512) // max(
            1, (n_points * 4 + analog_per_frame) * word
        )
        raise InputError(
            path,
            "",
            f"truncated C3D file: {len(blob)} bytes hold {have} of its "
            f"{n_frames} frames ({need} bytes needed)",
        )


def first_param(params: Any, group: str, name: str, default: Any = None) -> Any:
    """The first value of parameter ``group:name``, or ``default`` when absent or empty.

    Parameters
    ----------
    params : Any
        ezc3d's ``c["parameters"]``.
    group, name : str
        The parameter.
    default : Any, optional
        Returned when the parameter is absent.

    Returns
    -------
    Any
        The value.
    """
    try:
        value = params[group][name]["value"]
    except (KeyError, TypeError):
        return default
    if isinstance(value, (list, tuple)):
        return value[0] if value else default
    arr = np.asarray(value)
    return arr.ravel()[0] if arr.size else default


def unit_factor(unit: str, target: str, path: str, fld: str) -> float:
    """The factor from ``unit`` (a C3D unit text such as ``"mm"`` or ``"Nmm"``) to ``target``.

    Parameters
    ----------
    unit, target : str
        The file's unit and the SI unit wanted.
    path, fld : str
        The file and the parameter, for the message.

    Returns
    -------
    float
        Multiply by it to convert.

    Raises
    ------
    InputError
        If ``unit`` is unknown or of another dimension.
    """
    text = unit.strip().replace("Nmm", "N*mm").replace("Nm", "N*m")
    try:
        return float(ureg.Quantity(1.0, text).to(target).magnitude)
    except Exception:
        raise InputError(
            path, fld, f"unknown unit {unit!r} (expected something convertible to {target})"
        ) from None


# --------------------------------------------------------------------------- reader
