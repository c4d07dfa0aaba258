"""``batsusp explore``: the page, opened from disk in a real headless Chromium (Selenium with the
system chromedriver), agrees with pandas on the same Parquet: the design count, the count under
each filter, the Pareto front, the brushed selection; clicking a point opens that design's card,
and the copied export command, run, writes a config that hashes back to that design."""

import os
import re
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from click.testing import CliRunner

from batsusp.cli import main
from batsusp.model.config import parse_config
from batsusp.model.design import design_from_config
from batsusp.model.space import design_id, design_params
from batsusp.sweep import pareto_mask, read_results, run_sweep
from batsusp.sweep.summary import feasible_all_inputs, peak_accel_g

pytest.importorskip("bokeh")
DATA = Path(__file__).resolve().parent / "data"
BROWSER, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("explore") / "res"
    run_sweep(DATA / "explore_small.yaml", out)
    return out


@pytest.fixture(scope="module")
def page(sweep):
    from batsusp.tools.explore import write_explore_page

    return write_explore_page(sweep)


@pytest.fixture(scope="module")
def browser():
    if not (BROWSER and DRIVER):
        if os.environ.get("BATSUSP_REQUIRE_BROWSER"):
            pytest.fail("chromium and chromedriver are required here (BATSUSP_REQUIRE_BROWSER is set)")
        pytest.skip("needs chromium and chromedriver (apt-get install chromium chromium-driver)")
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1400,1300"):
        opts.add_argument(a)
    opts.binary_location = BROWSER
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    drv = webdriver.Chrome(service=Service(DRIVER), options=opts)
    drv.execute_cdp_cmd("Browser.grantPermissions", {"permissions": ["clipboardReadWrite", "clipboardSanitizedWrite"]})
    yield drv
    drv.quit()


# JavaScript helpers: Bokeh renders each widget in a shadow root, so look through them all
_DEEP = """
const deep = (pred, root = document, out = []) => {
  for (const el of root.querySelectorAll('*')) { if (pred(el)) out.push(el); if (el.shadowRoot) deep(pred, el.shadowRoot, out); }
  return out;
};
"""


def _open(drv, path):
    drv.get(path.resolve().as_uri())
    for _ in range(300):
        if drv.execute_script("return !!(window.__bx && window.__bx.on)"):
            return
        time.sleep(0.1)
    raise AssertionError("the page's script did not start")


def _text(drv, element_id):
    return drv.execute_script(_DEEP + "const e = deep((el) => el.id === arguments[0]); return e.length ? e[0].textContent : null;",
                              element_id)


def _checkbox(drv, label):
    return drv.execute_script(_DEEP + """
const hits = deep((el) => el.tagName === 'LABEL' && el.textContent.trim() === arguments[0]);
return hits.length ? hits[0].querySelector('input') : null;""", label)


def _button(drv, label):
    return drv.execute_script(_DEEP + "return deep((el) => el.tagName === 'BUTTON' && el.textContent.trim().startsWith(arguments[0]))[0];",
                              label)


def _screen_xy(drv, model_name, x, y):
    """Viewport pixel of data point (x, y) in the named Bokeh figure."""
    return drv.execute_script("""
const plot = Bokeh.documents[0].get_model_by_name(arguments[0]);
let pv = null;
for (const root of Bokeh.index.roots) for (const v of root.owner.query((v) => v.model === plot)) pv = v;
const r = pv.canvas_view.el.getBoundingClientRect();
return [r.left + pv.frame.x_scale.compute(arguments[1]), r.top + pv.frame.y_scale.compute(arguments[2])];""",
                              model_name, x, y)


def _click_at(drv, xy):
    from selenium.webdriver.common.actions.action_builder import ActionBuilder

    act = ActionBuilder(drv)
    act.pointer_action.move_to_location(int(round(xy[0])), int(round(xy[1]))).click()
    act.perform()


def _drag(drv, a, b):
    from selenium.webdriver.common.actions.action_builder import ActionBuilder

    act = ActionBuilder(drv)
    act.pointer_action.move_to_location(int(a[0]), int(a[1])).pointer_down()
    for t in np.linspace(0.1, 1.0, 8):
        act.pointer_action.move_to_location(int(a[0] + t * (b[0] - a[0])), int(a[1] + t * (b[1] - a[1])))
    act.pointer_action.pointer_up()
    act.perform()


