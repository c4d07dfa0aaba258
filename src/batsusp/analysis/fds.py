"""Fatigue damage spectra (FDS, Lalanne vol. 5): the relative damage that a bank of SDOF
resonators accumulates under an environment, as a function of their natural frequency.

Each resonator (natural frequency f_n, amplification Q, ζ = 1/(2Q)) is driven by the base
acceleration; its damage is Miner's sum over a Basquin S-N curve N·Aᵇ = C with C = 1, a
*relative* damage that compares environments of the same Q and b (docs/durability.md):

    D(f_n) = Σᵢ nᵢ · Aᵢᵇ                                                    (docs/durability.md (1))

Aᵢ the amplitudes (half the ranges, g) of the resonator's absolute-acceleration cycles, nᵢ
their counts (1 a full cycle, ½ a half cycle). :func:`fds` counts the cycles of a time history
by rainflow (ASTM E1049-85, the ``rainflow`` package); :func:`fds_psd` gives the expected damage
of a stationary Gaussian vibration from its PSD (narrow-band or Dirlik); :func:`fds_sine` and
:func:`fds_sine_sweep` are the closed forms of a sine dwell and of a slow logarithmic sweep;
:func:`standard_fds` the FDS of a named standard's vibration test (the reference of the
``max_damage_ratio`` requirement).
"""

from __future__ import annotations

import math

import numpy as np

from ..core.errors import BatsuspError, ConfigError
from .signals import resampled_for, srs_coefficients

#: the Basquin exponent when none is given. Values used in practice run from 3 to 8 (welded
#: joints 3-4, notched parts and electronics' solder joints 4-6, smooth metal 8-12);
#: MIL-STD-810H's tailoring and Lalanne take 4-8. Damages of different b are not comparable.
DEFAULT_B = 6.0
#: the resonators' amplification (ζ = 5 %), as the SRS's
DEFAULT_Q = 10.0
#: free decay after a record, in decades of the envelope e^(−π n/Q): the response is followed
#: until it has fallen by 10⁻³ (22 cycles at Q = 10), so that a shock's ring-down counts
_RING_DOWN_DECADES = 3.0
#: samples per cycle of a resonator's natural frequency below which the record is first
#: resampled for it (band-limited, as the SRS does at 10): the ramp-invariant filter reads a component at f low
#: by 1 − sinc²(f/sr) ≈ (πf/sr)²/3, 0.08 % at 64 samples per cycle, which b = 6 makes 0.5 % of
#: damage (at the SRS's 10 it would be 20 %)
_SAMPLES_PER_CYCLE = 64
#: integration lines per octave of the closed forms: a resonator's half-power band (f_n/Q
#: wide) holds 27 of them at Q = 10
_LINES_PER_OCTAVE = 192


def _check(freqs_hz, q: float, b: float) -> np.ndarray:
    f = np.atleast_1d(np.asarray(freqs_hz, dtype=float))
    if f.size == 0 or not np.all(np.isfinite(f)) or f.min() <= 0:
        raise BatsuspError("fds: natural frequencies must be finite and > 0 Hz")
    if not q > 0.5:
        raise BatsuspError(f"fds: q = {q:g}; allowed: q > 0.5 (underdamped resonators)")
    if not b > 0:
        raise BatsuspError(f"fds: b = {b:g}; allowed: a Basquin exponent b > 0 (3-8 in practice)")
    return f


def transmissibility_abs(freq_hz, f_n_hz, q: float = DEFAULT_Q):
    """|H|, the absolute-acceleration transmissibility of a base-driven SDOF resonator.

    H(h) = (1 + 2iζh) / (1 − h² + 2iζh), h = f / f_n, ζ = 1/(2Q) (docs/durability.md (2)); at h = 1,
    |H| = √(1 + Q²). ``freq_hz`` and ``f_n_hz`` broadcast.

    Examples
    --------
    >>> round(float(transmissibility_abs(35.0, 35.0)), 4)  # √(1 + 10²)
    10.0499
    """
    h = np.asarray(freq_hz, dtype=float) / np.asarray(f_n_hz, dtype=float)
    two_zh = h / q
    return np.sqrt((1 + two_zh**2) / ((1 - h**2) ** 2 + two_zh**2))


def _turning_points(y: np.ndarray, refine: bool) -> np.ndarray:
    """The first and last samples and every local extremum (plateaus collapsed): all that
    rainflow counting reads. ``refine`` puts each interior extremum at the vertex of the
    parabola through it and its two neighbours, so that a smooth signal's peaks between
    samples count (a sine sampled 32 times a cycle peaks up to 0.5 % above its highest sample)."""
    y = y[np.concatenate(([True], np.diff(y) != 0))]
    if y.size < 3:
        return y
    d = np.diff(y)
    turn = np.flatnonzero(d[:-1] * d[1:] < 0) + 1
    out = y[np.concatenate(([0], turn, [y.size - 1]))]
    if refine and turn.size:
        y0, y1, y2 = y[turn - 1], y[turn], y[turn + 1]
        out[1:-1] = y1 - (y2 - y0) ** 2 / (8 * (y0 - 2 * y1 + y2))  # the curvature is ≠ 0 at a strict extremum
    return out


def rainflow_damage(y, b: float = DEFAULT_B, refine: bool = False) -> float:
    """Σ nᵢ·Aᵢᵇ of one signal (docs/durability.md (1)) by rainflow counting.

    The cycles are those of ASTM E1049-85 §5.4.4 (:func:`rainflow.extract_cycles` of the
    ``rainflow`` package, fed the signal's turning points): Aᵢ half of each range, nᵢ = 1 for a
    full cycle and ½ for each half cycle of the residue.

    Parameters
    ----------
    y : (n,) array_like
        The signal (e.g. a resonator's absolute acceleration, g).
    b : float
        Basquin exponent (:data:`DEFAULT_B`).
    refine : bool
        Move interior extrema to the parabola through their neighbours (for smooth signals
        sampled ≥ 10 times a cycle; :func:`fds` does).

    Returns
    -------
    float
        The relative damage (unit of ``y`` to the power b).

    Examples
    --------
    ASTM's counting of 0, 2, −2, 1, −1, 2, −2, 0: one full cycle of range 2 (1 → −1), half
    cycles of ranges 2, 4, 4, 4 and 2:

    >>> rainflow_damage([0, 2, -2, 1, -1, 2, -2, 0], b=2)
    8.0
    """
    import rainflow

    tp = _turning_points(np.asarray(y, dtype=float), refine)
    if tp.size < 2:
        return 0.0
    return float(sum(n * (0.5 * r) ** b for r, _, n, _, _ in rainflow.extract_cycles(tp)))


def _ring_down_samples(f_n_hz: float, q: float, sample_rate_hz: float) -> int:
    cycles = q * _RING_DOWN_DECADES * math.log(10.0) / math.pi
    return int(math.ceil(cycles * sample_rate_hz / f_n_hz))


def resonator_response(x, sample_rate_hz: float, f_n_hz: float, q: float = DEFAULT_Q, residual: bool = True):
    """The absolute acceleration of one SDOF resonator driven by the base acceleration ``x``
    (n,) from rest: the SRS's ramp-invariant filter
    (:func:`batsusp.analysis.signals.srs_coefficients`), followed with ``residual`` by its free
    decay (:data:`_RING_DOWN_DECADES`). No resampling: see :func:`fds`."""
    from scipy.signal import lfilter

    b, a = srs_coefficients([f_n_hz], sample_rate_hz, q)
    y, zf = lfilter(b[0], a[0], np.asarray(x, dtype=float), zi=np.zeros(2))
    if not residual:
        return y
    tail, _ = lfilter(b[0], a[0], np.zeros(_ring_down_samples(f_n_hz, q, sample_rate_hz)), zi=zf)
    return np.concatenate([y, tail])


def fds(accel, sample_rate_hz: float, freqs_hz, q: float = DEFAULT_Q, b: float = DEFAULT_B,
        residual: bool = True, upsample: bool = True) -> np.ndarray:
    """Fatigue damage spectrum of a time history by rainflow counting (Lalanne vol. 5).

    Each column of ``accel`` drives a bank of SDOF resonators (natural frequencies
    ``freqs_hz``, amplification ``q``) from rest (:func:`resonator_response`); the absolute
    acceleration of each is rainflow-counted and summed as D = Σ nᵢ·Aᵢᵇ (docs/durability.md (1),
    :func:`rainflow_damage`, its extrema refined between samples).

    Parameters
    ----------
    accel : (n,) or (n, k) array
        Base acceleration, g (the damage is then in gᵇ).
    sample_rate_hz : float
    freqs_hz : array_like
        Natural frequencies (Hz), > 0. For a resonator with fewer than
        :data:`_SAMPLES_PER_CYCLE` samples per cycle, the record is first resampled by the
        smallest integer factor that reaches it (:func:`scipy.signal.resample_poly`, as
        :func:`batsusp.analysis.signals.srs` does at 10), per frequency, so that a resonator's
        damage does not depend on the other frequencies asked; with ``upsample=False`` that is
        an error.
    q : float
        Dynamic amplification Q = 1/(2ζ) > 0.5 (:data:`DEFAULT_Q`).
    b : float
        Basquin exponent > 0 of the S-N curve N·Aᵇ = C (:data:`DEFAULT_B`; 3-8 in practice).
    residual : bool
        Follow the record by the resonators' free decay, so that a shock's ring-down cycles
        count (the SRS's "total" time frame); False counts the record alone, as pyyeti's
        ``fdepsd`` does.
    upsample : bool

    Returns
    -------
    (len(freqs_hz),) or (len(freqs_hz), k) array
        Relative damage, gᵇ (K = C = 1); NaN for a column that is not finite throughout (a
        diverged run), never a number made of it.

    References
    ----------
    .. [1] C. Lalanne, *Mechanical Vibration and Shock Analysis*, vol. 5, "Specification
       Development", ISTE/Wiley, ch. 4 (the fatigue damage spectrum).
    .. [2] ASTM E1049-85, "Standard Practices for Cycle Counting in Fatigue Analysis", §5.4.4.

    Examples
    --------
    A steady 1 g sine at 35 Hz for 60 s: the resonator tuned to it makes 2100 cycles of
    √(1 + Q²) g, the closed form :func:`fds_sine`, less the start-up of its response.

    >>> import numpy as np
    >>> x = np.sin(2 * np.pi * 35 * np.arange(240000) / 4000.0)
    >>> d = fds(x, 4000.0, [35.0])
    >>> round(float(d[0] / fds_sine(1.0, 35.0, 60.0, [35.0])[0]), 3)
    0.995
    """
    x = np.asarray(accel, dtype=float)
    one_d = x.ndim == 1
    x = x.reshape(x.shape[0], -1)
    freqs = _check(freqs_hz, q, b)
    finite = np.isfinite(x).all(axis=0)
    x = np.where(finite, x, 0.0)
    out = np.full((freqs.size, x.shape[1]), np.nan)
    records: dict = {}  # resampling factor -> (record, its rate): each frequency sees the same record whatever the others
    for j, f in enumerate(freqs):
        factor = max(1, math.ceil(_SAMPLES_PER_CYCLE * f / sample_rate_hz * (1 - 1e-12)))
        if factor not in records:
            top = factor * sample_rate_hz / _SAMPLES_PER_CYCLE * (1 - 1e-9)  # the highest f_n this factor serves
            records[factor] = resampled_for(x, float(sample_rate_hz), top if factor > 1 and upsample else f, _SAMPLES_PER_CYCLE,
                                            upsample, "fds")
        xr, sr = records[factor]
        for c in np.flatnonzero(finite):
            out[j, c] = rainflow_damage(resonator_response(xr[:, c], sr, f, q, residual), b, refine=True)
    return out[:, 0] if one_d else out


def fds_sine(amplitude_g: float, freq_hz: float, duration_s: float, freqs_hz, q: float = DEFAULT_Q,
             b: float = DEFAULT_B) -> np.ndarray:
    """FDS of a steady sine (a dwell), the closed form: n = f·T cycles of A·|H(f/f_n)| each.

    D(f_n) = f·T·(A·|H(f/f_n)|)ᵇ (docs/durability.md (3), :func:`transmissibility_abs`). At f_n = f the
    amplitude is A·√(1 + Q²); Lalanne's "Q·A" is the relative-displacement (pseudo-acceleration)
    form, (1 + 1/Q²)^(b/2) lower (3 % at Q = 10, b = 6). Start-up and ring-down are left out.

    Examples
    --------
    >>> round(float(fds_sine(1.0, 35.0, 10.0, [35.0])[0]) / (350 * 101.0**3), 12)  # 350 cycles of √101 g
    1.0
    """
    f = _check(freqs_hz, q, b)
    return freq_hz * duration_s * (abs(float(amplitude_g)) * transmissibility_abs(freq_hz, f, q)) ** b


def _fine_grid(f_lo_hz: float, f_hi_hz: float, extra=()) -> np.ndarray:
    n = max(2, int(math.ceil(_LINES_PER_OCTAVE * math.log2(f_hi_hz / f_lo_hz))) + 1)
    return np.unique(np.concatenate([np.geomspace(f_lo_hz, f_hi_hz, n),
                                     [e for e in np.ravel(extra) if f_lo_hz < e < f_hi_hz]]))


def fds_sine_sweep(freq_hz, peak_g, duration_s: float, freqs_hz, q: float = DEFAULT_Q, b: float = DEFAULT_B) -> np.ndarray:
    """FDS of a logarithmic sine sweep over ``[freq_hz[0], freq_hz[-1]]`` lasting ``duration_s``
    in all (every pass up or down), slow enough for the resonators to follow (quasi-static).

    A log sweep spends dt = τ·df/f at each frequency, τ = T / ln(f₂/f₁) for a total sweeping
    time T, and makes f·dt cycles there, so D(f_n) = τ ∫ (A(f)·|H(f/f_n)|)ᵇ df (docs/durability.md (4)), A the
    amplitude schedule (``peak_g`` at ``freq_hz``, log-log between them), integrated on
    :data:`_LINES_PER_OCTAVE` lines per octave.

    The quasi-static form holds when the sweep crosses a half-power band (f_n/Q wide) in many
    more cycles than the Q/π of the resonator's build-up: UN 38.3 T.3 (7-200 Hz in 7.5 min)
    spends ~450 cycles in the 35 Hz band. tests/test_fds.py holds it against the rainflow FDS of
    a synthesised sweep 30 times faster (within 3 %).

    Parameters
    ----------
    freq_hz, peak_g : (m,) arrays
        The schedule: increasing frequencies (Hz) and the sine's amplitude there (0-to-peak g).
    duration_s : float
        Total time spent sweeping (s), e.g. 12 cycles of 7-200-7 Hz in 15 min: 3 h.
    freqs_hz, q, b
        As :func:`fds`.

    Returns
    -------
    (len(freqs_hz),) array
        Relative damage, gᵇ.

    Examples
    --------
    A 1 g sweep 10-100 Hz for 10 min: the 35 Hz resonator's damage is τ·A^b·∫|H|ᵇ df.

    >>> d = fds_sine_sweep([10.0, 100.0], [1.0, 1.0], 600.0, [35.0])
    >>> round(float(d[0]) / 1e6, 1)
    559.0
    """
    f_bp = np.asarray(freq_hz, dtype=float)
    a_bp = np.asarray(peak_g, dtype=float)
    fn = _check(freqs_hz, q, b)
    if f_bp.size < 2 or f_bp.min() <= 0 or np.any(np.diff(f_bp) <= 0) or a_bp.shape != f_bp.shape or np.any(a_bp <= 0):
        raise BatsuspError("fds_sine_sweep: needs ≥ 2 increasing frequencies > 0 Hz and as many amplitudes > 0 g")
    f = _fine_grid(f_bp[0], f_bp[-1], f_bp)
    a = np.exp(np.interp(np.log(f), np.log(f_bp), np.log(a_bp)))
    tau = duration_s / math.log(f_bp[-1] / f_bp[0])
    return tau * np.trapezoid((a[None, :] * transmissibility_abs(f[None, :], fn[:, None], q)) ** b, f, axis=1)


