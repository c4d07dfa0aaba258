"""The ``batsusp`` command line: thin click commands over the library.

Bad input (config keys, catalogue parts, files) ends with a one-line ``Error: …`` and exit
code 2, never a traceback.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import click

from . import __version__
from .core.errors import BatsuspError
from .inputs.shipped import resolve_config


class _UserError(click.ClickException):
    exit_code = 2


class _BatsuspGroup(click.Group):
    """A click group whose commands' :class:`~batsusp.core.errors.BatsuspError` ends as one line
    ``Error: …`` with exit code 2 (1 for :class:`~batsusp.core.errors.EmptyResultError`: the input
    was fine, the result is empty), never a traceback. Sub-groups are of this class too."""

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except BatsuspError as exc:
            err = _UserError(" ".join(str(exc).split("\n")))
            err.exit_code = getattr(exc, "exit_code", _UserError.exit_code)
            raise err from None


_BatsuspGroup.group_class = _BatsuspGroup


# --------------------------------------------------------------------------- option types

class _EngageType(click.ParamType):
    """``x=0.5,top=auto``: engage fractions (0..1 of rated travel) by direction, ``auto`` to
    search one (docs/engage_auto.md), or ``auto`` or one fraction alone for every direction;
    the directions not given keep their defaults (the config's ``engage_frac:``, else its
    stop's, else 0.5)."""

    name = "auto|FRAC|DIR=FRAC|auto,…"

    def convert(self, value, param, ctx):
        if isinstance(value, dict):
            return value
        from .tools.optimize import AUTO, DIRECTIONS

        text = str(value).strip()
        # `auto` or one fraction alone: every direction
        alone = "=" not in text and "," not in text
        if alone and text != AUTO:
            try:
                float(text)
            except ValueError:
                self.fail(f"{value!r}: a fraction 0..1 or auto for every direction, or DIR=FRAC|auto pairs "
                          f"(e.g. x=0.5,top=auto)", param, ctx)
        parts = [f"{g}={text}" for g in DIRECTIONS] if alone else text.split(",")
        out = {}
        for part in parts:
            key, _, text = part.partition("=")
            key = key.strip()
            if key not in DIRECTIONS:
                self.fail(f"{value!r}: direction {key!r}; allowed: {', '.join(DIRECTIONS)} (e.g. x=0.5,top=auto, "
                          f"or auto alone)", param, ctx)
            if text.strip() == AUTO:
                out[key] = AUTO
                continue
            try:
                out[key] = float(text)
            except ValueError:
                self.fail(f"{value!r}: {part!r} needs a number or auto, e.g. {key}=0.5", param, ctx)
            if not 0 <= out[key] <= 1:
                self.fail(f"{value!r}: {key}={out[key]:g} must lie in 0..1 (fraction of rated travel)", param, ctx)
        return out


class _MaterialsType(click.ParamType):
    """``HT-1250,HT-1260``: catalogue silicones (case-insensitive), softest first in the result."""

    name = "MATERIAL,…"

    def convert(self, value, param, ctx):
        if isinstance(value, list):
            return value
        from .model import catalog
        from .tools.optimize import materials_soft_to_hard

        names = set()
        for n in (m.strip() for m in str(value).split(",")):
            try:
                names.add(catalog.silicone(n).name)
            except BatsuspError as exc:
                self.fail(f"{value!r}: {exc}", param, ctx)
        return [m for m in materials_soft_to_hard() if m.name in names]


class _NumbersType(click.ParamType):
    """``6,12,18``: a comma-separated list of positive numbers."""

    name = "N,…"

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        try:
            out = tuple(float(a) for a in str(value).split(","))
        except ValueError:
            self.fail(f"{value!r}: a comma-separated list of numbers, e.g. 6,12,18", param, ctx)
        if any(a <= 0 for a in out):
            self.fail(f"{value!r}: every value must be > 0", param, ctx)
        return out


# --------------------------------------------------------------------------- output helpers

def _format_option(fn):
    """``--format table|csv|json`` (:func:`batsusp.core.tables.render`)."""
    from .core.tables import FORMATS

    return click.option("--format", "fmt", type=click.Choice(FORMATS), default="table", show_default=True,
                        help="table: aligned columns; csv / json: every field, for scripts "
                             "(status lines then go to stderr).")(fn)


def _emit(tables, fmt: str) -> None:
    """Print tables (one :class:`~batsusp.core.tables.Table` or a list) in the format asked."""
    from .core.tables import render

    click.echo(render(tables, fmt), nl=fmt != "csv")


def _say(text: str, fmt: str = "table") -> None:
    """A status line: on stdout beside a table, on stderr when stdout carries csv or json."""
    click.echo(text, err=fmt != "table")


class _Progress:
    """One progress bar (stderr) for long runs: ``progress(done, total)`` callbacks.

    The bar appears once the run is seen to need more than ``delay_s`` seconds more (0: at the
    first call with a total), and shows the rate in ``unit``/s; the rate is measured from the
    first call on, so loading the compiled kernel does not count. ``close()`` ends it.
    """

    def __init__(self, label: str, unit: str, delay_s: float = 0.0):
        self.label, self.unit, self.delay_s = label, unit, delay_s
        self.bar = None
        self.t0 = None
        self.first = 0
        self.last = 0

    def __call__(self, done, total):
        if self.t0 is None:
            self.t0, self.first, self.last = time.perf_counter(), done, done
            if self.delay_s > 0:
                return
        elapsed = time.perf_counter() - self.t0
        per = elapsed / max(done - self.first, 1)
        if self.bar is None and total and done < total and (self.delay_s <= 0 or per * (total - done) > self.delay_s):
            self.bar = click.progressbar(length=total, label=self.label, file=sys.stderr, show_eta=True,
                                         item_show_func=lambda _: self.rate())
            self.bar.__enter__()
            self.bar.update(self.last)
        if self.bar is not None:
            self.bar.update(done - self.last, current_item=done)
        self.last = done
        if self.bar is not None and done >= total:
            self.close()

    def rate(self):
        dt = time.perf_counter() - (self.t0 or 0)
        n = self.last - self.first
        return f"{n / dt:.0f} {self.unit}/s" if dt > 0 and n > 0 else ""

    def close(self):
        if self.bar is not None:
            self.bar.__exit__(None, None, None)
            self.bar = None


@click.group(cls=_BatsuspGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="batsusp")
def main():
    """Battery-pack suspension design: simulate one design, or sweep them all."""


# --------------------------------------------------------------------------- simulate

@main.command()
@click.argument("config", type=click.Path(dir_okay=False))
@click.option("--input", "input_names", multiple=True,
              help="Run only this input of the config: its name (as its output folder is named, e.g. "
                   "gb38031-2025-random-x), its index, or else a shipped input or a record file. Repeatable.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default=None,
              help="Output folder [default: out/<config name>].")
@click.option("--plots", is_flag=True, help="Also write the figures (PNG) into the output folder.")
@click.option("--decimate", type=click.IntRange(min=1), default=1, show_default=True,
              help="Store every Nth sample in timeseries.parquet (the summary still comes from the full-rate run).")
def simulate(config, input_names, out_dir, plots, decimate):
    """Simulate one design under its inputs: time histories (Parquet), summary (JSON), Collision report."""
    from .analysis.simulation import collision_report, simulate_judged, warm_up, write_outputs
    from .inputs.records import config_inputs
    from .model.config import load_config
    from .model.design import design_from_config

    cfg = load_config(config)
    design = design_from_config(cfg)
    out = Path(out_dir or Path("out") / cfg.name)
    base = resolve_config(config).resolve().parent
    # every input checked before any run
    loaded = config_inputs(cfg.inputs, input_names, base_dir=base, mass_kg=cfg.battery.mass_kg)
    mission = None
    if cfg.mission is not None:  # the duty cycle's life damage (docs/durability.md), checked before any run too
        from .analysis.durability import MissionRun

        every = loaded if not input_names else config_inputs(cfg.inputs, base_dir=base, mass_kg=cfg.battery.mass_kg)
        mission = MissionRun(design, cfg, every)
    warm_up(echo=lambda text: click.echo(text, err=True))  # compile (or load) before any timing
    for inp in loaded:
        bar = _Progress(f"{design.name} / {inp.name}", "samples", delay_s=1.0)
        target = out if len(loaded) == 1 else out / inp.name
        target.mkdir(parents=True, exist_ok=True)
        try:  # exposure: full streams the whole test's histories into timeseries.parquet as it runs; a record
            # that leaves the verdict unresolved is rerun longer, as the sweep reruns its rows
            res, summary = simulate_judged(design, inp, cfg.step_check, progress=bar,
                                           history_path=target / "timeseries.parquet", decimate=decimate)
        finally:
            bar.close()
        summary = write_outputs(res, target, decimate=decimate, summary=summary)
        if mission is not None:
            mission.add(res, summary, target / "summary.json")
        click.echo(collision_report(summary, design.assembly))
        every = "" if decimate == 1 else f", every {decimate}th stored"
        n = res.input.n if res.full is None else res.full["n"]
        click.echo(f"  wrote {target / 'timeseries.parquet'} and {target / 'summary.json'} "
                   f"({n} samples{every}, in {res.elapsed_s:.3f} s)")
        if plots:
            from .analysis.plots import write_simulation_figures

            files = write_simulation_figures(res, target)
            click.echo(f"  wrote {len(files)} figures to {target}")
        click.echo("")
    if mission is not None:
        lines, files = mission.finish(out)
        click.echo("\n".join(lines))
        if files:
            click.echo(f"  wrote {' and '.join(map(str, files))}")
    if cfg.uncertainty is not None:  # feasibility under tolerances (issue 13)
        import json

        from .analysis.simulation import robustness_report
        from .sweep.robust import robust_summary

        robust = robust_summary(design, loaded, cfg.uncertainty, step_check=cfg.step_check)
        click.echo(robustness_report(robust))
        out.mkdir(parents=True, exist_ok=True)
        (out / "robustness.json").write_text(json.dumps(robust, indent=2, default=float))
        click.echo(f"  wrote {out / 'robustness.json'}")


# --------------------------------------------------------------------------- designs

@main.command()
@click.argument("config", type=click.Path(dir_okay=False))
@_format_option
def designs(config, fmt):
    """The statically feasible isolator designs (Tables 7-1 / 7-3) for the parts a config lists."""
    from .model.config import load_config
    from .model.space import static_tables

    tables = static_tables(load_config(config))
    _emit(tables if fmt != "csv" else tables[0], fmt)  # csv: the feasible designs (json keeps both)


# --------------------------------------------------------------------------- sweep

@main.command()
@click.argument("config", type=click.Path(dir_okay=False))
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default=None,
              help="Dataset folder [default: results/<config name>/].")
