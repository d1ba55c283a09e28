"""What the browser tests of the pages share: headless Chromium (Debian's
chromium and chromium-driver) under Selenium, loading a page from disk, and
the checks every page must pass (no console error, no request beyond the
page, figures drawn, zoom and pan, the print layout). Each check raises
AssertionError on a broken page."""

import base64
import json
import pathlib
import re
import shutil

from selenium import webdriver
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.actions.wheel_input import ScrollOrigin
from selenium.webdriver.common.by import By
from selenium.webdriver.common.print_page_options import PrintOptions

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHOTS = ROOT / "target" / "browser"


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


def load(driver, path):
    driver.get_log("performance")  # drop what earlier pages logged
    driver.get_log("browser")
    driver.get(path.as_uri())
    driver.find_element(By.ID, "provenance")


def load_broken(driver, page, edit, tmp_path, name):
    """Loads a copy of `page` with `edit` applied, for a check that must
    fail on it; an edit that changes nothing (the markup it looks for moved)
    is an error of its own, not a pass."""
    html = page.read_text(encoding="utf-8")
    bad = edit(html)
    assert bad != html, f"the edit for {name!r} changed nothing: the page's markup moved"
    copy = tmp_path / page.name
    copy.write_text(bad, encoding="utf-8")
    load(driver, copy)
    return copy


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


def chart_state(driver, chart_id):
    svg = driver.find_element(By.CSS_SELECTOR, f"#{chart_id} svg")
    line = svg.find_element(By.CSS_SELECTOR, "polyline.series")
    return svg, (float(svg.get_attribute("data-t0")), float(svg.get_attribute("data-t1")),
                 int(svg.get_attribute("data-points")), line.get_attribute("points"))


def check_zoom_and_pan(driver, chart_id):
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
    assert (r0, r1, rn) == (t0, t1, n), "reset zoom did not restore the whole x range"


def check_chart_text_clear(driver):
    """On every chart: the legend lies below the plot's frame and the axis
    label (over the plot, it hides lines and the dots drawn at the plot's
    top) and inside the SVG's view box (which grows to hold it), no two labels of
    marked times overlap, and each linear tick label is a whole multiple of
    its axis's step, the tick at zero reading "0" (a running sum of steps
    labels it -3e-17)."""
    charts = driver.execute_script("""
        return [...document.querySelectorAll('svg.trace-chart')].map(svg => {
          const f = svg.querySelector('.frame').getBBox(), g = svg.querySelector('.legend');
          const b = g && g.childNodes.length ? g.getBBox() : null;
          const label = [...svg.querySelectorAll('.axis .label')].map(t => t.getBBox())
            .reduce((low, t) => Math.max(low, t.y + t.height), 0);
          const l = b && [b.y, b.y + b.height, label, svg.viewBox.baseVal.height];
          const ticks = (cls) => [...svg.querySelectorAll('.' + cls)].map(t => t.textContent);
          const m = [...svg.querySelectorAll('.marker-label')].map(t => t.getBBox())
            .map(b => [b.x, b.y, b.x + b.width, b.y + b.height]);
          const overlaps = m.filter((p, i) => m.slice(i + 1).some(q =>
            p[0] < q[2] && q[0] < p[2] && p[1] < q[3] && q[1] < p[3])).length;
          return [svg.parentNode.id, f.y + f.height, l, overlaps, ticks('x-tick'),
                  svg.dataset.scale === 'log' ? [] : ticks('y-tick')]; });""")
    assert charts, "no chart on the page"
    bad = []
    for chart, frame_bottom, legend, overlaps, *axes in charts:
        if legend is not None:
            top, bottom, label_bottom, view_height = legend
            if top < max(frame_bottom, label_bottom):
                bad.append((chart, f"legend at y {top:.0f} above the plot's bottom {frame_bottom:.0f} "
                                   f"or its axis label's {label_bottom:.0f}"))
            if bottom > view_height:
                bad.append((chart, f"legend down to y {bottom:.0f}, outside the view box ({view_height:.0f})"))
        if overlaps:
            bad.append((chart, f"{overlaps} marked times' labels overlap another"))
        for labels in axes:
            values = [float(v) for v in labels]
            if len(values) < 2:
                continue
            step = min(b - a for a, b in zip(values, values[1:]))
            if not step > 0:
                bad.append((chart, f"ticks not increasing: {labels}"))
                continue
            for label, v in zip(labels, values):
                if abs(v / step - round(v / step)) > 1e-6 or (round(v / step) == 0 and label != "0"):
                    bad.append((chart, f"tick {label!r} off the step {step:g}"))
    assert not bad, f"chart text misplaced: {bad[:5]} ({len(bad)} in all)"


