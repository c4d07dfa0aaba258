"""A Design (one point of the design space) and its compilation to the kernel's flat arrays.

All unit conversions and derived constants (D_static, damping coefficients, engage
distances, silicone fit coefficients in metres) happen here, once (docs/model.md §3–4).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..core.errors import BatsuspError, ConfigError
from ..core.units import G_M_S2, IN2_M2, IN_M, PSI_PA
from . import catalog, geometry, kernel
from .catalog import Isolator, Silicone
from .config import DesignConfig
from .feasibility import load_ok
from .geometry import LAYOUTS, layout_points
from .requirements import Requirements

#: isolator faces per assembly
ISO_FACES = {"stacked": ("bottom",), "single": ("front", "back")}
#: which isolator mode each tray axis loads (docs/model.md §3)
AXIS_MODES = {"stacked": ("shear", "roll"), "single": ("roll", "shear")}
#: the isolator mode whose rated travel sets each bump stop group's engage distance (§4)
GROUP_MODE_AXIS = {"x": 0, "y": 1, "bottom": 2, "top": 3}  # the mode (kernel.ISO_MODES, travel_m()) a stop group guards


@dataclass
class Damping:
    zeta_low: float = 0.05
    zeta_high: float = 0.15
    breakpoint_frac: float = 0.5
    extra_zeta: float = 0.0
    constant_zeta: float | None = None


@dataclass(frozen=True)
class BumpGroup:
    """One direction group of stops: silicone (``material`` set) or linear (``stiffness_n_m`` set).

    Frozen: designs of a sweep share the groups they have in common (:func:`bump_group`).
    """

    group: str
    points: list
    engage_frac: float
    material: Silicone | None = None
    sheets: int = 1
    sheet_thickness_m: float = 0.0
    area_m2: float = 0.0
    stiffness_n_m: float = 0.0
    zeta: float = 0.05

    @property
    def is_linear(self) -> bool:
        return self.material is None

    @property
    def stack_thickness_m(self) -> float:
        return self.sheets * self.sheet_thickness_m  # Eq 4-12


@dataclass
class Design:
    name: str
    assembly: str
    mass_kg: float
    size_m: tuple
    clearance_m: dict
    isolator: Isolator
    iso_points: list
    damping: Damping = field(default_factory=Damping)
    bumps: dict = field(default_factory=dict)  # group -> BumpGroup
    stiffness: str = "auto"
    isolator_bay_m: float | None = None
    substeps: int | str = "auto"  # RK4 steps per input sample, or "auto" (batsusp.model.steps)
    initial_state: np.ndarray | None = None
    #: factor per mode (shear, roll, comp, tension) on the rated travel the verdict and the
    #: damping breakpoint use; the stops' engage gaps keep the catalogue's (batsusp.analysis.uncertainty)
    travel_scale: dict | None = None
    requirements: object = None  # batsusp.model.requirements.Requirements: the battery's limits (None: none)

    @property
    def diverge_m(self) -> float:
        """The runaway bound of the kernel (m): 10× the largest clearance, far beyond any
        physical deflection; a state past it is a numerical divergence, not a response."""
        return 10.0 * max(self.clearance_m.values())

    @property
    def n_iso(self) -> int:
        return len(self.iso_points) * len(ISO_FACES[self.assembly])

    @property
    def d_static_m(self) -> float:
        """Static deflection, Eq 5-27 (always from k_v,comp)."""
        return self.mass_kg * G_M_S2 / (self.n_iso * self.isolator.values["kv_comp_n_m"])

    def axis_mode(self, axis: int) -> str:
        """Isolator mode loaded by tray axis 0..3 (x, y, comp, tension)."""
        return (*AXIS_MODES[self.assembly], "comp", "tension")[axis]

    def travel_m(self) -> np.ndarray:
        """Rated travel along x, y, compression, tension (m), times ``travel_scale`` when set;
        read-only, computed once per design."""
        t = self.__dict__.get("_travel_m")
        if t is None:
            t = self.catalogue_travel_m()
            if self.travel_scale:
                t = t * np.array([self.travel_scale.get(self.axis_mode(a), 1.0) for a in range(4)])
                t.flags.writeable = False
            self.__dict__["_travel_m"] = t
        return t

    def catalogue_travel_m(self) -> np.ndarray:
        """The catalogue's rated travel along x, y, compression, tension (m), which places the
        stops (:meth:`engage_m`) whatever ``travel_scale`` says; read-only, memoised."""
        t = self.__dict__.get("_catalogue_travel_m")
        if t is None:
            v = self.isolator.values
            t = np.array([v[f"max_{self.axis_mode(a)}_m"] for a in range(4)])
            t.flags.writeable = False
            self.__dict__["_catalogue_travel_m"] = t
        return t

    def iso_positions_m(self) -> np.ndarray:
        """Isolator points (m, body frame), one row per isolator; read-only (memoised)."""
        return _iso_positions(self.assembly, tuple(self.iso_points), tuple(self.size_m))

    def engage_m(self, group: str) -> float:
        """The engage distance of a stop group (m): its fraction of the catalogue's rated travel."""
        return self.bumps[group].engage_frac * self.catalogue_travel_m()[GROUP_MODE_AXIS[group]]

    def uses_estimates(self, stiffness_set: str = "shock") -> bool:
        kind = "kv" if stiffness_set == "vibration" else "ks"
        names = ["load_min_n", "load_max_n", "kv_comp_n_m"]
        for a in range(4):
            mode = self.axis_mode(a)
            names += [f"{kind}_{mode}_n_m", f"max_{mode}_m"]
        if self.isolator.uses_estimates(names):
            return True
        return any((not b.is_linear) and b.material.uses_estimates() for b in self.bumps.values())


