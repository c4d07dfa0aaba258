"""Shared builders: designs from plain dicts, so each test states what it changes."""

import copy
from pathlib import Path

import pytest
import yaml

from batsusp.core.paths import configs_dir, data_root
from batsusp.model.config import parse_config
from batsusp.model.design import design_from_config

# the shipped data as the package finds it (importlib.resources, or $BATSUSP_DATA)
CONFIGS = configs_dir()
TESTS = Path(__file__).resolve().parent


def config_dict(name: str) -> dict:
    return yaml.safe_load((CONFIGS / name).read_text())


def make_design(base: str = "stacked_E.yaml", drop=(), **overrides):
    """A Design from a shipped config, with top-level keys dropped or replaced."""
    data = copy.deepcopy(config_dict(base))
    for key in drop:
        data.pop(key, None)
    data.update(overrides)
    return design_from_config(parse_config(data))


@pytest.fixture
def root():
    """The data root the package reads: catalogs/, configs/ and inputs/."""
    return data_root()
