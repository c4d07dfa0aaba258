"""The tray input record (:class:`TrayInput`) and random records from a PSD.

Below both ways of making an input: :mod:`batsusp.inputs.records` (records, generators, shipped
inputs, the ``inputs:`` spec of a config) and :mod:`batsusp.inputs.standards` (named test profiles).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import BatsuspError
from ..core.units import G_M_S2

KINDS = ("vibration", "shock")


@dataclass
class TrayInput:
    """Tray accelerations (m/s², tray axes X fwd, Y right, Z down) at ``sample_rate_hz``."""

    name: str
    accel_m_s2: np.ndarray  # (n, 3)
    sample_rate_hz: float
    kind: str = "shock"
    provenance: str = "generated"
    description: str = ""
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        self.accel_m_s2 = np.ascontiguousarray(np.asarray(self.accel_m_s2, dtype=float).reshape(-1, 3))
        if self.kind not in KINDS:
            raise BatsuspError(f"input {self.name}: kind {self.kind!r} not allowed; allowed: {', '.join(KINDS)}")
        if not self.sample_rate_hz > 0:
            raise BatsuspError(f"input {self.name}: sample_rate_hz must be > 0")
        if not np.isfinite(self.accel_m_s2).all():
            raise BatsuspError(f"input {self.name}: accelerations must be finite (no NaN or inf)")

    @property
    def n(self) -> int:
        return self.accel_m_s2.shape[0]

    @property
    def dt_s(self) -> float:
        return 1.0 / self.sample_rate_hz

    @property
    def t_s(self) -> np.ndarray:
        return np.arange(self.n) / self.sample_rate_hz

    @property
    def accel_g(self) -> np.ndarray:
        return self.accel_m_s2 / G_M_S2

    @property
    def duration_s(self) -> float:
        return self.n / self.sample_rate_hz


def psd_at(freq_hz, bp_freq_hz, bp_psd) -> np.ndarray:
    """A PSD given by breakpoints, at the frequencies ``freq_hz``: log-log interpolation between
    breakpoints (straight lines in dB per octave), zero outside the first and last breakpoint.

    ``bp_freq_hz`` increasing and > 0, ``bp_psd`` > 0 (any unit, e.g. g²/Hz), at least 2 points.
    """
    f_bp = np.asarray(bp_freq_hz, dtype=float)
    p_bp = np.asarray(bp_psd, dtype=float)
    if (f_bp.ndim != 1 or f_bp.size < 2 or p_bp.shape != f_bp.shape or np.any(np.diff(f_bp) <= 0)
            or np.any(f_bp <= 0) or np.any(p_bp <= 0)):
        raise BatsuspError("PSD breakpoints: freq_hz must be increasing and > 0, psd_g2_hz > 0, at least 2 points")
    f = np.asarray(freq_hz, dtype=float)
    inside = (f >= f_bp[0]) & (f <= f_bp[-1])
    out = np.zeros_like(f)
    out[inside] = np.exp(np.interp(np.log(f[inside]), np.log(f_bp), np.log(p_bp)))
    return out


def psd_noise(freq_hz, psd_g2_hz, n, sample_rate_hz, rng) -> np.ndarray:
    """One random record (units of sqrt of the PSD's unit) whose one-sided PSD follows the breakpoints."""
    f = np.fft.rfftfreq(n, 1.0 / sample_rate_hz)
    target = psd_at(f, freq_hz, psd_g2_hz)
    df = sample_rate_hz / n
    # one-sided PSD P over df carries variance P·df; rfft of length n: |X_k|² = n²·P·df/2 for 0<k<n/2
    mag = np.sqrt(target * df / 2.0) * n
    spec = mag * np.exp(1j * rng.uniform(0, 2 * np.pi, f.size))
    spec[0] = 0.0
    if n % 2 == 0:
        spec[-1] = spec[-1].real
    return np.fft.irfft(spec, n)


#: the shaping filter of :func:`psd_noise_blocks` resolves the PSD to this fraction of its lowest
#: breakpoint (taps = sample rate / (lowest breakpoint × this)), at most 2^17 taps
_FIR_RESOLUTION = 1 / 64
_FIR_MAX_TAPS = 2**17


def psd_noise_blocks(freq_hz, psd_g2_hz, n, sample_rate_hz, seed: int, block: int = 2**18):
    """One stationary Gaussian random record whose one-sided PSD follows the breakpoints,
    ``n`` samples long, yielded in consecutive blocks of ``block`` samples (the last shorter):
    the memory of a block, whatever ``n``.

    White Gaussian noise, drawn block by block from one generator (``numpy.random.default_rng(seed)``:
    the same stream whatever ``block``), through a linear-phase FIR filter whose gain is
    √(PSD·fs/2) (Hann-windowed, ``sample_rate_hz / (f_lowest · _FIR_RESOLUTION)`` taps), applied
    by overlap-save. Every output sample is the same convolution of the one noise stream, so
    the record is stationary from its first sample (the filter starts full) and has no joints:
    a block boundary is an ordinary sample. Units: the square root of the PSD's (g for g²/Hz).
    """
    f_bp = np.asarray(freq_hz, dtype=float)
    taps = int(min(_FIR_MAX_TAPS, 2 ** math.ceil(math.log2(sample_rate_hz / (f_bp[0] * _FIR_RESOLUTION)))))
    f = np.fft.rfftfreq(taps, 1.0 / sample_rate_hz)
    gain = np.sqrt(psd_at(f, freq_hz, psd_g2_hz) * sample_rate_hz / 2.0)
    h = np.roll(np.fft.irfft(gain, taps), taps // 2) * np.hanning(taps)
    size = 2 ** math.ceil(math.log2(block + taps - 1))
    h_f = np.fft.rfft(h, size)
    rng = np.random.default_rng(seed)
    tail = rng.standard_normal(taps - 1)  # the filter's memory before sample 0: it starts full
    done = 0
    while done < n:
        m = min(block, n - done)
        seg = np.concatenate([tail, rng.standard_normal(m)])
        y = np.fft.irfft(np.fft.rfft(seg, size) * h_f, size)[taps - 1:taps - 1 + m]
        tail = seg[m:]
        done += m
        yield y