@lru_cache(maxsize=4096)
def _iso_positions(assembly, points, size_m):
    pos = np.ascontiguousarray(np.vstack([geometry.point_coords(face, points, size_m) for face in ISO_FACES[assembly]]))
    pos.flags.writeable = False
    return pos


# --------------------------------------------------------------------------- from a config

def _points(key: str, points, face: str) -> list:
    n = geometry.face_point_count(face)
    bad = [p for p in points if not 1 <= p <= n]
    if bad or not points:
        raise ConfigError(f"{key}: points {bad or points} are off the {face} face; allowed: 1..{n}")
    if len(set(points)) != len(points):
        raise ConfigError(f"{key}: points repeat; each attachment point may appear once")
    return sorted(points)


_INLINE_ISOLATORS: dict = {}


def resolve_isolator(part, overlays=()) -> Isolator:
    """A catalogue part by name (with the config's ``catalogs:`` overlays on top), or an
    isolator given inline (a mapping of values with units).

    Inline parts are memoised on their canonical JSON: a sweep builds every design from its
    config, and parsing the same mapping's unit suffixes for each of 16k designs cost more than
    the rest of building them (benchmarks/README.md). The returned Isolator is shared: treat it
    as read-only (``dataclasses.replace`` it to change a value)."""
    if isinstance(part, dict):
        key = json.dumps(part, sort_keys=True, default=str)
        iso = _INLINE_ISOLATORS.get(key)
        if iso is None:
            if len(_INLINE_ISOLATORS) > 4096:
                _INLINE_ISOLATORS.clear()
            iso = _INLINE_ISOLATORS[key] = catalog.inline_isolator(part)
        return iso
    try:
        return catalog.overlaid_isolator(part, tuple(overlays)) if overlays else catalog.isolator(part)
    except BatsuspError as exc:
        raise ConfigError(str(exc)) from None


def _resolve_material(key: str, material, overlays=()) -> Silicone | None:
    if isinstance(material, dict):
        need = {"c1_psi", "c2_psi", "c3_psi", "max_strain_frac"}
        extra = set(material) - need - {"zeta"}
        if not need <= set(material) or extra:
            raise ConfigError(f"{key}: an inline silicone takes c1_psi, c2_psi, c3_psi, max_strain_frac (and zeta)")
        return catalog.inline_silicone(material)
    if material == "linear":
        return None
    try:
        return catalog.overlaid_silicone(material, tuple(overlays)) if overlays else catalog.silicone(material)
    except BatsuspError as exc:
        raise ConfigError(f"{key}: {exc}") from None


