"""The build hook that puts the top-level data folders into the wheel.

``catalogs/``, ``configs/`` and ``inputs/`` live once, at the repository root (where users edit
them). A wheel must still carry them: ``build_py`` copies them to ``batsusp/data/`` in the
build tree, where :mod:`batsusp.core.paths` finds them after a real install. An editable install
copies nothing and reads the folders in place. Everything else is in ``pyproject.toml``.
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
DATA_FOLDERS = ('catalogs', 'configs', 'inputs')  # as batsusp.core.paths.DATA_FOLDERS
SKIP = shutil.ignore_patterns("__pycache__", "*.pyc")


class BuildPyWithData(build_py):
    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            return
        target = Path(self.build_lib) / "batsusp" / "data"
        for name in DATA_FOLDERS:
            shutil.rmtree(target / name, ignore_errors=True)
            shutil.copytree(ROOT / name, target / name, ignore=SKIP)


setup(cmdclass={"build_py": BuildPyWithData})
