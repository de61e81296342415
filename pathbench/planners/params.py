"""Declared hyperparameters of a planner, and their validation.

A planner lists its hyperparameters as ``Param`` specs; ``make(name, **params)`` checks
every value against them before a planner exists, so a bad value fails with a message
naming the planner, the parameter, the value and what is allowed.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from pathbench.errors import ParameterError


@dataclass(frozen=True)
class Param:
    """One hyperparameter: its default, meaning, and allowed values.

    The type is the default's type (bool, int, float or str). ``low``/``high`` bound
    numbers (inclusive unless ``low_open``/``high_open``); ``choices`` lists allowed values.
    """

    default: Any
    doc: str
    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple[Any, ...] | None = None

    @property
    def kind(self) -> type:
        return type(self.default)

    def allowed(self) -> str:
        """Human-readable description of the allowed values."""
        if self.choices is not None:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        kinds = {bool: "true or false", int: "an integer", float: "a number", str: "a string"}
        kind = kinds[self.kind]
        if self.low is None and self.high is None:
            return kind
        lo = "-inf" if self.low is None else f"{self.low:g}"
        hi = "inf" if self.high is None else f"{self.high:g}"
        left = "(" if self.low_open or self.low is None else "["
        right = ")" if self.high_open or self.high is None else "]"
        return f"{kind} in {left}{lo}, {hi}{right}"

    def coerce(self, owner: str, name: str, value: Any) -> Any:
        """Return ``value`` converted to this parameter's type, or raise ParameterError."""
        def fail() -> ParameterError:
            return ParameterError(f"planner {owner!r}: parameter {name!r} = {value!r} is not "
                                  f"allowed; expected {self.allowed()}")

        kind = self.kind
        if kind is bool:
            if not isinstance(value, bool):
                raise fail()
        elif kind is int:
            if isinstance(value, bool) or not isinstance(value, int | float) or value != int(value):
                raise fail()
            value = int(value)
        elif kind is float:
            if (isinstance(value, bool) or not isinstance(value, int | float)
                    or not math.isfinite(value)):
                raise fail()
            value = float(value)
        elif not isinstance(value, kind):
            raise fail()
        if self.choices is not None and value not in self.choices:
            raise fail()
        if kind in (int, float):
            if self.low is not None and (value < self.low or (self.low_open and value == self.low)):
                raise fail()
            if self.high is not None and (value > self.high
                                          or (self.high_open and value == self.high)):
                raise fail()
        return value


def resolve_params(owner: str, spec: Mapping[str, Param],
                   given: Mapping[str, Any]) -> dict[str, Any]:
    """Defaults overlaid with ``given``, each value validated; unknown names are an error."""
    for name in given:
        if name not in spec:
            close = difflib.get_close_matches(name, list(spec), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            known = ", ".join(sorted(spec)) or "none"
            raise ParameterError(f"planner {owner!r} has no parameter {name!r}{hint} "
                                 f"(its parameters: {known})")
    return {name: p.coerce(owner, name, given.get(name, p.default)) for name, p in spec.items()}
