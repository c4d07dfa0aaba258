"""The largest response over a test longer than the record: per-window maxima and ACER.

A random test runs for hours (40 min per axis for MIL-STD-810H 514.8 CWV, 12 h for GB 38031);
the time-domain record is a minute. The largest isolator travel of a minute is not the largest
of the test, so a verdict on a record shorter than its test reads each metric's *expected
maximum over the full exposure* and a 95 % upper bound on it, estimated here from the record:

- the record is cut into windows of :data:`WINDOW_S` and each metric's maximum per window is
  kept (the kernel folds them as it integrates; :func:`window_maxima` cuts a history the same
  way), so no history is stored;
- the tail of those window maxima is fitted by the average conditional exceedance rate (ACER)
  method of Naess & Gaidai [1]_: the rate ε_k(η) at which a window exceeds η while the k − 1
  windows before it did not (:data:`ACER_K`; conditioning on the windows before removes the
  clumping of the peaks of a lightly damped response, which a plain exceedance count
  would count several times), fitted as ε(η) = q·exp(−a·(η − b)^c) with the shape c free in
  [0.4, 5]: c = 2 is the Gaussian (Rayleigh) tail of a linear response, c > 2 the lighter tail
  of a response the stops harden, c < 2 a heavier one (the acceleration of a stop contact,
  about the cube of a penetration, has c near 2/3);
- over an exposure of N windows, P(max ≤ η) = exp(−N·ε(η)); the expected maximum integrates it,
  and the upper bound is the 95 % quantile of the maximum under the curve fitted to the upper
  95 % confidence limits of ε̂ (from the spread of ε̂ over :data:`ACER_SUBRECORDS` sub-records,
  Student's t), so it carries both the randomness of the test and the fit's own uncertainty.

A peak acceleration that a stop contact governs is read through the stop's force law at the
extrapolated strain (:func:`stop_laws`, the ``laws`` of :func:`exposure_verdict`): the force
hardens as the cube of the penetration, and the acceleration's own window maxima, a mixture of
windows in contact and out, do not show that tail's far end; the penetration's tail is well
behaved.

The minimum record for the fit is :data:`MIN_WINDOWS` windows with at least
:data:`MIN_TAIL_WINDOWS` window maxima in the fitted tail (above the 70th percentile of the
window maxima, whose levels are fitted): a shorter record, or a metric whose tail the record
does not sample, has no bound (``inf``), and the verdict calls it unresolved; the sweep then
reruns the row on a longer record (:func:`longer_input`).

References
----------
.. [1] A. Naess, O. Gaidai, O. Karpa, "Estimation of extreme values by the average conditional
   exceedance rate method", Journal of Probability and Statistics 2013, 797014.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

#: the length of the windows whose maxima the fit reads (s): half a period at 10 Hz, the
#: isolators' modes lie above; short enough for a minute to give 1200 windows
WINDOW_S = 0.05
#: ACER's conditioning order k: a window counts at η when it exceeds η and the k − 1 = 2 windows
#: before it (0.1 s) did not. Chosen on the validation pairs' tuning seeds (docs/long_tests.md,
#: "The tail model"): k = 2 counts the second crest of one burst of a lightly damped isolator mode
#: as a new exceedance and over-reads the far tail of the 12-h GB 38031 travels and strains; k = 5
#: removes more of that but under-reads independent windows by 10 % (a stiff design whose
#: response forgets itself within a window; k = 3: 4 %, k = 2: 2 %; tests/test_long_tests.py)
ACER_K = 3
#: the fewest windows a record must give (20 s at WINDOW_S) for the exposure to be extrapolated
MIN_WINDOWS = 400
#: the fewest window maxima the fitted tail must hold (above its lowest level)
MIN_TAIL_WINDOWS = 20
#: sub-records the confidence limits of ε̂ come from (Student's t with ACER_SUBRECORDS − 1 dof)
ACER_SUBRECORDS = 10
_CHI2_95_1 = 3.8415  # χ² with 1 degree of freedom, 95 %
_T_975_9 = 2.2622  # Student's t, 97.5 %, 9 degrees of freedom (ACER_SUBRECORDS − 1)
#: the bound is this quantile of the maximum over the exposure
CONFIDENCE = 0.95
#: the tail fitted: levels from this quantile of the window maxima to the third largest
_TAIL_QUANTILE = 0.7
_N_LEVELS = 40
#: the tail shapes c the fit tries: down to 0.4 for the peak acceleration, whose stop contacts make it
#: about the cube of a Gaussian penetration (c ≈ 2/3), up to 5 for the travel the stops harden
_C_GRID = np.concatenate([np.arange(0.4, 1.0, 0.1), np.linspace(1.0, 5.0, 17)])
_B_FRAC = np.concatenate([[0.0], np.geomspace(0.02, 20.0, 24)])  # b = lowest level − span·frac


def window_maxima(values, window: int) -> np.ndarray:
    """Maxima of ``values`` (n, m) over consecutive windows of ``window`` samples (the last
    one may be shorter), as the kernel folds them: (ceil(n / window), m)."""
    v = np.asarray(values, dtype=float)
    v = v.reshape(v.shape[0], -1)
    n = v.shape[0]
    full = n // window
    out = v[: full * window].reshape(full, window, -1).max(axis=1)
    if n > full * window:
        out = np.vstack([out, v[full * window:].max(axis=0)])
    return out


def window_samples(sample_rate_hz: float) -> int:
    """Samples per window at ``sample_rate_hz`` (at least 1)."""
    return max(1, int(round(WINDOW_S * sample_rate_hz)))


def _acer_counts(w: np.ndarray, levels: np.ndarray, k: int = ACER_K) -> tuple[np.ndarray, int]:
    """(count of windows j ≥ k−1 with w_j > η and max(w_{j−k+1..j−1}) ≤ η, per level η; the
    number of windows counted)."""
    if k == 1:
        before = np.full(w.size, -np.inf)
    else:
        before = np.concatenate([np.full(k - 1, np.inf), sliding_window_view(w[:-1], k - 1).max(axis=1)])
    ww, bb = w[k - 1:], before[k - 1:]
    above = np.searchsorted(np.sort(ww), levels, side="right")
    both = np.searchsorted(np.sort(np.minimum(ww, bb)), levels, side="right")
    return both - above, ww.size  # #(w > η) − #(min(w, before) > η)


def _shapes(levels):
    """The (b, c) grid of the fit and (η − b)^c on it: ``(b (nb,), z (nb, nc, levels))``, shared
    by every fit over the same levels."""
    lo, span = levels[0], levels[-1] - levels[0]
    b = lo - span * _B_FRAC
    log_d = np.log(np.maximum(levels[None, :] - b[:, None], 1e-300))
    return b, np.exp(_C_GRID[None, :, None] * log_d[:, None, :])


def _fit(shapes, log_eps, weight, profile: bool = False):
    """Weighted least squares of log ε = log q − a·(η − b)^c on the levels of ``shapes``
    (:func:`_shapes`): for each (b, c) of the grid the best (log q, a) in closed form, then the
    (b, c) of least residual with a > 0.

    Returns (log q, a, b, c); with ``profile`` a list of them, one per shape c whose residual
    is within the 95 % profile band of the best (χ²₁ = 3.84 times the residual variance), so
    that the bound can take the worst shape the record does not rule out.
    """
    b, z = shapes
    sw, swz, swzz = weight.sum(), (weight * z).sum(-1), (weight * z * z).sum(-1)
    swy, swzy = (weight * log_eps).sum(), (weight * z * log_eps).sum(-1)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        slope = (sw * swzy - swz * swy) / (sw * swzz - swz * swz)
        icpt = (swy - slope * swz) / sw
        res = (weight * log_eps * log_eps).sum() - icpt * swy - slope * swzy  # the residual at the solution
    res = np.where(np.isfinite(slope) & (slope < 0), res, np.inf)
    best_b = np.argmin(res, axis=0)  # per c
    per_c = res[best_b, np.arange(_C_GRID.size)]
    j = int(np.argmin(per_c))
    pick = lambda jj: (float(icpt[best_b[jj], jj]), float(-slope[best_b[jj], jj]), float(b[best_b[jj]]),  # noqa: E731
                       float(_C_GRID[jj]))
    if not profile:
        return pick(j)
    band = per_c[j] * (1.0 + _CHI2_95_1 / max(z.shape[-1] - 4, 1))  # residual variance from the best fit
    return [pick(jj) for jj in range(_C_GRID.size) if per_c[jj] <= band]


def _rate(p, eta):
    log_q, a, b, c = p
    return np.exp(log_q - a * np.maximum(eta - b, 0.0) ** c)


def _max_distribution(p, n_windows: float, lo: float, hi: float):
    """(levels, P(max over ``n_windows`` windows ≤ level)) from ``lo`` to ``hi``."""
    grid = np.linspace(lo, hi, 4001)
    return grid, np.exp(-n_windows * _rate(p, grid))


def _tail_fit(w, exposure_windows: float, k: int = ACER_K):
    """The central ACER fit of window maxima ``w``: (levels, counts, ε̂ at them, the fit's shape
    grid, and the distribution of the maximum over ``exposure_windows``: its levels and
    P(max ≤ level)), or None when the record is too short or its tail too thin."""
    if w.size < MIN_WINDOWS or not np.isfinite(w).all():
        return None
    ranked = np.sort(w)
    levels = np.linspace(np.quantile(w, _TAIL_QUANTILE), ranked[-3], _N_LEVELS)
    if levels[-1] <= levels[0] or (w > levels[0]).sum() < MIN_TAIL_WINDOWS:
        return None
    count, m = _acer_counts(w, levels, k)
    ok = count > 0
    levels, count = levels[ok], count[ok].astype(float)
    if levels.size < 4:
        return None
    eps = count / m
    shapes = _shapes(levels)
    central = _fit(shapes, np.log(eps), count)
    grid, prob = _max_distribution(central, exposure_windows, levels[0], ranked[-1] + 50.0 * (ranked[-1] - levels[0]))
    return levels, count, eps, shapes, grid, prob


def _extrapolate(w, exposure_windows: float, k: int = ACER_K) -> tuple[float, float]:
    """Expected maximum and upper bound over ``exposure_windows`` windows of one metric whose
    window maxima over the record are ``w`` (ACER of order ``k``, module docstring).

    Returns ``(expected, upper)``; both are the record's maximum for a metric the record does
    not vary (an axis it leaves still), and ``(nan, inf)`` when the record is too short or its
    tail too thin for the fit (:data:`MIN_WINDOWS`, :data:`MIN_TAIL_WINDOWS`).
    """
    w = np.asarray(w, dtype=float)
    top = float(w.max())
    if w.size and np.all(w == w[0]):
        return top, top
    fitted = _tail_fit(w, exposure_windows, k)
    if fitted is None:
        return float("nan"), float("inf")
    levels, count, eps, shapes, grid, prob = fitted
    expected = levels[0] + float(np.trapezoid(1.0 - prob, grid))
    parts = np.array_split(w, ACER_SUBRECORDS)
    sub = np.array([_acer_counts(s, levels, k)[0] / (s.size - k + 1) for s in parts])
    upper_eps = eps + _T_975_9 * sub.std(axis=0, ddof=1) / np.sqrt(ACER_SUBRECORDS)
    bound = top
    for p in _fit(shapes, np.log(upper_eps), count, profile=True):  # the level where N·ε = −ln(CONFIDENCE)
        log_q, a, b, c = p
        need = log_q - np.log(-np.log(CONFIDENCE) / exposure_windows)
        bound = max(bound, b + (need / a) ** (1.0 / c) if need > 0 else levels[0])
    return expected, bound


def exposure_maxima(window_max, exposure_s: float, window_s: float = WINDOW_S, order: int = ACER_K) -> dict:
    """Each metric's record maximum, expected maximum and upper bound over ``exposure_s``.

    Parameters
    ----------
    window_max : (n_windows, m) array_like
        Per-window maxima of m metrics over the record (the kernel's window outputs, or
        :func:`window_maxima` of a history); larger is worse for every column (pass −min for
        a minimum).
    exposure_s : float
        The duration judged (s): the standard's full test on this axis.
    window_s : float
        The windows' length (s).
    order : int
        ACER's conditioning order k (:data:`ACER_K`; benchmarks/long_tests.py compares others).

    Returns
    -------
    dict
        ``record`` (m,) the record's maxima, ``expected`` (m,) the expected maxima over the
        exposure, ``upper95`` (m,) the bounds (``inf`` where the fit is not possible).

    Examples
    --------
    A Gaussian process of unit σ sampled once per window: its maximum over 10⁵ windows is
    about √(2 ln 10⁵) ≈ 4.8 σ, and the fit from 2000 windows finds it:

    >>> import numpy as np
    >>> w = np.random.default_rng(1).standard_normal((2000, 1))
    >>> out = exposure_maxima(w, exposure_s=1e5 * WINDOW_S)
    >>> bool(4.2 < out["expected"][0] < 5.2), bool(out["upper95"][0] > out["expected"][0])
    (True, True)
    """
    wm = np.asarray(window_max, dtype=float)
    wm = wm.reshape(wm.shape[0], -1)
    n_exp = exposure_s / window_s
    pairs = [_extrapolate(wm[:, j], n_exp, order) for j in range(wm.shape[1])]
    return {"record": wm.max(axis=0) if wm.shape[0] else np.full(wm.shape[1], np.nan),
            "expected": np.array([p[0] for p in pairs]), "upper95": np.array([p[1] for p in pairs])}


#: the reason a row is not feasible when the expected maximum over the full test keeps every
#: limit but the 95 % bound does not
UNRESOLVED = "unresolved over the full test: run longer or exposure: full"
#: a sine dwell's record is steady when its last quarter's largest window maximum is within
#: this fraction of the quarter before (a response still growing, or beating, is not)
STEADY_TOL = 0.01
_ISO_COLS, _CORNER_COLS, _PEAK_COLS = 4, 6, 3


def _steady_maxima(w):
    """(expected, upper) of a periodic steady state: its record maximum when the record ends
    steady (:data:`STEADY_TOL`), else (nan, inf)."""
    n = w.shape[0]
    q = n // 4
    top = float(w.max())
    if q < 1:
        return float("nan"), float("inf")
    last, before = float(w[-q:].max()), float(w[-2 * q:-q].max())
    if abs(last - before) <= STEADY_TOL * max(abs(before), 1e-300) or last == before:
        return top, top
    return float("nan"), float("inf")


#: the peak acceleration is read through a stop's force law where the fit of the window maxima of
#: the acceleration on the group's strain (the windows of the upper 1 − _MAP_QUANTILE of the
#: group's contact windows) explains at least _MAP_MIN_R2 of their variance
_MAP_QUANTILE = 0.7
_MAP_MIN_R2 = 0.8
#: the fewest windows that fitted tail must hold for the law to give the expected peak (a record of
#: about 6 min of CWV z, 13-16 min of GB 38031 z on the validation pairs: the rows rerun on 960 s);
#: below it the law's value scatters more than the ACER fit of the acceleration itself
#: (docs/long_tests.md, "The peak acceleration of a stop contact"), and only raises the bound
_MAP_MIN_TAIL = 1000


def stop_laws(design, arrays) -> dict:
    """Each silicone group's force law per element in strain units: ``{group: (A1, A2, A3)}``, the
    force at strain s being s·(A1 + s·(A2 + s·A3)) N (Eq 4-7's a1·e + a2·e² + a3·e³ at e = s·t,
    t the element's thickness; the mean over the group's elements, whose shape alone is used)."""
    b = arrays.bumps
    out = {}
    for g, grp in design.bumps.items():
        if grp.is_linear:
            continue
        r = arrays.group_rows[g]
        t = b["thickness_m"][r]
        out[g] = tuple(float(np.mean(x)) for x in (b["a1_n_m"][r] * t, b["a2_n_m2"][r] * t ** 2, b["a3_n_m3"][r] * t ** 3))
    return out


def _law_fit(a, s, law):
    """The acceleration as a function of a group's strain in the record's contact windows:
    least squares of the window maxima ``a`` on [1, s, F(s)] (F the group's force law, an
    isolator force linear in the travel beside it) over the upper tail of the contact windows.
    Returns (the function, the number of windows fitted), or None where the fit does not hold
    (too few windows, R² under :data:`_MAP_MIN_R2`, or a law that does not harden)."""
    contact = s > 0
    if contact.sum() < MIN_TAIL_WINDOWS:
        return None
    sel = s >= np.quantile(s[contact], _MAP_QUANTILE)
    if sel.sum() < MIN_TAIL_WINDOWS:
        return None
    a1, a2, a3 = law
    force = lambda x: x * (a1 + x * (a2 + x * a3))  # noqa: E731
    x = np.column_stack([np.ones(sel.sum()), s[sel], force(s[sel])])
    coef, *_ = np.linalg.lstsq(x, a[sel], rcond=None)
    resid = a[sel] - x @ coef
    total = ((a[sel] - a[sel].mean()) ** 2).sum()
    if not coef[2] > 0 or total <= 0 or 1.0 - (resid ** 2).sum() / total < _MAP_MIN_R2:
        return None
    return (lambda v: coef[0] + coef[1] * v + coef[2] * force(v)), int(sel.sum())


def _peaks_through_laws(wm, est, first_peak: int, first_strain: int, laws: list, exposure_windows: float) -> None:
    """Replace, in ``est``, the expected maximum and bound of each peak acceleration that a stop
    contact governs by the acceleration its force law gives at the group's extrapolated strain.

    A stop's force grows about as the cube of its penetration, so the acceleration of a contact
    has a heavy tail whose far end the window maxima of a minute do not show; the penetration's
    tail is well behaved (it is a travel). For each peak column and silicone group whose fit
    (:func:`_law_fit`) holds and is increasing up to the strain's bound, the bound is the larger
    of the ACER bound and the fit at the strain's bound, and where the fit rests on at least
    :data:`_MAP_MIN_TAIL` windows the expected peak is the fit's mean over the distribution of
    the strain's maximum over the exposure (E[g(M)], not g(E[M]): the law is convex); with
    several such groups, the largest.
    """
    for j in range(_PEAK_COLS):
        a = wm[:, first_peak + j]
        expected, upper = [], []
        for gi, law in enumerate(laws):
            c = first_strain + gi
            s_exp, s_up = est["expected"][c], est["upper95"][c]
            got = None if law is None else _law_fit(a, wm[:, c], law)
            if got is None or not (np.isfinite(s_exp) and np.isfinite(s_up)):
                continue
            fit, n_fit = got
            if np.any(np.diff(fit(np.linspace(float(wm[:, c].max()), max(s_up, s_exp), 64))) < 0):
                continue
            upper.append(float(fit(s_up)))
            dist = _tail_fit(wm[:, c], exposure_windows) if n_fit >= _MAP_MIN_TAIL else None
            if dist is not None:
                grid, prob = dist[-2:]
                expected.append(float(fit(grid[0]) * prob[0] + (fit(0.5 * (grid[1:] + grid[:-1])) * np.diff(prob)).sum()))
        if expected:
            est["expected"][first_peak + j] = max(expected)
        if upper:
            est["upper95"][first_peak + j] = max(est["upper95"][first_peak + j], max(upper))


def exposure_verdict(judge, windows: dict, exposure_s: float, window_s: float = WINDOW_S,
                     periodic: bool = False, laws: dict | None = None) -> dict:
    """The verdict of a run over a test longer than its record, from per-window maxima.

    Parameters
    ----------
    judge : callable
        ``judge(iso_extremes, corner_extremes, strain_by_group, peak_accel_g)`` → a verdict
        dict (:func:`batsusp.model.feasibility.verdict` with the run's other arguments bound).
    windows : dict
        Per-window maxima over the record: ``iso`` (n_win, 4) max |δx|, |δy|, s, −s;
        ``corner`` (n_win, 6) max δx, min δx, max δy, min δy, max δz, min δz (as the verdict
        takes them); ``strain`` {group: (n_win,) or None for a linear stop}; ``peak`` (n_win, 3).
    exposure_s : float
        The duration judged (the standard's full test on this axis), s.
    window_s : float
        The windows' length, s.
    periodic : bool
        A sine dwell: its steady state repeats, so the exposure's maximum is the record's when
        the record ends steady (:data:`STEADY_TOL`), else unresolved.
    laws : dict, optional
        The silicone groups' force laws (:func:`stop_laws`): where given, a peak acceleration a
        stop contact governs is read through its group's law at the extrapolated strain
        (:func:`_peaks_through_laws`) rather than fitted on its own (docs/long_tests.md, "The
        peak acceleration").

    Returns
    -------
    dict
        ``record``, ``expected``, ``upper95``: the verdict of the record's maxima, of the
        expected maxima over the exposure and of their 95 % bounds; ``peaks`` {the same three:
        (3,) g}; ``strain`` {the same three: {group: strain}}; ``verdict``: the row's, the
        expected maxima's with ``feasible`` from the bound: a bound over a limit the expected
        maximum keeps makes the row not feasible with the reason :data:`UNRESOLVED`.
    """
    groups = list(windows["strain"])
    silicone = [g for g in groups if windows["strain"][g] is not None]
    corner = np.asarray(windows["corner"], dtype=float) * np.array([1, -1, 1, -1, 1, -1])
    cols = [np.asarray(windows["iso"], dtype=float), corner, np.asarray(windows["peak"], dtype=float)]
    cols += [np.asarray(windows["strain"][g], dtype=float)[:, None] for g in silicone]
    wm = np.hstack(cols)
    if periodic:
        pairs = [_steady_maxima(wm[:, j]) for j in range(wm.shape[1])]
        est = {"record": wm.max(axis=0), "expected": np.array([p[0] for p in pairs]),
               "upper95": np.array([p[1] for p in pairs])}
    else:
        est = exposure_maxima(wm, exposure_s, window_s)
        if laws:
            _peaks_through_laws(wm, est, _ISO_COLS + _CORNER_COLS, _ISO_COLS + _CORNER_COLS + _PEAK_COLS,
                                [laws.get(g) for g in silicone], exposure_s / window_s)
    out = {"peaks": {}, "strain": {}}
    for what, v in est.items():
        iso, c = v[:_ISO_COLS], v[_ISO_COLS:_ISO_COLS + _CORNER_COLS] * np.array([1, -1, 1, -1, 1, -1])
        peaks = v[_ISO_COLS + _CORNER_COLS:_ISO_COLS + _CORNER_COLS + _PEAK_COLS]
        strain = {g: None for g in groups}
        strain.update(zip(silicone, (float(s) for s in v[_ISO_COLS + _CORNER_COLS + _PEAK_COLS:])))
        out[what] = judge(iso, c, strain, peaks)
        out["peaks"][what], out["strain"][what] = peaks, strain
    final = dict(out["expected"])
    unfit = ~np.isfinite(est["expected"])
    if unfit.any():
        final["feasible"] = False
        final["reasons"] = [r for r in final["reasons"] if not r.startswith("non-finite metric")] + [
            f"{UNRESOLVED} (the record is too short, or its response too rare, for the tail fit)"]
    elif final["feasible"] and not out["upper95"]["feasible"]:
        final["feasible"] = False
        final["reasons"] = [f"{UNRESOLVED} (the 95 % bound: {'; '.join(out['upper95']['reasons'])})"]
    out["verdict"] = final
    return out


#: what a row's verdict rests on (``duration_basis``): the whole test simulated, its maximum
#: extrapolated from a shorter record, the frequency method over the whole test, or the record
#: alone (an input with no test duration behind it: a shock, a user's record or generator)
DURATION_BASES = ("full", "extrapolated", "frequency", "record")


@dataclass(frozen=True)
class Exposure:
    """How a time-domain run of one input is judged: the duration judged ``exposure_s``, the
    duration simulated ``record_s``, the ``basis`` (:data:`DURATION_BASES`), whether the
    input is periodic (a sine dwell), the per-window length in samples (``window``, 0 when
    nothing is extrapolated) and seconds (``window_s``), and whether the whole test is run
    streamed (``exposure: full``, :func:`batsusp.inputs.standards.exposure_blocks`)."""

    exposure_s: float
    record_s: float
    basis: str
    periodic: bool = False
    window: int = 0
    window_s: float = 0.0
    streamed: bool = False


def exposure_of(inp) -> Exposure:
    """The :class:`Exposure` of a time-domain run of ``inp`` (a :class:`batsusp.inputs.tray.TrayInput`).

    A named random standard or sine dwell (``inp.meta['profile_kind']``) is judged over its
    full test per axis (``full_duration_per_axis_s``): ``extrapolated`` when the record is
    shorter, ``full`` when it covers it or when ``exposure: full`` streams the whole test
    (``record_s`` is then the test's duration). Everything else (shocks, sweeps, whose record
    is one full cycle, a user's record or generator) is judged over its own length, ``record``.
    """
    record_s = float(inp.duration_s)
    kind = inp.meta.get("profile_kind")
    full_s = inp.meta.get("full_duration_per_axis_s")
    if kind not in ("random", "sine_dwell") or not full_s:
        return Exposure(record_s, record_s, "record")
    full_s = float(full_s)
    if inp.meta.get("exposure") == "full":
        return Exposure(full_s, full_s, "full", streamed=True)
    if full_s <= record_s * (1 + 1e-9):
        return Exposure(record_s, record_s, "full")
    window = window_samples(inp.sample_rate_hz)
    return Exposure(full_s, record_s, "extrapolated", kind == "sine_dwell", window, window / inp.sample_rate_hz)


#: a row the record leaves unresolved is rerun on a record this many times longer, rung by rung
RECORD_GROWTH = 4.0
#: the longest record the lengthening runs (s): 60 s × 4², 5-10 s of one core per design for the CWV
#: and a GB 38031 axis, where the study of docs/long_tests.md puts the extrapolation's scatter
#: at 1-3 % (one standard deviation) on the travels
AUTO_RECORD_MAX_S = 960.0


def is_unresolved(duration_basis: str, reasons) -> bool:
    """Whether a judged run (a sweep row, or :func:`batsusp.analysis.simulation.summarize`'s
    summary) is left unresolved by its record: extrapolated, and not feasible for the reason
    :data:`UNRESOLVED`. ``reasons``: the row's ``"; "``-joined string or the summary's list.
    The one rule by which the sweep and ``simulate`` rerun it on :func:`longer_input`.

    >>> is_unresolved("extrapolated", [UNRESOLVED + " (the 95 % bound: ...)"]), is_unresolved("record", UNRESOLVED)
    (True, False)
    """
    text = reasons if isinstance(reasons, str) else "; ".join(reasons)
    return duration_basis == "extrapolated" and UNRESOLVED in text


def longer_input(inp):
    """The next record for a row that ``inp``'s record leaves unresolved over the full test
    (:data:`UNRESOLVED`), or None when there is none.

    The record grows by :data:`RECORD_GROWTH` (the same seed, a longer realisation:
    :func:`batsusp.inputs.standards.with_length`) while it stays within :data:`AUTO_RECORD_MAX_S`
    and within half the test; the row stays extrapolated, so its bound still carries the randomness
    of the test itself (a design whose 40-min maximum exceeds a limit in one test out of ten is not
    feasible at 95 %, whatever one full-length run of it gives). Past the last rung the row stays
    unresolved, and ``exposure: full`` or a longer ``length_s`` is the user's choice.

    >>> from batsusp.inputs.standards import standard_input
    >>> cwv = standard_input({"standard": "mil-std-810h-514.8-cwv", "axis": "z"})
    >>> longer_input(cwv).duration_s, longer_input(longer_input(cwv)).duration_s
    (240.0, 960.0)
    """
    from ..inputs.standards import with_length

    exp = exposure_of(inp)
    nxt = exp.record_s * RECORD_GROWTH
    if exp.basis != "extrapolated" or nxt > min(AUTO_RECORD_MAX_S, exp.exposure_s / 2) * (1 + 1e-9):
        return None
    return with_length(inp, nxt)
