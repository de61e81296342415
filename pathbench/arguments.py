"""The command line before Hydra sees it: ``planner=all`` / ``env=all`` become the comma
list of every option (with ``--config-dir DIR``, DIR's options too; planners unavailable
here left out with a notice), a comma list turns on ``-m``, and third-party planners without
a yaml get a default config. Used by ``pathbench`` (cli.py) and its dry run (dry_run.py)."""

from __future__ import annotations

import sys
from pathlib import Path

from pathbench.resources import config_dir
from pathbench.settings.compose import config_dir_argument


def group_options(group: str, user_dir: str | None = None) -> list[str]:
    """Option names of a config group: its yaml files (and those of ``user_dir``, the
    ``--config-dir``), plus registered planners without one."""
    dirs = [config_dir()] + ([Path(user_dir)] if user_dir else [])
    names = {p.stem for d in dirs for p in (d / group).glob("*.yaml")}
    if group == "planner":
        from pathbench.planners import list_planners

        names |= set(list_planners())
    return sorted(names)


def _runnable(group: str, names: list[str]) -> list[str]:
    """``names`` without the planners that are unavailable here (one notice line names them)."""
    if group != "planner":
        return names
    from pathbench.planners import planner_class

    missing = {}
    for name in names:
        try:
            reason = planner_class(name).unavailable
        except Exception:  # a yaml of an unregistered planner: its job reports it
            reason = ""
        if reason:
            missing[name] = reason
    for reason in dict.fromkeys(missing.values()):
        left_out = ", ".join(n for n, r in missing.items() if r == reason)
        print(f"pathbench: planner=all leaves out {left_out}: {reason}", file=sys.stderr)
    return [n for n in names if n not in missing]


def expand_arguments(argv: list[str]) -> list[str]:
    """Replace ``planner=all`` / ``env=all`` by every option (those of ``--config-dir`` too:
    a tuned config joins ``all`` only where its folder is on the search path); add ``-m``
    for comma lists."""
    out, sweep = [], False
    user_dir = config_dir_argument(argv)
    for arg in argv:
        key, eq, value = arg.partition("=")
        if eq and key in ("planner", "env"):
            if value == "all":
                value = ",".join(_runnable(key, group_options(key, user_dir)))
            sweep |= "," in value
            arg = f"{key}={value}"
        out.append(arg)
    if sweep and not {"-m", "--multirun"} & set(out):
        out.insert(0, "-m")
    return out


def register_plugin_planner_configs() -> None:
    """Give third-party planners without a yaml a default config in the planner group."""
    from hydra.core.config_store import ConfigStore

    from pathbench.planners import list_planners, planner_class

    have = {p.stem for p in (config_dir() / "planner").glob("*.yaml")}
    store = ConfigStore.instance()
    for name in list_planners():
        if name not in have:
            defaults = {k: p.default for k, p in planner_class(name).param_spec.items()}
            store.store(group="planner", name=name, node={"name": name, "params": defaults})