def fds_psd(freq_hz, psd_g2_hz, duration_s: float, freqs_hz, q: float = DEFAULT_Q, b: float = DEFAULT_B,
            method: str = "dirlik") -> np.ndarray:
    """Expected FDS of a stationary Gaussian vibration from its one-sided PSD (spectral methods).

    Each resonator's response PSD is |H|²·G (:func:`transmissibility_abs`) and its moments
    mᵢ = ∫ fⁱ |H|² G df (the PSD linear between its lines, refined to
    :data:`_LINES_PER_OCTAVE` lines per octave). Then, over ``duration_s``:

    - ``narrowband`` (Rayleigh amplitudes, a cycle per zero up-crossing, Bendat):
      D = ν₀·T·(√(2 m₀))ᵇ·Γ(1 + b/2), ν₀ = √(m₂/m₀) (docs/durability.md (5));
    - ``dirlik`` (Dirlik's rainflow-range density, a cycle per peak):
      D = ν_p·T·m₀^(b/2)·[D₁ Q_Dᵇ Γ(1 + b) + 2^(b/2) Γ(1 + b/2) (D₂ |R|ᵇ + D₃)],
      ν_p = √(m₄/m₂), with x_m = (m₁/m₀)√(m₂/m₄), γ = m₂/√(m₀m₄), D₁ = 2(x_m − γ²)/(1 + γ²),
      R = (γ − x_m − D₁²)/(1 − γ − D₁ + D₁²), D₂ = (1 − γ − D₁ + D₁²)/(1 − R), D₃ = 1 − D₁ − D₂,
      Q_D = 1.25(γ − D₃ − D₂R)/D₁ (docs/durability.md (6); the range density of FLife's ``Dirlik`` halved
      into amplitudes).

    The narrow-band form bounds the rainflow damage of a Gaussian response from above; Dirlik's
    is the closer estimate (tests/test_fds.py: within 10 % of the rainflow FDS of a record).

    Parameters
    ----------
    freq_hz : (m,) array
        PSD lines (Hz); lines ≤ 0 Hz are left out.
    psd_g2_hz : (m,) or (m, k) array
        One-sided PSD, g²/Hz.
    duration_s : float
        Exposure (s).
    freqs_hz, q, b
        As :func:`fds`.
    method : {"dirlik", "narrowband"}

    Returns
    -------
    (len(freqs_hz),) or (len(freqs_hz), k) array
        Expected relative damage, gᵇ.

    References
    ----------
    .. [1] T. Dirlik, "Application of computers in fatigue analysis", PhD thesis, University
       of Warwick (1985).
    .. [2] J. S. Bendat, "Probability functions for random responses", NASA CR-33 (1964).

    Examples
    --------
    A flat 0.01 g²/Hz over 5-500 Hz for one hour; narrow-band is the larger:

    >>> d = [float(fds_psd([5.0, 500.0], [0.01, 0.01], 3600.0, [35.0], method=m)[0]) for m in ("narrowband", "dirlik")]
    >>> d[0] > d[1] > 0
    True
    """
    from scipy.special import gamma

    fn = _check(freqs_hz, q, b)
    if method not in ("dirlik", "narrowband"):
        raise BatsuspError(f"fds_psd: method {method!r}; allowed: dirlik, narrowband")
    f0 = np.asarray(freq_hz, dtype=float)
    g0 = np.asarray(psd_g2_hz, dtype=float)
    one_d = g0.ndim == 1
    g0 = g0.reshape(g0.shape[0], -1)
    f0, g0 = f0[f0 > 0], g0[f0 > 0]
    f = _fine_grid(f0[0], f0[-1], f0)
    g = np.column_stack([np.interp(f, f0, g0[:, c]) for c in range(g0.shape[1])])
    h2 = transmissibility_abs(f[None, :], fn[:, None], q) ** 2  # (nf, lines)
    m0, m1, m2, m4 = (np.trapezoid((h2 * f**i)[:, :, None] * g[None, :, :], f, axis=1) for i in (0, 1, 2, 4))
    with np.errstate(divide="ignore", invalid="ignore"):
        if method == "narrowband":
            d = np.sqrt(m2 / m0) * duration_s * np.sqrt(2 * m0) ** b * gamma(1 + b / 2)
        else:
            xm = m1 / m0 * np.sqrt(m2 / m4)
            gam = m2 / np.sqrt(m0 * m4)
            d1 = 2 * (xm - gam**2) / (1 + gam**2)
            r = (gam - xm - d1**2) / (1 - gam - d1 + d1**2)
            d2 = (1 - gam - d1 + d1**2) / (1 - r)
            d3 = 1 - d1 - d2
            qd = 1.25 * (gam - d3 - d2 * r) / d1
            moment = d1 * qd**b * gamma(1 + b) + 2 ** (b / 2) * gamma(1 + b / 2) * (d2 * np.abs(r) ** b + d3)
            d = np.sqrt(m4 / m2) * duration_s * m0 ** (b / 2) * moment
    d = np.where(m0 > 0, d, 0.0)
    return d[:, 0] if one_d else d


