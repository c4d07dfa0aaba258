"""Calibration from a measured test (issue 13, docs/model.md §16): the stiffness scale factors
and damping ratios that make the model reproduce a recorded drop or shake.

A record holds the tray input (``t_s, x_g, y_g, z_g``) and the battery's measured acceleration
in body axes, as batsusp outputs it (``resp_x_g, resp_y_g, resp_z_g``; optional
``iso_<point>_{x,y,z}_m`` deflections, compared after the fit). :func:`calibrate` fits, by
:func:`scipy.optimize.least_squares`, the per-mode stiffness scale factors (shear, roll, comp,
tension) of the stiffness set the record's kind uses, the damping ratios (ζ_low and ζ_high, or
the one constant ζ), and a silicone pressure scale when the record engages silicone stops.
Every residual evaluation runs the base point and the forward-difference Jacobian's columns as
one batch of designs through the batched kernel (:func:`batsusp.sweep.run_batch`).

Identifiability: at the fit, the covariance σ²(JᵀJ)⁻¹ gives each parameter's 95 % interval
(±1.96 σ). A parameter whose interval is wider than its prior tolerance (its catalogue value's,
:func:`batsusp.analysis.uncertainty.default_tolerances`) is not excited by the record: it is fixed at
its catalogue value and the others are fitted again, until the set is stable.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..analysis.uncertainty import MODES, default_tolerances, perturbed_design
from ..core.errors import BatsuspError
from ..core.units import G_M_S2
from ..inputs.records import TrayInput, read_record
from ..model.design import Damping, Design, compile_design, stiffness_set_for
from ..model.steps import plan_steps

_RESP_COLUMNS = ("resp_x_g", "resp_y_g", "resp_z_g")
#: bounds of the fitted parameters: scale factors, damping ratios
_SCALE_BOUNDS = (0.05, 20.0)
_ZETA_BOUNDS = (1e-4, 0.95)
#: forward-difference step, relative to max(|θ|, _FD_FLOOR)
_FD_REL, _FD_FLOOR = 1e-6, 1e-2
_Z95 = 1.959963984540054


@dataclass
class Record:
    """A measured test: the tray input and the battery's response (g, body axes)."""

    path: Path
    input: TrayInput
    resp_g: np.ndarray  # (n, 3)
    iso_m: dict = field(default_factory=dict)  # column -> (n,) deflection (m)


def read_calibration_record(path, kind: str = "shock") -> Record:
    """Read a calibration record (CSV or Parquet); errors name the file and the column.

    ``kind`` (``shock`` or ``vibration``) is the kind of test, which picks the stiffness set
    (§4.3.1) unless the config fixes ``stiffness:``.
    """
    path = Path(path)
    if path.suffix.lower() not in (".csv", ".parquet"):
        raise BatsuspError(f"RECORD: {path.name}: suffix {path.suffix!r} not allowed; allowed: .csv, .parquet")
    inp = read_record(path, columns=["x_g", "y_g", "z_g"], kind=kind, name=path.stem)
    resp = read_record(path, columns=list(_RESP_COLUMNS), kind=kind)
    import pandas as pd

    df = pd.read_parquet(path) if path.suffix.lower() == ".parquet" else pd.read_csv(path)
    iso = {c: df[c].to_numpy(dtype=float) for c in df.columns if c.startswith("iso_") and c.endswith("_m")}
    for c, v in iso.items():
        if not np.isfinite(v).all():
            raise BatsuspError(f"RECORD: {path.name}: column {c} has a non-finite value; every sample must be finite")
    return Record(path, inp, resp.accel_m_s2 / G_M_S2, iso)


