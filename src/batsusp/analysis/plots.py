"""Figures (matplotlib, Agg): the ten of PlotResults (C.6.5), SRS (Fig 7-6), PSD (Fig 7-10), modes
(Fig 7-43) and the bump stop trade-off (Pareto front).

Every function returns its :class:`matplotlib.figure.Figure` so a notebook can show or restyle
it; :func:`write_simulation_figures` saves the set for one simulation as PNG files. Each figure
is meant to read without the text beside it: units in every axis label, a legend entry only
for what is drawn and distinct (placed outside the axes so it hides no data), and the number a
figure is about (worst isolator, isolation at 35 Hz, designs at one point) printed on it.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..core.units import G_M_S2, IN_M  # noqa: E402
from . import signals as analysis  # noqa: E402

_AXES = ("X", "Y", "Z")
_ISOLATION_HZ = 35.0
#: isolation (transmissibility < 1) starts above √2·f_n: modes below this isolate the cells at 35 Hz
_ISOLATED_BELOW_HZ = _ISOLATION_HZ / np.sqrt(2.0)
#: walls each axis' positive and negative corner deflection approach, with their clearance key
_WALLS = {0: (("front", "x"), ("back", "x")), 1: (("right", "y"), ("left", "y")), 2: (("bottom", "bottom"), ("top", "top"))}
_OUTSIDE = dict(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=7)


def _title(res, what: str) -> str:
    return f"{what} — {res.design.name} under {res.input.name}"


def _figure(nrows: int, title: str, ncols: int = 1, sharex=True, figsize=(9, 7)):
    """A figure with an (nrows, ncols) grid of axes and constrained layout (room for outside legends)."""
    fig, axes = plt.subplots(nrows, ncols, sharex=sharex, figsize=figsize, squeeze=False, layout="constrained")
    fig.suptitle(title)
    return fig, axes


def _time_series(t, columns, labels, ylabel: str, title: str, legends=None):
    """One subplot per entry of ``columns``, sharing the time axis.

    Parameters
    ----------
    t : array (n,)
        Time [s].
    columns : list of arrays
        Each (n,) or (n, k).
    labels : list of str
        y-axis label per subplot.
    ylabel : str
        Unit appended to every label as ``[unit]`` ("" when the labels carry their own units).
    title : str
        Figure title.
    legends : list of sequences of str, optional
        ``legends[i]`` names the k lines of subplot i (a legend outside the axes).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = _figure(len(columns), title)
    for i, (ax, col, lab) in enumerate(zip(axes[:, 0], columns, labels)):
        lines = ax.plot(t, col, lw=0.8)
        ax.set_ylabel(f"{lab} [{ylabel}]" if ylabel else lab)
        ax.grid(True, alpha=0.3)
        if legends is not None and np.ndim(col) == 2:
            for line, name in zip(lines, legends[i]):
                line.set_label(name)
            ax.legend(**_OUTSIDE)
    axes[-1, 0].set_xlabel("time [s]")
    return fig


def _plot_tray_accel(res):
    """1. Tray accelerations (the input), g per axis.

    Returns
    -------
    matplotlib.figure.Figure
    """
    g = res.input.accel_g
    return _time_series(res.t_s, [g[:, i] for i in range(3)], [f"tray {a}" for a in _AXES], "g", _title(res, "Tray accelerations"))


def plot_states(res):
    """2. The 12 states in one unit system: CG displacements [in] and velocities [in/s], Euler
    angles [deg] and body rates [deg/s].

    Returns
    -------
    matplotlib.figure.Figure
    """
    s = res.states
    return _time_series(res.t_s, [s[:, 0:3] / IN_M, s[:, 6:9] / IN_M, np.degrees(s[:, 3:6]), np.degrees(s[:, 9:12])],
                        ["displacement [in]", "velocity [in/s]", "angle [deg]", "angular rate [deg/s]"], "",
                        _title(res, "States"),
                        legends=[("Dx", "Dy", "Dz"), ("vx", "vy", "vz"), ("φ roll", "θ pitch", "ψ yaw"), ("p", "q", "r")])