def bump_group(group: str, cfg, size_m, overlays=()) -> BumpGroup:
    """The group ``cfg`` describes; memoised on its fields, since a sweep repeats each group in
    thousands of designs (an inline material, a mapping, is rebuilt every time). ``overlays``:
    the config's ``catalogs:`` files, on top of the material's catalogue values."""
    overlays = tuple(overlays)
    if isinstance(cfg.material, dict):
        return _bump_group(group, cfg, size_m, overlays)
    fields = tuple(tuple(v) if isinstance(v, list) else v for v in (getattr(cfg, f) for f in type(cfg).model_fields))
    return _bump_group_memo(group, fields + overlays, tuple(size_m), cfg, overlays)


_BUMP_GROUPS: dict = {}


def _bump_group_memo(group, fields, size_m, cfg, overlays=()) -> BumpGroup:
    key = (group, fields, size_m)
    if key not in _BUMP_GROUPS:
        if len(_BUMP_GROUPS) > 65536:
            _BUMP_GROUPS.clear()
        _BUMP_GROUPS[key] = _bump_group(group, cfg, size_m, overlays)
    return _BUMP_GROUPS[key]


def _bump_group(group: str, cfg, size_m, overlays=()) -> BumpGroup:
    key = f"bump_stops.{group}"
    faces = geometry.GROUP_FACES[group]
    points = _points(f"{key}.points", cfg.points, faces[0])
    mat = _resolve_material(f"{key}.material", cfg.material, overlays)
    if mat is None:
        if cfg.stiffness_n_m is None:
            raise ConfigError(f"{key}.stiffness_n_m: required for material: linear")
        for k in ("sheets", "sheet_thickness_in", "area_in2"):
            if getattr(cfg, k) is not None:
                raise ConfigError(f"{key}.{k}: not used by material: linear; allowed: stiffness_n_m, zeta, points, engage_frac")
        return BumpGroup(group, points, cfg.engage_frac, stiffness_n_m=cfg.stiffness_n_m,
                         zeta=0.05 if cfg.zeta is None else cfg.zeta)
    if cfg.stiffness_n_m is not None:
        raise ConfigError(f"{key}.stiffness_n_m: only for material: linear")
    if cfg.area_in2 is None:
        raise ConfigError(f"{key}.area_in2: required for a silicone stop (area per attachment point)")
    # the area per point of Eq 5-34 is a static rule (feasibility.static_rules), not an input error
    thick = cfg.sheet_thickness_in or mat.default_sheet_thickness_in
    if thick is None:
        raise ConfigError(f"{key}.sheet_thickness_in: required for an inline material")
    if mat.max_sheet_thickness_in is not None and thick > mat.max_sheet_thickness_in + 1e-12:
        raise ConfigError(f"{key}.sheet_thickness_in: {thick} exceeds {mat.name}'s {mat.max_sheet_thickness_in} in sheets")
    return BumpGroup(group, points, cfg.engage_frac, material=mat, sheets=cfg.sheets or 1,
                     sheet_thickness_m=thick * IN_M, area_m2=cfg.area_in2 * IN2_M2,
                     zeta=mat.zeta if cfg.zeta is None else cfg.zeta)


def _auto_points(assembly: str, iso: Isolator, mass_kg: float, count: int | None) -> list:
    """Points of the layout for ``count``, or of the smallest count inside the static load range."""
    layouts = LAYOUTS[assembly]
    if count is not None:
        if count not in layouts:
            raise ConfigError(f"isolator.count: {count} has no symmetric layout for {assembly}; allowed: "
                              + ", ".join(map(str, layouts)))
        return layout_points(assembly, count)
    for n in layouts:
        if load_ok(iso, mass_kg, n):
            return layout_points(assembly, n)
    raise ConfigError(f"isolator.points: auto found no count of {iso.part} inside its static load range "
                      f"(layouts: {', '.join(map(str, layouts))}); give points or another part")


