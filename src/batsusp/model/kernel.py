"""The numba kernels: the 6-DOF right-hand side and the fixed-step RK4 integrator.

Knows nothing of YAML, catalogues or pandas: it takes the named bundles built by
:func:`batsusp.model.design.compile_design` (one design) or :class:`Designs` (a padded batch) and
fills arrays. Every bundle is a NumPy structured dtype (below), so its fields are read by name,
``body.mass_kg``, in compiled code and in Python alike (``arrays.bumps["engage_m"]`` is a column):

:data:`BODY`
    the battery as a rigid body, one record per design.
:data:`ISOLATOR`
    the isolators' properties by named mode (``x, y, comp, tension``: :data:`ISO_MODES`),
    one record per design; their attachment points are an (n_iso, 3) float array, body frame.
:data:`BUMP`
    one record per bump stop element (its point, face normal, engage distance, force law).
:data:`PROBE`
    one record per watched body point (vibration reuse, :mod:`batsusp.sweep.vibration`).
:data:`METRICS`
    what :func:`sweep_batch` folds per design (peaks, travels, corners, contacts, divergence).

Why structured dtypes and not NamedTuples of arrays: a record array is one array, and a record
is a pointer into it, so the RK4 loop reads ``bump.engage_m`` at a fixed offset with no
reference counting; NamedTuples of per-field arrays (tried, branch ``bundles``) made each
stage extract and reference-count a dozen arrays and the kernel 11–25 % slower
(docs/model.md §13.1). :class:`Designs` and :class:`Outputs` (NamedTuples of those arrays) group
the batch at :func:`sweep_batch`'s boundary, where they are unpacked once per design.

State ``x = [Dx, Dy, Dz, φ, θ, ψ, Ḋx, Ḋy, Ḋz, p, q, r]`` (docs/model.md §1). SI units throughout.
"""

from __future__ import annotations

import os
from collections import namedtuple
from typing import NamedTuple

import numpy as np
from numba import njit, prange

#: let LLVM fuse multiply-adds (and nothing else): the same code runs simulate and the sweep,
#: so both give the same numbers; results move by rounding only (~1e-16 relative per operation).
#: Every compiled function here that is not inlined states it: numba gives a function that states
#: no ``fastmath`` its first caller's, and caches that one compile, so a callee first compiled
#: from Python and one first compiled by the kernel would round differently (tests/test_kernel_flags.py)
FAST = {"contract"}


def _record(fields) -> np.dtype:
    """An aligned structured dtype; a bare name is a float64 field."""
    return np.dtype([(f, "f8") if isinstance(f, str) else f for f in fields], align=True)


#: the battery as a rigid body (one record per design)
BODY = _record([
    "mass_kg", "jx_kg_m2", "jy_kg_m2", "jz_kg_m2",  # mass and principal inertias (Eq 5-44..5-46)
    "d_static_m",  # static deflection of the isolators under the battery's weight (Eq 5-27)
    "breakpoint_frac",  # |δ| / rated travel where the damping turns high (Fig 4-5)
    "diverge_m",  # the runaway bound of _state_ok: a displacement far beyond any physical one
    "half_x_m", "half_y_m", "half_z_m",  # the battery box's half lengths: its corners are at (±, ±, ±)
])

#: the isolator modes, by the tray direction that loads them (the catalogue's shear or roll mode
#: per lateral axis is the design's choice, docs/model.md §3)
ISO_MODES = ("x", "y", "comp", "tension")

#: the isolators' properties per mode: stiffness, damping below and above the breakpoint, rated
#: travel (Eq 4-6, Fig 4-5); field ``k_x_n_m`` is the x mode's stiffness, and so on
ISOLATOR = _record([f"{q}_{mode}_{unit}" for q, unit in (("k", "n_m"), ("c_low", "n_s_m"), ("c_high", "n_s_m"),
                                                         ("travel", "m")) for mode in ISO_MODES])

def iso_mode(isolators, mode: str) -> tuple:
    """``(k_n_m, c_low_n_s_m, c_high_n_s_m, travel_m)`` of mode ``mode`` (:data:`ISO_MODES`) of an
    :data:`ISOLATOR` record, or columns of an array of them (Python side)."""
    return tuple(isolators[f"{q}_{mode}_{unit}"] for q, unit in (("k", "n_m"), ("c_low", "n_s_m"),
                                                                 ("c_high", "n_s_m"), ("travel", "m")))


#: one bump stop element: its point (body frame), the tray axis and sign of its face's outward
#: normal, the deflection along it where it starts to push, and its force law
#: ``a1·e + a2·e² + a3·e³ + c·ė`` at penetration e (silicone Eq 4-7 rewritten in metres; a linear
#: stop has a1 = k); stack thickness 0 marks a linear stop
BUMP = _record(["x_m", "y_m", "z_m", ("axis", "i8"), "sigma", "engage_m", "a1_n_m", "a2_n_m2", "a3_n_m3",
                "c_n_s_m", "thickness_m"])

#: a body point watched along one tray axis and sign (the largest sigma·δ_axis it reaches)
PROBE = _record(["x_m", "y_m", "z_m", ("axis", "i8"), "sigma"])

#: what :func:`_run_design` folds per design: peak body accelerations (g, body axes), the largest
#: isolator travels (|δx|, |δy|, compression s, tension −s over every isolator and sample), the
#: extreme corner deflections per tray axis, the samples with a stop touching, the sample at
#: which the state diverged (−1: never) and whether a stop was touched at any RK4 stage
METRICS = _record(["peak_x_g", "peak_y_g", "peak_z_g", "iso_x_m", "iso_y_m", "iso_comp_m", "iso_tension_m",
                   "corner_x_max_m", "corner_x_min_m", "corner_y_max_m", "corner_y_min_m",
                   "corner_z_max_m", "corner_z_min_m", ("contact_samples", "i8"), ("diverged_at", "i8"),
                   ("stop_touched", "b1")])

#: what a run carries from one block of its input to the next (:func:`sweep_batch` with
#: ``first``/``last``): the SRS queue's length, the samples done, the open window's samples,
#: the windows closed, and whether the run has ended (diverged)
CARRY = _record([("srs_queued", "i8"), ("samples_done", "i8"), ("window_filled", "i8"), ("windows_closed", "i8"),
                 ("ended", "b1")])

#: what one :func:`sweep_batch` call integrates of a design's run: the samples ``u[lo:hi]`` of the
#: call's input (one more than it has when ``last`` is false: the next block's first), whether they
#: start (``first``) and end (``last``) its input, and the first of its windows this block closes
#: (its row in the call's ``win_*`` outputs); with it the designs of one call may stand at different
#: samples of one record (:func:`batsusp.sweep.batch.run_batch` interleaving a few long runs)
BLOCK = _record([("lo", "i8"), ("hi", "i8"), ("first", "b1"), ("last", "b1"), ("win_lo", "i8")])

#: what :func:`design_aux` derives once per design from the isolator points: their count, sums
#: and second moments, the box around them, and the body's inverse mass and inertias (a divide
#: costs ~10 multiplies)
_ISO_SUMS = _record(["n", "sx", "sy", "sz", "sxx", "sxy", "sxz", "syy", "syz", "szz",
                    "centre_x_m", "centre_y_m", "centre_z_m", "half_x_m", "half_y_m", "half_z_m",
                    "inv_m", "inv_jx", "inv_jy", "inv_jz"])

#: one face's run of bump elements (``start:stop`` of the design's :data:`BUMP` array, one
#: axis and sign), its smallest engage distance and the box around its points
_FACE = _record([("start", "i8"), ("stop", "i8"), ("axis", "i8"), "sigma", "engage_m",
                "centre_x_m", "centre_y_m", "centre_z_m", "half_x_m", "half_y_m", "half_z_m"])


#: the same fields as :data:`BODY`, :data:`ISOLATOR` and :data:`_ISO_SUMS`, as values: the
#: integration loop reads a design's constants from these, which the compiler keeps in
#: registers, where a record field must be re-read from memory after every store the loop makes
#: to any array (it cannot prove the store leaves the record alone)
_BodyValues = namedtuple("_BodyValues", BODY.names)
_IsolatorValues = namedtuple("_IsolatorValues", ISOLATOR.names)
_SumsValues = namedtuple("_SumsValues", _ISO_SUMS.names)


