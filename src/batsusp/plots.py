"""Figures (matplotlib, Agg): the ten of PlotResults (C.6.5), SRS (Fig 7-6), PSD (Fig 7-10), modes (Fig 7-43).

Every function returns its :class:`matplotlib.figure.Figure` so a notebook can show or restyle
it; :func:`write_simulation_figures` saves the set for one simulation as PNG files.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import analysis  # noqa: E402
from .units import G_M_S2, IN_M  # noqa: E402

AXES = ("X", "Y", "Z")
ISOLATION_HZ = 35.0


def _title(res, what: str) -> str:
    return f"{what} — {res.design.name} under {res.input.name}"


def _stacked_axes(n: int, title: str, sharex=True, figsize=(9, 7)):
    fig, axes = plt.subplots(n, 1, sharex=sharex, figsize=figsize, squeeze=False)
    fig.suptitle(title)
    return fig, axes[:, 0]


def time_series(t, columns, labels, ylabel: str, title: str, legends=None):
    """One subplot per entry of ``columns`` (each (n,) or (n, k)), sharing the time axis;
    ``legends[i]`` names the k lines of subplot i."""
    fig, axes = _stacked_axes(len(columns), title)
    for i, (ax, col, lab) in enumerate(zip(axes, columns, labels)):
        ax.plot(t, col, lw=0.8)
        ax.set_ylabel(f"{lab} [{ylabel}]" if ylabel else lab)
        ax.grid(True, alpha=0.3)
        if legends is not None and np.ndim(col) == 2:
            ax.legend(legends[i], fontsize=7, ncol=4, loc="upper right")
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    return fig


def plot_tray_accel(res):
    """1. Tray accelerations (the input)."""
    g = res.input.accel_g
    return time_series(res.t_s, [g[:, i] for i in range(3)], [f"tray {a}" for a in AXES], "g", _title(res, "Tray accelerations"))


def plot_states(res):
    """2. States: CG displacements (in) and Euler angles (deg)."""
    s = res.states
    return time_series(res.t_s, [s[:, 0:3] / IN_M, np.degrees(s[:, 3:6]), s[:, 6:9], s[:, 9:12]],
                       ["displacement [in]", "angle [deg]", "velocity [m/s]", "rate [rad/s]"], "",
                       _title(res, "States"),
                       legends=[("Dx", "Dy", "Dz"), ("φ", "θ", "ψ"), ("vx", "vy", "vz"), ("p", "q", "r")])


def plot_battery_accel(res):
    """3. Battery accelerations, body axes."""
    g = res.accel_body_m_s2 / G_M_S2
    return time_series(res.t_s, [g[:, i] for i in range(3)], [f"battery {a}" for a in AXES], "g",
                       _title(res, "Battery CG accelerations"))


def plot_corner_deflections(res, axis: int):
    """4–6. Deflections of the 8 corners along one axis, against the clearances (in)."""
    d = res.corner_defl_m[:, :, axis] / IN_M
    cl = res.design.clearance_m
    hi, lo = {0: (cl["x"], -cl["x"]), 1: (cl["y"], -cl["y"]), 2: (cl["bottom"], -cl["top"])}[axis]
    fig, axes = _stacked_axes(1, _title(res, f"{AXES[axis]} corner displacements"), figsize=(9, 4))
    ax = axes[0]
    ax.plot(res.t_s, d, lw=0.7)
    for lim, name in ((hi / IN_M, "clearance"), (lo / IN_M, None)):
        ax.axhline(lim, color="m", ls="--", lw=1, label=name)
    ax.legend([f"corner {i + 1}" for i in range(8)] + ["clearance"], fontsize=7, ncol=5, loc="upper right")
    ax.set_ylabel(f"{AXES[axis]} displacement [in]")
    ax.set_xlabel("time [s]")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def _worst_isolator(res) -> int:
    travel = res.design.travel_m()
    d = res.iso_defl_m
    frac = np.maximum.reduce([np.abs(d[:, :, 0]) / travel[0], np.abs(d[:, :, 1]) / travel[1],
                              d[:, :, 2] / travel[2], -d[:, :, 2] / travel[3]]).max(axis=0)
    return int(np.argmax(frac))


def plot_isolator_deflections(res, index: int | None = None):
    """7. Isolator deflections with rated-travel lines; bump stop contact shaded (as Fig 7-5)."""
    i = _worst_isolator(res) if index is None else index
    travel = res.design.travel_m() / IN_M
    d = res.iso_defl_m[:, i, :] / IN_M
    label = res.iso_labels()[i]
    modes = [res.design.axis_mode(0), res.design.axis_mode(1), "compression/tension"]
    fig, axes = _stacked_axes(3, _title(res, f"Isolator {label} deflections"))
    labels = res.arrays.bump_labels
    faces_of_axis = {0: ("front", "back"), 1: ("right", "left"), 2: ("top", "bottom")}
    for a, ax in enumerate(axes):
        ax.plot(res.t_s, d[:, a], lw=0.8)
        top, bottom = (travel[a], -travel[a]) if a < 2 else (travel[2], -travel[3])
        ax.axhline(top, color="m", ls=":", lw=1.2)
        ax.axhline(bottom, color="m", ls=":", lw=1.2)
        idx = [j for j, (face, _) in enumerate(labels) if face in faces_of_axis[a]]
        if idx:
            contact = (res.bump_pen_m[:, idx] > 0).any(axis=1)
            ax.fill_between(res.t_s, 0, 1, where=contact, color="r", alpha=0.2, lw=0,
                            transform=ax.get_xaxis_transform(), label="bump stop contact")
        ax.set_ylabel(f"{AXES[a]}: {modes[a]} [in]")
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    return fig


def plot_fft(res, axis: int):
    """8–10. Input and response in time, and their FFT amplitude spectra (FFTEval)."""
    gin = res.input.accel_g[:, axis]
    gout = res.accel_body_m_s2[:, axis] / G_M_S2
    f, a_in = analysis.fft_amplitude(gin, res.input.sample_rate_hz)
    _, a_out = analysis.fft_amplitude(gout, res.input.sample_rate_hz)
    fig, axes = _stacked_axes(3, _title(res, f"FFT — {AXES[axis]} direction"), sharex=False)
    axes[0].plot(res.t_s, gin, lw=0.7, label="input")
    axes[0].plot(res.t_s, gout, lw=0.7, label="response")
    axes[0].set_xlabel("time [s]")
    axes[0].set_ylabel("acceleration [g]")
    axes[0].legend(fontsize=7)
    for ax, amp, lab in ((axes[1], a_in, "input"), (axes[2], a_out, "response")):
        ax.plot(f, amp, lw=0.7)
        ax.set_xlim(0, min(200.0, f[-1]))
        ax.set_ylabel(f"|FFT| {lab} [g]")
        ax.grid(True, alpha=0.3)
    axes[2].set_xlabel("frequency [Hz]")
    fig.tight_layout()
    return fig


def _spectra(x, spec_input, spec_response, title, labels, xlabel, ylabel, vline_hz=None):
    """Input and response spectra per axis on log-log axes; responses may be a dict label → array."""
    fig, axes = plt.subplots(1, 3, figsize=(12, 4), squeeze=False)
    axes = axes[0]
    fig.suptitle(title)
    responses = spec_response if isinstance(spec_response, dict) else {labels[1]: spec_response}
    sel = x > 0
    for a, ax in enumerate(axes):
        if spec_input is not None:
            ax.loglog(x[sel], spec_input[sel, a], "k--", lw=1, label=labels[0])
        for name, s in responses.items():
            ax.loglog(x[sel], s[sel, a], lw=1, label=name)
        if vline_hz is not None:
            ax.axvline(vline_hz, color="r", ls=":", lw=1.2, label=f"{vline_hz:g} Hz")
        ax.set_title(f"{AXES[a]} axis")
        ax.set_xlabel(xlabel)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel(ylabel)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    return fig


def plot_srs(freqs_hz, srs_input, srs_response, title: str, labels=("input", "response")):
    """SRS of input and response per axis, log-log (as Fig 7-6). Arrays (len(freqs), 3) in g;
    ``srs_response`` may be a dict label → array to overlay several designs (Fig 7-11)."""
    return _spectra(np.asarray(freqs_hz), srs_input, srs_response, title, labels, "natural frequency [Hz]",
                    "peak absolute acceleration [g] (Q = 10)")


def plot_psd(freq_hz, psd_input, psd_response, title: str, labels=("input", "response")):
    """PSD of input and response per axis with the 35 Hz line (as Fig 7-10); ``psd_response``
    may be a dict label → array to overlay designs (Figs 7-15..7-17)."""
    return _spectra(np.asarray(freq_hz), psd_input, psd_response, title, labels, "frequency [Hz]", "PSD [g²/Hz]",
                    vline_hz=ISOLATION_HZ)


def modes_by_direction(m) -> np.ndarray:
    """Frequencies ordered x, y, z, roll, pitch, yaw: each the lowest mode that DOF dominates (NaN if none)."""
    out = np.full(6, np.nan)
    for f, d in sorted(zip(m.freqs_hz, m.direction)):
        i = analysis.DOF_NAMES.index(d)
        if np.isnan(out[i]):
            out[i] = f
    return out


def plot_modes(modes_by_design: dict, title: str = "Natural frequencies"):
    """Natural frequencies per design as grouped bars, one group per dominant direction (as Fig 7-43)."""
    names = list(modes_by_design)
    freqs = np.array([modes_by_direction(modes_by_design[n]) for n in names])  # (designs, 6)
    fig, ax = plt.subplots(figsize=(10, 4.5))
    width = 0.8 / len(names)
    x = np.arange(6)
    for i, name in enumerate(names):
        ax.bar(x + (i - (len(names) - 1) / 2) * width, freqs[i], width, label=name)
    ax.set_xticks(x, [f"{d} mode" for d in analysis.DOF_NAMES])
    ax.set_ylabel("natural frequency [Hz]")
    ax.set_title(title)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=7, ncol=min(6, len(names)))
    fig.tight_layout()
    return fig


def simulation_figures(res) -> dict:
    """The ten PlotResults figures plus the SRS (shock inputs) or PSD (vibration inputs)."""
    figs = {
        "01_tray_accel": plot_tray_accel(res),
        "02_states": plot_states(res),
        "03_battery_accel": plot_battery_accel(res),
        "04_corners_x": plot_corner_deflections(res, 0),
        "05_corners_y": plot_corner_deflections(res, 1),
        "06_corners_z": plot_corner_deflections(res, 2),
        "07_isolator": plot_isolator_deflections(res),
        "08_fft_x": plot_fft(res, 0),
        "09_fft_y": plot_fft(res, 1),
        "10_fft_z": plot_fft(res, 2),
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
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def write_simulation_figures(res, out_dir: Path) -> list[Path]:
    """Save :func:`simulation_figures` as ``out_dir/<nn_name>.png``."""
    return [save(fig, Path(out_dir) / f"{name}.png") for name, fig in simulation_figures(res).items()]




def plot_pareto(table, pick_id: str | None = None, title: str = "Bump stop trade-off"):
    """Severe against typical shock peak acceleration of every feasible design, coloured by silicone
    area; the Pareto front ringed and the flow chart's pick starred."""
    feas = table[table["feasible_all"]]
    fig, ax = plt.subplots(figsize=(7, 5))
    sc = ax.scatter(feas["typical_peak_g"], feas["severe_peak_g"], c=feas["silicone_area_in2"], s=12, cmap="viridis")
    front = feas[feas["pareto"]]
    ax.scatter(front["typical_peak_g"], front["severe_peak_g"], s=60, facecolors="none", edgecolors="r",
               label="Pareto front")
    if pick_id is not None and (table["design_id"] == pick_id).any():
        p = table[table["design_id"] == pick_id].iloc[0]
        ax.scatter([p["typical_peak_g"]], [p["severe_peak_g"]], marker="*", s=200, c="k", label="flow chart pick")
    fig.colorbar(sc, ax=ax, label="silicone area [in²]")
    ax.set_xlabel("typical shock peak acceleration [g]")
    ax.set_ylabel("severe shock peak acceleration [g]")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig
