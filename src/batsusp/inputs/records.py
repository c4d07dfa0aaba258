"""Tray acceleration inputs (chapter 6, C.3): shipped records, generators and loaders.

Every input is a :class:`TrayInput`: tray-axis accelerations in m/s² sampled at a fixed rate,
and its kind (``vibration`` or ``shock``), which picks the isolator stiffness set (§4.3.1).
Parquet files (shipped or written by batsusp) carry columns ``t_s, x_g, y_g, z_g`` and the
metadata keys ``kind``, ``sample_rate_hz``, ``units``, ``provenance``, ``description``.
"""

from __future__ import annotations

import inspect
import json
import math
from pathlib import Path

import numpy as np

from ..core.errors import BatsuspError, ConfigError
from ..core.paths import inputs_dir
from ..core.units import G_M_S2
from .tray import KINDS, TrayInput, psd_at, psd_noise  # noqa: F401 (psd_at: part of this module's API)

SHIPPED = ("vibration", "typical_shock", "severe_shock")
_AXES = ("x", "y", "z")
#: the key prefix of errors when the loader does not know the input's place in the config
_NO_KEY = "inputs[]"
#: a generated pulse needs at least this many samples over its duration
_MIN_PULSE_SAMPLES = 10


# --------------------------------------------------------------------------- checks

_NO_VALUE = object()


def _fail(key: str, what: str, got=_NO_VALUE):
    """Raise the one-line error ``key: what is wrong; what is allowed (got …)``."""
    raise ConfigError(f"{key}: {what}" + ("" if got is _NO_VALUE else f" (got {got!r})"))


def _number(key: str, value, *, gt=None, ge=None, nonzero=False, what="a number") -> float:
    """``value`` as a finite float, or a one-line error naming ``key``."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        _fail(key, f"must be {what}", value)
    v = float(value)
    if not math.isfinite(v):
        _fail(key, "must be a finite number", value)
    if gt is not None and not v > gt:
        _fail(key, f"must be > {gt:g}", value)
    if ge is not None and not v >= ge:
        _fail(key, f"must be ≥ {ge:g}", value)
    if nonzero and v == 0:
        _fail(key, "must not be 0 (a negative value points the other way along the axis)", value)
    return v


def _check_axis(key: str, axis):
    if not isinstance(axis, str) or not axis or (axis.lower() not in ("all", "xyz") and any(c not in "xyz" for c in axis.lower())):
        _fail(key, "allowed: x, y, z, any combination such as xz, or all", axis)


def _check_kind(key: str, kind):
    if kind not in KINDS:
        _fail(key, f"allowed: {', '.join(KINDS)}", kind)


def _check_name(key: str, name):
    if not isinstance(name, str) or not name:
        _fail(key, "must be a non-empty text", name)


def _check_generator(type_: str, params: dict, key: str = _NO_KEY) -> None:
    """Check a generator's full parameters (defaults filled in); errors name ``key.<parameter>``.

    Lengths, sample rates, durations and frequencies must be > 0, peaks and amplitudes non-zero,
    a pulse must end inside its record and span at least :data:`_MIN_PULSE_SAMPLES` samples, a
    sweep must rise (f_end_hz > f_start_hz), and no frequency may pass the Nyquist frequency.
    """
    k = lambda name: f"{key}.{name}"  # noqa: E731
    length = _number(k("length_s"), params["length_s"], gt=0)
    fs = _number(k("sample_rate_hz"), params["sample_rate_hz"], gt=0)
    n = int(round(length * fs))
    if n < 2:
        _fail(k("length_s"), f"length_s × sample_rate_hz gives {n} sample(s); needs at least 2", params["length_s"])
    _check_kind(k("kind"), params.get("kind"))
    _check_name(k("name"), params.get("name"))
    if "axis" in params:
        _check_axis(k("axis"), params["axis"])
    nyquist = fs / 2
    if type_ in ("half_sine", "sawtooth"):
        _number(k("peak_g"), params["peak_g"], nonzero=True)
        dur_ms = _number(k("duration_ms"), params["duration_ms"], gt=0)
        start = _number(k("start_s"), params["start_s"], ge=0)
        if start + dur_ms * 1e-3 > length * (1 + 1e-12):
            _fail(k("duration_ms"), f"the pulse (start_s {start:g} s + {dur_ms:g} ms) runs past the record's "
                  f"length_s {length:g} s; allowed: start_s + duration ≤ length_s", params["duration_ms"])
        per_pulse = dur_ms * 1e-3 * fs
        if per_pulse < _MIN_PULSE_SAMPLES:
            _fail(k("sample_rate_hz"), f"{per_pulse:.3g} samples per {dur_ms:g} ms pulse; needs ≥ {_MIN_PULSE_SAMPLES}, "
                  f"i.e. ≥ {_MIN_PULSE_SAMPLES / (dur_ms * 1e-3):.4g} Hz", params["sample_rate_hz"])
    elif type_ == "sine":
        _number(k("amplitude_g"), params["amplitude_g"], nonzero=True)
        f = _number(k("freq_hz"), params["freq_hz"], gt=0)
        if f >= nyquist:
            _fail(k("freq_hz"), f"must be below the Nyquist frequency sample_rate_hz / 2 = {nyquist:g} Hz", params["freq_hz"])
        _number(k("phase_rad"), params["phase_rad"])
    elif type_ == "swept_sine":
        _number(k("amplitude_g"), params["amplitude_g"], nonzero=True)
        f0 = _number(k("f_start_hz"), params["f_start_hz"], gt=0)
        f1 = _number(k("f_end_hz"), params["f_end_hz"], gt=0)
        if f1 <= f0:
            _fail(k("f_end_hz"), f"must be > f_start_hz ({f0:g} Hz): a sweep rises", params["f_end_hz"])
        if f1 >= nyquist:
            _fail(k("f_end_hz"), f"must be below the Nyquist frequency sample_rate_hz / 2 = {nyquist:g} Hz", params["f_end_hz"])
        if params["spacing"] not in ("log", "linear"):
            _fail(k("spacing"), "allowed: log, linear", params["spacing"])
    elif type_ == "random":
        f_bp, p_bp = params["freq_hz"], params["psd_g2_hz"]
        for name, bp in (("freq_hz", f_bp), ("psd_g2_hz", p_bp)):
            if not isinstance(bp, (list, tuple, np.ndarray)) or len(bp) < 2:
                _fail(k(name), "needs a list of at least 2 breakpoints", bp)
            for i, v in enumerate(bp):
                _number(f"{k(name)}[{i}]", v, gt=0)
        if len(f_bp) != len(p_bp):
            _fail(k("psd_g2_hz"), f"needs one value per freq_hz breakpoint ({len(f_bp)})", p_bp)
        if any(b <= a for a, b in zip(f_bp, f_bp[1:])):
            _fail(k("freq_hz"), "breakpoints must increase", f_bp)
        if f_bp[-1] > nyquist:
            _fail(k("freq_hz"), f"the last breakpoint must be ≤ the Nyquist frequency sample_rate_hz / 2 = {nyquist:g} Hz", f_bp)
        seed = params["seed"]
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            _fail(k("seed"), "must be an integer ≥ 0", seed)


def _checked(type_: str, frame_locals: dict) -> None:
    """A generator's own check when it is called directly (``generate`` has checked with its key)."""
    _check_generator(type_, {p: frame_locals[p] for p in inspect.signature(_GENERATORS[type_]).parameters}, _NO_KEY)