def standard_fds(name: str, axis: str, freqs_hz, q: float = DEFAULT_Q, b: float = DEFAULT_B,
                 mass_kg: float | None = None, key: str = "reference", **options) -> np.ndarray:
    """The FDS of a named standard's vibration test along one tray axis, over its full duration
    per axis: a sine sweep by :func:`fds_sine_sweep`, a dwell by :func:`fds_sine`, a random
    test by :func:`fds_psd` (Dirlik), from :func:`batsusp.inputs.standards.profile`.

    UN 38.3 T.3, for instance, is 12 cycles of a 7-200-7 Hz logarithmic sweep in 15 min per
    axis (3 h of sweeping) at its mass class's levels. Shock standards have no FDS here
    (``key``: the config key named in the error).

    Examples
    --------
    >>> d = standard_fds("un38.3-t3", "z", [35.0], mass_kg=724)
    >>> float(d[0]) > 0
    True
    """
    from ..inputs.standards import profile

    try:
        prof = profile(name, mass_kg=mass_kg, **options)
    except ConfigError as exc:
        raise ConfigError(f"{key}.standard: {exc}") from None
    if not prof.resolved:
        raise ConfigError(f"{key}: {name} sets its levels by battery mass; give mass_kg")
    if prof.sweep is not None:
        sw, sc = prof.sweep, prof.sweep.schedule
        f = _fine_grid(sw.f_start_hz, sw.f_end_hz, np.concatenate([sc.freq_lo_hz, sc.freq_hi_hz]))
        return fds_sine_sweep(f, sc.peak_g(f), sw.duration_per_axis_s, freqs_hz, q, b)
    if prof.dwell is not None:
        d = prof.dwell
        if axis not in d.peak_g:
            raise ConfigError(f"{key}.axis: {axis!r}; {name} dwells on {', '.join(d.peak_g)}")
        return fds_sine(d.peak_g[axis], d.freq_hz, d.duration_per_axis_s, freqs_hz, q, b)
    if prof.psd is not None:
        if axis not in prof.psd:
            raise ConfigError(f"{key}.axis: {axis!r}; {name} has a PSD for {', '.join(prof.psd)}")
        p = prof.psd[axis]
        f = _fine_grid(float(p.freq_hz[0]), float(p.freq_hz[-1]), p.freq_hz)
        return fds_psd(f, p.psd_at(f), p.duration_s, freqs_hz, q, b)
    raise ConfigError(f"{key}.standard: {name} is a {prof.kind} test; a reference FDS needs a vibration test "
                      "(sine sweep, dwell or random PSD)")
