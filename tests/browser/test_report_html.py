"""report.html in a real browser: headless Chromium (Debian's chromium and
chromium-driver) driven by Selenium, on the page a fresh `reproduce` wrote.

    cargo run --release -- reproduce --out target/reproduce
    cargo run --release -- simulate scenarios/ftdo-ismc.toml --out target/simulate
    python3 -m pytest -q tests/browser

ASV_REPORT_DIR and ASV_SIMULATE_DIR name other output directories. Each check is a function
that raises on a broken page (those every page shares are in pages.py);
`test_each_check_fails_on_a_page_broken_for_it` breaks a copy of the page in
the one way each check is there for (the chart script removed, a claims row
removed, an outside request or a console error planted, the zoom or the log
switch disabled, the printed figures let grow past their page) and asserts
that check fails. The screenshot a reviewer can open is written to
target/browser/report.png. A study's page: test_study_page.py.
"""

import json
import os
import pathlib
import re

import pytest

selenium = pytest.importorskip("selenium")
from selenium.webdriver.common.by import By  # noqa: E402

from pages import (  # noqa: E402
    SHOTS, check_figures_drawn, check_no_console_error, check_no_network_request, check_print_layout,
    check_chart_text_clear, check_page_common, check_printed_figures_fit, check_zoom_and_pan, drawn_area, load,
    load_broken,
)

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = pathlib.Path(os.environ.get("ASV_REPORT_DIR", ROOT / "target" / "reproduce"))
SIMULATE_OUT = pathlib.Path(os.environ.get("ASV_SIMULATE_DIR", ROOT / "target" / "simulate"))
ZOOM_CHART = "chart-ismc-case2-surface"
LOG_CHART = "chart-ismc-case1-errors"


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


# ---- the checks: each raises AssertionError on a broken page ----

def check_claims_table(driver, summary):
    rows = driver.find_elements(By.CSS_SELECTOR, "#claims-table tbody tr.claim")
    got = [(r.get_attribute("data-claim"), r.get_attribute("data-verdict")) for r in rows]
    want = [(c["id"], c["verdict"]) for c in summary["claims"]]
    assert got == want, f"claims table {got} against summary.json {want}"
    for r in rows:
        badge = r.find_element(By.CSS_SELECTOR, ".verdict").text
        assert badge == r.get_attribute("data-verdict"), badge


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


# ---- the tests ----

def test_the_page_works_offline_and_shows_the_claims_figures_and_traces(driver, page, summary):
    load(driver, page)
    check_claims_table(driver, summary)
    check_figures_drawn(driver, list(range(1, 19)))
    check_charts_drawn(driver, summary)
    check_log_switch(driver)
    check_page_common(driver, page, ZOOM_CHART, 18, "report.png")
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
                          lambda d, p, s: check_zoom_and_pan(d, ZOOM_CHART)),
    "no print stylesheet": (lambda h: h.replace("@media print", "@media not-a-medium"),
                            lambda d, p, s: check_print_layout(d)),
    "printed figures taller than a page": (lambda h: h.replace("max-height: 92vh", "max-height: none"),
                                           lambda d, p, s: check_printed_figures_fit(d, 18)),
    "the legend over the plot": (lambda h: h.replace("y = H + 12;", "y = T + 28;"),
                                 lambda d, p, s: check_chart_text_clear(d)),
    "ticks summed step by step": (lambda h: h.replace(
        "out.push(+(k * step).toPrecision(12));",
        "out.push(+(out.length ? out[out.length - 1] + step : k * step).toPrecision(17));"),
        lambda d, p, s: check_chart_text_clear(d)),
    "the view box not grown for the legend": (lambda h: h.replace("${entries.length ? y + 8 : H}", "${H}"),
                                              lambda d, p, s: check_chart_text_clear(d)),
    "the legend over the axis label": (lambda h: h.replace("y = H + 12;", "y = H - 4;"),
                                       lambda d, p, s: check_chart_text_clear(d)),
    "marked times' labels on one row": (lambda h: h.replace("T + 12 + row * (label.getBBox().height + 1)", "T + 12"),
                                        lambda d, p, s: check_chart_text_clear(d)),
    "the log switch ignored": (lambda h: h.replace("this.log = box.checked;", ""),
                               lambda d, p, s: check_log_switch(d)),
}


@pytest.mark.parametrize("broken", sorted(BROKEN))
def test_each_check_fails_on_a_page_broken_for_it(driver, page, summary, tmp_path, broken):
    edit, check = BROKEN[broken]
    copy = load_broken(driver, page, edit, tmp_path, broken)
    with pytest.raises(AssertionError):
        check(driver, copy, summary)
