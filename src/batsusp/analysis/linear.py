"""The linearised model in the frequency domain: its 6×6 system, FRFs, and what a response says of the limits.

A UN 38.3 T.3 sine sweep runs 3 h per axis and a GB 38031 random test 12 h per axis: stepping
them in time for every design of a sweep is out of reach. Below the damping breakpoint, in
compression and off the bump stops, the model is linear (docs/model.md §3–4), and a test's
response follows from the frequency response of the 6×6 system of
:func:`batsusp.analysis.signals.linear_matrices_batch` (vibration stiffness set k_v, the low damping
ratio of Fig 4-5):

    (K − ω²M + iωC) · H_q(ω) = −M·E,     E = [I₃; 0]  (tray acceleration on the translations)

H_q (m per m/s²) maps tray acceleration (3 axes) to the generalised displacement
q = [Dx, Dy, Dz, φ, θ, ψ] relative to the tray. From it:

* battery absolute acceleration, body axes (equal to tray axes to first order):
  H_a = −ω²·H_q[:3] + I₃ (g per g);
* deflection of a body point r along tray x, y, z: H_r = T(r)·H_q, T(r) = [I, −[r]×]
  (:func:`batsusp.analysis.signals.point_maps`), for the isolators, the 8 corners and the stop elements.

Every function takes plain arrays (or designs) and returns a dict of numpy arrays whose keys
carry their units; the per-design ones are (n_design,) and go straight into a DataFrame::

    pd.DataFrame({k: v for k, v in res.items() if np.ndim(v) == 1})

Designs are batched: all designs × frequencies are solved in one compiled loop, threaded over
designs (:func:`solve6`: Gaussian elimination with partial pivoting on each 6×6 complex
system, in real arithmetic), and reduced as they are solved, so memory stays O(n·nf):
:func:`batsusp.analysis.random_vibration.random_response` keeps the 6×6 spectral moment matrices of q (any number of points then
costs two quadratic forms each) and solves each distinct linear system once (designs that differ
only in their stops share one); :func:`batsusp.analysis.sine.sine_response` keeps the running maxima over points.
:func:`frf` returns the full complex FRFs, for inspection of a modest batch.

Whether the linear answer holds is :func:`linear_valid`'s question; it says so per design.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
from numba import njit, prange

from ..core.errors import BatsuspError
from ..core.units import IN_M
from ..model import geometry, kernel
from ..model.design import Design, compile_designs
from ..model.geometry import GROUPS
from . import signals as analysis

AXES = ("x", "y", "z")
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
    :data:`batsusp.model.geometry.GROUPS`, −1 for padding); ``shear_axis`` (n,) the tray axis the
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


def _compiled_parts(designs: list, stiffness_set: str):
    """The compiled parts :func:`linear_system` reads, each compiled once: per distinct context
    (isolator, points, mass, box, travel factors, clearances, damping) its body and isolator
    records and points, and per distinct stop group of a context its elements. Parts equal by
    value count as one (designs built one by one, ``Space.design``, share no objects but most
    values); :func:`batsusp.model.design.compile_designs` compiles one representative design
    per context (its stops dropped) and per group (that group alone), so every number is its.

    Returns
    -------
    (context_of, blocks_of, contexts, blocks)
        Per design its context's index and its groups' block indices in its groups' order;
        the contexts' and the blocks' DesignArrays.
    """
    reps: dict = {}  # value key -> the part that stands for it
    seen: dict = {}  # id(part) -> its representative (every design lives through this call)

    def rep(part, key):
        got = seen.get(id(part))
        if got is None:
            got = seen[id(part)] = reps.setdefault(key(part), part)
        return got

    contexts: dict = {}
    blocks: dict = {}
    context_reps, block_reps, context_of, blocks_of = [], [], [], []
    for d in designs:
        scalars = (d.assembly, tuple(d.iso_points), d.mass_kg, tuple(d.size_m))
        own = (id(d.isolator), id(d.travel_scale), id(d.clearance_m), id(d.damping), *scalars)
        c = contexts.get(own)  # the design's own objects seen before (a chunk's designs share them)
        if c is None:
            iso = rep(d.isolator, lambda i: ("isolator", i.part, i.analogue, tuple(sorted(i.values.items())),
                                             tuple(sorted(i.sources.items()))))
            clear = rep(d.clearance_m, lambda m: ("clearance", tuple(sorted(m.items()))))
            damping = rep(d.damping, lambda m: ("damping", m.zeta_low, m.zeta_high, m.breakpoint_frac, m.extra_zeta,
                                                m.constant_zeta))
            scale = (None if d.travel_scale is None
                     else rep(d.travel_scale, lambda t: ("travel", tuple(sorted(t.items())))))
            key = ("value", id(iso), id(scale), id(clear), id(damping), *scalars)
            c = contexts.get(key)
            if c is None:
                c = contexts[key] = len(context_reps)
                r = copy.copy(d)
                r.isolator, r.clearance_m, r.damping, r.travel_scale, r.bumps = iso, clear, damping, scale, {}
                context_reps.append(r)
            contexts[own] = c
        context_of.append(c)
        mine = []
        for g, b in d.bumps.items():
            j = blocks.get((c, g, id(b)))
            if j is None:
                shared = rep(b, lambda b, g=g: ("group", g, id(b.material), tuple(b.points), b.engage_frac, b.sheets,
                                                b.sheet_thickness_m, b.area_m2, b.stiffness_n_m, b.zeta))
                j = blocks.get((c, g, id(shared)))
                if j is None:
                    j = blocks[(c, g, id(shared))] = len(block_reps)
                    r = copy.copy(context_reps[c])
                    r.bumps = {g: shared}
                    block_reps.append(r)
                blocks[(c, g, id(b))] = j
            mine.append(j)
        blocks_of.append(mine)
    compiled = compile_designs(context_reps + block_reps, stiffness_set)
    return context_of, blocks_of, compiled[:len(context_reps)], compiled[len(context_reps):]


def linear_system(designs, stiffness_set: str = "vibration") -> LinearSystem:
    """Stack designs' linearised matrices, isolator, corner and stop points, and limits.

    Parameters
    ----------
    designs : Design or sequence of Design
        Bump stops add no force in the linear regime; their element points and engage
        distances are kept for :func:`linear_valid`.
    stiffness_set : {'vibration', 'shock'}
        Isolator stiffness set (k_v for vibration tests, docs/model.md §3).

    Returns
    -------
    LinearSystem
        Designs with fewer isolators or stop elements than the most in the batch are padded
        (``iso_mask`` False, ``bump_group`` −1, engage ∞).

    Notes
    -----
    M, K, C are :func:`batsusp.analysis.signals.linear_matrices_batch` of the compiled designs (the
    numbers the kernel integrates: k and c_low per axis, Eq 4-6, Fig 4-5), so the frequency
    domain and the time domain describe one model.

    Examples
    --------
    >>> from batsusp.model.config import load_config
    >>> from batsusp.model.design import design_from_config
    >>> from batsusp.core.paths import configs_dir
    >>> e = design_from_config(load_config(configs_dir() / "stacked_E.yaml"))
    >>> system = linear_system([e, e])
    >>> system.stiffness.shape, system.iso_pos_m.shape, round(float(system.d_static_m[0]) * 1e3, 3)
    ((2, 6, 6), (2, 10, 3), 1.622)
    """
    designs = [designs] if isinstance(designs, Design) else list(designs)
    if not designs:
        raise BatsuspError("linear_system: no designs")
    context_of, blocks_of, contexts, blocks = _compiled_parts(designs, stiffness_set)
    iso_pos, mask = (a[context_of] for a in _stacked([a.iso_pos_m for a in contexts], [[c] for c in range(len(contexts))],
                                                     0.0, float, (3,)))
    iso = np.array([a.isolators for a in contexts], dtype=kernel.ISOLATOR)
    body = np.array([a.body for a in contexts], dtype=kernel.BODY)
    per_mode = {q: np.column_stack([iso[f"{q}_{m}_{unit}"] for m in kernel.ISO_MODES])
                for q, unit in (("k", "n_m"), ("c_low", "n_s_m"), ("travel", "m"))}  # (contexts, 4) per quantity
    inertia = np.column_stack([body["jx_kg_m2"], body["jy_kg_m2"], body["jz_kg_m2"]])
    # M, K, C depend on the body and isolator records and points alone: once per context
    first = [context_of.index(c) for c in range(len(contexts))]
    mass, stiff, damp = (m[context_of] for m in analysis.linear_matrices_batch(
        [a.body["mass_kg"] for a in contexts], inertia, iso_pos[first], per_mode["k"][:, :3],
        per_mode["c_low"][:, :3], mask[first]))
    bumps, present = _stacked([a.bumps for a in blocks], blocks_of, None, kernel.BUMP)
    bumps["engage_m"][~present] = np.inf
    group, _ = _stacked([np.full(len(a.bumps), _GROUP_INDEX[g], dtype=np.int64) for a in blocks for g in a.group_rows],
                        blocks_of, -1, np.int64)
    return LinearSystem(
        mass, stiff, damp, iso_pos, mask,
        _per_part([d.size_m for d in designs], lambda size: geometry.corners(size), tuple),
        per_mode["travel"][context_of],
        body["d_static_m"][context_of],
        body["breakpoint_frac"][context_of],
        _per_part([d.clearance_m for d in designs], lambda cl: np.array([cl[w] for w, _ in _WALLS]), id),
        np.stack([bumps["x_m"], bumps["y_m"], bumps["z_m"]], axis=-1),
        bumps["axis"].astype(np.int64),
        bumps["engage_m"].astype(float),
        group,
        np.array([0 if d.axis_mode(0) == "shear" else 1 for d in designs], dtype=np.int64))


def _stacked(blocks: list, blocks_of: list, fill, dtype, tail=()):
    """(n, most, *tail) array of ``dtype`` whose row i is the concatenation of ``blocks[j]``
    (each (k_j, *tail)) for j in ``blocks_of[i]``, padded with ``fill`` (None: zeros), and the
    (n, most) mask of real entries: the blocks' bytes in one copy, then scattered."""
    raw = [np.ascontiguousarray(b, dtype=dtype).view(np.uint8).reshape(-1) for b in blocks]
    sizes = [len(b) for b in blocks]
    counts = np.array([sum(map(sizes.__getitem__, mine)) for mine in blocks_of], dtype=np.int64)
    most = int(counts.max(initial=0))
    shape = (len(blocks_of), most, *tail)
    out = np.zeros(shape, dtype=dtype) if fill is None else np.full(shape, fill, dtype=dtype)
    mask = np.arange(most) < counts[:, None]
    if most:  # entry by entry as bytes (a structured dtype's assignment goes field by field)
        entry = out.view(np.uint8).reshape(len(blocks_of), most, -1)
        entry[mask] = np.concatenate([raw[j] for mine in blocks_of for j in mine]).reshape(-1, entry.shape[2])
    return out, mask