@njit(cache=True, inline="always")
def _values(body, iso, sums):
    """A design's :data:`BODY`, :data:`ISOLATOR` and :data:`_ISO_SUMS` records as the value
    tuples above (fields listed by hand: numba builds a namedtuple only from its arguments)."""
    b = _BodyValues(body.mass_kg, body.jx_kg_m2, body.jy_kg_m2, body.jz_kg_m2, body.d_static_m,
                   body.breakpoint_frac, body.diverge_m, body.half_x_m, body.half_y_m, body.half_z_m)
    i = _IsolatorValues(iso.k_x_n_m, iso.k_y_n_m, iso.k_comp_n_m, iso.k_tension_n_m, iso.c_low_x_n_s_m,
                       iso.c_low_y_n_s_m, iso.c_low_comp_n_s_m, iso.c_low_tension_n_s_m, iso.c_high_x_n_s_m,
                       iso.c_high_y_n_s_m, iso.c_high_comp_n_s_m, iso.c_high_tension_n_s_m, iso.travel_x_m,
                       iso.travel_y_m, iso.travel_comp_m, iso.travel_tension_m)
    s = _SumsValues(sums.n, sums.sx, sums.sy, sums.sz, sums.sxx, sums.sxy, sums.sxz, sums.syy, sums.syz,
                    sums.szz, sums.centre_x_m, sums.centre_y_m, sums.centre_z_m, sums.half_x_m, sums.half_y_m,
                    sums.half_z_m, sums.inv_m, sums.inv_jx, sums.inv_jy, sums.inv_jz)
    return b, i, s


class Designs(NamedTuple):
    """A batch of designs padded to common lengths, first axis the design (:func:`sweep_batch`).

    Design d uses the first ``n_iso[d]`` rows of ``iso_pos_m[d]``, ``n_bump[d]`` of
    ``bumps[d]`` and ``n_probe[d]`` of ``probes[d]``.
    """

    substeps: np.ndarray  # (n,) int64: RK4 steps per input sample (batsusp.model.steps)
    x0: np.ndarray  # (n, 12) initial states
    body: np.ndarray  # (n,) BODY
    isolators: np.ndarray  # (n,) ISOLATOR
    iso_pos_m: np.ndarray  # (n, max_iso, 3) body frame
    n_iso: np.ndarray  # (n,) int64
    bumps: np.ndarray  # (n, max(max_bump, 1)) BUMP
    n_bump: np.ndarray  # (n,) int64
    probes: np.ndarray  # (n, max(max_probe, 1)) PROBE
    n_probe: np.ndarray  # (n,) int64


class Outputs(NamedTuple):
    """What :func:`sweep_batch` fills, first axis the design (:meth:`empty` allocates it)."""

    metrics: np.ndarray  # (n,) METRICS
    srs_peak_g: np.ndarray  # (n, 3, n_freq) maximax SRS of the body accelerations, body axes
    pen_max_m: np.ndarray  # (n, max_bump) largest penetration per bump element
    probe_max_m: np.ndarray  # (n, max_probe) largest sigma·δ_axis per probe
    hist_g: np.ndarray  # (n, len(u), 3) body accelerations when kept, else (n, 0, 3)
    win_met: np.ndarray  # (n, n_win) METRICS per window of the record when kept, else (n, 0)
    win_pen_m: np.ndarray  # (n, n_win, max_bump) largest penetration per window and bump element
    win_state: np.ndarray  # (n, n_win, 12) the state each kept window ends on (the next one's first sample)
    # what a run carries from one input block to the next (sweep_batch's first/last):
    state: np.ndarray  # (n, 12) the state at the next sample
    srs_w: np.ndarray  # (n, SRS_STATE + 9, n_freq) the SRS filters' coefficients and states (srs_work)
    srs_q: np.ndarray  # (n, 2 + SRS_BLOCK, 3) the SRS input queue (srs_push)
    carry: np.ndarray  # (n,) CARRY
    open_win: np.ndarray  # (n,) METRICS of the window not yet closed
    open_pen_m: np.ndarray  # (n, max_bump) its penetrations
    # the run at its last snapshot before a stop is first touched (_run_design's snap_every):
    # the state and SRS carry, the metrics folded before it and its open window's; the open
    # window's penetrations are all 0 there (no stop touched before)
    snap_state: np.ndarray  # (n, 12)
    snap_srs_w: np.ndarray  # (n, SRS_STATE + 9, n_freq)
    snap_srs_q: np.ndarray  # (n, 2 + SRS_BLOCK, 3)
    snap_carry: np.ndarray  # (n,) CARRY
    snap_met: np.ndarray  # (n,) METRICS
    snap_open_win: np.ndarray  # (n,) METRICS

    @classmethod
    def empty(cls, n: int, n_freq: int, max_bump: int, max_probe: int, n_hist: int, n_win: int = 0) -> "Outputs":
        """Outputs for ``n`` designs (:func:`_run_design` initialises every field); ``n_win``
        windows kept per design (:func:`sweep_batch`'s ``window``)."""
        return cls(np.zeros(n, METRICS), np.zeros((n, 3, n_freq)), np.zeros((n, max_bump)),
                   np.zeros((n, max_probe)), np.zeros((n, n_hist, 3)), np.zeros((n, n_win), METRICS),
                   np.zeros((n, n_win, max_bump)), np.zeros((n, n_win, 12)), np.zeros((n, 12)), np.zeros((n, SRS_STATE + 9, n_freq)),
                   np.zeros((n, 2 + SRS_BLOCK, 3)), np.zeros(n, CARRY), np.zeros(n, METRICS), np.zeros((n, max_bump)),
                   np.zeros((n, 12)), np.zeros((n, SRS_STATE + 9, n_freq)), np.zeros((n, 2 + SRS_BLOCK, 3)),
                   np.zeros(n, CARRY), np.zeros(n, METRICS), np.zeros(n, METRICS))


#: the runaway bound on the Euler angles (rad): the small-angle model means nothing near it,
#: and no battery in a tray of inch clearances turns a tenth of it
_DIVERGE_ANGLE_RAD = 1.0


@njit(cache=True, inline="always")
def _state_ok(x, bound_m):
    """False once the state is non-finite or has run away: a displacement beyond ``bound_m`` or
    an angle beyond :data:`_DIVERGE_ANGLE_RAD` (NaN fails every comparison, so it fails here)."""
    ok = (abs(x[0]) < bound_m) & (abs(x[1]) < bound_m) & (abs(x[2]) < bound_m)
    ok &= (abs(x[3]) < _DIVERGE_ANGLE_RAD) & (abs(x[4]) < _DIVERGE_ANGLE_RAD) & (abs(x[5]) < _DIVERGE_ANGLE_RAD)
    v = abs(x[6]) + abs(x[7]) + abs(x[8]) + abs(x[9]) + abs(x[10]) + abs(x[11])
    return ok & (v < np.inf)


@njit(cache=True, inline="always", fastmath=FAST)
def rotation(phi, th, psi):
    """Small-angle 3-2-1 rotation body→tray, Eq 5-12, as its nine entries (row major)."""
    return (1.0, phi * th - psi, th + phi * psi,
            psi, phi * th * psi + 1.0, th * psi - phi,
            -th, phi, 1.0)


@njit(cache=True, inline="always", fastmath=FAST)
def _rotation_rate(phi, th, psi, dphi, dth, dpsi):
    """Time derivative of Eq 5-12, Eq 5-18, row major."""
    return (0.0, phi * dth + th * dphi - dpsi, dth + phi * dpsi + psi * dphi,
            dpsi, phi * psi * dth + phi * th * dpsi + th * psi * dphi, th * dpsi + psi * dth - dphi,
            -dth, dphi, 0.0)


@njit(cache=True, inline="always", fastmath=FAST)
def _euler_rates(phi, th, p, q, r):
    """Eq 5-21..5-23 (small-angle Euler kinematics)."""
    return p + q * phi * th + r * th, q - r * phi, q * phi + r


