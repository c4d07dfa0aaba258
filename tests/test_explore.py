"""``batsusp explore``: the page, opened from disk in a real headless Chromium (Selenium with the
system chromedriver), agrees with pandas on the same Parquet: the design count, the count under
each filter, the Pareto front, the brushed selection; clicking a point opens that design's card,
and the copied export command, run, writes a config that hashes back to that design."""

import os
import re
import shlex
import subprocess
import sys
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

from browser import BROWSER, DRIVER, button, checkbox, chromium, click_at, drag, model, open_page, screen_xy, text, wait

pytest.importorskip("bokeh")
DATA = Path(__file__).resolve().parent / "data"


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
    pytest.importorskip("selenium")
    drv = chromium()
    yield drv
    drv.quit()


def test_page_is_one_self_contained_file(page):
    html = page.path.read_text()
    assert page.path.name == "index.html" and page.path.parent.name == "_explore"
    assert not re.search(r"<script[^>]+src=", html), "every script must be inline"
    assert not re.search(r"<link[^>]+href=", html), "every style must be inline"
    assert "Bokeh" in html and page.size_bytes == page.path.stat().st_size


def test_page_counts_and_filters_equal_pandas(sweep, page, browser):
    df = read_results(sweep)
    open_page(browser, page.path)
    severe = [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "WARNING")]
    assert severe == [], severe
    assert int(text(browser, "bx-shown")) == df["design_id"].nunique() == page.n_designs
    ok_all = feasible_all_inputs(df)
    assert 0 < ok_all.sum() < len(ok_all), "the test sweep must have designs on both sides"
    box = checkbox(browser, "feasible under all inputs")
    box.click()
    assert wait(lambda: int(text(browser, "bx-shown")) == int(ok_all.sum())), text(browser, "bx-shown")
    box.click()
    assert wait(lambda: int(text(browser, "bx-shown")) == page.n_designs)
    for name, rows in df.groupby("input", sort=False):
        box = checkbox(browser, f"feasible under {name}")
        box.click()
        assert wait(lambda: int(text(browser, "bx-shown")) == int(rows["feasible"].sum())), name
        box.click()
    for col in [c for c in df.columns if c.startswith("margin_")]:
        least = df.groupby("design_id")[col].min()  # pandas skips NaN: the inputs the requirement applies to
        box = checkbox(browser, f"{col} ≥ 0 (least over the inputs)")
        box.click()
        assert wait(lambda: int(text(browser, "bx-shown")) == int((~(least < 0)).sum())), col
        box.click()
    robust = feasible_all_inputs(df, "feasible_robust")
    box = checkbox(browser, "feasible_robust under all inputs")
    box.click()
    assert wait(lambda: int(text(browser, "bx-shown")) == int(robust.sum()))
    box.click()
    assert [e for e in browser.get_log("browser") if e["level"] in ("SEVERE", "WARNING")] == []


def test_pareto_front_equals_brute_force(sweep, page, browser):
    df = read_results(sweep)
    open_page(browser, page.path)
    shock = df[df["input"] == "pulse"].set_index("design_id")
    ok = feasible_all_inputs(df)
    feas = shock[shock.index.map(ok)]
    obj = np.column_stack([feas["silicone_area_in2"].to_numpy(), peak_accel_g(feas).to_numpy().astype(np.float32)])
    want = set(feas.index[pareto_mask(obj)])
    got = model(browser, "pareto", "m.data.design_id")
    assert set(got) == want and len(want) > 0
    assert int(text(browser, "bx-front")) == len(want)


def test_brushing_an_axis_selects_in_every_view(sweep, page, browser):
    df = read_results(sweep)
    open_page(browser, page.path)
    names = model(browser, "pc_axes", "Array.from(m.data.name)")
    k = names.index("silicone_area_in2")
    area = df.drop_duplicates("design_id")["silicone_area_in2"]
    lo, hi = area.min(), area.max()
    assert lo < hi
    # a box over the lower 40 % of the area axis: the designs with the smallest area
    drag(browser, screen_xy(browser, "parallel", k - 0.3, 0.4), screen_xy(browser, "parallel", k + 0.3, -0.05))
    want = int((area <= lo + 0.4 * (hi - lo)).sum())
    assert wait(lambda: text(browser, "bx-selected") == str(want)), (text(browser, "bx-selected"), want, names)
    assert 0 < want < len(area)
    assert model(browser, "designs", "m.selected.indices.length") == model(browser, "table", "m.data.design_id.length") == want
    # one line of len(names) points per design, NaN between them: grey every design's (no filter
    # is on), blue the selected ones'
    assert model(browser, "pc_background", "m.data.x.length") == len(area) * (len(names) + 1)
    assert model(browser, "pc_foreground", "m.data.x.length") == want * (len(names) + 1)


def test_clicked_point_opens_its_card_and_the_copied_command_reproduces_it(sweep, page, browser, tmp_path):
    df = read_results(sweep)
    open_page(browser, page.path)
    shock = df[df["input"] == "pulse"].set_index("design_id")
    x, y = shock["silicone_area_in2"], peak_accel_g(shock)
    px = np.array([screen_xy(browser, "scatter", float(a), float(b)) for a, b in zip(x, y)])
    gap = np.sqrt(((px[:, None] - px[None]) ** 2).sum(-1)) + np.eye(len(px)) * 1e9
    alone = np.flatnonzero(gap.min(axis=1) > 12)  # a point no other point hides
    assert alone.size, "no isolated point to click"
    i = int(alone[0])
    want = shock.index[i]
    click_at(browser, px[i])
    assert wait(lambda: text(browser, "bx-card-id")) == want
    commands = text(browser, "bx-commands").split("\n")
    assert commands == [f"batsusp export-design {shlex.quote(str(sweep.resolve()))} {want} --out design.yaml",
                        "batsusp simulate design.yaml"]
    button(browser, "Copy the two commands").click()
    copied = browser.execute_async_script("navigator.clipboard.readText().then(arguments[0], (e) => arguments[0]('ERR ' + e));")
    assert copied.split("\n") == commands
    exe = Path(sys.executable).parent / "batsusp"
    subprocess.run([str(exe), *shlex.split(commands[0])[1:]], cwd=tmp_path, check=True, capture_output=True)
    cfg = yaml.safe_load((tmp_path / "design.yaml").read_text())
    assert design_id(design_params(design_from_config(parse_config(cfg)))) == want


def test_cli_writes_the_default_page_and_report_links_it(sweep, tmp_path):
    res = CliRunner().invoke(main, ["explore", str(sweep)])
    assert res.exit_code == 0, res.output
    assert (sweep / "_explore" / "index.html").is_file()
    assert "index.html" in res.output
    res = CliRunner().invoke(main, ["explore", str(sweep), "--out", str(tmp_path / "x.html")])
    assert res.exit_code == 0 and (tmp_path / "x.html").is_file()
    res = CliRunner().invoke(main, ["explore", str(tmp_path)])
    assert res.exit_code == 2 and res.output.startswith("Error: ") and len(res.output.strip().splitlines()) == 1


def test_report_links_the_page_when_it_exists(sweep, page):
    from batsusp.tools.report import write_report

    report = write_report(sweep, top=1).read_text()
    assert "](../_explore/index.html)" in report
    assert (report_dir := sweep / "_report").is_dir() and (report_dir / "../_explore/index.html").resolve() == page.path.resolve()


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
