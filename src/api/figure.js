"use strict";
// The playground's interactive plots (served at /playground/figure.js): a figure as data —
// the service's `format=figure`, the panels, lines and marks its SVG draws — drawn with uPlot
// (vendored, /playground/uplot.js). The legend reads the values under the cursor; dragging
// zooms (sideways: x; up or down: y; both), a double-click or "Reset zoom" returns; each axis
// can be switched between linear and logarithmic. One uPlot per panel, their cursors and x
// zoom in step. Nothing here knows an analysis: what is drawn is the service's choice.

const FIGURE_PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd"];
const FIGURE_VERTICAL = ["#6e6e6e", "#17a0b4"];
const FIGURE_HORIZONTAL = "#d62728";
const PANEL_HEIGHT = 240;

// 4 significant digits; scientific outside 1e-3 … 1e6 (as the SVG's and the results' numbers).
function figureNumber(v) {
  if (v === null || v === undefined || !Number.isFinite(v)) return "—";
  const a = Math.abs(v);
  if (a === 0) return "0";
  if (a < 1e-3 || a >= 1e6) {
    const [m, e] = v.toExponential(3).split("e");
    return m.replace(/\.?0+$/, "") + "e" + e.replace("+", "");
  }
  return String(Number(v.toPrecision(4)));
}

// The range of values and marks, padded by 5 % (of the decades on a log axis), never empty;
// at most 60 decades on a log axis (the top kept), within ±1e300 on a linear one.
function paddedRange(lo, hi, log) {
  if (!(lo <= hi) || !Number.isFinite(lo) || !Number.isFinite(hi)) return log ? [0.1, 10] : [-1, 1];
  if (log) {
    const b = Math.min(Math.log10(hi), 300), a = Math.max(Math.log10(lo), b - 60, -300);
    const pad = b - a < 1e-9 ? 0.3 : 0.05 * (b - a);
    return [Math.pow(10, a - pad), Math.pow(10, b + pad)];
  }
  lo = Math.max(lo, -1e300);
  hi = Math.min(hi, 1e300);
  const span = hi - lo;
  // A span below a billionth of the values is rounding: the axis spreads ±10 % around them.
  if (!(span > 1e-9 * Math.max(Math.abs(lo), Math.abs(hi)))) {
    const half = lo === 0 ? 1 : Math.abs(lo) * 0.1;
    return [lo - half, hi + half];
  }
  return [lo - 0.05 * span, hi + 0.05 * span];
}

// The ticks of an axis from min to max, with room for about `room` labels: whole decades on a
// log axis (every k-th when there are many; 1, 2, 5 within a decade or two), otherwise
// multiples of 1, 2, 2.5 or 5 × 10^k. Every loop is bounded by the labels it may make, whatever
// the range (uPlot's own splitting loops until its step is no longer added: a zoom into
// 1e-17 of a value, or a span of 1e300, never ends).
function figureTicks(min, max, log, room) {
  const most = Math.max(2, Math.min(12, Math.floor(room)));
  const out = [];
  if (!(min < max) || !Number.isFinite(min) || !Number.isFinite(max)) return out;
  if (log && min > 0) {
    const a = Math.ceil(Math.log10(min) - 1e-9), b = Math.floor(Math.log10(max) + 1e-9);
    if (b - a + 1 >= 3) {
      const step = Math.ceil((b - a + 1) / most);
      for (let e = a; e <= b && out.length <= most; e += step) out.push(Math.pow(10, e));
      return out;
    }
    for (let e = a - 1; e <= b && out.length <= 3 * most; e++) {
      for (const m of [1, 2, 5]) {
        const v = m * Math.pow(10, e);
        if (v >= min && v <= max) out.push(v);
      }
    }
    if (out.length >= 2) return out;
    out.length = 0;
  }
  const raw = (max - min) / most;
  const p = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 2.5, 5, 10].map(m => m * p).find(s => (max - min) / s <= most) || 10 * p;
  for (let k = Math.ceil(min / step); out.length <= most + 1; k++) {
    const v = k * step;
    if (v > max) break;
    out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return out;
}

// A panel's lines on one x (uPlot's aligned columns): a value ≤ 0 on a log axis is not drawn.
function panelColumns(panel, xLog, yLog) {
  const tables = panel.lines.map(line => {
    const x = [], y = [];
    for (let i = 0; i < line.x.length; i++) {
      if (xLog && !(line.x[i] > 0)) continue;
      const v = line.y[i];
      x.push(line.x[i]);
      y.push(v === null || (yLog && !(v > 0)) ? null : v);
    }
    return [x, y];
  });
  if (tables.length === 1) return tables[0];
  // A null in a line breaks it; a point another line has and this one not is spanned.
  return uPlot.join(tables, tables.map(() => [1]));
}

function drawMarks(u, panel) {
  const ctx = u.ctx, { left, top, width, height } = u.bbox;
  const px = window.devicePixelRatio || 1;
  ctx.save();
  ctx.lineWidth = px;
  ctx.font = Math.round(11 * px) + "px sans-serif";
  ctx.textAlign = "left";
  ctx.textBaseline = "alphabetic";
  ctx.beginPath();
  ctx.rect(left, top, width, height);
  ctx.clip();
  panel.verticals.forEach((m, i) => {
    const x = u.valToPos(m.at, "x", true);
    if (!(x >= left && x <= left + width)) return;
    ctx.strokeStyle = ctx.fillStyle = FIGURE_VERTICAL[i % FIGURE_VERTICAL.length];
    ctx.setLineDash([5 * px, 4 * px]);
    ctx.beginPath();
    ctx.moveTo(x, top);
    ctx.lineTo(x, top + height);
    ctx.stroke();
    ctx.fillText(m.label, x + 4 * px, top + 12 * px * (i + 1));
  });
  for (const m of panel.horizontals) {
    const y = u.valToPos(m.at, "y", true);
    if (!(y >= top && y <= top + height)) continue;
    ctx.strokeStyle = ctx.fillStyle = FIGURE_HORIZONTAL;
    ctx.setLineDash([]);
    ctx.beginPath();
    ctx.moveTo(left, y);
    ctx.lineTo(left + width, y);
    ctx.stroke();
    ctx.fillText(m.label, left + 4 * px, y - 4 * px);
  }
  ctx.restore();
}

// The content box of an element (its size less its padding), CSS px.
function contentSize(el) {
  const style = getComputedStyle(el);
  const px = v => parseFloat(v) || 0;
  return {
    width: el.clientWidth - px(style.paddingLeft) - px(style.paddingRight),
    height: el.clientHeight - px(style.paddingTop) - px(style.paddingBottom),
  };
}