@njit(cache=True, inline="always", fastmath=FAST)
def _along(b0, b1, b2, m, px, py, pz, axis):
    """Component ``axis`` of b + M·r, M a row-major 9-tuple: a point's deflection
    (b = D, M = R − I) or velocity (b = Ḋ, M = Ṙ) along one tray axis (Eq 5-13..5-20)."""
    if axis == 0:
        return b0 + m[0] * px + m[1] * py + m[2] * pz
    if axis == 1:
        return b1 + m[3] * px + m[4] * py + m[5] * pz
    return b2 + m[6] * px + m[7] * py + m[8] * pz


@njit(cache=True, inline="always", fastmath=FAST)
def _deflection_along(x, rot, px, py, pz, axis):
    """Component ``axis`` of δ = D + (R − I)·r at body point r."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    return _along(x[0], x[1], x[2], (r00 - 1.0, r01, r02, r10, r11 - 1.0, r12, r20, r21, r22 - 1.0), px, py, pz, axis)


#: what a bound must clear by (m) before it may skip exact per-point work: far above rounding
#: (~1e-18 m on these deflections), far below any physical length
BOUND_MARGIN_M = 1e-12
#: the ``travel`` argument of :func:`_rhs_core` when the travel maxima are not wanted
_NO_TRAVEL = (np.inf, np.inf, np.inf, np.inf)


@njit(cache=True, inline="always")
def _box(xs, ys, zs):
    """Centre and half sizes of the box around the points (``xs``, ``ys``, ``zs``), zeros when
    there are none: ``(cx, cy, cz, hx, hy, hz)``."""
    out = np.zeros(6)
    if xs.shape[0] == 0:
        return out
    for b, v in enumerate((xs, ys, zs)):
        lo, hi = v.min(), v.max()
        out[b] = 0.5 * (lo + hi)
        out[3 + b] = 0.5 * (hi - lo)
    return out


@njit(cache=True, fastmath=FAST)
def design_aux(body, iso_pos, bumps):
    """What :func:`_rhs_core` derives once per design from the points: ``(sums, faces)``, one
    :data:`_ISO_SUMS` record in a (1,) array and a :data:`_FACE` array.

    The isolator sums let the isolators' summed force and moment in their common regime cost
    the same for 4 isolators or 40; the boxes bound every point's deflection so that whole
    groups of points can be skipped when they provably stay in that regime or off their stops.
    """
    n_bump = bumps.shape[0]
    starts = [0]  # where each run of elements with one (axis, sigma), i.e. one face, begins
    for j in range(1, n_bump):
        if bumps[j].axis != bumps[j - 1].axis or bumps[j].sigma != bumps[j - 1].sigma:
            starts.append(j)
    n_faces = len(starts) if n_bump else 0
    sums_arr = np.zeros(1, _ISO_SUMS)
    s = sums_arr[0]
    s.n = iso_pos.shape[0]
    s.inv_m = 1.0 / body.mass_kg
    s.inv_jx = 1.0 / body.jx_kg_m2
    s.inv_jy = 1.0 / body.jy_kg_m2
    s.inv_jz = 1.0 / body.jz_kg_m2
    for i in range(iso_pos.shape[0]):
        px, py, pz = iso_pos[i, 0], iso_pos[i, 1], iso_pos[i, 2]
        s.sx += px
        s.sy += py
        s.sz += pz
        s.sxx += px * px
        s.sxy += px * py
        s.sxz += px * pz
        s.syy += py * py
        s.syz += py * pz
        s.szz += pz * pz
    box = _box(iso_pos[:, 0], iso_pos[:, 1], iso_pos[:, 2])
    s.centre_x_m, s.centre_y_m, s.centre_z_m = box[0], box[1], box[2]
    s.half_x_m, s.half_y_m, s.half_z_m = box[3], box[4], box[5]
    faces = np.zeros(n_faces, _FACE)
    for f in range(n_faces):
        start, stop = starts[f], (starts[f + 1] if f + 1 < n_faces else n_bump)
        face = faces[f]
        face.start = start
        face.stop = stop
        face.axis = bumps[start].axis
        face.sigma = bumps[start].sigma
        run = bumps[start:stop]
        face.engage_m = run.engage_m.min()
        box = _box(run.x_m, run.y_m, run.z_m)
        face.centre_x_m, face.centre_y_m, face.centre_z_m = box[0], box[1], box[2]
        face.half_x_m, face.half_y_m, face.half_z_m = box[3], box[4], box[5]
    return sums_arr, faces


@njit(cache=True, inline="always", fastmath=FAST)
def _abs_r_minus_i(rot):
    """|R − I| entrywise, row major: how far a box's half sizes can move its points per axis."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    return (abs(r00 - 1.0), abs(r01), abs(r02), abs(r10), abs(r11 - 1.0), abs(r12), abs(r20), abs(r21), abs(r22 - 1.0))


@njit(cache=True, inline="always", fastmath=FAST)
def _box_reach(x, rot, box, axis):
    """(δ_axis at the centre of ``box`` (a record with ``centre_*_m``, ``half_*_m``), the most
    Σ_b |(R − I)_ab|·h_b any point of the box adds)."""
    centre = _deflection_along(x, rot, box.centre_x_m, box.centre_y_m, box.centre_z_m, axis)
    reach = _along(0.0, 0.0, 0.0, _abs_r_minus_i(rot), box.half_x_m, box.half_y_m, box.half_z_m, axis)
    return centre, reach


@njit(cache=True, inline="always", fastmath=FAST)
def face_clear(x, rot, face):
    """True when no bump element of ``face`` (a :data:`_FACE` record) can touch: the box around
    its points, moved by the state, stays short of the smallest engage distance."""
    centre, reach = _box_reach(x, rot, face, face.axis)
    return face.sigma * centre + reach + BOUND_MARGIN_M < face.engage_m


@njit(cache=True, inline="always", fastmath=FAST)
def isolator_bounds(x, rot, body, sums):
    """Bounds over every isolator from the box around their points: ``(max |δx|, max |δy|,
    min s, max s)`` are within these, give or take rounding (well inside ``BOUND_MARGIN_M``)."""
    ex, rx = _box_reach(x, rot, sums, 0)
    ey, ry = _box_reach(x, rot, sums, 1)
    ez, rz = _box_reach(x, rot, sums, 2)
    sz = ez + body.d_static_m
    return abs(ex) + rx, abs(ey) + ry, sz - rz, sz + rz