@click.option("--dry-run", is_flag=True, help="Print the design count, the pruning and a run-time estimate; simulate nothing.")
@click.option("--chunk-size", type=click.IntRange(min=1), default=None, help="Designs per chunk file [default: 256].")
@click.option("--workers", type=click.IntRange(min=1), default=None, help="Threads (local) or Dask workers [default: all cores].")
@click.option("--executor", type=click.Choice(["local", "dask"]), default="local", show_default=True)
@click.option("--scheduler", default=None, help="Dask scheduler address (default: start a LocalCluster).")
@click.option("--overwrite", is_flag=True, help="Replace a dataset of another config in OUT.")
def sweep(config, out_dir, dry_run, chunk_size, workers, executor, scheduler, overwrite):
    """Every design of the config's sweep under every input: metrics to a Parquet dataset."""
    from .core.errors import EmptyResultError
    from .sweep import DEFAULT_CHUNK, empty_space_message, estimate_seconds, plan_sweep, read_results, run_sweep, summary_table

    if scheduler and executor != "dask":
        raise click.UsageError("--scheduler needs --executor dask")
    chunk = chunk_size or DEFAULT_CHUNK
    plan = plan_sweep(config, chunk)
    sp = plan.space
    click.echo(f"{plan.cfg.name}: {sp.total} designs in the space, {len(sp)} after static pruning, "
               f"× {len(plan.inputs)} inputs ({', '.join(i.name for i in plan.inputs)}) = {len(sp) * len(plan.inputs)} rows")
    for rule, n in sorted(sp.pruned.items(), key=lambda kv: -kv[1]):
        click.echo(f"  removed {n:>7} by {rule}")
    if len(sp) == 0:
        raise EmptyResultError(empty_space_message(plan))
    if dry_run:
        est = estimate_seconds(plan)
        click.echo(f"estimated run time: {est:.0f} s on this machine ({plan.n_chunks} chunks of ≤ {chunk} designs)")
        return
    # Dask workers compile in their own processes, and an unreachable scheduler must stay one line
    if executor == "local":
        from .sweep.runner import warm_up

        _compile_notice()
        warm_up(plan)  # compile before the clock: the time printed below is the sweep's alone
    bar = _Progress("designs", "designs")
    t0 = time.perf_counter()
    try:
        manifest = run_sweep(config, out_dir, chunk_size=chunk, workers=workers, executor=executor,
                             scheduler=scheduler, overwrite=overwrite, progress=bar)
    finally:
        bar.close()
    out = Path(out_dir or Path("results") / plan.cfg.name)
    df = read_results(out)
    click.echo(f"wrote {manifest['n_chunks']} chunks, {len(df)} rows to {out}/ in {time.perf_counter() - t0:.1f} s")
    click.echo(summary_table(df))


