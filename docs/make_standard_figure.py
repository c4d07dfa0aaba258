"""The figure of docs/designing.md (Designing to a standard): ``python docs/make_standard_figure.py`` (seconds).

Every statically feasible isolator design of ``configs/stacked.yaml`` (Table 7-1, Designs A–F)
under GB 38031-2025 random vibration (Table 2, vertical, 12 h) in the frequency domain
(:func:`batsusp.analysis.standards_plots.standard_response_table`), drawn by
:func:`batsusp.analysis.standards_plots.plot_standard_response`, with the RMS limit of
``configs/stacked_standards.yaml``; prints the table behind it for every axis.
"""

from pathlib import Path

from batsusp.analysis import plots
from batsusp.analysis.standards_plots import plot_standard_response, standard_response_table
from batsusp.model.config import load_config

OUT = Path(__file__).resolve().parent / "figures"
STANDARD = "gb38031-2025-random"

if __name__ == "__main__":
    limit = load_config("stacked_standards").requirements.max_response_grms.z
    for axis in "xyz":
        table, arrays = standard_response_table("stacked", STANDARD, axis)
        print(f"{STANDARD} on {axis}:")
        print(table.drop(columns="reasons").round(3).to_string(index=False))
        if axis == "z":
            plots.save(plot_standard_response(table, arrays, max_response_grms=limit), OUT / "standard_gb38031_z.png",
                       dpi=80)
    print("wrote", OUT / "standard_gb38031_z.png")
