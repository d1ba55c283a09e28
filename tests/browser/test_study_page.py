"""A study's page (`sweep` writes DIR/STUDY-report.html) in a real browser:
headless Chromium under Selenium, on the page a fresh sweep wrote.

    cargo run --release -- sweep --preset fixed-time --out target/sweep
    python3 -m pytest -q tests/browser

ASV_SWEEP_DIR names another output directory. The expected values are read
from the study's CSV, which the same sweep wrote: the rows table holds its
cells, the per-law table its counts, the chart one dot per run. Each check
is shown to fail on a copy of the page broken for it. The screenshot is
target/browser/study.png.
"""

import csv
import os
import pathlib
import re

import pytest

selenium = pytest.importorskip("selenium")
from selenium.webdriver.common.by import By  # noqa: E402

from pages import (  # noqa: E402
    ROOT, SHOTS, check_figures_drawn, check_no_console_error, check_no_network_request, check_print_layout,
    check_printed_figures_fit, check_zoom_and_pan, load,
)

OUT = pathlib.Path(os.environ.get("ASV_SWEEP_DIR", ROOT / "target" / "sweep"))
STUDY = "fixed-time"


@pytest.fixture(scope="module")
def page():
    path = OUT / f"{STUDY}-report.html"
    if not path.exists():
        pytest.fail(f"{path} does not exist: run `cargo run --release -- sweep --preset {STUDY} --out {OUT}` first")
    return path


@pytest.fixture(scope="module")
def rows():
    with open(OUT / f"{STUDY}.csv", newline="") as f:
        return list(csv.reader(f))


def check_rows_table(driver, rows):
    got = driver.execute_script("""
        const t = document.getElementById('rows-table');
        return [[...t.querySelectorAll('thead th')].map(c => c.textContent),
                ...[...t.querySelectorAll('tbody tr')].map(r => [...r.cells].map(c => c.textContent))];""")
    assert got == rows, f"the rows table ({len(got) - 1} rows) is not the CSV ({len(rows) - 1} rows)"


def check_per_law_counts(driver, rows):
    header, body = rows[0], rows[1:]
    law, diverged = header.index("law"), header.index("diverged_at")
    settle = [header.index(f"settle_max_eta_sigma_{level}") for level in ("1e-1", "1e-2", "1e-3")]
    want = {}
    for r in body:
        n = want.setdefault(r[law], [0, 0, 0, 0, 0])
        n[0] += 1
        n[1] += r[diverged] != ""
        for k, col in enumerate(settle):
            n[2 + k] += r[col] != ""
    got = {}
    for tr in driver.find_elements(By.CSS_SELECTOR, "#summary-table tr.law"):
        cells = [c.text for c in tr.find_elements(By.TAG_NAME, "td")]
        got[cells[0]] = [int(c) for c in cells[1:6]]
    assert got == want, f"per-law counts {got} against the CSV's {want}"


def check_study_chart(driver, rows):
    charts = driver.find_elements(By.CSS_SELECTOR, "svg.trace-chart")
    assert len(charts) == 1, f"{len(charts)} charts, expected the figure's one panel"
    dots = charts[0].find_elements(By.CSS_SELECTOR, "circle.dot")
    # One dot per (law, decade) point of a settled line, and one per run
    # that never settled: at least one per decade and law.
    header = rows[0]
    laws = {r[header.index("law")] for r in rows[1:]}
    decades = {r[header.index("r")] for r in rows[1:]}
    assert len(dots) >= len(laws) * len(decades), f"{len(dots)} dots for {len(laws)} laws x {len(decades)} decades"
    assert charts[0].find_elements(By.CSS_SELECTOR, "polyline.series"), "no line drawn"


def test_the_study_page_shows_its_rows_counts_figure_and_chart(driver, page, rows):
    load(driver, page)
    check_rows_table(driver, rows)
    check_per_law_counts(driver, rows)
    check_figures_drawn(driver, [1])
    check_study_chart(driver, rows)
    check_zoom_and_pan(driver, "chart-study-0")
    check_print_layout(driver)
    check_printed_figures_fit(driver, 1)
    check_no_console_error(driver)
    check_no_network_request(driver, page)
    SHOTS.mkdir(parents=True, exist_ok=True)
    driver.execute_script("window.scrollTo(0, 0);")
    assert driver.save_screenshot(str(SHOTS / "study.png"))


BROKEN = {
    "a run's row removed": (lambda h: re.sub(r"<tr><td>3</td>.*?</tr>\n", "", h, count=1), check_rows_table),
    "a count changed": (lambda h: h.replace('<td data-level="2">24</td>', '<td data-level="2">23</td>', 1),
                        check_per_law_counts),
    "chart script removed": (lambda h: h.replace("new Chart(spec, host)", "void 0"), check_study_chart),
    "dots not drawn": (lambda h: h.replace("if (s.dots) for", "if (false) for"), check_study_chart),
}


@pytest.mark.parametrize("broken", sorted(BROKEN))
def test_each_study_check_fails_on_a_page_broken_for_it(driver, page, rows, tmp_path, broken):
    edit, check = BROKEN[broken]
    html = page.read_text(encoding="utf-8")
    bad = edit(html)
    assert bad != html, f"the edit for {broken!r} changed nothing: the page's markup moved"
    copy = tmp_path / "page.html"
    copy.write_text(bad, encoding="utf-8")
    load(driver, copy)
    with pytest.raises(AssertionError):
        check(driver, rows)
