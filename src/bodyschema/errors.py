"""The exceptions bodyschema raises on purpose.

Every error a user can cause (a bad config value, a missing file, a bad command-line argument, a
sensor stream gone non-finite) is a :class:`BodySchemaError`.  The command line turns these into one
line on stderr and exit code 2; any other exception is a bug and keeps its traceback.

Messages follow one pattern: what was given, what was expected, how to fix it.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = [
    "BodySchemaError",
    "ConfigError",
    "InputError",
    "SensorError",
    "UnknownNameError",
    "ProtocolError",
    "ResourceError",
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


class ProtocolError(BodySchemaError, RuntimeError):
    """A protocol step could not do its work with the settings given.

    Args:
        step: The step that failed, as the experiment names it (``"hand learning"``).
        reason: What went wrong (``"no bare-hand reach touched the target"``).
        settings: The dotted config keys that feed the step, for the user to look at.
    """

    def __init__(self, step: str, reason: str, settings: Sequence[str] = ()) -> None:
        self.step = step
        self.reason = reason
        self.settings = tuple(settings)
        feed = f" (settings that feed it: {', '.join(self.settings)})" if self.settings else ""
        super().__init__(f"{step}: {reason}{feed}")


class ResourceError(BodySchemaError):
    """A run would need more of this machine (memory) than it has."""
