"""The exceptions bodyschema raises on purpose.

Every error a user can cause (a bad config value, a missing file, a bad command-line argument, a
sensor stream gone non-finite) is a :class:`BodySchemaError`.  The command line turns these into one
line on stderr and exit code 2; any other exception is a bug and keeps its traceback.

Messages follow one pattern: what was given, what was expected, how to fix it.
"""

from __future__ import annotations

__all__ = [
    "BodySchemaError",
    "ConfigError",
    "InputError",
    "SensorError",
    "UnknownNameError",
]


class BodySchemaError(Exception):
    """Base class of every deliberate bodyschema error."""


class ConfigError(BodySchemaError, ValueError):
    """A configuration key or value is invalid (unknown key, wrong type, out of range)."""


class UnknownNameError(BodySchemaError, KeyError):
    """A registered name (experiment, environment, action, ...) does not exist."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class InputError(BodySchemaError):
    """A file, directory or command-line argument cannot be used as given."""


class SensorError(BodySchemaError, RuntimeError):
    """A sensor produced a value the pipeline cannot use (e.g. NaN or inf)."""