@njit(cache=True, inline="always", fastmath=FAST)
def _rhs_core(x, u0, u1, u2, body, iso, iso_pos, bumps, sums, faces, travel, pen_max):
    """ẋ of the 6-DOF model at state ``x`` (a 12-tuple, or an array) and tray acceleration
    ``(u0, u1, u2)`` (m/s², tray axes).

    ``body`` (:data:`BODY`) and ``iso`` (:data:`ISOLATOR`) are records, ``iso_pos`` (n_iso, 3)
    the isolator points, ``bumps`` the :data:`BUMP` elements; ``sums`` and ``faces`` are what
    :func:`design_aux` derived from them. Returns ``(xdot, force, travel, touching)``: ẋ as a
    12-tuple, the total suspension force on the battery in tray axes as a 3-tuple (so that
    ``force / m`` is the battery's absolute acceleration, Eq 5-48), the travel maxima below and
    whether any stop is touching.

    Why tuples and not arrays: a tuple is a set of values the compiler keeps in registers, while
    a store into a scratch array may alias every other array the loop reads (the state, the
    SRS filters, the metrics), so each stage re-read its state from memory. Measured on a loaded
    machine (docs/performance.md): the tuples gained ~4 %, the design's constants as value
    tuples (:func:`_values`) another ~10 %.

    ``travel`` holds running maxima of the isolators' ``(|δx|, |δy|, s, −s)`` (the sweep's travel
    metrics), returned raised to this state's; ``pen_max`` (n_bump) running maxima of the stops'
    penetrations, raised in place. Pass :data:`_NO_TRAVEL` and a zero-length ``pen_max`` where
    they are not wanted (RK4's stages).

    Every isolator force is linear in its point r_i in the common regime (low damping,
    compression): g_i = g0 + M·r_i with g0 = −K·D − C·Ḋ and M = −K·(R − I) − C·Ṙ (Eq 5-13..5-29).
    So Σg_i = n·g0 + M·Σr and the moment Σ r_i × Rᵀg_i (Eq 5-47) = Σ_c W_c × R_c (R_c the c-th
    row of R) with W_c = Σ_i g_ci r_i = g0_c·Σr + Σ_b M_cb·(Σ r_b r), from :func:`design_aux`.
    A loop then adds each isolator's difference from that regime (high damping past the
    breakpoint, tension stiffness), skipped when the box around the isolators proves every one
    in it; and the bump stops, face by face, skipping faces whose box cannot reach its stops.
    """
    dstat = body.d_static_m
    brk = body.breakpoint_frac
    phi, th, psi = x[3], x[4], x[5]
    p, q, r = x[9], x[10], x[11]
    dphi, dth, dpsi = _euler_rates(phi, th, p, q, r)
    rot = rotation(phi, th, psi)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    a00, a11, a22 = r00 - 1.0, r11 - 1.0, r22 - 1.0  # R − I
    d00, d01, d02, d10, d11, d12, d20, d21, d22 = _rotation_rate(phi, th, psi, dphi, dth, dpsi)
    kx, ky, kc, kt = iso.k_x_n_m, iso.k_y_n_m, iso.k_comp_n_m, iso.k_tension_n_m
    cx, cy, cc = iso.c_low_x_n_s_m, iso.c_low_y_n_s_m, iso.c_low_comp_n_s_m
    # the common regime, summed in closed form
    g0x = -kx * x[0] - cx * x[6]
    g0y = -ky * x[1] - cy * x[7]
    g0z = -kc * x[2] - cc * x[8]
    m00, m01, m02 = -kx * a00 - cx * d00, -kx * r01 - cx * d01, -kx * r02 - cx * d02
    m10, m11, m12 = -ky * r10 - cy * d10, -ky * a11 - cy * d11, -ky * r12 - cy * d12
    m20, m21, m22 = -kc * r20 - cc * d20, -kc * r21 - cc * d21, -kc * a22 - cc * d22
    n, sx, sy, sz = sums.n, sums.sx, sums.sy, sums.sz
    sxx, sxy, sxz = sums.sxx, sums.sxy, sums.sxz
    syy, syz, szz = sums.syy, sums.syz, sums.szz
    fx = n * g0x + m00 * sx + m01 * sy + m02 * sz
    fy = n * g0y + m10 * sx + m11 * sy + m12 * sz
    fz = n * g0z + m20 * sx + m21 * sy + m22 * sz
    wxx = g0x * sx + m00 * sxx + m01 * sxy + m02 * sxz  # W_x = Σ g_xi r_i
    wxy = g0x * sy + m00 * sxy + m01 * syy + m02 * syz
    wxz = g0x * sz + m00 * sxz + m01 * syz + m02 * szz
    wyx = g0y * sx + m10 * sxx + m11 * sxy + m12 * sxz
    wyy = g0y * sy + m10 * sxy + m11 * syy + m12 * syz
    wyz = g0y * sz + m10 * sxz + m11 * syz + m12 * szz
    wzx = g0z * sx + m20 * sxx + m21 * sxy + m22 * sxz
    wzy = g0z * sy + m20 * sxy + m21 * syy + m22 * syz
    wzz = g0z * sz + m20 * sxz + m21 * syz + m22 * szz
    # each isolator's departure from it: ζ by |δ| against the mode's rated travel (Fig 4-5);
    # vertical bilinear about the unloaded point s = δz + D_static (docs/model.md §3)
    bx = brk * iso.travel_x_m
    by = brk * iso.travel_y_m
    bc = brk * iso.travel_comp_m
    bt = brk * iso.travel_tension_m
    dcx = iso.c_high_x_n_s_m - cx
    dcy = iso.c_high_y_n_s_m - cy
    dcc = iso.c_high_comp_n_s_m - cc
    ct_lo, ct_hi = iso.c_low_tension_n_s_m, iso.c_high_tension_n_s_m
    # skip the loop when the isolators' box proves it would add nothing: every isolator in the
    # common regime, and no travel above the running maxima
    lim_x, lim_y, s_lo, s_hi = isolator_bounds(x, rot, body, sums)
    common = ((lim_x + BOUND_MARGIN_M < bx) & (lim_y + BOUND_MARGIN_M < by)
              & (s_lo - BOUND_MARGIN_M >= 0.0) & (s_hi + BOUND_MARGIN_M < bc))
    covered = ((lim_x + BOUND_MARGIN_M <= travel[0]) & (lim_y + BOUND_MARGIN_M <= travel[1])
               & (s_hi + BOUND_MARGIN_M <= travel[2]) & (BOUND_MARGIN_M - s_lo <= travel[3]))
    n_loop = 0 if common & covered else iso_pos.shape[0]
    max_dx, max_dy, max_s, max_tens = travel
    for i in range(n_loop):
        px, py, pz = iso_pos[i, 0], iso_pos[i, 1], iso_pos[i, 2]
        # δ = D + (R − I)·r_i (Eq 5-13..5-17)
        dx = x[0] + a00 * px + r01 * py + r02 * pz
        dy = x[1] + r10 * px + a11 * py + r12 * pz
        s = x[2] + r20 * px + r21 * py + a22 * pz + dstat
        max_dx = max(max_dx, abs(dx))
        max_dy = max(max_dy, abs(dy))
        max_s = max(max_s, s)
        max_tens = max(max_tens, -s)
        if abs(dx) >= bx:
            h = -dcx * (x[6] + d00 * px + d01 * py + d02 * pz)  # δ̇ = Ḋ + Ṙ·r_i (Eq 5-18..5-20)
            fx += h
            wxx += h * px
            wxy += h * py
            wxz += h * pz
        if abs(dy) >= by:
            h = -dcy * (x[7] + d10 * px + d11 * py + d12 * pz)
            fy += h
            wyx += h * px
            wyy += h * py
            wyz += h * pz
        if (s >= bc) | (s < 0.0):
            vz = x[8] + d20 * px + d21 * py + d22 * pz
            if s >= 0.0:
                h = -dcc * vz
            else:  # tension: −k_t·s + k_c·D_static − c_t·δ̇z in place of −k_c·δz − c_c·δ̇z
                h = (kc - kt) * s - ((ct_lo if -s < bt else ct_hi) - cc) * vz
            fz += h
            wzx += h * px
            wzy += h * py
            wzz += h * pz
    a_mat = (a00, r01, r02, r10, a11, r12, r20, r21, a22)  # R − I
    d_mat = (d00, d01, d02, d10, d11, d12, d20, d21, d22)  # Ṙ
    touching = False
    for f in range(faces.shape[0]):
        face = faces[f]
        if face_clear(x, rot, face):
            continue
        for j in range(face.start, face.stop):
            bump = bumps[j]
            px, py, pz = bump.x_m, bump.y_m, bump.z_m
            axis = bump.axis
            sigma = bump.sigma
            e = sigma * _along(x[0], x[1], x[2], a_mat, px, py, pz, axis) - bump.engage_m  # docs/model.md §4
            if e <= 0.0:
                continue
            touching = True
            if pen_max.shape[0] and e > pen_max[j]:
                pen_max[j] = e
            va = _along(x[6], x[7], x[8], d_mat, px, py, pz, axis)
            mag = e * (bump.a1_n_m + e * (bump.a2_n_m2 + e * bump.a3_n_m3))
            mag += bump.c_n_s_m * sigma * va
            if mag <= 0.0:
                continue  # a stop pushes, never pulls
            g = -sigma * mag
            if axis == 0:
                fx += g
                wxx += g * px
                wxy += g * py
                wxz += g * pz
            elif axis == 1:
                fy += g
                wyx += g * px
                wyy += g * py
                wyz += g * pz
            else:
                fz += g
                wzx += g * px
                wzy += g * py
                wzz += g * pz
    # Σ_c W_c × R_c  (Eq 5-47 summed)
    tx = (wxy * r02 - wxz * r01) + (wyy * r12 - wyz * r11) + (wzy * r22 - wzz * r21)
    ty = (wxz * r00 - wxx * r02) + (wyz * r10 - wyx * r12) + (wzz * r20 - wzx * r22)
    tz = (wxx * r01 - wxy * r00) + (wyx * r11 - wyy * r10) + (wzx * r21 - wzy * r20)
    jx, jy, jz = body.jx_kg_m2, body.jy_kg_m2, body.jz_kg_m2
    inv_m = sums.inv_m
    xdot = (x[6], x[7], x[8], dphi, dth, dpsi,
            fx * inv_m - u0,  # Eq 5-43 without the printed extra m
            fy * inv_m - u1,
            fz * inv_m - u2,
            ((jy - jz) * q * r + tx) * sums.inv_jx,  # Eq 5-44..5-46
            ((jz - jx) * p * r + ty) * sums.inv_jy,
            ((jx - jy) * p * q + tz) * sums.inv_jz)
    return xdot, (fx, fy, fz), (max_dx, max_dy, max_s, max_tens), touching


