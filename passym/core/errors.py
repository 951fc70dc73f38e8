"""Domain exceptions. Each subclasses a builtin so callers may catch either."""

from __future__ import annotations


class InputError(ValueError):
    """Bad user input: the message is one line naming the source, the field and the problem.

    Parameters
    ----------
    source : str
        Where the input came from (a file path, or ``"--option"`` for a CLI flag).
    field : str
        Dotted path of the offending field, e.g. ``links[1].masses[2].mass``.
    problem : str
        What is wrong and, where possible, what is expected.
    """

    def __init__(self, source: str, field: str, problem: str) -> None:
        self.source = str(source)
        self.field = field
        self.problem = problem
        where = f"{self.source}: {field}" if field else self.source
        super().__init__(f"{where}: {problem}")
