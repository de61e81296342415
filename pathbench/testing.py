"""The planner contract as a check that built-in and plugin planners alike can run.

    >>> from pathbench.testing import check_planner
    >>> report = check_planner("astar")
    >>> report.skipped
    {}

A plugin's own test suite needs one line per planner, e.g.
``def test_contract(): check_planner("my_planner")``.

``check_planner(name)`` builds the planner registered under ``name`` with its defaults and
checks, raising :class:`ContractError` (an AssertionError) naming the property that failed:

* **class attributes**: ``movement``, ``env_kinds`` and ``stochastic`` have allowed values;
* **parameters**: an unknown parameter, and for every declared parameter a value of the
  wrong type and one out of its range (or not among its choices), raise ``ParameterError``
  naming that parameter;
* **repr**: ``repr(planner)`` shows every parameter as ``name=value`` and, evaluated with
  the class in scope, gives an equal planner; ``type(p)(**p.params) == p``;
* **pickle**: ``pickle.loads(pickle.dumps(planner))`` is an equal planner (parallel runners
  send planners to worker processes).

For a planner whose ``env_kinds`` include ``static``, on small grids built here (an open
grid, a wall with a gap, start and goal off the cell centres, a wall with no gap):

* **valid paths**: every query that has a path is solved (status ``ok``), the path passes
  ``pathbench.validate_path`` from the exact start to the exact goal, and ``length`` is its
  length;
* **no path**: the query without a path returns ``success`` False and status ``no_path``
  (no exception, not ``invalid``) with an empty path of infinite length;
* **determinism**: the same seed gives the same path, length, expansions and iterations,
  on the same planner called twice, on a second planner built from the same parameters,
  on an unpickled copy, and (``fresh_process``) in a new interpreter that gets the pickled
  planner: for stochastic planners too, so every random draw must come from ``rng``.

A planner that applies only to dynamic envs (``env_kinds`` without ``static``, e.g. ``pio``)
gets the checks that do not plan; the static ones are reported in ``skipped`` with the reason.
So is determinism for a planner that declares ``repeatable = False`` (e.g. OMPL's, whose
random streams are seeded once per process and whose anytime runs stop on the clock), and
every check for one that is ``unavailable`` here (its optional dependency is missing).
:func:`check_fresh_process` runs the fresh-process replay for many planners in one interpreter.
"""

from __future__ import annotations

import math
import os
import pickle
import subprocess
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pathbench.errors import ParameterError
from pathbench.geometry import path_length
from pathbench.grid import Grid
from pathbench.planners.base import Planner, PlanResult
from pathbench.planners.params import Param
from pathbench.planners.registry import planner_class
from pathbench.validation import validate_path

MOVEMENTS = ("octile", "any_angle", "continuous")
PROPERTIES = ("class attributes", "parameters", "repr", "pickle", "valid paths", "no path",
              "determinism")
ENV_KINDS = ("static", "dynamic")


class ContractError(AssertionError):
    """A planner breaks the planner contract; the message names the planner and property."""


@dataclass(frozen=True)
class ContractReport:
    """What ``check_planner`` checked (``passed``) and left out (``skipped``: property -> why)."""

    planner: str
    passed: tuple[str, ...]
    skipped: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class _Query:
    label: str
    rows: tuple[str, ...]  # '#' blocked, '.' free; row 0 is y = 0
    start: tuple[float, float]
    goal: tuple[float, float]
    solvable: bool

    def grid(self) -> Grid:
        occ = np.array([[c == "#" for c in row] for row in self.rows], dtype=bool)
        return Grid(occ, id=f"contract-{self.label}")


QUERIES = (
    _Query("open", ("........",) * 6, (0.5, 0.5), (7.5, 5.5), True),
    _Query("wall-with-gap", ("....#.....",) * 6 + ("..........",) * 2, (1.5, 1.5), (8.5, 1.5),
           True),
    _Query("off-centre", ("........", "..##....", "..##..#.", "......#.", "........"),
           (0.2, 0.7), (7.9, 3.3), True),
    _Query("no-path", ("...#....",) * 6, (1.5, 2.5), (6.5, 2.5), False),
)


def _fail(name: str, prop: str, message: str) -> ContractError:
    return ContractError(f"planner {name!r} breaks the contract: {prop}: {message}")


