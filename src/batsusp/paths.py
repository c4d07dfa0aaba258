"""Where the shipped data lives: ``catalogs/``, ``configs/``, ``inputs/`` at the repository root.

Set ``BATSUSP_DATA`` to use another folder with the same layout.
"""

from __future__ import annotations

import functools
import os
from pathlib import Path


def data_root() -> Path:
    env = os.environ.get("BATSUSP_DATA")
    if env:
        return Path(env)
    return _repo_root()


@functools.lru_cache(maxsize=1)
def _repo_root() -> Path:
    return Path(__file__).resolve().parents[2]


def catalog_dir() -> Path:
    return data_root() / "catalogs"


def inputs_dir() -> Path:
    return data_root() / "inputs"


def configs_dir() -> Path:
    return data_root() / "configs"