def plot_battery_accel(res):
    """3. Battery CG accelerations, body axes, g.

    Returns
    -------
    matplotlib.figure.Figure
    """
    g = res.accel_body_m_s2 / G_M_S2
    return _time_series(res.t_s, [g[:, i] for i in range(3)], [f"battery {a}" for a in _AXES], "g",
                        _title(res, "Battery CG accelerations"))


def distinct_curves(curves: np.ndarray, tol_frac: float = 0.02) -> list[list[int]]:
    """Columns of ``curves`` (n, k) grouped so each group's curves stay within ``tol_frac`` of
    the whole plot's span of its first curve (indistinguishable at a figure's line width)."""
    span = float(np.ptp(curves)) or 1.0
    groups: list[list[int]] = []
    for i in range(curves.shape[1]):
        for g in groups:
            if np.max(np.abs(curves[:, i] - curves[:, g[0]])) <= tol_frac * span:
                g.append(i)
                break
        else:
            groups.append([i])
    return groups


def _names(prefix: str, idx) -> str:
    nums = [str(i + 1) for i in idx]
    return f"{prefix} {nums[0]}" if len(nums) == 1 else f"{prefix}s {', '.join(nums)}"


def plot_corner_deflections(res, axis: int):
    """4–6. Deflections of the 8 corners along one axis against the two walls' clearances (in).

    Corners whose curves coincide at the figure's resolution share one line colour and one
    legend entry; the clearance lines name their wall; every crossing past a clearance is marked
    (else the closest approach is printed).

    Parameters
    ----------
    res : SimResult
    axis : int
        0 (X, front/back walls), 1 (Y, right/left), 2 (Z, bottom/top).

    Returns
    -------
    matplotlib.figure.Figure
    """
    d = res.corner_defl_m[:, :, axis] / IN_M
    t = res.t_s
    cl = res.design.clearance_m
    (pos_wall, pos_key), (neg_wall, neg_key) = _WALLS[axis]
    hi, lo = cl[pos_key] / IN_M, -cl[neg_key] / IN_M
    fig, axes = _figure(1, _title(res, f"{_AXES[axis]} corner displacements"), figsize=(9, 4))
    ax = axes[0, 0]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, grp in enumerate(distinct_curves(d)):
        for j, c in enumerate(grp):
            ax.plot(t, d[:, c], lw=0.8, color=colours[k % len(colours)], label=_names("corner", grp) if j == 0 else "_")
    ax.axhline(hi, color="m", ls="--", lw=1, label=f"{pos_wall} wall (clearance {hi:+.2f} in)")
    ax.axhline(lo, color="m", ls="-.", lw=1, label=f"{neg_wall} wall (clearance {lo:+.2f} in)")
    beyond = (d > hi) | (d < lo)
    starts = beyond & ~np.vstack([np.zeros((1, 8), bool), beyond[:-1]])  # first sample of each excursion
    ti, ci = np.nonzero(starts)
    if ti.size:
        ax.plot(t[ti], np.where(d[ti, ci] > hi, hi, lo), "rx", ms=7, mew=1.5, ls="none",
                label=f"wall crossing ({ti.size}, {len(set(ci))} corners)")
    else:
        gap = min(hi - d.max(), d.min() - lo)
        wall = pos_wall if hi - d.max() <= d.min() - lo else neg_wall
        ax.set_title(f"no wall crossing; closest approach {gap:.3f} in to the {wall} wall", fontsize=9)
    ax.set_ylabel(f"{_AXES[axis]} displacement [in]")
    ax.set_xlabel("time [s]")
    ax.grid(True, alpha=0.3)
    ax.legend(**_OUTSIDE)
    return fig