def check_planner(name: str, seed: int = 0, fresh_process: bool = True,
                  params: Mapping[str, Any] | None = None) -> ContractReport:
    """Check the planner registered under ``name`` (its defaults, or these ``params``: e.g. a
    shorter time budget for an anytime planner) against the planner contract.

    Returns a :class:`ContractReport`; raises :class:`ContractError` on the first broken
    property. ``seed`` is the rng seed of every plan; ``fresh_process`` also replays the
    plans in a new interpreter (a second or two: it imports pathbench and loads the kernels).
    """
    cls = planner_class(name)
    passed: list[str] = []
    skipped: dict[str, str] = {}

    def check(prop: str, test: Callable[[], None]) -> None:
        test()
        passed.append(prop)

    if cls.unavailable:
        reason = f"unavailable: {cls.unavailable}"
        return ContractReport(name, (), {prop: reason for prop in PROPERTIES})
    try:
        planner = cls(**dict(params or {}))
    except Exception as exc:
        raise _fail(name, "defaults", f"{cls.__name__}(**{dict(params or {})}) raised "
                                      f"{exc!r}") from exc
    check("class attributes", lambda: _check_attributes(name, cls))
    check("parameters", lambda: _check_parameters(name, cls))
    check("repr", lambda: _check_repr(name, planner))
    check("pickle", lambda: _check_pickle(name, planner))
    if "static" not in cls.env_kinds:
        reason = (f"env_kinds = {cls.env_kinds}: the planner runs only on dynamic envs, "
                  f"so it is not held to static plans")
        for prop in ("valid paths", "no path", "determinism"):
            skipped[prop] = reason
        return ContractReport(name, tuple(passed), skipped)
    first = {q.label: _plan(name, planner, q, seed) for q in QUERIES}
    check("valid paths", lambda: _check_solved(name, first))
    check("no path", lambda: _check_no_path(name, first))
    if not cls.repeatable:
        skipped["determinism"] = f"repeatable = False: {cls.repeatable_note}"
        return ContractReport(name, tuple(passed), skipped)

    def determinism() -> None:
        replays = {"the same planner again": planner, "a second planner": cls(**planner.params),
                   "an unpickled copy": pickle.loads(pickle.dumps(planner))}
        for how, other in replays.items():
            _check_same(name, first, {q.label: _plan(name, other, q, seed) for q in QUERIES}, how)
        if fresh_process:
            check_fresh_process([name], seed, params)

    check("determinism", determinism)
    if not fresh_process:
        skipped["determinism in a fresh process"] = "fresh_process=False"
    return ContractReport(name, tuple(passed), skipped)


def _check_attributes(name: str, cls: type[Planner]) -> None:
    prop = "class attributes"
    if cls.movement not in MOVEMENTS:
        raise _fail(name, prop, f"movement = {cls.movement!r}; expected one of {MOVEMENTS}")
    if not cls.env_kinds or not set(cls.env_kinds) <= set(ENV_KINDS):
        raise _fail(name, prop, f"env_kinds = {cls.env_kinds!r}; expected a non-empty tuple "
                                f"of {ENV_KINDS}")
    if not isinstance(cls.stochastic, bool):
        raise _fail(name, prop, f"stochastic = {cls.stochastic!r}; expected True or False")


def _bad_values(spec: Param) -> dict[str, Any]:
    """Values ``spec`` must refuse: one of the wrong type, and ones out of range / choices."""
    kind = spec.kind
    wrong_type = {bool: "true", int: 2.5, float: "1.0", str: 1}.get(kind, object())
    bad = {"a value of the wrong type": wrong_type}
    if spec.choices is not None:
        bad["a value outside its choices"] = (f"not-{spec.choices[0]}" if kind is str
                                              else max(spec.choices) + 1)
    if kind in (int, float):
        if spec.low is not None:
            bad["a value below its range"] = kind(spec.low if spec.low_open else spec.low - 1)
        if spec.high is not None:
            bad["a value above its range"] = kind(spec.high if spec.high_open else spec.high + 1)
    return bad


def _check_parameters(name: str, cls: type[Planner]) -> None:
    prop = "parameters"

    def refused(param: str, value: Any, what: str) -> None:
        try:
            cls(**{param: value})
        except ParameterError as exc:
            if param not in str(exc):
                raise _fail(name, prop, f"{what} ({param}={value!r}) raised ParameterError "
                                        f"without naming {param!r}: {exc}") from None
            return
        except Exception as exc:
            raise _fail(name, prop, f"{what} ({param}={value!r}) raised {exc!r}, not "
                                    f"ParameterError") from exc
        raise _fail(name, prop, f"{what} ({param}={value!r}) was accepted")

    refused("no_such_parameter", 1, "an unknown parameter")
    for param, spec in cls.param_spec.items():
        for what, value in _bad_values(spec).items():
            refused(param, value, what)


def _check_repr(name: str, planner: Planner) -> None:
    prop, cls, text = "repr", type(planner), repr(planner)
    for key, value in planner.params.items():
        if f"{key}={value!r}" not in text:
            raise _fail(name, prop, f"{text} does not show {key}={value!r}")
    try:
        again = eval(text, {"__builtins__": {}}, {cls.__name__: cls})  # noqa: S307 (own repr)
    except Exception as exc:
        raise _fail(name, prop, f"{text} does not evaluate with {cls.__name__} in scope: "
                                f"{exc!r}") from exc
    if type(again) is not cls or again != planner:
        raise _fail(name, prop, f"{text} evaluates to {again!r}, not an equal planner")
    rebuilt = cls(**planner.params)
    if rebuilt != planner or hash(rebuilt) != hash(planner):
        raise _fail(name, prop, f"{cls.__name__}(**params) is not equal to {text} (or hashes "
                                f"differently): __eq__/__hash__ must compare class and params")


