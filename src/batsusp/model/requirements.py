"""The battery's limits (a config's ``requirements:`` block), judged in one place.

A pack must pass named tests *and* keep the cells inside limits that battery testing sets.
:class:`Requirements` holds those limits; :func:`evaluate` judges one run (one design under one
input) against them and returns a margin per requirement and a reason per failure.
:func:`batsusp.model.feasibility.verdict` calls it, so ``simulate``, the sweep, ``tune-linear``,
``optimize-bumpstop`` and the Pareto front all apply one rule.

Each requirement applies where its quantity is defined:

=========================  ==========================================  ======================
requirement                quantity                                    inputs
=========================  ==========================================  ======================
``max_accel_g``            peak battery acceleration, body axes (g)    shock
``srs_limit_g``            maximax SRS of the battery response (Q=10)  shock
``min_isolation_db``       attenuation at ``at_hz`` (dB, > 0 below      vibration, excited axes
                           the input)
``max_response_grms``      response RMS (g)                            random vibration
``max_silicone_area_in2``  total silicone area of the stops (in²)      every input
``max_damage_ratio``       life damage over a test's FDS at ``at_hz``  the mission (all its
                                                                       inputs, per design)
=========================  ==========================================  ======================

``max_damage_ratio`` is judged once per design over its mission (:func:`evaluate_damage`,
called by :func:`batsusp.analysis.durability.mission_damage`), not per run: :func:`evaluate` leaves
its margin NaN, and the sweep and ``simulate`` fill it in and fail every run of a design that
breaks it (docs/durability.md).

Margins are positive when the requirement holds, in the limit's units: limit − value for a
maximum, value − limit for a minimum (attenuation), and for the SRS the least limit − SRS over
the response's SRS frequencies inside the limit's band, the limit interpolated log-log between
its frequencies. A requirement that does not apply to an input has a NaN margin and no reason.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core.units import IN_M
from . import geometry

_AXES = ("x", "y", "z")


def silicone_area_in2(design) -> float:
    """Total silicone area of a design: area per point × points × faces of every silicone group."""
    return float(sum(b.area_m2 * len(b.points) * len(geometry.GROUP_FACES[g])
                     for g, b in design.bumps.items() if not b.is_linear) / IN_M**2)


@dataclass(frozen=True)
class Requirements:
    """Limits per requirement; an empty mapping (or None) means the requirement is not set.

    ``max_accel_g``, ``max_response_grms_g``: axis → g; ``srs_freqs_hz`` (k,) and
    ``srs_limit_g`` axis → (k,) g; ``isolation_hz`` and ``min_isolation_db`` axis → dB of
    attenuation; ``max_silicone_area_in2`` in² or None.
    """

    max_accel_g: dict = field(default_factory=dict)
    srs_freqs_hz: tuple = ()
    srs_limit_g: dict = field(default_factory=dict)
    isolation_hz: float = 35.0
    min_isolation_db: dict = field(default_factory=dict)
    max_response_grms_g: dict = field(default_factory=dict)
    max_silicone_area_in2: float | None = None
    damage_at_hz: tuple = ()
    max_damage_ratio: dict = field(default_factory=dict)
    damage_reference: str = ""

    @classmethod
    def from_config(cls, cfg) -> Requirements | None:
        """From a :class:`batsusp.model.config.RequirementsConfig` (None gives None: nothing required)."""
        if cfg is None:
            return None

        def axes(block):
            return {} if block is None else {a: float(getattr(block, a)) for a in _AXES if getattr(block, a) is not None}

        srs = cfg.srs_limit_g
        iso = cfg.min_isolation_db
        dmg = cfg.max_damage_ratio
        return cls(max_accel_g=axes(cfg.max_accel_g),
                   srs_freqs_hz=() if srs is None else tuple(float(f) for f in srs.freqs_hz),
                   srs_limit_g={} if srs is None else {a: tuple(float(g) for g in getattr(srs, a))
                                                       for a in _AXES if getattr(srs, a) is not None},
                   isolation_hz=35.0 if iso is None else float(iso.at_hz),
                   min_isolation_db=axes(iso), max_response_grms_g=axes(cfg.max_response_grms),
                   max_silicone_area_in2=cfg.max_silicone_area_in2,
                   damage_at_hz=() if dmg is None else tuple(float(f) for f in dmg.at_hz), max_damage_ratio=axes(dmg),
                   damage_reference="" if dmg is None else f"{dmg.reference.standard} {dmg.reference.axis}")

    def columns(self) -> list[str]:
        """The margin columns of a sweep row, in a fixed order (one per requirement and axis)."""
        return ([f"margin_max_accel_{a}_g" for a in self.max_accel_g] + [f"margin_srs_{a}_g" for a in self.srs_limit_g]
                + [f"margin_min_isolation_{a}_db" for a in self.min_isolation_db]
                + [f"margin_max_response_grms_{a}_g" for a in self.max_response_grms_g]
                + (["margin_max_silicone_area_in2"] if self.max_silicone_area_in2 is not None else [])
                + [f"margin_max_damage_ratio_{a}" for a in self.max_damage_ratio])

    @property
    def needs_srs(self) -> bool:
        return bool(self.srs_limit_g)

    @property
    def needs_isolation(self) -> bool:
        return bool(self.min_isolation_db)


@dataclass
class Response:
    """What one run gives the requirements (None: not computed for this input).

    ``kind`` is the input's kind (``shock`` or ``vibration``) and ``random`` whether it is a
    random vibration; ``peak_accel_g`` (3,) battery peaks, body axes; ``srs_freqs_hz`` (nf,)
    and ``srs_g`` (3, nf) the response's maximax SRS (Q = 10); ``isolation_db`` (3,) the
    response over input PSD at :attr:`Requirements.isolation_hz` in dB (negative: attenuated;
    NaN on axes the input does not excite); ``response_grms_g`` (3,).
    """

    kind: str
    random: bool = False
    peak_accel_g: np.ndarray | None = None
    srs_freqs_hz: np.ndarray | None = None
    srs_g: np.ndarray | None = None
    isolation_db: np.ndarray | None = None
    response_grms_g: np.ndarray | None = None


def srs_margin(freqs_hz, srs_g, limit_freqs_hz, limit_g) -> tuple[float, float]:
    """The least limit − SRS (g) over the SRS frequencies inside the limit's band, and where (Hz).

    Parameters
    ----------
    freqs_hz, srs_g : (nf,) array_like
        The response's SRS (g) on its own frequencies (the sweep's 1/12-octave grid).
    limit_freqs_hz, limit_g : (k,) array_like
        The limit curve's points, interpolated log-log between them.

    Returns
    -------
    (margin_g, at_hz)
        NaN, NaN when no SRS frequency falls inside [limit_freqs_hz[0], limit_freqs_hz[-1]].

    Examples
    --------
    >>> m, at = srs_margin([5, 10, 20, 40], [4, 22, 30, 35], [5, 50], [10, 100])  # limit 10·f/5 g: 10, 20, 40, 80 g
    >>> round(m, 9), at
    (-2.0, 10.0)
    """
    f, s = np.asarray(freqs_hz, dtype=float), np.asarray(srs_g, dtype=float)
    lf, lg = np.asarray(limit_freqs_hz, dtype=float), np.asarray(limit_g, dtype=float)
    inside = (f >= lf[0] * (1 - 1e-12)) & (f <= lf[-1] * (1 + 1e-12))
    if not inside.any():
        return float("nan"), float("nan")
    limit = np.exp(np.interp(np.log(f[inside]), np.log(lf), np.log(lg)))
    m = limit - s[inside]
    k = int(np.nanargmin(m)) if np.isfinite(m).any() else 0
    return float(m[k]), float(f[inside][k])


def _judge(margins: dict, reasons: list, col: str, name: str, margin: float, text: str) -> None:
    """Record a margin; a negative one is a failure, a non-finite one a failure "not computed"."""
    margins[col] = margin
    if not np.isfinite(margin):
        reasons.append(f"requirement {name}: {text} (not computed)")
    elif margin < 0:
        reasons.append(f"requirement {name}: {text} (margin {margin:.3g})")


def evaluate(req: Requirements | None, response: Response, silicone_area_in2: float) -> tuple[dict, list[str]]:
    """Margins (column → value, :meth:`Requirements.columns`) and the reasons of the failures.

    A non-finite value where a requirement applies is a failure ("not computed"), never a pass.
    Without requirements: ``({}, [])``.
    """
    if req is None:
        return {}, []
    margins: dict = {}
    reasons: list[str] = []

    def judge(col, name, margin, text):
        _judge(margins, reasons, col, name, margin, text)

    shock = response.kind == "shock"
    for a, limit in req.max_accel_g.items():
        col = f"margin_max_accel_{a}_g"
        if not shock or response.peak_accel_g is None:
            margins[col] = float("nan")
            continue
        v = float(response.peak_accel_g[_AXES.index(a)])
        judge(col, f"max_accel_g.{a}", limit - v, f"peak {v:.3g} g > {limit:g} g")
    for a, curve in req.srs_limit_g.items():
        col = f"margin_srs_{a}_g"
        if not shock or response.srs_g is None:
            margins[col] = float("nan")
            continue
        m, at = srs_margin(response.srs_freqs_hz, response.srs_g[_AXES.index(a)], req.srs_freqs_hz, curve)
        if not np.isfinite(at):  # no SRS frequency inside the limit's band: nothing to judge
            margins[col] = float("nan")
            continue
        judge(col, f"srs_limit_g.{a}", m, f"SRS above the limit by {-m:.3g} g at {at:.3g} Hz")
    for a, least in req.min_isolation_db.items():
        col = f"margin_min_isolation_{a}_db"
        v = np.nan if response.isolation_db is None or shock else float(response.isolation_db[_AXES.index(a)])
        if np.isnan(v):  # a shock, or an axis the input does not excite
            margins[col] = float("nan")
            continue
        judge(col, f"min_isolation_db.{a}", -v - least,
              f"attenuation {-v:.3g} dB at {req.isolation_hz:g} Hz < {least:g} dB")
    for a, limit in req.max_response_grms_g.items():
        col = f"margin_max_response_grms_{a}_g"
        if not response.random or response.response_grms_g is None:
            margins[col] = float("nan")
            continue
        v = float(response.response_grms_g[_AXES.index(a)])
        judge(col, f"max_response_grms.{a}", limit - v, f"response {v:.3g} grms > {limit:g} grms")
    if req.max_silicone_area_in2 is not None:
        lim = req.max_silicone_area_in2
        judge("margin_max_silicone_area_in2", "max_silicone_area_in2", lim - silicone_area_in2,
              f"silicone area {silicone_area_in2:.4g} in² > {lim:g} in²")
    for a in req.max_damage_ratio:  # judged over the mission, per design (evaluate_damage)
        margins[f"margin_max_damage_ratio_{a}"] = float("nan")
    return margins, reasons


def evaluate_damage(req: Requirements, freqs_hz, life_damage, reference) -> tuple[dict, list[str]]:
    """The ``max_damage_ratio`` margins of one design's life damage, and its failures.

    Parameters
    ----------
    req : Requirements
    freqs_hz : (nf,) array_like
        The FDS frequencies; every one of ``req.damage_at_hz`` must be among them.
    life_damage : (nf, 3) array_like
        The design's life damage per body axis (:func:`batsusp.analysis.durability.mission_damage`).
    reference : (nf,) array_like
        The reference test's FDS at the same frequencies.

    Returns
    -------
    (margins, reasons)
        ``margin_max_damage_ratio_<axis>`` = limit − the largest ratio life / reference over
        ``at_hz`` (dimensionless; ≥ 0 holds); a non-finite ratio fails as "not computed".

    Examples
    --------
    >>> req = Requirements(damage_at_hz=(35.0,), max_damage_ratio={"z": 1.0}, damage_reference="un38.3-t3 z")
    >>> m, why = evaluate_damage(req, [20.0, 35.0], [[0, 0, 9.0], [0, 0, 3.0]], [1.0, 2.0])
    >>> m, why
    ({'margin_max_damage_ratio_z': -0.5}, ['requirement max_damage_ratio.z: life damage 1.5 × the un38.3-t3 z FDS at 35 Hz > 1 (margin -0.5)'])
    """
    f = [float(x) for x in np.asarray(freqs_hz, dtype=float)]
    life = np.asarray(life_damage, dtype=float)
    ref = np.asarray(reference, dtype=float)
    idx = [f.index(float(hz)) for hz in req.damage_at_hz]
    margins: dict = {}
    reasons: list[str] = []
    for a, limit in req.max_damage_ratio.items():
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = life[idx, _AXES.index(a)] / ref[idx]
        k = int(np.argmax(np.where(np.isfinite(ratio), ratio, np.inf)))
        _judge(margins, reasons, f"margin_max_damage_ratio_{a}", f"max_damage_ratio.{a}", limit - float(ratio[k]),
               f"life damage {ratio[k]:.3g} × the {req.damage_reference} FDS at {f[idx[k]]:g} Hz > {limit:g}")
    return margins, reasons