def design_from_config(cfg: DesignConfig) -> Design:
    """The design a config describes: catalogue names and points resolved, units SI.

    Parameters
    ----------
    cfg : DesignConfig
        A validated config (:func:`batsusp.model.config.load_config`); its ``catalogs:`` overlays
        are laid over the shipped catalogues (:func:`batsusp.model.catalog.overlaid_isolator`).

    Returns
    -------
    Design
        Battery (mass, box), clearances (m), the isolator part and its points (docs/model.md §2,
        numbering of Eq 5-4..5-7), damping law (§4), bump stop groups (§5) and the step setting.

    Raises
    ------
    batsusp.core.errors.ConfigError
        A part or material in no catalogue, points off the face, a count that does not match
        the points, an over-critical damping ratio; the message names the key.

    References
    ----------
    Static feasibility is separate: :func:`batsusp.model.feasibility.static_rules`.

    Examples
    --------
    >>> from batsusp import design_from_config, load_config
    >>> d = design_from_config(load_config("stacked_E"))
    >>> d.isolator.part, d.n_iso, sorted(d.bumps)
    ('M6-140-10', 10, ['bottom', 'top', 'x', 'y'])
    >>> round(d.clearance_m["y"], 6)  # 0.75 in
    0.01905
    """
    iso = resolve_isolator(cfg.isolator.part, cfg.catalogs)
    face = ISO_FACES[cfg.assembly][0]
    if cfg.isolator.points == "auto":
        points = _auto_points(cfg.assembly, iso, cfg.battery.mass_kg, cfg.isolator.count)
    else:
        points = _points("isolator.points", cfg.isolator.points, face)
        if cfg.isolator.count is not None and cfg.isolator.count != len(points) * len(ISO_FACES[cfg.assembly]):
            raise ConfigError(f"isolator.count: {cfg.isolator.count} does not match the {len(points)} points given"
                              + (" (single: count = 2 × points, front and back)" if cfg.assembly == "single" else ""))
    d = cfg.damping
    if d.zeta_low >= 1 or d.zeta_high >= 1:
        raise ConfigError("damping: zeta_low and zeta_high must be below 1 (underdamped)")
    bumps = {g: bump_group(g, b, cfg.battery.size_m, cfg.catalogs) for g, b in cfg.bump_stops.items()}
    x0 = None if cfg.initial_state is None else np.asarray(cfg.initial_state, dtype=float)
    clear = cfg.clearance_in
    return Design(name=cfg.name, assembly=cfg.assembly, mass_kg=cfg.battery.mass_kg, size_m=tuple(cfg.battery.size_m),
                  clearance_m={k: getattr(clear, k) * IN_M for k in ("x", "y", "top", "bottom")},
                  isolator=iso, iso_points=points,
                  damping=Damping(d.zeta_low, d.zeta_high, d.breakpoint_frac, d.extra_zeta, d.constant_zeta),
                  bumps=bumps, stiffness=cfg.stiffness,
                  isolator_bay_m=None if cfg.isolator_bay_in is None else cfg.isolator_bay_in * IN_M,
                  substeps=cfg.substeps, initial_state=x0, requirements=Requirements.from_config(cfg.requirements))


# --------------------------------------------------------------------------- compile

@dataclass
class DesignArrays:
    """One design's kernel bundles under one stiffness set (dtypes in :mod:`batsusp.model.kernel`)."""

    body: np.void  # a kernel.BODY record
    isolators: np.void  # a kernel.ISOLATOR record: the isolator properties by named mode
    iso_pos_m: np.ndarray  # (n_iso, 3) isolator points, body frame
    bumps: np.ndarray  # (n_bump,) kernel.BUMP: one record per bump stop element
    bump_labels: list  # (face, point) per bump element
    stiffness_set: str
    group_rows: dict = field(default_factory=dict)  # stop group -> indices of its elements
    uses_estimates: bool = False  # Design.uses_estimates(stiffness_set)

    def kernel_args(self):
        """``(body, isolators, iso_pos_m, bumps)``, in the order the kernels take them."""
        return self.body, self.isolators, self.iso_pos_m, self.bumps

    @property
    def bump_pos_m(self) -> np.ndarray:
        """(n_bump, 3) the bump elements' points, body frame."""
        return np.column_stack((self.bumps["x_m"], self.bumps["y_m"], self.bumps["z_m"]))

    @property
    def inertia_kg_m2(self) -> np.ndarray:
        """(3,) the principal inertias Jx, Jy, Jz."""
        return np.array([self.body["jx_kg_m2"], self.body["jy_kg_m2"], self.body["jz_kg_m2"]])

    def iso_mode(self, mode: str) -> tuple:
        """``(k_n_m, c_low_n_s_m, c_high_n_s_m, travel_m)`` of isolator mode ``mode``
        (one of :data:`batsusp.model.kernel.ISO_MODES`)."""
        return kernel.iso_mode(self.isolators, mode)


