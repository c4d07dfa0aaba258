"""Long vibration tests in the frequency domain: random (PSD) and sine responses of the linearised model.

A UN 38.3 T.3 sine sweep runs 3 h per axis and a GB 38031 random test 12 h per axis: stepping
them in time for every design of a sweep is out of reach. Below the damping breakpoint, in
compression and off the bump stops, the model is linear (docs/model.md §3–4), and a test's
response follows from the frequency response of the 6×6 system of
:func:`batsusp.analysis.linear_matrices_batch` (vibration stiffness set k_v, the low damping
ratio of Fig 4-5):

    (K − ω²M + iωC) · H_q(ω) = −M·E,     E = [I₃; 0]  (tray acceleration on the translations)

H_q (m per m/s²) maps tray acceleration (3 axes) to the generalised displacement
q = [Dx, Dy, Dz, φ, θ, ψ] relative to the tray. From it:

* battery absolute acceleration, body axes (equal to tray axes to first order):
  H_a = −ω²·H_q[:3] + I₃ (g per g);
* deflection of a body point r along tray x, y, z: H_r = T(r)·H_q, T(r) = [I, −[r]×]
  (:func:`batsusp.analysis.point_maps`), for the isolators, the 8 corners and the stop elements.

Every function takes plain arrays (or designs) and returns a dict of numpy arrays whose keys
carry their units; the per-design ones are (n_design,) and go straight into a DataFrame::

    pd.DataFrame({k: v for k, v in res.items() if np.ndim(v) == 1})

Designs are batched: all designs × frequencies are solved in one compiled loop, threaded over
designs (:func:`_solve6`: Gaussian elimination with partial pivoting on each 6×6 complex
system, in real arithmetic), and reduced as they are solved, so memory stays O(n·nf):
:func:`random_response` keeps the 6×6 spectral moment matrices of q (any number of points then
costs two quadratic forms each) and solves each distinct linear system once (designs that differ
only in their stops share one); :func:`sine_response` keeps the running maxima over points.
:func:`frf` returns the full complex FRFs, for inspection of a modest batch.

Whether the linear answer holds is :func:`_linear_valid`'s question; it says so per design.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from . import analysis, geometry, kernel
from .design import Design, compile_design, stiffness_set_for
from .errors import BatsuspError
from .geometry import GROUPS
from .tray import psd_at
from .units import G_M_S2, IN_M

_AXES = ("x", "y", "z")
#: Euler–Mascheroni constant, the second term of Davenport's expected maximum
_EULER_GAMMA = 0.5772156649015329
#: walls of the clearance margins and the corner axis each is measured along
_WALLS = (("x", 0), ("y", 1), ("top", 2), ("bottom", 2))


@dataclass
class LinearSystem:
    """n designs linearised about static equilibrium, as stacked arrays (SI).

    ``mass``, ``stiffness``, ``damping`` (n, 6, 6); ``iso_pos_m`` (n, p, 3) with ``iso_mask``
    (n, p) marking real isolators (designs with fewer are padded); ``corner_pos_m`` (n, 8, 3);
    ``travel_m`` (n, 4) rated travel along x, y, compression, tension; ``d_static_m`` (n,);
    ``breakpoint_frac`` (n,); ``clearance_m`` (n, 4) x, y, top, bottom; ``bump_pos_m`` (n, b, 3),
    ``bump_axis`` (n, b), ``bump_engage_m`` (n, b) and ``bump_group`` (n, b) (index into
    :data:`batsusp.geometry.GROUPS`, −1 for padding); ``shear_axis`` (n,) the tray axis the
    isolators' shear mode lies along (0 stacked, 1 single; roll is the other).

    Built by :func:`linear_system`. :meth:`from_matrices` wraps bare M, K, C: only the
    acceleration outputs are then defined (no points, no limits).
    """

    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    iso_pos_m: np.ndarray
    iso_mask: np.ndarray
    corner_pos_m: np.ndarray
    travel_m: np.ndarray
    d_static_m: np.ndarray
    breakpoint_frac: np.ndarray
    clearance_m: np.ndarray
    bump_pos_m: np.ndarray
    bump_axis: np.ndarray
    bump_engage_m: np.ndarray
    bump_group: np.ndarray
    shear_axis: np.ndarray
    has_geometry: bool = True

    def __len__(self):
        return self.mass.shape[0]

    def take(self, sl) -> LinearSystem:
        """The designs ``sl`` (a slice or index array) as a LinearSystem."""
        return LinearSystem(*(getattr(self, f)[sl] for f in _ARRAY_FIELDS), has_geometry=self.has_geometry)

    @classmethod
    def from_matrices(cls, mass, stiffness, damping) -> LinearSystem:
        """Bare (n, 6, 6) or (6, 6) M, K, C: accelerations only (no isolators, corners or stops)."""
        m, k, c = (np.asarray(a, dtype=float).reshape(-1, 6, 6) for a in (mass, stiffness, damping))
        n = m.shape[0]
        if k.shape[0] != n or c.shape[0] != n:
            raise BatsuspError("from_matrices: mass, stiffness and damping need the same number of designs")
        e3, e = np.zeros((n, 0, 3)), np.zeros((n, 0))
        return cls(m, k, c, e3, e.astype(bool), np.zeros((n, 0, 3)), np.full((n, 4), np.nan), np.full(n, np.nan),
                   np.full(n, np.nan), np.full((n, 4), np.nan), e3, e.astype(np.int64), e, e.astype(np.int64),
                   np.zeros(n, dtype=np.int64), has_geometry=False)


_ARRAY_FIELDS = ("mass", "stiffness", "damping", "iso_pos_m", "iso_mask", "corner_pos_m", "travel_m", "d_static_m",
                 "breakpoint_frac", "clearance_m", "bump_pos_m", "bump_axis", "bump_engage_m", "bump_group",
                 "shear_axis")


def _padded(rows, width, fill, tail=()):
    out = np.full((len(rows), width, *tail), fill, dtype=float)
    for i, r in enumerate(rows):
        out[i, :len(r)] = r
    return out


def linear_system(designs, stiffness_set: str = "vibration") -> LinearSystem:
    """Stack designs' linearised matrices, isolator, corner and stop points, and limits.

    Parameters
    ----------
    designs : Design or sequence of Design
        Bump stops add no force in the linear regime; their element points and engage
        distances are kept for :func:`_linear_valid`.
    stiffness_set : {'vibration', 'shock'}
        Isolator stiffness set (k_v for vibration tests, docs/model.md §3).

    Returns
    -------
    LinearSystem
        Designs with fewer isolators or stop elements than the most in the batch are padded
        (``iso_mask`` False, ``bump_group`` −1, engage ∞).

    Notes
    -----
    M, K, C are :func:`batsusp.analysis.linear_matrices_batch` of the compiled designs (the
    numbers the kernel integrates: k and c_low per axis, Eq 4-6, Fig 4-5), so the frequency
    domain and the time domain describe one model.

    Examples
    --------
    >>> from batsusp.config import load_config
    >>> from batsusp.design import design_from_config
    >>> from batsusp.paths import configs_dir
    >>> e = design_from_config(load_config(configs_dir() / "stacked_E.yaml"))
    >>> system = linear_system([e, e])
    >>> system.stiffness.shape, system.iso_pos_m.shape, round(float(system.d_static_m[0]) * 1e3, 3)
    ((2, 6, 6), (2, 10, 3), 1.622)
    """
    designs = [designs] if isinstance(designs, Design) else list(designs)
    if not designs:
        raise BatsuspError("linear_system: no designs")
    arrays = [compile_design(d, stiffness_set) for d in designs]
    group_index = {g: i for i, g in enumerate(GROUPS)}
    face_group = {f: g for g, faces in geometry.GROUP_FACES.items() for f in faces}
    p = max(a.iso_pos_m.shape[0] for a in arrays)
    b = max(a.bumps.shape[0] for a in arrays)
    iso_pos = _padded([a.iso_pos_m for a in arrays], p, 0.0, (3,))
    mask = _padded([np.ones(a.iso_pos_m.shape[0]) for a in arrays], p, 0.0) > 0
    iso = np.array([a.isolators for a in arrays], dtype=kernel.ISOLATOR)
    body = np.array([a.body for a in arrays], dtype=kernel.BODY)
    per_mode = {q: np.column_stack([iso[f"{q}_{m}_{unit}"] for m in kernel.ISO_MODES])
                for q, unit in (("k", "n_m"), ("c_low", "n_s_m"), ("travel", "m"))}  # (n, 4) per quantity
    inertia = np.column_stack([body["jx_kg_m2"], body["jy_kg_m2"], body["jz_kg_m2"]])
    mass, stiff, damp = analysis.linear_matrices_batch([d.mass_kg for d in designs], inertia, iso_pos,
                                                       per_mode["k"][:, :3], per_mode["c_low"][:, :3], mask)
    return LinearSystem(
        mass, stiff, damp, iso_pos, mask,
        np.stack([geometry.corners(d.size_m) for d in designs]),
        per_mode["travel"],
        body["d_static_m"].copy(),
        body["breakpoint_frac"].copy(),
        np.array([[d.clearance_m[w] for w, _ in _WALLS] for d in designs]),
        _padded([a.bump_pos_m for a in arrays], b, 0.0, (3,)),
        _padded([a.bumps["axis"] for a in arrays], b, 0).astype(np.int64),
        _padded([a.bumps["engage_m"] for a in arrays], b, np.inf),
        _padded([[group_index[face_group[f]] for f, _ in a.bump_labels] for a in arrays], b, -1).astype(np.int64),
        np.array([0 if d.axis_mode(0) == "shear" else 1 for d in designs], dtype=np.int64))


def _as_system(designs_or_matrices) -> LinearSystem:
    x = designs_or_matrices
    if isinstance(x, LinearSystem):
        return x
    if isinstance(x, tuple) and len(x) == 3 and not isinstance(x[0], Design):
        return LinearSystem.from_matrices(*x)
    return linear_system(x)


# --------------------------------------------------------------------------- the FRF

@njit(cache=True, inline="always", fastmath=kernel.FAST)
def _solve6(m, k, c, w, zr, zi, xr, xi, inv_r, inv_i):
    """x = (K − ω²M + iωC)⁻¹·(−M·E) for one design at one ω, into ``xr + i·xi`` (6, 3).

    Gaussian elimination with partial pivoting (pivot by |re| + |im|), in real arithmetic;
    ``zr, zi`` (6, 6) and ``inv_r, inv_i`` (6,) are scratch.
    """
    w2 = w * w
    for i in range(6):
        for j in range(6):
            zr[i, j] = k[i, j] - w2 * m[i, j]
            zi[i, j] = w * c[i, j]
        for a in range(3):
            xr[i, a] = -m[i, a]
            xi[i, a] = 0.0
    for p in range(6):
        piv, best = p, abs(zr[p, p]) + abs(zi[p, p])
        for i in range(p + 1, 6):
            v = abs(zr[i, p]) + abs(zi[i, p])
            if v > best:
                piv, best = i, v
        if piv != p:
            for j in range(6):
                zr[p, j], zr[piv, j] = zr[piv, j], zr[p, j]
                zi[p, j], zi[piv, j] = zi[piv, j], zi[p, j]
            for a in range(3):
                xr[p, a], xr[piv, a] = xr[piv, a], xr[p, a]
                xi[p, a], xi[piv, a] = xi[piv, a], xi[p, a]
        den = zr[p, p] * zr[p, p] + zi[p, p] * zi[p, p]
        ir, ii = zr[p, p] / den, -zi[p, p] / den
        inv_r[p], inv_i[p] = ir, ii
        for i in range(p + 1, 6):
            lr = zr[i, p] * ir - zi[i, p] * ii
            li = zr[i, p] * ii + zi[i, p] * ir
            for j in range(p + 1, 6):
                zr[i, j] -= lr * zr[p, j] - li * zi[p, j]
                zi[i, j] -= lr * zi[p, j] + li * zr[p, j]
            for a in range(3):
                xr[i, a] -= lr * xr[p, a] - li * xi[p, a]
                xi[i, a] -= lr * xi[p, a] + li * xr[p, a]
    for p in range(5, -1, -1):
        for a in range(3):
            sr, si = xr[p, a], xi[p, a]
            for j in range(p + 1, 6):
                sr -= zr[p, j] * xr[j, a] - zi[p, j] * xi[j, a]
                si -= zr[p, j] * xi[j, a] + zi[p, j] * xr[j, a]
            xr[p, a] = sr * inv_r[p] - si * inv_i[p]
            xi[p, a] = sr * inv_i[p] + si * inv_r[p]


@njit(cache=True, inline="always")
def _scratch():
    return (np.empty((6, 6)), np.empty((6, 6)), np.empty((6, 3)), np.empty((6, 3)), np.empty(6), np.empty(6))


@njit(cache=True, parallel=True, nogil=True, fastmath=kernel.FAST)
def _solve_frf(mass, stiff, damp, omega, out_re, out_im):
    """H_q of every design d at every ω = omega[f] into ``out_re + i·out_im`` (n, nf, 6, 3)."""
    for d in prange(mass.shape[0]):
        zr, zi, xr, xi, inv_r, inv_i = _scratch()
        for f in range(omega.shape[0]):
            _solve6(mass[d], stiff[d], damp[d], omega[f], zr, zi, xr, xi, inv_r, inv_i)
            out_re[d, f] = xr
            out_im[d, f] = xi


@njit(cache=True, parallel=True, nogil=True, fastmath=kernel.FAST)
def _random_moments(mass, stiff, damp, omega, s_in, w_q, psd_out, q0, q2):
    """The random response reduced as it is solved (no H_q kept).

    ``s_in`` (nf, 3) input PSD; ``w_q`` (nf, 3) = trapezoid weight × input PSD × (m/s² per g)².
    Writes ``psd_out`` (n, nf, 3) = Σ_a |H_a,oa|²·S_a (battery acceleration PSD) and the
    spectral moment matrices of q, ``q0``, ``q2`` (n, 6, 6) = Σ_f,a w_q·f^k·Re(H_q,ka conj H_q,la).
    """
    for d in prange(mass.shape[0]):
        zr, zi, xr, xi, inv_r, inv_i = _scratch()
        a0 = np.zeros((6, 6))
        a2 = np.zeros((6, 6))
        for f in range(omega.shape[0]):
            w = omega[f]
            _solve6(mass[d], stiff[d], damp[d], w, zr, zi, xr, xi, inv_r, inv_i)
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
        zr, zi, xr, xi, inv_r, inv_i = _scratch()
        qr, qi = np.empty(6), np.empty(6)
        for j in range(bump_pos.shape[1]):
            bump[d, j] = 0.0
        for f in range(omega.shape[0]):
            w = omega[f]
            _solve6(mass[d], stiff[d], damp[d], w, zr, zi, xr, xi, inv_r, inv_i)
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


def _freqs(freq_hz) -> np.ndarray:
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if f.ndim != 1 or f.size < 1 or np.any(f < 0) or np.any(np.diff(f) <= 0):
        raise BatsuspError("freq_hz: a 1-D increasing array of frequencies ≥ 0 Hz")
    return f


def _generalised_frf(system: LinearSystem, f: np.ndarray) -> np.ndarray:
    re = np.empty((len(system), f.size, 6, 3))
    im = np.empty_like(re)
    _solve_frf(*_matrices(system), 2 * np.pi * f, re, im)
    return re + 1j * im


def distinct_systems(system: LinearSystem):
    """Indices of the distinct (M, K, C) among the designs and, per design, which one it is.

    Designs that differ only in their stops (most of a sweep) share one linear system, so one
    solve serves them all: exact, since the stops add nothing below their engage distance (their
    points, and the isolators' and corners', enter afterwards, per design).

    Parameters
    ----------
    system : LinearSystem
        The designs' linear systems (:func:`linear_system`).

    Returns
    -------
    first : ndarray of int
        The index of one design per distinct (M, K, C).
    inverse : ndarray of int
        Per design, which of ``first`` it shares.
    """
    key = np.concatenate([a.reshape(len(system), -1) for a in _matrices(system)], axis=1)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    return first, inverse.reshape(-1)


def _matrices(system: LinearSystem):
    return tuple(np.ascontiguousarray(a, dtype=float) for a in (system.mass, system.stiffness, system.damping))


def _accel_frf(hq: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Battery absolute acceleration per unit tray acceleration, (…, nf, 3 out, 3 in)."""
    w2 = (2 * np.pi * f) ** 2
    return -w2[:, None, None] * hq[..., :3, :] + np.eye(3)


