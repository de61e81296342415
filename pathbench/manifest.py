"""A job's manifest.json: what is the same for all its trials, written beside trials.parquet.

It holds the schema version, the job's identity and resolved config, everything a figure
needs (each map, as packed bits, and each query's start and goal; the obstacle tracks of
each dynamic trial, by env seed), and ``runs``: the provenance (pathbench version, git
revision, machine, timing mode) of every run that added trials, which each row names by
its ``run`` index. Reading it needs only numpy: the report imports no planner.
``identity.json`` beside it repeats the ``job`` block alone, for resume's look at a sweep.
"""

from __future__ import annotations

import base64
import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from pathbench.results import MANIFEST_FILE, SCHEMA_VERSION, check_schema_version

IDENTITY_FILE = "identity.json"  # the manifest's "job" block alone (what resume compares)


def encode_map(occupancy: np.ndarray) -> dict[str, Any]:
    """A boolean occupancy grid (True = blocked) as width, height and base64 packed bits."""
    occ = np.asarray(occupancy, dtype=bool)
    bits = np.packbits(occ.ravel())
    return {"width": int(occ.shape[1]), "height": int(occ.shape[0]),
            "blocked": base64.b64encode(bits.tobytes()).decode("ascii")}


def decode_map(entry: Mapping[str, Any]) -> np.ndarray:
    """The occupancy grid of :func:`encode_map`'s output (read-only)."""
    width, height = int(entry["width"]), int(entry["height"])
    if width <= 0 or height <= 0 or width * height > 1 << 28:
        raise ValueError(f"manifest map of {width} x {height} cells: expected 1 to 2**28 cells")
    bits = np.frombuffer(base64.b64decode(entry["blocked"]), dtype=np.uint8)
    if bits.size != (width * height + 7) // 8:
        raise ValueError(f"manifest map of {width} x {height} cells holds {bits.size} bytes, "
                         f"expected {(width * height + 7) // 8}")
    occ = np.unpackbits(bits, count=width * height).astype(bool).reshape(height, width)
    occ.setflags(write=False)
    return occ


def _write_json(path: Path, content: Mapping[str, Any]) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(content, sort_keys=True, indent=1, default=str) + "\n")
    os.replace(tmp, path)


def read_manifest(directory: str | os.PathLike) -> dict[str, Any]:
    """A job folder's manifest; FileNotFoundError when it has none, SchemaVersionError when it
    was written with another major schema version."""
    path = Path(directory) / MANIFEST_FILE
    content = json.loads(path.read_text())
    check_schema_version(content.get("schema_version"), path)
    return content


def write_manifest(directory: str | os.PathLike, content: Mapping[str, Any]) -> Path:
    """Write a job's manifest atomically (stamped with this schema version)."""
    path = Path(directory) / MANIFEST_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    _write_json(path, {**content, "schema_version": SCHEMA_VERSION})
    return path


def write_identity(directory: str | os.PathLike, job: Mapping[str, Any]) -> Path:
    """Write ``identity.json``: the manifest's ``job`` block alone, so a resume looking for
    jobs of the same configuration reads a few hundred bytes per job, not its maps."""
    path = Path(directory) / IDENTITY_FILE
    _write_json(path, {**job, "schema_version": SCHEMA_VERSION})
    return path


def read_identity(directory: str | os.PathLike) -> dict[str, Any]:
    """A job folder's identity (planner, config_id, env, ...): its identity.json, or the
    manifest's ``job`` block in a folder written before identity files."""
    path = Path(directory) / IDENTITY_FILE
    if not path.exists():
        return read_manifest(directory)["job"]
    content = json.loads(path.read_text())
    check_schema_version(content.get("schema_version"), path)
    return content


def same_env(identity: Mapping[str, Any], env_digest: str) -> bool:
    """Did the trials of a job folder (its ``identity``) run on the maps and queries whose
    digest (``JobTrials.env_digest``) is ``env_digest``? A folder written before env digests
    is taken to."""
    return identity.get("env_digest", env_digest) == env_digest


def add_run(directory: str | os.PathLike, run: Mapping[str, Any]) -> int:
    """Append one run's provenance to the manifest; returns its index (the rows' ``run``)."""
    content = read_manifest(directory)
    runs = list(content.get("runs", []))
    runs.append(dict(run))
    write_manifest(directory, {**content, "runs": runs})
    return len(runs) - 1
