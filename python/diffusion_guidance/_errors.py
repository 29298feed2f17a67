"""The package's exceptions; the compiled core raises them with the library's error report."""


class _Report:
    """The library's error report on an exception: ``str(e)`` is the library's message,
    ``path`` the field to blame when there is one, ``got`` what is wrong with what was given
    and ``allowed`` the allowed values, in words."""

    def __init__(self, message, path=None, got=None, allowed=None):
        super().__init__(message)
        self.message = message
        self.path = path
        self.got = got
        self.allowed = allowed

    def __reduce__(self):  # a Dask task's error reaches the client whole
        return (type(self), (self.message, self.path, self.got, self.allowed))


class ScenarioError(_Report, ValueError):
    """A scenario (or an option) the library refuses.

    ``str(e)`` is the library's message, the one the CLI prints after the file's name;
    ``path`` is the field to blame (``"actuators[0].half_width"``) when there is one.
    """


class SolveError(_Report, RuntimeError):
    """A computation that failed (a non-finite value, an eigen-solver or optimiser failure)."""
