"""A whole job config (conf/config.yaml composed with its groups), checked before any trial."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from pathbench.settings import checks
from pathbench.settings.env import EnvSettings, check_env
from pathbench.settings.memory import check_memory
from pathbench.settings.planner import PlannerSettings, check_planner
from pathbench.settings.runner import RunnerSettings, check_runner

# global_planner: the global stage every pipeline planner reads (conf/experiment/paper_dynamic)
TOP_KEYS = ("planner", "env", "runner", "seed", "smooth", "global_planner")
SMOOTHING = ("none", "bspline")


@dataclass(frozen=True)
class JobSettings:
    """A checked job config."""

    planner: PlannerSettings
    env: EnvSettings
    runner: RunnerSettings
    seed: int
    smooth: str


def check_job(cfg: Mapping[str, Any]) -> JobSettings:
    """Check every key of a resolved job config (a plain mapping, without ``hydra``), and the
    memory the job's process would take (``runner.memory_limit_mb``).

    Raises a ConfigError (or another PathbenchError) whose one-line message names the key,
    the value and what is allowed.
    """
    checks.known_keys("", {k: v for k, v in cfg.items() if k != "hydra"}, TOP_KEYS)
    for group in ("planner", "env", "runner"):
        checks.mapping(group, cfg.get(group))
    runner = check_runner(cfg["runner"])
    env = check_env(cfg["env"])
    job = JobSettings(
        planner=check_planner(cfg["planner"]), env=env, runner=runner,
        seed=checks.integer("seed", cfg.get("seed", 0), low=0),
        smooth=checks.choice("smooth", cfg.get("smooth", "none"), SMOOTHING))
    check_memory(env, runner)
    return job
