"""Reading a sweep's table: which designs pass every input, the best per metric, the trade-off.

A design that fails any input is never a best design nor on the Pareto front.
"""

from __future__ import annotations

import numpy as np

from ..model.labels import design_label, legend, varying_columns

#: metrics for the end-of-sweep table: column, lower is better
BEST_METRICS = ("peak_accel_x_g", "peak_accel_y_g", "peak_accel_z_g", "srs_max_z_g", "max_iso_comp_frac",
                "silicone_area_in2", "isolation_35hz_z_db")
#: the width the printed summary keeps to (a terminal's 100 columns)
SUMMARY_WIDTH = 100


def _legend(rows, vary, width: int = SUMMARY_WIDTH) -> list[str]:
    """Notes naming the designs of ``rows`` by their short labels within ``width``
    (:func:`batsusp.model.labels.legend`); the full labels are in the rows (csv, json), the report
    and ``export-design``."""
    lines = legend(rows, vary, width)
    return lines + ["  (full labels: batsusp report, or batsusp export-design OUT DESIGN_ID)"] if lines else []


#: the battery's peak acceleration per body axis (g), one column each in a sweep's rows
_PEAK_ACCEL_COLUMNS = ["peak_accel_x_g", "peak_accel_y_g", "peak_accel_z_g"]


def peak_accel_g(rows):
    """The largest of the three axes' peak acceleration (g), per row of ``rows``."""
    return rows[_PEAK_ACCEL_COLUMNS].max(axis=1)


def feasible_all_inputs(df, column: str = "feasible"):
    """Per ``design_id``: feasible under every input of the dataset.

    Parameters
    ----------
    df : pandas.DataFrame
        Sweep rows (:func:`batsusp.sweep.read_results`), one per design × input.
    column : str
        The verdict column: ``feasible``, or ``feasible_robust`` for a sweep with
        ``uncertainty:`` (robust under every input).

    Returns
    -------
    pandas.Series of bool
        Indexed by ``design_id``. The designs to pick from: a design that fails one input is
        no candidate (``df[df.design_id.map(feasible_all_inputs(df))]``).

    Examples
    --------
    >>> import pandas as pd
    >>> rows = pd.DataFrame({"design_id": ["a", "a", "b", "b"], "input": ["shock", "vib"] * 2,
    ...                      "feasible": [True, True, True, False]})
    >>> feasible_all_inputs(rows).to_dict()
    {'a': True, 'b': False}
    """
    return df.groupby("design_id", sort=False)[column].all()


def summary_tables(df) -> list:
    """The end-of-sweep summary as tables (:class:`batsusp.core.tables.Table`): ``inputs``, designs
    and feasible designs per input (and under all inputs), and ``best``, the best design per
    metric and input among the designs feasible under every input (a design that fails one
    input is no candidate). A sweep with ``uncertainty:`` adds a ``robust`` count per input and
    the table ``robust``, the designs ranked by robustness (:func:`robust_ranking`).

    Parameters
    ----------
    df : pandas.DataFrame
        Sweep rows (:func:`batsusp.sweep.read_results`).

    Returns
    -------
    list of batsusp.core.tables.Table
        ``inputs`` (columns ``input``, ``designs``, ``feasible``) and ``best`` (``input``,
        ``metric``, ``value``, ``design_id``, ``label``), as ``batsusp report --format`` prints them.
        The text view keeps to :data:`SUMMARY_WIDTH` columns: the best designs are named below
        the table by their short labels (:func:`batsusp.model.labels.short_label`); csv and json
        carry the full ``label``.
    """
    from ..core.tables import Column, Table

    robust = "feasible_robust" in df.columns
    counts = [{"input": name, "designs": len(g), "feasible": int(g["feasible"].sum()),
               **({"robust": int(g["feasible_robust"].sum())} if robust else {})}
              for name, g in df.groupby("input", sort=False)]
    ok_all = feasible_all_inputs(df)
    counts.append({"input": "all inputs", "designs": int(ok_all.size), "feasible": int(ok_all.sum()),
                   **({"robust": int(feasible_all_inputs(df, "feasible_robust").sum())} if robust else {})})
    vary = varying_columns(df.drop_duplicates("design_id"))
    good = df[df["design_id"].map(ok_all)]
    best = []
    for name, g in good.groupby("input", sort=False):
        for col in BEST_METRICS:
            if col not in g or g[col].isna().all():
                continue
            r = g.loc[g[col].idxmin()]
            best.append({"input": name, "metric": col, "value": float(r[col]), "design_id": r["design_id"],
                         "label": design_label(r, vary), "_row": r})
    legend = _legend([b.pop("_row") for b in best], vary)
    return [Table("inputs", counts, [Column("input", align="<"), Column("designs"), Column("feasible"),
                                     *([Column("robust")] if robust else [])]),
            *([robust_ranking(df)] if robust else []),
            *([_damage_table(df, vary)] if "life_damage_35hz_z" in df.columns and (df["input_kind"] == "shock").any() else []),
            Table("best", best, [Column("input", align="<"), Column("metric", align="<"), Column("value", fmt=".3f"),
                                 Column("design_id", align="<")],
                  title="best design per metric, among the designs feasible under all inputs:",
                  notes=legend if best else ["  no design is feasible under all inputs"])]


