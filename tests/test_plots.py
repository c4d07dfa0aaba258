"""Every figure function runs headless, writes a PNG, and reads on its own: the expected axes,
each legend entry naming an artist drawn and visible on the axes, and axis limits that stay
within the range of what is drawn (no decades of empty space)."""

import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import Collection
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle

from batsusp.analysis import plots, signals as analysis
from batsusp.analysis.simulation import simulate
from batsusp.inputs.records import TrayInput, load_input

from conftest import make_design

# --------------------------------------------------------------------------- generic checks


def _data_axes(fig):
    return [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]


def _extent(artist, ax):
    """(x values, y values) of an artist in data coordinates; an empty array for a coordinate the
    artist does not draw in data units (axhline's x, a contact band's y)."""
    empty = np.array([])
    if isinstance(artist, Line2D):
        xy = np.asarray(artist.get_xydata(), float).reshape(-1, 2)
        tx, ty = artist.get_transform().contains_branch_seperately(ax.transData)
    elif isinstance(artist, Rectangle):
        b = artist.get_bbox()
        xy = np.array([[b.x0, b.y0], [b.x1, b.y1]])
        tx = ty = True
    elif isinstance(artist, Collection):
        offsets = np.asarray(artist.get_offsets(), float).reshape(-1, 2)
        if len(offsets) and artist.get_offset_transform().contains_branch(ax.transData):
            xy, (tx, ty) = offsets, (True, True)
        else:
            paths = artist.get_paths()
            xy = np.vstack([p.vertices for p in paths]) if paths else np.empty((0, 2))
            tx, ty = artist.get_transform().contains_branch_seperately(ax.transData)
    else:
        return empty, empty
    return (xy[:, 0] if tx else empty), (xy[:, 1] if ty else empty)


def _drawn(ax):
    return [a for a in [*ax.lines, *ax.collections, *ax.patches] if a.get_visible()]


def _scaled(v, log):
    v = np.asarray(v, float)
    v = v[np.isfinite(v)]
    return np.log10(v[v > 0]) if log else v


def assert_limits_inside_data(fig, pad=0.12):
    """Each data axes' limits lie within the range of its drawn data, widened by ``pad`` of the
    span (in the axis' own scale, log or linear; 5 % of the value for a one-valued axis)."""
    for ax in _data_axes(fig):
        for which, k, lim, log in (("x", 0, ax.get_xlim(), ax.get_xscale() == "log"),
                                   ("y", 1, ax.get_ylim(), ax.get_yscale() == "log")):
            vals = np.concatenate([_scaled(_extent(a, ax)[k], log) for a in _drawn(ax)] or [np.array([])])
            if vals.size == 0:
                continue
            lo, hi = sorted(_scaled(lim, log))
            span = vals.max() - vals.min()
            margin = pad * span if span > 0 else 0.05 * max(abs(vals.max()), 1e-9)
            assert lo >= vals.min() - margin - 1e-12 and hi <= vals.max() + margin + 1e-12, (
                fig.texts[0].get_text() if fig.texts else "", ax.get_title(), which, (lo, hi), (vals.min(), vals.max()))


def _in_view(artist, ax):
    xs, ys = _extent(artist, ax)
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    okx = np.ones(max(len(xs), len(ys)), bool) if len(xs) == 0 else (xs >= x0) & (xs <= x1)
    oky = np.ones(len(okx), bool) if len(ys) == 0 else (ys >= y0) & (ys <= y1)
    return bool((okx & oky).any()) if len(okx) == len(oky) else bool(okx.any() and oky.any())


def legend_entries(fig):
    """Texts of every legend of the figure (axes legends and figure legends)."""
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None] + list(fig.legends)
    return [[t.get_text() for t in leg.get_texts()] for leg in legends]