@dataclass
class CalibrationResult:
    """The fit: values per parameter, their 95 % intervals and identifiability, the residual."""

    names: list  # fitted parameter names: shear, roll, comp, tension, zeta_low, zeta_high | zeta, [silicone]
    prior: dict
    value: dict  # fitted (identifiable) or catalogue (not identifiable) value
    interval95: dict  # name -> [lo, hi], None for a parameter not identifiable (left at its prior)
    identifiable: dict
    tolerance: dict  # prior ± fraction per parameter
    rms_residual_g: float
    rms_prior_g: float
    stiffness_set: str
    design: Design  # the fitted design
    base: Design
    record: Record
    fitted_resp_g: np.ndarray
    nfev: int = 0
    iso_rms_residual_m: float | None = None

    def to_json(self) -> dict:
        """The content of ``calibration.json`` (issue 13)."""
        v = self.value
        zeta = ({"low": v["zeta"], "high": v["zeta"]} if "zeta" in v else {"low": v["zeta_low"], "high": v["zeta_high"]})
        out = {"scales": {m: v[m] for m in MODES}, "zeta": zeta,
               "interval95": self.interval95, "identifiable": self.identifiable,
               "rms_residual_g": self.rms_residual_g}
        if "silicone" in v:
            out["silicone_pressure_scale"] = v["silicone"]
        out.update(stiffness_set=self.stiffness_set, prior=self.prior, tolerance=self.tolerance,
                   rms_prior_g=self.rms_prior_g, record=self.record.path.name, n_samples=self.record.input.n,
                   function_evaluations=self.nfev)
        if self.iso_rms_residual_m is not None:
            out["iso_rms_residual_m"] = self.iso_rms_residual_m
        return out


class _Model:
    """θ ↦ designs ↦ one kernel batch ↦ residuals (g), with θ over ``names``."""

    def __init__(self, base: Design, record: Record, names: list, stiffness_set: str):
        self.base, self.record, self.names, self.set = base, record, names, stiffness_set
        self.kind = "kv" if stiffness_set == "vibration" else "ks"
        self.cache = {}

    def design(self, theta) -> Design:
        t = dict(zip(self.names, (float(x) for x in theta)))
        d = self.base.damping
        if "zeta" in t:
            damping = Damping(t["zeta"], t["zeta"], d.breakpoint_frac, 0.0, t["zeta"])
        else:
            damping = Damping(t["zeta_low"], t["zeta_high"], d.breakpoint_frac, 0.0, None)
        return perturbed_design(self.base, k_scale={m: t[m] for m in MODES}, kinds=(self.kind,),
                                silicone_scale=t.get("silicone", 1.0), damping=damping)

    def run(self, thetas):
        """Body accelerations (g) of every θ in ``thetas``, one batch; and the stops' peak penetration."""
        from ..sweep import make_batch, run_batch

        designs = [self.design(th) for th in thetas]
        arrays = [compile_design(d, self.set) for d in designs]
        dt = self.record.input.dt_s
        sub = max(plan_steps(d, a, dt).substeps for d, a in zip(designs, arrays))  # one step for all columns
        batch = make_batch(designs, [self.set] * len(designs), arrays=arrays, substeps=[sub] * len(designs))
        res = run_batch(batch, self.record.input, keep_history=True)
        return res.hist_g, res.pen_max_m, arrays

    def residuals_and_jacobian(self, theta, lo, hi, free):
        """Residuals at θ and the forward-difference Jacobian over the ``free`` columns, as one batch."""
        theta = np.asarray(theta, dtype=float)
        steps, points = [], [theta]
        for i in free:
            h = _FD_REL * max(abs(theta[i]), _FD_FLOOR)
            if theta[i] + h > hi[i]:
                h = -h  # backward at an upper bound
            p = theta.copy()
            p[i] += h
            points.append(p)
            steps.append(h)
        hist, _, _ = self.run(points)
        r = (hist - self.record.resp_g[None]).reshape(len(points), -1)
        r = np.where(np.isfinite(r), r, 1e3)  # a diverged trial point: a large residual, not NaN
        jac = np.zeros((r.shape[1], len(theta)))
        for c, (i, h) in enumerate(zip(free, steps)):
            jac[:, i] = (r[c + 1] - r[0]) / h
        return r[0], jac


def _intervals(r, jac, free):
    """95 % half-widths of every parameter from σ²(JᵀJ)⁻¹ (columns normalised; a column that
    the residuals do not feel gives an infinite width). σ² from the ``free`` parameters' dof."""
    m = r.size
    s2 = float(r @ r) / max(m - len(free), 1)
    norms = np.linalg.norm(jac, axis=0)
    big = norms.max() if norms.size and norms.max() > 0 else 1.0
    live = norms > 1e-9 * big
    hw = np.full(jac.shape[1], np.inf)
    if live.any():
        jn = jac[:, live] / norms[live]
        cov_n = np.linalg.pinv(jn.T @ jn, rcond=1e-12, hermitian=True)
        var = np.diag(cov_n) * s2 / norms[live] ** 2
        hw[live] = _Z95 * np.sqrt(np.maximum(var, 0.0))
    return hw


