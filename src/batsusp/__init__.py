"""batsusp: sweep every battery-pack suspension design, fast, and read the results in pandas.

The model is the 6-DOF battery/tray model of the thesis "Design, modeling, and simulation of
battery pack suspensions for off-road electric vehicles", as made exact in docs/model.md.

The entry points, by what an engineer does with them (each documented where it lives):

- a design: :func:`load_config`, :func:`design_from_config`, :func:`static_rules`;
- an input: :func:`load_input` (shipped names, records, generators, ``{standard: …}``),
  :func:`standard_input`;
- one design under one input: :func:`simulate`, :func:`summarize`, :func:`verdict`;
- analyses: :func:`srs`, :func:`psd`, :func:`modes`, :func:`transmissibility`,
  :func:`isolation_at`, and in the frequency domain :func:`frf`, :func:`random_response`,
  :func:`sine_response`;
- many designs: :func:`run_sweep` (and :func:`run_sweep_dask` on a ready
  ``distributed.Client``), :func:`read_results`, :func:`evaluate_designs`,
  :func:`feasible_all_inputs`, :func:`summary_table`, and back from a row to its config:
  :func:`design_config`;
- bump stop design: :func:`tune_linear`, :func:`flow_chart`; a sweep's report: :func:`write_report`,
  and its interactive page: :func:`write_explore_page` (the extra ``batsusp[explore]``).

Names resolve on first use, so ``import batsusp`` stays light (no numba until a kernel runs).

>>> import batsusp
>>> design = batsusp.design_from_config(batsusp.load_config("stacked_E"))
>>> design.isolator.part, design.n_iso
('M6-140-10', 10)
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

#: public name -> the module that defines it
_API = {
    "load_config": "model.config", "parse_config": "model.config",
    "design_from_config": "model.design", "Design": "model.design",
    "static_rules": "model.feasibility", "verdict": "model.feasibility",
    "load_input": "inputs.records", "TrayInput": "inputs.tray", "standard_input": "inputs.standards", "profile": "inputs.standards",
    "simulate": "analysis.simulation", "summarize": "analysis.simulation",
    "srs": "analysis.signals", "psd": "analysis.signals", "modes": "analysis.signals", "transmissibility": "analysis.signals",
    "isolation_at": "analysis.signals",
    "frf": "analysis.linear", "random_response": "analysis.random_vibration", "sine_response": "analysis.sine",
    "run_sweep": "sweep", "run_sweep_dask": "sweep", "read_results": "sweep", "plan_sweep": "sweep",
    "evaluate_designs": "sweep", "feasible_all_inputs": "sweep", "summary_table": "sweep",
    "tune_linear": "tools.optimize", "flow_chart": "tools.optimize",
    "write_report": "tools.report", "write_explore_page": "tools.explore", "design_config": "tools.export",
}
__all__ = ["__version__", *_API]


def __getattr__(name: str):
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'batsusp' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value  # resolved once
    return value


def __dir__():
    return sorted(__all__)
