"""Read and write the MovingAI grid benchmark formats: ``.map`` maps and ``.scen`` scenarios.

Formats as published by Sturtevant, "Benchmarks for Grid-Based Pathfinding", IEEE TCIAIG
4(2):144-148, 2012 (https://movingai.com/benchmarks/formats.html), read the way the
reference reader (HOG2's ScenarioLoader and map loader, C++ streams) reads them:

- fields are separated by spaces and tabs (C whitespace: also ``\\v`` and ``\\f``), in any
  mix; line endings are LF, CRLF or CR;
- every integer is optional sign + ASCII digits and must fit a 32-bit C ``int``
  (:data:`INT_MAX`): ``1_0``, ``1e3``, ``0x10``, ``inf``, unicode digits are not integers;
- the optimal length is a plain decimal (``3``, ``2.82843``, ``1.5e+06`` as ``%g`` prints
  it); ``inf``, ``nan``, ``1_0`` and negative numbers are refused;
- a byte-order mark is refused and named: the files are ASCII and HOG2 reads a BOM as part
  of the first word, so a file with one is not a MovingAI file for the reference tools;
- a map larger than :data:`MAX_MAP_CELLS` cells is refused from its header, before any
  cell is allocated (a planner needs tens of bytes per cell; pass ``max_cells`` to go on).

Real files carry a few quirks that the readers accept: text appended after the map rows or
after the last scenario (arena's citation block), and a map column that holds a path
(``maps/dao/den520d.map``) or a bare name. Every malformed ``.map`` raises
:class:`~pathbench.errors.MapFormatError`, every malformed ``.scen``
:class:`~pathbench.errors.ScenarioFormatError`, naming file and line. Files are read one
character per byte (latin-1), so any bytes decode; text quoted from the file in a message
shows bytes past ASCII as ``\\xNN`` and is cut at :data:`ECHO_LIMIT` characters.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pathbench.datasets import find
from pathbench.errors import MapFormatError, ScenarioFormatError
from pathbench.grid import Grid

PASSABLE = ".GS"
BLOCKED = "@OTW"
HEADER = "expected the header lines 'type octile', 'height H', 'width W', 'map'"
SCENARIO_FIELDS = ("bucket", "map", "width", "height", "start_x", "start_y",
                   "goal_x", "goal_y", "optimal_length")
INT_MAX = 2**31 - 1  # HOG2 reads every integer field into a C int
# 4096 x 4096, 64x the largest shipped map (maze512). A* alone keeps three 8-byte arrays per
# cell (kernels/astar.py: g, parent, stamp), so a map this size needs ~400 MB to search.
MAX_MAP_CELLS = 4096 * 4096
ECHO_LIMIT = 40  # characters of file text quoted in an error message
SPACE = " \t\v\f"

# Byte -> 0 (passable), 1 (blocked) or -1 (not a map character).
_CELL_CODE = np.full(256, -1, dtype=np.int8)
_CELL_CODE[[ord(c) for c in PASSABLE]] = 0
_CELL_CODE[[ord(c) for c in BLOCKED]] = 1
_INTEGER = re.compile(r"[+-]?[0-9]+")
_SHORT_INTEGER = re.compile(r"[+-]?0*[0-9]{1,10}")  # INT_MAX has 10 digits
_DECIMAL = re.compile(r"\+?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?")
_SPACES = re.compile(f"[{SPACE}]+")
_BYTE_ORDER_MARKS = {b"\xef\xbb\xbf": "UTF-8", b"\xff\xfe": "UTF-16", b"\xfe\xff": "UTF-16"}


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


def _echo(text: str) -> str:
    """``text`` quoted for an error message (bytes past ASCII as ``\\xNN``), cut at
    ECHO_LIMIT characters."""
    if len(text) <= ECHO_LIMIT:
        return ascii(text)
    return f"{ascii(text[:ECHO_LIMIT])}... ({len(text)} characters)"


def _words(line: str) -> list[str]:
    """The space/tab-separated fields of a line ([] for a blank line)."""
    line = line.strip(SPACE)
    return _SPACES.split(line) if line else []


def _c_int(text: str) -> int | None:
    """The value of a MovingAI integer that fits a C int, else None."""
    if not _SHORT_INTEGER.fullmatch(text):
        return None  # also keeps int() from its 4300-digit ValueError
    value = int(text)
    return value if -INT_MAX - 1 <= value <= INT_MAX else None


def _read_lines(path: Path, error: type[MapFormatError]) -> list[str]:
    """The file's lines without line endings (LF, CRLF or CR), one character per byte."""
    data = path.read_bytes()
    for mark, encoding in _BYTE_ORDER_MARKS.items():
        if data.startswith(mark):
            raise error(path, 1, f"{encoding} byte-order mark at the start of the file; "
                                 f"expected plain ASCII text (save the file without a BOM)")
    lines = data.decode("latin-1").replace("\r\n", "\n").replace("\r", "\n").split("\n")
    if lines[-1] == "":
        lines.pop()
    return lines