def stiffness_set_for(design: Design, input_kind: str) -> str:
    """``vibration`` (k_v) or ``shock`` (k_s): the config's choice, or from the input's kind (§4.3.1)."""
    return input_kind if design.stiffness == "auto" else design.stiffness


def isolator_record(design: Design, stiffness_set: str) -> np.void:
    """The :data:`batsusp.model.kernel.ISOLATOR` record: per mode x, y, comp, tension the stiffness,
    the damping below and above the breakpoint, c = 2ζ√(m_iso·k) (Eq 4-6), and the rated
    travel (Fig 4-5)."""
    v = design.isolator.values
    kind = "kv" if stiffness_set == "vibration" else "ks"
    m_iso = design.mass_kg / design.n_iso
    d = design.damping
    z_lo, z_hi = (d.constant_zeta, d.constant_zeta) if d.constant_zeta is not None else (d.zeta_low, d.zeta_high)
    z_lo, z_hi = z_lo + d.extra_zeta, z_hi + d.extra_zeta
    rec = np.zeros(1, kernel.ISOLATOR)[0]
    travel = design.travel_m()
    for a, mode in enumerate(kernel.ISO_MODES):
        k = v[f"{kind}_{design.axis_mode(a)}_n_m"]
        rec[f"k_{mode}_n_m"] = k
        rec[f"c_low_{mode}_n_s_m"] = 2 * z_lo * np.sqrt(m_iso * k)
        rec[f"c_high_{mode}_n_s_m"] = 2 * z_hi * np.sqrt(m_iso * k)
        rec[f"travel_{mode}_m"] = travel[a]
    return rec


@lru_cache(maxsize=16384)
def _group_elements(group, points, engage, mass_kg, size_m, stiffness_n_m, zeta, material, sheets, sheet_m, area_m2):
    """One stop group's elements, memoised: a sweep builds the same group for many designs.

    ``material`` None is a linear stop of ``stiffness_n_m``. The array is shared between
    callers (read-only).
    """
    m_bump = mass_kg / len(points)  # Eq 4-8, elements on that face
    if material is None:
        a = (stiffness_n_m, 0.0, 0.0)
        c = 2 * zeta * np.sqrt(m_bump * stiffness_n_m)  # docs/model.md §10 item 7
        thick = 0.0
    else:
        thick = sheets * sheet_m  # Eq 4-12
        c1, c2, c3 = material.c_psi
        sc = 100.0 / thick  # ε% per metre of penetration (Eq 4-14, 5-36)
        a = (area_m2 * c1 * sc * PSI_PA, area_m2 * c2 * sc**2 * PSI_PA, area_m2 * c3 * sc**3 * PSI_PA)
        p40 = float(material.pressure_pa(0.40)) - float(material.pressure_pa(0.0))
        k_lin = p40 / 0.40 * area_m2 / sheet_m  # Eq 4-9
        c = 2 * zeta * np.sqrt(m_bump * k_lin) / sheets  # Eq 4-10, 4-16
    faces = geometry.GROUP_FACES[group]
    bumps = np.zeros(len(faces) * len(points), kernel.BUMP)
    labels = []
    for f, face in enumerate(faces):
        el = bumps[f * len(points):(f + 1) * len(points)]
        coords = np.asarray(geometry.point_coords(face, points, size_m), dtype=float).reshape(-1, 3)
        el["x_m"], el["y_m"], el["z_m"] = coords.T
        el["axis"], el["sigma"] = geometry.FACE_NORMAL[face]
        labels += [(face, p) for p in points]
    bumps["engage_m"] = engage
    bumps["a1_n_m"], bumps["a2_n_m2"], bumps["a3_n_m3"] = a
    bumps["c_n_s_m"] = c
    bumps["thickness_m"] = thick
    bumps.flags.writeable = False
    return bumps, tuple(labels)


