"""Rebuild the figures of the README and docs/trust.md and docs/analyses.md: ``python docs/make_figures.py`` (about a minute on 2 cores).

Stacked Design E under the synthetic severe shock and vibration inputs, the natural frequencies
of single Designs A–F, and the bump stop trade-off of ``optimize-bumpstop --exhaustive`` on
stacked Design E (HT-1250/HT-1260, 12/18 in² per point, as in tests/test_optimize.py). The
``after_*.png`` figures of the "Figures" section of docs/analyses.md are written from the same runs; the
``before_*.png`` ones were made once from the plotting code before issue 11 and are kept as is.
"""

from pathlib import Path

from batsusp.analysis import plots, signals as analysis
from batsusp.analysis.simulation import simulate
from batsusp.core.paths import configs_dir
from batsusp.inputs.records import load_input
from batsusp.model.config import load_config
from batsusp.model.design import design_from_config
from batsusp.model.space import design_id, design_params, static_space
from batsusp.tools.optimize import DIRECTIONS, exhaustive, flow_chart, materials_soft_to_hard, with_bumps

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "figures"
KEEP = {"severe_shock": ("03_battery_accel", "06_corners_z", "07_isolator", "11_srs"),
        "vibration": ("07_isolator", "11_psd")}
#: the before/after pairs of the "Figures" section of docs/analyses.md: after_<name>.png ← (input, figure key)
AFTER = {("severe_shock", "07_isolator"): "isolator", ("vibration", "11_psd"): "psd"}
DPI = 80


def pareto_figure(config: Path):
    """The trade-off figure exactly as ``optimize-bumpstop CONFIG --exhaustive --materials
    HT-1250,HT-1260 --areas-in2 12,18`` draws it."""
    cfg = load_config(config)
    design = with_bumps(design_from_config(cfg), {})
    mats = [m for m in materials_soft_to_hard() if m.name in ("HT-1250", "HT-1260")]
    engage = {g: 0.5 for g in DIRECTIONS}
    inputs = [load_input(n) for n in ("severe_shock", "typical_shock", "vibration")]
    res = flow_chart(design, inputs, engage, mats, (12.0, 18.0))
    skip = {g for g in DIRECTIONS if g not in res.design.bumps}
    table = exhaustive(design, inputs, engage, mats, (12.0, 18.0), skip=skip)
    return plots.plot_pareto(table, design_id(design_params(res.design)), f"Bump stop trade-off — {cfg.name}")


if __name__ == "__main__":
    design = design_from_config(load_config(configs_dir() / "stacked_E.yaml"))
    for name, keep in KEEP.items():
        figs = plots.simulation_figures(simulate(design, load_input(name)))
        for key, fig in figs.items():
            if (name, key) in AFTER:
                fig.savefig(OUT / f"after_{AFTER[name, key]}.png", dpi=DPI)
            if key in keep:
                plots.save(fig, OUT / f"stacked_E_{name}_{key}.png", dpi=DPI)
            else:
                plots.plt.close(fig)
    space = static_space(load_config(configs_dir() / "single.yaml"))
    modes = {f"{label} {d.isolator.part}×{d.n_iso}": analysis.modes(d) for label, _, d in space}
    plots.save(plots.plot_modes(modes, "Natural frequencies — single battery Designs A–F (vibration stiffness)"),
               OUT / "single_modes.png", dpi=DPI)
    plots.save(pareto_figure(configs_dir() / "stacked_E.yaml"), OUT / "after_pareto.png", dpi=DPI)
    print("wrote", sorted(p.name for p in OUT.glob("*.png")))