@njit(cache=True, fastmath=FAST)
def rhs(x, u, body, iso, iso_pos, bumps, xdot, force):
    """:func:`_rhs_core` for one call (notebooks, tests), deriving its sums and faces here:
    writes ẋ into ``xdot`` (12,) and the suspension force into ``force`` (3,)."""
    sums, faces = design_aux(body, iso_pos, bumps)
    xd, fo, _, _ = _rhs_core(x, u[0], u[1], u[2], body, iso, iso_pos, bumps, sums[0], faces, _NO_TRAVEL, np.zeros(0))
    for i in range(12):
        xdot[i] = xd[i]
    for i in range(3):
        force[i] = fo[i]


@njit(cache=True, inline="always", fastmath=FAST)
def _update_probes(x, probes, probe_max):
    """Track max σ·δ_axis of the :data:`PROBE` points over every state the integrator evaluates.

    Probes let a stops-free run prove that a stop would never have engaged (vibration reuse).
    """
    if probes.shape[0] == 0:
        return
    rot = rotation(x[3], x[4], x[5])
    for j in range(probes.shape[0]):
        pr = probes[j]
        v = pr.sigma * _deflection_along(x, rot, pr.x_m, pr.y_m, pr.z_m, pr.axis)
        if v > probe_max[j]:
            probe_max[j] = v


@njit(cache=True, inline="always", fastmath=FAST)
def _axpy(x, c, k):
    """``x + c·k`` for 12-tuples (states and their derivatives)."""
    return (x[0] + c * k[0], x[1] + c * k[1], x[2] + c * k[2], x[3] + c * k[3], x[4] + c * k[4],
            x[5] + c * k[5], x[6] + c * k[6], x[7] + c * k[7], x[8] + c * k[8], x[9] + c * k[9],
            x[10] + c * k[10], x[11] + c * k[11])


@njit(cache=True, inline="always")
def _as_state(a):
    """The first 12 entries of array ``a`` as a state tuple."""
    return (a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11])


@njit(cache=True, inline="always")
def _store(x, out):
    """Write tuple ``x`` into array ``out`` (its first len(x) entries)."""
    for i in range(len(x)):
        out[i] = x[i]


@njit(cache=True, inline="always", fastmath=FAST)
def _rk4_step(x, k1, u, k, h, substeps, body, iso, iso_pos, bumps, sums, faces, no_pen, probes, probe_max):
    """Advance state ``x`` (a 12-tuple) over one input sample interval with ``substeps`` RK4
    steps; returns ``(x, touched)``: the new state and whether any stage's state touched a stop
    (contacts shorter than a sample show up only here).

    The design is as in :func:`_rhs_core`; ``k1`` must be ``rhs(x, u[k])`` (the caller needs
    that force for its outputs); ``no_pen`` is a zero-length array; ``probes``
    (:data:`PROBE`) are watched at every stage, their maxima raised in ``probe_max``.
    The input is linearly interpolated between the samples ``u[k]`` and ``u[k + 1]``
    (docs/model.md §6).
    """
    hs = h / substeps
    touched = False
    ua0, ua1, ua2 = u[k, 0], u[k, 1], u[k, 2]
    du0, du1, du2 = u[k + 1, 0] - ua0, u[k + 1, 1] - ua1, u[k + 1, 2] - ua2
    for s in range(substeps):
        if s > 0:
            a = s / substeps
            k1, _, _, t = _rhs_core(x, ua0 + a * du0, ua1 + a * du1, ua2 + a * du2, body, iso, iso_pos, bumps,
                                    sums, faces, _NO_TRAVEL, no_pen)
            touched |= t
        _update_probes(x, probes, probe_max)
        k_in = k1
        acc = k1  # k1 + 2·k2 + 2·k3 + k4, summed in that order
        # one loop over the three later stages, so the right-hand side is compiled once here
        for stage in range(1, 4):
            c = 0.5 if stage < 3 else 1.0
            tmp = _axpy(x, c * hs, k_in)
            _update_probes(tmp, probes, probe_max)
            a = (s + c) / substeps
            k_in, _, _, t = _rhs_core(tmp, ua0 + a * du0, ua1 + a * du1, ua2 + a * du2, body, iso, iso_pos, bumps,
                                      sums, faces, _NO_TRAVEL, no_pen)
            touched |= t
            acc = _axpy(acc, 2.0 if stage < 3 else 1.0, k_in)
        x = _axpy(x, hs / 6.0, acc)
    return x, touched


@njit(cache=True, fastmath=FAST)
def integrate(x0, u, dt, substeps, body, iso, iso_pos, bumps, states, forces):
    """Integrate over every sample of ``u`` (n, 3); fills ``states`` (n, 12) and ``forces`` (n, 3).

    The design: ``body`` (:data:`BODY` record), ``iso`` (:data:`ISOLATOR` record), ``iso_pos``
    (n_iso, 3) and ``bumps`` (:data:`BUMP` array); ``dt`` the sample interval (s), ``substeps``
    the RK4 steps per sample.

    Row k holds the state at sample k and the suspension force there. ``x0`` is the state at
    sample 0; call again with the last state to continue (blocks for a progress bar).

    Returns ``(x, n_ok, touched)``: the last state (an array), the number of rows filled and
    whether a stop was touched at any state RK4 evaluated (between samples too, as the sweep's
    ``stop_touched``). ``n_ok < n`` means the state diverged (:func:`_state_ok`) at sample
    ``n_ok``; rows from there on are left untouched.
    """
    n = u.shape[0]
    x = _as_state(x0)
    x_out = np.empty(12)
    no_pen = np.zeros(0)
    no_probes = np.zeros(0, PROBE)
    sums_arr, faces = design_aux(body, iso_pos, bumps)
    body, iso, sums = _values(body, iso, sums_arr[0])
    bound = body.diverge_m
    touched = False
    for k in range(n):
        if not _state_ok(x, bound):
            _store(x, x_out)
            return x_out, k, touched
        k1, f, _, t = _rhs_core(x, u[k, 0], u[k, 1], u[k, 2], body, iso, iso_pos, bumps, sums, faces,
                                _NO_TRAVEL, no_pen)
        touched |= t
        _store(x, states[k])
        _store(f, forces[k])
        if k < n - 1:
            x, t = _rk4_step(x, k1, u, k, dt, substeps, body, iso, iso_pos, bumps, sums, faces,
                             no_pen, no_probes, no_pen)
            touched |= t
    _store(x, x_out)
    return x_out, n, touched


@njit(cache=True, fastmath=FAST)
def point_deflections(states, pts, out):
    """Deflection δ = D + (R − I)·r (tray axes) of body points ``pts`` (p, 3) for every state.

    ``out`` has shape (n, p, 3).
    """
    for k in range(states.shape[0]):
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation(states[k, 3], states[k, 4], states[k, 5])
        for i in range(pts.shape[0]):
            px, py, pz = pts[i, 0], pts[i, 1], pts[i, 2]
            out[k, i, 0] = states[k, 0] + (r00 - 1.0) * px + r01 * py + r02 * pz
            out[k, i, 1] = states[k, 1] + r10 * px + (r11 - 1.0) * py + r12 * pz
            out[k, i, 2] = states[k, 2] + r20 * px + r21 * py + (r22 - 1.0) * pz


