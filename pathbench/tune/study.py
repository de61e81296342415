"""One study from start to report: create or resume it, run the workers, evaluate, export, report.

Every step can run again: the study resumes from its storage, the evaluation from its
trial records, and the export and the report are rewritten from what the storage holds.
"""

from __future__ import annotations

import json
import warnings
from typing import Any

import optuna
from optuna.trial import FrozenTrial, TrialState

from pathbench import provenance
from pathbench.tune import evaluate
from pathbench.tune.config import StudyConfig, StudyConfigError
from pathbench.tune.export import planner_conf_dir, planner_config, write_config
from pathbench.tune.report import write_report
from pathbench.tune.storage import ClaimLock, claim_lock_path, open_storage
from pathbench.tune.workers import load, run_workers


def create(cfg: StudyConfig) -> optuna.Study:
    """Create the study, or load it (``load_if_exists``) after checking it is the same study."""
    with ClaimLock(claim_lock_path(cfg.storage, cfg.out_dir)):
        storage = open_storage(cfg.storage, **cfg.storage_options)
        study = optuna.create_study(study_name=cfg.name, storage=storage,
                                    directions=cfg.directions, load_if_exists=True)
        have = [d.name.lower() for d in study.directions]
        if have != cfg.directions:
            raise StudyConfigError(f"study {cfg.name!r} in {cfg.storage} has direction(s) {have}, "
                                   f"the config asks for {cfg.directions}: use another name")
        planner = study.user_attrs.get("planner")
        if planner not in (None, cfg.planner):
            raise StudyConfigError(f"study {cfg.name!r} in {cfg.storage} tunes planner "
                                   f"{planner!r}, the config names {cfg.planner!r}: use another "
                                   f"name")
        if not study.trials:  # a new study: the trials to try first
            study.set_user_attr("planner", cfg.planner)
            defaults = [cfg.space.restrict(cfg.params())] if cfg.enqueue_defaults else []
            for params in defaults + list(cfg.enqueue):
                study.enqueue_trial(params, skip_if_exists=True)
    return study


def pick_best(study: optuna.Study, cfg: StudyConfig) -> FrozenTrial | None:
    """The best complete trial; with two objectives, the Pareto trial best on the first one."""
    if not study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)):
        return None
    if not cfg.multi_objective:
        return study.best_trial
    sign = -1.0 if cfg.directions[0] == "maximize" else 1.0
    return min(study.best_trials, key=lambda t: sign * t.values[0])


def budget(cfg: StudyConfig) -> dict[str, Any]:
    """What a fair comparison must hold equal between studies."""
    def envs(s: Any) -> dict[str, Any]:
        return {"envs": list(s.names), "trials": s.trials, "base_seed": s.base_seed}

    return {"n_trials": cfg.n_trials, "train": envs(cfg.train), "heldout": envs(cfg.heldout),
            "objectives": [o.__dict__ for o in cfg.objectives],
            "failure_factor": cfg.failure_factor,
            "sampler": cfg.sampler, "pruner": cfg.pruner}


def _export(cfg: StudyConfig, best: FrozenTrial, params: dict, ev: dict) -> dict[str, str]:
    label = str(cfg.export["name"])
    text = planner_config(cfg.planner, label, params, {
        "study": cfg.name, "storage": cfg.storage, "trial": best.number,
        "objectives": [o.label for o in cfg.objectives], "train": best.values,
        "heldout_tuned": ev["heldout"]["tuned"]["values"],
        "heldout_defaults": ev["heldout"]["defaults"]["values"],
        "git_rev": provenance.git_rev()})
    out = {"study_output": str(write_config(text, cfg.out_dir, label))}
    if cfg.export.get("to_conf"):
        out["conf"] = str(write_config(text, cfg.export.get("dir") or planner_conf_dir(), label))
    return out


def run_study(cfg: StudyConfig) -> dict[str, Any]:
    """Optimise, evaluate the best parameters on held-out trials, export, report.

    Returns the result (also written as OUT/result.json).
    """
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    cfg.out_dir.mkdir(parents=True, exist_ok=True)
    create(cfg)
    ran = run_workers(cfg)
    study = load(cfg)
    best = pick_best(study, cfg)
    states = {s.name.lower(): len(study.get_trials(deepcopy=False, states=(s,)))
              for s in TrialState}
    result: dict[str, Any] = {"study": cfg.name, "planner": cfg.planner, "storage": cfg.storage,
                              "out_dir": str(cfg.out_dir), "ran_now": ran, "budget": budget(cfg),
                              "states": states}
    if best is not None:
        params = json.loads(best.user_attrs["params"])
        ev = evaluate.compare(cfg, params)
        result.update(best_trial=best.number, best_values=best.values, tuned=best.params,
                      params=params, evaluation=ev)
        exported = _export(cfg, best, params, ev)
        result.update(export=exported.get("conf", exported["study_output"]), exported=exported)
    report = write_report(study, cfg, result)
    result["report"] = str(report)
    print(f"study {cfg.name}: {result['states']['complete']} complete, "
          f"{result['states']['pruned']} pruned, {ran} run now; report: {report}")
    if best is not None:
        print(evaluate.table(cfg, result["evaluation"]).to_string(index=False))
    return result