def assert_legends_match_artists(fig):
    """Each legend entry is unique in its legend and names an artist drawn, visible and inside
    the view of one of the figure's axes."""
    for texts in legend_entries(fig):
        assert len(texts) == len(set(texts)), texts
        for text in texts:
            assert text and not text.startswith("_"), texts
            hits = [(a, ax) for ax in _data_axes(fig) for a in _drawn(ax) if a.get_label() == text]
            hits += [(p, ax) for ax in _data_axes(fig) for c in ax.containers if c.get_label() == text
                     for p in c if p.get_visible()]  # bars: the label is on their container
            assert hits, f"legend entry {text!r} names no drawn artist"
            assert any(_in_view(a, ax) for a, ax in hits), f"legend entry {text!r}: its artist is outside the view"


def check_figure(fig, n_axes=None):
    if n_axes is not None:
        assert len(_data_axes(fig)) == n_axes
    assert_legends_match_artists(fig)
    assert_limits_inside_data(fig)


def _all_text(fig):
    return " ".join([t.get_text() for t in fig.texts] + [ax.get_title() for ax in fig.axes]
                    + [t.get_text() for ax in fig.axes for t in ax.texts] + sum(legend_entries(fig), []))


# --------------------------------------------------------------------------- fixtures


def _short(name, n):
    inp = load_input(name)
    return TrayInput(name, inp.accel_m_s2[:n], inp.sample_rate_hz, inp.kind)


@pytest.fixture(scope="module")
def shock_result():
    return simulate(make_design(), _short("severe_shock", 1200))


@pytest.fixture(scope="module")
def vibration_result():
    return simulate(make_design(), _short("vibration", 8000))


EXPECTED_AXES = {"01_tray_accel": 3, "02_states": 4, "03_battery_accel": 3, "04_corners_x": 1, "05_corners_y": 1,
                 "06_corners_z": 1, "07_isolator": 3, "08_fft_x": 3, "09_fft_y": 3, "10_fft_z": 3, "11_srs": 3}


def test_simulation_figures(shock_result, tmp_path):
    figs = plots.simulation_figures(shock_result)
    assert {k: len(_data_axes(f)) for k, f in figs.items()} == EXPECTED_AXES
    for name, fig in figs.items():
        check_figure(fig)
        assert shock_result.design.name in fig.texts[0].get_text()
        assert plots.save(fig, tmp_path / f"{name}.png").stat().st_size > 5000


# --------------------------------------------------------------------------- per figure


def test_isolator_figure_names_the_isolator_and_why(shock_result):
    frac = plots.isolator_travel_fractions(shock_result)
    worst = int(np.argmax(frac.max(axis=1)))
    fig = plots.plot_isolator_deflections(shock_result)
    check_figure(fig, 3)
    title = fig.texts[0].get_text()
    label = shock_result.iso_labels()[worst]
    assert f"Isolator {label} deflections" in title
    assert f"worst of {len(frac)}: largest fraction of rated travel, {100 * frac[worst].max():.0f} %" in title
    texts = legend_entries(fig)
    assert any(t.startswith("rated shear travel ±") for t in texts[0])
    assert any(t.startswith("rated compression +") for t in texts[2]) and any(t.startswith("rated tension −") for t in texts[2])
    assert any("stop contact" in t for t in sum(texts, [])), "the severe shock engages a stop"
    chosen = plots.plot_isolator_deflections(shock_result, index=0)
    assert "chosen" in chosen.texts[0].get_text()


def test_states_use_one_unit_system(shock_result):
    fig = plots.plot_states(shock_result)
    check_figure(fig, 4)
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert labels == ["displacement [in]", "velocity [in/s]", "angle [deg]", "angular rate [deg/s]"]
    v = fig.axes[1].lines[2].get_ydata()
    assert np.allclose(v, shock_result.states[:, 8] / 0.0254)