def summary_table(df) -> str:
    """Designs and feasible designs per input, and the best design per metric and input among
    the designs feasible under every input (a design that fails one input is no candidate).

    Parameters
    ----------
    df : pandas.DataFrame
        Sweep rows (:func:`batsusp.sweep.read_results`).

    Returns
    -------
    str
        The table ``batsusp sweep`` prints at its end: counts per input and for all inputs, then
        per input and metric of :data:`BEST_METRICS` (lower is better) the best design's value,
        id and label (:func:`batsusp.model.labels.design_label`); :func:`summary_tables` rendered as text.

    Examples
    --------
    See :func:`batsusp.sweep.run_sweep`.
    """
    from ..core.tables import render

    return render(summary_tables(df))


def robust_ranking(df, n: int = 10):
    """The ``n`` most robust designs as a table (``robust``): by the share of tolerance samples
    feasible under every input (``p_feasible_all_inputs``), then nominally feasible first, then
    the lowest peak acceleration under the first input."""
    from ..core.tables import Column, Table

    first = df["input"].iloc[0]
    d = df[df["input"] == first].copy()
    d["peak"] = peak_accel_g(d)
    d["feasible_all"] = d["design_id"].map(feasible_all_inputs(df))
    d["robust_all"] = d["design_id"].map(feasible_all_inputs(df, "feasible_robust"))
    d = d.sort_values(["p_feasible_all_inputs", "feasible_all", "peak"], ascending=[False, False, True], kind="stable")
    vary = varying_columns(df.drop_duplicates("design_id"))
    top = [r for _, r in d.head(n).iterrows()]
    rows = [{"p_feasible_all_inputs": float(r["p_feasible_all_inputs"]), "feasible_robust": bool(r["robust_all"]),
             "feasible": bool(r["feasible_all"]), "fragile_to": r["fragile_to"] if isinstance(r["fragile_to"], str) else "",
             "design_id": r["design_id"], "label": design_label(r, vary)} for r in top]
    samples = int(d["robust_samples"].iloc[0])
    return Table("robust", rows, [Column("p_feasible_all_inputs", "p", fmt=".2f"), Column("feasible_robust", "robust"),
                                  Column("feasible", "nominal"), Column("fragile_to", align="<"),
                                  Column("design_id", align="<")],
                 title=f"designs by robustness (up to {samples} tolerance samples each, until decided; "
                       "p = share feasible under every input):",
                 notes=_legend(top, vary))


#: the trade-off's objectives, all minimised (columns of :func:`trade_table`)
OBJECTIVES = ("severe_peak_g", "typical_peak_g", "silicone_area_in2")


def pareto_mask(values: np.ndarray) -> np.ndarray:
    """Rows of ``values`` (n, k) not dominated by any other row (all objectives minimised)."""
    n = values.shape[0]
    keep = np.ones(n, dtype=bool)
    for i in range(n):
        if not keep[i]:
            continue
        dominated_by = np.all(values <= values[i], axis=1) & np.any(values < values[i], axis=1)
        if dominated_by.any():
            keep[i] = False
    return keep


def trade_table(df, severe: str, typical: str):
    """One row per design: its peak acceleration (largest axis) under the ``severe`` and the
    ``typical`` shock input, silicone area, ``feasible_all`` (under every input of ``df``) and
    ``pareto`` (feasible under every input and on the front of :data:`OBJECTIVES`).

    The columns of ``df`` (one row per design × input) that do not depend on the input come
    from the severe input's rows; the index is ``design_id``."""
    sev = df[df["input"] == severe].set_index("design_id")
    typ = df[df["input"] == typical].set_index("design_id")
    out = sev.copy()
    out["severe_peak_g"] = peak_accel_g(sev)
    out["typical_peak_g"] = peak_accel_g(typ).reindex(sev.index)
    out["feasible_all"] = feasible_all_inputs(df).reindex(sev.index).fillna(False).astype(bool)
    out["pareto"] = False
    feas = out[out["feasible_all"]]
    if len(feas):
        mask = pareto_mask(feas[list(OBJECTIVES)].to_numpy())
        out.loc[feas.index[mask], "pareto"] = True
    return out