def isolator_travel_fractions(res) -> np.ndarray:
    """(n_iso, 4): each isolator's peak deflection as a fraction of its rated travel in the modes
    loaded by X, Y, compression and tension (the four modes of :meth:`Design.travel_m`)."""
    travel = res.design.travel_m()
    d = res.iso_defl_m
    return np.stack([np.abs(d[:, :, 0]).max(axis=0) / travel[0], np.abs(d[:, :, 1]).max(axis=0) / travel[1],
                     np.maximum(d[:, :, 2].max(axis=0), 0) / travel[2],
                     np.maximum(-d[:, :, 2].min(axis=0), 0) / travel[3]], axis=1)


def _worst_isolator(res) -> int:
    return int(np.argmax(isolator_travel_fractions(res).max(axis=1)))


def plot_isolator_deflections(res, index: int | None = None):
    """7. One isolator's deflections with its rated travel and the stop contact bands (as Fig 7-5).

    Parameters
    ----------
    res : SimResult
    index : int, optional
        The isolator to show; by default the worst, the one using the largest fraction of its
        rated travel in any mode. The title names it and says why.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels (X, Y, Z; in). Each has the deflection (legend: its peak fraction of rated
        travel), the rated-travel lines and, where stops of that axis engaged, shaded contact.
    """
    frac = isolator_travel_fractions(res)
    worst = index is None
    i = _worst_isolator(res) if worst else index
    travel = res.design.travel_m() / IN_M
    d = res.iso_defl_m[:, i, :] / IN_M
    label = res.iso_labels()[i]
    modes = [res.design.axis_mode(0), res.design.axis_mode(1), "comp", "tension"]
    m = int(np.argmax(frac[i]))
    why = (f"worst of {len(frac)}: largest fraction of rated travel, {100 * frac[i, m]:.0f} % {modes[m]}" if worst
           else f"chosen; peak {100 * frac[i, m]:.0f} % of rated {modes[m]} travel")
    fig, axes = _figure(3, _title(res, f"Isolator {label} deflections") + f"\n{why}", figsize=(10, 7))
    faces_of_axis = {0: ("front", "back"), 1: ("right", "left"), 2: ("top", "bottom")}
    bump_faces = [face for face, _ in res.arrays.bump_labels]
    for a, ax in enumerate(axes[:, 0]):
        if a < 2:
            peak = f"peak {100 * frac[i, a]:.0f} % of rated {modes[a]}"
            ax.plot(res.t_s, d[:, a], lw=0.8, label=f"isolator {label}: {peak}")
            ax.axhline(travel[a], color="m", ls=":", lw=1.2, label=f"rated {modes[a]} travel ±{travel[a]:.2f} in")
            ax.axhline(-travel[a], color="m", ls=":", lw=1.2, label="_")
        else:
            peak = f"peak {100 * frac[i, 2]:.0f} % comp, {100 * frac[i, 3]:.0f} % tension"
            ax.plot(res.t_s, d[:, a], lw=0.8, label=f"isolator {label}: {peak}")
            ax.axhline(travel[2], color="m", ls=":", lw=1.2, label=f"rated compression +{travel[2]:.2f} in")
            ax.axhline(-travel[3], color="m", ls="-.", lw=1.2, label=f"rated tension −{travel[3]:.2f} in")
        idx = [j for j, face in enumerate(bump_faces) if face in faces_of_axis[a]]
        contact = (res.bump_pen_m[:, idx] > 0).any(axis=1) if idx else np.zeros(len(res.t_s), bool)
        if contact.any():
            faces = [f for f in faces_of_axis[a] if any((res.bump_pen_m[:, j] > 0).any() for j in idx if bump_faces[j] == f)]
            ax.fill_between(res.t_s, 0, 1, where=contact, color="r", alpha=0.2, lw=0,
                            transform=ax.get_xaxis_transform(), label=f"{'/'.join(faces)} stop contact")
        ax.set_ylabel(f"{_AXES[a]}: {modes[a] if a < 2 else 'comp (+) / tension (−)'} [in]")
        ax.grid(True, alpha=0.3)
        ax.legend(**_OUTSIDE)
    axes[-1, 0].set_xlabel("time [s]")
    return fig