def _wait(fn, timeout=10.0):
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < timeout:
        v = fn()
        if v:
            return v
        time.sleep(0.05)
    return fn()


def _designs(out):
    """One row per design under the first input, with the per-input frame for the filters."""
    df = read_results(out)
    return df


def test_page_is_one_self_contained_file(page):
    html = page.path.read_text()
    assert page.path.name == "index.html" and page.path.parent.name == "_explore"
    assert not re.search(r"<script[^>]+src=", html), "every script must be inline"
    assert not re.search(r"<link[^>]+href=", html), "every style must be inline"
    assert "Bokeh" in html and page.size_bytes == page.path.stat().st_size


def test_page_counts_and_filters_equal_pandas(sweep, page, browser):
    df = read_results(sweep)
    _open(browser, page.path)
    severe = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "WARNING")]
    assert severe == [], severe
    assert int(_text(browser, "bx-shown")) == df["design_id"].nunique() == page.n_designs
    ok_all = feasible_all_inputs(df)
    assert 0 < ok_all.sum() < len(ok_all), "the test sweep must have designs on both sides"
    box = _checkbox(browser, "feasible under all inputs")
    box.click()
    assert _wait(lambda: int(_text(browser, "bx-shown")) == int(ok_all.sum())), _text(browser, "bx-shown")
    box.click()
    assert _wait(lambda: int(_text(browser, "bx-shown")) == page.n_designs)
    for name, rows in df.groupby("input", sort=False):
        box = _checkbox(browser, f"feasible under {name}")
        box.click()
        assert _wait(lambda: int(_text(browser, "bx-shown")) == int(rows["feasible"].sum())), name
        box.click()
    for col in [c for c in df.columns if c.startswith("margin_")]:
        least = df.groupby("design_id")[col].min()  # pandas skips NaN: the inputs the requirement applies to
        box = _checkbox(browser, f"{col} ≥ 0 (least over the inputs)")
        box.click()
        assert _wait(lambda: int(_text(browser, "bx-shown")) == int((~(least < 0)).sum())), col
        box.click()
    robust = feasible_all_inputs(df, "feasible_robust")
    box = _checkbox(browser, "feasible_robust under all inputs")
    box.click()
    assert _wait(lambda: int(_text(browser, "bx-shown")) == int(robust.sum()))
    box.click()
    assert browser.get_log("browser") == [] or all(e["level"] == "INFO" for e in browser.get_log("browser"))


def test_pareto_front_equals_brute_force(sweep, page, browser):
    df = read_results(sweep)
    _open(browser, page.path)
    shock = df[df["input"] == "pulse"].set_index("design_id")
    ok = feasible_all_inputs(df)
    feas = shock[shock.index.map(ok)]
    obj = np.column_stack([feas["silicone_area_in2"].to_numpy(), peak_accel_g(feas).to_numpy().astype(np.float32)])
    want = set(feas.index[pareto_mask(obj)])
    got = browser.execute_script("return Bokeh.documents[0].get_model_by_name('pareto').data.design_id")
    assert set(got) == want and len(want) > 0
    assert int(_text(browser, "bx-front")) == len(want)


def test_brushing_an_axis_selects_in_every_view(sweep, page, browser):
    df = read_results(sweep)
    _open(browser, page.path)
    axes = browser.execute_script("return Bokeh.documents[0].get_model_by_name('parallel').renderers.length")
    assert axes > 0
    names = page_axes = browser.execute_script("""
const r = Bokeh.documents[0].get_model_by_name('parallel').renderers;
for (const x of r) if (x.data_source.data.name) return Array.from(x.data_source.data.name);""")
    k = page_axes.index("silicone_area_in2")
    area = df.drop_duplicates("design_id")["silicone_area_in2"]
    lo, hi = area.min(), area.max()
    assert lo < hi
    # a box over the lower 40 % of the area axis: the designs with the smallest area
    _drag(browser, _screen_xy(browser, "parallel", k - 0.3, 0.4), _screen_xy(browser, "parallel", k + 0.3, -0.05))
    want = int((area <= lo + 0.4 * (hi - lo)).sum())
    assert _wait(lambda: _text(browser, "bx-selected") == str(want)), (_text(browser, "bx-selected"), want, names)
    sel = browser.execute_script("return Bokeh.documents[0].get_model_by_name('designs').selected.indices.length")
    rows = browser.execute_script("return Bokeh.documents[0].get_model_by_name('table').data.design_id.length")
    assert sel == rows == want


