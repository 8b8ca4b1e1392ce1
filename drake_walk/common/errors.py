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


class SimulationFailed(RuntimeError):
    """Drake stopped a simulation with an error (a solver that met NaN, a contact it
    cannot resolve): the run failed, and the command exits with status 1."""

    def __init__(self, time: float, error: Exception):
        first = " ".join(str(error).split()).split(". ")[0][:200]
        super().__init__(f"the simulation failed at t = {time:.3f} s: {first}")