def _next_nonblank(lines: list[str], i: int) -> int:
    while i < len(lines) and not _words(lines[i]):
        i += 1
    return i


def _positive_int(path: Path, line: int, name: str, tokens: list[str]) -> int:
    value = _c_int(tokens[0]) if len(tokens) == 1 else None
    if value is not None and value > 0:
        return value
    too_big = value is None and len(tokens) == 1 and _INTEGER.fullmatch(tokens[0])
    raise MapFormatError(path, line, f"expected '{name} N' with a positive integer N, "
                                     f"got {_echo(' '.join([name, *tokens]))}"
                                     + (f"; N must be at most {INT_MAX}" if too_big else ""))


def _read_header(path: Path, lines: list[str], max_cells: int) -> tuple[int, int, int]:
    """Parse the four header lines; return (height, width, index of the first map row)."""
    expected_keys = (("type",), ("height", "width"), ("height", "width"), ("map",))
    values: dict[str, tuple[int, list[str]]] = {}
    i = 0
    for keys in expected_keys:
        i = _next_nonblank(lines, i)
        if i == len(lines):
            raise MapFormatError(path, max(i, 1), f"file ends inside the header; {HEADER}")
        key, *rest = _words(lines[i])
        key = key.lower()
        if key not in keys or key in values:
            want = " or ".join(f"'{k} ...'" for k in keys if k not in values)
            raise MapFormatError(path, i + 1, f"expected {want}, got "
                                              f"{_echo(lines[i].strip(SPACE))}; {HEADER}")
        values[key] = (i + 1, rest)
        i += 1
    line, rest = values["type"]
    if [t.lower() for t in rest] != ["octile"]:
        raise MapFormatError(path, line,
                             f"expected 'type octile', got {_echo(' '.join(['type', *rest]))}")
    line, rest = values["map"]
    if rest:
        raise MapFormatError(path, line,
                             f"expected the line 'map', got {_echo(' '.join(['map', *rest]))}")
    height = _positive_int(path, values["height"][0], "height", values["height"][1])
    width = _positive_int(path, values["width"][0], "width", values["width"][1])
    if width * height > max_cells:
        raise MapFormatError(path, max(values["height"][0], values["width"][0]),
                             f"map of {width} x {height} = {width * height:,} cells exceeds "
                             f"the limit of {max_cells:,} cells (load_map's max_cells); "
                             f"expected a smaller map or a larger max_cells")
    return height, width, i


def _looks_like_row(row: str, width: int) -> bool:
    return len(row) == width and all(c in PASSABLE or c in BLOCKED for c in row)