def _plot_fft(res, axis: int):
    """8–10. Input and response in time [g], and their FFT amplitude spectra [g] (FFTEval).

    Returns
    -------
    matplotlib.figure.Figure
    """
    gin = res.input.accel_g[:, axis]
    gout = res.accel_body_m_s2[:, axis] / G_M_S2
    f, a_in = analysis.fft_amplitude(gin, res.input.sample_rate_hz)
    _, a_out = analysis.fft_amplitude(gout, res.input.sample_rate_hz)
    fig, axes = _figure(3, _title(res, f"FFT — {_AXES[axis]} direction"), sharex=False)
    axes = axes[:, 0]
    axes[0].plot(res.t_s, gin, lw=0.7, label="input")
    axes[0].plot(res.t_s, gout, lw=0.7, label="response")
    axes[0].set_xlabel("time [s]")
    axes[0].set_ylabel("acceleration [g]")
    axes[0].legend(**_OUTSIDE)
    fmax = min(200.0, f[-1])
    for ax, amp, lab in ((axes[1], a_in, "input"), (axes[2], a_out, "response")):
        sel = f <= fmax
        ax.plot(f[sel], amp[sel], lw=0.7)
        ax.set_xlim(0, fmax)
        ax.set_ylabel(f"|FFT| {lab} [g]")
        ax.grid(True, alpha=0.3)
    axes[2].set_xlabel("frequency [Hz]")
    return fig


def input_band(freq_hz, spec, floor: float = 1e-6) -> tuple[float, float]:
    """The band where an input spectrum carries its content: the lowest and highest positive
    frequencies at which some axis is within ``floor`` of that axis' peak (e.g. a vibration
    input that stops at 300 Hz ends the band at 300 Hz, not at the Nyquist frequency)."""
    f = np.asarray(freq_hz)
    s = np.asarray(spec).reshape(len(f), -1)
    pos = f > 0
    live = pos[:, None] & (s >= floor * s[pos].max(axis=0))
    rows = np.nonzero(live.any(axis=1))[0]
    return float(f[rows[0]]), float(f[rows[-1]])


def _spectra(x, spec_input, responses: dict, title: str, input_label: str, xlabel: str, ylabel: str,
             key_table=None, xlim=None, decades: float | None = None, vlines=(), notes=None):
    """Input and response spectra per axis (log-log) with one legend outside the three panels.

    ``responses`` maps a legend key to an (n, 3) array; ``key_table`` maps keys to the full
    design labels written into the legend (wrapped). ``decades`` limits y to that many decades
    below the peak shown; ``notes[a]`` is printed under panel a's title.
    """
    x = np.asarray(x)
    sel = x > 0 if xlim is None else (x >= xlim[0]) & (x <= xlim[1])
    key_table = key_table or {}

    def legend_text(key):
        full = key_table.get(key)
        return key if full is None else f"{key}  " + "\n      ".join(_wrap_parts(full, 110))

    n_lines = sum(legend_text(k).count("\n") + 1 for k in responses)
    height = 4.2 + (0.16 * n_lines if key_table else 0.0)
    fig, axes = _figure(1, title, ncols=3, sharex=False, figsize=(13, height))
    axes = axes[0]
    for a, ax in enumerate(axes):
        shown = []
        if spec_input is not None:
            ax.loglog(x[sel], spec_input[sel, a], "k--", lw=1.2, label=input_label)
            shown.append(spec_input[sel, a])
        for key, s in responses.items():
            ax.loglog(x[sel], s[sel, a], lw=1, label=legend_text(key))
            shown.append(s[sel, a])
        for hz, text in vlines:
            ax.axvline(hz, color="r", ls=":", lw=1.2, label=text)
        if decades is not None:
            vals = np.concatenate(shown)
            vals = vals[np.isfinite(vals) & (vals > 0)]
            top = vals.max()
            bottom = max(vals.min(), top * 10.0 ** -decades)
            ax.set_ylim(bottom, top * (top / bottom) ** 0.05)  # 5 % headroom on the log scale
        ax.set_xlim(x[sel][0], x[sel][-1])
        ax.set_title(f"{_AXES[a]} axis" + ("" if notes is None else "\n" + "\n".join(textwrap.wrap(notes[a], 48))),
                     fontsize=9)
        ax.set_xlabel(xlabel)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel(ylabel)
    handles, labels = axes[0].get_legend_handles_labels()
    where = "outside lower center" if key_table else "outside right upper"
    fig.legend(handles, labels, loc=where, fontsize=7, ncol=1)
    return fig


