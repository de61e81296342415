"""Bad settings through the real command: exit status 2, one line naming the key and what is
allowed, no traceback, nothing run and no folder made.

Every case runs the console script's ``main()`` with its command line (``sys.argv``) in one
fresh interpreter (`_run_cases`), so the imports are paid once; a few cases also run as
separate ``python -m pathbench`` processes, to check the process's own exit status and stderr.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from pathbench.resources import config_dir

# (command line, text the error must contain: the key and what is allowed)
BAD_SETTINGS = [
    (["runner.timeout_s=-1"], ["runner.timeout_s = -1", "null for no limit"]),
    (["runner.timeout_s=abc"], ["runner.timeout_s = 'abc'", "a number of seconds > 0"]),
    (["runner.timeout_s=0"], ["runner.timeout_s = 0", "null for no limit"]),
    (["runner.backend=nosuch"], ["runner.backend = 'nosuch'", "'local', 'sequential'"]),
    (["runner.trials=abc"], ["runner.trials = 'abc'", "an integer >= 1"]),
    (["runner.trials=-1"], ["runner.trials = -1", "an integer >= 1"]),
    (["runner.trials=0"], ["runner.trials = 0", "an integer >= 1"]),
    (["runner.trials=2.5"], ["runner.trials = 2.5", "an integer >= 1"]),
    (["seed=abc"], ["seed = 'abc'", "an integer >= 0"]),
    (["seed=-1"], ["seed = -1", "an integer >= 0"]),
    (["env.select.n=-1"], ["env.select.n = -1", "an integer >= 1"]),
    (["env.select.buckets=[1]"], ["env.select.buckets = [1]", "[low, high]"]),
    (["env.kind=nosuch"], ["env.kind = 'nosuch'", "'static', 'dynamic'"]),
    (["runner.n_jobs=0"], ["runner.n_jobs = 0", "'auto', an integer >= 1, or -1"]),
    (["runner.timing=fast"], ["runner.timing = 'fast'", "'shared', 'isolated'"]),
    (["runner.anyangle_max_cells=-5"], ["runner.anyangle_max_cells = -5", "an integer >= 0"]),
    (["+runner.trails=2"], ["runner.trails", "did you mean 'trials'", "memory_limit_mb"]),
    (["runner=dask"], ["runner.scheduler is required", "tcp://HOST:8786"]),
    (["env=random", "env.params.width=100000", "env.params.height=100000"],
     ["runner.memory_limit_mb = 8192", "10,000,000,000 map cells", "env.params.width/height"]),
    (["runner.trials=100000000"], ["runner.memory_limit_mb = 8192", "100,000,000 trials"]),
    (["runner.memory_limit_mb=0"], ["runner.memory_limit_mb = 0", "> 0"]),
    (["runner.max_memory_gb=8"],
     ["runner.max_memory_gb = 8", "replaced by runner.memory_limit_mb"]),
    (["+planner.label=../x"], ["planner.label = '../x'", "no '..'"]),
    (["smooth=cubic"], ["smooth = 'cubic'", "'none', 'bspline'"]),
    (["env=random", "+env.params.widht=3"], ["env.params.widht", "did you mean 'width'"]),
    (["env=dyn_env1", "env.dynamic.dt=-1"], ["env.dynamic.dt = -1", "(0, inf]"]),
    (["planner=astar", "+planner.params.n_ants=-3"],
     ["planner.params", "planner 'astar' has no parameter 'n_ants'"]),
    # a key not in the config, without the '+' Hydra asks for: the same checks' line
    (["runner.trails=2"], ["runner.trails", "did you mean 'trials'", "memory_limit_mb"]),
    (["planner=aco", "planner.params.n_ant=5"],
     ["planner 'aco' has no parameter 'n_ant'", "did you mean 'n_ants'"]),
    (["-m", "planner=astar,aco", "planner.params.n_ant=5"],
     ["in the job planner=astar", "planner 'astar' has no parameter 'n_ant'"]),
    (["env=random", "env.params.widht=3"], ["env.params.widht", "did you mean 'width'"]),
    (["planner=astr"], ["Could not find 'planner/astr'", "astar"]),
    (["env=env9"], ["Could not find 'env/env9'", "env1"]),
    (["env=movingai", "env.map=/no/such.map"],
     ["env.map = '/no/such.map': no such file", "a MovingAI .map file"]),
    (["env=movingai", "env.select.mode=most"],
     ["env.select.mode = 'most' is not allowed", "'all', 'first'"]),
    (["-m", "planner=astar,dijkstra", "seed=-1"], ["seed = -1"]),
]

# A generator's own check runs when the job builds its env: Hydra has made the job's folder
# by then (no trial runs); these cases run with their own hydra.run.dir / hydra.sweep.dir.
BAD_IN_A_JOB = [
    (["env=random", "env.params.density=1.5"],
     ["uniform_random: density=1.5 is outside the allowed range [0, 1)"]),
]
CASES = BAD_SETTINGS + BAD_IN_A_JOB

DRIVER = textwrap.dedent("""
    import contextlib, io, json, sys
    from pathbench.cli import main

    results = []
    for argv in json.loads(sys.argv[1]):
        sys.argv = ["pathbench", *argv]
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                main()
                code = 0
            except SystemExit as exc:
                code = exc.code
            except BaseException as exc:  # escaped main(): what a user would see as a traceback
                code, _ = repr(exc), err.write("Traceback (escaped main)")
        results.append({"code": code, "stderr": err.getvalue()})
    print(json.dumps(results))
