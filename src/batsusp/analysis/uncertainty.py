"""Feasibility under tolerances (issue 13, docs/model.md §16): a design's verdict over Latin
hypercube draws of its uncertain catalogue values.

The uncertain parameters are independent scale factors: the isolator stiffness per mode
(``k_shear``, ``k_roll``, ``k_comp``, ``k_tension``: both the vibration and the shock value of
that mode), the damping ratios (``zeta``: ζ_low, ζ_high, the extra and a constant ζ together),
the rated travel (``travel``: one draw, each mode moved by its own tolerance; the limit of the
dynamic verdict and the damping breakpoint move, the stops' engage gaps and the static rules
keep the catalogue values) and the silicone pressure curves (``silicone_pressure``: C1..C3,
one draw, each material by its own tolerance; linear stops are designed values, not catalogue
ones). Each is drawn uniformly in [1 − tol, 1 + tol].

The tolerance of a parameter is the config's ``uncertainty.tolerance`` value when given, else
the largest tolerance of the catalogue values it scales (each value's explicit ``tolerance``
or its source tag's, :data:`batsusp.model.catalog.SOURCE_TOLERANCE`); the damping ratios are config
values without a catalogue source and take :data:`_ZETA_TOLERANCE`.

The factors are applied to the :class:`batsusp.model.design.Design` (a scaled isolator, damping and
material, and :attr:`~batsusp.model.design.Design.travel_scale`) before
:func:`batsusp.model.design.compile_design`, never to compiled arrays.
"""

from __future__ import annotations

import dataclasses
import hashlib

import numpy as np

from ..model.design import Damping, Design

#: the uncertain parameters, in the order of the Latin hypercube's columns
PARAMS = ("k_shear", "k_roll", "k_comp", "k_tension", "zeta", "travel", "silicone_pressure")
MODES = ("shear", "roll", "comp", "tension")
#: ± fraction of the isolator damping ratios: the thesis takes ζ = 0.05/0.15 from the
#: literature for every part (section 4.3.2), with no measurement behind it: an estimate
_ZETA_TOLERANCE = 0.30


def _factor(scale, key):
    """A per-key factor: ``scale`` a mapping (key -> factor, 1 when absent) or one number."""
    return float(scale.get(key, 1.0)) if isinstance(scale, dict) else float(scale)


def perturbed_design(design: Design, *, k_scale: dict | None = None, kinds=("kv", "ks"), zeta_scale: float = 1.0,
                     travel_scale=1.0, silicone_scale=1.0, damping: Damping | None = None) -> Design:
    """``design`` with scaled catalogue values (a new Design; ``design`` is untouched).

    Parameters
    ----------
    k_scale : factor per mode (``shear``, ``roll``, ``comp``, ``tension``) on the isolator
        stiffness of the sets ``kinds`` (``kv`` vibration, ``ks`` shock). Scaling ``kv_comp``
        moves the static deflection too (Eq 5-27).
    zeta_scale : factor on every isolator damping ratio (or ``damping``: the ratios outright).
    travel_scale : factor on the rated travel, one number or one per mode
        (:attr:`batsusp.model.design.Design.travel_scale`): the limit the verdict judges against and
        the damping breakpoint move; the stops stay where the catalogue travel put them, and
        the static rules (the bay of Eq 7-1, engage fractions) keep the catalogue values.
    silicone_scale : factor on the pressure curve (C1, C2, C3) of the silicone stops, one
        number or one per material name.

    A factor of exactly 1 leaves its values bit for bit as they were.
    """
    iso = design.isolator
    values = dict(iso.values)
    for mode, f in (k_scale or {}).items():
        for kind in kinds:
            values[f"{kind}_{mode}_n_m"] = iso.values[f"{kind}_{mode}_n_m"] * f
    d = damping if damping is not None else design.damping
    if zeta_scale != 1.0:
        d = Damping(d.zeta_low * zeta_scale, d.zeta_high * zeta_scale, d.breakpoint_frac, d.extra_zeta * zeta_scale,
                    None if d.constant_zeta is None else d.constant_zeta * zeta_scale)
    travel = {m: _factor(travel_scale, m) for m in MODES}
    out = dataclasses.replace(design, isolator=dataclasses.replace(iso, values=values), damping=d,
                              travel_scale=travel if any(f != 1.0 for f in travel.values()) else design.travel_scale)
    if any(not b.is_linear and _factor(silicone_scale, b.material.name) != 1.0 for b in design.bumps.values()):
        bumps = {}
        for g, b in design.bumps.items():
            f = 1.0 if b.is_linear else _factor(silicone_scale, b.material.name)
            bumps[g] = b if f == 1.0 else dataclasses.replace(
                b, material=dataclasses.replace(b.material, c_psi=tuple(c * f for c in b.material.c_psi)))
        out.bumps = bumps
    return out


def default_tolerances(design: Design, stiffness_sets=("vibration", "shock")) -> dict:
    """± fraction per parameter of :data:`PARAMS` from the design's catalogue values: per
    stiffness mode the larger of its vibration and shock values' tolerances (explicit, else by
    source tag); ``travel`` per mode and ``silicone_pressure`` per material as mappings."""
    iso = design.isolator
    kinds = ["kv" if s == "vibration" else "ks" for s in stiffness_sets]
    out = {f"k_{m}": max(iso.tolerance(f"{k}_{m}_n_m") for k in kinds) for m in MODES}
    out["zeta"] = _ZETA_TOLERANCE
    out["travel"] = {m: iso.tolerance(f"max_{m}_m") for m in MODES}
    out["silicone_pressure"] = {b.material.name: b.material.tolerance("c_psi") for b in design.bumps.values()
                                if not b.is_linear}
    return out