def _compile_notice():
    """Say on stderr when the sweep kernel (sweep, tune-linear, optimize-bumpstop) is not in numba's cache."""
    from .model import kernel

    if not kernel.cache_is_warm(kernel.sweep_batch):
        click.echo("compiling the kernels (first run only, ~30 s)…", err=True)


@main.command("export-design")
@click.argument("out_dir", metavar="OUT", type=click.Path(file_okay=False))
@click.argument("design_id")
@click.option("--out", "out_file", type=click.Path(dir_okay=False), default=None,
              help="Write the config here [default: print it].")
def export_design(out_dir, design_id, out_file):
    """A runnable config (YAML) that reproduces the sweep row DESIGN_ID of the dataset OUT exactly."""
    import yaml

    from .tools.export import design_config, write_design_config

    if out_file is None:
        click.echo(yaml.safe_dump(design_config(out_dir, design_id), sort_keys=False), nl=False)
        return
    click.echo(f"wrote {write_design_config(out_dir, design_id, out_file)}")


# --------------------------------------------------------------------------- bump stop design

def _write_config(path: Path, data: dict):
    import yaml

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))


_ENGAGE_HELP = ("Engage fractions, e.g. x=0.5,top=auto, or auto (search every direction's on a 0.05 grid: "
                "docs/engage_auto.md) [default: the config's engage_frac:, else its stops', else 0.5].")


