"""Analyses of section 7.2 and appendix C.6: SRS, PSD, isolation at 35 Hz, FFT, modes, transmissibility.

Plain functions over numpy arrays; signals are ``(n,)`` or ``(n, columns)`` with one column
per axis, units carried by the caller (g in, g out for the spectra).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ..core.errors import BatsuspError
from ..model.kernel import FAST, SRS_BLOCK, SRS_STATE, srs_push, srs_residual, srs_work

# --------------------------------------------------------------------------- SRS


def srs_freqs(f_min_hz: float = 1.0, f_max_hz: float = 200.0, per_octave: int = 12) -> np.ndarray:
    """Log-spaced natural frequencies, ``per_octave`` per octave from ``f_min_hz`` up to ``f_max_hz``."""
    if not 0 < f_min_hz < f_max_hz:
        raise BatsuspError("srs_freqs: need 0 < f_min_hz < f_max_hz")
    n = int(np.floor(np.log2(f_max_hz / f_min_hz) * per_octave + 1e-9))
    return f_min_hz * 2.0 ** (np.arange(n + 1) / per_octave)


def srs_coefficients(freqs_hz, sample_rate_hz: float, q: float = 10.0):
    """Smallwood ramp-invariant filter coefficients for absolute acceleration (ISO 18431-4).

    Returns ``b, a`` of shape ``(len(freqs), 3)``: ``y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2]
    - a1 y[n-1] - a2 y[n-2]`` (a0 = 1). Smallwood (1980), in the form of pyyeti's ``absacce``.
    """
    if q <= 0.5:
        raise BatsuspError("srs: q must be > 0.5 (underdamped oscillators)")
    wn = 2 * np.pi * np.asarray(freqs_hz, dtype=float)
    dt = 1.0 / sample_rate_hz
    zeta = 1.0 / (2.0 * q)
    wd = wn * np.sqrt(1 - zeta**2)
    e = np.exp(-zeta * wn * dt)
    k = dt * wd
    c = e * np.cos(k)
    sp = e * np.sin(k) / k
    b = np.column_stack([1.0 - sp, 2.0 * (sp - c), e**2 - sp])
    a = np.column_stack([np.ones_like(c), -2.0 * c, e**2])
    return b, a


@njit(cache=True, fastmath=FAST)
def _srs_maximax(x, coef, n_pad, out):
    """max |y| of every filter over each column of x followed by n_pad zeros (the kernel's
    SRS filters, so the sweep's in-loop SRS and this one are the same arithmetic)."""
    w = srs_work(coef, x.shape[1])
    xb = np.zeros((2 + SRS_BLOCK, x.shape[1]))
    nb = 0
    for i in range(x.shape[0]):
        nb = srs_push(w, xb, nb, x[i])
    srs_residual(w, xb, nb, n_pad)
    for c in range(x.shape[1]):
        out[:, c] = w[SRS_STATE + 3 * c + 2]


def resampled_for(x, sample_rate_hz: float, f_max_hz: float, per_cycle: int, upsample: bool, who: str):
    """``(x, sample_rate_hz)`` with at least ``per_cycle`` samples per cycle of ``f_max_hz``:
    ``x`` (n, k) resampled along axis 0 by the smallest integer factor that reaches it
    (:func:`scipy.signal.resample_poly`: Kaiser-windowed FIR anti-imaging, i.e. band-limited
    interpolation), or as it is when it has them. Short of them with ``upsample=False``,
    :class:`~batsusp.core.errors.BatsuspError` names ``who``."""
    sr = float(sample_rate_hz)
    if f_max_hz <= sr / per_cycle * (1 + 1e-12):
        return x, sr
    if not upsample:
        raise BatsuspError(f"{who}: {f_max_hz:g} Hz is above sample_rate/{per_cycle} = {sr / per_cycle:g} Hz; "
                           "upsample the signal or lower the frequencies")
    from scipy.signal import resample_poly

    factor = int(np.ceil(per_cycle * f_max_hz / sr))
    return resample_poly(x, factor, 1, axis=0), sr * factor


def srs_filter_bank(freqs_hz, sample_rate_hz: float, q: float = 10.0) -> np.ndarray:
    """The coefficients of :func:`srs_coefficients` as one (5, nf) array: b0, b1, b2, a1, a2."""
    b, a = srs_coefficients(freqs_hz, sample_rate_hz, q)
    return np.ascontiguousarray(np.vstack([b.T, a[:, 1:].T]))


def srs(accel, sample_rate_hz: float, freqs_hz, q: float = 10.0, upsample: bool = True) -> np.ndarray:
    """Maximax absolute-acceleration shock response spectrum, primary plus residual.

    Each column of ``accel`` drives a bank of SDOF oscillators (natural frequencies
    ``freqs_hz``, amplification ``q``, ζ = 1/(2q)) through the Smallwood ramp-invariant filter
    [1]_, [2]_, from rest. The record is followed by zeros for at least one period of the lowest
    frequency (``ceil(sr / f_min)`` samples) so the residual response counts ("total" time frame).

    The ramp-invariant filter under-reads by about ``1 - sinc²(f/sr)`` near the sample rate, so
    natural frequencies must stay at or below ``sample_rate_hz / 10``. Above that, with
    ``upsample=True`` the signal is first resampled by the smallest integer factor that brings
    ``sr`` to at least 10 × the highest frequency, with :func:`scipy.signal.resample_poly` (a
    Kaiser-windowed FIR anti-imaging filter, i.e. band-limited interpolation); with
    ``upsample=False`` it raises :class:`~batsusp.core.errors.BatsuspError`.

    Parameters
    ----------
    accel : (n,) or (n, k) array, acceleration (any unit; the SRS has the same unit).
    sample_rate_hz : sampling rate of ``accel``.
    freqs_hz : natural frequencies (Hz), > 0.
    q : dynamic amplification, Q = 1/(2ζ); 10 by default (docs/model.md §8).

    Returns
    -------
    (len(freqs_hz),) or (len(freqs_hz), k) array of peak |absolute acceleration|.

    References
    ----------
    .. [1] ISO 18431-4, "Mechanical vibration and shock — Signal processing — Part 4:
       Shock-response spectrum analysis".
    .. [2] D. Smallwood, "An Improved Recursive Formula for Calculating Shock Response
       Spectra", 51st Shock and Vibration Bulletin (1980).

    Raises
    ------
    batsusp.core.errors.BatsuspError
        A natural frequency ≤ 0, or above ``sample_rate_hz / 10`` with ``upsample=False``.

    Examples
    --------
    A 50 Hz sine of unit amplitude: an oscillator tuned to it rises to about Q (10), one far
    below follows the base (≈ 0), one far above follows the input (≈ 1 with some overshoot).

    >>> import numpy as np
    >>> from batsusp import srs
    >>> x = np.sin(2 * np.pi * 50 * np.arange(4000) / 2000.0)
    >>> srs(x, 2000.0, [10, 50, 100]).round(2).tolist()
    [0.21, 10.01, 1.62]
    """
    x = np.asarray(accel, dtype=float)
    one_d = x.ndim == 1
    x = x.reshape(x.shape[0], -1)
    freqs = np.atleast_1d(np.asarray(freqs_hz, dtype=float))
    if freqs.min() <= 0:
        raise BatsuspError("srs: natural frequencies must be > 0 Hz")
    x, sr = resampled_for(x, float(sample_rate_hz), float(freqs.max()), 10, upsample, "srs")
    out = np.empty((freqs.size, x.shape[1]))
    _srs_maximax(np.ascontiguousarray(x), srs_filter_bank(freqs, sr, q), int(np.ceil(sr / freqs.min())), out)
    return out[:, 0] if one_d else out


# --------------------------------------------------------------------------- PSD, FFT

def psd(accel, sample_rate_hz: float, resolution_hz: float = 0.5):
    """One-sided power spectral density by Welch's method [3]_: Hann window, 50 % overlap.

    Segments are ``round(sample_rate_hz / resolution_hz)`` samples long (shorter records use
    their whole length, coarsening the resolution to ``sample_rate_hz / n``); each segment's
    mean is removed. Units: (input unit)²/Hz, e.g. g²/Hz.

    The same estimate as ``scipy.signal.welch(x, fs, window="hann", nperseg, noverlap=nperseg//2,
    detrend="constant", scaling="density")`` (a test holds them equal), written over numpy
    directly: a sweep takes one per vibration run, and welch's general machinery cost 20 ms each.

    Parameters
    ----------
    accel : (n,) or (n, k) array
        The record, any unit (g gives g²/Hz).
    sample_rate_hz : float
        Its sampling rate (Hz).
    resolution_hz : float
        Frequency spacing of the estimate (Hz); segments are ``sample_rate_hz / resolution_hz``
        samples long.

    Returns
    -------
    freq_hz : (m,) array
    psd : (m,) or (m, k) array
        One-sided PSD, (unit)²/Hz; its integral over frequency is the record's variance.

    References
    ----------
    .. [3] P. Welch, "The use of fast Fourier transform for the estimation of power spectra",
       IEEE Trans. Audio Electroacoustics 15 (1967).

    Examples
    --------
    A unit sine at 50 Hz: all its power, a variance of 1/2, in the 50 Hz bin and its neighbours.

    >>> import numpy as np
    >>> from batsusp import psd
    >>> x = np.sin(2 * np.pi * 50 * np.arange(4000) / 2000.0)
    >>> f, p = psd(x, 2000.0, resolution_hz=1.0)
    >>> float(f[p.argmax()]), round(float(p.sum() * (f[1] - f[0])), 4)
    (50.0, 0.5)
    """
    x = np.asarray(accel, dtype=float)
    one_d = x.ndim == 1
    x = x.reshape(x.shape[0], -1)
    n = x.shape[0]
    nper = int(round(sample_rate_hz / resolution_hz))
    nper = min(max(8, min(nper, n)), n)
    step = nper - nper // 2
    window = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(nper) / nper)  # periodic Hann
    # _PSD_BATCH segments at a time, from a copy of their rows with each column contiguous, so
    # the temporaries stay a few MB however long the record (a 40-min record's all at once took
    # GBs, and the page faults of that memory cost more than the FFTs)
    n_seg = (n - nper) // step + 1
    total = np.zeros((x.shape[1], nper // 2 + 1))
    for a in range(0, n_seg, _PSD_BATCH):
        count = min(_PSD_BATCH, n_seg - a)
        rows = np.ascontiguousarray(x[a * step:(a + count - 1) * step + nper].T)
        part = np.lib.stride_tricks.sliding_window_view(rows, nper, axis=-1)[:, ::step]  # (k, count, nper)
        spec = np.fft.rfft((part - part.mean(axis=-1, keepdims=True)) * window, axis=-1)
        total += (spec.real**2 + spec.imag**2).sum(axis=1)
    p = total / (n_seg * sample_rate_hz * (window**2).sum())
    p[..., 1:] *= 2  # one-sided: every bin but DC (and Nyquist, below) holds both halves
    if nper % 2 == 0:
        p[..., -1] /= 2
    f = np.fft.rfftfreq(nper, 1.0 / sample_rate_hz)
    return f, (p[0] if one_d else p.T)


#: segments :func:`psd` transforms at once (32 × 3 axes × 10,000 samples: 7.7 MB)
_PSD_BATCH = 32


@dataclass
class Isolation:
    freq_hz: float
    band_hz: tuple
    ratio: np.ndarray  # response PSD / input PSD, band-averaged, per column
    db: np.ndarray  # 10·log10(ratio): negative = isolation


def isolation_at(freq_hz: float, input, response, sample_rate_hz: float, band_octave: float = 1 / 3,
                 resolution_hz: float = 0.5, input_psd=None) -> Isolation:
    """Vibration isolation at ``freq_hz`` (section 7.2): response PSD over input PSD per column.

    Both PSDs (Welch, :func:`psd`) are averaged over the band ``freq · 2^(±band_octave/2)`` before
    the ratio is taken, so one noisy bin does not decide a design. ``input_psd`` may pass the
    input's ``psd(input, sample_rate_hz, resolution_hz)`` when many responses share one input.

    Parameters
    ----------
    freq_hz : float
        Where (Hz); 35 Hz, the cells' resonance, in the sweep and ``simulate``.
    input, response : (n,) or (n, k) arrays
        Tray and battery accelerations, same unit and sample rate.
    sample_rate_hz : float
    band_octave : float
        Band width in octaves (default 1/3).
    resolution_hz : float
        PSD resolution (Hz).
    input_psd : (freq_hz, psd), optional
        The input's PSD already computed.

    Returns
    -------
    Isolation
        ``db`` per column: 10·log10 of the PSD ratio, negative = isolated; ``ratio``, ``band_hz``.

    Examples
    --------
    >>> import numpy as np
    >>> from batsusp import isolation_at
    >>> u = np.random.default_rng(0).normal(size=20000)
    >>> round(float(isolation_at(35.0, u, 0.1 * u, 2000.0).db), 2)  # a tenth of the amplitude: -20 dB
    -20.0
    """
    f, p_in = input_psd if input_psd is not None else psd(input, sample_rate_hz, resolution_hz)
    _, p_out = psd(response, sample_rate_hz, resolution_hz)
    return isolation_from_psd(freq_hz, f, p_in, p_out, band_octave)


def isolation_from_psd(freq_hz: float, f, p_in, p_out, band_octave: float = 1 / 3) -> Isolation:
    """:func:`isolation_at` from PSDs already computed on the frequencies ``f`` (e.g. for a figure)."""
    f, p_in, p_out = np.asarray(f), np.asarray(p_in), np.asarray(p_out)
    lo, hi = freq_hz * 2 ** (-band_octave / 2), freq_hz * 2 ** (band_octave / 2)
    band = (f >= lo) & (f <= hi)
    if not band.any():
        raise BatsuspError(f"isolation_at: no PSD bin within {lo:.2f}-{hi:.2f} Hz; use a finer resolution")
    ratio = p_out[band].mean(axis=0) / p_in[band].mean(axis=0)
    return Isolation(freq_hz, (lo, hi), ratio, 10 * np.log10(ratio))


def fft_amplitude(accel, sample_rate_hz: float):
    """Single-sided amplitude spectrum (FFTEval, C.6.2): a sine of amplitude A gives A at its bin."""
    x = np.asarray(accel, dtype=float)
    n = x.shape[0]
    spec = np.abs(np.fft.rfft(x, axis=0)) / n
    spec[1:] *= 2
    if n % 2 == 0:
        spec[-1] /= 2
    return np.fft.rfftfreq(n, 1.0 / sample_rate_hz), spec


# --------------------------------------------------------------------------- modes

DOF_NAMES = ("x", "y", "z", "roll", "pitch", "yaw")


@dataclass
class Modes:
    mass: np.ndarray  # (6, 6)
    stiffness: np.ndarray
    damping: np.ndarray
    freqs_hz: np.ndarray  # (6,), ascending
    shapes: np.ndarray  # (6, 6) columns mass-normalised
    zeta: np.ndarray  # (6,) modal damping ratios φᵀCφ / (2ω)
    direction: list  # dominant DOF per mode (largest kinetic-energy share)


def point_maps(points_m) -> np.ndarray:
    """T(r) = [I, −[r]×] of every body point r: its deflection δ = T·q to first order.

    ``points_m`` (..., 3) in metres, body frame; returns (..., 3, 6), so that
    ``T @ q`` with q = [Dx, Dy, Dz, φ, θ, ψ] is the point's deflection along tray x, y, z
    (δ = D + (R − I)·r with the small-angle R of Eq 5-12, R − I ≈ [Θ]×).
    """
    r = np.asarray(points_m, dtype=float)
    t = np.zeros(r.shape[:-1] + (3, 6))
    t[..., 0, 0] = t[..., 1, 1] = t[..., 2, 2] = 1.0
    # −[r]×: rows (0, r_z, −r_y), (−r_z, 0, r_x), (r_y, −r_x, 0)
    t[..., 0, 4], t[..., 0, 5] = r[..., 2], -r[..., 1]
    t[..., 1, 3], t[..., 1, 5] = -r[..., 2], r[..., 0]
    t[..., 2, 3], t[..., 2, 4] = r[..., 1], -r[..., 0]
    return t


def linear_matrices_batch(mass_kg, inertia_kg_m2, iso_pos_m, k_axes_n_m, c_axes_n_s_m, iso_mask=None):
    """M, K, C (n, 6, 6) of n designs linearised about static equilibrium, isolators only.

    ``mass_kg`` (n,), ``inertia_kg_m2`` (n, 3) principal moments, ``iso_pos_m`` (n, p, 3)
    isolator points (padded rows masked out by ``iso_mask`` (n, p), True = present),
    ``k_axes_n_m`` and ``c_axes_n_s_m`` (n, 3) per-isolator stiffness and damping along x, y,
    compression. K = Σ_i T_iᵀ diag(k) T_i and C = Σ_i T_iᵀ diag(c) T_i with T_i of
    :func:`point_maps`; M = diag(m, m, m, Jx, Jy, Jz).
    """
    pos = np.asarray(iso_pos_m, dtype=float)
    t = point_maps(pos)
    if iso_mask is not None:
        t = t * np.asarray(iso_mask, dtype=float)[..., None, None]
    k = np.asarray(k_axes_n_m, dtype=float)
    c = np.asarray(c_axes_n_s_m, dtype=float)
    stiff = np.einsum("npak,na,npal->nkl", t, k, t)
    damp = np.einsum("npak,na,npal->nkl", t, c, t)
    mass = np.zeros_like(stiff)
    diag = np.concatenate([np.repeat(np.asarray(mass_kg, dtype=float)[:, None], 3, axis=1),
                           np.asarray(inertia_kg_m2, dtype=float)], axis=1)
    mass[:, np.arange(6), np.arange(6)] = diag
    return mass, stiff, damp


def linear_matrices(design, stiffness_set: str = "vibration"):
    """M, K, C (6×6) of the design linearised about static equilibrium, isolators only.

    Generalised coordinates [Dx, Dy, Dz, φ, θ, ψ]. An isolator at body point r deflects
    δ = D + θ × r = T·q with T = [I, −[r]×] (Eq 5-12 to first order), so K = Σ Tᵀ K_i T with
    K_i = diag(k_x, k_y, k_comp) (at equilibrium every isolator is in compression) and C the
    same with the low-deflection damping of Fig 4-5 (or the constant ζ). One design of
    :func:`linear_matrices_batch`.
    """
    from ..model import kernel
    from ..model.design import compile_design

    arrays = compile_design(design, stiffness_set)
    modes = [kernel.iso_mode(arrays.isolators, m) for m in kernel.ISO_MODES[:3]]  # x, y, comp
    k_axes = np.array([k for k, _, _, _ in modes])
    c_axes = np.array([c_low for _, c_low, _, _ in modes])
    mass, stiff, damp = linear_matrices_batch([design.mass_kg], arrays.inertia_kg_m2[None], arrays.iso_pos_m[None],
                                              k_axes[None], c_axes[None])
    return mass[0], stiff[0], damp[0]


def modes(design, stiffness_set: str = "vibration") -> Modes:
    """Natural frequencies (Hz), mass-normalised mode shapes, modal damping and dominant directions.

    Modal damping ratios are ζ_j = φ_jᵀ C φ_j / (2 ω_j) with mass-normalised φ_j (exact when C
    is classical; otherwise the usual diagonal approximation).

    Parameters
    ----------
    design : batsusp.model.design.Design
    stiffness_set : {"vibration", "shock"}
        The isolator stiffness set linearised (docs/model.md §3; §12 for the linearisation).

    Returns
    -------
    Modes
        ``freqs_hz`` (6,) ascending, ``shapes`` (6, 6) mass-normalised, ``zeta`` (6,), and
        ``direction``: the DOF (x, y, z, roll, pitch, yaw) holding most of each mode's kinetic
        energy; the M, K, C matrices they come from.

    Examples
    --------
    >>> from batsusp import design_from_config, load_config, modes
    >>> m = modes(design_from_config(load_config("stacked")))
    >>> m.freqs_hz.round(2).tolist(), m.direction
    ([4.11, 6.51, 9.66, 12.38, 13.43, 16.95], ['y', 'x', 'yaw', 'z', 'roll', 'pitch'])
    """
    from scipy.linalg import eigh

    mass, stiff, damp = linear_matrices(design, stiffness_set)
    w2, phi = eigh(stiff, mass)
    w2 = np.clip(w2, 0, None)
    omega = np.sqrt(w2)
    zeta = np.array([phi[:, i] @ damp @ phi[:, i] / (2 * omega[i]) if omega[i] > 0 else 0.0 for i in range(6)])
    energy = np.diag(mass)[:, None] * phi**2
    direction = [DOF_NAMES[int(np.argmax(energy[:, i]))] for i in range(6)]
    return Modes(mass, stiff, damp, omega / (2 * np.pi), phi, zeta, direction)


def transmissibility(design, freqs_hz, axis: str = "z", stiffness_set: str = "vibration"):
    """Linear frequency response from tray acceleration along ``axis`` to battery acceleration.

    Solves (K − ω²M + iωC)·q = −M·e·u for the linearised design (:func:`linear_matrices`), e
    the unit tray acceleration on the translational DOF ``axis``; the battery's absolute
    acceleration is −ω²·q_trans + e·u (tray axes, equal to body axes to first order).

    Parameters
    ----------
    design : batsusp.model.design.Design
    freqs_hz : array_like
        Frequencies (Hz).
    axis : {"x", "y", "z"}
        The tray axis driven.
    stiffness_set : {"vibration", "shock"}

    Returns
    -------
    magnitude, phase_rad : (len(freqs_hz), 3) arrays
        Battery acceleration per unit tray acceleration, battery axes x, y, z.

    Raises
    ------
    batsusp.core.errors.BatsuspError
        ``axis`` not one of x, y, z.

    Examples
    --------
    Above √2 × the vertical mode (12.4 Hz) the pack is isolated: at the cells' 35 Hz it sees
    about 15 % of the tray's vertical acceleration.

    >>> from batsusp import design_from_config, load_config, transmissibility
    >>> mag, _ = transmissibility(design_from_config(load_config("stacked")), [4.0, 35.0], "z")
    >>> mag[:, 2].round(3).tolist()
    [1.116, 0.148]
    """
    if axis not in ("x", "y", "z"):
        raise BatsuspError(f"transmissibility: axis {axis!r}; allowed: x, y, z")
    mass, stiff, damp = linear_matrices(design, stiffness_set)
    e = np.zeros(6)
    e["xyz".index(axis)] = 1.0
    out = np.empty((len(np.atleast_1d(freqs_hz)), 3), dtype=complex)
    for i, f in enumerate(np.atleast_1d(freqs_hz)):
        w = 2 * np.pi * f
        q = np.linalg.solve(stiff - w**2 * mass + 1j * w * damp, -mass @ e)
        out[i] = -(w**2) * q[:3] + e[:3]
    return np.abs(out), np.angle(out)


def modes_table(cfg, stiffness: str = "vibration"):
    """Natural frequencies and mode directions of every statically feasible design of a config
    (its one design when it has no sweep), linearised about equilibrium, isolators only.

    Returns
    -------
    (Table, dict)
        The table (``f{k}_hz`` and ``direction{k}`` for modes 1–6 per design) and the
        :class:`Modes` by design, for :func:`batsusp.analysis.plots.plot_modes`.
    """
    from ..core.tables import Column, Table
    from ..model.design import design_from_config
    from ..model.space import static_space

    designs = static_space(cfg) if cfg.sweep else [("-", None, design_from_config(cfg))]
    rows, results = [], {}
    for label, _, design in designs:
        m = modes(design, stiffness)
        results[f"{label} {design.isolator.part}×{design.n_iso}"] = m
        row = {"design": label, "part": design.isolator.part, "count": design.n_iso}
        for k, (f, d) in enumerate(zip(m.freqs_hz, m.direction)):
            row[f"f{k + 1}_hz"] = float(f)
            row[f"direction{k + 1}"] = d
        rows.append(row)
    cols = [Column("design", align="<"), Column("part", "isolator", align="<"), Column("count", "#")]
    for k in range(6):
        cols += [Column(f"f{k + 1}_hz", f"mode {k + 1}", "Hz", ".2f"), Column(f"direction{k + 1}", "", align="<")]
    title = f"Natural frequencies [Hz] ({stiffness} stiffness, linearised about equilibrium, isolators only)"
    return Table("modes", rows, cols, title=title), results
