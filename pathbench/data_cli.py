"""``pathbench data``: the MovingAI maps shipped with pathbench (pathbench.datasets).

    pathbench data list          every bundled map: size, scenarios, its scenario file
    pathbench data path NAME     the path of a bundled file (den520d.map, den520d.map.scen)
"""

from __future__ import annotations

from pathbench import datasets
from pathbench.console import fail, reporting_errors

USAGE = "usage: pathbench data list | pathbench data path NAME"


def listing() -> str:
    """The bundled maps as a Markdown table, then where they are and how to use them."""
    from pathbench.maps.movingai import load_map, load_scenarios

    rows = ["| map | size (W x H) | scenarios | buckets | scenario file |", "|---|---|---|---|---|"]
    for name in datasets.bundled_maps():
        grid = load_map(datasets.data_path(name))
        scen = f"{name}.scen"
        scenarios = load_scenarios(datasets.data_path(scen), grid)
        buckets = sorted({s.bucket for s in scenarios})
        rows.append(f"| {name} | {grid.width} x {grid.height} | {len(scenarios)} | "
                    f"{buckets[0]}-{buckets[-1]} | {scen} |")
    return "\n".join([*rows, "", f"in {datasets.MOVINGAI_DIR} (see its README.md for the "
                      f"sources and the citation)",
                      "use: pb.load_map(NAME), env=movingai env.map=NAME env.scen=NAME.scen, "
                      "env=movingai env.suite='*.map'"])


def main(argv: list[str]) -> None:
    """Run ``pathbench data ARGS``."""
    if argv in (["-h"], ["--help"]):
        print(__doc__.strip())
    elif argv == ["list"]:
        print(reporting_errors("pathbench", listing))
    elif len(argv) == 2 and argv[0] == "path":
        print(reporting_errors("pathbench", lambda: datasets.data_path(argv[1])))
    else:
        fail("pathbench", f"data {' '.join(argv)!r} is not a data command; {USAGE}")