def frf(designs_or_matrices, freq_hz) -> dict:
    """Complex frequency response from tray acceleration (x, y, z) of the linearised designs.

    Parameters
    ----------
    designs_or_matrices : Design, sequence of Design, LinearSystem, or (M, K, C)
        Designs are linearised with the vibration stiffness set (:func:`linear_system`).
    freq_hz : (nf,) array_like
        Frequencies, Hz, increasing.

    Returns
    -------
    dict with
        ``freq_hz`` (nf,);
        ``q_m_per_m_s2`` (n, nf, 6, 3): generalised displacement [Dx, Dy, Dz (m), φ, θ, ψ (rad)]
        per m/s² of tray acceleration, last axis the input axis;
        ``accel_g_per_g`` (n, nf, 3, 3): battery absolute acceleration (out x, y, z; in x, y, z);
        ``iso_m_per_m_s2`` (n, nf, p, 3, 3): each isolator's deflection along x, y, z (padded
        isolators are zero; see ``LinearSystem.iso_mask``);
        ``corner_m_per_m_s2`` (n, nf, 8, 3, 3): the corners' deflections (numbering of
        :mod:`batsusp.geometry`). The last two only for designs.

    Notes
    -----
    Solves (K − ω²M + iωC)·H_q = −M·E (docs/model.md §5 linearised, E = [I₃; 0]); the battery's
    absolute acceleration is H_a = −ω²·H_q[:3] + I₃ and a body point r deflects T(r)·H_q,
    T(r) = [I, −[r]×]. Memory is n·nf·(18 + 9p + 72)·16 bytes: batch large sweeps, or use
    :func:`random_response` / :func:`sine_response`, which reduce as they go.

    References
    ----------
    .. [1] C. M. Harris, A. G. Piersol, *Harris' Shock and Vibration Handbook*, 5th ed.,
       McGraw-Hill (2002), ch. 2 and 28 (base excitation, transmissibility of multi-DOF mounts).

    Examples
    --------
    >>> from batsusp.frequency import frf
    >>> import numpy as np
    >>> m, k, c = np.diag([1.0] * 6), np.diag([(2 * np.pi * 10) ** 2] * 6), np.diag([2 * 0.05 * 2 * np.pi * 10] * 6)
    >>> h = frf((m, k, c), [10.0])["accel_g_per_g"]
    >>> round(float(abs(h[0, 0, 2, 2])), 3)  # 1/(2ζ) at resonance, with the damper's share: √(1 + (2ζ)⁻²)
    10.05
    """
    system = _as_system(designs_or_matrices)
    f = _freqs(freq_hz)
    hq = _generalised_frf(system, f)
    out = {"freq_hz": f, "q_m_per_m_s2": hq, "accel_g_per_g": _accel_frf(hq, f)}
    if system.has_geometry:
        t_iso = analysis.point_maps(system.iso_pos_m) * system.iso_mask[..., None, None]
        out["iso_m_per_m_s2"] = np.einsum("npak,nfkb->nfpab", t_iso, hq)
        out["corner_m_per_m_s2"] = np.einsum("npak,nfkb->nfpab", analysis.point_maps(system.corner_pos_m), hq)
    return out