def _check_pickle(name: str, planner: Planner) -> None:
    try:
        copy = pickle.loads(pickle.dumps(planner))
    except Exception as exc:
        raise _fail(name, "pickle", f"{planner!r} does not pickle: {exc!r} (define the class "
                                    f"at module level, keep its state in params)") from exc
    if type(copy) is not type(planner) or copy != planner:
        raise _fail(name, "pickle", f"unpickled {copy!r} is not equal to {planner!r}")


def _plan(name: str, planner: Planner, query: _Query, seed: int) -> PlanResult:
    try:
        return planner.plan(query.grid(), query.start, query.goal, rng=seed)
    except Exception as exc:
        raise _fail(name, "valid paths" if query.solvable else "no path",
                    f"plan() on grid {query.label!r} raised {exc!r}") from exc


def _plan_all(planner: Planner, seed: int) -> dict[str, PlanResult]:
    """Every query's result."""
    return {q.label: _plan(planner.name, planner, q, seed) for q in QUERIES}


_CHILD = """
import pickle, sys
from pathbench.testing import _plan_all
planners, seed = pickle.load(sys.stdin.buffer)
sys.stdout.buffer.write(pickle.dumps([_plan_all(p, seed) for p in planners]))
"""


def check_fresh_process(names: Sequence[str], seed: int = 0,
                        params: Mapping[str, Any] | None = None) -> None:
    """The determinism check across processes, for several planners in one new interpreter.

    Each planner (defaults, or ``params`` for every one) is pickled to a new Python process
    on this ``sys.path``, plans the static contract queries there with ``seed``, and must
    match the plans made here.
    """
    planners = [planner_class(n)(**dict(params or {})) for n in names]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    label = ", ".join(repr(n) for n in names)
    try:
        done = subprocess.run([sys.executable, "-c", _CHILD], input=pickle.dumps((planners, seed)),
                              capture_output=True, env=env, timeout=600, check=False)
    except subprocess.TimeoutExpired as exc:
        raise ContractError(f"planners {label}: the fresh process did not finish in 600 s") from exc
    if done.returncode != 0:
        tail = " ".join(done.stderr.decode(errors="replace").strip().splitlines()[-1:])
        raise ContractError(f"planners {label}: the fresh process failed: {tail}")
    for name, planner, theirs in zip(names, planners, pickle.loads(done.stdout), strict=True):
        _check_same(name, _plan_all(planner, seed), theirs, "a fresh process")


def _check_solved(name: str, results: dict[str, PlanResult]) -> None:
    prop = "valid paths"
    for q in QUERIES:
        res = results[q.label]
        if not q.solvable:
            continue
        where = f"grid {q.label!r} from {q.start} to {q.goal}"
        if not res.success or res.status != "ok":
            why = res.info.get("invalid") or res.info.get("reason") or ""
            raise _fail(name, prop, f"no path on {where}, which has one (success="
                                    f"{res.success}, status={res.status!r}) {why}".rstrip())
        verdict = validate_path(q.grid(), res.path, np.array(q.start), np.array(q.goal))
        if not verdict:
            raise _fail(name, prop, f"the path on {where} fails validate_path: {verdict.reason}")
        measured = path_length(res.path)
        if not math.isclose(res.length, measured, rel_tol=1e-9, abs_tol=1e-12):
            raise _fail(name, prop, f"length = {res.length!r} on {where}, but the path is "
                                    f"{measured!r} long")


def _check_no_path(name: str, results: dict[str, PlanResult]) -> None:
    for q in QUERIES:
        res = results[q.label]
        if q.solvable:
            continue
        if res.success or res.status != "no_path":
            raise _fail(name, "no path", f"grid {q.label!r} has no path from {q.start} to "
                                         f"{q.goal}, but success={res.success}, "
                                         f"status={res.status!r}; expected False, 'no_path'")
        if len(res.path) or res.length != math.inf:
            raise _fail(name, "no path", f"a failure on {q.label!r} must have an empty path "
                                         f"of infinite length, got {len(res.path)} points, "
                                         f"length {res.length!r}")


def _check_same(name: str, first: dict[str, PlanResult], again: dict[str, PlanResult],
                how: str) -> None:
    for label, a in first.items():
        b = again[label]
        fields = {"success": (a.success, b.success), "status": (a.status, b.status),
                  "length": (a.length, b.length), "expansions": (a.expansions, b.expansions),
                  "iterations": (a.iterations, b.iterations)}
        differ = [k for k, (x, y) in fields.items() if x != y]
        if not np.array_equal(a.path, b.path):
            differ.append("path")
        if differ:
            shown = ", ".join(f"{k} {fields[k][0]!r} vs {fields[k][1]!r}" if k in fields
                              else "path" for k in differ)
            raise _fail(name, "determinism", f"the same seed on grid {label!r} gave a "
                                             f"different result on {how}: {shown}")