def tolerances_for(design: Design, overrides=None, stiffness_sets=("vibration", "shock")) -> dict:
    """:func:`default_tolerances` with the config's ``uncertainty.tolerance`` values on top
    (``overrides``: a mapping or a :class:`batsusp.model.config.ToleranceConfig`; None keeps a
    default; a ``travel`` or ``silicone_pressure`` override applies to every mode or material)."""
    tol = default_tolerances(design, stiffness_sets)
    if overrides is not None:
        items = overrides.model_dump() if hasattr(overrides, "model_dump") else dict(overrides)
        tol.update({k: float(v) for k, v in items.items() if v is not None})
    return tol


def largest(tol) -> float:
    """The largest ± fraction of a tolerance entry (a number, or a mapping of them)."""
    if isinstance(tol, dict):
        return max([float(v) for v in tol.values()] + [0.0])
    return float(tol)


def _sample_seed(seed: int, key: str) -> int:
    """The generator seed of one design's draws: a hash of the config's seed and ``key``,
    so draws depend on neither the chunk nor the worker that evaluates the design."""
    return int.from_bytes(hashlib.sha256(f"{int(seed)}:{key}".encode()).digest()[:8], "little")


def draw_unit(n_samples: int, seed: int, key: str) -> np.ndarray:
    """(n_samples, len(PARAMS)) Latin hypercube points (scipy.stats.qmc) mapped to [−1, 1)."""
    from scipy.stats import qmc

    u = qmc.LatinHypercube(d=len(PARAMS), seed=np.random.default_rng(_sample_seed(seed, key))).random(n_samples)
    return 2.0 * u - 1.0


def _scaled(z: float, tol) -> float | dict:
    if isinstance(tol, dict):
        return {k: (1.0 + float(t) * z if t else 1.0) for k, t in tol.items()}
    return 1.0 + float(tol) * z if tol else 1.0


def sample_design(design: Design, z, tol: dict) -> Design:
    """``design`` at one row ``z`` of :func:`draw_unit`: parameter p scaled by 1 + tol_p·z_p
    (travel per mode and silicone per material by their own tolerance, one draw for all)."""
    s = {p: _scaled(float(v), tol.get(p, 0.0)) for p, v in zip(PARAMS, z)}
    return perturbed_design(design, k_scale={m: s[f"k_{m}"] for m in MODES}, zeta_scale=s["zeta"],
                            travel_scale=s["travel"], silicone_scale=s["silicone_pressure"])


def clopper_pearson(successes: int, n: int, confidence: float) -> tuple[float, float]:
    """The two-sided Clopper–Pearson interval on a binomial share from ``successes`` of ``n``.

    Parameters
    ----------
    successes, n : int
        Feasible samples and samples run (``0 ≤ successes ≤ n``).
    confidence : float
        In (0, 1]: each bound is a one-sided bound at ``(1 + confidence) / 2``; 1 gives [0, 1].

    Returns
    -------
    (lo, hi) : tuple of float
        The bounds; ``(0, 1)`` for ``n = 0``.

    Notes
    -----
    The exact ("conservative") interval: lo is the α/2 quantile of Beta(s, n − s + 1), hi the
    1 − α/2 quantile of Beta(s + 1, n − s), α = 1 − confidence (lo = 0 at s = 0, hi = 1 at
    s = n). Its coverage is at least ``confidence`` for every true share.

    References
    ----------
    C. J. Clopper, E. S. Pearson, "The use of confidence or fiducial limits illustrated in the
    case of the binomial", Biometrika 26 (1934) 404–413.

    Examples
    --------
    >>> lo, hi = clopper_pearson(0, 2, 0.95)
    >>> lo, round(hi, 4)
    (0.0, 0.8419)
    """
    from scipy.stats import beta

    alpha = 1.0 - float(confidence)
    lo = 0.0 if successes == 0 else float(beta.ppf(alpha / 2, successes, n - successes + 1))
    hi = 1.0 if successes == n else float(beta.ppf(1 - alpha / 2, successes + 1, n - successes))
    return lo, hi


def decided(successes: int, n: int, n_max: int, p_required: float, confidence: float) -> bool:
    """Whether a design's sequential sampling stops after ``successes`` of ``n`` samples
    (docs/model.md §16.2): all ``n_max`` run; or the ``n_max − n`` samples left cannot change
    the full-sample verdict p ≥ ``p_required`` (even if all pass, or all fail); or the
    :func:`clopper_pearson` interval at ``confidence`` lies wholly above or below ``p_required``.

    In each case the verdict is ``successes / n ≥ p_required``; the first two stops give the
    full-sample verdict exactly, the third at the interval's confidence.

    >>> decided(0, 2, 32, 0.95, 0.95), decided(2, 2, 32, 0.95, 0.95), decided(29, 31, 32, 0.95, 1.0)
    (True, False, True)
    """
    if n >= n_max:
        return True
    if successes / n_max >= p_required or (successes + n_max - n) / n_max < p_required:
        return True
    lo, hi = clopper_pearson(successes, n, confidence)
    return lo > p_required or hi < p_required