# --------------------------------------------------------------------------- generators

def _axis_index(axis: str) -> list[int]:
    axis = axis.lower()
    if axis in ("all", "xyz"):
        return [0, 1, 2]
    out = []
    for ch in axis:
        if ch not in "xyz":
            raise BatsuspError(f"axis {axis!r} not allowed; allowed: x, y, z, any combination such as xz, or all")
        out.append("xyz".index(ch))
    return out


def _blank(length_s, sample_rate_hz):
    n = int(round(length_s * sample_rate_hz))
    if n < 2:
        raise BatsuspError("length_s × sample_rate_hz must give at least 2 samples")
    return np.zeros((n, 3)), np.arange(n) / sample_rate_hz


def half_sine(axis="z", peak_g=50.0, duration_ms=11.0, length_s=1.0, sample_rate_hz=2000.0,
              start_s=0.0, kind="shock", name="half_sine") -> TrayInput:
    """Half-sine pulse (TrayInput_Pulse, C.3.3)."""
    _checked("half_sine", locals())
    acc, t = _blank(length_s, sample_rate_hz)
    dur = duration_ms * 1e-3
    tau = t - start_s
    pulse = np.where((tau >= 0) & (tau <= dur), np.sin(np.pi * np.clip(tau, 0, dur) / dur), 0.0)
    acc[:, _axis_index(axis)] = (peak_g * G_M_S2 * pulse)[:, None]
    return TrayInput(name, acc, sample_rate_hz, kind, description=f"half-sine {peak_g} g {duration_ms} ms on {axis}")


def sawtooth(axis="z", peak_g=50.0, duration_ms=11.0, length_s=1.0, sample_rate_hz=2000.0,
             start_s=0.0, kind="shock", name="sawtooth") -> TrayInput:
    """Terminal-peak sawtooth pulse: linear rise to the peak, then zero."""
    _checked("sawtooth", locals())
    acc, t = _blank(length_s, sample_rate_hz)
    dur = duration_ms * 1e-3
    tau = t - start_s
    pulse = np.where((tau >= 0) & (tau <= dur), tau / dur, 0.0)
    acc[:, _axis_index(axis)] = (peak_g * G_M_S2 * pulse)[:, None]
    return TrayInput(name, acc, sample_rate_hz, kind, description=f"terminal-peak sawtooth {peak_g} g {duration_ms} ms on {axis}")


