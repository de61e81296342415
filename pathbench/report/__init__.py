"""Reports of saved sweeps: the paper's tables, statistics, figures (``pathbench-report``).

>>> from pathbench.report import load, write_report          # doctest: +SKIP
>>> write_report(load("multirun/2026-01-01/12-00-00"), "report")  # doctest: +SKIP
"""

from pathbench.report.render import write_paper_report, write_report
from pathbench.report.sweep import Sweep, load, prepare

__all__ = ["Sweep", "load", "prepare", "write_paper_report", "write_report"]
