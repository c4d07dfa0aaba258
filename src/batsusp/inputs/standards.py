"""Named standard test inputs: UN 38.3, GB 38031-2025, ISO 6469-1 (via UL 2271), UN R100, UL 2580, MIL-STD-810H.

The numbers live in ``inputs/standards.json`` (the shipped data, see :mod:`batsusp.core.paths`) with their provenance (document, clause or
table, status: ``R`` read in the standard, ``S`` secondary source, ``D`` derived); this module
is one builder over that data. ``docs/standards.md`` says what each profile is and which
choices batsusp makes where a standard is silent.

- :func:`list_standards` — the shipped profiles as a table.
- :func:`profile` — one profile as plain arrays (PSD breakpoints, sine schedule, pulse), for the
  frequency-domain method and for display.
- :func:`standard_input` — a time record (:class:`batsusp.inputs.records.TrayInput`) of one profile on
  one tray axis, from a config mapping ``{standard: NAME, axis: z, ...options}``.

Accelerations in g use batsusp's g = 9.81 m/s² (:data:`batsusp.core.units.G_M_S2`); the documents'
standard gravity 9.80665 m/s² differs by 0.03 %.
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..core.errors import ConfigError
from ..core.paths import inputs_dir
from ..core.units import G_M_S2

_STATUS_LABEL = {"R": "read in the standard", "S": "secondary source", "D": "derived"}
_KINDS = ("random", "sine_sweep", "sine_dwell", "shock")
_MIN_SAMPLE_RATE_HZ = 2000.0  # floor of the automatic rate (the shipped inputs' rate)
_SAMPLES_PER_PULSE = 20  # at least this many samples per shock pulse
_RATE_PER_TOP_FREQ = 10  # sample rate at least this multiple of a sweep's or PSD's top frequency
_DECAY_S = 0.5  # a shock record runs at least this long after the pulse ends
_DEFAULT_LENGTH_S = {"random": 60.0, "sine_dwell": 10.0, "shock": 1.0}


def _data() -> dict:
    """The profiles file under the data root (``$BATSUSP_DATA`` overrides it, as for catalogues)."""
    return _read_profiles(inputs_dir() / "standards.json")


@functools.lru_cache(maxsize=4)
def _read_profiles(path) -> dict:
    return json.loads(path.read_text(encoding="utf-8"))


# --------------------------------------------------------------------------- structures

@dataclass(frozen=True)
class Provenance:
    """Where one quantity of a profile comes from."""

    quantity: str
    value: str
    document: str
    clause: str
    status: str  # R, S or D
    secondary: str = ""

    @property
    def status_label(self) -> str:
        return _STATUS_LABEL[self.status]


@dataclass(frozen=True)
class PsdAxis:
    """One axis' random-vibration PSD: breakpoints joined by straight lines on log-log axes.

    ``freq_hz`` and ``psd_g2_hz`` are the breakpoints (one-sided, g²/Hz); ``grms_printed_g``
    the overall RMS the document prints; ``duration_s`` the full test time on this axis.
    """

    axis: str
    freq_hz: np.ndarray
    psd_g2_hz: np.ndarray
    grms_printed_g: float
    duration_s: float

    @property
    def grms_g(self) -> float:
        """Overall RMS (g) of the breakpoints by exact log-log integration."""
        return _grms_loglog(self.freq_hz, self.psd_g2_hz)

    def psd_at(self, freq_hz) -> np.ndarray:
        """The PSD (g²/Hz) at ``freq_hz``, log-log interpolated; 0 outside the breakpoints."""
        return _psd_loglog(self.freq_hz, self.psd_g2_hz, freq_hz)


@dataclass(frozen=True)
class SineSchedule:
    """A sine amplitude schedule as segments ``[freq_lo_hz[i], freq_hi_hz[i]]``.

    Each segment holds either a peak acceleration (``peak_lo_g[i]`` at its low end to
    ``peak_hi_g[i]`` at its high end, log-log in between; equal for a constant level) or a
    displacement amplitude ``disp_amp_mm[i]`` (0-to-peak), whose peak acceleration is
    (2πf)²·d. Unused entries are NaN.
    """

    freq_lo_hz: np.ndarray
    freq_hi_hz: np.ndarray
    peak_lo_g: np.ndarray
    peak_hi_g: np.ndarray
    disp_amp_mm: np.ndarray

    def peak_g(self, freq_hz) -> np.ndarray:
        """Peak acceleration (g) of the schedule at ``freq_hz`` (NaN outside it)."""
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        out = np.full(f.shape, np.nan)
        for lo, hi, a0, a1, d in zip(self.freq_lo_hz, self.freq_hi_hz, self.peak_lo_g, self.peak_hi_g, self.disp_amp_mm):
            sel = (f >= lo) & (f <= hi)
            if np.isnan(d) and a0 == a1:
                out[sel] = a0
            elif np.isnan(d):
                out[sel] = np.exp(np.interp(np.log(f[sel]), np.log([lo, hi]), np.log([a0, a1])))
            else:
                out[sel] = (2 * np.pi * f[sel]) ** 2 * d * 1e-3 / G_M_S2
        return out


@dataclass(frozen=True)
class Sweep:
    """A logarithmic sine sweep ``f_start_hz → f_end_hz → f_start_hz`` in ``cycle_s``.

    ``cycles_per_axis`` cycles make the full test, ``duration_per_axis_s`` long.
    """

    f_start_hz: float
    f_end_hz: float
    cycle_s: float
    cycles_per_axis: int
    duration_per_axis_s: float
    schedule: SineSchedule

    @property
    def octaves_per_min(self) -> float:
        return math.log2(self.f_end_hz / self.f_start_hz) / (self.cycle_s / 120.0)


@dataclass(frozen=True)
class Dwell:
    """A fixed-frequency sine: ``peak_g`` per tray axis at ``freq_hz`` for ``duration_per_axis_s``."""

    freq_hz: float
    peak_g: dict
    duration_per_axis_s: float


@dataclass(frozen=True)
class Pulse:
    """A shock pulse: ``shape`` (half_sine, terminal_peak_sawtooth, trapezoid), ``peak_g``, ``duration_ms``.

    For a trapezoid ``corner_t_ms``/``corner_g`` are its four corners (the pulse starts at
    ``corner_t_ms[0]``). ``corridor_lower_t_ms``/``_g`` and ``corridor_upper_t_ms``/``_g`` hold a
    tolerance corridor where the document gives one (else empty arrays).
    """

    shape: str
    peak_g: float
    duration_ms: float
    corner_t_ms: np.ndarray = field(default_factory=lambda: np.zeros(0))
    corner_g: np.ndarray = field(default_factory=lambda: np.zeros(0))
    corridor_lower_t_ms: np.ndarray = field(default_factory=lambda: np.zeros(0))
    corridor_lower_g: np.ndarray = field(default_factory=lambda: np.zeros(0))
    corridor_upper_t_ms: np.ndarray = field(default_factory=lambda: np.zeros(0))
    corridor_upper_g: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def end_ms(self) -> float:
        """Time (ms from the record start) at which the pulse is over."""
        return float(self.corner_t_ms[-1]) if self.shape == "trapezoid" else self.duration_ms

    def accel_g(self, t_s) -> np.ndarray:
        """The pulse (g, positive) sampled at ``t_s`` (s from the record start)."""
        t_ms = np.asarray(t_s, dtype=float) * 1e3
        if self.shape == "trapezoid":
            return np.interp(t_ms, self.corner_t_ms, self.corner_g, left=0.0, right=0.0)
        inside = (t_ms >= 0) & (t_ms <= self.duration_ms)
        u = np.clip(t_ms / self.duration_ms, 0.0, 1.0)
        shape = np.sin(np.pi * u) if self.shape == "half_sine" else u
        return np.where(inside, self.peak_g * shape, 0.0)

    @property
    def delta_v_m_s(self) -> float:
        """Velocity change of the ideal pulse (m/s)."""
        if self.shape == "trapezoid":
            return float(np.trapezoid(self.corner_g, self.corner_t_ms)) * 1e-3 * G_M_S2
        factor = 2 / np.pi if self.shape == "half_sine" else 0.5
        return factor * self.peak_g * G_M_S2 * self.duration_ms * 1e-3


@dataclass(frozen=True)
class Profile:
    """One standard's test profile, resolved for its options (and the battery mass if it has a mass rule).

    Exactly one of ``psd`` (random: tray axis → :class:`PsdAxis`), ``sweep``
    (:class:`Sweep`), ``dwell`` (:class:`Dwell`) or ``pulse`` (:class:`Pulse`) is set, as
    ``kind`` says — except for a mass-rule profile given no mass, where all are ``None`` and
    ``mass_rule`` lists the classes. ``status`` is ``R`` or ``S`` (secondary source);
    ``provenance`` names the source of each quantity.
    """

    name: str
    what: str
    kind: str
    status: str
    source: str
    axes: dict
    options: dict
    choice: dict
    mass_kg: float | None
    label: str
    psd: dict | None = None
    sweep: Sweep | None = None
    dwell: Dwell | None = None
    pulse: Pulse | None = None
    count: dict | None = None
    mass_rule: tuple = ()
    provenance: tuple = ()
    notes: tuple = ()

    @property
    def status_label(self) -> str:
        return _STATUS_LABEL[self.status]

    @property
    def resolved(self) -> bool:
        return any(v is not None for v in (self.psd, self.sweep, self.dwell, self.pulse))

    @property
    def top_freq_hz(self) -> float:
        """The highest frequency the profile excites (0 for a shock)."""
        if self.psd:
            return max(float(p.freq_hz[-1]) for p in self.psd.values())
        if self.sweep:
            return self.sweep.f_end_hz
        if self.dwell:
            return self.dwell.freq_hz
        return 0.0


# --------------------------------------------------------------------------- numerics

def _psd_loglog(freq_bp_hz, psd_bp, freq_hz) -> np.ndarray:
    """PSD breakpoints log-log interpolated at ``freq_hz``; zero outside the breakpoints.

    Parameters
    ----------
    freq_bp_hz : array_like
        Breakpoint frequencies (Hz), increasing.
    psd_bp : array_like
        Breakpoint PSD values (any unit, e.g. g²/Hz), > 0.
    freq_hz : array_like
        Where to evaluate.

    Returns
    -------
    numpy.ndarray
        The PSD at ``freq_hz``.

    Examples
    --------
    >>> round(float(_psd_loglog([10, 40], [1.0, 1.0 / 16], [20])[0]), 12)
    0.25
    """
    f = np.asarray(freq_hz, dtype=float)
    fb, pb = np.asarray(freq_bp_hz, dtype=float), np.asarray(psd_bp, dtype=float)
    out = np.zeros(f.shape)
    inside = (f >= fb[0]) & (f <= fb[-1])
    out[inside] = np.exp(np.interp(np.log(f[inside]), np.log(fb), np.log(pb)))
    return out


def _grms_loglog(freq_hz, psd_g2_hz) -> float:
    """Overall RMS of PSD breakpoints joined by straight lines on log-log axes (exact integral).

    On each segment PSD = W1·(f/f1)^b with b = log(W2/W1)/log(f2/f1); its area is
    W1·f1/(b+1)·((f2/f1)^(b+1) − 1), or W1·f1·ln(f2/f1) when b = −1.

    Parameters
    ----------
    freq_hz : array_like
        Breakpoint frequencies (Hz), increasing.
    psd_g2_hz : array_like
        Breakpoint PSD (g²/Hz, or any unit²/Hz).

    Returns
    -------
    float
        The RMS (g, or the unit).

    Examples
    --------
    >>> round(_grms_loglog([20, 2000], [0.04, 0.04]), 3)
    8.899
    """
    f = np.asarray(freq_hz, dtype=float)
    w = np.asarray(psd_g2_hz, dtype=float)
    area = 0.0
    for f1, f2, w1, w2 in zip(f[:-1], f[1:], w[:-1], w[1:]):
        b = math.log(w2 / w1) / math.log(f2 / f1)
        if abs(b + 1) < 1e-12:
            area += w1 * f1 * math.log(f2 / f1)
        else:
            area += w1 * f1 / (b + 1) * ((f2 / f1) ** (b + 1) - 1)
    return math.sqrt(area)


def _log_sweep_phase(t_s, f_start_hz: float, f_end_hz: float, cycle_s: float):
    """Frequency (Hz) and phase (rad) of an up-and-down logarithmic sweep at ``t_s``.

    Up for ``cycle_s/2`` (f = f_start·e^(k t), k = ln(f_end/f_start)/(cycle_s/2)), then down
    on the mirrored law, the phase continuous throughout.

    Parameters
    ----------
    t_s : array_like
        Times (s) in ``[0, cycle_s]``.
    f_start_hz, f_end_hz : float
        Low and high frequency (Hz).
    cycle_s : float
        Time for one low-high-low cycle (s).

    Returns
    -------
    freq_hz, phase_rad : numpy.ndarray
    """
    t = np.asarray(t_s, dtype=float)
    half = cycle_s / 2.0
    k = math.log(f_end_hz / f_start_hz) / half
    up = t <= half
    tau = np.where(up, t, t - half)
    phase_half = 2 * np.pi * f_start_hz * (f_end_hz / f_start_hz - 1) / k
    freq = np.where(up, f_start_hz * np.exp(k * tau), f_end_hz * np.exp(-k * tau))
    phase = np.where(up, 2 * np.pi * f_start_hz * (np.exp(k * tau) - 1) / k,
                     phase_half + 2 * np.pi * f_end_hz * (1 - np.exp(-k * tau)) / k)
    return freq, phase


def _corridor_trapezoid(lower_ms_g, upper_ms_g):
    """The trapezoid in the middle of an acceleration corridor (corners ``(t_ms, g)``).

    Lower curve A-B-C-D and upper curve E-F-G-H (four points each, as R100 Annex 8C and
    GB 38031 Table 6 print them). Corners: start at the midpoint in time of E and A, reach the
    mean of the two plateau levels at the midpoint of F and B, hold it to the midpoint of G
    and C, end at the midpoint of H and D.

    Parameters
    ----------
    lower_ms_g, upper_ms_g : sequence of (t_ms, g)
        The corridor's lower and upper curves.

    Returns
    -------
    t_ms, accel_g : numpy.ndarray
        The four corners.
    """
    lo, up = np.asarray(lower_ms_g, dtype=float), np.asarray(upper_ms_g, dtype=float)
    t = (lo[:, 0] + up[:, 0]) / 2.0
    level = (lo[1, 1] + up[1, 1]) / 2.0
    return t, np.array([0.0, level, level, 0.0])


# --------------------------------------------------------------------------- resolution

def _err(key: str, msg: str) -> ConfigError:
    return ConfigError(f"inputs[].{key}: {msg}")


def _ref(ref_id: str) -> dict:
    return _data()["refs"][ref_id]


def _prov(quantity: str, value, ref_id: str) -> Provenance:
    r = _ref(ref_id)
    return Provenance(quantity, str(value), r["document"], r["clause"], r["status"], r.get("secondary", ""))


def _derived(quantity: str, value, how: str) -> Provenance:
    return Provenance(quantity, str(value), "batsusp", how, "D")


def _raw(name: str) -> dict:
    data = _data()
    if name in data["profiles"]:
        return data["profiles"][name]
    if name in data["not_shipped"]:
        raise _err("standard", f"{name!r} is not shipped: {data['not_shipped'][name]}")
    raise _err("standard", f"{name!r} is not a shipped standard; allowed: {', '.join(data['profiles'])}")


def _common_options(kind: str, raw: dict) -> dict:
    axes = list(raw["axes"])
    opts = {"axis": {"allowed": axes, "default": axes[0] if len(axes) == 1 else None,
                     "what": "tray axis the profile drives"},
            "name": {"type": "string", "default": None, "what": "input name [default: standard-axis-options]"},
            "sample_rate_hz": {"type": "number", "default": None, "min_exclusive": 0,
                               "what": "record sample rate [default: automatic, see docs/standards.md]"}}
    if kind in _DEFAULT_LENGTH_S:
        opts["length_s"] = {"type": "number", "default": None if kind == "shock" else _DEFAULT_LENGTH_S[kind],
                            "min_exclusive": 0, "what": "record length (s)"}
    if kind == "random":
        opts["seed"] = {"type": "integer", "default": 0, "what": "random-phase seed"}
    return opts


def _validate(name: str, raw: dict, given: Mapping) -> dict:
    """Every option checked against its definition; the chosen values (defaults filled)."""
    defs = {**_common_options(raw["kind"], raw), **raw.get("options", {})}
    choice = {}
    for key, value in given.items():
        if key not in defs:
            raise _err(key, f"not an option of {name}; allowed: {', '.join(['standard', *defs])}")
        d = defs[key]
        if "allowed" in d:
            if key == "axis" and isinstance(value, str):
                value = value.lower()
            if value not in d["allowed"]:
                why = _data()["not_shipped"].get(f"{name}:{value}")
                if why:
                    raise _err(key, f"{value!r} is not shipped for {name}: {why}; allowed: {', '.join(map(str, d['allowed']))}")
                raise _err(key, f"{value!r} not allowed for {name}; allowed: {', '.join(map(str, d['allowed']))}")
        elif d.get("type") == "string":
            if not isinstance(value, str) or not value:
                raise _err(key, f"{value!r} is not a non-empty string")
        elif d.get("type") == "integer":
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise _err(key, f"{value!r} is not an integer")
        else:
            ok = isinstance(value, (int, float, np.number)) and not isinstance(value, bool) and math.isfinite(value)
            if not ok or value <= d.get("min_exclusive", -math.inf):
                raise _err(key, f"{value!r} not allowed; allowed: a number > {d.get('min_exclusive', 0)}")
            value = float(value)
        choice[key] = value
    for key, d in defs.items():
        choice.setdefault(key, d.get("default"))
    link = raw.get("axis_from")
    if link:
        implied = link["map"][choice[link["option"]]]
        if "axis" in given and choice["axis"] != implied:
            raise _err("axis", f"{choice['axis']!r} does not match {link['option']} {choice[link['option']]!r}, "
                               f"which drives axis {implied}; allowed: {implied} or leave axis out")
        choice["axis"] = implied
    return choice


def _in_mass_range(case: dict, mass_kg: float) -> bool:
    lo, hi = case["mass_range_kg"]
    return (lo is None or mass_kg > lo) and (hi is None or mass_kg <= hi)


def _cases(raw: dict, choice: dict) -> list[dict]:
    return [c for c in raw["cases"] if all(choice.get(k) == v for k, v in c.get("when", {}).items())]


def _range_text(case: dict) -> str:
    lo, hi = case["mass_range_kg"]
    if lo is None:
        return f"<= {hi:g} kg"
    return f"> {lo:g} kg" if hi is None else f"> {lo:g} kg to {hi:g} kg"


def _pulse_text(p: dict) -> str:
    if "peak_coeff_g2_kg" in p:
        level = f"min({p['peak_cap_g']:g}, sqrt({p['peak_coeff_g2_kg']:g}/m_kg)) g"
    elif "peak_from_sawtooth_g" in p:
        level = f"pi/4 x {p['peak_from_sawtooth_g']:g} g"
    else:
        level = f"{p.get('peak_g', '?')} g"
    return f"{p['shape']} {level}, {p['duration_ms']:g} ms"


def _schedule(seg: dict, boundaries: str, prov: list) -> SineSchedule:
    rows = seg["rows"]
    lo = np.array([r["freq_hz"][0] for r in rows], dtype=float)
    hi = np.array([r["freq_hz"][1] for r in rows], dtype=float)
    a0, a1, d = (np.full(len(rows), np.nan) for _ in range(3))
    for i, r in enumerate(rows):
        if "disp_amp_mm" in r:
            d[i] = r["disp_amp_mm"]
            prov.append(_prov(f"segment {i + 1}: displacement amplitude (mm, 0-pk)", r["disp_amp_mm"], seg["ref"]))
            continue
        if "peak_g" in r:
            a0[i] = a1[i] = r["peak_g"]
            prov.append(_prov(f"segment {i + 1}: peak acceleration (g)", r["peak_g"], seg["ref"]))
        else:
            v = np.atleast_1d(np.asarray(r["peak_m_s2"], dtype=float))
            a0[i], a1[i] = v[0] / G_M_S2, v[-1] / G_M_S2
            prov.append(_prov(f"segment {i + 1}: peak acceleration (m/s2)", r["peak_m_s2"], seg["ref"]))
        prov.append(_prov(f"segment {i + 1}: frequency range (Hz)", r["freq_hz"], seg["ref"]))
    for i, r in enumerate(rows):
        if "disp_amp_mm" in r:
            prov.append(_prov(f"segment {i + 1}: frequency range as printed (Hz)", r.get("printed", r["freq_hz"]), seg["ref"]))
    if boundaries == "crossover":
        # a displacement segment meets its acceleration neighbours where (2πf)²·d equals their level
        for i in range(len(rows)):
            if np.isnan(d[i]):
                continue
            for j, side in ((i - 1, "lo"), (i + 1, "hi")):
                if 0 <= j < len(rows) and not np.isnan(a0[j]):
                    f = math.sqrt((a1[j] if side == "lo" else a0[j]) * G_M_S2 / (d[i] * 1e-3)) / (2 * np.pi)
                    if side == "lo":
                        lo[i], hi[j] = f, f
                    else:
                        hi[i], lo[j] = f, f
                    prov.append(_derived(f"crossover {j + 1}/{i + 1} (Hz)", f"{f:.2f}",
                                         "where (2 pi f)^2 d equals the neighbouring peak (printed boundaries are rounded)"))
    return SineSchedule(lo, hi, a0, a1, d)


def profile(name: str, mass_kg: float | None = None, **options) -> Profile:
    """One shipped profile as plain arrays, resolved for ``options`` (defaults where absent).

    Parameters
    ----------
    name : str
        A name of :func:`list_standards` (``un38.3-t4``, ``gb38031-2025-random``, …).
    mass_kg : float, optional
        Battery mass (kg), for profiles with a mass rule (``un38.3-t3``, ``un38.3-t4``,
        ``ul2580-shock`` off-road). Without it such a profile is returned unresolved
        (``psd``/``sweep``/``pulse`` None) with ``mass_rule`` listing the classes.
    **options
        The profile's choice options, as in :func:`standard_input` (``vehicle='m1n1'``,
        ``curve='envelope'``, ``sweep_minutes=15``, …).

    Returns
    -------
    Profile
        ``psd`` maps tray axis → :class:`PsdAxis` (``freq_hz``, ``psd_g2_hz``,
        ``grms_printed_g``, ``duration_s``); ``sweep`` is a :class:`Sweep` with its
        :class:`SineSchedule`; ``dwell`` a :class:`Dwell`; ``pulse`` a :class:`Pulse`.

    Raises
    ------
    batsusp.core.errors.ConfigError
        Unknown name, a name not shipped (with the reason), a bad option, or a mass outside
        what the document covers.

    Examples
    --------
    >>> p = profile("gb38031-2025-random", vehicle="m1n1")
    >>> p.psd["z"].freq_hz.tolist()
    [5.0, 15.0, 65.0, 100.0, 200.0]
    >>> round(profile("un38.3-t4", mass_kg=724).pulse.peak_g, 2)
    6.44
    """
    raw = _raw(name)
    if mass_kg is not None and not (isinstance(mass_kg, (int, float)) and math.isfinite(mass_kg) and mass_kg > 0):
        raise ConfigError(f"battery.mass_kg: {mass_kg!r} not allowed; allowed: a mass > 0 kg")
    choice = _validate(name, raw, options)
    kind = raw["kind"]
    cases = _cases(raw, choice)
    refs = _refs_of(raw)
    status = "S" if any(_ref(r)["status"] == "S" for r in refs) else "R"
    source = "; ".join(dict.fromkeys(f"{_ref(r)['document']} {_ref(r)['clause']}" for r in refs))
    mass_rule = tuple({"label": c["label"], "mass": _range_text(c),
                       "level": c.get("not_shipped") and f"not shipped: {c['not_shipped']}" or _case_text(kind, c)}
                      for c in cases if "mass_range_kg" in c)
    base = dict(name=name, what=raw["what"], kind=kind, status=status, source=source, axes=dict(raw["axes"]),
                options={k: v for k, v in {**_common_options(kind, raw), **raw.get("options", {})}.items()},
                choice=choice, mass_kg=mass_kg, mass_rule=mass_rule)
    if mass_rule and mass_kg is None:
        return Profile(label="depends on the battery mass", **base)
    if mass_rule:
        cases = [c for c in cases if _in_mass_range(c, mass_kg)]
    (case,) = cases
    if "not_shipped" in case:
        raise ConfigError(f"battery.mass_kg: {mass_kg:g} kg is not shipped for {name} ({case['label']}): {case['not_shipped']}")
    prov: list[Provenance] = []
    if "mass_range_kg" in case:
        prov.append(_prov(f"mass class {case['label']}", _range_text(case), case["mass_ref"]))
    out = dict(base, label=case["label"])
    count = case.get("count", raw.get("count"))
    if count:
        out["count"] = {k: v for k, v in count.items() if k != "ref"}
        prov.append(_prov("number of shocks", count["total"], count["ref"]))
    if kind == "random":
        out["psd"] = _psd(case["psd"], raw, prov)
    elif kind == "sine_sweep":
        sw = raw["sweep"]
        cycle_min = choice["sweep_minutes"]
        sched = _schedule(case["segments"], sw["boundaries"], prov)
        out["sweep"] = Sweep(float(sw["f_start_hz"]), float(sw["f_end_hz"]), cycle_min * 60.0, int(sw["cycles_per_axis"]),
                             sw["hours_per_axis"] * 3600.0, sched)
        prov += [_prov("sweep (Hz), logarithmic", f"{sw['f_start_hz']}-{sw['f_end_hz']}-{sw['f_start_hz']}", sw["ref"]),
                 _prov("minutes per cycle", sw["cycle_minutes"], sw["ref"]),
                 _prov("cycles per axis", sw["cycles_per_axis"], sw["ref"]),
                 _prov("hours per axis", sw["hours_per_axis"], sw["ref"])]
        for r in case["segments"]["rows"]:
            if "law" in r:
                out["notes"] = (f"{r['freq_hz'][0]}-{r['freq_hz'][1]} Hz: {r['printed']}",)
    elif kind == "sine_dwell":
        dw = case["dwell"]
        out["dwell"] = Dwell(float(dw["freq_hz"]), {a: float(v) for a, v in dw["peak_g"].items()}, dw["hours_per_axis"] * 3600.0)
        prov += [_prov("frequency (Hz)", dw["freq_hz"], dw["ref"]),
                 _prov("peak acceleration (g) x/y/z", "/".join(str(dw["peak_g"][a]) for a in "xyz"), dw["ref"]),
                 _prov("hours per axis", dw["hours_per_axis"], dw["ref"])]
    else:
        out["pulse"] = _pulse(case, mass_kg, prov)
        if case["pulse"]["shape"] == "corridor_trapezoid":
            out["notes"] = ("the document gives a corridor, not a pulse: batsusp uses the trapezoid in its middle "
                            "(corners at the time midpoints of the corridor's corners, plateau at the mean of its plateaus)",)
    return Profile(provenance=tuple(prov), **out)


def _case_text(kind: str, case: dict) -> str:
    if "pulse" in case:
        return _pulse_text(case["pulse"])
    if "segments" in case:
        parts = []
        for r in case["segments"]["rows"]:
            lvl = f"{r['disp_amp_mm']} mm" if "disp_amp_mm" in r else f"{r.get('peak_g', r.get('peak_m_s2'))} {'g' if 'peak_g' in r else 'm/s2'}"
            parts.append(f"{r['freq_hz'][0]}-{r['freq_hz'][1]} Hz {lvl}")
        return ", ".join(parts)
    return case["label"]


def _refs_of(raw: dict) -> list[str]:
    found = []

    def walk(x):
        if isinstance(x, dict):
            for k, v in x.items():
                if k in ("ref", "mass_ref", "axes_ref") and isinstance(v, str):
                    found.append(v)
                else:
                    walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)

    walk(raw)
    return list(dict.fromkeys(found))


def _psd(psd: dict, raw: dict, prov: list) -> dict:
    hours = psd["hours_per_axis"]
    prov.append(_prov("hours per axis" + (f" per {psd['per_distance_km']} km (scale linearly with distance)"
                                          if "per_distance_km" in psd else ""), f"{hours:g}", psd["ref"]))
    out = {}
    for key, ax in psd["axes"].items():
        f = np.asarray(ax["freq_hz"], dtype=float)
        if "psd_m2_s4_hz" in ax:
            p = np.asarray(ax["psd_m2_s4_hz"], dtype=float) / G_M_S2**2
            printed = ax["rms_printed_m_s2"] / G_M_S2
            prov += [_prov(f"{key}: breakpoints (Hz, (m/s2)2/Hz)", list(zip(ax["freq_hz"], ax["psd_m2_s4_hz"])), psd["ref"]),
                     _prov(f"{key}: printed RMS (m/s2)", ax["rms_printed_m_s2"], psd["ref"]),
                     _derived(f"{key}: g2/Hz", np.round(p, 7).tolist(), "(m/s2)2/Hz divided by 9.81^2")]
        else:
            p = np.asarray(ax["psd_g2_hz"], dtype=float)
            printed = float(ax["grms_printed"])
            prov += [_prov(f"{key}: breakpoints (Hz, g2/Hz)", list(zip(ax["freq_hz"], ax["psd_g2_hz"])), psd["ref"]),
                     _prov(f"{key}: printed grms", ax["grms_printed"], psd["ref"])]
        prov.append(_derived(f"{key}: grms by log-log integration", f"{_grms_loglog(f, p):.4f}", "exact integral of the breakpoints"))
        axes = list(raw["axes"]) if key == "all" else [key]
        for a in axes:
            out[a] = PsdAxis(a, f, p, printed, hours * 3600.0)
    return {a: out[a] for a in "xyz" if a in out}


def _pulse(case: dict, mass_kg, prov: list) -> Pulse:
    p = case["pulse"]
    shape = p["shape"]
    if shape == "corridor_trapezoid":
        c = case["corridor"]
        t, g = _corridor_trapezoid(c["lower_ms_g"], c["upper_ms_g"])
        prov += [_prov("corridor lower (ms, g)", c["lower_ms_g"], c["ref"]), _prov("corridor upper (ms, g)", c["upper_ms_g"], c["ref"]),
                 _derived("trapezoid corners (ms, g)", [[float(a), float(b)] for a, b in zip(t, g)], "middle of the corridor")]
        return Pulse("trapezoid", float(g[1]), float(t[-1] - t[0]), t, g, *_corridor_arrays(c))
    dur = float(p["duration_ms"])
    if "peak_coeff_g2_kg" in p:
        peak = min(float(p["peak_cap_g"]), math.sqrt(p["peak_coeff_g2_kg"] / mass_kg))
        prov += [_prov("peak rule (g)", f"min({p['peak_cap_g']}, sqrt({p['peak_coeff_g2_kg']}/m_kg))", p["ref"]),
                 _derived("peak at the battery mass (g)", f"{peak:.3f}", f"the rule at {mass_kg:g} kg")]
    elif "peak_from_sawtooth_g" in p:
        peak = math.pi / 4 * p["peak_from_sawtooth_g"]
        prov += [_prov("sawtooth peak (g) and the equal-velocity half-sine rule A = pi/4 A_saw", p["peak_from_sawtooth_g"], p["ref"]),
                 _derived("half-sine peak (g)", f"{peak:.3f}", "pi/4 x sawtooth peak")]
    else:
        peak = float(p["peak_g"])
        prov.append(_prov("peak (g)", p["peak_g"], p["ref"]))
    prov += [_prov("pulse shape", shape, p["ref"]), _prov("duration (ms)", p["duration_ms"], p["ref"])]
    arrays = _corridor_arrays(case["corridor"]) if "corridor" in case else ()
    if "corridor" in case:
        prov += [_prov("tolerance corridor lower (ms, g)", case["corridor"]["lower_ms_g"], case["corridor"]["ref"]),
                 _prov("tolerance corridor upper (ms, g)", case["corridor"]["upper_ms_g"], case["corridor"]["ref"])]
    return Pulse(shape, peak, dur, np.zeros(0), np.zeros(0), *arrays)


def _corridor_arrays(c: dict):
    lo, up = np.asarray(c["lower_ms_g"], dtype=float), np.asarray(c["upper_ms_g"], dtype=float)
    return lo[:, 0], lo[:, 1], up[:, 0], up[:, 1]


# --------------------------------------------------------------------------- public table

def list_standards():
    """The shipped standard profiles.

    Returns
    -------
    pandas.DataFrame
        Columns ``name``, ``what``, ``kind`` (random, sine_sweep, sine_dwell, shock),
        ``status`` (``read in the standard`` or ``secondary source``), ``source`` (documents
        and clauses).

    Examples
    --------
    >>> "un38.3-t4" in set(list_standards()["name"])
    True
    """
    import pandas as pd

    rows = []
    for name, raw in _data()["profiles"].items():
        refs = _refs_of(raw)
        status = "S" if any(_ref(r)["status"] == "S" for r in refs) else "R"
        rows.append({"name": name, "what": raw["what"], "kind": raw["kind"], "status": _STATUS_LABEL[status],
                     "source": "; ".join(dict.fromkeys(_ref(r)["document"] for r in refs))})
    return pd.DataFrame(rows, columns=["name", "what", "kind", "status", "source"])


def _not_shipped() -> dict:
    """Profiles and options batsusp does not ship, each with the reason (name → reason)."""
    return dict(_data()["not_shipped"])


# --------------------------------------------------------------------------- records

def _min_sample_rate_hz(prof: Profile) -> float:
    """The lowest sample rate a record of ``prof`` may use (Hz).

    At least ``_SAMPLES_PER_PULSE`` (20) samples per shock pulse and ``_RATE_PER_TOP_FREQ``
    (10) times the top frequency of a sweep, dwell or PSD.
    """
    if prof.pulse is not None:
        return _SAMPLES_PER_PULSE / (prof.pulse.duration_ms * 1e-3)
    return _RATE_PER_TOP_FREQ * prof.top_freq_hz


def _default_sample_rate_hz(prof: Profile) -> float:
    """The automatic sample rate (Hz): the minimum rounded up to 1 kHz, and at least 2 kHz."""
    return max(_MIN_SAMPLE_RATE_HZ, 1000.0 * math.ceil(_min_sample_rate_hz(prof) / 1000.0 - 1e-9))


def standard_input(spec: Mapping, mass_kg: float | None = None, sample_rate_hz: float | None = None):
    """A tray input (time record) of a named standard profile on one tray axis.

    Parameters
    ----------
    spec : mapping
        ``{standard: NAME, axis: x|y|z, ...options}``. Options common to all: ``name`` (the
        input's name), ``sample_rate_hz`` (Hz; overrides the argument). Random: ``length_s``
        (s, default 60), ``seed`` (int, default 0). Sine dwell: ``length_s`` (s, default 10).
        Sine sweep: ``sweep_minutes`` (min per low-high-low cycle, default the standard's 15;
        the record is one cycle). Shock: ``length_s`` (s, default max(1, pulse end + 0.5)).
        Per profile: ``vehicle``, ``curve``, ``category``, ``direction``, ``sign``, ``use``,
        ``materiel``, ``pulse`` (see ``docs/standards.md``).
    mass_kg : float, optional
        Battery mass (kg, the config's ``battery.mass_kg``); needed by the mass rules.
    sample_rate_hz : float, optional
        Record sample rate (Hz). Default automatic: :func:`_default_sample_rate_hz`. A rate
        below :func:`_min_sample_rate_hz` is refused.

    Returns
    -------
    batsusp.inputs.records.TrayInput
        ``kind`` ``vibration`` (random, sine) or ``shock`` (pulses); the other axes are zero.
        ``meta`` holds ``standard``, ``options``, ``mass_kg``, ``status``, ``source``, the
        full test time ``full_duration_per_axis_s`` and the profile's kind ``profile_kind``
        (random, sine_sweep, sine_dwell, shock).

    Raises
    ------
    batsusp.core.errors.ConfigError
        One line ``inputs[].<key>: <what is wrong; allowed: …>`` for a bad option, a missing
        mass (``inputs[].standard``), or a profile or option that is not shipped.

    Examples
    --------
    >>> inp = standard_input({"standard": "un38.3-t4", "axis": "z"}, mass_kg=724)
    >>> inp.kind, round(float(inp.accel_g[:, 2].max()), 2)
    ('shock', 6.44)
    """
    from .tray import TrayInput, psd_noise

    if not isinstance(spec, Mapping) or "standard" not in spec:
        raise _err("standard", f"{spec!r} names no standard; allowed: a mapping {{standard: NAME, axis: x|y|z, ...}}")
    spec = dict(spec)
    name = spec.pop("standard")
    if not isinstance(name, str):
        raise _err("standard", f"{name!r} is not a name; allowed: {', '.join(_data()['profiles'])}")
    raw = _raw(name)
    choice = _validate(name, raw, spec)
    if choice["axis"] is None:
        raise _err("axis", f"missing for {name}; allowed: {', '.join(raw['axes'])}")
    if mass_kg is None and any("mass_range_kg" in c for c in _cases(raw, choice)):
        raise _err("standard", f"{name} has a mass rule and needs the battery mass (battery.mass_kg); none was given")
    resolving = {k: v for k, v in choice.items() if k in raw.get("options", {})}
    prof = profile(name, mass_kg=mass_kg, **resolving)
    axis = choice["axis"]
    i_axis = "xyz".index(axis)
    rate = choice["sample_rate_hz"] or sample_rate_hz
    if rate is None:
        rate = _default_sample_rate_hz(prof)
    elif rate < _min_sample_rate_hz(prof) - 1e-9:
        raise _err("sample_rate_hz", f"{rate:g} is too low for {name}; allowed: >= {_min_sample_rate_hz(prof):g} Hz "
                                     f"({'20 samples per pulse' if prof.pulse else '10 x the top frequency'})")
    rate = float(rate)

    if prof.kind == "shock":
        end_s = prof.pulse.end_ms * 1e-3
        length = choice["length_s"] if choice["length_s"] is not None else max(_DEFAULT_LENGTH_S["shock"], end_s + _DECAY_S)
        if length < end_s + _DECAY_S - 1e-12:
            raise _err("length_s", f"{length:g} is too short for {name}; allowed: >= {end_s + _DECAY_S:g} s "
                                   f"(the pulse plus {_DECAY_S} s for the response to decay)")
        t = np.arange(int(round(length * rate))) / rate
        sign = -1.0 if "-" in (choice.get("direction"), choice.get("sign")) else 1.0
        trace_g = sign * prof.pulse.accel_g(t)
        full_s = None
        how = f"{prof.pulse.shape} {sign * prof.pulse.peak_g:+.3g} g {prof.pulse.duration_ms:g} ms"
    elif prof.kind == "random":
        n = int(round(choice["length_s"] * rate))
        rng = np.random.default_rng(choice["seed"])
        p = prof.psd[axis]
        trace_g = psd_noise(p.freq_hz, p.psd_g2_hz, n, rate, rng)
        full_s = p.duration_s
        how = f"Gaussian random-phase record of the {p.grms_printed_g:.3g} grms PSD, {choice['length_s']:g} s (seed {choice['seed']})"
    elif prof.kind == "sine_dwell":
        t = np.arange(int(round(choice["length_s"] * rate))) / rate
        peak = prof.dwell.peak_g[axis]
        trace_g = peak * np.sin(2 * np.pi * prof.dwell.freq_hz * t)
        full_s = prof.dwell.duration_per_axis_s
        how = f"sine {peak:g} g at {prof.dwell.freq_hz:g} Hz, {choice['length_s']:g} s"
    else:
        sw = prof.sweep
        t = np.arange(int(round(sw.cycle_s * rate))) / rate
        freq, phase = _log_sweep_phase(t, sw.f_start_hz, sw.f_end_hz, sw.cycle_s)
        trace_g = sw.schedule.peak_g(np.clip(freq, sw.f_start_hz, sw.f_end_hz)) * np.sin(phase)
        full_s = sw.duration_per_axis_s
        how = f"log sweep {sw.f_start_hz:g}-{sw.f_end_hz:g}-{sw.f_start_hz:g} Hz in {sw.cycle_s / 60:g} min (one cycle)"

    acc = np.zeros((trace_g.size, 3))
    acc[:, i_axis] = trace_g * G_M_S2
    explicit = [{"+": "pos", "-": "neg"}.get(v, v) if isinstance(v, str) else f"{k}{v:g}"
                for k, v in spec.items() if k in raw.get("options", {})]
    in_name = choice["name"] or "-".join([name, axis, *explicit])
    label = "secondary source" if prof.status == "S" else "read in the standard"
    mass_txt = f", battery {mass_kg:g} kg" if mass_kg is not None else ""
    meta = {"standard": name, "options": {k: v for k, v in choice.items() if k not in ("name",)}, "mass_kg": mass_kg,
            "status": label, "source": prof.source, "case": prof.label, "full_duration_per_axis_s": full_s,
            "profile_kind": prof.kind,
            "profile_options": resolving}  # what profile() needs to rebuild it (batsusp.analysis.frequency.input_spectrum)
    return TrayInput(in_name, acc, rate, "shock" if prof.kind == "shock" else "vibration",
                     provenance=f"standard:{name} ({label}: {prof.source})",
                     description=f"{name} ({prof.label}{mass_txt}) on {axis}: {how}", meta=meta)


def with_length(inp, length_s: float):
    """The input ``inp`` (made by :func:`standard_input`, then scaled, with its ``method`` and
    ``exposure``) on a record of ``length_s`` instead: the same standard, options, seed, sample
    rate, scale and name, a longer realisation of the same spectrum (a random record) or more
    cycles (a sine dwell). What a row the record leaves unresolved is rerun on
    (:func:`batsusp.analysis.extremes.longer_input`).

    >>> inp = standard_input({"standard": "mil-std-810h-514.8-cwv", "axis": "z"})
    >>> longer = with_length(inp, 120.0)
    >>> longer.name == inp.name, longer.duration_s, longer.meta["options"]["length_s"]
    (True, 120.0, 120.0)
    """
    meta = inp.meta
    opts = {k: v for k, v in meta["options"].items() if v is not None}
    out = standard_input({"standard": meta["standard"], **opts, "length_s": float(length_s)},
                         mass_kg=meta.get("mass_kg"), sample_rate_hz=inp.sample_rate_hz)
    scale = float(meta.get("scale", 1.0))
    extra = {k: v for k, v in meta.items() if k not in out.meta}  # scale, method, exposure
    extra["full_duration_per_axis_s"] = meta.get("full_duration_per_axis_s")  # the same test judged
    return type(out)(inp.name, out.accel_m_s2 * scale, out.sample_rate_hz, out.kind, out.provenance,
                     out.description + (f" × {scale:g}" if scale != 1.0 else ""), {**out.meta, **extra})


def exposure_blocks(inp, block: int = 2**18):
    """The full test per axis of a random standard's input ``inp`` (made by
    :func:`standard_input`), block by block: (n, 3) tray accelerations (m/s²) of at most
    ``block`` samples each, ``full_duration_per_axis_s`` in all, at the input's rate, level
    and scale.

    The record is :func:`batsusp.inputs.tray.psd_noise_blocks` of the axis' PSD from the input's seed:
    the same spectrum and statistics as the input's own record (a different realisation of
    it), stationary and without joints, in the memory of one block.
    """
    from .tray import psd_noise_blocks

    meta = inp.meta
    prof = profile(meta["standard"], mass_kg=meta.get("mass_kg"), **meta.get("profile_options", {}))
    axis = meta["options"]["axis"]
    p = prof.psd[axis]
    gain = G_M_S2 * float(meta.get("scale", 1.0))
    i = "xyz".index(axis)
    n = int(round(float(meta["full_duration_per_axis_s"]) * inp.sample_rate_hz))
    for y in psd_noise_blocks(p.freq_hz, p.psd_g2_hz, n, inp.sample_rate_hz, meta["options"]["seed"], block):
        out = np.zeros((y.size, 3))
        out[:, i] = y * gain
        yield out


# --------------------------------------------------------------------------- display

def _hours(seconds: float) -> str:
    return f"{seconds / 3600:g} h" if seconds >= 7200 else f"{seconds / 60:g} min"


def describe(prof: Profile) -> list[str]:
    """Lines describing a profile: levels, durations and the source of each value.

    Values from secondary sources are marked ``secondary source``.
    """
    lines = [f"{prof.name}: {prof.what}", f"  kind: {prof.kind}; status: {prof.status_label}; case: {prof.label}",
             "  axes: " + ", ".join(f"{a} = {w}" for a, w in prof.axes.items())]
    chosen = {k: v for k, v in prof.choice.items() if k in ("vehicle", "curve", "category", "direction", "sign", "use", "materiel", "pulse")}
    if chosen:
        lines.append("  options: " + ", ".join(f"{k}={v}" for k, v in chosen.items()))
    if prof.mass_rule:
        lines.append("  mass rule:" + ("" if prof.mass_kg is None else f" (battery {prof.mass_kg:g} kg)"))
        lines += [f"    {r['mass']}: {r['level']}" for r in prof.mass_rule]
    if prof.psd:
        for a, p in prof.psd.items():
            bps = ", ".join(f"{f:g}:{w:.3g}" for f, w in zip(p.freq_hz, p.psd_g2_hz))
            lines.append(f"  {a}: {bps} (Hz:g2/Hz); grms printed {p.grms_printed_g:.3f}, log-log {p.grms_g:.3f}; "
                         f"full test {_hours(p.duration_s)}")
    if prof.sweep:
        s = prof.sweep
        lines.append(f"  sweep {s.f_start_hz:g}-{s.f_end_hz:g}-{s.f_start_hz:g} Hz, logarithmic, {s.cycle_s / 60:g} min per cycle "
                     f"({s.octaves_per_min:.3f} oct/min), {s.cycles_per_axis} cycles = {_hours(s.duration_per_axis_s)} per axis")
        sc = s.schedule
        for lo, hi, a0, a1, d in zip(sc.freq_lo_hz, sc.freq_hi_hz, sc.peak_lo_g, sc.peak_hi_g, sc.disp_amp_mm):
            lvl = f"{d:g} mm amplitude" if not np.isnan(d) else (f"{a0:.3g} g peak" if a0 == a1 else f"{a0:.3g} -> {a1:.3g} g peak (log-log)")
            lines.append(f"    {lo:.2f}-{hi:.2f} Hz: {lvl}")
    if prof.dwell:
        d = prof.dwell
        lines.append(f"  sine dwell {d.freq_hz:g} Hz, peak " + ", ".join(f"{a} {v:g} g" for a, v in d.peak_g.items())
                     + f"; {_hours(d.duration_per_axis_s)} per axis")
    if prof.pulse:
        p = prof.pulse
        lines.append(f"  pulse {p.shape} {p.peak_g:.4g} g, {p.duration_ms:g} ms, delta-V {p.delta_v_m_s:.2f} m/s")
        if p.shape == "trapezoid":
            lines.append("    corners (ms, g): " + ", ".join(f"({t:g}, {g:g})" for t, g in zip(p.corner_t_ms, p.corner_g)))
    if prof.count:
        lines.append(f"  shocks: {prof.count.get('total')} in all")
    for n in prof.notes:
        lines.append(f"  note: {n}")
    if prof.provenance:
        lines.append("  provenance:")
        for pv in prof.provenance:
            src = f"batsusp: {pv.clause}" if pv.status == "D" else f"{pv.document}, {pv.clause}"
            extra = f"; via {pv.secondary}" if pv.secondary else ""
            lines.append(f"    [{pv.status}] {pv.quantity} = {pv.value}  — {src} ({pv.status_label}{extra})")
    return lines


def standards_table():
    """:func:`list_standards` as the table ``batsusp standards list`` prints
    (:class:`batsusp.core.tables.Table`), the profiles not shipped in its notes."""
    from ..core.tables import Column, Table

    return Table("standards", list_standards().to_dict("records"),
                 [Column("name", align="<"), Column("kind", align="<"), Column("status", align="<"), Column("what", align="<")],
                 notes=["", "not shipped: " + ", ".join(_not_shipped()) + " (see docs/standards.md)"])