def _wrap_parts(text: str, width: int) -> list[str]:
    """``text`` in lines of at most ``width`` characters, broken only between its "; " parts
    (a design label's groups) unless one part alone is longer."""
    lines: list[str] = []
    for part in text.split("; "):
        if lines and len(lines[-1]) + 2 + len(part) <= width:
            lines[-1] += "; " + part
        else:
            if lines:
                lines[-1] += ";"
            lines.extend(textwrap.wrap(part, width) or [""])
    return lines


def _as_responses(spec_response, label: str) -> dict:
    return dict(spec_response) if isinstance(spec_response, dict) else {label: spec_response}


def plot_srs(freqs_hz, srs_input, srs_response, title: str, labels=("input", "response"), key_table=None):
    """SRS of input and response per axis, log-log (as Fig 7-6; overlays as Fig 7-11).

    Parameters
    ----------
    freqs_hz : array (n,)
        Natural frequencies [Hz].
    srs_input : array (n, 3) or None
        The input's SRS [g] (dashed black).
    srs_response : array (n, 3) or dict
        The response SRS [g], or a mapping legend key → array to overlay several designs.
    title : str
    labels : (str, str)
        Legend names of input and (single) response.
    key_table : dict, optional
        Legend key → full design label (e.g. ``{"#1": design_label(...)}``), written out in
        the legend below the panels so short keys still tell the designs apart.

    Returns
    -------
    matplotlib.figure.Figure
    """
    return _spectra(freqs_hz, srs_input, _as_responses(srs_response, labels[1]), title, labels[0],
                    "natural frequency [Hz]", "peak absolute acceleration [g] (Q = 10)", key_table)


def plot_fds(freqs_hz, fds_input, fds_response, title: str, b: float = 6.0, labels=("input", "response"), key_table=None):
    """Fatigue damage spectra of input and response per axis, log-log (relative damage gᵇ;
    :func:`batsusp.analysis.fds.fds`). Arguments as :func:`plot_srs`; ``b`` the Basquin exponent."""
    return _spectra(freqs_hz, fds_input, _as_responses(fds_response, labels[1]), title, labels[0],
                    "natural frequency [Hz]", f"relative damage Σ n·A^b [g^{b:g}]", key_table, decades=12.0)


def plot_psd(freq_hz, psd_input, psd_response, title: str, labels=("input", "response"), key_table=None,
             decades: float = 8.0):
    """PSD of input and response per axis (as Fig 7-10; overlays as Figs 7-15..7-17).

    The frequency axis spans the input's band (:func:`input_band`), the PSD axis ``decades``
    below the highest value shown; a line marks 35 Hz and each panel prints the response/input
    ratio there (1/3-octave band average, :func:`batsusp.analysis.signals.isolation_from_psd`; negative
    dB = isolated).

    Parameters
    ----------
    freq_hz : array (n,)
    psd_input : array (n, 3)
        Input PSD [g²/Hz].
    psd_response : array (n, 3) or dict
        Response PSD [g²/Hz], or a mapping legend key → array.
    title : str
    labels : (str, str)
    key_table : dict, optional
        Legend key → full design label (see :func:`plot_srs`).
    decades : float

    Returns
    -------
    matplotlib.figure.Figure
    """
    f = np.asarray(freq_hz)
    responses = _as_responses(psd_response, labels[1])
    xlim = input_band(f, psd_input)
    iso = {k: analysis.isolation_from_psd(_ISOLATION_HZ, f, psd_input, p).db for k, p in responses.items()}
    single = len(responses) == 1
    notes = [f"response/input at {_ISOLATION_HZ:g} Hz: {next(iter(iso.values()))[a]:+.1f} dB" if single else
             f"response/input at {_ISOLATION_HZ:g} Hz [dB]: " + ", ".join(f"{k}\u00a0{v[a]:+.1f}" for k, v in iso.items())  # key and value kept on one line
             for a in range(3)]
    return _spectra(f, psd_input, responses, title, labels[0], "frequency [Hz]", "PSD [g²/Hz]", key_table,
                    xlim=xlim, decades=decades, vlines=[(_ISOLATION_HZ, f"{_ISOLATION_HZ:g} Hz cell resonance")],
                    notes=notes)


