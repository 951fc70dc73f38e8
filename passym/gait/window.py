"""The analysed part of a trial: ``"last 30 s"``, ``"first 10 s"``, ``"5 s..20 s"`` or ``"all"``.

Windows are given in elapsed time from the first frame and reported on the file's clock
(first frame at ``first_frame / point_rate``) too.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..core.errors import InputError
from ..core.units import to_si


@dataclass(frozen=True)
class Window:
    """A trial's analysed span.

    Attributes
    ----------
    request : str
        The window as asked for (``"all"`` for the whole file).
    start, end : float
        The span on the file's clock (s).
    elapsed_start, elapsed_end : float
        The span in elapsed time from the first frame (s).
    clipped : str or None
        Why the window was clipped to the file, or None.
    """

    request: str
    start: float
    end: float
    elapsed_start: float
    elapsed_end: float
    clipped: str | None = None

    def contains(self, t: float | None, eps: float = 0.0) -> bool:
        """Whether the time ``t`` (s, file clock) lies in ``[start - eps, end + eps]``.

        Parameters
        ----------
        t : float or None
            A time; None is outside.
        eps : float, optional
            Slack at both ends (s).

        Returns
        -------
        bool
            True inside the window.
        """
        return t is not None and self.start - eps <= t <= self.end + eps


def trial_window(
    text: str | None, t0: float, duration: float, *, allow_short: bool = False, file: str = ""
) -> Window:
    """The :class:`Window` of ``text`` for a file whose first frame is at ``t0``.

    Parameters
    ----------
    text : str or None
        As :func:`parse_window` reads it.
    t0 : float
        Time of the first frame on the file's clock (s).
    duration : float
        Recorded span of the file (s).
    allow_short : bool, optional
        Clip a window longer than the file (the reason kept in ``clipped``).
    file : str, optional
        File name for the messages.

    Returns
    -------
    Window
        The span, elapsed and on the file's clock.
    """
    w0, w1, message = parse_window(text, duration, allow_short=allow_short, file=file)
    return Window(text or "all", t0 + w0, t0 + w1, w0, w1, message)


def parse_window(
    text: str | None,
    duration: float,
    *,
    source: str = "--window",
    allow_short: bool = False,
    file: str = "",
) -> tuple[float, float, str | None]:
    """Elapsed-time window ``(start, end)`` in s from the first frame, and a flag message.

    A window longer than the file is an :class:`InputError` unless ``allow_short``, when it
    is clipped to the file and the flag message says so.

    Parameters
    ----------
    text : str or None
        ``"last 30 s"``, ``"first 10 s"``, ``"5 s..20 s"`` or ``"all"``; None, ``""``,
        ``"all"`` and ``"whole"`` mean the whole file. Times carry units.
    duration : float
        Recorded span of the file (s).
    source : str, optional
        Names the input in error messages (e.g. the CLI option).
    allow_short : bool, optional
        Clip a window longer than the file instead of raising.
    file : str, optional
        File name for the messages.

    Returns
    -------
    start, end : float
        Window in elapsed time from the first frame (s), within ``[0, duration]``.
    message : str or None
        Flag message when the window was clipped, else None.

    Raises
    ------
    InputError
        If the window cannot be read, is empty or negative, or (without
        ``allow_short``) is longer than the file.
    """
    if text is None or text.strip().lower() in ("", "all", "whole"):
        return 0.0, duration, None
    s = text.strip()
    m = re.fullmatch(r"(?i)(last|first)\s+(.+)", s)
    if m:
        length = to_si(m.group(2), "time", source=source, field="")
        if not length > 0:
            raise InputError(source, "", f"window length must be positive, got {s!r}")
        start, end = (
            (duration - length, duration) if m.group(1).lower() == "last" else (0.0, length)
        )
        need = length
    elif ".." in s:
        a, b = s.split("..", 1)
        start = to_si(a, "time", source=source, field="")
        end = to_si(b, "time", source=source, field="")
        if not end > start or start < 0:
            raise InputError(source, "", f"window {s!r} must be START..END with 0 <= START < END")
        need = end
    else:
        raise InputError(
            source,
            "",
            f'cannot read window {s!r} (expected "last 30 s", "first 10 s", "5 s..20 s" or "all")',
        )
    tol = 1e-6
    if need > duration + tol:
        msg = (
            f"window {s!r} needs {need:g} s of data but {file or 'the file'} holds {duration:.3f} s"
        )
        if not allow_short:
            raise InputError(source, "", msg)
        return max(0.0, start), min(duration, end), msg + "; clipped to the file"
    return max(0.0, start), min(duration, end), None
