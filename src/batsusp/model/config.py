"""The YAML config schema (pydantic), and one-line error messages that name the key.

One schema serves a single design and a sweep: a sweep config is a design config plus a
``sweep:`` mapping from dotted key paths to lists of values (see :mod:`batsusp.sweep`).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from ..core.errors import ConfigError
from ..inputs.shipped import resolve_config


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=False)


class BatteryConfig(_Strict):
    mass_kg: float = Field(gt=0)
    size_m: list[float]

    @field_validator("size_m")
    @classmethod
    def _positive(cls, v):
        if len(v) != 3:
            raise ValueError(f"needs 3 lengths in metres [Lx, Ly, Lz], got {len(v)}")
        if any(s <= 0 for s in v):
            raise ValueError("every dimension must be > 0 (metres: [Lx, Ly, Lz])")
        return v


class ClearanceConfig(_Strict):
    """Battery-to-tray gaps in inches (D.1 Step 3); X and Y are the same on both sides."""

    x: float = Field(gt=0)
    y: float = Field(gt=0)
    top: float = Field(gt=0)
    bottom: float = Field(gt=0)


class IsolatorConfig(_Strict):
    part: Union[str, dict[str, Any]]
    points: Union[list[int], Literal["auto"]] = "auto"
    count: int | None = Field(default=None, gt=0)


class DampingConfig(_Strict):
    """Isolator damping ratios (Fig 4-5) and the supplementary damping of section 7.5.2."""

    zeta_low: float = Field(default=0.05, ge=0)
    zeta_high: float = Field(default=0.15, ge=0)
    breakpoint_frac: float = Field(default=0.5, gt=0)
    extra_zeta: float = Field(default=0.0, ge=0)
    constant_zeta: float | None = Field(default=None, ge=0)


class BumpStopConfig(_Strict):
    """One direction group (x, y, top, bottom) of bump stops.

    ``material: linear`` takes ``stiffness_n_m`` (per element) and ``zeta``; a silicone takes
    ``sheets``, ``sheet_thickness_in`` (default: the catalogue's) and ``area_in2`` (per point).
    """

    material: Union[str, dict[str, float]]
    points: list[int]
    engage_frac: float = Field(ge=0)
    sheets: int | None = Field(default=None, ge=1)
    sheet_thickness_in: float | None = Field(default=None, gt=0)
    area_in2: float | None = Field(default=None, gt=0)
    stiffness_n_m: float | None = Field(default=None, ge=0)
    zeta: float | None = Field(default=None, ge=0)


_GroupName = Literal["x", "y", "top", "bottom"]
_Fraction = Annotated[float, Field(ge=0, le=1)]


class ToleranceConfig(_Strict):
    """± fractions of the uncertain parameters (batsusp.analysis.uncertainty); a key left out takes the
    default of its catalogue values' source tags (batsusp.model.catalog.SOURCE_TOLERANCE)."""

    k_shear: float | None = Field(default=None, ge=0, lt=1)
    k_roll: float | None = Field(default=None, ge=0, lt=1)
    k_comp: float | None = Field(default=None, ge=0, lt=1)
    k_tension: float | None = Field(default=None, ge=0, lt=1)
    zeta: float | None = Field(default=None, ge=0, lt=1)
    travel: float | None = Field(default=None, ge=0, lt=1)
    silicone_pressure: float | None = Field(default=None, ge=0, lt=1)


class UncertaintyConfig(_Strict):
    """Feasibility under tolerances: up to ``samples`` Latin hypercube draws per design (issue 13),
    run ``batch`` at a time until the verdict is decided (docs/model.md §16.2): ``confidence`` is
    that of the Clopper–Pearson interval that stops a design early (1: only a verdict the samples
    left cannot change stops it); ``batch`` ≥ ``samples`` runs every sample."""

    samples: int = Field(default=64, ge=1, le=4096)
    seed: int = Field(default=1, ge=0)
    tolerance: ToleranceConfig = ToleranceConfig()
    p_required: float = Field(default=0.95, gt=0, le=1)
    confidence: float = Field(default=0.95, gt=0, le=1)
    batch: int = Field(default=2, ge=1, le=4096)


class AxisLimitsConfig(_Strict):
    """A limit per body axis (at least one); an axis left out is not limited."""

    x: float | None = Field(default=None, gt=0)
    y: float | None = Field(default=None, gt=0)
    z: float | None = Field(default=None, gt=0)

    @model_validator(mode="after")
    def _one_axis(self):
        if self.x is None and self.y is None and self.z is None:
            raise ValueError("needs a limit for at least one axis (x, y, z)")
        return self


class SrsLimitConfig(_Strict):
    """An SRS limit curve (g) per axis at ``freqs_hz``, log-log between them (maximax, Q = 10)."""

    freqs_hz: list[float]
    x: list[float] | None = None
    y: list[float] | None = None
    z: list[float] | None = None

    @field_validator("freqs_hz")
    @classmethod
    def _rising(cls, v):
        if len(v) < 2 or any(f <= 0 for f in v) or any(b <= a for a, b in zip(v, v[1:])):
            raise ValueError("needs at least 2 frequencies > 0 Hz, increasing")
        return v

    @model_validator(mode="after")
    def _curves(self):
        given = [(ax, getattr(self, ax)) for ax in ("x", "y", "z") if getattr(self, ax) is not None]
        if not given:
            raise ValueError("needs a limit curve for at least one axis (x, y, z), one value (g) per freqs_hz")
        for ax, curve in given:
            if len(curve) != len(self.freqs_hz) or any(g <= 0 for g in curve):
                raise ValueError(f"{ax}: needs {len(self.freqs_hz)} limits > 0 g, one per freqs_hz (got {curve})")
        return self


class IsolationRequirementConfig(_Strict):
    """Least attenuation (dB, positive: the response below the input) per axis at ``at_hz``."""

    at_hz: float = Field(default=35.0, gt=0)
    x: float | None = None
    y: float | None = None
    z: float | None = None

    @model_validator(mode="after")
    def _one_axis(self):
        if self.x is None and self.y is None and self.z is None:
            raise ValueError("needs a least attenuation (dB) for at least one axis (x, y, z)")
        return self


#: frequencies (Hz), at least one, each > 0
_FrequenciesHz = Annotated[list[Annotated[float, Field(gt=0)]], Field(min_length=1)]


class DamageReferenceConfig(_Strict):
    """The test whose FDS bounds the life damage: a named vibration standard (sine sweep,
    dwell or random) along one of its axes; ``mass_kg`` picks a mass class (default: the
    battery's), ``options`` the profile's options (batsusp.inputs.standards)."""

    standard: str
    axis: Literal["x", "y", "z"] = "z"
    mass_kg: float | None = Field(default=None, gt=0)
    options: dict[str, Any] = {}


class DamageRatioConfig(AxisLimitsConfig):
    """Most life damage over the reference test's FDS per axis (at least one) at ``at_hz``
    (docs/durability.md)."""

    reference: DamageReferenceConfig
    at_hz: _FrequenciesHz = [35.0]


class RequirementsConfig(_Strict):
    """The battery's limits (:mod:`batsusp.model.requirements`): each is checked where it applies."""

    max_accel_g: AxisLimitsConfig | None = None
    srs_limit_g: SrsLimitConfig | None = None
    min_isolation_db: IsolationRequirementConfig | None = None
    max_response_grms: AxisLimitsConfig | None = None
    max_silicone_area_in2: float | None = Field(default=None, gt=0)
    max_damage_ratio: DamageRatioConfig | None = None  # life damage over a test's FDS (needs mission:)


class MissionEntryConfig(_Strict):
    """One duty-cycle entry: ``count`` passes of an input's record, or ``hours`` of it."""

    input: str
    count: float | None = Field(default=None, ge=0)
    hours: float | None = Field(default=None, ge=0)

    @model_validator(mode="after")
    def _count_or_hours(self):
        if (self.count is None) == (self.hours is None):
            raise ValueError("needs count: N (passes of the record) or hours: H, one of them")
        return self


class MissionConfig(_Strict):
    """The duty cycle over the life (batsusp.model.mission, docs/durability.md): entries per year
    with ``years``, else totals; the FDS's ``q`` and Basquin ``b``; ``at_hz`` the sweep's columns
    (35 Hz always among them)."""

    duty: list[MissionEntryConfig] = Field(min_length=1)
    years: float | None = Field(default=None, gt=0)
    q: float = Field(default=10.0, gt=0.5)
    b: float = Field(default=6.0, gt=0)
    at_hz: _FrequenciesHz = [35.0]


class DesignConfig(_Strict):
    name: str = "design"
    assembly: Literal["stacked", "single"]
    battery: BatteryConfig
    clearance_in: ClearanceConfig
    isolator_bay_in: float | None = Field(default=None, gt=0)
    isolator: IsolatorConfig
    damping: DampingConfig = DampingConfig()
    stiffness: Literal["auto", "vibration", "shock"] = "auto"
    bump_stops: dict[_GroupName, BumpStopConfig] = {}
    inputs: list[Union[str, dict[str, Any]]] = ["severe_shock"]
    initial_state: list[float] | None = None
    substeps: Union[Literal["auto"], Annotated[int, Field(ge=1)]] = "auto"
    step_check: bool = True  # rerun feasible rows that touched a stop at 4x the substeps (batsusp.model.steps)
    catalogs: list[str] = []  # catalogue overlay files on top of the shipped ones (batsusp.model.catalog.overlaid_isolator and overlaid_silicone)
    uncertainty: UncertaintyConfig | None = None  # feasibility under tolerances (batsusp.analysis.uncertainty)


    requirements: RequirementsConfig | None = None  # the battery's limits (batsusp.model.requirements)
    mission: MissionConfig | None = None  # the duty cycle whose life damage is reported (batsusp.model.mission)
    #: the engage fractions tune-linear and optimize-bumpstop design the stops with (their
    #: ``--engage`` overrides it): ``auto`` (searched on a grid, docs/engage_auto.md), a fraction
    #: of the rated travel, or per direction (x, y, top, bottom) either; a direction left out
    #: keeps its stop's own engage_frac, else 0.5. simulate and sweep use the stops' own.
    engage_frac: Union[Literal["auto"], _Fraction, dict[_GroupName, Union[Literal["auto"], _Fraction]]] | None = None
    sweep: dict[str, Any] | None = None

    @field_validator("engage_frac", mode="before")
    @classmethod
    def _engage(cls, v):
        allowed = "allowed: auto, a fraction 0..1 of the rated travel, or a mapping of x, y, top, bottom to either"
        if v is None or v == "auto":
            return v
        if isinstance(v, dict):
            for g, e in v.items():
                if g not in ("x", "y", "top", "bottom"):
                    raise ValueError(f"direction {g!r}; {allowed}")
                if e != "auto" and (isinstance(e, bool) or not isinstance(e, (int, float)) or not 0 <= e <= 1):
                    raise ValueError(f"{g}: {e!r}; {allowed}")
            return v
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 <= v <= 1:
            raise ValueError(allowed)
        return v

    @field_validator("initial_state")
    @classmethod
    def _twelve(cls, v):
        if v is not None and len(v) != 12:
            raise ValueError("needs 12 values [Dx, Dy, Dz, phi, theta, psi, vx, vy, vz, p, q, r] in SI")
        return v

    @field_validator("inputs")
    @classmethod
    def _nonempty(cls, v):
        if not v:
            raise ValueError("needs at least one input (vibration, typical_shock, severe_shock, a file or a generator)")
        return v


def _allowed_keys(model: type[BaseModel], loc: tuple) -> list[str] | None:
    """The field names allowed at ``loc`` (the parent of an unknown key)."""
    cls: Any = model
    for part in loc:
        if isinstance(part, int) or cls is None:
            continue
        fields = getattr(cls, "model_fields", None)
        if fields is None:
            return None
        if part in fields:
            ann = fields[part].annotation
            nxt = None
            for cand in getattr(ann, "__args__", ()) + (ann,):
                if isinstance(cand, type) and issubclass(cand, BaseModel):
                    nxt = cand
                for sub in getattr(cand, "__args__", ()):
                    if isinstance(sub, type) and issubclass(sub, BaseModel):
                        nxt = sub
            cls = nxt
        # dict keys (group names) pass through to the value model
    fields = getattr(cls, "model_fields", None)
    return list(fields) if fields else None


def format_validation_error(exc: ValidationError, model: type[BaseModel] = DesignConfig) -> str:
    """The first error as one line: ``key.path: what is wrong (allowed: …)``."""
    errs = exc.errors()
    err = errs[0]
    loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and ("[" in p or p in ("str", "dict[str,any]", "list[int]"))))
    path = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in loc).lstrip(".") or "(top level)"
    if err["type"] == "extra_forbidden":
        allowed = _allowed_keys(model, loc[:-1])
        msg = f"{path}: unknown key" + (f"; allowed: {', '.join(allowed)}" if allowed else "")
    elif err["type"] == "missing":
        msg = f"{path}: required key is missing"
    else:
        msg = f"{path}: {err['msg'].removeprefix('Value error, ')}"
        if "input" in err and not isinstance(err["input"], (dict, list)):
            msg += f" (got {err['input']!r})"
    more = len(errs) - 1
    return msg + (f" [+{more} more]" if more > 0 else "")


