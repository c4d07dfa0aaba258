"""The kernel's compiled functions round the same way whoever compiles them first.

numba gives a function that states no ``fastmath`` option the one of the function whose
compilation first needs it (``CPUTargetOptions.finalize``: ``inherit_if_not_set("fastmath")``),
and its on-disk cache keeps that one compile per signature. So a kernel callee that states none,
compiled first from a Python call (a notebook, a test, the lane benchmark's setup), is compiled
without the kernel's multiply-add fusion, and every sweep that loads that cache afterwards rounds
differently from one whose cache the kernel filled: measured on ``design_aux`` (the isolator sums),
1e-12 relative on the metrics of stacked Design E under the severe shock, with one source and
two empty caches (benchmarks/README.md, "Multiply-add fusion off").
"""
import pytest
from numba.core.registry import CPUDispatcher

from batsusp.model import kernel as K


def _compiled_functions():
    return {name: obj for name, obj in vars(K).items() if isinstance(obj, CPUDispatcher)}


@pytest.mark.parametrize("name", sorted(n for n, f in _compiled_functions().items()
                                        if f.targetoptions.get("inline", "never") != "always"))
def test_every_compiled_kernel_function_states_fastmath(name):
    """A function compiled on its own (not inlined into its caller's code) states ``FAST``."""
    assert _compiled_functions()[name].targetoptions.get("fastmath") == K.FAST


def test_the_callees_are_among_them():
    """The two functions the kernel calls without inlining them, which once stated nothing."""
    compiled = _compiled_functions()
    for name in ("design_aux", "srs_work", "_run_design", "_sweep_batch"):
        assert compiled[name].targetoptions.get("inline", "never") != "always"
        assert compiled[name].targetoptions.get("fastmath") == K.FAST
