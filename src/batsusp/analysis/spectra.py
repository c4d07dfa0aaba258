"""The spectra of one time history, as the ``srs``, ``fds`` and ``psd`` commands print and save them.

A time history is a shipped input (by name), a record file, or a ``timeseries.parquet`` of
``batsusp simulate`` (then the response too). :func:`srs_spectrum`, :func:`fds_spectrum` and :func:`psd_spectrum`
return a :class:`Spectrum`: the table to print (:class:`batsusp.core.tables.Table`, headed columns
with units), the whole spectrum as a frame (written as CSV beside the PNG), the figure, and
the isolation at 35 Hz for a PSD with a response. :func:`write_spectrum` writes
``<stem>.png`` and ``<stem>.csv`` to a folder: by default (:func:`default_folder`) the folder of
FILE, or the current folder for a shipped input's name.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core.tables import Column, Table

_AXES = "xyz"
#: the frequencies the PSD table prints (the whole spectrum goes to the CSV), besides ``at_hz``
_PSD_TABLE_HZ = (1.5, 2.5, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 300.0)


@dataclass
class Spectrum:
    """One spectrum of a time history: what to print, what to save, what to draw."""

    name: str
    table: Table
    frame: object  # pandas.DataFrame: every frequency
    figure: object  # matplotlib Figure
    isolation_db: dict | None = None  # axis -> dB at the isolation frequency (PSD with a response)
    extra: dict = field(default_factory=dict)


def default_folder(file) -> Path:
    """Where a spectrum of FILE goes without ``--out``: beside FILE, or the current folder when
    FILE is a shipped input's name (no file of that name here)."""
    p = Path(file)
    return p.resolve().parent if p.exists() else Path.cwd()


def _columns(freq_key: str, freq_head: str, unit: str, has_out: bool, kind: str, fmt: str) -> list:
    cols = [Column(freq_key, freq_head, "Hz", ".2f")]
    cols += [Column(f"input_{a}_{kind}", f"in {a}", unit, fmt) for a in _AXES]
    if has_out:
        cols += [Column(f"response_{a}_{kind}", f"out {a}", unit, fmt) for a in _AXES]
    return cols


def _response_spectrum(file, kind: str, compute, f_min_hz: float, f_max_hz: float, per_octave: int,
                       unit: str, key: str, fmt: str, title: str, plot) -> Spectrum:
    """A spectrum over natural frequencies (the SRS's and the FDS's machinery): ``compute(g, sr,
    freqs)`` of the input and, for a ``timeseries.parquet``, the response; columns
    ``f_n_hz``, ``input_{x,y,z}_<key>`` and ``response_{x,y,z}_<key>``; ``plot(f, in, out, title)``."""
    import pandas as pd

    from ..core.errors import BatsuspError
    from ..inputs.records import read_history
    from . import signals as analysis

    if per_octave < 1:
        raise BatsuspError(f"--per-octave: {per_octave}; allowed: an integer ≥ 1")
    sr, gin, gout, name = read_history(file)
    if f_max_hz > sr / 2:  # above Nyquist the record says nothing (and the FDS would resample to 10 × f_max)
        raise BatsuspError(f"--f-max: {f_max_hz:g} Hz is above the record's Nyquist frequency; allowed: ≤ {sr / 2:g} Hz")
    f = analysis.srs_freqs(f_min_hz, f_max_hz, per_octave)
    s_in = compute(gin, sr, f)
    s_out = None if gout is None else compute(gout, sr, f)
    cols = {"f_n_hz": f, **{f"input_{a}_{key}": s_in[:, i] for i, a in enumerate(_AXES)}}
    if s_out is not None:
        cols.update({f"response_{a}_{key}": s_out[:, i] for i, a in enumerate(_AXES)})
    frame = pd.DataFrame(cols)
    table = Table(kind, frame.to_dict("records"), _columns("f_n_hz", "f_n", unit, s_out is not None, key, fmt),
                  title=f"{title}, {per_octave} per octave) of {name}")
    fig = plot(f, s_in, s_out if s_out is not None else {}, f"{kind.upper()} — {name}")
    return Spectrum(name, table, frame, fig)


