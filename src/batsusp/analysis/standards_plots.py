"""Figures of the named standard profiles (``batsusp standards show``): PSD, sine schedule or pulse.

Every function returns a :class:`matplotlib.figure.Figure`; :func:`batsusp.analysis.plots.save` writes it.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..inputs import standards  # noqa: E402

_EXAMPLE_MASSES_KG = (5.0, 12.0, 100.0, 724.0)  # drawn for a mass rule when no mass is given


def _title(prof) -> str:
    tag = " [secondary source]" if prof.status == "S" else ""
    return f"{prof.name}: {prof.label}{tag}"


def plot_profile(prof):
    """The profile as a figure.

    Parameters
    ----------
    prof : batsusp.inputs.standards.Profile
        From :func:`batsusp.inputs.standards.profile`.

    Returns
    -------
    matplotlib.figure.Figure
        Random: the PSD of each axis on log-log axes (g²/Hz against Hz). Sine sweep: the peak
        acceleration schedule (g against Hz, log-log). Sine dwell: the peak per axis. Shock: the
        pulse (g against ms) with its tolerance corridor where the document gives one. A
        mass-rule profile given no battery mass is drawn at 5, 12, 100 and 724 kg.
    """
    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    if not prof.resolved:
        opts = {k: v for k, v in prof.choice.items() if k in prof.options and k not in ("axis", "name", "sample_rate_hz", "length_s", "seed")}
        for m in _EXAMPLE_MASSES_KG:
            try:
                sub = standards.profile(prof.name, mass_kg=m, **opts)
            except standards.ConfigError:
                continue
            _draw(ax, sub, f"{m:g} kg: ")
        ax.set_title(f"{prof.name}: by battery mass" + (" [secondary source]" if prof.status == "S" else ""))
    else:
        _draw(ax, prof, "")
        ax.set_title(_title(prof))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def _draw(ax, prof, prefix: str):
    if prof.psd:
        for a, p in prof.psd.items():
            f = np.geomspace(p.freq_hz[0], p.freq_hz[-1], 400)
            ax.loglog(f, p.psd_at(f), label=f"{prefix}{a} ({prof.axes[a]}), {p.grms_printed_g:.2f} grms")
            ax.loglog(p.freq_hz, p.psd_g2_hz, "o", ms=3, color=ax.lines[-1].get_color())
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel("PSD (g²/Hz)")
    elif prof.sweep:
        s = prof.sweep
        f = np.geomspace(s.f_start_hz, s.f_end_hz, 400)
        ax.loglog(f, s.schedule.peak_g(f), label=f"{prefix}peak acceleration, {s.cycle_s / 60:g} min per cycle")
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel("peak acceleration (g)")
    elif prof.dwell:
        d = prof.dwell
        t_ms = np.linspace(0, 3e3 / d.freq_hz, 300)
        for a, g in d.peak_g.items():
            ax.plot(t_ms, g * np.sin(2 * np.pi * d.freq_hz * t_ms * 1e-3), label=f"{prefix}{a} ({prof.axes[a]}): {g:g} g at {d.freq_hz:g} Hz")
        ax.set_xlabel("time (ms)")
        ax.set_ylabel("acceleration (g)")
    elif prof.pulse:
        p = prof.pulse
        end = max(p.end_ms, float(p.corridor_upper_t_ms[-1]) if p.corridor_upper_t_ms.size else 0.0)
        t_ms = np.linspace(0, 1.2 * end, 600)
        ax.plot(t_ms, p.accel_g(t_ms * 1e-3), label=f"{prefix}{p.shape} {p.peak_g:.3g} g, {p.duration_ms:g} ms")
        if p.corridor_lower_t_ms.size:
            ax.plot(p.corridor_lower_t_ms, p.corridor_lower_g, "k--", lw=0.8, label="corridor lower")
            ax.plot(p.corridor_upper_t_ms, p.corridor_upper_g, "k:", lw=0.8, label="corridor upper")
        ax.set_xlabel("time (ms)")
        ax.set_ylabel("acceleration (g)")


# --------------------------------------------------------------------------- designing to a standard

#: per tray axis, the expected peaks a random test is judged by: (label, response key, limit key or None)
_LIMITS = {
    "x": (("isolator {x} / rated travel", "iso_{x}_expected_peak_frac"), ("front/back clearance used", "clear_x")),
    "y": (("isolator {y} / rated travel", "iso_{y}_expected_peak_frac"), ("right/left clearance used", "clear_y")),
    "z": (("isolator compression / rated travel", "iso_comp_expected_peak_frac"),
          ("isolator tension / rated travel", "iso_tension_expected_peak_frac"),
          ("top/bottom clearance used", "clear_z")),
}


def standard_response_table(config, standard: str = "gb38031-2025-random", axis: str = "z", **options):
    """Every statically feasible isolator design of a config under one random standard, in the frequency domain.

    Parameters
    ----------
    config : path or str
        A config (shipped name or file); its parts give the designs (Tables 7-1/7-3, as
        ``batsusp designs``), each with the config's stops and damping.
    standard : str
        A random profile of :func:`batsusp.inputs.standards.list_standards`.
    axis : {'x', 'y', 'z'}
        The tray axis the test drives.
    **options
        The profile's options (``vehicle='m1n1'``, …).

    Returns
    -------
    (pandas.DataFrame, dict)
        One row per design: ``design``, ``isolator_part``, ``isolator_count``, the mode the
        driven axis dominates (``mode_hz``, ``mode_direction``; the one nearest the plateau if
        none) and whether it lies in the profile's plateau (``mode_in_plateau``), ``response_grms``,
        ``expected_peak_accel_g`` over the full test, the expected peaks as fractions of their
        limits (:data:`_LIMITS`: isolator travel per mode, clearance used), ``linear_valid``,
        ``feasible`` and ``reasons`` (:func:`batsusp.analysis.frequency.verdicts`, the design's stops
        taken as unengaged). The dict holds the arrays for :func:`plot_standard_response`:
        ``freq_hz``, ``input_psd_g2_hz`` (nf,), ``response_psd_g2_hz`` (n, nf), ``plateau_hz``
        (the profile's flat segment of highest level), ``profile`` and ``spectrum``.
    """
    import pandas as pd

    from ..inputs.records import load_input
    from ..model.config import load_config
    from ..model.space import static_space
    from . import frequency, linear, random_vibration, signals as analysis

    cfg = load_config(config)
    space = static_space(cfg)
    designs = [d for _, _, d in space]
    inp = load_input({"standard": standard, "axis": axis, "length_s": 2.0, **options}, mass_kg=cfg.battery.mass_kg)
    spec = frequency.input_spectrum(inp)
    if spec is None or spec.kind != "random":
        raise standards.ConfigError(f"standard: {standard} is not a random profile; allowed: the random ones of "
                                    "`batsusp standards list`")
    a = "xyz".index(axis)
    res = random_vibration.random_response(designs, spec.freq_hz, spec.level, spec.duration_s)
    verdicts = frequency.verdicts(designs, inp, spec)
    bp_f, bp_p = spec.bp_freq_hz, spec.bp_level
    flat = [(bp_f[i], bp_f[i + 1]) for i in range(len(bp_f) - 1) if np.isclose(bp_p[i], bp_p[i + 1])]
    plateau = max(flat, key=lambda fr: float(np.interp(fr[0], bp_f, bp_p))) if flat else (bp_f[0], bp_f[-1])
    mid = np.sqrt(plateau[0] * plateau[1])
    system = linear.linear_system(designs)
    rows = []
    for i, ((label, sd, d), v) in enumerate(zip(space, verdicts)):
        m = analysis.modes(d)
        along = [j for j, direction in enumerate(m.direction) if direction == axis]
        k = along[0] if along else int(np.argmin(np.abs(np.log(m.freqs_hz / mid))))  # the mode the axis drives
        clear = {"x": system.clearance_m[i, 0], "y": system.clearance_m[i, 1],
                 "z": min(system.clearance_m[i, 2], system.clearance_m[i, 3])}
        row = {"design": label, "isolator_part": sd.part, "isolator_count": sd.count,
               "mode_hz": float(m.freqs_hz[k]), "mode_direction": m.direction[k],
               "mode_in_plateau": bool(plateau[0] <= m.freqs_hz[k] <= plateau[1]),
               "response_grms": float(res[f"response_grms_{axis}"][i]),
               "expected_peak_accel_g": float(res[f"expected_peak_accel_{axis}_g"][i])}
        for name, key in _LIMITS[axis]:
            mode = {"x": d.axis_mode(0), "y": d.axis_mode(1)}
            name, key = name.format(**mode), key.format(**mode)
            row[name] = (float(res[f"corner_expected_peak_{key[-1]}_m"][i] / clear[key[-1]]) if key.startswith("clear_")
                         else float(res[key][i]))
        row.update(linear_valid=v["linear_valid"], feasible=v["verdict"]["feasible"],
                   reasons="; ".join(v["verdict"]["reasons"]))
        rows.append(row)
    arrays = {"freq_hz": spec.freq_hz, "input_psd_g2_hz": spec.level[:, a],
              "response_psd_g2_hz": res["response_psd_g2_hz"][:, :, a], "plateau_hz": plateau,
              "profile": inp.meta, "spectrum": spec, "axis": axis, "standard": standard}
    return pd.DataFrame(rows), arrays


def plot_standard_response(table, arrays, max_response_grms: float | None = None):
    """Designing to a standard: response PSDs against the profile, expected peaks against the limits.

    Parameters
    ----------
    table, arrays
        :func:`standard_response_table`.
    max_response_grms : float, optional
        A requirement's RMS limit (g), drawn on the right as a fraction like the others.

    Returns
    -------
    matplotlib.figure.Figure
        Left: the tray PSD of the profile (black) and each design's battery response PSD along
        the driven axis (log-log), the profile's plateau shaded and each design's mode nearest
        it marked. Right: per design, each expected peak over the full test as a fraction of its
        limit (rated travel, wall clearance, the RMS requirement): above 1 fails; the dashed
        line at the damping breakpoint (0.5 of travel) is where the linear model stops holding.
    """
    axis = arrays["axis"]
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 5), constrained_layout=True)
    f = arrays["freq_hz"]
    lo, hi = arrays["plateau_hz"]
    left.axvspan(lo, hi, color="0.9", label=f"plateau {lo:g}–{hi:g} Hz")
    left.loglog(f, arrays["input_psd_g2_hz"], "k", lw=2.5, label=f"{arrays['standard']} {axis} (tray)")
    for i, row in table.iterrows():
        line, = left.loglog(f, arrays["response_psd_g2_hz"][i], lw=1.2,
                            label=f"{row['design']} {row['isolator_part']}×{row['isolator_count']}: "
                                  f"{row['response_grms']:.2f} grms, {row['mode_direction']} mode {row['mode_hz']:.1f} Hz")
        left.axvline(row["mode_hz"], color=line.get_color(), lw=0.6, ls=":")
    left.set_xlabel("frequency (Hz)")
    left.set_ylabel(f"battery acceleration PSD, {axis} (g²/Hz)")
    left.set_ylim(max(1e-7, arrays["input_psd_g2_hz"][arrays["input_psd_g2_hz"] > 0].min() / 10), None)
    left.grid(True, which="both", alpha=0.3)
    left.legend(fontsize=7)
    left.set_title(f"response PSD against the profile ({arrays['spectrum'].duration_s / 3600:g} h per axis)")
    names = [c for c in table.columns if c.endswith("rated travel") or c.endswith("clearance used")]
    values = {n: table[n].to_numpy() for n in names}
    if max_response_grms:
        values[f"response grms / {max_response_grms:g} g"] = table["response_grms"].to_numpy() / max_response_grms
    x = np.arange(len(table))
    w = 0.8 / len(values)
    for j, (n, v) in enumerate(values.items()):
        right.bar(x + (j - (len(values) - 1) / 2) * w, v, w, label=n)
    right.axhline(1.0, color="r", lw=1.2, label="limit")
    right.axhline(0.5, color="0.4", lw=0.8, ls="--", label="damping breakpoint (travel)")
    right.set_xticks(x, [f"{r['design']}\n{r['isolator_part']}×{r['isolator_count']}" for _, r in table.iterrows()],
                     fontsize=8)
    right.set_ylabel("expected peak over the full test / limit")
    right.grid(True, axis="y", alpha=0.3)
    right.set_ylim(0, 1.3 * max(1.0, max(float(np.nanmax(v)) for v in values.values())))
    right.legend(fontsize=7, ncol=3, loc="upper center")
    right.set_title("expected peaks against the limits (frequency method)")
    fig.suptitle(f"Designing to {arrays['standard']} on {axis}: "
                 f"{int(table['feasible'].sum())} of {len(table)} designs pass")
    return fig
