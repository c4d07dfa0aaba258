"""A real headless Chromium (Debian's ``chromium`` and ``chromium-driver``) driven by Selenium, and
the few gestures the explore page's tests, its benchmark and its screenshot need: open the page
and wait for its script, read a text by element id, find a checkbox or button by its label,
click or drag at a data point of a named Bokeh figure. Bokeh renders every widget inside a
shadow root, so lookups walk them all."""

from __future__ import annotations

import shutil
import time

BROWSER, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")

_DEEP = """
const deep = (pred, root = document, out = []) => {
  for (const el of root.querySelectorAll('*')) { if (pred(el)) out.push(el); if (el.shadowRoot) deep(pred, el.shadowRoot, out); }
  return out;
};
"""


def chromium(width: int = 1400, height: int = 1300):
    """A headless Chromium that keeps the page's console log and may use the clipboard."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    opts = webdriver.ChromeOptions()
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", f"--window-size={width},{height}"):
        opts.add_argument(a)
    opts.binary_location = BROWSER
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    drv = webdriver.Chrome(service=Service(DRIVER), options=opts)
    drv.execute_cdp_cmd("Browser.grantPermissions", {"permissions": ["clipboardReadWrite", "clipboardSanitizedWrite"]})
    drv.set_script_timeout(120)
    return drv


def open_page(drv, path, timeout_s: float = 120.0) -> float:
    """Open the HTML file ``path``; returns the seconds until the page's script is ready."""
    t0 = time.perf_counter()
    drv.get(path.resolve().as_uri())
    while time.perf_counter() - t0 < timeout_s:
        if drv.execute_script("return !!(window.__bx && window.__bx.on)"):
            return time.perf_counter() - t0
        time.sleep(0.05)
    raise AssertionError("the page's script did not start")


def text(drv, element_id):
    return drv.execute_script(_DEEP + "const e = deep((el) => el.id === arguments[0]); return e.length ? e[0].textContent : null;",
                              element_id)


def checkbox(drv, label):
    return drv.execute_script(_DEEP + """
const hits = deep((el) => el.tagName === 'LABEL' && el.textContent.trim() === arguments[0]);
return hits.length ? hits[0].querySelector('input') : null;""", label)


def button(drv, label):
    return drv.execute_script(_DEEP + "return deep((el) => el.tagName === 'BUTTON' && el.textContent.trim().startsWith(arguments[0]))[0];",
                              label)


def model(drv, name, expr):
    """``expr`` evaluated with ``m`` the page's Bokeh model of that name, e.g. ``m.data.design_id``."""
    return drv.execute_script(f"const m = Bokeh.documents[0].get_model_by_name(arguments[0]); return {expr};", name)


def screen_xy(drv, figure, x, y):
    """Viewport pixel of data point (x, y) in the named Bokeh figure."""
    return drv.execute_script("""
const plot = Bokeh.documents[0].get_model_by_name(arguments[0]);
let pv = null;
for (const root of Bokeh.index.roots) for (const v of root.owner.query((v) => v.model === plot)) pv = v;
const r = pv.canvas_view.el.getBoundingClientRect();
return [r.left + pv.frame.x_scale.compute(arguments[1]), r.top + pv.frame.y_scale.compute(arguments[2])];""",
                              figure, x, y)


def click_at(drv, xy):
    from selenium.webdriver.common.actions.action_builder import ActionBuilder

    act = ActionBuilder(drv)
    act.pointer_action.move_to_location(int(round(xy[0])), int(round(xy[1]))).click()
    act.perform()


def drag(drv, a, b, steps: int = 8):
    from selenium.webdriver.common.actions.action_builder import ActionBuilder

    act = ActionBuilder(drv)
    act.pointer_action.move_to_location(int(a[0]), int(a[1])).pointer_down()
    for k in range(1, steps + 1):
        t = k / steps
        act.pointer_action.move_to_location(int(a[0] + t * (b[0] - a[0])), int(a[1] + t * (b[1] - a[1])))
    act.pointer_action.pointer_up()
    act.perform()


def wait(fn, timeout_s: float = 10.0):
    """``fn()`` once it is truthy (or its last value after the timeout)."""
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < timeout_s:
        v = fn()
        if v:
            return v
        time.sleep(0.05)
    return fn()