@njit(cache=True, fastmath=FAST)
def body_accel(states, accel_tray, out):
    """Battery acceleration in body axes, Rᵀ·a (docs/model.md §5, Eq 5-49 with Rᵀ)."""
    for k in range(states.shape[0]):
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = rotation(states[k, 3], states[k, 4], states[k, 5])
        ax, ay, az = accel_tray[k, 0], accel_tray[k, 1], accel_tray[k, 2]
        out[k, 0] = r00 * ax + r10 * ay + r20 * az
        out[k, 1] = r01 * ax + r11 * ay + r21 * az
        out[k, 2] = r02 * ax + r12 * ay + r22 * az


def cache_is_warm(dispatcher) -> bool:
    """Whether numba's on-disk cache holds ``dispatcher`` already (so its first call loads in
    well under a second instead of compiling); True when that cannot be told. A Python
    wrapper (:func:`sweep_batch`) is judged by the compiled function it calls."""
    dispatcher = getattr(dispatcher, "kernel", None) or dispatcher
    try:
        return os.path.exists(dispatcher._cache._cache_file._index_path)
    except AttributeError:
        return True


# --------------------------------------------------------------------------- batched sweep kernel

G_M_S2 = 9.81  # the same g as batsusp.core.units, for outputs in g

#: SRS work array (:func:`srs_work`): rows b0, b1, b2, a1, a2, then per axis c the rows
#: ``SRS_STATE + 3c + (0, 1, 2)`` = last output y1, the one before y2, running max |y|
SRS_STATE = 5
#: samples the SRS filters take per pass: four keep each filter's state in registers over the
#: pass (memory traffic per sample ÷ 4) and still vectorise across filters
SRS_BLOCK = 4


@njit(cache=True, fastmath=FAST)
def srs_work(coef, n_axes):
    """The SRS filters' coefficients ``coef`` (5, nf) (:func:`batsusp.analysis.signals.srs_filter_bank`)
    and, for ``n_axes`` inputs, their states at rest, as one array (one array lets LLVM vectorise
    the filter loop across frequencies without pointer checks)."""
    w = np.zeros((SRS_STATE + 3 * n_axes, coef.shape[1]))
    w[:SRS_STATE] = coef
    return w


@njit(cache=True, inline="always", fastmath=FAST)
def _srs_filter(w, c, xs):
    """Run every filter of axis ``c`` over the inputs ``xs`` (a tuple: the two previous inputs,
    then the new ones, oldest first), tracking max |y|: the ramp-invariant recursion
    ``y0 = b0 x0 + b1 x1 + b2 x2 − a1 y1 − a2 y2`` (Smallwood; :func:`batsusp.analysis.signals.srs`)."""
    r = SRS_STATE + 3 * c
    for j in range(w.shape[1]):
        b0, b1, b2, a1, a2 = w[0, j], w[1, j], w[2, j], w[3, j], w[4, j]
        y1, y2, peak = w[r, j], w[r + 1, j], w[r + 2, j]
        for t in range(len(xs) - 2):
            y0 = b0 * xs[t + 2] + b1 * xs[t + 1] + b2 * xs[t] - a1 * y1 - a2 * y2
            y2 = y1
            y1 = y0
            peak = max(peak, abs(y0))
        w[r, j] = y1
        w[r + 1, j] = y2
        w[r + 2, j] = peak


@njit(cache=True, inline="always", fastmath=FAST)
def srs_push(w, xb, nb, g):
    """Queue one sample ``g`` (n_axes,) for the SRS filters, filtering once a block is full.

    ``xb`` (2 + SRS_BLOCK, n_axes) holds the two inputs before the queue, then the queue; ``nb``
    is the queue's length. Returns the new length.
    """
    for c in range(xb.shape[1]):
        xb[2 + nb, c] = g[c]
    nb += 1
    if nb == SRS_BLOCK:
        for c in range(xb.shape[1]):
            _srs_filter(w, c, (xb[0, c], xb[1, c], xb[2, c], xb[3, c], xb[4, c], xb[5, c]))
            xb[0, c] = xb[4, c]
            xb[1, c] = xb[5, c]
        nb = 0
    return nb


@njit(cache=True, inline="always", fastmath=FAST)
def _srs_flush(w, xb, nb):
    """Filter a part-full queue one sample at a time (the same arithmetic); returns 0."""
    for t in range(nb):
        for c in range(xb.shape[1]):
            _srs_filter(w, c, (xb[t, c], xb[t + 1, c], xb[t + 2, c]))
    for c in range(xb.shape[1]):
        xb[0, c] = xb[nb, c]
        xb[1, c] = xb[nb + 1, c]
    return 0


#: a filter's residual run stops once its free-decay envelope is below its peak by this factor
#: (rounding moves the envelope and the recursion by ~1e-13 relative over the padding)
_SRS_ENVELOPE_MARGIN = 1e-9


@njit(cache=True, inline="always", fastmath=FAST)
def srs_residual(w, xb, nb, n_pad):
    """Fold in the filters' response to ``n_pad`` zeros after the record (the residual SRS,
    "total" time frame of :func:`batsusp.analysis.signals.srs`); leaves only the peaks meaningful.

    Two zeros in, the input terms vanish and each filter rings freely: y_k = −a1·y_{k−1} −
    a2·y_{k−2} = ρ^k·(C cos kθ + D sin kθ), ρ² = a2, 2ρ cos θ = −a1, so |y_k| ≤ ρ^k·√(C² + D²).
    A filter runs on only while that envelope could still beat its peak — usually not at all,
    since a shock's response has decayed by the record's end — so the result is exactly that of
    running every filter through every zero, at a fraction of the cost.
    """
    zero = np.zeros(xb.shape[1])
    head = min(n_pad, 2)
    for _ in range(head):
        nb = srs_push(w, xb, nb, zero)
    nb = _srs_flush(w, xb, nb)
    rest = n_pad - head
    for c in range(xb.shape[1]):
        r = SRS_STATE + 3 * c
        for j in range(w.shape[1]):
            b0, b1, b2, a1, a2 = w[0, j], w[1, j], w[2, j], w[3, j], w[4, j]
            y1, y2, peak = w[r, j], w[r + 1, j], w[r + 2, j]
            rho = np.sqrt(a2)
            cos_t = -a1 / (2.0 * rho)
            sin_t = np.sqrt(max(1.0 - cos_t * cos_t, 0.0))
            env = np.inf  # not oscillatory: no envelope, run it through
            if sin_t > 0.0:
                d = (y1 * cos_t - rho * y2) / sin_t
                env = np.sqrt(y1 * y1 + d * d)
            limit = peak * (1.0 - _SRS_ENVELOPE_MARGIN)
            k = 0
            while k < rest and env >= limit:
                y0 = b0 * 0.0 + b1 * 0.0 + b2 * 0.0 - a1 * y1 - a2 * y2  # _srs_filter's arithmetic
                y2 = y1
                y1 = y0
                peak = max(peak, abs(y0))
                env *= rho
                k += 1
            w[r, j] = y1
            w[r + 1, j] = y2
            w[r + 2, j] = peak
    return nb


@njit(cache=True, inline="always", fastmath=FAST)
def _sample_metrics(x, force, travel, touching, body, sums, met):
    """Fold the outputs at one sample into the running metrics ``met`` (a :data:`METRICS`
    record; the same formulas as simulate); returns the body accelerations (g, body axes) as
    a 3-tuple.

    ``travel`` (running maxima) and ``touching`` are what :func:`_rhs_core` returned at this
    state; it also folded in the stops' penetrations. The corners of the box are at
    (±lx, ±ly, ±lz) (``body.half_*_m``), so the extreme deflection along axis c over the eight
    of them is ``D_c ± Σ_b |(R − I)_cb|·l_b``.
    """
    rot = rotation(x[3], x[4], x[5])
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot
    per_g = sums.inv_m / G_M_S2
    ax, ay, az = force[0] * per_g, force[1] * per_g, force[2] * per_g
    g = (r00 * ax + r10 * ay + r20 * az,  # body axes, Rᵀ·F/m, in g
         r01 * ax + r11 * ay + r21 * az,
         r02 * ax + r12 * ay + r22 * az)
    if abs(g[0]) > met.peak_x_g:  # a comparison, not max(): a NaN never becomes the peak
        met.peak_x_g = abs(g[0])
    if abs(g[1]) > met.peak_y_g:
        met.peak_y_g = abs(g[1])
    if abs(g[2]) > met.peak_z_g:
        met.peak_z_g = abs(g[2])
    met.iso_x_m, met.iso_y_m, met.iso_comp_m, met.iso_tension_m = travel
    abs_a = _abs_r_minus_i(rot)
    lx, ly, lz = body.half_x_m, body.half_y_m, body.half_z_m
    reach = _along(0.0, 0.0, 0.0, abs_a, lx, ly, lz, 0)
    met.corner_x_max_m = max(met.corner_x_max_m, x[0] + reach)
    met.corner_x_min_m = min(met.corner_x_min_m, x[0] - reach)
    reach = _along(0.0, 0.0, 0.0, abs_a, lx, ly, lz, 1)
    met.corner_y_max_m = max(met.corner_y_max_m, x[1] + reach)
    met.corner_y_min_m = min(met.corner_y_min_m, x[1] - reach)
    reach = _along(0.0, 0.0, 0.0, abs_a, lx, ly, lz, 2)
    met.corner_z_max_m = max(met.corner_z_max_m, x[2] + reach)
    met.corner_z_min_m = min(met.corner_z_min_m, x[2] - reach)
    if touching:
        met.contact_samples += 1
    return g


