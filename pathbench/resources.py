"""Files shipped inside the package, and the ``${pathbench_data:...}`` config resolver."""

from __future__ import annotations

from pathlib import Path

from omegaconf import OmegaConf

DATA_DIR = Path(__file__).resolve().parent / "data"


def data_path(relative: str) -> str:
    """Absolute path of a file under pathbench/data (e.g. ``movingai/random-32-32-20.map``)."""
    return str(DATA_DIR / relative)


def register_resolvers() -> None:
    """Make ``${pathbench_data:REL}`` usable in configs (idempotent)."""
    if not OmegaConf.has_resolver("pathbench_data"):
        OmegaConf.register_new_resolver("pathbench_data", data_path)
