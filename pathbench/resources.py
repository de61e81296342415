"""Files shipped inside the package: data, the config tree, and the ``${pathbench_data:...}``
config resolver."""

from __future__ import annotations

from pathlib import Path

from omegaconf import OmegaConf

from pathbench import datasets

PACKAGE_DIR = Path(__file__).resolve().parent


def data_path(relative: str) -> str:
    """Absolute path of a bundled file (e.g. ``movingai/random-32-32-20.map``; see
    pathbench.datasets)."""
    return str(datasets.data_path(relative))


def register_resolvers() -> None:
    """Make ``${pathbench_data:REL}`` usable in configs (idempotent)."""
    if not OmegaConf.has_resolver("pathbench_data"):
        OmegaConf.register_new_resolver("pathbench_data", data_path)


def config_dir() -> Path:
    """The packaged configs (installed wheel) or the checkout's conf/ (editable install).

    Their env configs use ``${pathbench_data:...}``, so this registers that resolver too.
    """
    register_resolvers()
    packaged = PACKAGE_DIR / "conf"
    return packaged if packaged.is_dir() else PACKAGE_DIR.parent / "conf"