def sine(axis="z", amplitude_g=1.0, freq_hz=10.0, length_s=3.0, sample_rate_hz=2000.0, phase_rad=0.0,
         kind="vibration", name="sine") -> TrayInput:
    """Sine (TrayInput_Sine, C.3.4)."""
    _checked("sine", locals())
    acc, t = _blank(length_s, sample_rate_hz)
    acc[:, _axis_index(axis)] = (amplitude_g * G_M_S2 * np.sin(2 * np.pi * freq_hz * t + phase_rad))[:, None]
    return TrayInput(name, acc, sample_rate_hz, kind, description=f"sine {amplitude_g} g {freq_hz} Hz on {axis}")


def swept_sine(axis="z", amplitude_g=1.0, f_start_hz=1.0, f_end_hz=100.0, length_s=10.0,
               sample_rate_hz=2000.0, spacing="log", kind="vibration", name="swept_sine") -> TrayInput:
    """Swept sine, logarithmic (constant octaves per second) or linear in frequency."""
    _checked("swept_sine", locals())
    acc, t = _blank(length_s, sample_rate_hz)
    if spacing == "log":
        k = np.log(f_end_hz / f_start_hz) / length_s
        phase = 2 * np.pi * f_start_hz * (np.exp(k * t) - 1) / k
    elif spacing == "linear":
        phase = 2 * np.pi * (f_start_hz * t + 0.5 * (f_end_hz - f_start_hz) / length_s * t**2)
    else:
        raise BatsuspError(f"spacing {spacing!r} not allowed; allowed: log, linear")
    acc[:, _axis_index(axis)] = (amplitude_g * G_M_S2 * np.sin(phase))[:, None]
    return TrayInput(name, acc, sample_rate_hz, kind, description=f"{spacing} sweep {f_start_hz}-{f_end_hz} Hz on {axis}")


def zero(length_s=3.0, sample_rate_hz=2000.0, kind="shock", name="zero") -> TrayInput:
    """No input, for a free response from initial conditions (TrayInput_None, C.3.2)."""
    _checked("zero", locals())
    acc, _ = _blank(length_s, sample_rate_hz)
    return TrayInput(name, acc, sample_rate_hz, kind, description="zero input (free response)")


def random_from_psd(freq_hz, psd_g2_hz, length_s=10.0, sample_rate_hz=2000.0, axis="z", seed=0,
                    kind="vibration", name="random") -> TrayInput:
    """Gaussian random vibration with a one-sided PSD given by breakpoints (log-log interpolation).

    Synthesised in the frequency domain: amplitudes ``sqrt(PSD·df·2)/2`` (per two-sided bin)
    with uniform random phases, inverse real FFT. Each axis named gets an independent record.
    """
    _checked("random", locals())
    acc, t = _blank(length_s, sample_rate_hz)
    rng = np.random.default_rng(seed)
    for i in _axis_index(axis):
        acc[:, i] = psd_noise(freq_hz, psd_g2_hz, acc.shape[0], sample_rate_hz, rng) * G_M_S2
    return TrayInput(name, acc, sample_rate_hz, kind, description=f"random vibration from PSD breakpoints on {axis}")


_GENERATORS = {"half_sine": half_sine, "sawtooth": sawtooth, "sine": sine, "swept_sine": swept_sine,
               "zero": zero, "random": random_from_psd}


def generate(spec: dict, key: str = _NO_KEY) -> TrayInput:
    """Build an input from an inline mapping ``{type: half_sine, axis: z, peak_g: 50, ...}``.

    Errors name ``key.<parameter>`` (``key`` is the input's place in the config, ``inputs[2]``).
    """
    spec = dict(spec)
    kind_of = spec.pop("type", None)
    if not isinstance(kind_of, str) or kind_of not in _GENERATORS:
        _fail(f"{key}.type", f"allowed: {', '.join(_GENERATORS)}", kind_of)
    fn = _GENERATORS[kind_of]
    sig = inspect.signature(fn).parameters
    allowed = list(sig)
    for name in spec:
        if name not in allowed:
            _fail(f"{key}.{name}", f"unknown key for type {kind_of}; allowed: type, {', '.join(allowed)}, scale, method, "
                                   "exposure")
    spec.setdefault("name", kind_of)
    missing = [p for p, v in sig.items() if v.default is inspect.Parameter.empty and p not in spec]
    if missing:
        _fail(f"{key}.{missing[0]}", f"required key is missing for type {kind_of}")
    full = {p: spec.get(p, v.default) for p, v in sig.items()}
    _check_generator(kind_of, full, key)
    inp = fn(**spec)
    inp.meta["generator"] = {"type": kind_of, **full}  # what the frequency method reads (batsusp.analysis.frequency)
    return inp


# --------------------------------------------------------------------------- files