def _modes_by_direction(m) -> np.ndarray:
    """Frequencies ordered x, y, z, roll, pitch, yaw: each the lowest mode that DOF dominates (NaN if none)."""
    out = np.full(6, np.nan)
    for f, d in sorted(zip(m.freqs_hz, m.direction)):
        i = analysis.DOF_NAMES.index(d)
        if np.isnan(out[i]):
            out[i] = f
    return out


def plot_modes(modes_by_design: dict, title: str = "Natural frequencies"):
    """Natural frequencies per design as grouped bars, one group per dominant direction (as Fig 7-43),
    with the 35 Hz cell resonance and the 35/√2 Hz line below which a mode isolates it.

    Parameters
    ----------
    modes_by_design : dict
        Design name → :func:`batsusp.analysis.signals.modes` result.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
        One axes; the legend (designs, reference lines) outside on the right.
    """
    names = list(modes_by_design)
    freqs = np.array([_modes_by_direction(modes_by_design[n]) for n in names])  # (designs, 6)
    fig, axes = _figure(1, title, figsize=(11, 4.5))
    ax = axes[0, 0]
    width = 0.8 / len(names)
    x = np.arange(6)
    for i, name in enumerate(names):
        ax.bar(x + (i - (len(names) - 1) / 2) * width, freqs[i], width, label=name)
    ax.axhline(_ISOLATION_HZ, color="r", ls="--", lw=1.2, label=f"{_ISOLATION_HZ:g} Hz cell resonance")
    ax.axhline(_ISOLATED_BELOW_HZ, color="k", ls=":", lw=1.2,
               label=f"35/√2 = {_ISOLATED_BELOW_HZ:.1f} Hz: modes below\nisolate the cells at 35 Hz")
    ax.set_xticks(x, [f"{d} mode" for d in analysis.DOF_NAMES])
    ax.set_ylabel("natural frequency [Hz]")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(**_OUTSIDE)
    return fig


def simulation_figures(res) -> dict:
    """The ten PlotResults figures plus the SRS (shock inputs) or PSD (vibration inputs).

    Returns
    -------
    dict
        ``"<nn>_<name>"`` → Figure.
    """
    figs = {
        "01_tray_accel": _plot_tray_accel(res),
        "02_states": plot_states(res),
        "03_battery_accel": plot_battery_accel(res),
        "04_corners_x": plot_corner_deflections(res, 0),
        "05_corners_y": plot_corner_deflections(res, 1),
        "06_corners_z": plot_corner_deflections(res, 2),
        "07_isolator": plot_isolator_deflections(res),
        "08_fft_x": _plot_fft(res, 0),
        "09_fft_y": _plot_fft(res, 1),
        "10_fft_z": _plot_fft(res, 2),
    }
    gin = res.input.accel_g
    gout = res.accel_body_m_s2 / G_M_S2
    sr = res.input.sample_rate_hz
    if res.input.kind == "shock":
        f = analysis.srs_freqs(1.0, min(200.0, sr / 10), 12)
        figs["11_srs"] = plot_srs(f, analysis.srs(gin, sr, f), analysis.srs(gout, sr, f), _title(res, "SRS"))
    else:
        f, p_in = analysis.psd(gin, sr)
        _, p_out = analysis.psd(gout, sr)
        figs["11_psd"] = plot_psd(f, p_in, p_out, _title(res, "PSD"))
    return figs


