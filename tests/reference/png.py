"""An independent PNG check for the report tests: the file format read by hand (no imaging
library), so a figure the report embeds or writes is a whole, valid PNG."""

from __future__ import annotations

import struct
import zlib

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_ok(data: bytes) -> bool:
    """A valid PNG: signature, then chunks with correct CRCs, IHDR first and IEND last."""
    if not data.startswith(PNG_SIGNATURE):
        return False
    pos, kinds = len(PNG_SIGNATURE), []
    while pos < len(data):
        if pos + 8 > len(data):
            return False
        length, kind = struct.unpack(">I4s", data[pos : pos + 8])
        body = data[pos + 8 : pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length : pos + 12 + length])
        if zlib.crc32(kind + body) != crc:
            return False
        kinds.append(kind)
        pos += 12 + length
    return bool(kinds) and kinds[0] == b"IHDR" and kinds[-1] == b"IEND"
