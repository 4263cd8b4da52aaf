"""The error a malformed or unsupported program raises: :class:`ProgramError`, with its line number."""

from __future__ import annotations

from ..errors import InvalidInput

__all__ = ["ProgramError"]


class ProgramError(InvalidInput):
    """A program line that cannot be read (an unknown word, a bad number, a missing feed…).

    Attributes:
        line: 1-based line number in the source.
        source: the program's name (file name or ``"<string>"``).
    """

    def __init__(self, source: str, line: int, message: str) -> None:
        self.source, self.line = source, line
        super().__init__(f"{source}, line {line}: {message}")