def save(fig, path: Path, dpi: int = 110) -> Path:
    """Write ``fig`` as PNG (parents created) and close it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def write_simulation_figures(res, out_dir: Path) -> list[Path]:
    """Save :func:`simulation_figures` as ``out_dir/<nn_name>.png``."""
    return [save(fig, Path(out_dir) / f"{name}.png") for name, fig in simulation_figures(res).items()]


def _points_at_one_place(x, y, radius: float = 1 / 25) -> np.ndarray:
    """Cluster index per point: a point within ``radius`` (fraction of each axis' span, about a
    marker's width) of a cluster's first point joins it, so overlapping markers become one."""
    def scaled(v):
        span = np.ptp(v)
        return np.zeros(len(v)) if span <= 1e-9 * max(1.0, np.abs(v).max()) else (v - v.min()) / span

    pts = np.stack([scaled(np.asarray(x, float)), scaled(np.asarray(y, float))], axis=1)
    centres, idx = [], np.empty(len(pts), int)
    for i, p in enumerate(pts):
        if centres:
            dist = np.max(np.abs(np.asarray(centres) - p), axis=1)
            j = int(np.argmin(dist))
            if dist[j] <= radius:
                idx[i] = j
                continue
        centres.append(p)
        idx[i] = len(centres) - 1
    return idx


def _degenerate(ax, which: str, value: float, unit: str) -> None:
    """An axis where every point has one value: one tick at it, narrow limits, and saying so."""
    lim = (value - 0.02 * abs(value or 1.0), value + 0.02 * abs(value or 1.0))
    (ax.set_xlim if which == "x" else ax.set_ylim)(*lim)
    (ax.set_xticks if which == "x" else ax.set_yticks)([value], [f"{value:.4g}"])
    label = (ax.get_xlabel if which == "x" else ax.get_ylabel)()
    (ax.set_xlabel if which == "x" else ax.set_ylabel)(f"{label}\n(one value, {value:.4g} {unit}, for every design)")


def plot_pareto(table, pick_id: str | None = None, title: str = "Bump stop trade-off"):
    """Severe against typical shock peak acceleration of every design feasible under both shocks.

    Designs that fall on one spot (within 1/25 of each axis' span, about a marker) share one marker whose area
    grows with their number and which is labelled with it (``×n``, and ``k on front`` when the
    Pareto front of severe peak, typical peak and silicone area has members there); so the
    front's count in the text matches the figure. Colour: the least silicone area at the spot.
    An axis on which every design has one value shows that value alone. A table with
    ``p_feasible_all_inputs`` (a sweep with ``uncertainty:``) is coloured by it instead.

    Parameters
    ----------
    table : DataFrame
        Columns ``typical_peak_g``, ``severe_peak_g``, ``silicone_area_in2``, ``feasible_all``,
        ``pareto`` and ``design_id`` (:func:`batsusp.tools.optimize.exhaustive`).
    pick_id : str, optional
        The flow chart's pick, starred.
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    feas = table[table["feasible_all"]]
    fig, axes = _figure(1, title, figsize=(8, 5.5))
    ax = axes[0, 0]
    ax.set_xlabel("typical shock peak acceleration [g]")
    ax.set_ylabel("severe shock peak acceleration [g]")
    ax.grid(True, alpha=0.3)
    if feas.empty:
        ax.text(0.5, 0.5, f"none of {len(table)} designs is feasible under both shocks", ha="center",
                transform=ax.transAxes)
        return fig
    x, y = feas["typical_peak_g"].to_numpy(float), feas["severe_peak_g"].to_numpy(float)
    area, front = feas["silicone_area_in2"].to_numpy(float), feas["pareto"].to_numpy(bool)
    cl = _points_at_one_place(x, y)
    spots = np.unique(cl)
    n = np.array([np.sum(cl == c) for c in spots])
    k = np.array([np.sum(front[cl == c]) for c in spots])
    sx = np.array([x[cl == c].mean() for c in spots])
    sy = np.array([y[cl == c].mean() for c in spots])
    sa = np.array([area[cl == c].min() for c in spots])
    size = 25.0 * n * min(1.0, 600.0 / (25.0 * n.max()))  # area ∝ count, the largest 600 pt²
    robust = "p_feasible_all_inputs" in feas.columns  # a sweep with uncertainty: colour by p_feasible
    if robust:
        pf = feas["p_feasible_all_inputs"].to_numpy(float)
        sp = np.array([pf[cl == c].max() for c in spots])
    sc = ax.scatter(sx, sy, c=sp if robust else sa, s=size, cmap="RdYlGn" if robust else "viridis",
                    vmin=0.0 if robust else None, vmax=1.0 if robust else None, edgecolors="0.3", linewidths=0.5,
                    zorder=2, label=f"feasible designs ({len(feas)} at {len(spots)} spots; area ∝ count)")
    on = k > 0
    ax.scatter(sx[on], sy[on], s=size[on] + 90, facecolors="none", edgecolors="r", linewidths=1.5, zorder=3,
               label=f"Pareto front ({int(front.sum())} designs at {int(on.sum())} spots)")
    for px, py, cnt, kk in zip(sx, sy, n, k):
        if cnt > 1 or kk > 0:
            text = f"×{cnt}" + (f", {kk} on front" if kk and cnt > 1 else "")
            ax.annotate(text, (px, py), xytext=(8, 6), textcoords="offset points", fontsize=8,
                        color="r" if kk else "0.2")
    if pick_id is not None and (table["design_id"] == pick_id).any():
        p = table[table["design_id"] == pick_id].iloc[0]
        ax.scatter([p["typical_peak_g"]], [p["severe_peak_g"]], marker="*", s=220, c="k", zorder=4,
                   label="flow chart pick")
    if robust:
        fig.colorbar(sc, ax=ax, label="p_feasible under tolerances, all inputs (best at the spot)")
    elif np.ptp(sa) > 0:
        fig.colorbar(sc, ax=ax, label="least silicone area at the spot [in²]")
    else:
        ax.set_title(f"every design: {sa[0]:.4g} in² silicone", fontsize=9)
    for which, v, unit in (("x", x, "g"), ("y", y, "g")):
        if np.ptp(v) <= 1e-9 * max(1.0, np.abs(v).max()):
            _degenerate(ax, which, float(v[0]), unit)
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.16), fontsize=8, ncol=1, frameon=False)
    return fig


