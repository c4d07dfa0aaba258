"""Long vibration tests judged in the frequency domain: an input's spectrum, a record's statistics,
and the verdicts of the linear answer (random: :mod:`batsusp.analysis.random_vibration`; sine:
:mod:`batsusp.analysis.sine`; the system: :mod:`batsusp.analysis.linear`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.errors import BatsuspError
from ..core.units import IN_M
from ..inputs.tray import psd_at
from ..model.design import stiffness_set_for
from ..model.geometry import GROUPS
from .linear import AXES, LinearSystem, linear_system
from .random_vibration import peak_factor, random_response, trapezoid_weights
from .sine import sine_response

# --------------------------------------------------------------------------- a test input's spectrum

#: analysis lines per octave of the frequency method (a 5 % damped mode's half-power band 2ζf
#: spans 14 of them)
_LINES_PER_OCTAVE = 96
#: the 1/3-octave band of the isolation metric (as :func:`batsusp.analysis.signals.isolation_at`)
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

    Reads ``inp.meta``: a named standard (:func:`batsusp.inputs.standards.standard_input`: random
    PSD, sine sweep or dwell on its axis, exposure the standard's full test per axis) or a
    generator (``random``: its breakpoints over ``length_s``; ``sine``: one line;
    ``swept_sine``: lines over its band at its amplitude). ``meta['scale']`` multiplies the
    amplitudes (the PSD by its square).

    Examples
    --------
    >>> from batsusp.inputs.records import load_input
    >>> s = input_spectrum(load_input({"standard": "gb38031-2025-random", "axis": "z", "length_s": 4}))
    >>> s.kind, s.duration_s / 3600, float(s.freq_hz[0]), float(s.freq_hz[-1]), bool((s.level[:, :2] == 0).all())
    ('random', 12.0, 5.0, 200.0, True)
    """
    from ..inputs.records import has_spectrum

    if not has_spectrum(inp):
        return None
    meta = inp.meta
    scale = float(meta.get("scale", 1.0))
    if "standard" in meta:
        from ..inputs.standards import profile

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