@main.command("tune-linear")
@click.argument("config", type=click.Path(dir_okay=False))
@click.option("--out", "out_dir", type=click.Path(file_okay=False), required=True)
@click.option("--engage", type=_EngageType(), default=None, help=_ENGAGE_HELP)
@click.option("--input", "input_name", default="severe_shock", show_default=True, help="The shock to tune against.")
@click.option("--input-scale", type=click.FloatRange(min=0, min_open=True), default=1.0, show_default=True,
              help="Multiply that input (a stress case).")
@_format_option
def tune_linear_cmd(config, out_dir, engage, input_name, input_scale, fmt):
    """Linear stop stiffness per direction so that each direction uses 99-100 % of the first limit it reaches
    (rated isolator travel of its mode, or its wall clearance) under the severe shock (section 7.1)."""
    from .core.errors import EmptyResultError
    from .inputs.records import input_spec_with_scale, load_input
    from .model.config import load_config, load_yaml
    from .model.design import design_from_config
    from .tools.optimize import resolve_engage, tune_linear, tune_table, tuned_config

    cfg = load_config(config)
    design = design_from_config(cfg)
    spec = input_spec_with_scale(input_name, input_scale, "--input-scale")
    inp = load_input(spec, base_dir=resolve_config(config).resolve().parent, key="--input",
                     mass_kg=cfg.battery.mass_kg)
    _compile_notice()
    eng, source = resolve_engage(design, cfg.engage_frac, engage)
    res = tune_linear(design, inp, eng)
    _emit(tune_table(res, design, inp.name, source), fmt)
    out = Path(out_dir)
    _write_config(out / "tuned.yaml", tuned_config(res.design, {**load_yaml(config), "name": f"{cfg.name}-tuned"},
                                                   input_name, spec))
    _say(f"wrote {out / 'tuned.yaml'}", fmt)
    if not res.feasible:
        raise EmptyResultError(f"the tuned design is not feasible under {inp.name}: {res.row['reasons']}")