def calibrate(design: Design, record: Record, fit_silicone: bool | None = None, max_rounds: int = 4) -> CalibrationResult:
    """Fit ``design``'s stiffness scales and damping to ``record`` (docs/model.md §16.3).

    Parameters
    ----------
    design : Design
        The tested design at its catalogue values (the prior).
    record : Record
        The measured test (:func:`read_calibration_record`).
    fit_silicone : bool, optional
        Fit a pressure scale on the silicone stops; None: when the record's run at the
        catalogue values engages a silicone stop.
    max_rounds : int
        Fits at most, each after fixing the parameters found not identifiable.

    Returns
    -------
    CalibrationResult
        Values (fitted, or the catalogue's where not identifiable), 95 % intervals,
        identifiability, the RMS residual (g) and the fitted design.
    """
    from scipy.optimize import least_squares

    if record.input.n < 8:
        raise BatsuspError("RECORD: needs at least 8 samples to fit")
    sset = stiffness_set_for(design, record.input.kind)
    d = design.damping
    names = list(MODES)
    prior = {m: 1.0 for m in MODES}
    if d.constant_zeta is not None:
        names.append("zeta")
        prior["zeta"] = d.constant_zeta + d.extra_zeta
    else:
        names += ["zeta_low", "zeta_high"]
        prior.update(zeta_low=d.zeta_low + d.extra_zeta, zeta_high=d.zeta_high + d.extra_zeta)
    model = _Model(design, record, names, sset)
    tol_all = default_tolerances(design, (sset,))
    tol = {m: tol_all[f"k_{m}"] for m in MODES}
    for n in names[4:]:
        tol[n] = tol_all["zeta"]
    silicone = [g for g, b in design.bumps.items() if not b.is_linear]
    if fit_silicone is None and silicone:
        _, pen, arrays = model.run([np.array([prior[n] for n in names])])
        rows = np.concatenate([arrays[0].group_rows[g] for g in silicone])
        fit_silicone = bool((pen[0][rows] > 0).any())
    if fit_silicone and silicone:
        names.append("silicone")
        prior["silicone"] = 1.0
        tol["silicone"] = tol_all["silicone_pressure"]
    model.names = names
    lo = np.array([_ZETA_BOUNDS[0] if n.startswith("zeta") else _SCALE_BOUNDS[0] for n in names])
    hi = np.array([_ZETA_BOUNDS[1] if n.startswith("zeta") else _SCALE_BOUNDS[1] for n in names])
    theta0 = np.clip(np.array([prior[n] for n in names]), lo, hi)
    ref = np.array([prior[n] for n in names])

    # which parameters does the record feel at all: the widths at the catalogue values
    r0, j0 = model.residuals_and_jacobian(theta0, lo, hi, list(range(len(names))))
    rms_prior = float(np.sqrt(np.mean(r0**2)))
    hw = _intervals(r0, j0, list(range(len(names))))
    fixed = {i for i in range(len(names)) if not hw[i] <= tol[names[i]] * ref[i]}
    theta = theta0.copy()
    nfev = 1
    for _ in range(max_rounds):
        free = [i for i in range(len(names)) if i not in fixed]
        theta = np.where([i in fixed for i in range(len(names))], theta0, theta)
        if free:
            cache = {}

            def full(x, free=free):
                th = theta.copy()
                th[free] = x
                key = th.tobytes()
                if key not in cache:
                    cache.clear()
                    cache[key] = model.residuals_and_jacobian(th, lo, hi, free)
                return cache[key]

            sol = least_squares(lambda x: full(x)[0], theta[free], jac=lambda x: full(x)[1][:, free],
                                bounds=(lo[free], hi[free]), method="trf", x_scale="jac",
                                xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=60)
            theta[free] = sol.x
            nfev += sol.nfev
        r, jac = model.residuals_and_jacobian(theta, lo, hi, list(range(len(names))))
        hw = _intervals(r, jac, free)
        new_fixed = fixed | {i for i in free if not hw[i] <= tol[names[i]] * ref[i]}
        if new_fixed == fixed:
            break
        fixed = new_fixed
    theta = np.where([i in fixed for i in range(len(names))], theta0, theta)
    fitted = model.design(theta)
    hist, _, _ = model.run([theta])
    res = (hist[0] - record.resp_g)
    rms = float(np.sqrt(np.mean(res**2)))
    value = {n: float(theta[i]) for i, n in enumerate(names)}
    # a parameter left at its prior has no interval from this record: null, not the covariance's
    # width at the catalogue value (which claims knowledge the fit found it does not have)
    interval = {n: [float(theta[i] - hw[i]), float(theta[i] + hw[i])] if i not in fixed and np.isfinite(hw[i]) else None
                for i, n in enumerate(names)}
    ident = {n: i not in fixed for i, n in enumerate(names)}
    out = CalibrationResult(names, {n: float(prior[n]) for n in names}, value, interval, ident,
                             {n: float(tol[n]) for n in names}, rms, rms_prior, sset, fitted, design, record, hist[0], nfev)
    if record.iso_m:
        out.iso_rms_residual_m = _iso_residual(fitted, record)
    return out