#: samples :func:`record_statistics` reduces at a time
_STATS_BLOCK = 1 << 16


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
        σ · :func:`peak_factor` (ν₀, ``duration_s``).
    """
    x = np.asarray(accel_g, dtype=float)
    n, mean = x.shape[0], x.mean(axis=0)
    squares, slopes = np.zeros(x.shape[1:]), np.zeros(x.shape[1:])
    for a in range(0, n, _STATS_BLOCK):  # a block at a time: a 40-min record's temporaries were GBs
        part = x[a:a + _STATS_BLOCK + 1] - mean  # one row more: the difference across the cut
        squares += (part[:_STATS_BLOCK] ** 2).sum(axis=0)
        slopes += (np.diff(part, axis=0) ** 2).sum(axis=0)
    sigma = np.sqrt(squares / n)
    rate = np.sqrt(slopes / (n - 1) if n > 1 else np.full(x.shape[1:], np.nan)) * sample_rate_hz
    with np.errstate(divide="ignore", invalid="ignore"):
        nu0 = np.where(sigma > 0, rate / (2 * np.pi * sigma), 0.0)
    return {"response_grms_g": sigma, "nu0_hz": nu0, "expected_peak_accel_g": sigma * peak_factor(nu0, duration_s)}


def _band_ratio_db(f, s_out, s_in, at_hz: float):
    """10·log10 of ∫S_out / ∫S_in over the 1/3-octave band around ``at_hz`` (trapezoid on the lines).

    ``s_out`` (n, nf, 3), ``s_in`` (nf, 3): (n, 3) dB; NaN where the input has no power there.
    For a single line (a dwell) its own ratio, if it lies in the band.
    """
    lo, hi = at_hz * 2 ** (-_ISOLATION_BAND_OCTAVE / 2), at_hz * 2 ** (_ISOLATION_BAND_OCTAVE / 2)
    band = (f >= lo) & (f <= hi)
    if not band.any():
        return np.full((s_out.shape[0], 3), np.nan)
    w = trapezoid_weights(f[band]) if band.sum() > 1 else np.ones(1)
    p_in = s_in[band].T @ w
    p_out = s_out[:, band, :].transpose(0, 2, 1) @ w
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(p_in > 0, 10 * np.log10(p_out / np.where(p_in > 0, p_in, 1.0)), np.nan)


#: the reason a design whose linear answer does not hold (:func:`batsusp.analysis.linear.linear_valid`) is refused
NOT_LINEAR_REASON = ("frequency method: not linear (an expected peak passes the damping breakpoint or a stop's "
                     "engage distance, or puts an isolator in tension); use method: auto or time")


def _linear_answer(designs: list, spectrum: Spectrum, isolation_hz: float, system: LinearSystem | None) -> dict:
    """What the verdicts read of the designs' linear response and limits, as arrays over the designs.

    ``peak``, ``grms`` (n, 3) (grms NaN for a sine); ``iso_db`` (n, 3) at ``isolation_hz``;
    ``req_db`` (n, 3) at each design's requirements' ``isolation_hz`` (``iso_db`` without
    requirements); ``iso`` (n, 4) the isolator extremes the verdict takes (|δx|, |δy|, s, −s);
    ``corner`` (n, 3) the corners' peak |δ| per axis; ``valid`` (n,) :func:`linear_valid`;
    ``travel`` (n, 4), ``clearance`` (n, 4) and ``shear_axis`` (n,) of the LinearSystem. A
    config's stiffness (shock on some designs) is one system per stiffness set, the arrays in
    the designs' order.
    """
    sets = [stiffness_set_for(d, "vibration") for d in designs]
    if system is None and len(set(sets)) > 1:
        by = {st: [i for i, s in enumerate(sets) if s == st] for st in dict.fromkeys(sets)}
        parts = {st: _linear_answer([designs[i] for i in idx], spectrum, isolation_hz, None) for st, idx in by.items()}
        some = next(iter(parts.values()))
        out = {k: np.empty((len(designs), *v.shape[1:]), dtype=v.dtype) for k, v in some.items()}
        for st, idx in by.items():
            for k, v in parts[st].items():
                out[k][idx] = v
        return out
    system = system if system is not None else linear_system(designs, sets[0])
    if spectrum.kind == "random":
        res = random_response(system, spectrum.freq_hz, spectrum.level, spectrum.duration_s)
        stat, s_out, s_in = "expected_peak", res["response_psd_g2_hz"], spectrum.level
        peak = np.column_stack([res[f"expected_peak_accel_{a}_g"] for a in AXES])
        grms = np.column_stack([res[f"response_grms_{a}"] for a in AXES])
    else:
        res = sine_response(system, spectrum.freq_hz, spectrum.level)
        stat, s_out, s_in = "max_amplitude", res["accel_amplitude_g"] ** 2, spectrum.level**2
        peak = np.column_stack([res[f"max_accel_amplitude_{a}_g"] for a in AXES])
        grms = np.full_like(peak, np.nan)
    iso_db = _band_ratio_db(spectrum.freq_hz, s_out, s_in, isolation_hz)
    req_db = iso_db.copy()
    at_hz = [d.requirements.isolation_hz if d.requirements is not None else isolation_hz for d in designs]
    for f in set(at_hz) - {isolation_hz}:
        mine = np.array([h == f for h in at_hz])
        req_db[mine] = _band_ratio_db(spectrum.freq_hz, s_out, s_in, f)[mine]
    sh = system.shear_axis == 0
    iso = np.column_stack([np.where(sh, res[f"iso_shear_{stat}_m"], res[f"iso_roll_{stat}_m"]),
                           np.where(sh, res[f"iso_roll_{stat}_m"], res[f"iso_shear_{stat}_m"]),
                           res[f"iso_comp_{stat}_m"], res[f"iso_tension_{stat}_m"]])
    corner = np.column_stack([res[f"corner_{stat}_{a}_m"] for a in AXES])
    return {"peak": peak, "grms": grms, "iso_db": iso_db, "req_db": req_db, "iso": iso, "corner": corner,
            "valid": res["linear_valid"], "travel": system.travel_m, "clearance": system.clearance_m,
            "shear_axis": system.shear_axis}


def verdicts(designs, inp, spectrum: Spectrum | None = None, isolation_hz: float = 35.0,
             system: LinearSystem | None = None) -> list[dict]:
    """The frequency method's verdict on each design under one vibration input.

    Parameters
    ----------
    designs : sequence of Design
    inp : batsusp.inputs.records.TrayInput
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
        ``verdict`` (:func:`batsusp.model.feasibility.verdict` of the expected peaks, random, or the
        largest steady-state amplitudes, sine, with the design's requirements); ``method``
        ``'frequency'``; ``linear_valid`` (:func:`linear_valid`); per axis (3,) arrays
        ``peak_accel_g`` (the expected peak or the largest amplitude), ``expected_peak_accel_g``,
        ``response_grms_g`` (NaN for a sine), ``isolation_db`` at ``isolation_hz``.

    Notes
    -----
    The expected peaks enter the verdict as symmetric extremes: an isolator's ±peak along x
    and y, s = D_static ± peak in z, a corner's ±peak along each axis; stops stay unengaged,
    so silicone strain is 0. Where :func:`linear_valid` is false the linear answer does not
    hold and the verdict says so as a reason (:data:`NOT_LINEAR_REASON`); method ``auto`` runs
    the time domain for exactly those designs instead. :func:`verdict_columns` gives the same
    verdicts as columns (what a sweep's rows read).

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
    from ..model.feasibility import verdict
    from ..model.requirements import Response

    designs = list(designs)
    spectrum = _spectrum_of(inp, spectrum)
    ans = _linear_answer(designs, spectrum, isolation_hz, system)
    peak, grms, iso, corner, valid = ans["peak"], ans["grms"], ans["iso"], ans["corner"], ans["valid"]
    out = []
    for i, d in enumerate(designs):
        strain = {g: (None if b.is_linear else 0.0) for g, b in d.bumps.items()}
        cx, cy, cz = corner[i]
        response = Response("vibration", random=spectrum.kind == "random", peak_accel_g=peak[i],
                            isolation_db=ans["req_db"][i], response_grms_g=grms[i])
        v = verdict(d, tuple(iso[i]), (cx, -cx, cy, -cy, cz, -cz), strain, response=response)
        if not valid[i]:
            v["reasons"].append(NOT_LINEAR_REASON)
            v["feasible"] = False
        out.append({"verdict": v, "method": "frequency", "linear_valid": bool(valid[i]), "peak_accel_g": peak[i],
                    "expected_peak_accel_g": peak[i], "response_grms_g": grms[i], "isolation_db": ans["iso_db"][i]})
    return out


def _spectrum_of(inp, spectrum: Spectrum | None) -> Spectrum:
    spectrum = spectrum or input_spectrum(inp)
    if spectrum is None:
        raise BatsuspError(f"input {inp.name}: the frequency method needs a vibration input given by its spectrum")
    return spectrum


#: the walls of :func:`batsusp.model.feasibility.verdict`'s clearances, in its order: (wall,
#: column of the LinearSystem's ``clearance_m``, corner axis); with symmetric extremes ±c
#: every wall's margin is its clearance less the corners' peak c along its axis
_VERDICT_WALLS = (("front", 0, 0), ("back", 0, 0), ("right", 1, 1), ("left", 1, 1), ("bottom", 3, 2), ("top", 2, 2))


def verdict_columns(designs, inp, spectrum: Spectrum | None = None, isolation_hz: float = 35.0,
                    system: LinearSystem | None = None) -> dict:
    """:func:`verdicts` as columns: the same verdicts, judged as arrays over the designs.

    Parameters
    ----------
    designs, inp, spectrum, isolation_hz, system
        As :func:`verdicts`.

    Returns
    -------
    dict
        Per design (n,) arrays ``linear_valid``, ``collision``, ``bottom_out``, ``feasible``
        (bool), ``max_iso_frac`` and ``min_clearance_in`` (group → (n,) float, the verdict's
        keys), ``max_bump_strain`` (group → (n,) float: 0 for a silicone stop, NaN for a
        linear one or none); (n, 3) ``peak_accel_g`` (also ``expected_peak_accel_g``),
        ``response_grms_g``, ``isolation_db``; lists ``reasons`` (each design's list of
        strings), ``meets_requirements`` and ``requirement_margins`` (None for a design
        without requirements).

    Notes
    -----
    The rules of :func:`batsusp.model.feasibility.verdict` for a run that did not diverge and
    has no step plan, with the numbers of :func:`verdicts`: the static rules, a non-finite
    metric, bottom-out, collision and silicone strain over the rated strain (the stops stay
    unengaged: strain 0), the requirements, and :data:`NOT_LINEAR_REASON`, each reason in the
    order and words :func:`verdicts` gives (``tests/test_frequency_rows.py`` holds them equal).
    The numbers are the same floating-point operations, so the columns are bit for bit the
    verdicts' values. The rules and texts that need a design's parts (static rules,
    requirements) are per design; the dynamic checks are arrays.

    Examples
    --------
    >>> from batsusp import design_from_config, load_config, load_input
    >>> e = design_from_config(load_config("stacked_E"))
    >>> inp = load_input({"type": "random", "axis": "z", "freq_hz": [5, 200], "psd_g2_hz": [3e-4, 3e-4], "length_s": 1})
    >>> cols = verdict_columns([e, e], inp)
    >>> cols["feasible"].tolist(), cols["reasons"][0] == verdicts([e], inp)[0]["verdict"]["reasons"]
    ([False, False], True)
    """
    from ..model.feasibility import (
        bottom_out_reason,
        collision_reason,
        context_rules,
        group_rules,
        non_finite_reason,
        strain_reason,
    )
    from ..model.requirements import Response, evaluate, silicone_area_in2

    designs = list(designs)
    spectrum = _spectrum_of(inp, spectrum)
    ans = _linear_answer(designs, spectrum, isolation_hz, system)
    n = len(designs)
    travel, iso, corner, sh = ans["travel"], ans["iso"], ans["corner"], ans["shear_axis"] == 0
    # the isolator modes in the verdict's order: the tray axes' (x, y), compression, tension
    fracs = np.column_stack([iso[:, 0] / travel[:, 0], iso[:, 1] / travel[:, 1],
                             np.maximum(iso[:, 2], 0.0) / travel[:, 2], np.maximum(iso[:, 3], 0.0) / travel[:, 3]])
    modes = {"shear": np.where(sh, fracs[:, 0], fracs[:, 1]), "roll": np.where(sh, fracs[:, 1], fracs[:, 0]),
             "comp": fracs[:, 2], "tension": fracs[:, 3]}
    walls = np.column_stack([(ans["clearance"][:, c] - corner[:, a]) / IN_M for _, c, a in _VERDICT_WALLS])
    clearance = {}
    for g, cols in (("x", (0, 1)), ("y", (2, 3)), ("bottom", (4,)), ("top", (5,))):
        least = np.full(n, np.inf)
        for c in cols:  # min(least, wall) as the verdict takes it: a NaN wall leaves the least
            least = np.where(walls[:, c] < least, walls[:, c], least)
        clearance[g] = least
    bottom, collide = fracs >= 1.0, walls <= 0.0
    unfinite, unfinite_walls = ~np.isfinite(fracs), ~np.isfinite(walls)
    nonfinite = (unfinite.any(axis=1) | unfinite_walls.any(axis=1)).tolist()
    strain = {g: np.full(n, np.nan) for g in GROUPS}
    random, valid = spectrum.kind == "random", ans["valid"].tolist()
    reasons, meets, margins = [], [], []
    order = {True: ("shear", "roll", "comp", "tension"), False: ("roll", "shear", "comp", "tension")}
    wall_names = [w for w, *_ in _VERDICT_WALLS]
    # the static rules once per part they read (feasibility.context_rules, group_rules: the
    # isolator, mass, count, assembly, bay, clearances and box; each stop group): a chunk's
    # designs share their parts (Space.designs)
    # the dynamic reasons, column by column into each design's list (bottom-out per mode in the
    # verdict's order, then collision per wall): the texts of feasibility.verdict
    dynamic: list = [[] for _ in range(n)]
    shear_first = sh.tolist()
    for k in range(4):
        for i in np.flatnonzero(bottom[:, k]).tolist():
            dynamic[i].append(bottom_out_reason(order[shear_first[i]][k], float(fracs[i, k])))
    for k, wall in enumerate(wall_names):
        for i in np.flatnonzero(collide[:, k]).tolist():
            dynamic[i].append(collision_reason(wall, float(walls[i, k])))
    memo: dict = {}
    for i, d in enumerate(designs):
        context = (id(d.isolator), d.mass_kg, len(d.iso_points), d.assembly, d.isolator_bay_m, id(d.clearance_m),
                   d.size_m)
        why = memo.get(context)
        if why is None:
            why = memo[context] = [text for _, text in context_rules(d)]
        why = list(why)
        silicone = []
        for g, b in d.bumps.items():
            got = memo.get((context, g, id(b)))
            if got is None:  # the group's static reasons, and its rated strain (None: a linear stop)
                got = memo[(context, g, id(b))] = ([text for _, text in group_rules(d, g)],
                                                   None if b.is_linear else b.material.max_strain_frac)
            why += got[0]
            if got[1] is not None:
                silicone.append((g, got[1]))
        if nonfinite[i]:
            names = order[shear_first[i]]
            why.append(non_finite_reason([f"max_iso_{names[k]}_frac" for k in np.flatnonzero(unfinite[i])]
                                         + [f"min_clearance_{wall_names[k]}_in" for k in np.flatnonzero(unfinite_walls[i])]))
        why += dynamic[i]
        for g, limit in silicone:
            strain[g][i] = 0.0  # the stops stay unengaged
            if 0.0 > limit:
                why.append(strain_reason(g, 0.0, limit))
        if d.requirements is not None:
            response = Response("vibration", random=random, peak_accel_g=ans["peak"][i], isolation_db=ans["req_db"][i],
                                response_grms_g=ans["grms"][i])
            m, failed = evaluate(d.requirements, response, silicone_area_in2(d))
            meets.append(not failed)
            margins.append(m)
            why += failed
        else:
            meets.append(None)
            margins.append(None)
        if not valid[i]:
            why.append(NOT_LINEAR_REASON)
        reasons.append(why)
    return {"linear_valid": ans["valid"].astype(bool), "max_iso_frac": modes, "min_clearance_in": clearance,
            "max_bump_strain": strain, "collision": collide.any(axis=1), "bottom_out": bottom.any(axis=1),
            "feasible": np.array([not r for r in reasons], dtype=bool), "reasons": reasons,
            "meets_requirements": meets, "requirement_margins": margins, "peak_accel_g": ans["peak"],
            "expected_peak_accel_g": ans["peak"], "response_grms_g": ans["grms"], "isolation_db": ans["iso_db"]}
