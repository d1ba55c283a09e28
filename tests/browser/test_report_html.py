"""report.html in a real browser: headless Chromium (Debian's chromium and
chromium-driver) driven by Selenium, on the page a fresh `reproduce` wrote.

    cargo run --release -- reproduce --out target/reproduce
    cargo run --release -- simulate scenarios/ftdo-ismc.toml --out target/simulate
    python3 -m pytest -q tests/browser

ASV_REPORT_DIR and ASV_SIMULATE_DIR name other output directories. Each check is a function
that raises on a broken page; `test_each_check_fails_on_a_page_broken_for_it`
breaks a copy of the page in the one way each check is there for (the chart
script removed, a claims row removed, an outside request or a console error
planted, the zoom or the log switch disabled) and asserts that check fails.
The screenshot a reviewer can open is written to target/browser/report.png.
"""

import json
import os
import pathlib
import re
import shutil

import pytest

selenium = pytest.importorskip("selenium")
from selenium import webdriver  # noqa: E402
from selenium.webdriver.common.action_chains import ActionChains  # noqa: E402
from selenium.webdriver.common.actions.wheel_input import ScrollOrigin  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = pathlib.Path(os.environ.get("ASV_REPORT_DIR", ROOT / "target" / "reproduce"))
SIMULATE_OUT = pathlib.Path(os.environ.get("ASV_SIMULATE_DIR", ROOT / "target" / "simulate"))
SHOTS = ROOT / "target" / "browser"
ZOOM_CHART = "chart-ismc-case2-surface"
LOG_CHART = "chart-ismc-case1-errors"


def browser():
    options = webdriver.ChromeOptions()
    for arg in ["--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1366,900",
                "--disable-dev-shm-usage"]:
        options.add_argument(arg)
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium:
        options.binary_location = chromium
    options.set_capability("goog:loggingPrefs", {"browser": "ALL", "performance": "ALL"})
    driver_path = shutil.which("chromedriver") or "/usr/bin/chromedriver"
    service = webdriver.ChromeService(executable_path=driver_path)
    return webdriver.Chrome(options=options, service=service)


@pytest.fixture(scope="module")
def driver():
    d = browser()
    yield d
    d.quit()


def written(out, command):
    path = out / "report.html"
    if not path.exists():
        pytest.fail(f"{path} does not exist: run `cargo run --release -- {command} --out {out}` first")
    return path


@pytest.fixture(scope="module")
def page():
    return written(OUT, "reproduce")


@pytest.fixture(scope="module")
def summary():
    return json.loads((OUT / "summary.json").read_text())


def load(driver, path):
    driver.get_log("performance")  # drop what earlier pages logged
    driver.get_log("browser")
    driver.get(path.as_uri())
    driver.find_element(By.ID, "provenance")


# ---- the checks: each raises AssertionError on a broken page ----

def check_no_console_error(driver):
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, f"console errors: {errors}"


def check_no_network_request(driver, path):
    own = path.as_uri()
    urls = []
    for entry in driver.get_log("performance"):
        msg = json.loads(entry["message"])["message"]
        if msg["method"] == "Network.requestWillBeSent":
            urls.append(msg["params"]["request"]["url"])
    outside = [u for u in urls if u != own and not u.startswith("data:")]
    assert not outside, f"requests beyond the page itself: {outside}"


def check_claims_table(driver, summary):
    rows = driver.find_elements(By.CSS_SELECTOR, "#claims-table tbody tr.claim")
    got = [(r.get_attribute("data-claim"), r.get_attribute("data-verdict")) for r in rows]
    want = [(c["id"], c["verdict"]) for c in summary["claims"]]
    assert got == want, f"claims table {got} against summary.json {want}"
    for r in rows:
        badge = r.find_element(By.CSS_SELECTOR, ".verdict").text
        assert badge == r.get_attribute("data-verdict"), badge


def drawn_area(driver, element):
    box = driver.execute_script(
        "const b = arguments[0].getBoundingClientRect(); return [b.width, b.height];", element)
    return box[0] * box[1]


