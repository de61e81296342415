"""Exceptions pathbench raises on bad input.

Each message names what was wrong and what was expected.
"""

from __future__ import annotations


class PathbenchError(Exception):
    """Base class of every error pathbench raises on purpose."""


class MapFormatError(PathbenchError, ValueError):
    """A .map file does not follow the MovingAI format.

    The message starts with ``file:line:`` so editors and terminals can jump to it.
    """

    def __init__(self, path: object, line: int | None, message: str):
        self.path = str(path)
        self.line = line
        where = f"{self.path}:{line}" if line is not None else self.path
        super().__init__(f"{where}: {message}")


class ScenarioFormatError(MapFormatError):
    """A .scen file does not follow the MovingAI format, or does not fit the map it is
    checked against. A MapFormatError, so one ``except MapFormatError`` catches both."""


class ParameterError(PathbenchError, ValueError):
    """A planner parameter is unknown or outside its allowed range."""


class PlannerUnavailableError(PathbenchError, RuntimeError):
    """A registered planner cannot run here (an optional dependency is missing); the message
    says how to install it."""


class UnknownPlannerError(PathbenchError, KeyError):
    """No planner is registered under the requested name."""

    def __str__(self) -> str:  # KeyError would wrap the message in quotes
        return str(self.args[0])


class InvalidQueryError(PathbenchError, ValueError):
    """A start or goal point is outside the map or inside a blocked cell."""


class EnvConfigError(PathbenchError, ValueError):
    """An env config names a missing file, an unknown source, or a bad selection."""


class ConfigError(PathbenchError, ValueError):
    """A setting of a run (a config key or command-line override) has a value not allowed.

    The message names the key, the value and what is allowed, in one line.
    """


class MissingExtraError(PathbenchError, ImportError):
    """A feature needs an optional dependency group (``pip install "pathbench[EXTRA]"``)."""

    def __init__(self, feature: str, extra: str, module: str):
        self.extra = extra
        super().__init__(f"{feature} needs the optional package {module!r}, which is not "
                         f"installed; install it with: pip install \"pathbench[{extra}]\"")
