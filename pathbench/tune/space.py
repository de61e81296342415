"""A study's search space: one dimension per tuned planner parameter, checked against the planner.

A space is a mapping ``parameter -> spec`` (YAML order is sampling order)::

    alpha: {type: float, low: 0.5, high: 3.0}
    C:     {type: float, low: 0.1, high: 10.0, log: true}
    n_ants: {type: int, low: 5, high: 40, step: 5}
    stuck: {type: categorical, choices: [backtrack, die]}
    k:     {type: float, low: 1.1, high: 10.0, when: {seed_pheromone: true}}

``when`` makes a dimension conditional: it is sampled only when every named earlier
dimension took one of the listed values; otherwise the parameter keeps its fixed or
default value. Every bound and choice must be a value the planner accepts, so a sampled
configuration never fails the planner's own validation for a single parameter.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

from pathbench.errors import ParameterError, PathbenchError
from pathbench.planners.base import Planner


class SearchSpaceError(PathbenchError, ValueError):
    """A search-space spec is malformed or does not fit the planner."""


KINDS = ("float", "int", "categorical")
_KEYS = {"float": {"type", "low", "high", "log", "step", "when"},
         "int": {"type", "low", "high", "log", "step", "when"},
         "categorical": {"type", "choices", "when"}}
# which dimension types can drive a planner parameter of each Python type
_FITS = {float: ("float", "int", "categorical"), int: ("int", "categorical"),
         bool: ("categorical",), str: ("categorical",)}


@dataclass(frozen=True)
class Dimension:
    """One tuned parameter: its distribution and, optionally, the condition to sample it."""

    name: str
    kind: str
    low: float | int | None = None
    high: float | int | None = None
    log: bool = False
    step: float | int | None = None
    choices: tuple[Any, ...] = ()
    when: tuple[tuple[str, tuple[Any, ...]], ...] = ()

    def active(self, sampled: Mapping[str, Any]) -> bool:
        """True when every condition of ``when`` holds for the values sampled so far."""
        return all(name in sampled and sampled[name] in values for name, values in self.when)

    def suggest(self, trial: Any) -> Any:
        """Sample this dimension through an optuna trial."""
        if self.kind == "float":
            return trial.suggest_float(self.name, self.low, self.high, log=self.log, step=self.step)
        if self.kind == "int":
            return trial.suggest_int(self.name, self.low, self.high, log=self.log,
                                     step=self.step or 1)
        return trial.suggest_categorical(self.name, list(self.choices))

    def contains(self, value: Any) -> bool:
        """True when ``value`` is one this dimension can take."""
        if self.kind == "categorical":
            return value in self.choices
        return not isinstance(value, bool) and isinstance(value, int | float) and \
            self.low <= value <= self.high


@dataclass(frozen=True)
class SearchSpace:
    """The dimensions of a study, in sampling order."""

    dimensions: tuple[Dimension, ...]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(d.name for d in self.dimensions)

    def suggest(self, trial: Any) -> dict[str, Any]:
        """The values of the active dimensions for one optuna trial."""
        sampled: dict[str, Any] = {}
        for dim in self.dimensions:
            if dim.active(sampled):
                sampled[dim.name] = dim.suggest(trial)
        return sampled

    def restrict(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """``values`` (e.g. the planner defaults) cut down to the dimensions they make active."""
        out: dict[str, Any] = {}
        for dim in self.dimensions:
            if dim.active(out):
                out[dim.name] = values[dim.name]
        return out


def _fail(name: str, message: str) -> SearchSpaceError:
    return SearchSpaceError(f"search space: parameter {name!r}: {message}")


def _number(name: str, key: str, value: Any, integer: bool) -> float | int:
    ok = not isinstance(value, bool) and isinstance(value, int | float)
    if not ok or (integer and value != int(value)):
        raise _fail(name, f"{key} = {value!r} is not {'an integer' if integer else 'a number'}")
    return int(value) if integer else float(value)


def _numeric(name: str, spec: Mapping[str, Any], kind: str) -> Dimension:
    integer = kind == "int"
    for key in ("low", "high"):
        if spec.get(key) is None:
            raise _fail(name, f"type {kind!r} needs {key!r}")
    low = _number(name, "low", spec["low"], integer)
    high = _number(name, "high", spec["high"], integer)
    if not low < high:
        raise _fail(name, f"low = {low!r} must be below high = {high!r}")
    log = spec.get("log", False)
    if not isinstance(log, bool):
        raise _fail(name, f"log = {log!r} is not true or false")
    if log and low <= 0:
        raise _fail(name, f"log = true needs low > 0 (got low = {low!r})")
    step = spec.get("step")
    if step is not None:
        step = _number(name, "step", step, integer)
        if step <= 0:
            raise _fail(name, f"step = {step!r} must be positive")
        if log and (step != 1 or not integer):
            raise _fail(name, "log = true cannot be combined with a step")
    return Dimension(name, kind, low=low, high=high, log=log, step=step)


def _categorical(name: str, spec: Mapping[str, Any]) -> Dimension:
    choices = spec.get("choices")
    if isinstance(choices, str | bytes) or not isinstance(choices, list | tuple) or not choices:
        raise _fail(name, f"type 'categorical' needs a non-empty list of choices (got {choices!r})")
    for c in choices:
        if c is not None and not isinstance(c, bool | int | float | str):
            raise _fail(name, f"choice {c!r} is not a number, string, boolean or null")
    if len(set(map(repr, choices))) != len(choices):
        raise _fail(name, f"choices {list(choices)!r} repeat a value")
    return Dimension(name, "categorical", choices=tuple(choices))


def _check_against_planner(dim: Dimension, cls: type[Planner]) -> None:
    """Every bound and choice must be a value the planner accepts for this parameter."""
    param = cls.param_spec[dim.name]
    if dim.kind not in _FITS[param.kind]:
        raise _fail(dim.name, f"type {dim.kind!r} does not fit planner {cls.name!r}: it expects "
                              f"{param.allowed()}")
    values = dim.choices if dim.kind == "categorical" else (dim.low, dim.high)
    for value in values:
        try:
            param.coerce(cls.name, dim.name, value)
        except ParameterError:
            what = ("choice" if dim.kind == "categorical"
                    else "low" if value == dim.low else "high")
            raise _fail(dim.name, f"{what} = {value!r} is outside what planner {cls.name!r} allows "
                                  f"({param.allowed()})") from None


def _conditions(name: str, when: Any, earlier: Mapping[str, Dimension]) -> tuple:
    if when is None:
        return ()
    if not isinstance(when, Mapping) or not when:
        raise _fail(name, f"when = {when!r} must map earlier parameters to their value(s)")
    out = []
    for other, values in when.items():
        if other not in earlier:
            raise _fail(name, f"when refers to {other!r}, which is not an earlier parameter of "
                              f"the search space (earlier: {', '.join(earlier) or 'none'})")
        values = tuple(values) if isinstance(values, list | tuple) else (values,)
        for v in values:
            if not earlier[other].contains(v):
                raise _fail(name, f"when: {other!r} can never be {v!r}")
        out.append((str(other), values))
    return tuple(out)


def parse_space(spec: Any, cls: type[Planner],
                fixed: Mapping[str, Any] | None = None) -> SearchSpace:
    """Check a space spec against planner ``cls`` and return it; errors name the parameter."""
    if not isinstance(spec, Mapping) or not spec:
        raise SearchSpaceError(f"search space: expected a mapping parameter -> spec with at least "
                               f"one parameter (got {spec!r})")
    dims: dict[str, Dimension] = {}
    for name, item in spec.items():
        name = str(name)
        if name not in cls.param_spec:
            close = difflib.get_close_matches(name, list(cls.param_spec), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise _fail(name, f"planner {cls.name!r} has no such parameter{hint} "
                              f"(its parameters: {', '.join(sorted(cls.param_spec)) or 'none'})")
        if fixed and name in fixed:
            raise _fail(name, "it is both tuned (space) and fixed (planner.params); keep one")
        if not isinstance(item, Mapping):
            raise _fail(name, f"expected a mapping with a 'type' (got {item!r})")
        kind = item.get("type")
        if kind not in KINDS:
            raise _fail(name, f"type = {kind!r} is not allowed; expected one of "
                              f"{', '.join(map(repr, KINDS))}")
        unknown = sorted(set(item) - _KEYS[kind])
        if unknown:
            raise _fail(name, f"unknown key(s) {', '.join(map(repr, unknown))} for type {kind!r}; "
                              f"allowed: {', '.join(sorted(_KEYS[kind]))}")
        dim = _categorical(name, item) if kind == "categorical" else _numeric(name, item, kind)
        dim = replace(dim, when=_conditions(name, item.get("when"), dims))
        _check_against_planner(dim, cls)
        dims[name] = dim
    return SearchSpace(tuple(dims.values()))