def test_corner_legend_lists_distinct_curves_and_marks_crossings(tmp_path):
    res = simulate(make_design(clearance_in={"x": 3.25, "y": 0.75, "top": 0.2, "bottom": 0.2}),
                   _short("severe_shock", 1200))
    fig = plots.plot_corner_deflections(res, 2)
    check_figure(fig, 1)
    (texts,) = legend_entries(fig)
    corner_entries = [t for t in texts if t.startswith("corner")]
    d = res.corner_defl_m[:, :, 2] / 0.0254
    groups = plots.distinct_curves(d)
    assert len(corner_entries) == len(groups) <= 8
    assert sorted(int(n) for t in corner_entries for n in t.split(" ", 1)[1].split(", ")) == list(range(1, 9))
    assert "bottom wall (clearance +0.20 in)" in texts and "top wall (clearance -0.20 in)" in texts
    crossing = [t for t in texts if t.startswith("wall crossing")]
    assert crossing and (np.abs(d) > 0.2).any()
    x_fig = plots.plot_corner_deflections(res, 0)
    check_figure(x_fig)
    assert "no wall crossing; closest approach" in _all_text(x_fig)


def test_distinct_curves_groups_only_what_coincides():
    t = np.linspace(0, 1, 200)
    base = np.sin(6 * t)
    curves = np.column_stack([base, base + 1e-4, -base, base * 0.5])
    assert plots.distinct_curves(curves) == [[0, 1], [2], [3]]


def test_psd_figure_spans_the_input_band_and_prints_the_35_hz_isolation(vibration_result, tmp_path):
    figs = plots.simulation_figures(vibration_result)
    assert "11_psd" in figs and "11_srs" not in figs
    fig = figs["11_psd"]
    check_figure(fig, 3)
    res = vibration_result
    f, p_in = analysis.psd(res.input.accel_g, res.input.sample_rate_hz)
    _, p_out = analysis.psd(res.accel_body_m_s2 / 9.81, res.input.sample_rate_hz)
    iso = analysis.isolation_at(35.0, res.input.accel_g, res.accel_body_m_s2 / 9.81, res.input.sample_rate_hz)
    lo, hi = plots.input_band(f, p_in)
    assert hi < 0.5 * f[-1], "the shipped vibration input stops well below Nyquist"
    for a, ax in enumerate(fig.axes):
        assert ax.get_xlim() == pytest.approx((lo, hi))
        y0, y1 = ax.get_ylim()
        assert np.log10(y1 / y0) <= 9.0
        assert any(np.allclose(line.get_xdata(), 35.0) for line in ax.get_lines())
        assert f"response/input at 35 Hz: {iso.db[a]:+.1f} dB" in ax.get_title()
    assert plots.save(fig, tmp_path / "psd.png").stat().st_size > 5000


def test_input_band_stops_where_the_input_does():
    f = np.linspace(0, 1000, 2001)
    p = np.where((f >= 5) & (f <= 300), 1e-3, 1e-14)[:, None] * np.ones(3)
    assert plots.input_band(f, p) == (5.0, 300.0)


def _overlay(n=5):
    f = analysis.srs_freqs(1.0, 200.0, 12)
    rng = np.random.default_rng(2)
    curves = {f"#{i + 1}": np.abs(rng.normal(5, 1, (len(f), 3))) for i in range(n)}
    labels = {f"#{i + 1}": f"M6-140-10×10; x: HT-1250 {i + 1}×0.125 in, 12 in²/pt at 5,10,15, engage 50 %; "
                          f"top: HT-1260 3×0.125 in, 20 in²/pt at 1,5,6,10,21,25,26,30, engage 50 %"
              for i in range(n)}
    return f, curves, labels


