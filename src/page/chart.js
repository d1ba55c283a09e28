// Interactive charts of the pages (report.html, a study's page), hand-written
// (no library, no network): each chart is an SVG of polylines (and dots)
// over its x axis, a run's time or a study's input. Wheel zooms the x axis
// around the pointer, dragging pans it, double-click resets it;
// "log scale" switches the value axis. The visible range and the number of
// points drawn are kept on the SVG (data-t0, data-t1, data-points) for the
// browser test and for a reader's console.
"use strict";
(function () {
  const NS = "http://www.w3.org/2000/svg";
  const W = 760, H = 300, L = 70, R = 16, T = 14, B = 40;
  const data = JSON.parse(document.getElementById("trace-data").textContent);

  function el(name, attrs, parent) {
    const e = document.createElementNS(NS, name);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }

  // About n round ticks over [a, b].
  function ticks(a, b, n) {
    const span = b - a;
    if (!(span > 0)) return [a];
    const raw = span / n, mag = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => span / s <= n) || 10 * mag;
    // Each tick a whole multiple of the step (not a running sum, whose
    // rounding would label zero -3e-17).
    const out = [];
    // (At most 100: where |a / step| passes 2^53, k++ would not move k.)
    for (let k = Math.ceil(a / step - 1e-9); k * step <= b + step * 1e-9 && out.length < 100; k++) {
      out.push(+(k * step).toPrecision(12));
    }
    return out;
  }

  // A tick's label, with the digits its tick step needs (so that ticks
  // 0.0005 apart over 5.94 read 5.9405, 5.9410, not 5.941 twice).
  function fmt(v, step) {
    if (v === 0) return "0";
    const a = Math.abs(v), e = Math.floor(Math.log10(step) + 1e-9);
    if (a >= 1e4 || a < 1e-3) return v.toExponential(Math.max(0, Math.min(6, Math.floor(Math.log10(a)) - e)));
    return v.toFixed(Math.max(0, Math.min(8, -e)));
  }

  function Chart(spec, host) {
    this.spec = spec;
    this.log = false;
    let t0 = Infinity, t1 = -Infinity;
    for (const s of spec.series) for (const p of s.points) { t0 = Math.min(t0, p[0]); t1 = Math.max(t1, p[0]); }
    // No points, or one instant: a unit range, so the axes stay finite.
    if (!isFinite(t0)) { t0 = 0; t1 = 1; }
    if (!(t1 > t0)) t1 = t0 + 1;
    this.full = [t0, t1];
    this.range = [t0, t1];
    const bar = document.createElement("div");
    bar.className = "chart-controls";
    if (spec.log_allowed) {
      const label = document.createElement("label");
      const box = document.createElement("input");
      box.type = "checkbox";
      box.className = "log-switch";
      box.addEventListener("change", () => { this.log = box.checked; this.draw(); });
      label.appendChild(box);
      label.appendChild(document.createTextNode(" log scale"));
      bar.appendChild(label);
    }
    const reset = document.createElement("button");
    reset.type = "button";
    reset.textContent = "reset zoom";
    reset.addEventListener("click", () => { this.range = this.full.slice(); this.draw(); });
    bar.appendChild(reset);
    host.appendChild(bar);
    this.svg = el("svg", { viewBox: `0 0 ${W} ${H}`, class: "trace-chart", role: "img",
      "aria-label": spec.title }, host);
    this.svg.addEventListener("wheel", (e) => this.wheel(e), { passive: false });
    this.svg.addEventListener("pointerdown", (e) => this.press(e));
    this.svg.addEventListener("dblclick", () => { this.range = this.full.slice(); this.draw(); });
    this.draw();
  }

  // The abscissa (a time, or a study's input) at a client x coordinate.
  Chart.prototype.xAt = function (clientX) {
    const box = this.svg.getBoundingClientRect();
    const x = (clientX - box.left) * (W / box.width);
    const f = Math.min(1, Math.max(0, (x - L) / (W - L - R)));
    return this.range[0] + f * (this.range[1] - this.range[0]);
  };

  Chart.prototype.setRange = function (a, b) {
    const [f0, f1] = this.full, min = (f1 - f0) * 1e-4;
    if (b - a < min) { const c = (a + b) / 2; a = c - min / 2; b = c + min / 2; }
    if (b - a > f1 - f0) { a = f0; b = f1; }
    if (a < f0) { b += f0 - a; a = f0; }
    if (b > f1) { a -= b - f1; b = f1; }
    this.range = [Math.max(f0, a), Math.min(f1, b)];
    this.draw();
  };

  Chart.prototype.wheel = function (e) {
    if (e.deltaY === 0) return; // a sideways scroll is not a zoom
    e.preventDefault();
    const c = this.xAt(e.clientX), k = e.deltaY < 0 ? 0.8 : 1.25;
    this.setRange(c - (c - this.range[0]) * k, c + (this.range[1] - c) * k);
  };

  Chart.prototype.press = function (e) {
    if (e.button !== 0) return;
    this.svg.setPointerCapture(e.pointerId);
    const start = e.clientX, [a, b] = this.range;
    const box = this.svg.getBoundingClientRect();
    const perPx = (b - a) / ((W - L - R) * box.width / W);
    const move = (m) => { const d = (m.clientX - start) * perPx; this.setRange(a - d, b - d); };
    const up = () => {
      this.svg.removeEventListener("pointermove", move);
      this.svg.removeEventListener("pointerup", up);
      this.svg.removeEventListener("pointercancel", up);
    };
    this.svg.addEventListener("pointermove", move);
    this.svg.addEventListener("pointerup", up);
    this.svg.addEventListener("pointercancel", up);
  };

  Chart.prototype.draw = function () {
    const svg = this.svg, spec = this.spec, [a, b] = this.range, log = this.log;
    while (svg.firstChild) svg.removeChild(svg.firstChild);
    const visible = spec.series.map((s) => {
      // The points in range and one beyond each end, so lines reach the edges.
      let i = s.points.findIndex((p) => p[0] >= a), j = 0;
      for (let k = s.points.length - 1; k >= 0; k--) if (s.points[k][0] <= b) { j = k + 1; break; }
      if (i < 0) i = s.points.length;
      return s.points.slice(Math.max(0, i - 1), Math.min(s.points.length, j + 1))
        .filter((p) => !log || p[1] > 0);
    });
    let lo = Infinity, hi = -Infinity;
    for (const pts of visible) for (const p of pts) if (p[0] >= a && p[0] <= b) {
      const v = log ? Math.log10(p[1]) : p[1];
      lo = Math.min(lo, v); hi = Math.max(hi, v);
    }
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-12) { lo -= 0.5; hi += 0.5; }
    if (log) {
      // Whole decades, so that the axis always carries powers of ten.
      lo = Math.floor(lo); hi = Math.ceil(hi);
      if (hi === lo) hi = lo + 1;
    } else {
      const pad = (hi - lo) * 0.05; lo -= pad; hi += pad;
    }
    const X = (t) => L + (t - a) / (b - a) * (W - L - R);
    const Y = (v) => T + (hi - (log ? Math.log10(v) : v)) / (hi - lo) * (H - T - B);
    const axis = el("g", { class: "axis" }, svg);
    const xt = ticks(a, b, 8), xstep = xt.length > 1 ? xt[1] - xt[0] : b - a;
    for (const t of xt) {
      el("line", { x1: X(t), x2: X(t), y1: T, y2: H - B, class: "grid" }, axis);
      el("text", { x: X(t), y: H - B + 16, "text-anchor": "middle", class: "tick x-tick" }, axis).textContent = fmt(t, xstep);
    }
    const yt = log ? ticks(Math.ceil(lo), Math.floor(hi), 6).filter(Number.isInteger).map((e) => Math.pow(10, e))
      : ticks(lo, hi, 6);
    const ystep = yt.length > 1 ? yt[1] - yt[0] : hi - lo;
    for (const v of yt) {
      el("line", { x1: L, x2: W - R, y1: Y(v), y2: Y(v), class: "grid" }, axis);
      el("text", { x: L - 6, y: Y(v) + 4, "text-anchor": "end", class: "tick y-tick" }, axis)
        .textContent = log ? "1e" + Math.round(Math.log10(v)) : fmt(v, ystep);
    }
    el("rect", { x: L, y: T, width: W - L - R, height: H - T - B, class: "frame" }, axis);
    el("text", { x: (L + W - R) / 2, y: H - 6, "text-anchor": "middle", class: "label" }, axis).textContent = spec.x_label;
    el("text", { x: 14, y: (T + H - B) / 2, transform: `rotate(-90 14 ${(T + H - B) / 2})`, "text-anchor": "middle",
      class: "label" }, axis).textContent = spec.y_label + (log ? " (log)" : "");
    const clip = "clip-" + spec.id;
    el("rect", { x: L, y: T, width: W - L - R, height: H - T - B }, el("clipPath", { id: clip }, el("defs", {}, svg)));
    const plot = el("g", { "clip-path": `url(#${clip})` }, svg);
    let drawn = 0;
    spec.series.forEach((s, k) => {
      const pts = visible[k];
      drawn += pts.filter((p) => p[0] >= a && p[0] <= b).length;
      if (s.line !== "none") {
        el("polyline", { points: pts.map((p) => X(p[0]).toFixed(1) + "," + Y(p[1]).toFixed(1)).join(" "),
          stroke: s.color, class: "series " + s.line, "data-label": s.label, "data-series": k }, plot);
      }
      if (s.dots) for (const p of pts) {
        el("circle", { cx: X(p[0]).toFixed(1), cy: Y(p[1]).toFixed(1), r: 3, fill: s.color, class: "dot",
          "data-series": k }, plot);
      }
    });
    // Marked times left to right, a label a row lower where it would run
    // into the one before it (T* and T₀ are often a few pixels apart).
    const ends = [];
    for (const m of spec.markers.filter((m) => m.t >= a && m.t <= b).sort((p, q) => p.t - q.t)) {
      el("line", { x1: X(m.t), x2: X(m.t), y1: T, y2: H - B, class: "marker" }, plot);
      const label = el("text", { x: X(m.t) + 3, class: "marker-label" }, plot);
      label.textContent = m.label;
      let row = 0;
      while (row < ends.length && ends[row] > X(m.t)) row++;
      ends[row] = X(m.t) + 3 + label.getComputedTextLength() + 4;
      // Rows a label's own height apart (it depends on the font).
      label.setAttribute("y", T + 12 + row * (label.getBBox().height + 1));
    }
    // The legend, below the axis label (inside the plot it would hide
    // lines and the dots of runs that never settled, drawn at its top):
    // each labelled series' line and dot as drawn, then the note (what the
    // dots without a line mean), wrapped to the plot's width; the SVG grows
    // to hold its rows.
    const legend = el("g", { class: "legend" }, svg);
    const entries = spec.series.filter((s) => s.label);
    if (spec.note) entries.push({ label: spec.note, color: "#000", line: "none", dots: true });
    let x = L + 8, y = H + 12;
    for (const s of entries) {
      const text = el("text", { class: "legend-label" }, legend);
      text.textContent = s.label;
      const width = 22 + text.getComputedTextLength() + 14;
      if (x > L + 8 && x + width > W - R) { x = L + 8; y += 14; }
      text.setAttribute("x", x + 22);
      text.setAttribute("y", y);
      if (s.line !== "none") el("line", { x1: x, x2: x + 18, y1: y - 4, y2: y - 4, stroke: s.color,
        class: "series " + s.line }, legend);
      if (s.dots) el("circle", { cx: x + 9, cy: y - 4, r: 3, fill: s.color, class: "legend-dot" }, legend);
      x += width;
    }
    svg.setAttribute("viewBox", `0 0 ${W} ${entries.length ? y + 8 : H}`);
    svg.setAttribute("data-t0", a);
    svg.setAttribute("data-t1", b);
    svg.setAttribute("data-points", drawn);
    svg.setAttribute("data-scale", log ? "log" : "linear");
  };

  for (const spec of data.charts) {
    const host = document.getElementById(spec.id);
    if (host) new Chart(spec, host);
  }
})();