def load_map(path: str | os.PathLike[str], max_cells: int = MAX_MAP_CELLS) -> Grid:
    """Read a MovingAI ``.map`` file into a :class:`Grid` whose id is the file stem.

    ``path`` is a file, or the name of a bundled map (``den520d.map``; ``pathbench data
    list``) when no such file exists. Passable cells: ``.`` ``G`` ``S``; blocked: ``@``
    ``O`` ``T`` ``W``. Exactly ``height`` rows of ``width`` characters follow the line
    ``map``; text after them is ignored. A header with ``width * height > max_cells`` is
    refused before the rows are read.
    """
    path = find(path)
    lines = _read_lines(path, MapFormatError)
    height, width, first = _read_header(path, lines, max_cells)
    rows = [row.rstrip(SPACE) for row in lines[first:first + height]]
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
                             f"map row {y}, column {x}: unknown character {ascii(rows[y][x])}; "
                             f"expected one of {PASSABLE!r} (passable) or {BLOCKED!r} (blocked)")
    after = first + height
    if after < len(lines) and _looks_like_row(lines[after].rstrip(SPACE), width):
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
    space/tab-separated fields."""
    fields = [f.strip(SPACE) for f in line.strip(SPACE).split("\t")]
    return fields if len(fields) == len(SCENARIO_FIELDS) else _words(line)


def _scenario_int(path: Path, line: int, name: str, text: str) -> int:
    value = _c_int(text)
    if value is None:
        expected = f"an integer from {-INT_MAX - 1} to {INT_MAX}" if _INTEGER.fullmatch(text) \
            else "an integer"
        raise ScenarioFormatError(path, line, f"{name}: expected {expected}, got {_echo(text)}")
    return value


def _parse_scenario(path: Path, line: int, index: int, fields: list[str]) -> Scenario:
    if len(fields) != len(SCENARIO_FIELDS):
        raise ScenarioFormatError(path, line, f"expected {len(SCENARIO_FIELDS)} fields "
                                              f"({' '.join(SCENARIO_FIELDS)}), got {len(fields)}")
    ints = {name: _scenario_int(path, line, name, text)
            for name, text in zip(SCENARIO_FIELDS, fields, strict=True)
            if name not in ("map", "optimal_length")}
    if not fields[1]:
        raise ScenarioFormatError(path, line, "map: expected a map name, got an empty field")
    if ints["bucket"] < 0:
        raise ScenarioFormatError(path, line,
                                  f"bucket: expected a non-negative integer, got {ints['bucket']}")
    for name in ("width", "height"):
        if ints[name] <= 0:
            raise ScenarioFormatError(path, line,
                                      f"{name}: expected a positive integer, got {ints[name]}")
    for name in ("start_x", "start_y", "goal_x", "goal_y"):
        limit = ints["width"] if name.endswith("_x") else ints["height"]
        if not 0 <= ints[name] < limit:
            raise ScenarioFormatError(path, line, f"{name} {ints[name]} is outside the "
                                                  f"{ints['width']} x {ints['height']} map of "
                                                  f"this line; expected 0 <= {name} < {limit}")
    text = fields[8]
    length = float(text) if _DECIMAL.fullmatch(text) else math.nan
    if not math.isfinite(length):
        raise ScenarioFormatError(path, line, f"optimal_length: expected a non-negative number, "
                                              f"got {_echo(text)}")
    return Scenario(index=index, bucket=ints["bucket"], map_name=fields[1],
                    map_width=ints["width"], map_height=ints["height"],
                    start_cell=(ints["start_x"], ints["start_y"]),
                    goal_cell=(ints["goal_x"], ints["goal_y"]),
                    optimal_length=length, optimal_length_text=text)


def _map_stem(map_name: str) -> str:
    """``maps/dao/den520d.map`` -> ``den520d`` (either slash; the .map suffix optional)."""
    name = re.split(r"[/\\]", map_name)[-1]
    return name[:-len(".map")] if name.lower().endswith(".map") else name


def _check_against_grid(path: Path, line: int, sc: Scenario, grid: Grid) -> None:
    if _map_stem(sc.map_name) != grid.id:
        raise ScenarioFormatError(path, line, f"map {_echo(sc.map_name)} does not match grid "
                                              f"{grid.id!r}; expected a scenario of "
                                              f"'{grid.id}.map'")
    if (sc.map_width, sc.map_height) != (grid.width, grid.height):
        raise ScenarioFormatError(path, line, f"map size {sc.map_width} x {sc.map_height} does "
                                              f"not match grid {grid.id!r} "
                                              f"({grid.width} x {grid.height})")
    for name, (x, y) in (("start", sc.start_cell), ("goal", sc.goal_cell)):
        if not grid.is_free(x, y):
            raise ScenarioFormatError(path, line, f"{name} cell ({x}, {y}) is blocked in grid "
                                                  f"{grid.id!r}; expected a free cell")


def load_scenarios(path: str | os.PathLike[str], grid: Grid | None = None) -> list[Scenario]:
    """Read a MovingAI ``.scen`` file (first line ``version 1`` or ``version 1.0``), or the
    bundled one of that name (``den520d.map.scen``) when no such file exists.

    A line that starts with an integer bucket, or has nine fields, is a scenario and must be
    well formed; there must be at least one. Any other text is skipped, but only after the
    last scenario (arena's citation block); blank lines are skipped anywhere. With ``grid``,
    every scenario's map name (without folder and ``.map``) must be the grid's id, its map
    size the grid's size, and its start and goal cells free.
    """
    path = find(path)
    lines = _read_lines(path, ScenarioFormatError)
    first = _next_nonblank(lines, 0)
    if first == len(lines):
        got = "only blank lines" if lines else "an empty file"
        raise ScenarioFormatError(path, max(first, 1), f"expected the first line 'version 1' "
                                                       f"(or 'version 1.0'), got {got!r}")
    if [t.lower() for t in _words(lines[first])] not in (["version", "1"], ["version", "1.0"]):
        raise ScenarioFormatError(path, first + 1, f"expected the first line 'version 1' "
                                                   f"(or 'version 1.0'), got "
                                                   f"{_echo(lines[first].strip(SPACE))}")
    scenarios: list[Scenario] = []
    text_line: int | None = None  # first line of non-scenario text seen so far
    for i in range(first + 1, len(lines)):
        if not _words(lines[i]):
            continue
        fields = _split_fields(lines[i])
        if not (_INTEGER.fullmatch(fields[0]) or len(fields) == len(SCENARIO_FIELDS)):
            text_line = text_line or i + 1
            continue
        if text_line is not None:
            raise ScenarioFormatError(path, text_line, f"expected a scenario line "
                                                       f"({' '.join(SCENARIO_FIELDS)}); text is "
                                                       f"allowed only after the last scenario")
        sc = _parse_scenario(path, i + 1, len(scenarios), fields)
        if grid is not None:
            _check_against_grid(path, i + 1, sc, grid)
        scenarios.append(sc)
    if not scenarios:
        raise ScenarioFormatError(path, text_line or len(lines),
                                  f"expected a scenario line ({' '.join(SCENARIO_FIELDS)}); "
                                  f"the file has none")
    return scenarios
