"""Random vibration (PSD) responses of the linearised model: spectral moments, expected peaks over a
test's duration (Rice / Davenport), the PSD on analysis lines.

The system and its solution are :mod:`batsusp.analysis.linear`'s; the verdicts built on these
responses are :mod:`batsusp.analysis.frequency`'s.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..core.errors import BatsuspError
from ..core.units import G_M_S2
from ..inputs.tray import psd_at
from ..model import kernel
from . import signals as analysis
from .linear import AXES, as_freqs, as_system, distinct_systems, limits, matrices, scratch, solve6

#: Euler–Mascheroni constant, the second term of Davenport's expected maximum
_EULER_GAMMA = 0.5772156649015329


@njit(cache=True, parallel=True, nogil=True, fastmath=kernel.FAST)
def _random_moments(mass, stiff, damp, omega, s_in, w_q, psd_out, q0, q2):
    """The random response reduced as it is solved (no H_q kept).

    ``s_in`` (nf, 3) input PSD; ``w_q`` (nf, 3) = trapezoid weight × input PSD × (m/s² per g)².
    Writes ``psd_out`` (n, nf, 3) = Σ_a |H_a,oa|²·S_a (battery acceleration PSD) and the
    spectral moment matrices of q, ``q0``, ``q2`` (n, 6, 6) = Σ_f,a w_q·f^k·Re(H_q,ka conj H_q,la).
    """
    for d in prange(mass.shape[0]):
        zr, zi, xr, xi, inv_r, inv_i = scratch()
        a0 = np.zeros((6, 6))
        a2 = np.zeros((6, 6))
        for f in range(omega.shape[0]):
            w = omega[f]
            solve6(mass[d], stiff[d], damp[d], w, zr, zi, xr, xi, inv_r, inv_i)
            w2 = w * w
            for o in range(3):
                acc = 0.0
                for a in range(3):
                    hr = -w2 * xr[o, a] + (1.0 if o == a else 0.0)
                    hi = -w2 * xi[o, a]
                    acc += (hr * hr + hi * hi) * s_in[f, a]
                psd_out[d, f, o] = acc
            f2 = (w / (2.0 * np.pi)) ** 2
            for k in range(6):
                for l in range(k, 6):
                    acc = 0.0
                    for a in range(3):
                        acc += w_q[f, a] * (xr[k, a] * xr[l, a] + xi[k, a] * xi[l, a])
                    a0[k, l] += acc
                    a2[k, l] += acc * f2
        for k in range(6):
            for l in range(k, 6):
                q0[d, k, l] = q0[d, l, k] = a0[k, l]
                q2[d, k, l] = q2[d, l, k] = a2[k, l]


# --------------------------------------------------------------------------- peaks and limits

def peak_factor(nu0_hz, duration_s):
    """Expected largest |x| over ``duration_s`` of a stationary Gaussian process, in units of σ.

    Parameters
    ----------
    nu0_hz : array_like
        Zero up-crossing rate ν₀ = √(m₂/m₀), Hz (spectral moments in Hz, Rice [1]_).
    duration_s : float
        Exposure time T, s.

    Returns
    -------
    ndarray
        k with E[max |x|] ≈ k·σ.

    Notes
    -----
    Davenport's asymptotic mean of the largest of N = 2ν₀T independent excursions [2]_:

        k = √(2 ln N) + γ / √(2 ln N),  γ = 0.5772 (Euler's constant),

    N counting both the up-crossings of +a and the down-crossings of −a (rate 2ν₀·e^{−a²/2σ²},
    Rice), because the peak compared against travel and clearance is the peak of |x|. The
    leading term alone, √(2 ln ν₀T), under-reads 20 records of the 6×6 system by 5–10 %
    (tests/test_frequency.py). For N < e (under about one cycle in the record) the asymptotic
    form means nothing; N is held at e there (k = √2 + γ/√2 ≈ 1.82), and a zero ν₀ (no
    response) gives k = 0.

    References
    ----------
    .. [1] S. O. Rice, "Mathematical analysis of random noise", Bell Syst. Tech. J. 23–24 (1944–45).
    .. [2] A. G. Davenport, "Note on the distribution of the largest value of a random function
       with application to gust loading", Proc. ICE 28 (1964) 187–196.

    Examples
    --------
    >>> from batsusp.analysis.random_vibration import peak_factor
    >>> round(float(peak_factor(35.0, 3 * 3600.0)), 2)
    5.31
    """
    nu0 = np.asarray(nu0_hz, dtype=float)
    n = np.maximum(2.0 * nu0 * duration_s, np.e)
    root = np.sqrt(2.0 * np.log(n))
    return np.where(nu0 > 0, root + _EULER_GAMMA / root, 0.0)


# --------------------------------------------------------------------------- random

def psd_lines(freq_hz, bp_freq_hz, bp_psd_g2_hz) -> np.ndarray:
    """A PSD given by breakpoints, per axis, at the analysis lines ``freq_hz``: (nf, 3) g²/Hz.

    Parameters
    ----------
    freq_hz : (nf,) array_like
        Analysis lines, Hz.
    bp_freq_hz : (n_bp,) array_like
        Breakpoint frequencies, Hz, increasing.
    bp_psd_g2_hz : (n_bp,) or (n_bp, 3) array_like
        Breakpoint levels, g²/Hz; one column for all three axes, or one per axis (a column of
        zeros leaves that axis unexcited).

    Returns
    -------
    (nf, 3) ndarray
        g²/Hz per axis x, y, z at ``freq_hz``.

    Notes
    -----
    Log-log interpolation, zero outside the breakpoints, exactly as
    :func:`batsusp.inputs.records.random_from_psd` synthesises records (:func:`batsusp.inputs.records.psd_at`):
    between breakpoints (f₁, P₁), (f₂, P₂), P(f) = P₁·(f/f₁)^(log(P₂/P₁)/log(f₂/f₁)).

    Examples
    --------
    >>> from batsusp.analysis.random_vibration import psd_lines
    >>> psd_lines([10.0, 20.0, 40.0, 80.0], [10, 40, 80], [[0.01, 0.01, 0], [0.04, 0.04, 0], [0.04, 0.04, 0]]).round(4).tolist()
    [[0.01, 0.01, 0.0], [0.02, 0.02, 0.0], [0.04, 0.04, 0.0], [0.04, 0.04, 0.0]]
    """
    f = np.asarray(freq_hz, dtype=float)
    p = np.asarray(bp_psd_g2_hz, dtype=float)
    p = np.repeat(p[:, None], 3, axis=1) if p.ndim == 1 else p
    if p.ndim != 2 or p.shape[1] != 3:
        raise BatsuspError("bp_psd_g2_hz: (n_bp,) or (n_bp, 3) levels in g²/Hz")
    return np.column_stack([psd_at(f, bp_freq_hz, p[:, a]) if np.any(p[:, a]) else np.zeros_like(f) for a in range(3)])


def trapezoid_weights(f: np.ndarray) -> np.ndarray:
    """w with Σ w·y = ∫ y df by the trapezoid rule on the lines f."""
    w = np.zeros_like(f)
    if f.size > 1:
        d = np.diff(f)
        w[:-1] += d / 2
        w[1:] += d / 2
    return w


def _rows(points_m, axis=None, mask=None):
    """Rows c of δ = c·q for body points (n, p, 3): (n, p, 3, 6) for x, y, z, or (n, p, 1, 6) for
    one axis per point (``axis`` (n, p)); rows of points where ``mask`` (n, p) is False are zero."""
    t = analysis.point_maps(points_m)
    if axis is not None:
        t = np.take_along_axis(t, np.asarray(axis)[..., None, None], axis=2)
    if mask is not None:
        t = t * mask[..., None, None]
    return t


def _point_moments(rows, q0, q2, system_of=None):
    """σ² and m₂ of c·q for rows c (n, p, k, 6) (:func:`_rows`) from Q₀, Q₂: (n, p, k) each.

    ``system_of`` None: Q₀, Q₂ are (n, 6, 6), one per design. Else they are one per distinct
    system, ``system_of`` (n,) each design's (:func:`batsusp.analysis.linear.distinct_systems`),
    and the forms are evaluated once per distinct (system, rows): designs that share their
    system and their points (most of a sweep's chunk) share the numbers.
    """
    if system_of is not None:
        seen: dict = {}
        which = [seen.setdefault((u, r.tobytes()), len(seen)) for u, r in zip(system_of.tolist(), rows)]
        first = np.empty(len(seen), dtype=np.int64)
        for i, j in enumerate(which):
            first[j] = i  # any design of the pair: their rows and system are equal
        var, m2 = _point_moments(rows[first], q0[system_of[first]], q2[system_of[first]])
        return var[which], m2[which]
    flat = rows.reshape(rows.shape[0], -1, 6)
    return tuple(((flat @ q) * flat).sum(axis=2).reshape(rows.shape[:-1]) for q in (q0, q2))


def _expected_peaks(var, m2, duration_s):
    sigma = np.sqrt(np.maximum(var, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        nu0 = np.where(var > 0, np.sqrt(np.maximum(m2, 0.0) / var), 0.0)
    return sigma, nu0, sigma * peak_factor(nu0, duration_s)


def random_response(designs_or_matrices, freq_hz, input_psd_g2_hz, duration_s: float) -> dict:
    """Random vibration response of the linearised designs: RMS, spectral moments, expected peaks, limits.

    Parameters
    ----------
    designs_or_matrices : Design, sequence of Design, LinearSystem, or (M, K, C)
    freq_hz : (nf,) array_like
        Analysis lines, Hz, increasing. They must resolve the half-power bandwidth 2ζ·f of the
        lightest-damped mode (a few lines per bandwidth; the moments are trapezoid sums).
    input_psd_g2_hz : (nf, 3) array_like
        Tray acceleration PSD per axis x, y, z at ``freq_hz``, g²/Hz, one-sided; the axes are
        uncorrelated. :func:`psd_lines` builds it from breakpoints.
    duration_s : float
        Exposure time per test, s (for the expected peaks).

    Returns
    -------
    dict of arrays, n = number of designs:
        ``freq_hz`` (nf,); ``response_psd_g2_hz`` (n, nf, 3) battery acceleration PSD, body axes;
        per axis ``a`` in x, y, z, each (n,): ``input_grms_a``, ``response_grms_a`` (√m₀),
        ``accel_m0_g2_a``, ``accel_m2_g2_hz2_a``, ``accel_nu0_a_hz``, ``expected_peak_accel_a_g``;
        with designs also, per isolator mode (shear, roll, comp, tension):
        ``iso_<mode>_rms_m`` (largest RMS over the isolators), ``iso_<mode>_expected_peak_m``,
        ``iso_<mode>_expected_peak_frac`` (of rated travel), ``iso_<mode>_expected_peak_over_breakpoint``;
        ``iso_z_expected_peak_over_d_static``; ``corner_expected_peak_{x,y,z}_m``,
        ``expected_min_clearance_{x,y,top,bottom}_in``; ``bump_<group>_expected_peak_over_engage``
        (NaN without that group); ``linear_valid`` (:func:`linear_valid`).

    Notes
    -----
    Response PSD of output o: S_o(f) = Σ_a |H_oa(f)|²·S_a(f) (uncorrelated inputs). Spectral
    moments m_k = ∫ f^k S_o(f) df (trapezoid on the lines), RMS σ = √m₀, zero up-crossing
    rate ν₀ = √(m₂/m₀) (Rice [1]_), expected largest |x| over T: σ · :func:`peak_factor` (ν₀, T)
    (Davenport [2]_). For points (isolators, corners, stops) the moments come from the 6×6
    spectral moment matrices of q, Q_k = ∫ f^k Re(H_q S H_qᴴ) df: σ² = cᵀQ₀c for the row
    c = T(r)_axis, so any number of points costs two quadratic forms.

    The deflection peaks are those the time-domain travel check compares (compression:
    s = D_static + peak |δz|; tension: peak |δz| − D_static, floored at 0), each the largest
    expected peak over the isolators (not the expected largest over them).

    References
    ----------
    .. [1] S. O. Rice, "Mathematical analysis of random noise", Bell Syst. Tech. J. 23–24 (1944–45).
    .. [2] A. G. Davenport, "Note on the distribution of the largest value of a random function
       with application to gust loading", Proc. ICE 28 (1964) 187–196.

    Examples
    --------
    >>> import numpy as np
    >>> from batsusp.analysis.random_vibration import random_response, psd_lines
    >>> f = np.geomspace(1, 1000, 600)
    >>> m, k, c = np.diag([1.0] * 6), np.diag([(2 * np.pi * 10) ** 2] * 6), np.diag([2 * 0.05 * 2 * np.pi * 10] * 6)
    >>> res = random_response((m, k, c), f, psd_lines(f, [1, 1000], [[0, 0, 1e-3]] * 2), duration_s=60)
    >>> round(float(res["response_grms_z"][0] / np.sqrt(np.pi / 2 * 10 * 10 * 1e-3)), 2)  # Miles' equation, Q = 10
    1.0
    """
    system = as_system(designs_or_matrices)
    f = as_freqs(freq_hz)
    s_in = np.asarray(input_psd_g2_hz, dtype=float)
    if s_in.shape != (f.size, 3) or np.any(s_in < 0):
        raise BatsuspError(f"input_psd_g2_hz: shape ({f.size}, 3) of levels ≥ 0 g²/Hz at freq_hz, one column per axis")
    if not duration_s > 0:
        raise BatsuspError("duration_s must be > 0")
    n = len(system)
    w0 = trapezoid_weights(f)
    first, inverse = distinct_systems(system)
    psd_u = np.empty((first.size, f.size, 3))
    q0, q2 = np.empty((first.size, 6, 6)), np.empty((first.size, 6, 6))
    _random_moments(*matrices(system.take(first)), 2 * np.pi * f, s_in, w0[:, None] * s_in * G_M_S2**2,
                    psd_u, q0, q2)
    m0 = (psd_u.transpose(0, 2, 1) @ w0)[inverse]
    m2 = (psd_u.transpose(0, 2, 1) @ (w0 * f**2))[inverse]
    out = {"freq_hz": f, "response_psd_g2_hz": psd_u[inverse]}
    sigma, nu0, peak = _expected_peaks(m0, m2, duration_s)
    in_grms = np.sqrt(s_in.T @ w0)
    for a, ax in enumerate(AXES):
        out[f"input_grms_{ax}"] = np.full(n, in_grms[a])
        out[f"response_grms_{ax}"] = sigma[:, a]
        out[f"accel_m0_g2_{ax}"] = m0[:, a]
        out[f"accel_m2_g2_hz2_{ax}"] = m2[:, a]
        out[f"accel_nu0_{ax}_hz"] = nu0[:, a]
        out[f"expected_peak_accel_{ax}_g"] = peak[:, a]
    if not system.has_geometry:
        return out
    iso_sigma, _, iso_peak = _expected_peaks(*_point_moments(_rows(system.iso_pos_m, mask=system.iso_mask), q0, q2, inverse),
                                             duration_s)
    iso_rms = iso_sigma.max(axis=1, initial=0.0)  # (n, 3) largest RMS per axis (padding is zero)
    sh = system.shear_axis == 0
    rms = {"shear": np.where(sh, iso_rms[:, 0], iso_rms[:, 1]), "roll": np.where(sh, iso_rms[:, 1], iso_rms[:, 0]),
           "comp": iso_rms[:, 2], "tension": iso_rms[:, 2]}  # the same deflections' RMS, no static offset
    for mode, v in rms.items():
        out[f"iso_{mode}_rms_m"] = v
    _, _, corner_peak = _expected_peaks(*_point_moments(_rows(system.corner_pos_m), q0, q2, inverse), duration_s)
    _, _, bump_peak = _expected_peaks(*_point_moments(_rows(system.bump_pos_m, axis=system.bump_axis), q0, q2, inverse),
                                      duration_s)
    out.update(limits(system, "expected_peak", iso_peak.max(axis=1, initial=0.0), corner_peak.max(axis=1),
                       bump_peak[:, :, 0]))
    return out
