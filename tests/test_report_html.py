"""The results browser (``pathbench-report SWEEP --html``) on a real small sweep, loaded in a
real headless Chromium (tests/headless.py): no console error, the filters and the sort change
the rows, a trial view draws the trial's path on its map in world coordinates."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from headless import CHROMIUM, Browser
from omegaconf import OmegaConf
from test_report_e2e import _job, _tiny

from pathbench.analysis.sweep import load
from pathbench.report import cli, html

CONF = Path(__file__).resolve().parent.parent / "conf" / "env"
STATIC = 12  # trials on the static env "tiny"; 2 more on dyn_env1
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="chromium is not installed: apt-get install chromium "
                             "(.ci/run installs it)")


@pytest.fixture(scope="module")
def sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("sweep")
    _job(root, "0_astar_tiny", "astar", _tiny(16), trials=3)
    _job(root, "1_theta_star_tiny", "theta_star", _tiny(16), trials=3)
    dynamic = OmegaConf.to_container(OmegaConf.load(CONF / "dyn_env1.yaml"))
    _job(root, "2_astar_dyn_env1", "astar", dynamic, trials=2)
    assert cli.main([str(root), "--html"]) == 0
    return root


@pytest.fixture(scope="module")
def index(sweep: Path) -> Path:
    return sweep / "report" / "index.html"


def page_data(index: Path) -> dict:
    text = index.read_text(encoding="utf-8")
    found = re.search(r'<script id="pathbench-data" type="application/json">(.*?)</script>',
                      text, re.S)
    assert found is not None
    return json.loads(found.group(1))


def test_the_page_is_self_contained(index: Path):
    text = index.read_text(encoding="utf-8")
    assert "Content-Security-Policy" in text and "default-src 'none'" in text
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//)""", text)
    assert "<script src" not in text and "<link" not in text
    data = page_data(index)
    assert len(data["trials"]["rows"]) == STATIC + 2 and len(data["paths"]) == STATIC + 2
    assert {t["name"] for t in data["tables"]} >= {"summary", "failures", "pairwise"}
    assert data["figures"] and all(f["png"] for f in data["figures"])
    assert f"at most {html.TRIALS_SHOWN} per env, planner and status" in data["bound"]


def test_without_html_no_page_is_written(sweep: Path, tmp_path: Path):
    assert cli.main([str(sweep), "--out", str(tmp_path / "r"), "--no-figures"]) == 0
    assert not (tmp_path / "r" / "index.html").exists()


def test_the_trials_on_the_page_are_a_bounded_seeded_sample(sweep: Path):
    t = load(sweep).trials
    n = html.TRIALS_SHOWN + 37
    big = pd.concat([t.iloc[[0]]] * n + [t.iloc[[1]]] * 5, ignore_index=True)
    big["status"] = ["ok"] * n + ["timeout"] * 5
    big["trial"] = np.arange(len(big))
    shown = html.shown_trials(big)
    assert shown.groupby("status").size().to_dict() == {"ok": html.TRIALS_SHOWN, "timeout": 5}
    assert shown.index.equals(html.shown_trials(big).index)  # the same sample every time


@pytest.fixture(scope="module")
def browser(index: Path):
    with Browser() as b:
        b.open(index.as_uri())
        yield b


def rows(b: Browser, table: str) -> list[list[str]]:
    return b.js(f"[...document.querySelectorAll('#table-{table} tbody tr')]"
                ".map(tr => [...tr.cells].map(td => td.textContent))")


def choose(b: Browser, table: str, column: str, value: str) -> None:
    b.js(f"(() => {{ const s = document.getElementById('filter-{table}-{column}'); "
         f"s.value = {json.dumps(value)}; s.dispatchEvent(new Event('change')); }})()")


@needs_chromium
def test_the_page_loads_without_console_errors_and_filters(browser: Browser, index: Path):
    assert browser.errors == []
    data = page_data(index)
    columns = data["trials"]["columns"]
    assert len(rows(browser, "trials")) == STATIC + 2 and len(rows(browser, "summary")) == 3
    choose(browser, "trials", "env", "tiny")
    assert len(rows(browser, "trials")) == STATIC
    choose(browser, "trials", "planner", "astar")
    shown = rows(browser, "trials")
    assert len(shown) == 6 and {r[columns.index("planner")] for r in shown} == {"astar"}
    maps = sorted({r[columns.index("map_id")] for r in shown})
    choose(browser, "trials", "map_id", maps[0])
    assert len(rows(browser, "trials")) == 3
    assert browser.js("document.getElementById('count-trials').textContent") == "3 of 14 rows"
    for column in ("env", "planner", "map_id"):
        choose(browser, "trials", column, "(all)")
    choose(browser, "trials", "status", "collided")
    assert {r[columns.index("env")] for r in rows(browser, "trials")} <= {"dyn_env1"}
    choose(browser, "trials", "status", "(all)")
    choose(browser, "summary", "planner", "theta_star")
    assert [r[1] for r in rows(browser, "summary")] == ["theta_star"]
    choose(browser, "summary", "planner", "(all)")
    assert len(rows(browser, "trials")) == STATIC + 2
    assert browser.errors == []


