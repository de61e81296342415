"""Read and write the MovingAI grid benchmark formats: ``.map`` maps and ``.scen`` scenarios.

Formats as published by Sturtevant, "Benchmarks for Grid-Based Pathfinding", IEEE TCIAIG
4(2):144-148, 2012 (https://movingai.com/benchmarks/formats.html). Real files carry a few
quirks that the readers accept: CRLF line endings, text appended after the map rows or
after the last scenario (arena's citation block), tab- or space-separated scenario fields,
and a map column that holds a path (``maps/dao/den520d.map``) or a bare name.
Every malformed file raises :class:`~pathbench.errors.MapFormatError` naming file and line.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pathbench.errors import MapFormatError
from pathbench.grid import Grid

PASSABLE = ".GS"
BLOCKED = "@OTW"
HEADER = "expected the header lines 'type octile', 'height H', 'width W', 'map'"
SCENARIO_FIELDS = ("bucket", "map", "width", "height", "start_x", "start_y",
                   "goal_x", "goal_y", "optimal_length")

# Byte -> 0 (passable), 1 (blocked) or -1 (not a map character).
_CELL_CODE = np.full(256, -1, dtype=np.int8)
_CELL_CODE[[ord(c) for c in PASSABLE]] = 0
_CELL_CODE[[ord(c) for c in BLOCKED]] = 1
_INTEGER = re.compile(r"[+-]?[0-9]+")


@dataclass(frozen=True)
class Scenario:
    """One MovingAI query: start and goal cells and the published optimal octile length.

    ``index`` is the 0-based order of the scenario in its file. ``optimal_length_text`` is
    the length exactly as printed, so tests can compare at the file's printed precision.
    """

    index: int
    bucket: int
    map_name: str
    map_width: int
    map_height: int
    start_cell: tuple[int, int]
    goal_cell: tuple[int, int]
    optimal_length: float
    optimal_length_text: str

    @property
    def start(self) -> np.ndarray:
        """World coordinates of the start: the centre of ``start_cell``."""
        return Grid.centre(self.start_cell)

    @property
    def goal(self) -> np.ndarray:
        """World coordinates of the goal: the centre of ``goal_cell``."""
        return Grid.centre(self.goal_cell)


def _read_lines(path: Path) -> list[str]:
    """The file's lines without line endings (LF, CRLF or CR)."""
    with open(path, encoding="latin-1", newline=None) as f:
        text = f.read()
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def _next_nonblank(lines: list[str], i: int) -> int:
    while i < len(lines) and not lines[i].strip():
        i += 1
    return i


def _positive_int(path: Path, line: int, name: str, tokens: list[str]) -> int:
    if len(tokens) != 1 or not _INTEGER.fullmatch(tokens[0]) or int(tokens[0]) <= 0:
        raise MapFormatError(path, line, f"expected '{name} N' with a positive integer N, "
                                         f"got '{name} {' '.join(tokens)}'")
    return int(tokens[0])


def _read_header(path: Path, lines: list[str]) -> tuple[int, int, int]:
    """Parse the four header lines; return (height, width, index of the first map row)."""
    expected_keys = (("type",), ("height", "width"), ("height", "width"), ("map",))
    values: dict[str, tuple[int, list[str]]] = {}
    i = 0
    for keys in expected_keys:
        i = _next_nonblank(lines, i)
        if i == len(lines):
            raise MapFormatError(path, max(i, 1), f"file ends inside the header; {HEADER}")
        key, *rest = lines[i].split()
        key = key.lower()
        if key not in keys or key in values:
            want = " or ".join(f"'{k} ...'" for k in keys if k not in values)
            raise MapFormatError(path, i + 1,
                                 f"expected {want}, got {lines[i].strip()!r}; {HEADER}")
        values[key] = (i + 1, rest)
        i += 1
    line, rest = values["type"]
    if [t.lower() for t in rest] != ["octile"]:
        raise MapFormatError(path, line, f"expected 'type octile', got 'type {' '.join(rest)}'")
    line, rest = values["map"]
    if rest:
        raise MapFormatError(path, line, f"expected the line 'map', got 'map {' '.join(rest)}'")
    height = _positive_int(path, values["height"][0], "height", values["height"][1])
    width = _positive_int(path, values["width"][0], "width", values["width"][1])
    return height, width, i


def _looks_like_row(row: str, width: int) -> bool:
    return len(row) == width and all(c in PASSABLE or c in BLOCKED for c in row)


def load_map(path: str | os.PathLike[str]) -> Grid:
    """Read a MovingAI ``.map`` file into a :class:`Grid` whose id is the file stem.

    Passable cells: ``.`` ``G`` ``S``; blocked: ``@`` ``O`` ``T`` ``W``. Exactly ``height``
    rows of ``width`` characters follow the line ``map``; text after them is ignored.
    """
    path = Path(path)
    lines = _read_lines(path)
    height, width, first = _read_header(path, lines)
    rows = [row.rstrip(" \t") for row in lines[first:first + height]]
    if len(rows) < height:
        raise MapFormatError(path, len(lines),
                             f"expected {height} map rows (height {height}) after 'map' on "
                             f"line {first}, found only {len(rows)}")
    for y, row in enumerate(rows):
        if len(row) != width:
            raise MapFormatError(path, first + y + 1, f"map row {y}: expected {width} characters "
                                                      f"(width {width}), got {len(row)}")
    codes = _CELL_CODE[np.frombuffer("".join(rows).encode("latin-1"), dtype=np.uint8)]
    codes = codes.reshape(height, width)
    bad = np.argwhere(codes < 0)
    if len(bad):
        y, x = (int(v) for v in bad[0])
        raise MapFormatError(path, first + y + 1,
                             f"map row {y}, column {x}: unknown character {rows[y][x]!r}; "
                             f"expected one of {PASSABLE!r} (passable) or {BLOCKED!r} (blocked)")
    after = first + height
    if after < len(lines) and _looks_like_row(lines[after].rstrip(" \t"), width):
        raise MapFormatError(path, after + 1, f"expected {height} map rows (height {height}), "
                                              f"but this line is one more map row")
    return Grid(codes == 1, id=path.stem)


