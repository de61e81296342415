"""``pathbench list planners|envs|experiments`` and ``pathbench describe NAME``.

Planners are described from the registry (pathbench.planners.registry): the class
docstring and its ``param_spec``, each parameter with its default, the values allowed and
its doc, so the text cannot drift from what ``make`` checks. Envs and experiments are
their config files (conf/env, conf/experiment, and the ``--config-dir`` folder's), whose
first comment says what they are.
"""

from __future__ import annotations

import argparse
import inspect
import textwrap
from pathlib import Path

from omegaconf import OmegaConf

from pathbench.errors import ConfigError
from pathbench.resources import config_dir

GROUPS = {"planners": "planner", "envs": "env", "experiments": "experiment"}
WIDTH = 100


def config_files(group: str, user_dir: str | None = None) -> dict[str, Path]:
    """Option name -> yaml file of a config group; a ``--config-dir`` file wins, as in Hydra."""
    dirs = [config_dir()] + ([Path(user_dir)] if user_dir else [])
    return {p.stem: p for d in dirs for p in sorted((d / group).glob("*.yaml"))}


def first_comment(path: Path) -> str:
    """The first comment paragraph of a config file, as one line."""
    lines = []
    for line in path.read_text().splitlines():
        text = line.strip()
        if not text.startswith("#") or text.startswith("# @package"):
            if lines:
                break
            continue
        if text.lstrip("# ").startswith(("pathbench ", "pathbench-")):  # an example command
            break
        lines.append(text.lstrip("# "))
    return " ".join(lines)


def summary_line(cls: type) -> str:
    """The first paragraph of a planner's docstring, as one line."""
    doc = inspect.getdoc(cls) or ""
    return " ".join(doc.split("\n\n")[0].split())


def _row(name: str, what: str, width: int) -> str:
    return textwrap.fill(what, WIDTH, initial_indent=f"  {name:<{width}}  ",
                         subsequent_indent=" " * (width + 4))


def list_planners(user_dir: str | None = None) -> str:
    """Every registered planner and every derived planner config (``label``: e.g. tuned)."""
    from pathbench.planners import list_planners as registered
    from pathbench.planners import planner_class

    names = registered()
    derived = {}
    for name, path in config_files("planner", user_dir).items():
        cfg = OmegaConf.load(path)
        if name not in names and cfg.get("label"):
            derived[name] = f"{cfg.name} with its own parameters ({path})"
    width = max(map(len, [*names, *derived]))
    lines = ["planners (pathbench planner=NAME; parameters: pathbench describe NAME):"]
    for name in names:
        cls = planner_class(name)
        lines.append(_row(name, f"[{cls.movement}; {', '.join(cls.env_kinds)}] "
                                f"{summary_line(cls)}", width))
    if derived:
        lines.append("planner configs of a registered planner (label = the file's name):")
        lines += [_row(name, what, width) for name, what in sorted(derived.items())]
    return "\n".join(lines)


def list_configs(group: str, user_dir: str | None = None) -> str:
    """Every option of a config group with its first comment."""
    files = config_files(group, user_dir)
    width = max(map(len, files), default=0)
    head = {"env": "envs (pathbench env=NAME; its keys: pathbench describe NAME):",
            "experiment": "experiments (pathbench -m experiment=NAME):"}[group]
    return "\n".join([head, *(_row(n, first_comment(p), width) for n, p in files.items())])


def describe_planner(name: str, user_dir: str | None = None) -> str:
    """A planner's docstring and its parameters (default, allowed values, doc); for a
    derived config (``label``), the values it sets."""
    from pathbench.planners import planner_class

    files = config_files("planner", user_dir)
    values: dict = {}
    algorithm = name
    if name in files:
        cfg = OmegaConf.to_container(OmegaConf.load(files[name]))
        algorithm = str(cfg.get("name", name))
        if cfg.get("label"):
            values = dict(cfg.get("params") or {})
    cls = planner_class(algorithm)  # UnknownPlannerError: one line, "did you mean"
    lines = [f"{name}" + (f" ({algorithm} with the values of {files[name]})" if values else ""),
             f"  movement: {cls.movement}; envs: {', '.join(cls.env_kinds)}; "
             f"stochastic: {'yes' if cls.stochastic else 'no'}", ""]
    lines += ["  " + line for line in (inspect.getdoc(cls) or "").splitlines()]
    spec = cls.param_spec
    lines += ["", f"parameters (planner.params.NAME=VALUE){':' if spec else ': none'}"]
    width = max(map(len, spec), default=0)
    for key, p in spec.items():
        given = f" -> {values[key]!r} here" if key in values and values[key] != p.default else ""
        lines.append(f"  {key:<{width}}  default {p.default!r}{given}; {p.allowed()}")
        lines.append(textwrap.fill(p.doc, WIDTH, initial_indent=" " * (width + 4),
                                   subsequent_indent=" " * (width + 4)))
    return "\n".join(lines)


def describe(name: str, user_dir: str | None = None) -> str:
    """A planner (see describe_planner), or an env or experiment config as its file."""
    from pathbench.errors import UnknownPlannerError

    for group in ("env", "experiment"):
        files = config_files(group, user_dir)
        if name in files and name not in config_files("planner", user_dir):
            return f"{group} {name} ({files[name]}):\n\n{files[name].read_text()}"
    try:
        return describe_planner(name, user_dir)
    except UnknownPlannerError as exc:
        raise UnknownPlannerError(f"{exc}; nor is it an env or experiment (pathbench list "
                                  f"envs, pathbench list experiments)") from None


def _arguments(command: str, argv: list[str]) -> argparse.Namespace:
    """The command's arguments; a ``--config-dir`` that is no folder is a ConfigError."""
    args = _parser(command).parse_args(argv)
    if args.config_dir and not Path(args.config_dir).is_dir():
        raise ConfigError(f"--config-dir = {args.config_dir!r}: no such folder")
    return args


def _parser(command: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=f"pathbench {command}")
    if command == "list":
        p.add_argument("what", choices=sorted(GROUPS), help="what to list")
    else:
        p.add_argument("name", help="a planner, env or experiment")
    p.add_argument("--config-dir", "-cd", default=None, help="also your config folder's files")
    return p


def list_command(argv: list[str]) -> int:
    """``pathbench list planners|envs|experiments [--config-dir DIR]``."""
    args = _arguments("list", argv)
    group = GROUPS[args.what]
    print(list_planners(args.config_dir) if group == "planner"
          else list_configs(group, args.config_dir))
    return 0


def describe_command(argv: list[str]) -> int:
    """``pathbench describe NAME [--config-dir DIR]``."""
    args = _arguments("describe", argv)
    print(describe(args.name, args.config_dir))
    return 0
