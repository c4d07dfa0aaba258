"""The public API (issue 10): every name ``batsusp`` exports resolves and is documented the
house way (numpydoc sections, an Examples block that the test command runs as a doctest)."""

import inspect

import pytest

import batsusp

FUNCTIONS = [n for n in batsusp.__all__ if n != "__version__" and inspect.isfunction(getattr(batsusp, n))]


def test_every_exported_name_resolves_and_unknown_names_raise():
    for name in batsusp.__all__:
        assert getattr(batsusp, name) is not None
    assert set(batsusp.__all__) <= set(dir(batsusp))
    with pytest.raises(AttributeError, match="no attribute 'simulat'"):
        batsusp.simulat  # noqa: B018


def test_simulate_is_the_function_after_its_module_is_imported():
    import batsusp.analysis.simulation  # noqa: F401

    assert inspect.isfunction(batsusp.simulate) and batsusp.simulate.__module__ == "batsusp.analysis.simulation"


@pytest.mark.parametrize("name", FUNCTIONS)
def test_exported_function_has_numpydoc_sections_and_an_example(name):
    doc = inspect.getdoc(getattr(batsusp, name)) or ""
    sections = [s for s in ("Parameters", "Returns", "Examples") if f"{s}\n--" not in doc]
    own_example = ">>>" in doc or "See :func:" in doc.split("Examples\n--")[-1]
    assert not sections and own_example, f"batsusp.{name}: missing {sections or 'a >>> example'}"