def parse_config(data: dict, source: str = "config") -> DesignConfig:
    """Validate a config already read (a mapping, as ``yaml.safe_load`` gives it).

    Parameters
    ----------
    data : dict
        The config's keys (name, assembly, battery, clearance_in, isolator, …).
    source : str
        What to call it in messages (a file name).

    Returns
    -------
    DesignConfig

    Raises
    ------
    batsusp.core.errors.ConfigError
        One line naming the key at fault and what it allows.

    Examples
    --------
    >>> from batsusp import parse_config
    >>> cfg = {"name": "x", "assembly": "stacked", "battery": {"mass_kg": 724, "size_m": [0.989, 0.456, 0.536]},
    ...        "clearance_in": {"x": 3.25, "y": 0.75, "top": 0.75, "bottom": 0.75},
    ...        "isolator": {"part": "M6-140-10", "points": [1, 5, 26, 30]}}
    >>> parse_config(cfg).battery.mass_kg
    724.0
    >>> parse_config({**cfg, "battery": {"mass_kg": -1, "size_m": [0.989, 0.456, 0.536]}})
    Traceback (most recent call last):
    batsusp.core.errors.ConfigError: battery.mass_kg: Input should be greater than 0 (got -1)
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: the top level must be a mapping of keys (name, assembly, battery, …)")
    inputs = data.get("inputs")
    for i, spec in enumerate(inputs if isinstance(inputs, list) else []):
        if not isinstance(spec, (str, dict)):
            raise ConfigError(f"inputs[{i}]: an input is a shipped name (vibration, typical_shock, severe_shock), "
                              f"a file path or a mapping (got {spec!r})")
    try:
        cfg = DesignConfig.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc)) from None
    if cfg.requirements is not None and cfg.requirements.max_damage_ratio is not None:
        if cfg.mission is None:
            raise ConfigError("requirements.max_damage_ratio: needs a mission: block (the duty cycle whose life damage it judges)")
        if cfg.uncertainty is not None:  # the tolerance samples run no mission: feasible_robust would not judge it
            raise ConfigError("requirements.max_damage_ratio: not judged under uncertainty: (its tolerance samples run no "
                              "mission); leave one of the two out")
    return cfg


def load_yaml(path) -> dict:
    """A config file's mapping; a shipped config's name (``configs/stacked.yaml``, ``stacked``)
    that is no file here reads the shipped one (:func:`batsusp.inputs.shipped.resolve_config`)."""
    path = resolve_config(path)
    if not path.exists():
        raise ConfigError(f"config file {str(path)!r} does not exist (shipped configs: `batsusp configs list`)")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}" if mark else ""
        raise ConfigError(f"{path.name}: not valid YAML{where}") from None
    return _resolve_catalog_paths(data, path.resolve().parent)


def _resolve_catalog_paths(data, base_dir) -> dict:
    """``catalogs:`` paths relative to the config file made absolute (other values untouched)."""
    from pathlib import Path

    cats = data.get("catalogs") if isinstance(data, dict) else None
    if isinstance(cats, list) and all(isinstance(c, str) for c in cats):
        data = dict(data)
        data["catalogs"] = [str((Path(base_dir) / c).resolve()) if not Path(c).is_absolute() else c for c in cats]
    return data


def load_config(path) -> DesignConfig:
    """Read and validate a YAML config file.

    Parameters
    ----------
    path : str or path
        A config file, or a shipped config's name (``stacked``, ``configs/stacked.yaml``;
        ``batsusp configs list`` shows them) when no such file exists here.

    Returns
    -------
    DesignConfig
        The validated config (pydantic model): battery, clearances (inches), isolator, damping,
        bump stops, inputs and, for a sweep, its ``sweep:`` axes.

    Raises
    ------
    batsusp.core.errors.ConfigError
        One line naming the key at fault and what it allows (a missing file, invalid YAML, an
        unknown key, a value out of range).

    Examples
    --------
    >>> from batsusp import load_config
    >>> cfg = load_config("stacked_E")
    >>> cfg.assembly, cfg.battery.mass_kg, cfg.clearance_in.y
    ('stacked', 724.0, 0.75)
    """
    return parse_config(load_yaml(path), source=str(path))