_GROUP_INDEX = {g: i for i, g in enumerate(GROUPS)}


def _per_part(parts: list, make, key) -> np.ndarray:
    """``np.stack([make(p) for p in parts])`` with ``make`` called once per ``key(p)``."""
    memo: dict = {}
    index = []
    for p in parts:
        k = key(p)
        if k not in memo:
            memo[k] = (len(memo), make(p))
        index.append(memo[k][0])
    return np.stack([m for _, m in memo.values()])[index]


def as_system(designs_or_matrices) -> LinearSystem:
    x = designs_or_matrices
    if isinstance(x, LinearSystem):
        return x
    if isinstance(x, tuple) and len(x) == 3 and not isinstance(x[0], Design):
        return LinearSystem.from_matrices(*x)
    return linear_system(x)


# --------------------------------------------------------------------------- the FRF

@njit(cache=True, inline="always", fastmath=kernel.FAST)
def solve6(m, k, c, w, zr, zi, xr, xi, inv_r, inv_i):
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
def scratch():
    return (np.empty((6, 6)), np.empty((6, 6)), np.empty((6, 3)), np.empty((6, 3)), np.empty(6), np.empty(6))


@njit(cache=True, parallel=True, nogil=True, fastmath=kernel.FAST)
def _solve_frf(mass, stiff, damp, omega, out_re, out_im):
    """H_q of every design d at every ω = omega[f] into ``out_re + i·out_im`` (n, nf, 6, 3)."""
    for d in prange(mass.shape[0]):
        zr, zi, xr, xi, inv_r, inv_i = scratch()
        for f in range(omega.shape[0]):
            solve6(mass[d], stiff[d], damp[d], omega[f], zr, zi, xr, xi, inv_r, inv_i)
            out_re[d, f] = xr
            out_im[d, f] = xi