def test_srs_overlay_keys_designs_and_keeps_the_legend_off_the_panels():
    f, curves, labels = _overlay()
    srs_in = np.full((len(f), 3), 8.0)
    fig = plots.plot_srs(f, srs_in, curves, "overlay", key_table=labels)
    check_figure(fig, 3)
    assert not [ax.get_legend() for ax in fig.axes if ax.get_legend()], "no legend inside a panel"
    (texts,) = legend_entries(fig)
    assert texts[0] == "input"
    for key, full in labels.items():
        entry = next(t for t in texts if t.startswith(key + " "))
        assert " ".join(entry.split()) == f"{key} {full}", "the whole label, wrapped, not cut"
        assert all(not line.strip().startswith("%") for line in entry.split("\n")), "wrapped between groups"
    fig.canvas.draw()
    leg = fig.legends[0].get_window_extent()
    for ax in fig.axes:
        assert not leg.overlaps(ax.get_window_extent()), "the legend hides no panel"


def test_psd_overlay_prints_each_designs_isolation():
    f = np.linspace(0, 1000, 2001)
    p_in = np.where((f >= 5) & (f <= 300), 1e-3, 1e-14)[:, None] * np.ones(3)
    curves = {"#1": p_in * 0.1, "#2": p_in * 0.01}
    fig = plots.plot_psd(f, p_in, curves, "overlay", key_table={"#1": "design one", "#2": "design two"})
    check_figure(fig, 3)
    title = " ".join(fig.axes[0].get_title().split())
    assert "response/input at 35 Hz [dB]: #1 -10.0, #2 -20.0" in title


def test_modes_chart_has_reference_lines_and_an_outside_legend(tmp_path):
    m = {"A": analysis.modes(make_design("single_F.yaml")), "B": analysis.modes(make_design())}
    fig = plots.plot_modes(m)
    check_figure(fig, 1)
    ax = fig.axes[0]
    assert len(ax.patches) == 12
    levels = sorted(line.get_ydata()[0] for line in ax.get_lines())
    assert levels == pytest.approx([35 / np.sqrt(2), 35.0])
    texts = legend_entries(fig)[0]
    assert any(t.startswith("35 Hz") for t in texts) and any(t.startswith("35/√2 = 24.7 Hz") for t in texts)
    fig.canvas.draw()
    assert not ax.get_legend().get_window_extent().overlaps(ax.get_window_extent())
    assert plots.save(fig, tmp_path / "m.png").stat().st_size > 5000


def _pareto_table(typical, severe, area, front):
    n = len(typical)
    return pd.DataFrame({"design_id": [f"d{i}" for i in range(n)], "typical_peak_g": typical,
                         "severe_peak_g": severe, "silicone_area_in2": area, "feasible_all": True, "pareto": front})


def test_pareto_shows_ties_and_handles_a_one_valued_axis():
    """8 front designs, several at one spot, and every typical peak equal (as --exhaustive gives)."""
    typical = np.full(12, 2.1117)
    severe = np.array([44.30, 44.30, 44.31, 44.30, 44.30, 44.31, 44.30, 44.30, 49.4, 49.5, 49.45, 49.5])
    area = np.array([180, 204, 216, 228, 240, 252, 264, 276, 216, 240, 252, 288], float)
    t = _pareto_table(typical, severe, area, [True] * 8 + [False] * 4)
    fig = plots.plot_pareto(t, "d0")
    check_figure(fig)
    ax = fig.axes[0]
    notes = [a.get_text() for a in ax.texts]
    assert "×8, 8 on front" in notes and "×4" in notes
    assert any("Pareto front (8 designs" in x for x in legend_entries(fig)[0])
    assert list(ax.get_xticks()) == pytest.approx([2.1117])
    assert "one value" in ax.get_xlabel()
    x0, x1 = ax.get_xlim()
    assert x0 > 2.0 and x1 < 2.2


def test_pareto_spread_designs_get_a_marker_each():
    rng = np.random.default_rng(1)
    t = _pareto_table(rng.uniform(1, 3, 30), rng.uniform(40, 50, 30), rng.uniform(100, 300, 30), [False] * 30)
    t.loc[:2, "pareto"] = True
    fig = plots.plot_pareto(t)
    check_figure(fig)
    assert len(fig.axes) == 2  # the axes and its colour bar