""")


def _where(tmp: Path) -> list[str]:
    return [f"hydra.run.dir={tmp / 'run'}", f"hydra.sweep.dir={tmp / 'sweep'}"]


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> tuple[list[dict], Path]:
    """Every case of CASES through ``pathbench.cli.main`` in one fresh process."""
    tmp = tmp_path_factory.mktemp("bad_settings")
    cases = [[*argv, *_where(tmp)] for argv, _ in BAD_SETTINGS]
    cases += [[*argv, *_where(tmp / "in_a_job")] for argv, _ in BAD_IN_A_JOB]
    proc = subprocess.run([sys.executable, "-c", DRIVER, json.dumps(cases)], cwd=tmp,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1]), tmp


@pytest.mark.parametrize(("index", "argv", "expected"),
                         [(i, a, e) for i, (a, e) in enumerate(CASES)],
                         ids=[" ".join(a) for a, _ in CASES])
def test_bad_setting_exits_2_with_one_line(results, index, argv, expected):
    found, _ = results
    res = found[index]
    assert res["code"] == 2, res
    assert "Traceback" not in res["stderr"]
    # a job's own check fails after the run began: a cold numba cache's compile notice
    # (pathbench.jit_cache) may stand before the error
    lines = [line for line in res["stderr"].strip().splitlines()
             if not line.startswith("compiling kernels (first run only")]
    assert len(lines) == 1 and lines[0].startswith("pathbench: error: "), res["stderr"]
    for text in expected:
        assert text in lines[0]


def test_no_bad_setting_made_a_job_folder_or_ran_a_trial(results):
    _, tmp = results
    assert not (tmp / "run").exists() and not (tmp / "sweep").exists()
    assert not list(tmp.rglob("trials.parquet"))


def _pathbench(*args: str, cwd: Path, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pathbench", *args], cwd=cwd,
                          env={**os.environ, **(env or {})}, capture_output=True, text=True,
                          timeout=600)


@pytest.mark.parametrize("argv", [["runner.timeout_s=0"], ["env.select.n=-1"], ["runner=dask"],
                                  ["env=env9"]])
def test_bad_setting_as_its_own_process(tmp_path, argv):
    res = _pathbench(*argv, *_where(tmp_path), cwd=tmp_path)
    assert res.returncode == 2
    assert res.stderr.startswith("pathbench: error: ") and len(res.stderr.splitlines()) == 1
    assert not (tmp_path / "run").exists()


def test_hydra_full_error_shows_the_traceback(tmp_path):
    res = _pathbench("seed=-1", *_where(tmp_path), cwd=tmp_path, env={"HYDRA_FULL_ERROR": "1"})
    assert res.returncode != 0
    assert "Traceback" in res.stderr and "ConfigError: seed = -1" in res.stderr


def test_a_label_with_dotdot_in_a_multirun_fails_before_any_job(tmp_path):
    """A user's planner config whose label would put a job folder outside the sweep folder."""
    conf = tmp_path / "user_conf" / "planner"
    conf.mkdir(parents=True)
    (conf / "escape.yaml").write_text("name: astar\nlabel: ../../escaped\nparams: {}\n")
    res = _pathbench(f"--config-dir={tmp_path / 'user_conf'}", "planner=astar,escape",
                     "env=env1", *_where(tmp_path), cwd=tmp_path)
    assert res.returncode == 2
    assert res.stderr.strip() == (
        "pathbench: error: in the job planner=escape: planner.label = '../../escaped' is not "
        "allowed; expected a name of up to 100 letters, digits and _ . + - (not starting with "
        ". + -, no '..', no / or \\)")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["user_conf"]


@pytest.mark.parametrize(("module", "expected"), [
    ("pathbench", ["examples:", "pathbench planner=astar env=env1", "planner:", "astar",
                   "env1", "experiment:", "paper_static", "--hydra-help", "A config is code",
                   "--dry-run", "pathbench list planners", "pathbench describe aco"]),
    ("pathbench.tune", ["examples:", "study:", "tiny", "sampler:", "tpe", "--export",
                        "--hydra-help", "A config is code"]),
    ("pathbench.report.cli", ["examples:", "pathbench-report SWEEP --no-figures", "--paper"]),
])
def test_help_of_every_command(tmp_path, module, expected):
    res = subprocess.run([sys.executable, "-m", module, "--help"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    assert "Traceback" not in res.stderr + res.stdout
    for text in expected:
        assert text in res.stdout


def test_pathbench_help_lists_every_option_of_every_group():
    from pathbench.cli import group_options, help_text

    text = " ".join(help_text().split())
    for group in ("planner", "env", "runner", "experiment"):
        assert ", ".join(group_options(group)) in text


def test_own_conf_is_untouched_by_bad_export_names(tmp_path):
    own = config_dir() / "config.yaml"
    before = own.read_bytes()
    res = subprocess.run([sys.executable, "-m", "pathbench.tune", "study=tiny",
                          "export.name=../config", "--export", f"hydra.run.dir={tmp_path / 't'}"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert res.returncode == 2
    assert res.stderr.startswith("pathbench-tune: error: export.name = '../config' is not allowed")
    assert own.read_bytes() == before and not (tmp_path / "t").exists()


def test_an_error_inside_a_multirun_job_is_one_line_naming_the_job(tmp_path):
    """A generator's own check (room_size against this map) runs when the job builds its env."""
    res = _pathbench("planner=astar,dijkstra", "env=rooms", "env.params.room_size=100",
                     *_where(tmp_path), cwd=tmp_path)
    assert res.returncode == 2
    errors = [line for line in res.stderr.splitlines() if "error" in line]
    assert errors and all(e.startswith("pathbench: error: job #") for e in errors)
    assert "room_size=100 is outside the allowed range [1, 64]" in errors[0]
    assert "Traceback" not in res.stderr and not list(tmp_path.rglob("trials.parquet"))