def check_print_layout(driver):
    """Under the print media each figure ends its page and keeps together,
    and the controls and navigation are hidden. (That a figure fits its
    page is measured by check_printed_figures_fit.)"""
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


# The sheets a figure must fit when printed: A4 and US Letter, both ways
# (cm), with Chrome's default margins of 1 cm.
SHEETS = {"A4 portrait": (21.0, 29.7), "A4 landscape": (29.7, 21.0),
          "Letter portrait": (21.59, 27.94), "Letter landscape": (27.94, 21.59)}
MARGIN_CM = 1.0
PX_PER_CM = 96 / 2.54


def printed_pages(driver, width_cm, height_cm):
    """The page count of the PDF Chromium prints of the figures alone."""
    options = PrintOptions()
    options.page_width, options.page_height = width_cm, height_cm
    options.margin_top = options.margin_bottom = options.margin_left = options.margin_right = MARGIN_CM
    pdf = base64.b64decode(driver.print_page(options))
    return len(re.findall(rb"/Type\s*/Page(?![sA-Za-z])", pdf))


def check_printed_figures_fit(driver, figures):
    """Printed to PDF, the figures alone (everything else hidden) take one
    page each on every sheet of SHEETS: a figure taller than its page would
    be split over two, two figures on one page would share it. And under the
    print media at each sheet's printable size, no figure is wider or taller
    than the page (a figure clipped at the right edge would not add a page)."""
    hide = driver.execute_script("""
        const s = document.createElement('style');
        s.textContent = '@media print { body > :not(#figures), #figures > h2 { display: none !important; } }';
        document.head.appendChild(s); return s;""")
    try:
        counts = {name: printed_pages(driver, w, h) for name, (w, h) in SHEETS.items()}
        overflow = []
        driver.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": "print"})
        for name, (w, h) in SHEETS.items():
            width, height = [round((c - 2 * MARGIN_CM) * PX_PER_CM) for c in (w, h)]
            driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                                   {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})
            boxes = driver.execute_script("""
                return [...document.querySelectorAll('figure.paper-figure')].map(f => {
                  const b = f.getBoundingClientRect(), s = f.querySelector('svg').getBoundingClientRect();
                  return [f.id, Math.max(b.width, s.width), b.height]; });""")
            overflow += [(name, i, round(bw), round(bh)) for i, bw, bh in boxes if bw > width + 1 or bh > height + 1]
    finally:
        driver.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})
        driver.execute_cdp_cmd("Emulation.setEmulatedMedia", {"media": ""})
        driver.execute_script("arguments[0].remove();", hide)
    assert all(n == figures for n in counts.values()), \
        f"{figures} figures printed on {counts} pages: not one a page"
    assert not overflow, f"figures larger than their printed page (sheet, figure, width, height px): {overflow}"


def check_page_common(driver, page, zoom_chart, figures, shot):
    """What every page passes after its own checks: legends and ticks clear,
    the zoom and pan of `zoom_chart`, the print layout and fit of its
    `figures`, no console error and no request; then its screenshot, from
    the top, written to SHOTS / shot for a reviewer."""
    check_chart_text_clear(driver)
    check_zoom_and_pan(driver, zoom_chart)
    check_print_layout(driver)
    check_printed_figures_fit(driver, figures)
    check_no_console_error(driver)
    check_no_network_request(driver, page)
    SHOTS.mkdir(parents=True, exist_ok=True)
    driver.execute_script("window.scrollTo(0, 0);")
    assert driver.save_screenshot(str(SHOTS / shot))
