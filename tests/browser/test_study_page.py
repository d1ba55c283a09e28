"""A study's page (`sweep` writes DIR/STUDY-report.html, STUDY the
study's kind) in a real browser: headless Chromium under Selenium, on the page a
fresh sweep wrote.

    cargo run --release -- sweep --preset fixed-time --out target/sweep
    python3 -m pytest -q tests/browser

ASV_SWEEP_DIR names another output directory. The expected values are read
from the study's CSV, which the same sweep wrote: the rows table holds its
cells, the per-law table its counts, the chart a dot per settled point of a
line and one per run that never settled (those without a line; a short
study, unsettled-study.toml, swept to ASV_SWEEP_UNSETTLED_DIR, has some).
Each check is shown to fail on a copy of the page broken for it. The
screenshot is target/browser/study.png.
"""

import csv
import os
import pathlib
import re

import pytest

selenium = pytest.importorskip("selenium")
from selenium.webdriver.common.by import By  # noqa: E402

from pages import (  # noqa: E402
    ROOT, check_chart_text_clear, check_figures_drawn, check_no_console_error, check_page_common, load,
    load_broken,
)

OUT = pathlib.Path(os.environ.get("ASV_SWEEP_DIR", ROOT / "target" / "sweep"))
UNSETTLED_OUT = pathlib.Path(os.environ.get("ASV_SWEEP_UNSETTLED_DIR", ROOT / "target" / "sweep-unsettled"))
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


def expected_dots(rows):
    """From the CSV: each law's line has a dot per input r at which one of
    its runs settled (the line goes through the largest time there), and
    each run that never settled is a dot of its own."""
    header = rows[0]
    law, r, t = header.index("law"), header.index("r"), header.index("settle_max_eta_sigma_1e-3")
    settled = {(row[law], row[r]) for row in rows[1:] if row[t] != ""}
    never = sum(row[t] == "" for row in rows[1:])
    return len(settled), never


def check_study_chart(driver, rows):
    charts = driver.find_elements(By.CSS_SELECTOR, "svg.trace-chart")
    assert len(charts) == 1, f"{len(charts)} charts, expected the figure's one panel"
    spec = driver.execute_script("return JSON.parse(document.getElementById('trace-data').textContent).charts[0];")
    on_lines, never = expected_dots(rows)
    drawn = {"lines": 0, "alone": 0}
    for k, series in enumerate(spec["series"]):
        dots = charts[0].find_elements(By.CSS_SELECTOR, f"circle.dot[data-series='{k}']")
        lines = charts[0].find_elements(By.CSS_SELECTOR, f"polyline.series[data-series='{k}']")
        alone = series["line"] == "none"
        assert len(dots) == len(series["points"]), f"series {k}: {len(dots)} dots for {len(series['points'])} points"
        assert len(lines) == (0 if alone else 1), f"series {k} ({series['line']}): {len(lines)} lines drawn"
        drawn["alone" if alone else "lines"] += len(dots)
    assert drawn == {"lines": on_lines, "alone": never}, \
        f"dots drawn {drawn}, the CSV's {on_lines} settled points and {never} runs that never settled"
    legend = [t.text for t in charts[0].find_elements(By.CSS_SELECTOR, ".legend text")]
    assert never == 0 or (spec.get("note") and spec["note"] in legend), \
        f"dots without a line and no legend entry to say what they are: {legend}"


def test_the_study_page_shows_its_rows_counts_figure_and_chart(driver, page, rows):
    load(driver, page)
    check_rows_table(driver, rows)
    check_per_law_counts(driver, rows)
    check_figures_drawn(driver, [1])
    check_study_chart(driver, rows)
    check_page_common(driver, page, "chart-study-0", 1, "study.png")


def unsettled_page():
    path = UNSETTLED_OUT / f"{STUDY}-report.html"
    if not path.exists():
        pytest.fail(f"{path} does not exist: run `cargo run --release -- sweep "
                    f"tests/browser/unsettled-study.toml --out {UNSETTLED_OUT}` first")
    with open(UNSETTLED_OUT / f"{STUDY}.csv", newline="") as f:
        return path, list(csv.reader(f))


def test_runs_that_never_settled_are_dots_without_a_line(driver):
    path, rows = unsettled_page()
    assert expected_dots(rows)[1] > 0, "every run settled: the study file no longer tests this"
    load(driver, path)
    check_rows_table(driver, rows)
    check_per_law_counts(driver, rows)
    check_study_chart(driver, rows)
    check_chart_text_clear(driver)
    check_no_console_error(driver)


BROKEN = {
    "a run's row removed": (lambda h: re.sub(r"<tr><td>3</td>.*?</tr>\n", "", h, count=1), check_rows_table),
    "a count changed": (lambda h: re.sub(r'<td data-level="2">(\d+)</td>',
                                         lambda m: f'<td data-level="2">{int(m[1]) + 1}</td>', h, count=1),
                        check_per_law_counts),
    "chart script removed": (lambda h: h.replace("new Chart(spec, host)", "void 0"), check_study_chart),
    "dots not drawn": (lambda h: h.replace("if (s.dots) for", "if (false) for"), check_study_chart),
    "a dot drawn twice": (lambda h: h.replace("if (s.dots) for (const p of pts)", "if (s.dots) for (const p of pts.concat(pts.slice(0, 1)))"),
                          check_study_chart),
}
# Breaks shown on the short study's page, whose runs that never settled
# are dots without a line.
BROKEN_UNSETTLED = {
    "dots alone joined by a line": (lambda h: h.replace('if (s.line !== "none") {', "if (true) {"), check_study_chart),
    "no legend entry for them": (lambda h: h.replace("if (spec.note)", "if (false)"), check_study_chart),
}


@pytest.mark.parametrize("broken", sorted(BROKEN) + sorted(BROKEN_UNSETTLED))
def test_each_study_check_fails_on_a_page_broken_for_it(driver, page, rows, tmp_path, broken):
    if broken in BROKEN_UNSETTLED:
        page, rows = unsettled_page()
    edit, check = {**BROKEN, **BROKEN_UNSETTLED}[broken]
    load_broken(driver, page, edit, tmp_path, broken)
    with pytest.raises(AssertionError):
        check(driver, rows)