def _body_record(design: Design) -> np.void:
    """The :data:`batsusp.model.kernel.BODY` record: mass, inertias, D_static, breakpoint, divergence
    bound and the box's half lengths."""
    j = geometry.inertia_kg_m2(design.mass_kg, design.size_m)
    body = np.zeros(1, kernel.BODY)[0]
    body["mass_kg"] = design.mass_kg
    body["jx_kg_m2"], body["jy_kg_m2"], body["jz_kg_m2"] = j[0], j[1], j[2]
    body["d_static_m"] = design.d_static_m
    body["breakpoint_frac"] = design.damping.breakpoint_frac
    body["diverge_m"] = design.diverge_m
    body["half_x_m"], body["half_y_m"], body["half_z_m"] = (s / 2 for s in design.size_m)
    return body


def compile_design(design: Design, stiffness_set: str) -> DesignArrays:
    """The kernel bundles of one design under one stiffness set (``vibration`` or ``shock``):
    :func:`compile_designs` of one."""
    return compile_designs([design], stiffness_set)[0]


def compile_designs(designs: list[Design], stiffness_set: str) -> list[DesignArrays]:
    """:func:`compile_design` of many designs under one stiffness set, equal to calling it on
    each, with the work done once per part the designs share: the body and isolator records
    and the isolator points once per isolator context and damping, a stop group's elements
    once per group (a sweep's chunk shares them: :meth:`batsusp.model.space.Space.designs`).

    Parameters
    ----------
    designs : list of Design
        Parts are recognised by identity (the same isolator, damping, clearance or stop group
        object, with equal mass, box and points).
    stiffness_set : {"vibration", "shock"}

    Returns
    -------
    list of DesignArrays
        One per design, in order. The bundles of designs that share a part are the same
        objects: read them, never write them (:func:`batsusp.sweep.make_batch` copies them
        into its batch).
    """
    if stiffness_set not in ("vibration", "shock"):
        raise BatsuspError(f"stiffness set {stiffness_set!r}; allowed: vibration, shock")
    memo: dict = {}  # every design (and so every id() in a key) lives through this call
    out = []
    for d in designs:
        context = (id(d.isolator), d.assembly, tuple(d.iso_points), d.mass_kg, tuple(d.size_m), id(d.travel_scale))
        key = ("iso", context, id(d.clearance_m), id(d.damping))
        iso = memo.get(key)
        if iso is None:
            pos = d.iso_positions_m().copy()
            pos.flags.writeable = False
            iso = memo[key] = (_body_record(d), isolator_record(d, stiffness_set), pos)
        key = ("estimates", context, tuple(id(b.material) for b in d.bumps.values()))
        estimates = memo.get(key)
        if estimates is None:
            estimates = memo[key] = d.uses_estimates(stiffness_set)
        groups = []
        for g, b in d.bumps.items():
            key = ("group", context, g, id(b))
            elements = memo.get(key)
            if elements is None:
                elements = memo[key] = _group_elements(
                    g, tuple(b.points), d.engage_m(g), d.mass_kg, tuple(d.size_m), b.stiffness_n_m, b.zeta, b.material,
                    b.sheets, b.sheet_thickness_m, b.area_m2)
            groups.append(elements)
        # the labels and each group's rows depend on the groups' points alone (a group's
        # elements are contiguous, group after group)
        key = ("layout", tuple((g, tuple(b.points)) for g, b in d.bumps.items()))
        layout = memo.get(key)
        if layout is None:
            rows, start = {}, 0
            for g, (_, labels) in zip(d.bumps, groups):
                rows[g] = np.arange(start, start + len(labels), dtype=np.int64)
                start += len(labels)
            layout = memo[key] = ([label for _, labels in groups for label in labels], rows)
        # the records' bytes end to end: np.concatenate of structured arrays promotes their
        # dtypes field by field, 7× the time of the copy itself
        bumps = (np.concatenate([e[0].view(np.uint8) for e in groups]).view(kernel.BUMP) if groups
                 else np.zeros(0, kernel.BUMP))
        out.append(DesignArrays(*iso, bumps, layout[0], stiffness_set, layout[1], estimates))
    return out