@main.command("optimize-bumpstop")
@click.argument("config", type=click.Path(dir_okay=False))
@click.option("--out", "out_dir", type=click.Path(file_okay=False), required=True)
@click.option("--engage", type=_EngageType(), default=None, help=_ENGAGE_HELP)
@click.option("--exhaustive", is_flag=True, help="Also search the whole discrete stop space (at the pick's engage where it was searched) and report its Pareto front.")
@click.option("--materials", type=_MaterialsType(), default=None,
              help="Comma-separated materials to consider [default: the whole catalogue].")
@click.option("--areas-in2", type=_NumbersType(), default="6,12,18", show_default=True,
              help="Areas per attachment point to consider.")
@click.option("--robust", is_flag=True,
              help="Pick by feasible_robust under the config's uncertainty: block (default: 64 samples, p 0.95).")
@_format_option
def optimize_bumpstop_cmd(config, out_dir, engage, exhaustive, materials, areas_in2, robust, fmt):
    """The silicone bump stop design of Fig 7-1 for the config's isolator design (Tables 7-2/7-4),
    under the config's inputs (its shocks first: the first is the severe one)."""
    from .core.errors import EmptyResultError
    from .inputs.records import load_input
    from .model.config import load_config, load_yaml
    from .model.design import design_from_config
    from .tools.optimize import (
        design_to_config,
        exhaustive_tables,
        flow_chart,
        flow_table,
        materials_soft_to_hard,
        resolve_engage,
        shocks_first,
        verdict_table,
        with_bumps,
    )

    cfg = load_config(config)
    full = design_from_config(cfg)
    design = with_bumps(full, {})
    eng, source = resolve_engage(full, cfg.engage_frac, engage)
    mats = materials or materials_soft_to_hard()
    base = resolve_config(config).resolve().parent
    inputs = shocks_first([load_input(s, base_dir=base, key=f"inputs[{i}]", mass_kg=cfg.battery.mass_kg)
                           for i, s in enumerate(cfg.inputs)])
    from .model.config import UncertaintyConfig

    unc = (cfg.uncertainty or UncertaintyConfig()) if robust else None
    _compile_notice()
    res = flow_chart(design, inputs, eng, mats, areas_in2, robust=unc)
    out = Path(out_dir)
    if res.design is None:
        raise EmptyResultError(f"no feasible bump stop design after {res.evaluations} simulations: {res.reason}")
    tables = [flow_table(res, cfg.name, source), *([verdict_table(res)] if fmt != "table" else [])]  # table: in the notes
    _write_config(out / "optimized.yaml", design_to_config(res.design, {**load_yaml(config), "name": f"{cfg.name}-optimized"}))
    wrote = [out / "optimized.yaml"]
    if exhaustive:
        from .analysis.plots import plot_pareto, save
        from .model.space import design_id, design_params
        from .tools.optimize import DIRECTIONS, exhaustive as search

        # a searched engage is the pick's here: the exhaustive search spans the stop options at it
        fixed = {g: res.design.bumps[g].engage_frac if g in res.design.bumps else eng[g] for g in DIRECTIONS}
        front = search(design, inputs, fixed, mats, areas_in2, skip={g for g in DIRECTIONS if g not in res.design.bumps})
        pick = design_id(design_params(res.design))
        tables += exhaustive_tables(front, pick)
        front.to_parquet(out / "exhaustive.parquet")
        wrote += [out / "exhaustive.parquet", save(plot_pareto(front, pick, f"Bump stop trade-off — {cfg.name}"),
                                                   out / "pareto.png")]
    _emit(tables, fmt)
    _say(f"wrote {' and '.join(map(str, wrote))}", fmt)


