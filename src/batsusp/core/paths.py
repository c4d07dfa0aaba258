"""Where the shipped data lives: ``catalogs/``, ``configs/`` and ``inputs/``.

In the repository they are top-level folders (the one copy in git). A wheel carries them as
package data under ``batsusp/data/`` (``setup.py`` copies them there at build time), so an
installed package finds them through :mod:`importlib.resources`, never relative to a checkout.
An editable install or a source checkout has no ``batsusp/data`` and reads the top-level
folders in place, so an edit to ``configs/stacked.yaml`` takes effect at once.

``BATSUSP_DATA`` set to a folder replaces the whole root: catalogues, shipped configs and
shipped inputs (with ``inputs/standards.json``, the standards' numbers) are then all read from
``$BATSUSP_DATA/catalogs``, ``$BATSUSP_DATA/configs`` and ``$BATSUSP_DATA/inputs`` (the same
layout; there is no per-file fallback to the packaged data). It is read at each call, so a test
or a process may change it; the catalogues are cached per root folder.
"""

from __future__ import annotations

import functools
import os
from importlib import resources
from pathlib import Path

from .errors import BatsuspError

ENV_VAR = "BATSUSP_DATA"

#: the data folders, at the repository root and under ``batsusp/data`` in a wheel
DATA_FOLDERS = ("catalogs", "configs", "inputs")


def data_root() -> Path:
    """``$BATSUSP_DATA`` if set, else the installed package's ``data`` folder, else the checkout's root."""
    env = os.environ.get(ENV_VAR)
    if env:
        return Path(env)
    return _shipped_root()


@functools.lru_cache(maxsize=1)
def _shipped_root() -> Path:
    package = resources.files("batsusp")
    if not isinstance(package, Path):
        # A zip import gives a Traversable without a file-system path; the catalogue readers
        # need real files (csv, rglob, pyarrow), so say what to do instead of failing later.
        raise BatsuspError(f"the packaged data ({package}) is not on the file system; install batsusp "
                           f"unzipped, or set {ENV_VAR} to a folder with catalogs/, configs/ and inputs/")
    packaged = package / "data"
    checkout = package.parents[1]  # src/batsusp -> the repository root
    # a wheel (or any non-editable install) first; all three folders, so that a leftover
    # src/batsusp/data of a checkout from before the move (a stray __pycache__) is no data root
    for root in (packaged, checkout):
        if all((root / name).is_dir() for name in DATA_FOLDERS):
            return root
    raise BatsuspError(f"no shipped data: neither {packaged} nor {checkout}/{{catalogs,configs,inputs}} exists; "
                       f"reinstall batsusp, or set {ENV_VAR} to a folder with catalogs/, configs/ and inputs/")


def catalog_dir() -> Path:
    return data_root() / "catalogs"


def inputs_dir() -> Path:
    return data_root() / "inputs"


def configs_dir() -> Path:
    return data_root() / "configs"