def check_figures_drawn(driver, expected):
    figures = driver.find_elements(By.CSS_SELECTOR, "figure.paper-figure")
    numbers = sorted(int(f.get_attribute("id").split("-")[1]) for f in figures)
    assert numbers == expected, f"figures on the page {numbers}, expected {expected}"
    for f in figures:
        svg = f.find_element(By.TAG_NAME, "svg")
        marks = driver.execute_script(
            "return arguments[0].querySelectorAll('path, polyline, line, circle, rect').length;", svg)
        assert drawn_area(driver, svg) > 10_000 and marks > 10, f"{f.get_attribute('id')} is empty"


def check_charts_drawn(driver, summary):
    charts = driver.find_elements(By.CSS_SELECTOR, "svg.trace-chart")
    # Three charts a run, four with an observer.
    want = sum(4 if r.get("observer") else 3 for r in summary["runs"].values())
    assert len(charts) == want, f"{len(charts)} trace charts, expected {want}"
    for c in charts:
        lines = c.find_elements(By.CSS_SELECTOR, "polyline.series")
        longest = max((len(line.get_attribute("points").split()) for line in lines), default=0)
        assert drawn_area(driver, c) > 10_000 and longest > 50 and int(c.get_attribute("data-points")) > 50, \
            f"{c.get_attribute('aria-label')} has nothing drawn"


def chart_state(driver, chart_id):
    svg = driver.find_element(By.CSS_SELECTOR, f"#{chart_id} svg")
    line = svg.find_element(By.CSS_SELECTOR, "polyline.series")
    return svg, (float(svg.get_attribute("data-t0")), float(svg.get_attribute("data-t1")),
                 int(svg.get_attribute("data-points")), line.get_attribute("points"))


def check_zoom_and_pan(driver, chart_id=ZOOM_CHART):
    svg, (t0, t1, n, pts) = chart_state(driver, chart_id)
    driver.execute_script("arguments[0].scrollIntoView({block: 'center'});", svg)
    for _ in range(6):
        ActionChains(driver).scroll_from_origin(ScrollOrigin.from_element(svg, -200, 0), 0, -120).perform()
    _, (z0, z1, zn, zpts) = chart_state(driver, chart_id)
    assert z1 - z0 < 0.5 * (t1 - t0), f"the wheel did not zoom: [{t0}, {t1}] -> [{z0}, {z1}]"
    assert zn < n and zpts != pts, f"zoomed, yet the same points are drawn ({n} -> {zn})"
    ActionChains(driver).move_to_element(svg).click_and_hold().move_by_offset(150, 0).release().perform()
    _, (p0, p1, _, ppts) = chart_state(driver, chart_id)
    assert p0 < z0 and abs((p1 - p0) - (z1 - z0)) < 1e-6 * (t1 - t0) + 1e-9 and ppts != zpts, \
        f"dragging did not pan: [{z0}, {z1}] -> [{p0}, {p1}]"
    driver.find_element(By.CSS_SELECTOR, f"#{chart_id} .chart-controls button").click()
    _, (r0, r1, rn, _) = chart_state(driver, chart_id)
    assert (r0, r1, rn) == (t0, t1, n), "reset zoom did not restore the whole run"


def check_log_switch(driver, chart_id=LOG_CHART):
    svg = driver.find_element(By.CSS_SELECTOR, f"#{chart_id} svg")
    before = [t.text for t in svg.find_elements(By.CSS_SELECTOR, ".y-tick")]
    box = driver.find_element(By.CSS_SELECTOR, f"#{chart_id} .log-switch")
    driver.execute_script("arguments[0].scrollIntoView({block: 'center'});", box)
    box.click()
    svg = driver.find_element(By.CSS_SELECTOR, f"#{chart_id} svg")
    after = [t.text for t in svg.find_elements(By.CSS_SELECTOR, ".y-tick")]
    assert svg.get_attribute("data-scale") == "log", "the switch did not set the log scale"
    assert after != before and len(after) >= 2 and all(re.fullmatch(r"1e-?\d+", t) for t in after), \
        f"the value axis did not become logarithmic: {before} -> {after}"
    box.click()


