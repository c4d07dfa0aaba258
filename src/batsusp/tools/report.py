"""``batsusp report OUT``: a Markdown report of a sweep's dataset, with its figures.

Feasible counts per input, the best feasible designs per metric, the trade-off of severe
against typical shock peak acceleration (Pareto front of the two and the silicone area), and
SRS overlays of the top designs from the stored spectra; PSD overlays re-simulate the top
designs under the vibration input (the sweep keeps no time history).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..model.labels import design_label, varying_columns
from .explore import EXPLORE_DIR

_TOP = 5


def top_designs(df, n: int = _TOP) -> list[str]:
    """The n designs feasible under every input with the lowest severe (else first shock) peak
    acceleration. A design that fails any input is never a top design; with none feasible under
    all inputs there are none."""
    from ..sweep.summary import feasible_all_inputs, peak_accel_g

    ok = feasible_all_inputs(df)
    good = df[df["design_id"].map(ok)]
    shocks = good[good["input_kind"] == "shock"]
    if shocks.empty:
        return list(dict.fromkeys(good["design_id"]))[:n]
    first = shocks["input"].iloc[0]
    sev = shocks[shocks["input"] == ("severe_shock" if "severe_shock" in set(shocks["input"]) else first)].copy()
    sev["peak"] = peak_accel_g(sev)
    return list(sev.sort_values("peak")["design_id"].head(n))


def _is_trade_study(df) -> bool:
    """A sweep of 8 designs or fewer: its report overlays every design, feasible or not."""
    return df["design_id"].nunique() <= 8


def _design_verdicts(df) -> dict:
    """Per design id: "feasible under every input", or "NOT feasible under <input>: <reasons>"
    for each input it fails (the rows' own reasons)."""
    out = {}
    for did, rows in df.groupby("design_id", sort=False):
        bad = rows[~rows["feasible"].astype(bool)]
        out[did] = ("feasible under every input" if bad.empty else
                    "; ".join(f"NOT feasible under {r['input']}: {r['reasons']}" for _, r in bad.iterrows()))
    return out


_REPORT_DIR = "_report"  # the leading underscore keeps pandas.read_parquet(OUT) reading only the dataset


def write_report(out_dir, top: int = _TOP) -> Path:
    """Write ``OUT/_report/report.md`` and its PNG figures; returns the report's path.

    Parameters
    ----------
    out_dir : str or path
        A sweep's dataset folder (:func:`batsusp.sweep.run_sweep`).
    top : int
        Designs shown in the overlays: the best ``top`` feasible under every input
        (:func:`top_designs`); a trade study of ≤ 8 shows all of them, each with its verdict.

    Returns
    -------
    pathlib.Path
        ``out_dir/_report/report.md``: feasible counts, the summary table, the trade-off figure
        (Pareto front of severe and typical peak and silicone area), SRS and PSD overlays.

    Raises
    ------
    batsusp.core.errors.BatsuspError
        ``out_dir`` holds no sweep, or one with no designs.

    Examples
    --------
    >>> import tempfile
    >>> from batsusp import run_sweep, write_report
    >>> out = tempfile.mkdtemp()
    >>> _ = run_sweep("trade_damping", out)
    >>> path = write_report(out)
    >>> path.name, sorted(p.name for p in path.parent.glob("*.png"))
    ('report.md', ['psd_vibration.png', 'srs_severe_shock.png'])
    """
    import pandas as pd

    from ..analysis import plots, signals as analysis
    from ..sweep import read_manifest, summary_table, trade_table
    from ..sweep.summary import feasible_all_inputs

    out = Path(out_dir)
    manifest = read_manifest(out, "report")
    df = pd.read_parquet(out)
    rep = out / _REPORT_DIR
    rep.mkdir(exist_ok=True)
    freqs = np.array(manifest["srs_freqs_hz"])
    name = manifest["config"].get("name", out.name)
    study = _is_trade_study(df)
    picks = list(dict.fromkeys(df["design_id"])) if study else top_designs(df, top)
    vary = varying_columns(df.drop_duplicates("design_id"))
    first = df.drop_duplicates("design_id").set_index("design_id")
    label = {d: design_label(first.loc[d], vary) for d in picks}
    key = {d: f"#{i + 1}" for i, d in enumerate(picks)}  # short legend keys; the figures list the labels
    lines = [f"# Sweep report: {name}", "",
             f"{manifest['n_designs_total']} designs in the space, {manifest['n_designs']} after static pruning "
             f"({', '.join(f'{v} by {k}' for k, v in manifest['pruned'].items()) or 'none pruned'}), "
             f"inputs {', '.join(manifest['inputs'])}.", "", "```", summary_table(df), "```", ""]
    page = out / EXPLORE_DIR / "index.html"
    if page.exists():  # batsusp explore OUT wrote it
        lines += [f"Explore every design interactively: [{EXPLORE_DIR}/index.html](../{EXPLORE_DIR}/index.html) "
                  "(`batsusp explore` wrote it; it opens from disk).", ""]
    figures = []
    inputs = list(dict.fromkeys(df["input"]))
    shock_inputs = [i for i in inputs if (df["input"] == i).any() and df.loc[df["input"] == i, "input_kind"].iloc[0] == "shock"]
    if len(shock_inputs) >= 2:
        sev, typ = shock_inputs[0], shock_inputs[-1]
        t = trade_table(df, sev, typ).reset_index()
        path = plots.save(plots.plot_pareto(t, None, f"{name}: {sev} vs {typ} peak acceleration"), rep / "pareto.png")
        figures.append(path)
        lines += ["## Trade-off", "", f"{int(t['feasible_all'].sum())} designs are feasible under every input, "
                  f"{int(t['pareto'].sum())} of them on the Pareto front of {sev} peak, {typ} peak and silicone area.",
                  *([f"Colour: p_feasible, the share of each design's tolerance samples (up to "
                     f"{int(t['robust_samples'].iloc[0])}, sampled until the verdict is decided) feasible under every "
                     f"input; {int(feasible_all_inputs(df, 'feasible_robust').sum())} designs are "
                     "feasible_robust under every input."] if "p_feasible_all_inputs" in t.columns else []),
                  "", f"![trade-off]({path.name})", ""]
    if any(c.startswith("life_damage_") for c in df.columns) and shock_inputs:
        lines += _durability_section(df, shock_inputs[0], name, rep, figures, {d: key[d] for d in picks})
    if study:
        verdicts = _design_verdicts(df)
        best = top_designs(df, top)
        lines += ["## Every design of the trade study", "",
                  "A trade study (8 designs or fewer) shows every design in its overlays, feasible or not, with "
                  "its verdict; only those feasible under every input can be a pick"
                  + (f" (best by severe-shock peak: #{picks.index(best[0]) + 1})." if best else
                     ". **No design is feasible under every input.**"), ""]
        for did in picks:
            lines.append(f"- {key[did]} `{did}` {label[did]}: {verdicts[did]}")
    else:
        lines += ["## Top designs", "",
                  "The designs feasible under every input, by peak acceleration under the severe shock."
                  + ("" if picks else " **No design is feasible under every input.**"), ""]
        for did in picks:
            lines.append(f"- {key[did]} `{did}` {label[did]}")
    lines.append("")
    plan_inputs = {i.name: i for i in _plan(manifest).inputs} if shock_inputs else {}
    for inp in shock_inputs:
        sub = df[df["input"] == inp].set_index("design_id")
        curves = {key[d]: np.column_stack([np.asarray(sub.loc[d, f"srs_{a}_g"]) for a in "xyz"]) for d in picks}
        tray = plan_inputs.get(inp)
        srs_in = None if tray is None else analysis.srs(tray.accel_g, tray.sample_rate_hz, freqs)
        path = plots.save(plots.plot_srs(freqs, srs_in, curves, f"{name}: SRS under {inp}",
                                         key_table={key[d]: label[d] for d in picks}), rep / f"srs_{inp}.png")
        figures.append(path)
        lines += [f"![SRS under {inp}]({path.name})", ""]
    vib = [i for i in inputs if i not in shock_inputs]
    if vib:
        path = _psd_overlay(manifest, picks, key, label, vib[0], rep / f"psd_{vib[0]}.png", name)
        if path is not None:
            figures.append(path)
            iso = df[(df["input"] == vib[0]) & df["design_id"].isin(picks)]
            lines += [f"![PSD under {vib[0]}]({path.name})", "",
                      "| design | isolation at 35 Hz x / y / z [dB] |", "|---|---|"]
            for d in picks:
                r = iso[iso["design_id"] == d].iloc[0]
                lines.append(f"| {key[d]} | {r['isolation_35hz_x_db']:.1f} / {r['isolation_35hz_y_db']:.1f} / "
                             f"{r['isolation_35hz_z_db']:.1f} |")
            lines.append("")
    path = rep / "report.md"
    path.write_text("\n".join(lines))
    return path


def _durability_section(df, severe, name, rep, figures, keys) -> list[str]:
    """The report's severe peak against 35 Hz life damage: a table of every design and its figure."""
    from ..analysis import plots
    from ..sweep.summary import damage_trade

    t = damage_trade(df, severe)
    keys = {d: keys.get(d, d[:8]) for d in t.index}
    path = plots.save(plots.plot_damage_trade(t, keys, f"{name}: {severe} peak vs 35 Hz life damage"), rep / "damage.png")
    figures.append(path)
    inputs = [c[: -len("_share")] for c in t.columns if c.endswith("_share")]
    margins = [c for c in t.columns if c.startswith("margin_max_damage_ratio_")]
    lines = ["## Durability: severe peak against 35 Hz life damage", "",
             f"The life damage is the fatigue damage spectrum of the battery's response at 35 Hz summed over the "
             f"mission (docs/durability.md). {int(t['feasible_all'].sum())} designs are feasible under every input, "
             f"{int(t['pareto'].sum())} of them on the Pareto front of {severe} peak and 35 Hz life damage (largest axis).", "",
             "| design | feasible | front | " + f"{severe} peak [g] | life damage 35 Hz x / y / z | "
             + " / ".join(inputs) + " share | " + " | ".join(margins) + (" |" if margins else ""),
             "|---|---|---|---|---|---|" + "---|" * len(margins)]
    for did, r in t.sort_values("severe_peak_g").iterrows():
        lines.append(f"| {keys[did]} `{did}` | {'yes' if r['feasible_all'] else 'no'} | {'yes' if r['pareto'] else ''} | "
                     f"{r['severe_peak_g']:.1f} | " + " / ".join(f"{r[f'life_damage_{a}']:.3g}" for a in "xyz") + " | "
                     + " / ".join(f"{r[f'{i}_share']:.3g}" for i in inputs) + " | "
                     + " | ".join(f"{r[m]:+.3g}" for m in margins) + (" |" if margins else ""))
    return lines + ["", f"![severe peak against life damage]({path.name})", ""]


def _plan(manifest):
    """The sweep's plan (designs and inputs), re-made from the manifest's config."""
    from ..sweep import plan_from_config

    return plan_from_config(manifest["config"], Path(manifest.get("config_dir") or "."), manifest["chunk_size"])


def _psd_overlay(manifest, picks, key, label, input_name, path, name):
    """Re-simulate the picked designs under the vibration input and overlay their PSDs."""
    from ..analysis import plots, signals as analysis
    from ..analysis.simulation import simulate
    from ..model.space import design_id, design_params

    plan = _plan(manifest)
    inp = next((i for i in plan.inputs if i.name == input_name), None)
    if inp is None:
        return None
    wanted = set(picks)
    found = {}
    for i in range(len(plan.space)):
        d = plan.space.design(i)
        did = design_id(design_params(d))
        if did in wanted:
            found[did] = d
        if len(found) == len(wanted):
            break
    f, p_in = analysis.psd(inp.accel_g, inp.sample_rate_hz)
    curves = {}
    for did in picks:
        if did in found:
            res = simulate(found[did], inp)
            curves[key[did]] = analysis.psd(res.accel_body_m_s2 / 9.81, inp.sample_rate_hz)[1]
    return plots.save(plots.plot_psd(f, p_in, curves, f"{name}: PSD under {input_name}",
                                     key_table={k: label[d] for d, k in key.items() if k in curves}), path)