def _iso_residual(design: Design, record: Record) -> float | None:
    """RMS difference (m) of the record's isolator deflection columns and the fitted design's."""
    from ..analysis.simulation import simulate, timeseries_frame

    frame = timeseries_frame(simulate(design, record.input))
    cols = [c for c in record.iso_m if c in frame.columns]
    if not cols:
        return None
    diff = np.concatenate([frame[c].to_numpy() - record.iso_m[c] for c in cols])
    return float(np.sqrt(np.mean(diff**2)))


# --------------------------------------------------------------------------- outputs

def _overlay_dict(result: CalibrationResult) -> dict:
    """``fitted_catalog.yaml``: the identifiable stiffness values (and silicone curves) of the
    fitted design, tagged ``fitted:<record file name>``, each with its 95 % interval as tolerance."""
    source = f"fitted:{result.record.path.name}"
    kind = "kv" if result.stiffness_set == "vibration" else "ks"
    iso = result.base.isolator
    entries = {}
    for m in MODES:
        if result.identifiable[m]:
            s = result.value[m]
            lo, hi = result.interval95[m]
            entries[f"{kind}_{m}_n_m"] = {"value": float(iso.values[f"{kind}_{m}_n_m"] * s), "source": source,
                                          "tolerance": float(round((hi - lo) / 2 / s, 6))}
    out: dict = {"note": f"batsusp calibrate: {result.stiffness_set} stiffness fitted to {result.record.path.name} "
                         f"(rms residual {result.rms_residual_g:.4g} g)",
                 "isolators": {iso.part: entries}}
    if result.identifiable.get("silicone"):
        s = result.value["silicone"]
        lo, hi = result.interval95["silicone"]
        tol = float(round((hi - lo) / 2 / s, 6))
        out["silicones"] = {b.material.name: {f"c{i + 1}_psi": {"value": float(c * s), "source": source, "tolerance": tol}
                                             for i, c in enumerate(b.material.c_psi)}
                            for b in result.base.bumps.values() if not b.is_linear}
    return out


def _rebased_inputs(inputs: list, base_dir: Path) -> list:
    """Input specs with file paths made absolute (the calibrated config lives elsewhere)."""
    out = []
    for spec in inputs:
        if isinstance(spec, str) and (base_dir / spec).is_file():
            spec = str((base_dir / spec).resolve())
        elif isinstance(spec, dict) and isinstance(spec.get("path"), str) and (base_dir / spec["path"]).is_file():
            spec = {**spec, "path": str((base_dir / spec["path"]).resolve())}
        out.append(spec)
    return out


def _calibrated_config(result: CalibrationResult, raw: dict, base_dir: Path, overlay_name: str) -> dict:
    """``calibrated.yaml``: the config with the overlay added to ``catalogs:`` and the fitted
    damping ratios (those the record identified)."""
    out = {k: v for k, v in raw.items() if k != "sweep"}
    out["name"] = f"{raw.get('name', 'design')}-calibrated"
    out["catalogs"] = [*raw.get("catalogs", []), overlay_name]
    damping = dict(raw.get("damping") or {})
    v, ok = result.value, result.identifiable
    if "zeta" in v:
        if ok["zeta"]:
            damping.update(constant_zeta=v["zeta"], extra_zeta=0.0)
    else:
        for n in ("zeta_low", "zeta_high"):
            if ok[n]:
                damping[n] = v[n]
        if ok["zeta_low"] or ok["zeta_high"]:
            d = result.base.damping
            damping.setdefault("zeta_low", d.zeta_low + d.extra_zeta)
            damping.setdefault("zeta_high", d.zeta_high + d.extra_zeta)
            damping["extra_zeta"] = 0.0
    out["damping"] = damping
    out["inputs"] = _rebased_inputs(list(raw.get("inputs", ["severe_shock"])), Path(base_dir))
    return out