@main.command()
@click.argument("out_dir", type=click.Path(file_okay=False))
@click.option("--top", type=click.IntRange(min=1), default=5, show_default=True, help="How many top designs to overlay.")
@_format_option
def report(out_dir, top, fmt):
    """A Markdown report of a sweep's dataset: feasible counts, best designs, trade-off, SRS/PSD overlays;
    prints its summary (designs and feasible designs per input, the best design per metric)."""
    from .sweep import read_results, summary_tables
    from .tools.report import write_report

    path = write_report(out_dir, top)
    _emit(summary_tables(read_results(out_dir)), fmt)
    _say(f"wrote {path}", fmt)


@main.command()
@click.argument("out_dir", metavar="OUT", type=click.Path(file_okay=False))
@click.option("--out", "out_file", type=click.Path(dir_okay=False), default=None,
              help="The HTML file [default: OUT/_explore/index.html].")
def explore(out_dir, out_file):
    """One self-contained HTML page over a sweep's designs: linked trade-off scatter, parallel
    coordinates, filters, selection table and a design card per point (needs batsusp[explore])."""
    from .tools.explore import write_explore_page

    page = write_explore_page(out_dir, out_file)
    click.echo(f"wrote {page.path} ({page.n_designs} designs, {page.size_bytes / 1e6:.1f} MB)")


# --------------------------------------------------------------------------- analyses

_SPECTRUM_OUT_HELP = ("Folder for {0}.png and {0}.csv [default: beside FILE; for a shipped input's name, "
                      "the current folder].")


def _natural_frequencies(stem: str, per_octave: int):
    """The options of a spectrum over natural frequencies (``srs``, ``fds``): --q, --f-min,
    --f-max, --per-octave, --out and --format."""
    def wrap(fn):
        for opt in reversed([
            click.option("--q", "q", type=float, default=10.0, show_default=True, help="Dynamic amplification Q = 1/(2ζ)."),
            click.option("--f-min", "f_min", type=float, default=1.0, show_default=True, help="Lowest natural frequency [Hz]."),
            click.option("--f-max", "f_max", type=float, default=200.0, show_default=True, help="Highest natural frequency [Hz]."),
            click.option("--per-octave", type=click.IntRange(min=1), default=per_octave, show_default=True,
                         help="Natural frequencies per octave (every one is printed and saved)."),
            click.option("--out", type=click.Path(file_okay=False), default=None, help=_SPECTRUM_OUT_HELP.format(stem)),
            _format_option]):
            fn = opt(fn)
        return fn
    return wrap


def _print_and_write(spec, file, out, stem: str, fmt: str) -> None:
    """Print a spectrum's table and write ``<stem>.png`` and ``<stem>.csv``."""
    from .analysis.spectra import default_folder, write_spectrum

    _emit(spec.table, fmt)
    _say(f"wrote {' and '.join(map(str, write_spectrum(spec, out or default_folder(file), stem)))}", fmt)


