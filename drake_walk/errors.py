"""The one exception type for bad user input."""


class InputError(ValueError):
    """Bad user input: a scenario field, a command-line value, a missing file.

    The message is one line that names the bad value and says what would be valid; the
    command-line interface prints it and exits with status 2, without a traceback.
    """


def require(condition: bool, message: str) -> None:
    """Raises InputError(message) unless condition holds."""
    if not condition:
        raise InputError(message)