@njit(cache=True, inline="always")
def _reset_metrics(met):
    """``met`` (a :data:`METRICS` record) as before any sample: every running extreme at its
    identity (0 for magnitudes, ∓inf for signed extremes), no contact, no divergence."""
    met.peak_x_g = met.peak_y_g = met.peak_z_g = 0.0
    met.iso_x_m = met.iso_y_m = 0.0
    met.iso_comp_m = met.iso_tension_m = -np.inf
    met.corner_x_max_m = met.corner_y_max_m = met.corner_z_max_m = -np.inf
    met.corner_x_min_m = met.corner_y_min_m = met.corner_z_min_m = np.inf
    met.contact_samples = 0
    met.diverged_at = -1
    met.stop_touched = False


@njit(cache=True, inline="always")
def _fold_window(met, wm, pen_max, wpen):
    """Fold one window's metrics ``wm`` and penetrations ``wpen`` into the run's ``met`` and
    ``pen_max``, by the same comparisons the samples use (so the run's metrics are those of one
    window over the whole record, exactly)."""
    if wm.peak_x_g > met.peak_x_g:
        met.peak_x_g = wm.peak_x_g
    if wm.peak_y_g > met.peak_y_g:
        met.peak_y_g = wm.peak_y_g
    if wm.peak_z_g > met.peak_z_g:
        met.peak_z_g = wm.peak_z_g
    met.iso_x_m = max(met.iso_x_m, wm.iso_x_m)
    met.iso_y_m = max(met.iso_y_m, wm.iso_y_m)
    met.iso_comp_m = max(met.iso_comp_m, wm.iso_comp_m)
    met.iso_tension_m = max(met.iso_tension_m, wm.iso_tension_m)
    met.corner_x_max_m = max(met.corner_x_max_m, wm.corner_x_max_m)
    met.corner_x_min_m = min(met.corner_x_min_m, wm.corner_x_min_m)
    met.corner_y_max_m = max(met.corner_y_max_m, wm.corner_y_max_m)
    met.corner_y_min_m = min(met.corner_y_min_m, wm.corner_y_min_m)
    met.corner_z_max_m = max(met.corner_z_max_m, wm.corner_z_max_m)
    met.corner_z_min_m = min(met.corner_z_min_m, wm.corner_z_min_m)
    met.contact_samples += wm.contact_samples
    met.stop_touched |= wm.stop_touched
    for j in range(pen_max.shape[0]):
        if wpen[j] > pen_max[j]:
            pen_max[j] = wpen[j]


@njit(cache=True, fastmath=FAST)
def _run_design(u, dt, substeps, x0, body, iso, iso_pos, bumps, srs_coef, n_pad, probes,
               met, srs_peak, pen_max, probe_max, hist, window, win_met, win_pen, win_state,
               x_carry, w_carry, xb_carry, carry, wm_carry, wpen_carry, snap_x, snap_w, snap_xb, snap_carry, snap_met,
               snap_wm, first, last, snap_every):
    """Integrate one design over its input (or one block of it), folding every metric in as it goes.

    The design is as in :func:`integrate`; ``srs_coef`` (5, nf) the SRS filter bank
    (:func:`batsusp.analysis.signals.srs_filter_bank`) and ``n_pad`` the samples of free decay the SRS
    runs on after the record; ``probes`` (:data:`PROBE`) the points watched. Fills ``met`` (a
    :data:`METRICS` record), ``srs_peak`` (3, nf, g), ``pen_max`` (n_bump, m), ``probe_max``
    (n_probe, m) and, when ``hist`` has a row per sample of ``u``, the body accelerations (g).
    A state that diverges (:func:`_state_ok`) ends the run there, its sample in
    ``met.diverged_at``; the metrics then cover the samples before it.

    The metrics are folded per window of ``window`` samples (≤ 0: one window, the record) and
    each window into the run's (:func:`_fold_window`); when ``win_met`` (a :data:`METRICS`
    array) has a row per window closed in this call, window w's metrics are kept there, its
    stops' penetrations in ``win_pen[w]`` (the per-window maxima the exposure's extrapolation
    reads, :mod:`batsusp.analysis.extremes`) and the state it ends on in ``win_state[w]`` (where
    the step check's rerun of a stretch starts, :mod:`batsusp.model.steps`); a window cut short
    by a divergence is kept too.

    A long input runs block by block: ``first`` starts the run from ``x0``, ``last`` ends it
    (the SRS's free decay, the last state's probes, the open window). Every state a block leaves
    — ``x_carry`` (12,), the SRS work ``w_carry`` and queue ``xb_carry``, the :data:`CARRY`
    record ``carry``, the open window's metrics ``wm_carry`` (a (1,) :data:`METRICS` array) and
    penetrations ``wpen_carry``, and the metrics — is where the next block starts, so the same
    samples in one block or in many give bit-identical results. The block works on local copies
    of them (arrays of its own, which the compiler knows alias nothing) and writes them back. A block that is not the
    last holds one more row than it has samples: the next block's first, which the RK4 step
    after its last sample interpolates to.

    Until a stop is touched, the run is kept every ``snap_every`` samples of the record (at
    each window's start when ``snap_every`` ≤ 0) in ``snap_x``, ``snap_w``, ``snap_xb``,
    ``snap_carry`` (a (1,) :data:`CARRY` array), ``snap_met`` and ``snap_wm`` (the open
    window's; (1,) :data:`METRICS` arrays): the carry a block starting at that sample would
    find, so that a run from there (``first`` False, the open window's penetrations 0: no stop
    was touched) continues this one, bit for bit at the same substeps (the step check's rerun
    from the first contact, :func:`batsusp.sweep.rows.check_steps`). A snapshot between window
    starts spares the windows' cost: each restarts the running travel maxima that let
    :func:`_rhs_core` skip an isolator's travel work.
    """
    n = u.shape[0] if last else u.shape[0] - 1
    no_pen = np.zeros(0)
    if first:
        x_carry[:] = x0
        w_carry[:] = srs_work(srs_coef, 3)
        xb_carry[:] = 0.0
        carry.srs_queued = carry.samples_done = carry.window_filled = carry.windows_closed = 0
        carry.ended = False
        _reset_metrics(met)
        _reset_metrics(wm_carry[0])
        wpen_carry[:] = 0.0
        pen_max[:] = 0.0
        probe_max[:] = -np.inf
    if carry.ended:
        return
    x = _as_state(x_carry)
    # the SRS arrays allocated with their shapes written here, not copied: constant shapes let
    # the compiler unroll the three axes and vectorise the filters (a copy costs 30 %)
    w = np.empty((SRS_STATE + 9, srs_coef.shape[1]))
    w[:] = w_carry
    xb = np.empty((2 + SRS_BLOCK, 3))
    xb[:] = xb_carry
    wpen = wpen_carry.copy()
    wm_arr = wm_carry.copy()
    wm = wm_arr[0]
    nb = carry.srs_queued
    keep = hist.shape[0] == n
    span = window if window > 0 else np.iinfo(np.int64).max
    n_win = 0
    filled = carry.window_filled
    due = -carry.samples_done % snap_every if snap_every > 0 else 0  # the block's first multiple of snap_every
    sums_arr, faces = design_aux(body, iso_pos, bumps)
    body, iso, sums = _values(body, iso, sums_arr[0])
    bound = body.diverge_m
    for k in range(n):
        if not _state_ok(x, bound):
            met.diverged_at = carry.samples_done + k
            carry.ended = True
            break
        if not (met.stop_touched or wm.stop_touched) and (  # no stop touched yet, and a snapshot is due
                filled == 0 if snap_every <= 0 else k == due):
            due += snap_every
            _store(x, snap_x)
            snap_w[:] = w
            snap_xb[:] = xb
            snap_met[0] = met
            snap_wm[0] = wm
            sc = snap_carry[0]
            sc.srs_queued, sc.samples_done, sc.window_filled = nb, carry.samples_done + k, filled
            sc.windows_closed, sc.ended = carry.windows_closed + n_win, False
        k1, f, travel, touching = _rhs_core(
            x, u[k, 0], u[k, 1], u[k, 2], body, iso, iso_pos, bumps, sums, faces,
            (wm.iso_x_m, wm.iso_y_m, wm.iso_comp_m, wm.iso_tension_m), wpen)
        g = _sample_metrics(x, f, travel, touching, body, sums, wm)
        nb = srs_push(w, xb, nb, g)
        if keep:
            hist[k, 0] = g[0]
            hist[k, 1] = g[1]
            hist[k, 2] = g[2]
        if touching:
            wm.stop_touched = True
        if k < u.shape[0] - 1:
            x, touched = _rk4_step(x, k1, u, k, dt, substeps, body, iso, iso_pos, bumps, sums, faces,
                                   no_pen, probes, probe_max)
            if touched:
                wm.stop_touched = True
        filled += 1
        if filled == span:
            n_win = _close_window(met, wm, pen_max, wpen, win_met, win_pen, win_state, x, n_win)
            filled = 0
    carry.samples_done += n if not carry.ended else 0
    carry.windows_closed += n_win
    carry.window_filled = filled
    carry.srs_queued = nb
    if last or carry.ended:
        if filled:
            _close_window(met, wm, pen_max, wpen, win_met, win_pen, win_state, x, n_win)
            carry.windows_closed += 1
            carry.window_filled = 0
        _update_probes(x, probes, probe_max)
        carry.srs_queued = srs_residual(w, xb, nb, n_pad)
        carry.ended = True
    for c in range(3):
        srs_peak[c, :] = w[SRS_STATE + 3 * c + 2]
    _store(x, x_carry)
    w_carry[:] = w
    xb_carry[:] = xb
    wpen_carry[:] = wpen
    wm_carry[0] = wm