def srs_spectrum(file, q: float = 10.0, f_min_hz: float = 1.0, f_max_hz: float = 200.0, per_octave: int = 12) -> Spectrum:
    """The shock response spectrum (maximax absolute acceleration) of a time history.

    The table holds every natural frequency, ``per_octave`` per octave from ``f_min_hz`` up to
    ``f_max_hz`` (:func:`batsusp.analysis.signals.srs_freqs`); columns ``input_{x,y,z}_g`` and, for a
    ``timeseries.parquet``, ``response_{x,y,z}_g``.
    """
    from . import signals as analysis
    from .plots import plot_srs

    return _response_spectrum(file, "srs", lambda g, sr, f: analysis.srs(g, sr, f, q), f_min_hz, f_max_hz, per_octave,
                              "g", "g", ".3f", f"SRS (maximax absolute acceleration, Q = {q:g}", plot_srs)


def fds_spectrum(file, q: float = 10.0, b: float = 6.0, f_min_hz: float = 1.0, f_max_hz: float = 200.0,
                 per_octave: int = 6) -> Spectrum:
    """The fatigue damage spectrum (rainflow, :func:`batsusp.analysis.fds.fds`) of a time history.

    Every natural frequency, ``per_octave`` per octave from ``f_min_hz`` up to ``f_max_hz``;
    columns ``input_{x,y,z}_damage`` and, for a ``timeseries.parquet``, ``response_{x,y,z}_damage``
    (relative damage Σ nᵢ·Aᵢᵇ, gᵇ).
    """
    from .fds import fds
    from .plots import plot_fds

    return _response_spectrum(file, "fds", lambda g, sr, f: fds(g, sr, f, q, b), f_min_hz, f_max_hz, per_octave,
                              f"g^{b:g}", "damage", ".3e", f"FDS (rainflow, absolute acceleration, Q = {q:g}, b = {b:g}",
                              lambda f, d_in, d_out, title: plot_fds(f, d_in, d_out, title, b))


def psd_spectrum(file, resolution_hz: float = 0.5, at_hz: float = 35.0) -> Spectrum:
    """The power spectral density (Welch, Hann, 50 % overlap) of a time history, and the
    isolation at ``at_hz`` (1/3-octave band average) when it has a response.

    The table holds the bins nearest :data:`_PSD_TABLE_HZ` and ``at_hz`` inside the record's
    band; the frame (CSV) every bin, columns ``f_hz``, ``input_{x,y,z}_g2_hz`` and
    ``response_{x,y,z}_g2_hz``.
    """
    import pandas as pd

    from ..core.errors import BatsuspError
    from ..inputs.records import read_history
    from . import signals as analysis
    from .plots import plot_psd

    if not resolution_hz > 0:
        raise BatsuspError(f"--resolution: {resolution_hz:g} Hz; allowed: a resolution > 0 Hz")
    sr, gin, gout, name = read_history(file)
    f, p_in = analysis.psd(gin, sr, resolution_hz)
    p_out = None if gout is None else analysis.psd(gout, sr, resolution_hz)[1]
    cols = {"f_hz": f, **{f"input_{a}_g2_hz": p_in[:, i] for i, a in enumerate(_AXES)}}
    if p_out is not None:
        cols.update({f"response_{a}_g2_hz": p_out[:, i] for i, a in enumerate(_AXES)})
    frame = pd.DataFrame(cols)
    picks = sorted({int(np.argmin(np.abs(f - t))) for t in (*_PSD_TABLE_HZ, at_hz) if f[0] <= t <= f[-1]})
    iso = None
    notes = []
    if p_out is not None:
        res = analysis.isolation_at(at_hz, gin, gout, sr, resolution_hz=resolution_hz)
        iso = {a: float(d) for a, d in zip(_AXES, res.db)}
        notes.append(f"isolation at {at_hz:g} Hz (1/3-octave band average): "
                     + ", ".join(f"{a} {d:+.1f} dB" for a, d in iso.items()))
    table = Table("psd", frame.iloc[picks].to_dict("records"),
                  _columns("f_hz", "f", "g²/Hz", p_out is not None, "g2_hz", ".3e"),
                  title=f"PSD (Welch, Hann, 50 % overlap, {f[1] - f[0]:.3g} Hz resolution) of {name}", notes=notes)
    fig = plot_psd(f, p_in, p_out if p_out is not None else {}, f"PSD — {name}")
    return Spectrum(name, table, frame, fig, iso)


def write_spectrum(spec: Spectrum, folder, stem: str) -> list[Path]:
    """Write ``<stem>.png`` (the figure) and ``<stem>.csv`` (every frequency) into ``folder``."""
    from .plots import save

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    png = save(spec.figure, folder / f"{stem}.png")
    csv = folder / f"{stem}.csv"
    spec.frame.to_csv(csv, index=False)
    return [png, csv]