// Draws `figure` into `box` (emptied first); returns {ready, destroy()}: `ready` settles once
// every panel is drawn. With `fit` (an embed in a frame) the panels share the box's height
// and the switches are left out (drag and double-click still zoom and return).
function drawFigure(box, figure, { fit = false } = {}) {
  box.textContent = "";
  const sync = uPlot.sync("figure-" + Math.random().toString(36).slice(2));
  const logs = { x: figure.x_log, y: figure.panels.map(p => p.y_log) };
  let plots = [];
  let following = false;

  const controls = document.createElement("div");
  controls.className = "figure-controls";
  const toggle = (text, checked, change) => {
    const label = document.createElement("label");
    const input = document.createElement("input");
    input.type = "checkbox";
    input.checked = checked;
    input.addEventListener("change", () => { change(input.checked); build(); });
    label.append(input, " " + text);
    controls.append(label);
    return input;
  };
  toggle("log " + figure.x_label, logs.x, v => { logs.x = v; });
  figure.panels.forEach((p, i) => toggle("log " + p.y_label, logs.y[i], v => { logs.y[i] = v; }));
  const reset = document.createElement("button");
  reset.type = "button";
  reset.className = "plain";
  reset.textContent = "Reset zoom";
  reset.addEventListener("click", build);
  const hint = document.createElement("span");
  hint.className = "figure-hint";
  hint.textContent = "drag to zoom, double-click to return";
  controls.append(reset, hint);
  const title = document.createElement("div");
  title.className = "figure-title";
  title.textContent = figure.title;
  const charts = document.createElement("div");
  box.append(title, ...(fit ? [] : [controls]), charts);

  // A panel's height: fixed on a page; in a frame, its share of what the title leaves, less
  // what its legend and marks take (measured once drawn).
  const panelHeight = (extra = 0) => fit
    ? Math.max(50, Math.floor((contentSize(box).height - title.offsetHeight) / figure.panels.length) - extra)
    : PANEL_HEIGHT;
  const panelWidth = () => Math.max(200, Math.floor(contentSize(box).width) || 600);

  // Each panel is drawn in a task of its own, so that a figure of long lines never holds the
  // page's thread for all of them at once; a newer build (a switch flipped) stops an older one.
  let builds = 0;
  async function build() {
    const mine = ++builds;
    for (const p of plots) p.destroy();
    plots = [];
    charts.textContent = "";
    const width = panelWidth();
    for (const [i, panel] of figure.panels.entries()) {
      await new Promise(next => setTimeout(next, 0));
      if (mine !== builds) return;
      const yLog = logs.y[i];
      const data = panelColumns(panel, logs.x, yLog);
      const marks = panel.horizontals.map(m => m.at).filter(v => Number.isFinite(v) && (!yLog || v > 0));
      const div = document.createElement("div");
      div.className = "figure-panel";
      charts.append(div);
      const opts = {
        width,
        height: panelHeight(),
        cursor: { sync: { key: sync.key }, drag: { x: true, y: true, uni: 30 } },
        scales: {
          x: {
            time: false,
            distr: logs.x ? 3 : 1,
            // The data's extent as it is, and a zoom as it was dragged (uPlot's default
            // would round a log axis out to whole decades).
            range: (u, lo, hi) => (lo < hi ? [lo, hi] : paddedRange(lo, hi, logs.x)),
          },
          y: {
            distr: yLog ? 3 : 1,
            // The data and the marks (a limit above the curve stays inside the panel).
            range: (u, lo, hi) => paddedRange(
              Math.min(lo ?? Infinity, ...marks), Math.max(hi ?? -Infinity, ...marks), yLog),
          },
        },
        axes: [
          {
            label: i === figure.panels.length - 1 ? figure.x_label : "",
            splits: (u, _, lo, hi) => figureTicks(lo, hi, logs.x, u.bbox.width / (window.devicePixelRatio || 1) / 70),
            // The ticks as chosen (uPlot's log filter would blank all but some of them).
            filter: (u, s) => s,
            values: (u, s) => s.map(figureNumber), size: 40,
            labelSize: i === figure.panels.length - 1 ? 22 : 0,
          },
          {
            label: panel.y_label,
            splits: (u, _, lo, hi) => figureTicks(lo, hi, yLog, u.bbox.height / (window.devicePixelRatio || 1) / 32),
            filter: (u, s) => s,
            values: (u, s) => s.map(figureNumber), size: 64, labelSize: 22,
          },
        ],
        // In a short frame the legend's row would take the plot's room: left out.
        legend: { show: !fit || panelHeight() >= 150, live: true },
        series: [
          { label: figure.x_label, value: (u, v) => figureNumber(v) },
          ...panel.lines.map((line, j) => {
            const color = FIGURE_PALETTE[j % FIGURE_PALETTE.length];
            const s = { label: line.name, stroke: color, width: 2, value: (u, v) => figureNumber(v), points: { show: false } };
            if (line.markers) {
              s.paths = () => null;
              s.points = { show: true, size: 5, space: 0, fill: color, stroke: color };
            }
            return s;
          }),
        ],
        hooks: {
          draw: [u => drawMarks(u, panel)],
          setScale: [(u, key) => {
            if (key !== "x" || following) return;
            following = true;
            for (const other of plots) {
              if (other !== u) other.setScale("x", { min: u.scales.x.min, max: u.scales.x.max });
            }
            following = false;
          }],
        },
      };
      const plot = new uPlot(opts, data, div);
      sync.sub(plot);
      plots.push(plot);
      // (In a frame the marks' labels on the plot suffice.)
      if (!fit && (panel.verticals.length || panel.horizontals.length)) {
        const marksLine = document.createElement("div");
        marksLine.className = "figure-marks";
        marksLine.textContent = [...panel.verticals, ...panel.horizontals].map(m => m.label).join(" · ");
        div.append(marksLine);
      }
    }
    // uPlot applies a size in a microtask: measured once it has.
    await new Promise(next => setTimeout(next, 0));
    if (mine === builds) fitted();
  }

  // In a frame: each panel shrunk by what its legend and marks add to it, so that all fit.
  function fitted() {
    if (!fit) return;
    for (const p of plots) {
      const wrap = p.root.querySelector(".u-wrap");
      const extra = p.root.parentElement.offsetHeight - (wrap ? wrap.offsetHeight : p.height);
      p.setSize({ width: panelWidth(), height: panelHeight(extra) });
    }
  }

  const ready = build();
  const resized = new ResizeObserver(() => {
    const width = panelWidth();
    if (fit) fitted();
    else for (const p of plots) if (Math.abs(p.width - width) > 1) p.setSize({ width, height: PANEL_HEIGHT });
  });
  resized.observe(box);
  return {
    // Settles once every panel is drawn.
    ready,
    destroy() {
      builds++;
      resized.disconnect();
      for (const p of plots) p.destroy();
      box.textContent = "";
    },
  };
}