def damage_trade(df, severe: str, at_hz: float = 35.0):
    """Per design (index ``design_id``): the severe shock's peak against the life damage at
    ``at_hz`` (a sweep with ``mission:``, docs/durability.md).

    Columns ``severe_peak_g`` (largest axis), ``life_damage_{x,y,z}`` and ``life_damage``
    (the largest axis), ``<input>_share`` (each input's part of the largest axis' damage), the
    ``margin_max_damage_ratio_*`` margins when the sweep has them, ``feasible_all`` (under every
    input) and ``pareto``: feasible under every input and on the front of severe peak and
    life damage (both minimised).
    """
    from ..model.mission import damage_key

    k = damage_key(at_hz)
    sev = df[df["input"] == severe].set_index("design_id")
    out = sev[[c for c in sev.columns if c.startswith("margin_max_damage_ratio_")]].copy()
    out["severe_peak_g"] = peak_accel_g(sev)
    life = sev[[f"life_damage_{k}_{a}" for a in "xyz"]].to_numpy(float)
    for c, a in enumerate("xyz"):
        out[f"life_damage_{a}"] = life[:, c]
    out["life_damage"] = life.max(axis=1)
    worst = np.argmax(life, axis=1)
    for name, rows in df.groupby("input", sort=False):
        share = rows.set_index("design_id").reindex(sev.index)[[f"damage_{k}_{a}" for a in "xyz"]].to_numpy(float)
        with np.errstate(divide="ignore", invalid="ignore"):
            out[f"{name}_share"] = share[np.arange(len(share)), worst] / out["life_damage"].to_numpy()
    out["feasible_all"] = feasible_all_inputs(df).reindex(sev.index).fillna(False).astype(bool)
    out["pareto"] = False
    feas = out[out["feasible_all"]]
    if len(feas):
        out.loc[feas.index[pareto_mask(feas[["severe_peak_g", "life_damage"]].to_numpy())], "pareto"] = True
    return out


#: a sweep's end table of severe peak against life damage lists every design up to this many, else the front
_DAMAGE_ROWS = 16


def _damage_table(df, vary):
    """The ``damage`` table of :func:`summary_tables`: per design the severe (first shock)
    input's peak beside the 35 Hz life damage (:func:`damage_trade`), every design of a sweep of
    up to :data:`_DAMAGE_ROWS`, else the Pareto front's."""
    from ..core.tables import Column, Table

    severe = df.loc[df["input_kind"] == "shock", "input"].iloc[0]
    t = damage_trade(df, severe).sort_values("severe_peak_g")
    shown = t if len(t) <= _DAMAGE_ROWS else t[t["pareto"]]
    first = df.drop_duplicates("design_id").set_index("design_id")
    margins = [c for c in t.columns if c.startswith("margin_max_damage_ratio_")]
    rows = [{"design_id": did, "severe_peak_g": float(r["severe_peak_g"]), "life_damage_35hz": float(r["life_damage"]),
             **{m: float(r[m]) for m in margins}, "feasible_all": bool(r["feasible_all"]), "pareto": bool(r["pareto"]),
             "label": design_label(first.loc[did], vary)} for did, r in shown.iterrows()]
    return Table("damage", rows, [Column("severe_peak_g", f"{severe} peak", "g", ".1f"),
                                  Column("life_damage_35hz", "life damage 35 Hz", "g^b", ".3e"),
                                  *[Column(m, f"ratio margin {m[-1]}", "", "+.3g") for m in margins],
                                  Column("feasible_all", "feasible"), Column("pareto", "front"),
                                  Column("design_id", align="<")],
                 notes=_legend([first.loc[did].to_dict() | {"design_id": did} for did in shown.index], vary),
                 title="severe peak against the mission's life damage at 35 Hz (largest axis; docs/durability.md)"
                       + ("" if len(t) <= _DAMAGE_ROWS else f", the {len(shown)} designs of the Pareto front") + ":")