@needs_chromium
def test_a_click_on_a_column_sorts_the_rows(browser: Browser, index: Path):
    c = page_data(index)["trials"]["columns"].index("length")
    header = f"document.querySelector('#table-trials th[data-column=\"{c}\"]').click()"
    browser.js(header)
    up = [float(r[c]) for r in rows(browser, "trials")]
    browser.js(header)
    down = [float(r[c]) for r in rows(browser, "trials")]
    assert up == sorted(up) and down == sorted(up, reverse=True) and up[0] < up[-1]
    assert browser.errors == []


def click(b: Browser, i: int) -> None:
    """Click the trials table's row of data row ``i``."""
    b.js(f"document.querySelector('#table-trials tbody tr[data-row=\"{i}\"]').click()")


def _pixels(b: Browser, points: list[tuple[float, float]]) -> list[list[int]]:
    """The canvas's RGB at ``points`` (canvas pixels), read back once."""
    return b.js(f"(() => {{ const c = document.getElementById('trial-canvas'); "
                f"const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; "
                f"return {json.dumps([[int(x), int(y)] for x, y in points])}"
                f".map(([x, y]) => [...d.slice(4 * (y * c.width + x), 4 * (y * c.width + x) + 3)]);"
                f" }})()")


@needs_chromium
def test_a_trial_view_draws_its_path_on_its_map(browser: Browser, index: Path):
    data = page_data(index)
    first = [r[0] for r in data["trials"]["rows"]].index("tiny")  # a static trial
    click(browser, first)
    i = int(browser.js("document.getElementById('trial-canvas').dataset.trial"))
    assert i == first
    scale = int(browser.js("document.getElementById('trial-canvas').dataset.scale"))
    scene = data["scenes"][data["scene"][i]]
    grid = data["maps"][scene["map"]]
    size = browser.js("[document.getElementById('trial-canvas').width, "
                      "document.getElementById('trial-canvas').height]")
    assert size == [grid["width"] * scale, grid["height"] * scale]
    xs, ys = data["paths"][i]
    assert [xs[0], ys[0]] == pytest.approx(scene["start"])  # the path starts at the start
    colour = data["colours"][data["trials"]["rows"][i][data["trials"]["columns"].index("planner")]]
    rgb = [int(colour[k:k + 2], 16) for k in (1, 3, 5)]
    k = len(xs) // 2  # halfway along a middle segment, away from the start and goal discs
    mid = ((xs[k - 1] + xs[k]) / 2 * scale, (ys[k - 1] + ys[k]) / 2 * scale)
    occ = np.unpackbits(np.frombuffer(__import__("base64").b64decode(grid["blocked"]), np.uint8),
                        count=grid["width"] * grid["height"]).reshape(grid["height"], -1)
    assert np.array_equal(occ.astype(bool), load(index.parent.parent).maps[
        (data["trials"]["rows"][i][0], int(data["trials"]["rows"][i][2]))].occupancy)
    path = np.column_stack([xs, ys])
    far = [(c, r) for r, c in zip(*np.nonzero(occ), strict=True)
           if np.min(np.hypot(*(path - (c + 0.5, r + 0.5)).T)) > 1.5]
    c, r = far[0]  # a blocked cell away from the path: dark, at its centre
    on_path, blocked = _pixels(browser, [mid, ((c + 0.5) * scale, (r + 0.5) * scale)])
    assert on_path == pytest.approx(rgb, abs=8) and blocked == [58, 58, 58]
    info = browser.js("document.getElementById('trial-info').textContent")
    assert f"{len(xs)} points" in info
    assert browser.errors == []


@needs_chromium
def test_a_dynamic_trial_view_draws_its_moving_obstacles(browser: Browser, index: Path):
    data = page_data(index)
    i = [r[0] for r in data["trials"]["rows"]].index("dyn_env1")
    obstacles = data["obstacles"][i]
    assert len(obstacles) == 1 and len(obstacles[0]["track"][0]) == html.TRACK_POINTS
    assert obstacles[0]["radius"] == pytest.approx(1.0)  # dyn_env1's one disc
    click(browser, i)
    text = browser.js("document.getElementById('trial-obstacles').textContent")
    assert text.startswith("1 moving obstacle(s)") and f"{obstacles[0]['gap']:.2f}" in text
    assert all(o is None for o, r in zip(data["obstacles"], data["trials"]["rows"], strict=True)
               if r[0] == "tiny")
    assert browser.errors == []


@needs_chromium
@pytest.mark.slow
def test_a_screenshot_of_the_page_shows_tables_and_the_trial_view(browser: Browser,
                                                                  tmp_path: Path):
    browser.js("document.querySelector('#table-trials tbody tr').click()")
    browser.js("document.getElementById('section-trials').scrollIntoView()")
    shot = tmp_path / "page.png"
    browser.screenshot(str(shot))
    from matplotlib.image import imread

    image = imread(shot)
    assert image.shape[:2] == (1000, 1400)
    assert len(np.unique(image.reshape(-1, image.shape[2]), axis=0)) > 50  # not a blank page