def _plot_fit(result: CalibrationResult, path: Path) -> Path:
    """Measured vs fitted (and catalogue) battery acceleration per axis."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = result.record.input.t_s
    fig, axes = plt.subplots(3, 1, figsize=(9, 7), sharex=True)
    for i, ax in enumerate("xyz"):
        a = axes[i]
        a.plot(t, result.record.resp_g[:, i], color="0.3", lw=1.2, label="measured")
        a.plot(t, result.fitted_resp_g[:, i], color="C3", lw=0.9, ls="--", label="fitted")
        a.set_ylabel(f"resp_{ax}_g")
        a.grid(alpha=0.3)
    axes[0].legend(loc="upper right")
    axes[0].set_title(f"{result.record.path.name}: measured vs fitted (rms residual {result.rms_residual_g:.3g} g)")
    axes[-1].set_xlabel("t_s")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def run_calibrate(config, record, out_dir, kind: str = "shock", fit_silicone: bool | None = None) -> dict:
    """``batsusp calibrate``: fit, then write ``calibration.json``, ``fitted_catalog.yaml``,
    ``calibrated.yaml`` and ``fit.png`` to ``out_dir``.

    Parameters
    ----------
    config : path or shipped config name
        The tested design (a catalogued isolator part).
    record : path
        CSV or Parquet with ``t_s, x_g, y_g, z_g, resp_x_g, resp_y_g, resp_z_g``.
    out_dir : path
    kind : {"shock", "vibration"}
        The test's kind, which picks the stiffness set (unless the config fixes ``stiffness:``).
    fit_silicone : bool, optional
        See :func:`calibrate`.

    Returns
    -------
    dict
        The content of ``calibration.json`` plus ``files``: the written paths.
    """
    import yaml

    from ..inputs.shipped import resolve_config
    from ..model.config import load_yaml, parse_config
    from ..model.design import design_from_config

    raw = load_yaml(config)
    design = design_from_config(parse_config(raw, source=str(config)))
    if design.isolator.family == "inline":
        raise BatsuspError("isolator.part: calibrate writes a catalogue overlay, so it needs a catalogued part "
                           "(not an inline one)")
    rec = read_calibration_record(record, kind=kind)
    result = calibrate(design, rec, fit_silicone=fit_silicone)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    doc = result.to_json()
    files = {"calibration": out / "calibration.json", "overlay": out / "fitted_catalog.yaml",
             "config": out / "calibrated.yaml", "figure": out / "fit.png"}
    files["calibration"].write_text(json.dumps(doc, indent=2))
    files["overlay"].write_text(yaml.safe_dump(_overlay_dict(result), sort_keys=False, allow_unicode=True))
    cfg = _calibrated_config(result, raw, resolve_config(config).resolve().parent, files["overlay"].name)
    files["config"].write_text(yaml.safe_dump(cfg, sort_keys=False, allow_unicode=True))
    _plot_fit(result, files["figure"])
    doc["files"] = {k: str(v) for k, v in files.items()}
    return doc


def calibration_text(doc: dict) -> str:
    """The lines ``batsusp calibrate`` prints: each parameter, its interval, identifiable or not."""
    lines = [f"{doc['record']}: {doc['n_samples']} samples, {doc['stiffness_set']} stiffness set, "
             f"rms residual {doc['rms_residual_g']:.4g} g (catalogue values: {doc['rms_prior_g']:.4g} g)"]
    values = {**{m: doc["scales"][m] for m in MODES}}
    if "zeta" in doc["interval95"]:
        values["zeta"] = doc["zeta"]["low"]
    else:
        values.update(zeta_low=doc["zeta"]["low"], zeta_high=doc["zeta"]["high"])
    if "silicone" in doc["interval95"]:
        values["silicone"] = doc["silicone_pressure_scale"]
    for name, v in values.items():
        what = "scale" if name in MODES or name == "silicone" else "ratio"
        if doc["identifiable"][name]:
            lo, hi = doc["interval95"][name]
            lines.append(f"  {name:<10} {what} {v:.4f}  (95 %: {lo:.4f} … {hi:.4f})")
        else:
            lines.append(f"  {name:<10} not identifiable (the record does not pin it within ±"
                         f"{100 * doc['tolerance'][name]:.0f} %; no interval); kept at the catalogue value {v:.4g}")
    for key, path in doc.get("files", {}).items():
        lines.append(f"wrote {path}")
    return "\n".join(lines)