@main.command()
@click.argument("file", type=click.Path(dir_okay=False))
@_natural_frequencies("srs", 12)
def srs(file, q, f_min, f_max, per_octave, out, fmt):
    """Shock response spectrum of a time history (a shipped input, a record, or a timeseries.parquet)."""
    from .analysis.spectra import srs_spectrum

    _print_and_write(srs_spectrum(file, q, f_min, f_max, per_octave), file, out, "srs", fmt)


@main.command()
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--b", "b", type=click.FloatRange(min=0, min_open=True), default=6.0, show_default=True,
              help="Basquin exponent of the S-N curve N·A^b = C (3-8 in practice).")
@_natural_frequencies("fds", 6)
def fds(file, b, q, f_min, f_max, per_octave, out, fmt):
    """Fatigue damage spectrum (rainflow, Σ n·A^b of each resonator's absolute acceleration) of a time history
    (a shipped input, a record, or a timeseries.parquet)."""
    from .analysis.spectra import fds_spectrum

    _print_and_write(fds_spectrum(file, q, b, f_min, f_max, per_octave), file, out, "fds", fmt)


@main.command()
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--resolution", "resolution_hz", type=float, default=0.5, show_default=True, help="Welch segment resolution [Hz].")
@click.option("--at", "at_hz", type=float, default=35.0, show_default=True, help="Frequency of the isolation figure [Hz].")
@click.option("--out", type=click.Path(file_okay=False), default=None, help=_SPECTRUM_OUT_HELP.format("psd"))
@_format_option
def psd(file, resolution_hz, at_hz, out, fmt):
    """Power spectral density of a time history, and the isolation at 35 Hz when it has a response."""
    from .analysis.spectra import psd_spectrum

    _print_and_write(psd_spectrum(file, resolution_hz, at_hz), file, out, "psd", fmt)


@main.command()
@click.argument("config", type=click.Path(dir_okay=False))
@click.option("--stiffness", type=click.Choice(["vibration", "shock"]), default="vibration", show_default=True)
@click.option("--out", type=click.Path(file_okay=False), default=None, help="Also write modes.png here.")
@_format_option
def modes(config, stiffness, out, fmt):
    """Natural frequencies and mode directions of every statically feasible design of a config."""
    from .analysis.signals import modes_table
    from .model.config import load_config

    cfg = load_config(config)
    table, results = modes_table(cfg, stiffness)
    _emit(table, fmt)
    if out:
        from .analysis.plots import plot_modes, save

        path = save(plot_modes(results, f"Natural frequencies — {cfg.name} ({stiffness} stiffness)"), Path(out) / "modes.png")
        _say(f"wrote {path}", fmt)


# --------------------------------------------------------------------------- catalog

@main.group()
def catalog():
    """The isolator and silicone catalogues, with the source of every value."""


@catalog.command("list")
@click.argument("what", type=click.Choice(["isolators", "silicones", "all"]), default="all")
@click.option("--kind", type=click.Choice(["isolator", "silicone"]), default=None,
              help="Only isolators or only silicones (as WHAT).")
@click.option("--family", default=None,
              help="Only parts whose family (isolators, e.g. 'IDC', 'Enidine') or kind (silicones: foam, solid) "
                   "contains this, case-insensitive.")
@_format_option
def catalog_list(what, kind, family, fmt):
    """List catalogued parts; the estimates column counts values that are estimates."""
    from .model.catalog import list_tables

    if kind is not None and what != "all" and kind != what.removesuffix("s"):
        from .core.errors import BatsuspError

        raise BatsuspError(f"--kind: {kind} contradicts WHAT {what}; allowed: --kind {what.removesuffix('s')}, or WHAT all")
    if kind is None and what != "all":
        kind = what.removesuffix("s")
    tables = list_tables(kind, family)
    _emit(tables if len(tables) > 1 else tables[0], fmt)


@catalog.command("show")
@click.argument("part")
@_format_option
def catalog_show(part, fmt):
    """Every value of one part or material (case-insensitive), in SI and inch-pound units, with its source."""
    from .model.catalog import show_table

    _emit(show_table(part), fmt)


