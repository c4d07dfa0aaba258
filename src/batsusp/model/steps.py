"""Step control: the fewest RK4 substeps per input sample that keep ω·h under a bound.

Fixed-step RK4 is stable for ω·h up to 2.83 on an undamped mode, but accurate only well
below that. A stiff bump stop (a 1e9 N/m linear stop, or a silicone stack near its rated
strain) raises the highest frequency the integrator meets far above the isolators' modes, and
a step sized for the isolators then gives peaks that a finer step contradicts, or diverges.
Before integrating, :func:`stiffest_mode` linearises a design (isolators, every stop engaged
at its tangent stiffness, with the element masses of the damping law) and :func:`plan_steps`
turns its highest frequency into substeps: ``ceil(ω_max·dt / OMEGA_H_MAX)``.

The bound :data:`OMEGA_H_MAX` comes from the convergence study in
``benchmarks/convergence.py`` (table in ``benchmarks/README.md``): at it, peaks, travel,
strain and SRS of the shipped configs and of stiff linear stops stay within 1 % of a 4× finer
step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.units import IN_M
from . import geometry, kernel

#: the largest ω·h (highest linearised angular frequency × RK4 step) a verdict accepts; the
#: convergence study (benchmarks/README.md, "Step control") justifies it
OMEGA_H_MAX = 0.6


@dataclass(frozen=True)
class StiffestMode:
    """The highest angular frequency (rad/s) the integrator must resolve, and what sets it."""

    omega_rad_s: float
    what: str


def _damping_factor(zeta: float) -> float:
    """|λ|/ω of a mode of damping ratio ζ: 1 when underdamped, ζ + √(ζ² − 1) past critical."""
    return 1.0 if zeta <= 1.0 else zeta + math.sqrt(zeta * zeta - 1.0)


def _stop_tangent(design, arrays):
    """Per bump element: tangent stiffness (N/m) at the stiffest point it is rated to reach —
    a linear stop's k; a silicone stack's dF/de at its rated strain (Eq 4-7 in metres) — and
    a name for messages."""
    bumps = arrays.bumps
    k = np.zeros(bumps.shape[0])
    names = [""] * bumps.shape[0]
    for g, rows in arrays.group_rows.items():
        b = design.bumps[g]
        a1, a2, a3 = bumps["a1_n_m"][rows], bumps["a2_n_m2"][rows], bumps["a3_n_m3"][rows]
        if b.is_linear:
            k[rows] = a1
            label = f"a {b.stiffness_n_m:.3g} N/m linear stop ({g})"
        else:
            e = b.material.max_strain_frac * bumps["thickness_m"][rows]
            k[rows] = a1 + 2.0 * a2 * e + 3.0 * a3 * e * e
            label = f"the {b.material.name} stop ({g}) at its rated {100 * b.material.max_strain_frac:.0f} % strain"
        for r in rows:
            names[r] = label
    return k, names


def _jacobian(pos, axis):
    """Rows J with δ_axis = J·[D, θ] to first order (δ = D + θ × r) for body points ``pos``."""
    j = np.zeros((pos.shape[0], 6))
    j[:, axis] = 1.0
    x, y, z = pos[:, 0], pos[:, 1], pos[:, 2]
    # (θ × r)_x = θy z − θz y, (θ × r)_y = θz x − θx z, (θ × r)_z = θx y − θy x
    if axis == 0:
        j[:, 4], j[:, 5] = z, -y
    elif axis == 1:
        j[:, 5], j[:, 3] = x, -z
    else:
        j[:, 3], j[:, 4] = y, -x
    return j


_LARGEST_W2: dict = {}  # key of (isolators[, one face's stops]) -> largest ω² (rad²/s²) of its 6×6 modes


def _largest_w2(keys, m, inertia, k_axes, iso_pos, bump_pos, faces, k_stop) -> None:
    """Fill :data:`_LARGEST_W2` for ``keys``: the isolators' 6×6 stiffness (the larger of the
    compression and tension stiffness vertically), plus a face's stops at their tangent
    stiffness, mass-scaled; the largest eigenvalue of each."""
    if len(_LARGEST_W2) > 100_000:
        _LARGEST_W2.clear()
    inv_sqrt_m = 1.0 / np.sqrt(np.array([m, m, m, *inertia]))
    k_iso = np.zeros((6, 6))
    for a in range(3):
        jac = _jacobian(iso_pos, a)
        k_iso += k_axes[a] * jac.T @ jac
    mats = []
    for key in keys:
        if key[1] is None:
            mats.append(k_iso)
            continue
        rows = np.array(faces[key[1]])
        jac = _jacobian(bump_pos[rows], geometry.FACE_NORMAL[key[1]][0])
        mats.append(k_iso + (jac.T * k_stop[rows]) @ jac)
    scaled = np.array(mats) * inv_sqrt_m[None, :, None] * inv_sqrt_m[None, None, :]
    for key, w2 in zip(keys, np.linalg.eigvalsh(scaled)[:, -1]):
        _LARGEST_W2[key] = float(w2)


def stiffest_mode(design, arrays) -> StiffestMode:
    """The highest linearised angular frequency of ``design`` compiled as ``arrays``.

    Parameters
    ----------
    design : batsusp.model.design.Design
    arrays : batsusp.model.design.DesignArrays
        Its compiled kernel arrays (one stiffness set).

    Returns
    -------
    StiffestMode
        ``omega_rad_s`` the largest of: the 6×6 modes of the isolators alone (the larger of the
        compression and tension stiffness vertically); the 6×6 modes with the stops of one face
        engaged at their tangent stiffness, face by face (opposite faces cannot both touch);
        and each element alone, √(k/m_e) with the element masses of the damping law (m/n for
        an isolator, m/points for a stop element, Eq 4-8), scaled by ζ + √(ζ² − 1) where an
        element is overdamped. ``what`` names the element or modes that set it.

    Notes
    -----
    The linearisation is that of :func:`batsusp.analysis.signals.linear_matrices` (δ = D + θ × r),
    with the stops added; see docs/model.md §6 for the integrator it guards.
    """
    m = design.mass_kg
    inertia = arrays.inertia_kg_m2
    iso = arrays.isolators
    k_axes = (float(iso["k_x_n_m"]), float(iso["k_y_n_m"]), float(max(iso["k_comp_n_m"], iso["k_tension_n_m"])))
    iso_key = (m, inertia.tobytes(), k_axes, arrays.iso_pos_m.tobytes())
    k_stop, stop_names = _stop_tangent(design, arrays)
    bump_pos = arrays.bump_pos_m
    faces: dict = {}
    for j, (face, _) in enumerate(arrays.bump_labels):
        faces.setdefault(face, []).append(j)
    # a face's largest eigenvalue depends on the isolators and that face's stops alone, and a
    # sweep repeats each in thousands of designs: memoised, the eigenproblems leave the sweep's
    # Python budget (benchmarks/README.md, end to end)
    keys = [(iso_key, None)] + [(iso_key, face, bump_pos[rows].tobytes(), k_stop[rows].tobytes())
                                for face, rows in faces.items()]
    labels = ["the isolators' 6×6 modes"] + [stop_names[rows[0]] for rows in faces.values()]
    missing = [key for key in keys if key not in _LARGEST_W2]
    if missing:
        _largest_w2(missing, m, inertia, k_axes, arrays.iso_pos_m, bump_pos, faces, k_stop)
    w2 = np.array([_LARGEST_W2[key] for key in keys])
    best = int(np.argmax(w2))
    omega, what = float(np.sqrt(max(w2[best], 0.0))), labels[best]
    # elements alone, with their damping (an overdamped element's fast root is above ω)
    m_iso = m / arrays.iso_pos_m.shape[0]
    for mode in kernel.ISO_MODES:
        k, _, c_high, _ = kernel.iso_mode(iso, mode)
        if k > 0:
            zeta = c_high / (2.0 * math.sqrt(m_iso * k))
            w = math.sqrt(k / m_iso) * _damping_factor(zeta)
            if w > omega:
                omega, what = w, "an isolator element"
    for g, rows in arrays.group_rows.items():
        m_e = m / len(design.bumps[g].points)
        r = rows[0]  # a group's elements share k, c and mass
        k = k_stop[r]
        if k > 0:
            zeta = arrays.bumps[r]["c_n_s_m"] / (2.0 * math.sqrt(m_e * k))
            w = math.sqrt(k / m_e) * _damping_factor(zeta)
            if w > omega:
                omega, what = w, stop_names[r]
    return StiffestMode(omega, what)


def stiffest_modes(designs, arrays) -> list[StiffestMode]:
    """:func:`stiffest_mode` of many designs, equal to calling it on each, computed once per
    distinct stiff element set: designs whose arrays share the isolator arrays (as
    :func:`batsusp.model.design.compile_designs` shares them) and whose stop groups agree in all but
    their engage fraction, which no mode depends on, share one mode (a chunk of the 16k inline
    space has 16 such sets in its 256 designs).

    Parameters
    ----------
    designs : list of batsusp.model.design.Design
    arrays : list of batsusp.model.design.DesignArrays
        Their compiled arrays, one stiffness set.

    Returns
    -------
    list of StiffestMode
        One per design, in order.
    """
    memo: dict = {}  # every design and its arrays (and so every id() in a key) live through this call
    out = []
    for d, a in zip(designs, arrays):
        key = (id(a.body), id(a.isolators), id(a.iso_pos_m), d.mass_kg, tuple(d.size_m),
               tuple((g, id(b.material), tuple(b.points), b.stiffness_n_m, b.zeta, b.sheets, b.sheet_thickness_m,
                      b.area_m2) for g, b in d.bumps.items()))
        mode = memo.get(key)
        if mode is None:
            mode = memo[key] = stiffest_mode(d, a)
        out.append(mode)
    return out


@dataclass(frozen=True)
class StepPlan:
    """RK4 substeps per input sample for one design under one input, and what they give."""

    substeps: int
    omega_h: float  # ω_max · dt / substeps
    warning: str | None  # set when an explicit substeps breaks OMEGA_H_MAX


def substeps_needed(omega_rad_s: float, dt_s: float, omega_h_max: float = OMEGA_H_MAX) -> int:
    """The fewest substeps n with ω·dt/n ≤ ``omega_h_max`` (at least 1)."""
    return max(1, int(math.ceil(omega_rad_s * dt_s / omega_h_max - 1e-12)))


def plan_steps(design, arrays, dt_s: float, omega_h_max: float = OMEGA_H_MAX, mode: StiffestMode | None = None) -> StepPlan:
    """Substeps for ``design`` (compiled as ``arrays``) at input step ``dt_s`` (s).

    ``design.substeps`` ``"auto"`` takes :func:`substeps_needed`; an integer is kept, and
    when it breaks the bound the plan carries the warning that becomes a reason in the verdict
    ("step too coarse for a 1e+09 N/m linear stop (top): ω·h = 1.2 > 0.6; use substeps ≥ 3").
    ``mode``: the design's :func:`stiffest_mode` when the caller has it (it depends on the
    design and stiffness set, not on the input).
    """
    if mode is None:
        mode = stiffest_mode(design, arrays)
    need = substeps_needed(mode.omega_rad_s, dt_s, omega_h_max)
    if design.substeps == "auto":
        n = need
    else:
        n = int(design.substeps)
    omega_h = mode.omega_rad_s * dt_s / n
    warning = None
    if n < need:
        warning = (f"step too coarse for {mode.what}: ω·h = {omega_h:.2g} > {omega_h_max:g}; "
                   f"use substeps ≥ {need} (or auto)")
    return StepPlan(n, omega_h, warning)


#: a feasible run with stop contact is run again at STEP_CHECK_FACTOR × its substeps; its verdict
#: stands only if no metric moves by more than STEP_CHECK_TOL on the scale of its limit
STEP_CHECK_FACTOR = 4
STEP_CHECK_TOL = 0.02


def step_difference(a: dict, b: dict, strain_limits: dict | None = None) -> tuple[float, str]:
    """The largest difference between two metric rows of one design (``b`` the finer run), each
    metric on the scale of the limit the verdict holds it to, and the metric it is in.

    Peaks relative to the largest of the three axes; the maximax SRS (every frequency) relative
    to its largest value over the axes; isolator travel in fractions of rated travel; wall
    margins relative to the clearance; silicone strain relative to the rated strain
    (``strain_limits[group]``, default 0.6). Used by the
    sweep's step check and by the convergence study (benchmarks/convergence.py), so that both
    judge convergence alike. A diverged run differs infinitely.
    """
    if a["diverged"] or b["diverged"]:
        return float("inf"), "diverged"
    errs = [(0.0, "")]
    peak = max(max(b[f"peak_accel_{x}_g"] for x in "xyz"), 1e-300)
    srs = max(max(float(np.max(b[f"srs_{x}_g"])) for x in "xyz"), 1e-300)
    for x in "xyz":
        errs.append((abs(a[f"peak_accel_{x}_g"] - b[f"peak_accel_{x}_g"]) / peak, f"peak_accel_{x}_g"))
        errs.append((float(np.max(np.abs(np.asarray(a[f"srs_{x}_g"]) - np.asarray(b[f"srs_{x}_g"])))) / srs,
                     f"srs_{x}_g"))
    for m in ("shear", "roll", "comp", "tension"):
        errs.append((abs(a[f"max_iso_{m}_frac"] - b[f"max_iso_{m}_frac"]), f"max_iso_{m}_frac"))
    for g in geometry.GROUPS:
        errs.append((abs(a[f"min_clearance_{g}_in"] - b[f"min_clearance_{g}_in"]) / a[f"clearance_{g}_in"],
                     f"min_clearance_{g}_in"))
        sa, sb, limit = a[f"max_bump_strain_{g}"], b[f"max_bump_strain_{g}"], (strain_limits or {}).get(g, 0.6)
        if sb == sb:  # a silicone group (NaN for none or linear)
            errs.append((abs(sa - sb) / limit, f"max_bump_strain_{g}"))
    err, where = max(errs)
    return (float("inf"), where) if not np.isfinite(err) else (float(err), where)


def step_check_reason(design, coarse: dict, fine: dict, substeps: int, fine_feasible: bool,
                      fine_reasons: str) -> tuple[float, str | None]:
    """The step check's judgement of one feasible run against its rerun at
    ``STEP_CHECK_FACTOR`` × ``substeps``, for the sweep and ``simulate`` alike.

    ``coarse`` and ``fine`` are the two runs' metric rows (:func:`step_difference` reads them);
    ``fine_feasible`` and ``fine_reasons`` the finer run's verdict. Returns ``(diff, reason)``:
    the largest change on its limit's scale, and why the run is not feasible (None when it
    stays feasible): a change above ``STEP_CHECK_TOL``, or a finer run over a limit.
    """
    limits = {g: b.material.max_strain_frac for g, b in design.bumps.items() if not b.is_linear}
    diff, where = step_difference(coarse, fine, limits)
    if diff > STEP_CHECK_TOL:
        return diff, (f"not converged in the step: {where} moves by {100 * diff:.1f} % (of its limit's scale) at "
                      f"{STEP_CHECK_FACTOR}× the substeps (stiff or repeated stop contact)")
    if not fine_feasible:  # within the tolerance, but over a limit at the finer step
        return diff, (f"not converged in the step: feasible at {substeps} substeps, not at "
                      f"{STEP_CHECK_FACTOR * substeps} ({fine_reasons})")
    return diff, None


# --------------------------------------------------------------------------- the check on a long record

#: a record at least this long (s) is step-checked on stretches around its largest responses,
#: not whole (every shipped shock record is shorter: its check is the whole record)
STRETCH_MIN_RECORD_S = 10.0
#: each stretch starts this long (s) before the window of a metric's largest value: five decay
#: times 1/(ζω) of a 5 %-damped 3 Hz mode, below every isolator mode, so that an error the coarse
#: step made before the stretch has decayed to under 1 % of itself when the largest value comes
STRETCH_LEAD_S = 2.5
#: and ends this long (s) after it (the finer run's largest value may fall a little later)
STRETCH_TAIL_S = 0.5


def check_stretches(window_max, window_s: float) -> list[tuple[int, int]]:
    """The stretches a long record's step check reruns: for each metric (a column of
    ``window_max``, the per-window maxima, larger is worse), the windows from
    :data:`STRETCH_LEAD_S` before the window of its largest value to :data:`STRETCH_TAIL_S`
    after it; overlapping stretches merged. Returns ``(first window, end window)`` pairs
    (end exclusive), in order.

    >>> import numpy as np
    >>> w = np.zeros((400, 2)); w[100, 0] = 1.0; w[110, 1] = 2.0; w[300, 0] = 0.5
    >>> check_stretches(w, 0.05)
    [(50, 121)]
    """
    wm = np.asarray(window_max, dtype=float).reshape(len(window_max), -1)
    lead, tail = int(math.ceil(STRETCH_LEAD_S / window_s)), int(math.ceil(STRETCH_TAIL_S / window_s))
    spans = sorted({(max(0, int(k) - lead), min(wm.shape[0], int(k) + tail + 1))
                    for k in np.nanargmax(np.where(np.isfinite(wm), wm, -np.inf), axis=0)})
    merged: list[list[int]] = []
    for a, b in spans:
        if merged and a <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    return [(a, b) for a, b in merged]


def _stretch_row(design, iso_extremes, corner_extremes, strain_by_group, peak_accel_g, diverged: bool) -> tuple[dict, dict]:
    """(the metric row :func:`step_difference` reads, the verdict) of a run's extremes over its
    checked stretches: the design's physical limits only (the requirements judge statistics of
    the whole record, which a stretch does not have); the SRS is not compared on a stretch (no
    requirement judges the SRS of a vibration, and a stretch has no residual)."""
    import dataclasses

    from .feasibility import verdict

    v = verdict(dataclasses.replace(design, requirements=None), iso_extremes, corner_extremes, strain_by_group,
                diverged_at_s=0.0 if diverged else None)
    row = {"diverged": diverged}
    for i, x in enumerate("xyz"):
        row[f"peak_accel_{x}_g"] = float(peak_accel_g[i])
        row[f"srs_{x}_g"] = np.zeros(1)
    for m in ("shear", "roll", "comp", "tension"):
        row[f"max_iso_{m}_frac"] = v["max_iso_frac"][m]
    for g in geometry.GROUPS:
        row[f"min_clearance_{g}_in"] = v["min_clearance_in"][g]
        row[f"clearance_{g}_in"] = design.clearance_m[g] / IN_M
        s = strain_by_group.get(g)
        row[f"max_bump_strain_{g}"] = float("nan") if s is None else s
    return row, v


def stretch_check_reason(design, coarse: tuple, fine: tuple, substeps: int) -> tuple[float, str | None]:
    """:func:`step_check_reason` of a long record's stretches: ``coarse`` and ``fine`` are
    ``(iso_extremes, corner_extremes, strain_by_group, peak_accel_g, diverged)`` of the run and
    of its rerun at ``STEP_CHECK_FACTOR`` × ``substeps`` over the same stretches, the rerun
    starting from the run's own state at each stretch's start. The finer run's verdict counts
    only against the coarse one's over the same stretches (a limit the stretches cross at the
    finer step and not at the run's own)."""
    row_c, v_c = _stretch_row(design, *coarse)
    row_f, v_f = _stretch_row(design, *fine)
    return step_check_reason(design, row_c, row_f, substeps, v_f["feasible"] or not v_c["feasible"],
                             "; ".join(v_f["reasons"]))


def fold_extremes(a: tuple, b: tuple) -> tuple:
    """The extremes of two stretches of one run: each ``(iso (4,), corner (6,) max δx, min δx,
    …, strain {group: max or None}, peaks (3,), diverged)``, the tuple
    :func:`stretch_check_reason` and the streamed whole test (``exposure: full``) fold."""
    corner = np.where(np.arange(6) % 2 == 0, np.maximum(a[1], b[1]), np.minimum(a[1], b[1]))
    strain = {g: None if v is None else max(v, b[2][g]) for g, v in a[2].items()}
    return np.maximum(a[0], b[0]), corner, strain, np.maximum(a[3], b[3]), a[4] or b[4]