def test_clicked_point_opens_its_card_and_the_copied_command_reproduces_it(sweep, page, browser, tmp_path):
    df = read_results(sweep)
    _open(browser, page.path)
    shock = df[df["input"] == "pulse"].set_index("design_id")
    x, y = shock["silicone_area_in2"], peak_accel_g(shock)
    px = np.array([_screen_xy(browser, "scatter", float(a), float(b)) for a, b in zip(x, y)])
    gap = np.sqrt(((px[:, None] - px[None]) ** 2).sum(-1)) + np.eye(len(px)) * 1e9
    alone = np.flatnonzero(gap.min(axis=1) > 12)  # a point no other point hides
    assert alone.size, "no isolated point to click"
    i = int(alone[0])
    want = shock.index[i]
    _click_at(browser, px[i])
    assert _wait(lambda: _text(browser, "bx-card-id")) == want
    commands = _text(browser, "bx-commands").split("\n")
    assert commands == [f"batsusp export-design {shlex.quote(str(sweep.resolve()))} {want} --out design.yaml",
                        "batsusp simulate design.yaml"]
    _button(browser, "Copy the two commands").click()
    copied = browser.execute_async_script("navigator.clipboard.readText().then(arguments[0], (e) => arguments[0]('ERR ' + e));")
    assert copied.split("\n") == commands
    exe = Path(sys.executable).parent / "batsusp"
    subprocess.run([str(exe), *shlex.split(commands[0])[1:]], cwd=tmp_path, check=True, capture_output=True)
    cfg = yaml.safe_load((tmp_path / "design.yaml").read_text())
    assert design_id(design_params(design_from_config(parse_config(cfg)))) == want
    card = _text(browser, "bx-card-id")
    assert card == want


def test_cli_writes_the_default_page_and_report_links_it(sweep, tmp_path):
    res = CliRunner().invoke(main, ["explore", str(sweep)])
    assert res.exit_code == 0, res.output
    assert (sweep / "_explore" / "index.html").is_file()
    assert "index.html" in res.output
    res = CliRunner().invoke(main, ["explore", str(sweep), "--out", str(tmp_path / "x.html")])
    assert res.exit_code == 0 and (tmp_path / "x.html").is_file()
    res = CliRunner().invoke(main, ["explore", str(tmp_path)])
    assert res.exit_code == 2 and res.output.startswith("Error: ") and len(res.output.strip().splitlines()) == 1


def test_missing_bokeh_is_one_line_naming_the_extra(sweep):
    code = ("import sys; sys.modules['bokeh'] = None\n"
            "from batsusp.cli import main\n"
            f"main(['explore', {str(sweep)!r}])")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "batsusp[explore]" in lines[0] and lines[0].startswith("Error: "), res.stderr


def test_segments_round_trip():
    from batsusp.tools.explore import _decode, _segments

    texts = ["a; b", "", "b; c; a", "c"]
    seg = _segments(texts)
    assert [_decode(seg, i) for i in range(len(texts))] == texts
    assert seg["vocab"] == ["a", "b", "c"]


def test_one_row_per_design_equals_the_rows(sweep):
    from batsusp.tools.explore import explore_data

    df = read_results(sweep)
    data = explore_data(df)
    ids = data["design_id"]
    assert len(ids) == df["design_id"].nunique()
    rows = df.set_index(["design_id", "input"])
    for name in data["inputs"]:
        got = data["columns"][f"{name}: peak_accel_g"]
        want = peak_accel_g(rows.xs(name, level="input").reindex(ids)).to_numpy()
        np.testing.assert_allclose(got, want.astype(np.float32))
        assert (data["ok"][name] == rows.xs(name, level="input").reindex(ids)["feasible"].to_numpy()).all()
    assert (data["ok_all"] == feasible_all_inputs(df).reindex(ids).to_numpy()).all()
    area = df.drop_duplicates("design_id").set_index("design_id")["silicone_area_in2"].reindex(ids)
    np.testing.assert_array_equal(data["columns"]["silicone_area_in2"], area.to_numpy(dtype=np.float32))
    assert pd.Series(data["labels"]).str.len().min() > 0