# --------------------------------------------------------------------------- standards

@main.group()
def standards():
    """Named standard test inputs (UN 38.3, GB 38031, ISO 6469-1, R100, UL 2580, MIL-STD-810H) with their sources."""


@standards.command("list")
@_format_option
def standards_list(fmt):
    """The shipped profiles: name, what, kind, status (read in the standard | secondary source), source."""
    from .inputs.standards import standards_table

    _emit(standards_table(), fmt)


@standards.command("show")
@click.argument("name")
@click.option("--mass-kg", type=float, default=None, help="Battery mass for the mass rules [default: show the rule].")
@click.option("--option", "options", multiple=True, help="A profile option, e.g. vehicle=m1n1 or curve=envelope. Repeatable.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default=".", show_default=True,
              help="Folder for the figure NAME.png [default: the current folder].")
def standards_show(name, mass_kg, options, out_dir):
    """Levels, durations and the source of every value of one profile, and its figure (PNG in --out)."""
    from .analysis.plots import save
    from .analysis.standards_plots import plot_profile
    from .core.errors import ConfigError
    from .inputs.standards import describe, profile

    opts = {}
    for text in options:
        key, sep, value = text.partition("=")
        if not sep:
            raise ConfigError(f"--option: {text!r} is not key=value; allowed: e.g. vehicle=m1n1")
        try:
            opts[key] = float(value) if key.endswith(("_minutes", "_s", "_hz")) else value
        except ValueError:
            raise ConfigError(f"--option {key}: {value!r} is not a number") from None
    try:
        prof = profile(name, mass_kg=mass_kg, **opts)
    except ConfigError as exc:  # the library names a config's keys (inputs[].standard, …): say this command's
        key, sep, rest = str(exc).partition(": ")
        option = key.removeprefix("inputs[].")
        cli_key = {"inputs[].standard": "NAME", "battery.mass_kg": "--mass-kg"}.get(key, f"--option {option}")
        raise ConfigError(f"{cli_key}: {rest}" if sep else str(exc)) from None
    for line in describe(prof):
        click.echo(line)
    path = save(plot_profile(prof), Path(out_dir) / f"{name}.png")
    click.echo(f"wrote {path}")


# --------------------------------------------------------------------------- configs

@main.group()
def configs():
    """The shipped configs: list them, or copy one out to edit (a config argument may also just name one)."""


@configs.command("list")
@_format_option
def configs_list(fmt):
    """Every shipped config: the name to pass, its assembly, design or sweep, and what it is."""
    from .inputs.shipped import configs_table

    _emit(configs_table(), fmt)


@configs.command("copy")
@click.argument("name")
@click.argument("dest", type=click.Path())
@click.option("--force", is_flag=True, help="Overwrite DEST (and the input files copied beside it).")
def configs_copy(name, dest, force):
    """Copy the shipped config NAME to DEST (a file, or a folder for NAME.yaml), comments and all."""
    from .inputs.shipped import copy_config

    for path in copy_config(name, dest, force=force):
        click.echo(f"wrote {path}")


# --------------------------------------------------------------------------- calibrate

@main.command()
@click.argument("config", type=click.Path(dir_okay=False))
@click.argument("record", type=click.Path(dir_okay=False))
@click.option("--out", "out_dir", type=click.Path(file_okay=False), required=True,
              help="Folder for calibration.json, fitted_catalog.yaml, calibrated.yaml and fit.png.")
@click.option("--kind", type=click.Choice(["shock", "vibration"]), default="shock", show_default=True,
              help="The kind of test (picks the stiffness set unless the config fixes stiffness:).")
def calibrate(config, record, out_dir, kind):
    """Fit stiffness scales and damping to a measured RECORD (t_s, x_g…, resp_x_g…)."""
    from .tools.calibrate import calibration_text, run_calibrate

    click.echo(calibration_text(run_calibrate(config, record, out_dir, kind=kind)))


if __name__ == "__main__":  # pragma: no cover
    main()