def as_freqs(freq_hz) -> np.ndarray:
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    if f.ndim != 1 or f.size < 1 or np.any(f < 0) or np.any(np.diff(f) <= 0):
        raise BatsuspError("freq_hz: a 1-D increasing array of frequencies ≥ 0 Hz")
    return f


def _generalised_frf(system: LinearSystem, f: np.ndarray) -> np.ndarray:
    re = np.empty((len(system), f.size, 6, 3))
    im = np.empty_like(re)
    _solve_frf(*matrices(system), 2 * np.pi * f, re, im)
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
        The index of the first design with each distinct (M, K, C), in the order they first appear.
    inverse : ndarray of int
        Per design, which of ``first`` it shares.
    """
    # the rows' bytes (+ 0.0: −0 and 0 alike) as dict keys: np.unique(axis=0) sorts the rows as
    # structured records, ~5× the time for a chunk's 256 designs
    key = np.concatenate([a.reshape(len(system), -1) for a in matrices(system)], axis=1) + 0.0
    seen: dict = {}
    first, inverse = [], []
    for i, row in enumerate(key):
        j = seen.setdefault(row.tobytes(), len(first))
        if j == len(first):
            first.append(i)
        inverse.append(j)
    return np.array(first, dtype=np.int64), np.array(inverse, dtype=np.int64)


def matrices(system: LinearSystem):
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
        :mod:`batsusp.model.geometry`). The last two only for designs.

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
    >>> from batsusp.analysis.linear import frf
    >>> import numpy as np
    >>> m, k, c = np.diag([1.0] * 6), np.diag([(2 * np.pi * 10) ** 2] * 6), np.diag([2 * 0.05 * 2 * np.pi * 10] * 6)
    >>> h = frf((m, k, c), [10.0])["accel_g_per_g"]
    >>> round(float(abs(h[0, 0, 2, 2])), 3)  # 1/(2ζ) at resonance, with the damper's share: √(1 + (2ζ)⁻²)
    10.05
    """
    system = as_system(designs_or_matrices)
    f = as_freqs(freq_hz)
    hq = _generalised_frf(system, f)
    out = {"freq_hz": f, "q_m_per_m_s2": hq, "accel_g_per_g": _accel_frf(hq, f)}
    if system.has_geometry:
        t_iso = analysis.point_maps(system.iso_pos_m) * system.iso_mask[..., None, None]
        out["iso_m_per_m_s2"] = np.einsum("npak,nfkb->nfpab", t_iso, hq)
        out["corner_m_per_m_s2"] = np.einsum("npak,nfkb->nfpab", analysis.point_maps(system.corner_pos_m), hq)
    return out