@njit(cache=True, inline="always")
def _close_window(met, wm, pen_max, wpen, win_met, win_pen, win_state, x, n_win):
    """Fold window ``n_win`` into the run (:func:`_fold_window`), keep it (and the state ``x``
    it ends on) when ``win_met`` has its row, and start the next; returns the next window's index."""
    _fold_window(met, wm, pen_max, wpen)
    if n_win < win_met.shape[0]:
        win_met[n_win] = wm
        win_pen[n_win, :] = wpen
        _store(x, win_state[n_win])
    _reset_metrics(wm)
    wpen[:] = 0.0
    return n_win + 1


def sweep_batch(u, dt, srs_coef, n_pad, designs, out, window: int = 0, first: bool = True, last: bool = True,
                blocks=None, run=None, snap_every: int = 0):
    """Integrate every design of a padded batch under one input, every sweep metric fused in.

    Parameters
    ----------
    u : numpy.ndarray
        (n_samples, 3) tray acceleration, m/s², tray axes.
    dt : float
        Its sample interval, s.
    srs_coef : numpy.ndarray
        (5, n_freq) the SRS filter bank (:func:`batsusp.analysis.signals.srs_filter_bank`).
    n_pad : int
        Samples of free decay the SRS filters run on after the record.
    designs : Designs
        The batch (first axis the design).
    out : Outputs
        Filled in place, entry d per design (:meth:`Outputs.empty` allocates it).
    window : int
        Samples per window of the per-window metrics (≤ 0: the record is one window); the
        windows are kept when ``out.win_met`` has a column per window, ceil(n_samples / window).
    first, last : bool
        Whether ``u`` starts and ends the input: a long input runs block by block, each block
        continuing from the state the one before left in ``out`` (:func:`_run_design`); a block
        that is not the last ends with the next block's first sample.
    blocks : numpy.ndarray, optional
        (n,) :data:`BLOCK`: per design the samples of ``u`` it integrates in this call, and its
        own ``first``/``last`` (which then replace the arguments); its history rows are those
        samples' rows of ``out.hist_g`` (when kept), its windows go to ``out.win_*`` from row
        ``win_lo``. Default: every design ``u`` whole.
    run : numpy.ndarray, optional
        (k,) int64, the designs this call integrates (default all), spread over numba's threads
        one per thread: the others' outputs are left as they are.
    snap_every : int
        Samples of the record between the snapshots kept until a stop is first touched
        (``out.snap_*``, :func:`_run_design`); ≤ 0: at each window's start.

    Notes
    -----
    A Python wrapper over the compiled :func:`_sweep_batch`, which takes the bundles' fields
    as named arguments: NamedTuples reaching numba's ``prange`` lowering cost ~10 s more cold
    compile (measured: 36 s against 25 s), unpacking them here costs nothing. Designs are
    spread over numba's threads; the kernel releases the GIL, so another Python thread can
    prepare the next batch meanwhile.
    """
    n = designs.x0.shape[0]
    if blocks is None:
        blocks = np.zeros(n, BLOCK)
        blocks["hi"], blocks["first"], blocks["last"] = u.shape[0], first, last
    _sweep_batch(u, dt, srs_coef, n_pad, *designs, *out, window, blocks,
                 np.arange(n, dtype=np.int64) if run is None else np.asarray(run, dtype=np.int64), snap_every)


@njit(cache=True, parallel=True, nogil=True, fastmath=FAST)
def _sweep_batch(u, dt, srs_coef, n_pad, substeps, x0, body, isolators, iso_pos_m, n_iso, bumps, n_bump, probes,
                 n_probe, metrics, srs_peak_g, pen_max_m, probe_max_m, hist_g, win_met, win_pen_m, win_state, state, srs_w,
                 srs_q,
                 carry, open_win, open_pen_m, snap_state, snap_srs_w, snap_srs_q, snap_carry, snap_met, snap_open_win,
                 window, blocks, run, snap_every):
    """:func:`_run_design` for every design d of ``run``, in parallel: the fields of :class:`Designs`
    (``substeps`` … ``n_probe``) and of :class:`Outputs` (``metrics`` … ``snap_open_win``), in their
    order, then ``window``, ``blocks``, ``run`` and ``snap_every``, as :func:`sweep_batch` documents them. Each
    design's slices are cut once, outside its integration loop."""
    for j in prange(run.shape[0]):
        d = run[j]
        nb, npr = n_bump[d], n_probe[d]
        b = blocks[d]
        lo, wl = b.lo, b.win_lo
        n_d = b.hi - lo if b.last else b.hi - lo - 1
        _run_design(u[lo:b.hi], dt, substeps[d], x0[d], body[d], isolators[d], iso_pos_m[d, :n_iso[d]], bumps[d, :nb],
                    srs_coef, n_pad, probes[d, :npr], metrics[d], srs_peak_g[d], pen_max_m[d, :nb],
                    probe_max_m[d, :npr], hist_g[d, lo:lo + n_d], window, win_met[d, wl:], win_pen_m[d, wl:, :nb],
                    win_state[d, wl:], state[d], srs_w[d],
                    srs_q[d], carry[d], open_win[d:d + 1], open_pen_m[d, :nb], snap_state[d], snap_srs_w[d],
                    snap_srs_q[d], snap_carry[d:d + 1], snap_met[d:d + 1], snap_open_win[d:d + 1], b.first, b.last,
                    snap_every)


sweep_batch.kernel = _sweep_batch  # the compiled function behind the wrapper (cache_is_warm reads it)