def plot_damage_trade(table, keys: dict, title: str):
    """Severe shock peak against life damage (log) per design: feasible designs filled, the
    others hollow, the Pareto front joined (:func:`batsusp.sweep.summary.damage_trade`'s table:
    ``severe_peak_g``, ``life_damage``, ``feasible_all``, ``pareto``; ``keys`` design → label)."""
    fig, axes = _figure(1, title, figsize=(8, 5.5))
    ax = axes[0, 0]
    x, y = table["severe_peak_g"].to_numpy(float), table["life_damage"].to_numpy(float)
    ok, front = table["feasible_all"].to_numpy(bool), table["pareto"].to_numpy(bool)
    ax.scatter(x[~ok], y[~ok], facecolors="none", edgecolors="0.5", label="not feasible under every input")
    ax.scatter(x[ok], y[ok], color="C0", label="feasible under every input")
    if front.any():
        order = np.argsort(x[front])
        ax.plot(x[front][order], y[front][order], "C3-o", label="Pareto front")
    for did, xi, yi in zip(table.index, x, y):
        ax.annotate(keys.get(did, str(did)), (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_yscale("log")
    ax.set_xlabel("severe shock peak acceleration [g] (largest axis)")
    ax.set_ylabel("life damage at 35 Hz [g^b] (largest axis)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return fig