def mode_values(system: LinearSystem, axis_peak_m: np.ndarray) -> dict:
    """Per isolator mode, the deflection the time-domain travel check compares (simulation.summarize):
    |δx|, |δy| on their mapped modes, s = D_static + |δz| for compression, −s for tension.

    ``axis_peak_m`` (n, …, 3): largest peak |δ| over the isolators per tray axis.
    """
    ds = system.d_static_m.reshape((-1,) + (1,) * (axis_peak_m.ndim - 2))
    sh = system.shear_axis.reshape(ds.shape) == 0
    x, y, z = axis_peak_m[..., 0], axis_peak_m[..., 1], axis_peak_m[..., 2]
    return {"shear": np.where(sh, x, y), "roll": np.where(sh, y, x), "comp": ds + z, "tension": np.maximum(z - ds, 0.0)}


def limits(system: LinearSystem, stat: str, iso_axis_peak_m, corner_axis_peak_m, bump_peak_m) -> dict:
    """Travel, breakpoint, compression, clearance and stop checks of per-design peaks.

    ``iso_axis_peak_m``, ``corner_axis_peak_m`` (n, 3): largest over isolators / corners of the
    peak |δ| per tray axis; ``bump_peak_m`` (n, b): each stop element's peak |δ| along its axis.
    """
    out = {}
    modes = mode_values(system, iso_axis_peak_m)
    rows = {"shear": np.where(system.shear_axis == 0, 0, 1), "roll": np.where(system.shear_axis == 0, 1, 0),
            "comp": np.full(len(system), 2), "tension": np.full(len(system), 3)}
    for mode, value in modes.items():
        travel = np.take_along_axis(system.travel_m, rows[mode][:, None], axis=1)[:, 0]
        out[f"iso_{mode}_{stat}_m"] = value
        out[f"iso_{mode}_{stat}_frac"] = value / travel
        # the kernel's breakpoints (kernel._rhs_core): |δ| and s against breakpoint_frac × travel
        out[f"iso_{mode}_{stat}_over_breakpoint"] = value / (system.breakpoint_frac * travel)
    out[f"iso_z_{stat}_over_d_static"] = iso_axis_peak_m[:, 2] / system.d_static_m
    for a, ax in enumerate(AXES):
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
    out["linear_valid"] = linear_valid(out)
    return out


def linear_valid(response: dict, peak_margin: float = 1.0) -> np.ndarray:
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
    >>> from batsusp.model.config import load_config
    >>> from batsusp.model.design import design_from_config
    >>> from batsusp.core.paths import configs_dir
    >>> from batsusp.analysis.random_vibration import psd_lines, random_response
    >>> e = design_from_config(load_config(configs_dir() / "stacked_E.yaml"))
    >>> f = np.geomspace(5, 200, 300)
    >>> res = [random_response(e, f, psd_lines(f, [5, 200], [level] * 2), 3600.0) for level in (1e-5, 1e-3)]
    >>> [bool(linear_valid(r)[0]) for r in res], [bool(linear_valid(r, 1.5)[0]) for r in res]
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
