"""Errors and warnings that evsim reports to users.

Every problem with user input (a file, a field in it, a value) is raised as
:class:`EvsimInputError`. The command-line interface turns it into a one-line
message and exit code 1, without a traceback. A measured file that reads but looks
implausible in part gives a :class:`MeasuredDataWarning`, which the command line
prints as one line too.
"""

from __future__ import annotations


class EvsimInputError(ValueError):
    """Bad user input: names the file, the field and the offending value.

    Parameters
    ----------
    message : str
        What is wrong and, where possible, what would be accepted.
    source : str, optional
        The file (or built-in name) the input came from.
    field : str, optional
        The column, key or dotted parameter path at fault.
    value : object, optional
        The offending value, as found.
    """

    def __init__(
        self,
        message: str,
        *,
        source: str | None = None,
        field: str | None = None,
        value: object = None,
    ) -> None:
        self.source = source
        self.field = field
        self.value = value
        parts = []
        if source is not None:
            parts.append(str(source))
        if field is not None:
            parts.append(f"field '{field}'")
        if value is not None:
            parts.append(f"value {value!r}")
        prefix = ": ".join(parts)
        super().__init__(f"{prefix}: {message}" if prefix else message)


class MeasuredDataWarning(UserWarning):
    """A measured file was read, but part of it looks implausible.

    The details (which column, which interval, what was done) are also in the trip's
    ``meta["warnings"]``.
    """