def save_map(grid: Grid, path: str | os.PathLike[str]) -> None:
    """Write ``grid`` as a MovingAI ``.map`` file (``.`` free, ``@`` blocked, LF endings)."""
    rows = ["".join(row) for row in np.where(grid.occupancy, "@", ".")]
    text = f"type octile\nheight {grid.height}\nwidth {grid.width}\nmap\n" + "\n".join(rows) + "\n"
    Path(path).write_text(text, encoding="ascii", newline="\n")


def _split_fields(line: str) -> list[str]:
    """Tab-separated fields when there are nine of them (map names may hold spaces), else
    whitespace-separated fields."""
    fields = [f.strip() for f in line.strip().split("\t")]
    return fields if len(fields) == len(SCENARIO_FIELDS) else line.split()


def _parse_scenario(path: Path, line: int, index: int, fields: list[str]) -> Scenario:
    if len(fields) != len(SCENARIO_FIELDS):
        raise MapFormatError(path, line, f"expected {len(SCENARIO_FIELDS)} fields "
                                         f"({' '.join(SCENARIO_FIELDS)}), got {len(fields)}")
    ints: dict[str, int] = {}
    for name, text in zip(SCENARIO_FIELDS, fields, strict=True):
        if name in ("map", "optimal_length"):
            continue
        if not _INTEGER.fullmatch(text):
            raise MapFormatError(path, line, f"{name}: expected an integer, got {text!r}")
        ints[name] = int(text)
    for name in ("width", "height"):
        if ints[name] <= 0:
            raise MapFormatError(path, line,
                                 f"{name}: expected a positive integer, got {ints[name]}")
    for name in ("start_x", "start_y", "goal_x", "goal_y"):
        limit = ints["width"] if name.endswith("_x") else ints["height"]
        if not 0 <= ints[name] < limit:
            raise MapFormatError(path, line, f"{name} {ints[name]} is outside the "
                                             f"{ints['width']} x {ints['height']} map of this "
                                             f"line; expected 0 <= {name} < {limit}")
    text = fields[8]
    try:
        length = float(text)
    except ValueError:
        length = math.nan
    if not (math.isfinite(length) and length >= 0.0):
        raise MapFormatError(path, line, f"optimal_length: expected a non-negative number, "
                                         f"got {text!r}")
    return Scenario(index=index, bucket=ints["bucket"], map_name=fields[1],
                    map_width=ints["width"], map_height=ints["height"],
                    start_cell=(ints["start_x"], ints["start_y"]),
                    goal_cell=(ints["goal_x"], ints["goal_y"]),
                    optimal_length=length, optimal_length_text=text)


def _check_against_grid(path: Path, line: int, sc: Scenario, grid: Grid) -> None:
    if (sc.map_width, sc.map_height) != (grid.width, grid.height):
        raise MapFormatError(path, line, f"map size {sc.map_width} x {sc.map_height} does not "
                                         f"match grid {grid.id!r} ({grid.width} x {grid.height})")
    for name, (x, y) in (("start", sc.start_cell), ("goal", sc.goal_cell)):
        if not grid.is_free(x, y):
            raise MapFormatError(path, line, f"{name} cell ({x}, {y}) is blocked in grid "
                                             f"{grid.id!r}; expected a free cell")


def load_scenarios(path: str | os.PathLike[str], grid: Grid | None = None) -> list[Scenario]:
    """Read a MovingAI ``.scen`` file (first line ``version 1`` or ``version 1.0``).

    A line that starts with an integer bucket, or has nine fields, is a scenario and must be
    well formed. Any other text is skipped, but only after the last scenario (arena's
    citation block); blank lines are skipped anywhere. With ``grid``, every scenario's map
    size must match it and its start and goal cells must be free.
    """
    path = Path(path)
    lines = _read_lines(path)
    first = _next_nonblank(lines, 0)
    version = lines[first].split() if first < len(lines) else []
    if [t.lower() for t in version] not in (["version", "1"], ["version", "1.0"]):
        got = lines[first].strip() if first < len(lines) else "an empty file"
        raise MapFormatError(path, first + 1, f"expected the first line 'version 1' "
                                              f"(or 'version 1.0'), got {got!r}")
    scenarios: list[Scenario] = []
    text_line: int | None = None  # first line of non-scenario text seen so far
    for i in range(first + 1, len(lines)):
        if not lines[i].strip():
            continue
        fields = _split_fields(lines[i])
        if not (_INTEGER.fullmatch(fields[0]) or len(fields) == len(SCENARIO_FIELDS)):
            text_line = text_line or i + 1
            continue
        if text_line is not None:
            raise MapFormatError(path, text_line, f"expected a scenario line "
                                                  f"({' '.join(SCENARIO_FIELDS)}); text is "
                                                  f"allowed only after the last scenario")
        sc = _parse_scenario(path, i + 1, len(scenarios), fields)
        if grid is not None:
            _check_against_grid(path, i + 1, sc, grid)
        scenarios.append(sc)
    return scenarios