# --------------------------------------------------------------------------- peaks and limits

def _peak_factor(nu0_hz, duration_s):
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
    >>> from batsusp.frequency import _peak_factor
    >>> round(float(_peak_factor(35.0, 3 * 3600.0)), 2)
    5.31
    """
    nu0 = np.asarray(nu0_hz, dtype=float)
    n = np.maximum(2.0 * nu0 * duration_s, np.e)
    root = np.sqrt(2.0 * np.log(n))
    return np.where(nu0 > 0, root + _EULER_GAMMA / root, 0.0)


def _mode_values(system: LinearSystem, axis_peak_m: np.ndarray) -> dict:
    """Per isolator mode, the deflection the time-domain travel check compares (simulation.summarize):
    |δx|, |δy| on their mapped modes, s = D_static + |δz| for compression, −s for tension.

    ``axis_peak_m`` (n, …, 3): largest peak |δ| over the isolators per tray axis.
    """
    ds = system.d_static_m.reshape((-1,) + (1,) * (axis_peak_m.ndim - 2))
    sh = system.shear_axis.reshape(ds.shape) == 0
    x, y, z = axis_peak_m[..., 0], axis_peak_m[..., 1], axis_peak_m[..., 2]
    return {"shear": np.where(sh, x, y), "roll": np.where(sh, y, x), "comp": ds + z, "tension": np.maximum(z - ds, 0.0)}


def _limits(system: LinearSystem, stat: str, iso_axis_peak_m, corner_axis_peak_m, bump_peak_m) -> dict:
    """Travel, breakpoint, compression, clearance and stop checks of per-design peaks.

    ``iso_axis_peak_m``, ``corner_axis_peak_m`` (n, 3): largest over isolators / corners of the
    peak |δ| per tray axis; ``bump_peak_m`` (n, b): each stop element's peak |δ| along its axis.
    """
    out = {}
    modes = _mode_values(system, iso_axis_peak_m)
    rows = {"shear": np.where(system.shear_axis == 0, 0, 1), "roll": np.where(system.shear_axis == 0, 1, 0),
            "comp": np.full(len(system), 2), "tension": np.full(len(system), 3)}
    for mode, value in modes.items():
        travel = np.take_along_axis(system.travel_m, rows[mode][:, None], axis=1)[:, 0]
        out[f"iso_{mode}_{stat}_m"] = value
        out[f"iso_{mode}_{stat}_frac"] = value / travel
        # the kernel's breakpoints (kernel._rhs_core): |δ| and s against breakpoint_frac × travel
        out[f"iso_{mode}_{stat}_over_breakpoint"] = value / (system.breakpoint_frac * travel)
    out[f"iso_z_{stat}_over_d_static"] = iso_axis_peak_m[:, 2] / system.d_static_m
    for a, ax in enumerate(_AXES):
        out[f"corner_{stat}_{ax}_m"] = corner_axis_peak_m[:, a]
    prefix = "expected_" if stat == "expected_peak" else ""
    for w, (wall, a) in enumerate(_WALLS):
        out[f"{prefix}min_clearance_{wall}_in"] = (system.clearance_m[:, w] - corner_axis_peak_m[:, a]) / IN_M
    ratio = bump_peak_m / system.bump_engage_m
    for g, group in enumerate(GROUPS):
        mine = system.bump_group == g
        out[f"bump_{group}_{stat}_over_engage"] = np.where(mine.any(axis=1),
                                                           np.where(mine, ratio, -np.inf).max(axis=1, initial=-np.inf),
                                                           np.nan)
    out["linear_valid"] = _linear_valid(out)
    return out


def _linear_valid(response: dict, peak_margin: float = 1.0) -> np.ndarray:
    """Whether each design's linear answer holds: (n_design,) bool.

    Parameters
    ----------
    response : dict
        The result of :func:`random_response` (expected peaks) or :func:`sine_response`
        (largest steady-state amplitude over the schedule).
    peak_margin : float
        Factor on every peak before the checks (1: the expected peak itself; e.g. 1.2 asks the
        peaks to clear each limit by 20 %).

    Returns
    -------
    ndarray of bool
        True where, with every peak multiplied by ``peak_margin``, all of

        1. x and y: every isolator's |δx|, |δy| < breakpoint_frac × the rated travel of the mode
           that axis loads (the kernel keeps ζ_low below it, Fig 4-5);
        2. compression: every isolator's s = D_static + |δz| < breakpoint_frac × rated
           compression travel;
        3. no tension: every isolator's |δz| < D_static, so s stays > 0 and the bilinear
           tension branch (docs/model.md §3) is never reached;
        4. every bump stop element's |δ| along its face normal < its engage distance (a stop
           exerts no force before it engages, §4).

        Designs without stops pass 4. Corner clearances and rated travel are *not* part of
        it: they are results to judge (``*_frac``, ``*min_clearance_*_in``), not conditions
        of linearity, and are implied by 1–4 whenever engage < clearance.

    Notes
    -----
    A random response's expected peak is the mean of the largest value over the duration; the
    actual largest exceeds it in roughly half of all records, and a rare larger excursion
    engages the high damping or a stop for a moment. ``peak_margin`` > 1 buys confidence.
    The isolator peak is the largest expected peak over the isolators, which reads below the
    expected largest over all of them (by 8 % for stacked Design E, tests/test_frequency.py).

    Examples
    --------
    >>> import numpy as np
    >>> from batsusp.config import load_config
    >>> from batsusp.design import design_from_config
    >>> from batsusp.paths import configs_dir
    >>> e = design_from_config(load_config(configs_dir() / "stacked_E.yaml"))
    >>> f = np.geomspace(5, 200, 300)
    >>> res = [random_response(e, f, psd_lines(f, [5, 200], [level] * 2), 3600.0) for level in (1e-5, 1e-3)]
    >>> [bool(_linear_valid(r)[0]) for r in res], [bool(_linear_valid(r, 1.5)[0]) for r in res]
    ([True, False], [True, False])
    """
    stat = "expected_peak" if "iso_comp_expected_peak_over_breakpoint" in response else "max_amplitude"
    m = float(peak_margin)
    ok = np.ones(np.shape(response[f"iso_comp_{stat}_over_breakpoint"]), dtype=bool)
    for mode in ("shear", "roll"):
        ok &= m * response[f"iso_{mode}_{stat}_over_breakpoint"] < 1.0
    # compression: (D_static + m·|δz|) / (brk·travel) < 1, from the unscaled entries
    comp = response[f"iso_comp_{stat}_over_breakpoint"]
    z_ratio = response[f"iso_z_{stat}_over_d_static"]
    ok &= comp * (1.0 + m * z_ratio) / (1.0 + z_ratio) < 1.0
    ok &= m * z_ratio < 1.0
    for group in GROUPS:
        r = response[f"bump_{group}_{stat}_over_engage"]
        ok &= ~(m * r >= 1.0)  # NaN (no such group) passes
    return ok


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
    :func:`batsusp.inputs.random_from_psd` synthesises records (:func:`batsusp.inputs.psd_at`):
    between breakpoints (f₁, P₁), (f₂, P₂), P(f) = P₁·(f/f₁)^(log(P₂/P₁)/log(f₂/f₁)).

    Examples
    --------
    >>> from batsusp.frequency import psd_lines
    >>> psd_lines([10.0, 20.0, 40.0, 80.0], [10, 40, 80], [[0.01, 0.01, 0], [0.04, 0.04, 0], [0.04, 0.04, 0]]).round(4).tolist()
    [[0.01, 0.01, 0.0], [0.02, 0.02, 0.0], [0.04, 0.04, 0.0], [0.04, 0.04, 0.0]]
    """
    f = np.asarray(freq_hz, dtype=float)
    p = np.asarray(bp_psd_g2_hz, dtype=float)
    p = np.repeat(p[:, None], 3, axis=1) if p.ndim == 1 else p
    if p.ndim != 2 or p.shape[1] != 3:
        raise BatsuspError("bp_psd_g2_hz: (n_bp,) or (n_bp, 3) levels in g²/Hz")
    return np.column_stack([psd_at(f, bp_freq_hz, p[:, a]) if np.any(p[:, a]) else np.zeros_like(f) for a in range(3)])