def write_parquet(inp: TrayInput, path: Path, extra_meta: dict | None = None) -> None:
    """Write an input as Parquet with its metadata (kind, sample rate, units, provenance)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    g = inp.accel_g
    table = pa.table({"t_s": inp.t_s, "x_g": g[:, 0], "y_g": g[:, 1], "z_g": g[:, 2]})
    meta = {"kind": inp.kind, "sample_rate_hz": repr(float(inp.sample_rate_hz)), "units": "g",
            "provenance": inp.provenance, "description": inp.description, "name": inp.name}
    meta.update({k: (v if isinstance(v, str) else json.dumps(v)) for k, v in (extra_meta or inp.meta).items()})
    table = table.replace_schema_metadata({f"batsusp.{k}": str(v) for k, v in meta.items()})
    pq.write_table(table, path)


def _parquet_meta(path: Path) -> dict:
    import pyarrow.parquet as pq

    raw = pq.read_schema(path).metadata or {}
    return {k.decode()[len("batsusp."):]: v.decode() for k, v in raw.items() if k.startswith(b"batsusp.")}


def read_record(path, *, columns=None, units=None, sample_rate_hz=None, kind=None,
                axis_map=("x", "y", "z"), signs=(1, 1, 1), name=None, mat_variable=None) -> TrayInput:
    """Load a user's record (CSV, Parquet, MATLAB .mat) as a tray input.

    Parameters
    ----------
    path : CSV (header row), Parquet or ``.mat`` file.
    columns : the three columns (or .mat columns 0,1,2) holding the recorded axes, in recorded
        order; default ``x_g, y_g, z_g`` or the first three non-time columns.
    units : ``g`` or ``m/s2``; read from Parquet metadata when written by batsusp.
    sample_rate_hz : sampling rate; taken from a ``t_s`` column or metadata when absent.
    axis_map, signs : recorded axis i becomes tray axis ``axis_map[i]`` times ``signs[i]``. The
        thesis' accelerometer (Eq 6-1) is ``axis_map=('x','y','z'), signs=(-1, 1, -1)``.

    Every value used must be a finite number and the record needs at least 2 rows; a bad file
    raises :class:`ConfigError` naming the file, the column and the first bad row.
    """
    return _read_record(Path(path), _NO_KEY, False, columns=columns, units=units, sample_rate_hz=sample_rate_hz,
                        kind=kind, axis_map=axis_map, signs=signs, name=name, mat_variable=mat_variable)


#: the keys of a file mapping ``{path: rec.csv, columns: [...], ...}``: read_record's parameters and scale
_RECORD_KEYS = ("path", *[p for p in inspect.signature(read_record).parameters if p != "path"], "scale")


def _first_line(exc: Exception) -> str:
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__


def _check_record_options(key: str, opts: dict) -> None:
    """The options of a file mapping, before the file is read (errors name ``key.<option>``)."""
    k = lambda name: f"{key}.{name}"  # noqa: E731
    cols = opts.get("columns")
    if cols is not None and (not isinstance(cols, (list, tuple)) or len(cols) != 3
                             or not all(isinstance(c, (str, int)) and not isinstance(c, bool) for c in cols)):
        _fail(k("columns"), "needs 3 column names (or .mat column numbers), in recorded axis order", cols)
    if opts.get("units") is not None and opts["units"] not in ("g", "m/s2"):
        _fail(k("units"), "allowed: g, m/s2", opts["units"])
    if opts.get("sample_rate_hz") is not None:
        _number(k("sample_rate_hz"), opts["sample_rate_hz"], gt=0)
    if opts.get("kind") is not None:
        _check_kind(k("kind"), opts["kind"])
    amap = opts.get("axis_map", _AXES)
    if not isinstance(amap, (list, tuple)) or sorted(amap, key=str) != list(_AXES):
        _fail(k("axis_map"), "needs each of x, y, z once (recorded axis i becomes tray axis axis_map[i])", amap)
    signs = opts.get("signs", (1, 1, 1))
    if not isinstance(signs, (list, tuple)) or len(signs) != 3 or any(isinstance(v, bool) or v not in (1, -1) for v in signs):
        _fail(k("signs"), "needs 3 values, each 1 or -1", signs)
    if opts.get("name") is not None:
        _check_name(k("name"), opts["name"])
    if opts.get("mat_variable") is not None and not isinstance(opts["mat_variable"], str):
        _fail(k("mat_variable"), "must be the name of a variable in the .mat file", opts["mat_variable"])


def _finite_column(df, col, where: str, key: str, csv: bool) -> np.ndarray:
    """Column ``col`` as floats; text or a non-finite value is an error naming its first row."""
    import pandas as pd

    raw = df[col]
    values = pd.to_numeric(raw, errors="coerce").to_numpy(dtype=float)
    bad = ~np.isfinite(values)
    if bad.any():
        i = int(np.argmax(bad))
        row = f"row {i + 1}" + (f" (line {i + 2})" if csv else "")
        got = raw.iloc[i]
        if isinstance(got, str):
            _fail(key, f"{where}: column {col} {row} is not a number; every sample must be a finite number", got)
        got = float(got) if got is not None and not (isinstance(got, float) and math.isnan(got)) else "empty"
        _fail(key, f"{where}: column {col} {row} is {'NaN or empty' if got == 'empty' else got}; "
                   "every sample must be a finite number", got if got != "empty" else float("nan"))
    return values


def _read_record(path: Path, key: str, mapping: bool, *, columns=None, units=None, sample_rate_hz=None, kind=None,
                 axis_map=("x", "y", "z"), signs=(1, 1, 1), name=None, mat_variable=None) -> TrayInput:
    """:func:`read_record` with errors under ``key`` (``key.path``, ``key.columns``, … for a mapping)."""
    k = (lambda opt: f"{key}.{opt}") if mapping else (lambda opt: key)  # noqa: E731
    pkey = k("path")
    _check_record_options(key, dict(columns=columns, units=units, sample_rate_hz=sample_rate_hz, kind=kind,
                                    axis_map=axis_map, signs=signs, name=name, mat_variable=mat_variable))
    if not path.exists():
        _fail(pkey, f"input file {str(path)!r} does not exist")
    if path.is_dir():
        _fail(pkey, f"{str(path)!r} is a folder, not a record file (.csv, .parquet, .mat)")
    meta = {}
    suffix = path.suffix.lower()
    where = path.name
    import pandas as pd

    if suffix not in (".csv", ".parquet", ".mat"):
        _fail(pkey, f"input file {path.name}: suffix {suffix!r} not allowed; allowed: .csv, .parquet, .mat")
    try:
        if suffix == ".parquet":
            df = pd.read_parquet(path)
            meta = _parquet_meta(path)
        elif suffix == ".csv":
            # only an empty cell is missing: text such as n/a or NA is reported as text, not as NaN
            df = pd.read_csv(path, keep_default_na=False, na_values=[""])
        else:
            from scipy.io import loadmat

            mat = {kk: v for kk, v in loadmat(path).items() if not kk.startswith("__")}
    except pd.errors.EmptyDataError:
        _fail(pkey, f"{where}: the file is empty; a CSV record needs a header row and at least 2 data rows")
    except Exception as exc:  # noqa: BLE001 - any reader failure is the file's problem, said in one line
        _fail(pkey, f"{where}: cannot be read as {suffix[1:]}: {_first_line(exc)}")
    if suffix == ".mat":
        var = mat_variable or next((kk for kk, v in mat.items() if np.ndim(v) == 2 and min(np.shape(v)) >= 3), None)
        if var is None or var not in mat:
            _fail(k("mat_variable"), f"{where}: no 2-D variable with 3 or more columns (name one with mat_variable)", var)
        try:
            arr = np.asarray(mat[var], dtype=float)
        except (TypeError, ValueError):
            _fail(k("mat_variable"), f"{where}: variable {var} is not numeric", var)
        if arr.ndim != 2:
            _fail(k("mat_variable"), f"{where}: variable {var} is not a 2-D array", var)
        if arr.shape[0] < arr.shape[1]:
            arr = arr.T
        df = pd.DataFrame(arr, columns=[f"c{i}" for i in range(arr.shape[1])])
        if columns is not None:
            columns = [f"c{c}" if isinstance(c, int) else c for c in columns]
    if columns is None:
        columns = ["x_g", "y_g", "z_g"] if {"x_g", "y_g", "z_g"} <= set(df.columns) else \
            [c for c in df.columns if c not in ("t_s", "t", "time", "time_s")][:3]
    missing = [c for c in columns if c not in df.columns]
    if missing or len(columns) != 3:
        what = f"columns {list(columns)} not found" if missing else f"needs 3 data columns, found {list(columns)}"
        _fail(k("columns"), f"{where}: {what}; the file has {[str(c) for c in df.columns]}")
    if len(df) < 2:
        _fail(pkey, f"{where}: {len(df)} data row{'' if len(df) == 1 else 's'}; a record needs at least 2")
    units = units or meta.get("units") or ("g" if all(str(c).endswith("_g") for c in columns) else None)
    if units not in ("g", "m/s2"):
        _fail(k("units"), f"{where}: give units (the columns' names do not end in _g); allowed: g, m/s2")
    csv = suffix == ".csv"
    if sample_rate_hz is None:
        if "sample_rate_hz" in meta:
            try:
                sample_rate_hz = float(meta["sample_rate_hz"])
            except ValueError:
                sample_rate_hz = float("nan")
            if not (math.isfinite(sample_rate_hz) and sample_rate_hz > 0):
                _fail(k("sample_rate_hz"), f"{where}: the metadata's sample_rate_hz is not a number > 0; give sample_rate_hz",
                      meta["sample_rate_hz"])
        else:
            tcol = next((c for c in ("t_s", "time_s", "t", "time") if c in df.columns), None)
            if tcol is None:
                _fail(k("sample_rate_hz"), f"{where}: no time column (t_s, time_s, t, time); give sample_rate_hz")
            t = _finite_column(df, tcol, where, pkey, csv)
            dt = np.diff(t)
            if not np.all(dt > 0):
                i = int(np.argmax(~(dt > 0)))
                _fail(pkey, f"{where}: time column {tcol} must increase; row {i + 2} is not after row {i + 1}", float(t[i + 1]))
            if np.ptp(dt) > 1e-6 * np.mean(dt):
                i = int(np.argmax(np.abs(dt - dt[0]) > 1e-6 * np.mean(dt)))
                _fail(pkey, f"{where}: time column {tcol} is not uniformly sampled (step {dt[0]:g} s, then "
                            f"{dt[i]:g} s at row {i + 2}); resample it or give sample_rate_hz and no time column")
            sample_rate_hz = 1.0 / float(np.mean(dt))
    rec = np.column_stack([_finite_column(df, c, where, pkey, csv) for c in columns])
    scale = G_M_S2 if units == "g" else 1.0
    tray = np.zeros_like(rec)
    for i, (ax, sign) in enumerate(zip(axis_map, signs)):
        tray[:, _AXES.index(ax)] = sign * rec[:, i] * scale  # Eq 6-1 in general form
    kind = kind or meta.get("kind") or "shock"
    _check_kind(k("kind"), kind)
    return TrayInput(name or meta.get("name") or path.stem, tray, sample_rate_hz, kind,
                     provenance=meta.get("provenance", f"file:{path.name}"),
                     description=meta.get("description", ""), meta=meta)


#: the keys of a mapping that scales a shipped input or a file: ``{input: severe_shock, scale: 1.3}``
_INPUT_KEYS = ("input", "scale", "name")
#: how a vibration input is judged (``method:`` of any mapping input): the linearised model in the
#: frequency domain, the RK4 kernel on the record, or the frequency domain first and the kernel
#: where the linear answer does not hold (batsusp.analysis.frequency)
METHODS = ("frequency", "time", "auto")
DEFAULT_METHOD = "auto"


#: how a time-domain run covers a test longer than its record (``exposure:`` of a mapping input,
#: docs/long_tests.md): the whole test streamed block by block, its maxima extrapolated from the
#: record, or (auto) the frequency method where ``method`` sends the design there, else extrapolated
EXPOSURES = ("full", "extrapolate", "auto")
DEFAULT_EXPOSURE = "auto"


def _choice_of(spec, key: str, option: str, allowed: tuple, default: str) -> str:
    """The value of ``option`` (``method``, ``exposure``) of a mapping input, one of ``allowed``."""
    if isinstance(spec, dict) and option in spec:
        value = spec[option]
        if value not in allowed:
            _fail(f"{key}.{option}", f"allowed: {', '.join(allowed)}", value)
        return value
    return default


def _apply_exposure(inp: TrayInput, exposure: str, key: str) -> TrayInput:
    """Record ``exposure`` in ``inp.meta``: ``full`` needs a named random standard (its test is
    synthesised block by block), ``extrapolate`` a named random or sine-dwell standard; both run
    the time domain, so they refuse ``method: frequency`` and set ``method: time``."""
    if exposure == "auto":
        inp.meta = {**inp.meta, "exposure": exposure}
        return inp
    kinds = ("random",) if exposure == "full" else ("random", "sine_dwell")
    if inp.meta.get("profile_kind") not in kinds:
        _fail(f"{key}.exposure", f"{exposure} needs a named {' or '.join(k.replace('_', ' ') for k in kinds)} "
                                 "standard (a test with a duration); allowed here: auto", exposure)
    if inp.meta.get("method") == "frequency":
        _fail(f"{key}.exposure", f"{exposure} runs the time domain; it cannot go with method: frequency "
                                 "(use exposure: auto)", exposure)
    inp.meta = {**inp.meta, "exposure": exposure, "method": "time"}
    return inp


#: the generators whose vibration the frequency method reads from their parameters
_SPECTRAL_GENERATORS = ("random", "sine", "swept_sine")


def has_spectrum(inp: TrayInput) -> bool:
    """Whether the frequency method can read ``inp``: a vibration given by its spectrum (a named
    standard's random, sine sweep or dwell profile, or a random, sine or swept_sine generator),
    not a shock or a record (:func:`batsusp.analysis.frequency.input_spectrum`)."""
    gen = inp.meta.get("generator") or {}
    return inp.kind == "vibration" and ("standard" in inp.meta or gen.get("type") in _SPECTRAL_GENERATORS)


def _apply_method(inp: TrayInput, method: str, key: str) -> TrayInput:
    """Record ``method`` in ``inp.meta``; ``frequency`` on an input the linear model cannot read
    (a shock, a record file) is refused naming ``key.method``."""
    if method == "frequency":
        if not has_spectrum(inp):
            _fail(f"{key}.method", "frequency needs a random or sine vibration input given by its spectrum "
                                   "(a named standard or a random, sine or swept_sine generator); "
                                   "allowed here: time, auto", method)
    inp.meta = {**inp.meta, "method": method}
    return inp


def _scale_of(spec, key: str) -> float:
    if isinstance(spec, dict) and "scale" in spec:
        return _number(f"{key}.scale", spec["scale"], gt=0, what="a factor > 0 on the accelerations")
    return 1.0


def _apply_scale(inp: TrayInput, scale: float) -> TrayInput:
    """``inp`` with its accelerations × ``scale``, ``meta['scale']`` set and, for S ≠ 1, a ``×S`` name suffix
    (so rows of one input at different scales never share a name)."""
    meta = {**inp.meta, "scale": scale}
    if scale == 1.0:
        inp.meta = meta
        return inp
    return TrayInput(f"{inp.name}×{scale:g}", inp.accel_m_s2 * scale, inp.sample_rate_hz,
                     inp.kind, inp.provenance, f"{inp.description} × {scale:g}".strip(), meta)


def load_input(spec, base_dir: Path | None = None, key: str = _NO_KEY, mass_kg: float | None = None) -> TrayInput:
    """An input from a shipped name, a file path, or a mapping (file, generator, named standard
    or scaled input).

    Mappings: ``{path: rec.csv, columns: [...], ...}`` (:func:`read_record`'s parameters),
    ``{type: half_sine, ...}`` (a generator), ``{input: severe_shock}`` (a shipped name or a
    file); each may add ``scale: S`` (> 0), which multiplies the accelerations, is kept in
    ``meta['scale']`` and appends ``×S`` to the name (``severe_shock×1.3``), and
    ``method: frequency | time | auto`` (:data:`METHODS`, default auto; ``meta['method']``) and
    ``exposure: full | extrapolate | auto`` (:data:`EXPOSURES`, default auto; ``meta['exposure']``,
    docs/long_tests.md).
    A mapping with a ``standard`` key (``{standard: un38.3-t4, axis: z}``) is built by
    :func:`batsusp.inputs.standards.standard_input`; ``mass_kg`` (the config's ``battery.mass_kg``)
    feeds the standards' mass rules. ``key`` (e.g. ``inputs[2]``) starts every error message.

    Parameters
    ----------
    spec : str, path, dict or TrayInput
        What a config's ``inputs:`` list holds (a TrayInput passes through).
    base_dir : path, optional
        Folder that relative record paths resolve against (the config's folder).
    key : str
        Where the spec sits, for messages (``inputs[2]``).
    mass_kg : float, optional
        Battery mass (kg), for the standards whose levels depend on it.

    Returns
    -------
    TrayInput
        Tray accelerations (m/s², tray axes X fwd, Y right, Z down) at a sample rate (Hz), with
        a ``kind`` (``shock`` or ``vibration``: which stiffness set the isolators use).

    Raises
    ------
    batsusp.core.errors.ConfigError
        One line naming ``key`` and the option at fault, with what is allowed.

    Examples
    --------
    >>> from batsusp import load_input
    >>> pulse = load_input({"type": "half_sine", "axis": "z", "peak_g": 10, "duration_ms": 11, "length_s": 0.3})
    >>> pulse.kind, pulse.n, pulse.sample_rate_hz, round(float(pulse.accel_g[:, 2].max()), 3)
    ('shock', 600, 2000.0, 10.0)
    >>> t4 = load_input({"standard": "un38.3-t4", "axis": "z"}, mass_kg=724)
    >>> round(float(abs(t4.accel_g).max()), 2)  # min(50, √(30000/724)) g for a large battery
    6.44
    """
    if isinstance(spec, TrayInput):
        return spec
    if isinstance(spec, dict):
        scale = _scale_of(spec, key)
        method = _choice_of(spec, key, "method", METHODS, DEFAULT_METHOD)
        exposure = _choice_of(spec, key, "exposure", EXPOSURES, DEFAULT_EXPOSURE)
        body = {kk: v for kk, v in spec.items() if kk not in ("scale", "method", "exposure")}
        if "standard" in body:
            from .standards import standard_input

            inp = standard_input(body, mass_kg)
        elif "path" in body:
            for kk in body:
                if kk not in _RECORD_KEYS:
                    _fail(f"{key}.{kk}", f"unknown key for a file input; allowed: {', '.join(_RECORD_KEYS)}")
            path = body.pop("path")
            if not isinstance(path, str) or not path:
                _fail(f"{key}.path", "must be a file path (.csv, .parquet, .mat)", path)
            path = Path(path)
            if base_dir is not None and not path.is_absolute():
                path = base_dir / path
            inp = _read_record(path, key, True, **body)
        elif "input" in body:
            for kk in body:
                if kk not in _INPUT_KEYS:
                    _fail(f"{key}.{kk}", f"unknown key for a scaled input; allowed: {', '.join(_INPUT_KEYS)}")
            inner = body["input"]
            if not isinstance(inner, str) or not inner:
                _fail(f"{key}.input", f"must be a shipped input ({', '.join(SHIPPED)}) or a file path", inner)
            if body.get("name") is not None:
                _check_name(f"{key}.name", body["name"])
            inp = load_input(inner, base_dir, key if key.startswith("--") else f"{key}.input")  # --input: a CLI option
            if body.get("name") is not None:
                inp.name = body["name"]
        elif "type" in body:
            inp = generate(body, key)
        else:
            _fail(key, "a mapping input needs type: (a generator), path: (a file) or input: (a shipped input "
                       "or file, e.g. {input: severe_shock, scale: 1.3})", sorted(map(str, spec)))
        return _apply_exposure(_apply_method(_apply_scale(inp, scale), method, key), exposure, key)
    if not isinstance(spec, str) or not spec:
        _fail(key, f"an input is a shipped name ({', '.join(SHIPPED)}), a file path or a mapping", spec)
    if spec in SHIPPED:
        return _apply_scale(_read_record(inputs_dir() / f"{spec}.parquet", key, False, name=spec), 1.0)
    path = Path(spec)
    if base_dir is not None and not path.is_absolute() and not path.exists():
        path = base_dir / path
    if path.suffix:
        return _apply_scale(_read_record(path, key, False), 1.0)
    _fail(key, f"not a shipped input ({', '.join(SHIPPED)}), a file (.csv, .parquet, .mat), or a mapping", spec)


def config_inputs(specs, names=(), base_dir: Path | None = None, mass_kg: float | None = None,
                  key: str = "--input") -> list[TrayInput]:
    """A config's inputs, loaded (each one checked), or those of them ``names`` picks.

    Parameters
    ----------
    specs : list
        The config's ``inputs:`` (what :func:`load_input` takes).
    names : sequence of str
        Each an input's name as loaded (``gb38031-2025-random-x``, ``severe_shock``; what
        ``simulate`` writes its folder under), its index in ``specs``, or else a shipped input
        name or a record file, run although the config does not list it. Empty: every input.
    base_dir : path, optional
        The config's folder: relative file paths resolve against it.
    mass_kg : float, optional
        The battery's mass (the standards' mass rules).
    key : str
        What to call ``names`` in messages.

    Returns
    -------
    list of TrayInput
        In the order of ``names`` (of ``specs`` when none are given).

    Raises
    ------
    batsusp.errors.ConfigError
        A name that is none of these, with the config's input names.

    Examples
    --------
    >>> from batsusp import load_config
    >>> cfg = load_config("stacked")
    >>> [i.name for i in config_inputs(cfg.inputs, ["typical_shock", "0"])]
    ['typical_shock', 'severe_shock']
    >>> config_inputs(cfg.inputs, ["shock"])
    Traceback (most recent call last):
    batsusp.core.errors.ConfigError: --input: 'shock' is no input of the config; allowed: severe_shock, typical_shock, vibration, an index 0-2, a shipped input or a record file
    """
    loaded = [load_input(spec, base_dir=base_dir, key=f"inputs[{i}]", mass_kg=mass_kg) for i, spec in enumerate(specs)]
    if not names:
        return loaded
    by_name = {inp.name: inp for inp in loaded}
    out = []
    for name in names:
        if name in by_name:
            out.append(by_name[name])
        elif name.isdigit() and int(name) < len(loaded):
            out.append(loaded[int(name)])
        elif name in SHIPPED or Path(name).is_file() or (base_dir is not None and (Path(base_dir) / name).is_file()):
            out.append(load_input(name, base_dir=base_dir, key=key, mass_kg=mass_kg))
        else:
            raise ConfigError(f"{key}: {name!r} is no input of the config; allowed: {', '.join(by_name)}, "
                              f"an index 0-{len(loaded) - 1}, a shipped input or a record file")
    return out


def input_spec_with_scale(spec, scale: float, key: str = "scale"):
    """A config-ready input spec: ``spec`` (a name, a path or a mapping) with its accelerations × ``scale``.

    ``'severe_shock'`` with 1.3 gives ``{input: severe_shock, scale: 1.3}``; a mapping gets
    ``scale:`` (multiplied into any scale it has). Scale 1 returns ``spec`` unchanged.
    """
    scale = _number(key, scale, gt=0, what="a factor > 0 on the accelerations")
    if isinstance(spec, dict):
        out = dict(spec)
        total = _scale_of(spec, _NO_KEY) * scale
        if total == 1.0:
            out.pop("scale", None)
        else:
            out["scale"] = total
        return out
    if not isinstance(spec, str):
        raise TypeError(f"input_spec_with_scale: a config spec is a str or a dict, not {type(spec).__name__}")
    return spec if scale == 1.0 else {"input": spec, "scale": scale}


def read_history(path):
    """A time history for the analysis commands: ``(sample_rate_hz, input_g, response_g, name)``.

    A ``timeseries.parquet`` written by ``batsusp simulate`` gives both the tray input and the
    battery response (``input_*_g``, ``accel_*_g``); any other record (shipped input, CSV,
    Parquet, .mat) gives its input and ``None`` for the response.
    """
    path = Path(path)
    if path.suffix.lower() == ".parquet" and path.is_file():  # else _read_record says what is wrong
        import pandas as pd

        df = pd.read_parquet(path)
        if {"input_x_g", "accel_x_g", "t_s"} <= set(df.columns):
            t = df["t_s"].to_numpy()
            sr = 1.0 / float(np.mean(np.diff(t)))
            gin = df[[f"input_{a}_g" for a in _AXES]].to_numpy()
            gout = df[[f"accel_{a}_g" for a in _AXES]].to_numpy()
            return sr, gin, gout, path.parent.name or path.stem
    inp = load_input(str(path), key="FILE") if path.stem in SHIPPED and not path.exists() else _read_record(path, "FILE", False)
    return inp.sample_rate_hz, inp.accel_g, None, inp.name