def check_print_layout(driver):
    """Under the print media each figure ends its page and keeps together,
    and the controls and navigation are hidden. (That a figure fits in its
    page is styled, `max-height: 92vh`, not measured here: the window is not
    a page.)"""
    driver.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": "print"})
    try:
        layout = driver.execute_script("""
            return [...document.querySelectorAll('figure.paper-figure')].map(f => [
                getComputedStyle(f).breakAfter, getComputedStyle(f).breakInside]);""")
        controls = driver.execute_script(
            "return [...document.querySelectorAll('.chart-controls, nav')]"
            ".every(e => getComputedStyle(e).display === 'none');")
    finally:
        driver.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": ""})
    assert layout and all(a == "page" and i == "avoid" for a, i in layout), \
        f"figures do not end their page: {layout}"
    assert controls, "the chart controls and the navigation are printed"


# ---- the tests ----

def test_the_page_works_offline_and_shows_the_claims_figures_and_traces(driver, page, summary):
    load(driver, page)
    check_claims_table(driver, summary)
    check_figures_drawn(driver, list(range(1, 19)))
    check_charts_drawn(driver, summary)
    check_zoom_and_pan(driver)
    check_log_switch(driver)
    check_print_layout(driver)
    check_no_console_error(driver)
    check_no_network_request(driver, page)
    SHOTS.mkdir(parents=True, exist_ok=True)
    driver.execute_script("window.scrollTo(0, 0);")
    assert driver.save_screenshot(str(SHOTS / "report.png"))
    size = page.stat().st_size
    print(f"report.html: {size / 1e6:.2f} MB; screenshot {SHOTS / 'report.png'}")
    assert size < 8e6, f"report.html is {size / 1e6:.1f} MB"


def test_simulates_page_has_its_run_its_claims_and_its_seven_figures(driver):
    page = written(SIMULATE_OUT, "simulate scenarios/ftdo-ismc.toml")
    summary = json.loads((SIMULATE_OUT / "summary.json").read_text())
    load(driver, page)
    check_claims_table(driver, summary)
    check_figures_drawn(driver, list(range(1, 8)))
    check_charts_drawn(driver, summary)
    check_zoom_and_pan(driver, "chart-ftdo-ismc-estimate")
    check_log_switch(driver, "chart-ftdo-ismc-errors")
    check_no_console_error(driver)
    check_no_network_request(driver, page)


BROKEN = {
    # what is broken: (edit of the page, the check that must fail)
    "chart script removed": (lambda h: re.sub(r"<script>.*?</script>", "", h, flags=re.S),
                             lambda d, p, s: check_charts_drawn(d, s)),
    "a claims row removed": (lambda h: re.sub(r"<tr id=\"claim-ftuo-assumption-2\".*?</tr>", "", h, flags=re.S),
                             lambda d, p, s: check_claims_table(d, s)),
    "a verdict changed": (lambda h: h.replace('data-verdict="fails"', 'data-verdict="holds"', 1),
                          lambda d, p, s: check_claims_table(d, s)),
    "a figure removed": (lambda h: re.sub(r"<figure class=\"paper-figure\" id=\"fig-7\">.*?</figure>", "", h,
                                          flags=re.S),
                         lambda d, p, s: check_figures_drawn(d, list(range(1, 19)))),
    "an outside request": (lambda h: h.replace("</body>", "<img src=\"http://127.0.0.1:9/x.png\"></body>"),
                           lambda d, p, s: check_no_network_request(d, p)),
    "a console error": (lambda h: h.replace("</body>", "<script>console.error('planted')</script></body>"),
                        lambda d, p, s: check_no_console_error(d)),
    "the wheel ignored": (lambda h: h.replace('this.svg.addEventListener("wheel"', 'this.svg.addEventListener("x-wheel"'),
                          lambda d, p, s: check_zoom_and_pan(d)),
    "no print stylesheet": (lambda h: h.replace("@media print", "@media not-a-medium"),
                            lambda d, p, s: check_print_layout(d)),
    "the log switch ignored": (lambda h: h.replace("this.log = box.checked;", ""),
                               lambda d, p, s: check_log_switch(d)),
}


@pytest.mark.parametrize("broken", sorted(BROKEN))
def test_each_check_fails_on_a_page_broken_for_it(driver, page, summary, tmp_path, broken):
    edit, check = BROKEN[broken]
    html = page.read_text(encoding="utf-8")
    bad = edit(html)
    assert bad != html, f"the edit for {broken!r} changed nothing: the page's markup moved"
    copy = tmp_path / "report.html"
    copy.write_text(bad, encoding="utf-8")
    load(driver, copy)
    with pytest.raises(AssertionError):
        check(driver, copy, summary)
