"""Steady-state sine responses of the linearised model (sine dwells and sweeps): the largest
amplitude over the frequencies, per point and direction.

The system and its solution are :mod:`batsusp.analysis.linear`'s.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

from ..core.errors import BatsuspError
from ..core.units import G_M_S2
from ..model import kernel
from .linear import AXES, as_freqs, as_system, limits, matrices, mode_values, scratch, solve6


@njit(cache=True, inline="always", fastmath=kernel.FAST)
def _amplitude(q, r, axis):
    """|δ_axis| of body point r for the complex amplitude q = (re, im) of [D, Θ]: δ = D + Θ × r."""
    qr, qi = q
    if axis == 0:
        re, im = qr[0] + qr[4] * r[2] - qr[5] * r[1], qi[0] + qi[4] * r[2] - qi[5] * r[1]
    elif axis == 1:
        re, im = qr[1] + qr[5] * r[0] - qr[3] * r[2], qi[1] + qi[5] * r[0] - qi[3] * r[2]
    else:
        re, im = qr[2] + qr[3] * r[1] - qr[4] * r[0], qi[2] + qi[3] * r[1] - qi[4] * r[0]
    return np.sqrt(re * re + im * im)


@njit(cache=True, parallel=True, nogil=True, fastmath=kernel.FAST)
def _sine_amplitudes(mass, stiff, damp, omega, u, iso_pos, n_iso, corner_pos, bump_pos, bump_axis,
                     acc, iso, corner, bump):
    """Steady-state amplitudes for tray amplitudes ``u`` (nf, 3) in g, driven in phase.

    Writes ``acc`` (n, nf, 3) battery acceleration (g), ``iso`` and ``corner`` (n, nf, 3) the
    largest |δ| per axis over the first ``n_iso[d]`` isolators / the corners (m), and ``bump``
    (n, b) each stop element's largest |δ| along its axis over the schedule (m).
    """
    g = G_M_S2
    for d in prange(mass.shape[0]):
        zr, zi, xr, xi, inv_r, inv_i = scratch()
        qr, qi = np.empty(6), np.empty(6)
        for j in range(bump_pos.shape[1]):
            bump[d, j] = 0.0
        for f in range(omega.shape[0]):
            w = omega[f]
            solve6(mass[d], stiff[d], damp[d], w, zr, zi, xr, xi, inv_r, inv_i)
            for k in range(6):
                sr, si = 0.0, 0.0
                for a in range(3):
                    sr += xr[k, a] * u[f, a]
                    si += xi[k, a] * u[f, a]
                qr[k], qi[k] = sr * g, si * g
            w2 = w * w
            for o in range(3):
                re, im = -w2 * qr[o] / g + u[f, o], -w2 * qi[o] / g
                acc[d, f, o] = np.sqrt(re * re + im * im)
                top = 0.0
                for i in range(n_iso[d]):
                    top = max(top, _amplitude((qr, qi), iso_pos[d, i], o))
                iso[d, f, o] = top
                top = 0.0
                for i in range(corner_pos.shape[1]):
                    top = max(top, _amplitude((qr, qi), corner_pos[d, i], o))
                corner[d, f, o] = top
            for j in range(bump_pos.shape[1]):
                bump[d, j] = max(bump[d, j], _amplitude((qr, qi), bump_pos[d, j], bump_axis[d, j]))


# --------------------------------------------------------------------------- sine

def sine_response(designs_or_matrices, freq_hz, peak_g) -> dict:
    """Steady-state sine response at every line of a sweep or dwell schedule, and its maximum.

    Parameters
    ----------
    designs_or_matrices : Design, sequence of Design, LinearSystem, or (M, K, C)
    freq_hz : (nf,) array_like
        Schedule frequencies, Hz, increasing (a dwell: one line).
    peak_g : (nf, 3) array_like
        Tray acceleration amplitude (0-to-peak) per axis x, y, z at each line, g. Axes given
        together are driven in phase (as :func:`batsusp.inputs.records.sine` with ``axis='xz'``); a
        test run one axis at a time is one call per axis.

    Returns
    -------
    dict of arrays:
        ``freq_hz`` (nf,); ``accel_amplitude_g`` (n, nf, 3) battery acceleration amplitude, body
        axes; ``max_accel_amplitude_{x,y,z}_g`` (n,); with designs also ``corner_amplitude_m``
        (n, nf, 3) largest corner amplitude per axis, per isolator mode
        ``iso_<mode>_amplitude_m`` (n, nf) and ``iso_<mode>_max_amplitude_m`` (n,) with
        ``_frac`` (of rated travel) and ``_over_breakpoint``; ``iso_z_max_amplitude_over_d_static``,
        ``corner_max_amplitude_{x,y,z}_m``, ``min_clearance_{x,y,top,bottom}_in``,
        ``bump_<group>_max_amplitude_over_engage``, ``linear_valid``.

    Notes
    -----
    Amplitude of output o at line f: |Σ_a H_oa(f)·u_a(f)| with u the tray amplitude (m/s²;
    g for accelerations). The steady state assumes each line dwells for several time constants
    1/(ζω) of the response; a fast sweep through a light-damped resonance reads lower. Mode
    deflections as in :func:`random_response`, with the amplitude in place of the expected
    peak (compression D_static + |δz|, tension |δz| − D_static floored at 0).

    Examples
    --------
    >>> import numpy as np
    >>> from batsusp.analysis.sine import sine_response
    >>> m, k, c = np.diag([1.0] * 6), np.diag([(2 * np.pi * 10) ** 2] * 6), np.diag([2 * 0.05 * 2 * np.pi * 10] * 6)
    >>> res = sine_response((m, k, c), [5.0, 10.0, 40.0], [[0, 0, 0.5]] * 3)
    >>> np.round(res["accel_amplitude_g"][0, :, 2], 3).tolist()
    [0.666, 5.025, 0.036]
    """
    system = as_system(designs_or_matrices)
    f = as_freqs(freq_hz)
    u_g = np.asarray(peak_g, dtype=float)
    if u_g.shape != (f.size, 3):
        raise BatsuspError(f"peak_g: shape ({f.size}, 3) of amplitudes in g at freq_hz, one column per axis")
    n = len(system)
    acc, iso, corner = np.empty((n, f.size, 3)), np.empty((n, f.size, 3)), np.empty((n, f.size, 3))
    bump = np.empty(system.bump_axis.shape)
    _sine_amplitudes(*matrices(system), 2 * np.pi * f, np.ascontiguousarray(u_g), system.iso_pos_m,
                     system.iso_mask.sum(axis=1), system.corner_pos_m, system.bump_pos_m, system.bump_axis,
                     acc, iso, corner, bump)
    out = {"freq_hz": f, "accel_amplitude_g": acc}
    for a, ax in enumerate(AXES):
        out[f"max_accel_amplitude_{ax}_g"] = acc[:, :, a].max(axis=1)
    if not system.has_geometry:
        return out
    out["corner_amplitude_m"] = corner
    for mode, v in mode_values(system, iso).items():
        out[f"iso_{mode}_amplitude_m"] = v
    out.update(limits(system, "max_amplitude", iso.max(axis=1), corner.max(axis=1), bump))
    return out