def _trapezoid_weights(f: np.ndarray) -> np.ndarray:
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


def _point_moments(rows, q0, q2):
    """σ² and m₂ of c·q for rows c (n, p, k, 6) (:func:`_rows`) from Q₀, Q₂ (n, 6, 6): (n, p, k) each."""
    flat = rows.reshape(rows.shape[0], -1, 6)
    return tuple(((flat @ q) * flat).sum(axis=2).reshape(rows.shape[:-1]) for q in (q0, q2))


def _expected_peaks(var, m2, duration_s):
    sigma = np.sqrt(np.maximum(var, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        nu0 = np.where(var > 0, np.sqrt(np.maximum(m2, 0.0) / var), 0.0)
    return sigma, nu0, sigma * _peak_factor(nu0, duration_s)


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
        (NaN without that group); ``linear_valid`` (:func:`_linear_valid`).

    Notes
    -----
    Response PSD of output o: S_o(f) = Σ_a |H_oa(f)|²·S_a(f) (uncorrelated inputs). Spectral
    moments m_k = ∫ f^k S_o(f) df (trapezoid on the lines), RMS σ = √m₀, zero up-crossing
    rate ν₀ = √(m₂/m₀) (Rice [1]_), expected largest |x| over T: σ·:func:`_peak_factor`(ν₀, T)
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
    >>> from batsusp.frequency import random_response, psd_lines
    >>> f = np.geomspace(1, 1000, 600)
    >>> m, k, c = np.diag([1.0] * 6), np.diag([(2 * np.pi * 10) ** 2] * 6), np.diag([2 * 0.05 * 2 * np.pi * 10] * 6)
    >>> res = random_response((m, k, c), f, psd_lines(f, [1, 1000], [[0, 0, 1e-3]] * 2), duration_s=60)
    >>> round(float(res["response_grms_z"][0] / np.sqrt(np.pi / 2 * 10 * 10 * 1e-3)), 2)  # Miles' equation, Q = 10
    1.0
    """
    system = _as_system(designs_or_matrices)
    f = _freqs(freq_hz)
    s_in = np.asarray(input_psd_g2_hz, dtype=float)
    if s_in.shape != (f.size, 3) or np.any(s_in < 0):
        raise BatsuspError(f"input_psd_g2_hz: shape ({f.size}, 3) of levels ≥ 0 g²/Hz at freq_hz, one column per axis")
    if not duration_s > 0:
        raise BatsuspError("duration_s must be > 0")
    n = len(system)
    w0 = _trapezoid_weights(f)
    first, inverse = distinct_systems(system)
    psd_u = np.empty((first.size, f.size, 3))
    q0, q2 = np.empty((first.size, 6, 6)), np.empty((first.size, 6, 6))
    _random_moments(*_matrices(system.take(first)), 2 * np.pi * f, s_in, w0[:, None] * s_in * G_M_S2**2,
                    psd_u, q0, q2)
    m0 = (psd_u.transpose(0, 2, 1) @ w0)[inverse]
    m2 = (psd_u.transpose(0, 2, 1) @ (w0 * f**2))[inverse]
    q0, q2 = q0[inverse], q2[inverse]
    out = {"freq_hz": f, "response_psd_g2_hz": psd_u[inverse]}
    sigma, nu0, peak = _expected_peaks(m0, m2, duration_s)
    in_grms = np.sqrt(s_in.T @ w0)
    for a, ax in enumerate(_AXES):
        out[f"input_grms_{ax}"] = np.full(n, in_grms[a])
        out[f"response_grms_{ax}"] = sigma[:, a]
        out[f"accel_m0_g2_{ax}"] = m0[:, a]
        out[f"accel_m2_g2_hz2_{ax}"] = m2[:, a]
        out[f"accel_nu0_{ax}_hz"] = nu0[:, a]
        out[f"expected_peak_accel_{ax}_g"] = peak[:, a]
    if not system.has_geometry:
        return out
    iso_sigma, _, iso_peak = _expected_peaks(*_point_moments(_rows(system.iso_pos_m, mask=system.iso_mask), q0, q2),
                                             duration_s)
    iso_rms = iso_sigma.max(axis=1, initial=0.0)  # (n, 3) largest RMS per axis (padding is zero)
    sh = system.shear_axis == 0
    rms = {"shear": np.where(sh, iso_rms[:, 0], iso_rms[:, 1]), "roll": np.where(sh, iso_rms[:, 1], iso_rms[:, 0]),
           "comp": iso_rms[:, 2], "tension": iso_rms[:, 2]}  # the same deflections' RMS, no static offset
    for mode, v in rms.items():
        out[f"iso_{mode}_rms_m"] = v
    _, _, corner_peak = _expected_peaks(*_point_moments(_rows(system.corner_pos_m), q0, q2), duration_s)
    _, _, bump_peak = _expected_peaks(*_point_moments(_rows(system.bump_pos_m, axis=system.bump_axis), q0, q2),
                                      duration_s)
    out.update(_limits(system, "expected_peak", iso_peak.max(axis=1, initial=0.0), corner_peak.max(axis=1),
                       bump_peak[:, :, 0]))
    return out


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
        together are driven in phase (as :func:`batsusp.inputs.sine` with ``axis='xz'``); a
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
    >>> from batsusp.frequency import sine_response
    >>> m, k, c = np.diag([1.0] * 6), np.diag([(2 * np.pi * 10) ** 2] * 6), np.diag([2 * 0.05 * 2 * np.pi * 10] * 6)
    >>> res = sine_response((m, k, c), [5.0, 10.0, 40.0], [[0, 0, 0.5]] * 3)
    >>> np.round(res["accel_amplitude_g"][0, :, 2], 3).tolist()
    [0.666, 5.025, 0.036]
    """
    system = _as_system(designs_or_matrices)
    f = _freqs(freq_hz)
    u_g = np.asarray(peak_g, dtype=float)
    if u_g.shape != (f.size, 3):
        raise BatsuspError(f"peak_g: shape ({f.size}, 3) of amplitudes in g at freq_hz, one column per axis")
    n = len(system)
    acc, iso, corner = np.empty((n, f.size, 3)), np.empty((n, f.size, 3)), np.empty((n, f.size, 3))
    bump = np.empty(system.bump_axis.shape)
    _sine_amplitudes(*_matrices(system), 2 * np.pi * f, np.ascontiguousarray(u_g), system.iso_pos_m,
                     system.iso_mask.sum(axis=1), system.corner_pos_m, system.bump_pos_m, system.bump_axis,
                     acc, iso, corner, bump)
    out = {"freq_hz": f, "accel_amplitude_g": acc}
    for a, ax in enumerate(_AXES):
        out[f"max_accel_amplitude_{ax}_g"] = acc[:, :, a].max(axis=1)
    if not system.has_geometry:
        return out
    out["corner_amplitude_m"] = corner
    for mode, v in _mode_values(system, iso).items():
        out[f"iso_{mode}_amplitude_m"] = v
    out.update(_limits(system, "max_amplitude", iso.max(axis=1), corner.max(axis=1), bump))
    return out


# --------------------------------------------------------------------------- a test input's spectrum

#: analysis lines per octave of the frequency method (a 5 % damped mode's half-power band 2ζf
#: spans 14 of them)
_LINES_PER_OCTAVE = 96
#: the 1/3-octave band of the isolation metric (as :func:`batsusp.analysis.isolation_at`)
_ISOLATION_BAND_OCTAVE = 1 / 3


@dataclass
class Spectrum:
    """A vibration input as the frequency method reads it.

    ``kind`` ``random`` (``level`` the tray PSD, g²/Hz) or ``sine`` (``level`` the tray
    amplitude, 0-to-peak g, of a sweep's or dwell's steady state at each line); ``freq_hz``
    (nf,) the analysis lines, ``level`` (nf, 3) per tray axis; ``duration_s`` the exposure per
    axis the expected peaks are taken over (a standard's full test: 12 h for GB 38031 random;
    a generator's record length). ``bp_freq_hz``, ``bp_level`` the breakpoints (for figures).
    """

    kind: str
    freq_hz: np.ndarray
    level: np.ndarray
    duration_s: float
    bp_freq_hz: np.ndarray
    bp_level: np.ndarray


def _analysis_lines(f_lo_hz: float, f_hi_hz: float, extra_hz=()) -> np.ndarray:
    """:data:`_LINES_PER_OCTAVE` geometric lines over [f_lo, f_hi], with ``extra_hz`` (breakpoints) added."""
    n = max(2, int(np.ceil(_LINES_PER_OCTAVE * np.log2(f_hi_hz / f_lo_hz))) + 1)
    f = np.concatenate([np.geomspace(f_lo_hz, f_hi_hz, n), [x for x in extra_hz if f_lo_hz < x < f_hi_hz]])
    return np.unique(f)


def _axis_columns(axis: str) -> list[int]:
    a = axis.lower()
    return [0, 1, 2] if a in ("all", "xyz") else ["xyz".index(c) for c in a]


def input_spectrum(inp) -> Spectrum | None:
    """The spectrum of a vibration input built from one (None for a shock or a record file).

    Reads ``inp.meta``: a named standard (:func:`batsusp.standards.standard_input`: random
    PSD, sine sweep or dwell on its axis, exposure the standard's full test per axis) or a
    generator (``random``: its breakpoints over ``length_s``; ``sine``: one line;
    ``swept_sine``: lines over its band at its amplitude). ``meta['scale']`` multiplies the
    amplitudes (the PSD by its square).

    Examples
    --------
    >>> from batsusp.inputs import load_input
    >>> s = input_spectrum(load_input({"standard": "gb38031-2025-random", "axis": "z", "length_s": 4}))
    >>> s.kind, s.duration_s / 3600, float(s.freq_hz[0]), float(s.freq_hz[-1]), bool((s.level[:, :2] == 0).all())
    ('random', 12.0, 5.0, 200.0, True)
    """
    from .inputs import has_spectrum

    if not has_spectrum(inp):
        return None
    meta = inp.meta
    scale = float(meta.get("scale", 1.0))
    if "standard" in meta:
        from .standards import profile

        prof = profile(meta["standard"], meta.get("mass_kg"), **meta.get("profile_options", {}))
        axis = meta["options"]["axis"]
        cols = _axis_columns(axis)
        if prof.psd is not None:
            p = prof.psd[axis]
            f = _analysis_lines(p.freq_hz[0], p.freq_hz[-1], p.freq_hz)
            out = Spectrum("random", f, np.zeros((f.size, 3)), p.duration_s, p.freq_hz, p.psd_g2_hz * scale**2)
            out.level[:, cols] = (psd_at(f, p.freq_hz, p.psd_g2_hz) * scale**2)[:, None]
            return out
        if prof.sweep is not None:
            sw = prof.sweep
            sc = sw.schedule
            f = _analysis_lines(sw.f_start_hz, sw.f_end_hz, np.concatenate([sc.freq_lo_hz, sc.freq_hi_hz]))
            out = Spectrum("sine", f, np.zeros((f.size, 3)), sw.duration_per_axis_s, f, sc.peak_g(f) * scale)
            out.level[:, cols] = out.bp_level[:, None]
            return out
        if prof.dwell is not None:
            d = prof.dwell
            level = np.zeros((1, 3))
            level[0, cols] = d.peak_g[axis] * scale
            return Spectrum("sine", np.array([d.freq_hz]), level, d.duration_per_axis_s, np.array([d.freq_hz]),
                            level[:, cols[0]])
        return None
    gen = meta.get("generator")
    if not gen:
        return None
    cols = _axis_columns(gen["axis"])
    if gen["type"] == "random":
        fb, pb = np.asarray(gen["freq_hz"], dtype=float), np.asarray(gen["psd_g2_hz"], dtype=float) * scale**2
        f = _analysis_lines(fb[0], fb[-1], fb)
        level = np.zeros((f.size, 3))
        level[:, cols] = psd_at(f, fb, pb)[:, None]
        return Spectrum("random", f, level, float(gen["length_s"]), fb, pb)
    if gen["type"] in ("sine", "swept_sine"):
        f = (np.array([float(gen["freq_hz"])]) if gen["type"] == "sine"
             else _analysis_lines(float(gen["f_start_hz"]), float(gen["f_end_hz"])))
        level = np.zeros((f.size, 3))
        level[:, cols] = abs(float(gen["amplitude_g"])) * scale
        return Spectrum("sine", f, level, float(gen["length_s"]), f, level[:, cols[0]])
    return None


def record_statistics(accel_g, sample_rate_hz: float, duration_s: float) -> dict:
    """RMS, ν₀ and expected peak of a recorded response, per axis (the time method's numbers).

    Parameters
    ----------
    accel_g : (n, 3) array_like
        The battery acceleration history, g.
    sample_rate_hz : float
    duration_s : float
        Exposure to extrapolate the expected peak to (the standard's full test).

    Returns
    -------
    dict
        ``response_grms_g`` (3,) the record's RMS about its mean; ``nu0_hz`` (3,) from the RMS
        of the first difference (ν₀ = σ_ẋ/(2πσ), Rice); ``expected_peak_accel_g`` (3,)
        σ·:func:`_peak_factor`(ν₀, ``duration_s``).
    """
    x = np.asarray(accel_g, dtype=float)
    x = x - x.mean(axis=0)
    sigma = np.sqrt((x**2).mean(axis=0))
    rate = np.sqrt((np.diff(x, axis=0) ** 2).mean(axis=0)) * sample_rate_hz
    with np.errstate(divide="ignore", invalid="ignore"):
        nu0 = np.where(sigma > 0, rate / (2 * np.pi * sigma), 0.0)
    return {"response_grms_g": sigma, "nu0_hz": nu0, "expected_peak_accel_g": sigma * _peak_factor(nu0, duration_s)}


def _band_ratio_db(f, s_out, s_in, at_hz: float):
    """10·log10 of ∫S_out / ∫S_in over the 1/3-octave band around ``at_hz`` (trapezoid on the lines).

    ``s_out`` (n, nf, 3), ``s_in`` (nf, 3): (n, 3) dB; NaN where the input has no power there.
    For a single line (a dwell) its own ratio, if it lies in the band.
    """
    lo, hi = at_hz * 2 ** (-_ISOLATION_BAND_OCTAVE / 2), at_hz * 2 ** (_ISOLATION_BAND_OCTAVE / 2)
    band = (f >= lo) & (f <= hi)
    if not band.any():
        return np.full((s_out.shape[0], 3), np.nan)
    w = _trapezoid_weights(f[band]) if band.sum() > 1 else np.ones(1)
    p_in = s_in[band].T @ w
    p_out = s_out[:, band, :].transpose(0, 2, 1) @ w
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(p_in > 0, 10 * np.log10(p_out / np.where(p_in > 0, p_in, 1.0)), np.nan)


def verdicts(designs, inp, spectrum: Spectrum | None = None, isolation_hz: float = 35.0,
             system: LinearSystem | None = None) -> list[dict]:
    """The frequency method's verdict on each design under one vibration input.

    Parameters
    ----------
    designs : sequence of Design
    inp : batsusp.inputs.TrayInput
        A vibration input with a spectrum (:func:`input_spectrum`).
    spectrum : Spectrum, optional
        Its spectrum (default :func:`input_spectrum`).
    isolation_hz : float
        Where the ``isolation_db`` column is taken (the sweep's 35 Hz).
    system : LinearSystem, optional
        ``linear_system(designs)`` when the caller has it (a sweep chunk under several inputs).

    Returns
    -------
    list of dict, one per design, with
        ``verdict`` (:func:`batsusp.feasibility.verdict` of the expected peaks, random, or the
        largest steady-state amplitudes, sine, with the design's requirements); ``method``
        ``'frequency'``; ``linear_valid`` (:func:`_linear_valid`); per axis (3,) arrays
        ``peak_accel_g`` (the expected peak or the largest amplitude), ``expected_peak_accel_g``,
        ``response_grms_g`` (NaN for a sine), ``isolation_db`` at ``isolation_hz``.

    Notes
    -----
    The expected peaks enter the verdict as symmetric extremes: an isolator's ±peak along x
    and y, s = D_static ± peak in z, a corner's ±peak along each axis; stops stay unengaged,
    so silicone strain is 0. Where :func:`_linear_valid` is false the linear answer does not
    hold and the verdict says so as a reason ("frequency method: not linear …"); method
    ``auto`` runs the time domain for exactly those designs instead.

    Examples
    --------
    Stacked Design E under a flat 0.24 grms random input on z: linear, and statically
    infeasible (its Y stack does not fit the wall with the engage gap):

    >>> from batsusp import design_from_config, load_config, load_input
    >>> e = design_from_config(load_config("stacked_E"))
    >>> inp = load_input({"type": "random", "axis": "z", "freq_hz": [5, 200], "psd_g2_hz": [3e-4, 3e-4], "length_s": 1})
    >>> (r,) = verdicts([e], inp)
    >>> r["method"], r["linear_valid"], round(float(r["response_grms_g"][2]), 2), r["verdict"]["feasible"]
    ('frequency', True, 0.24, False)
    """
    from .feasibility import verdict
    from .requirements import Response

    designs = list(designs)
    spectrum = spectrum or input_spectrum(inp)
    if spectrum is None:
        raise BatsuspError(f"input {inp.name}: the frequency method needs a vibration input given by its spectrum")
    sets = {stiffness_set_for(d, "vibration") for d in designs}
    if len(sets) > 1 and system is None:  # a config's stiffness: shock on some designs: one batch per set, in order
        by = {st: [i for i, d in enumerate(designs) if stiffness_set_for(d, "vibration") == st] for st in sets}
        parts = {st: verdicts([designs[i] for i in idx], inp, spectrum, isolation_hz) for st, idx in by.items()}
        out = [None] * len(designs)
        for st, idx in by.items():
            for i, r in zip(idx, parts[st]):
                out[i] = r
        return out
    system = system if system is not None else linear_system(designs, sets.pop())
    if spectrum.kind == "random":
        res = random_response(system, spectrum.freq_hz, spectrum.level, spectrum.duration_s)
        stat, s_out, s_in = "expected_peak", res["response_psd_g2_hz"], spectrum.level
        peak = np.column_stack([res[f"expected_peak_accel_{a}_g"] for a in _AXES])
        grms = np.column_stack([res[f"response_grms_{a}"] for a in _AXES])
    else:
        res = sine_response(system, spectrum.freq_hz, spectrum.level)
        stat, s_out, s_in = "max_amplitude", res["accel_amplitude_g"] ** 2, spectrum.level**2
        peak = np.column_stack([res[f"max_accel_amplitude_{a}_g"] for a in _AXES])
        grms = np.full_like(peak, np.nan)
    iso_db = _band_ratio_db(spectrum.freq_hz, s_out, s_in, isolation_hz)
    at_hz = {d.requirements.isolation_hz for d in designs if d.requirements is not None} - {isolation_hz}
    req_db = {f: _band_ratio_db(spectrum.freq_hz, s_out, s_in, f) for f in at_hz}
    req_db[isolation_hz] = iso_db
    sh = system.shear_axis == 0
    ax_x = np.where(sh, res[f"iso_shear_{stat}_m"], res[f"iso_roll_{stat}_m"])
    ax_y = np.where(sh, res[f"iso_roll_{stat}_m"], res[f"iso_shear_{stat}_m"])
    comp = res[f"iso_comp_{stat}_m"]
    tens = res[f"iso_tension_{stat}_m"]
    corner = np.column_stack([res[f"corner_{stat}_{a}_m"] for a in _AXES])
    valid = res["linear_valid"]
    out = []
    for i, d in enumerate(designs):
        strain = {g: (None if b.is_linear else 0.0) for g, b in d.bumps.items()}
        cx, cy, cz = corner[i]
        r = req_db[d.requirements.isolation_hz][i] if d.requirements is not None else iso_db[i]
        response = Response("vibration", random=spectrum.kind == "random", peak_accel_g=peak[i], isolation_db=r,
                            response_grms_g=grms[i])
        v = verdict(d, (ax_x[i], ax_y[i], comp[i], tens[i]), (cx, -cx, cy, -cy, cz, -cz), strain, response=response)
        if not valid[i]:
            v["reasons"].append("frequency method: not linear (an expected peak passes the damping breakpoint or a "
                                "stop's engage distance, or puts an isolator in tension); use method: auto or time")
            v["feasible"] = False
        out.append({"verdict": v, "method": "frequency", "linear_valid": bool(valid[i]), "peak_accel_g": peak[i],
                    "expected_peak_accel_g": peak[i], "response_grms_g": grms[i], "isolation_db": iso_db[i]})
    return out
