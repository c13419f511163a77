// Line charts in plain SVG. Every drawn curve is a <path class="curve"> with one vertex per data
// point and data-source naming where its values come from in the report data ("runs/0/log/best"),
// so a test can check that each curve has all its points.
const NS = 'http://www.w3.org/2000/svg';

export const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b',
  '#e377c2', '#7f7f7f', '#bcbd22', '#17becf', '#393b79', '#ad494a'];

function el(name, attrs = {}, parent = null) {
  const e = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  if (parent) parent.appendChild(e);
  return e;
}

// About five round ticks covering [lo, hi].
export function niceTicks(lo, hi, count = 5) {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / count;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) ?? 10 * mag;
  const ticks = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) {
    ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return ticks;
}

function fmtTick(v) {
  const a = Math.abs(v);
  if (a === 0) return '0';
  if (a >= 1e4 || a < 1e-3) return v.toExponential(1);
  return String(Number(v.toPrecision(4)));
}

function extent(arrays) {
  let lo = Infinity, hi = -Infinity;
  for (const a of arrays) for (const v of a) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (!Number.isFinite(lo)) return [0, 1];
  if (hi === lo) { const d = Math.abs(lo) * 0.1 || 1; return [lo - d, hi + d]; }
  return [lo, hi];
}

// series: [{name, x: [], y: [], color, source, width, dash}]; bands: [{x, lo: [], hi: [], color}].
// Returns {svg, xScale, setCursor(x)}.
export function lineChart({ title, xLabel, yLabel, series, bands = [], width = 560, height = 260,
  cursor = false }) {
  const m = { l: 58, r: 12, t: 38, b: 40 };
  const svg = el('svg', { viewBox: `0 0 ${width} ${height}`, class: 'chart', role: 'img',
    style: `width: ${width}px` });
  el('title', {}, svg).textContent = title;
  const xs = extent(series.map((s) => s.x).concat(bands.map((b) => b.x)));
  const ys = extent(series.map((s) => s.y).concat(bands.map((b) => b.lo), bands.map((b) => b.hi)));
  const pad = (ys[1] - ys[0]) * 0.05;
  ys[0] -= pad; ys[1] += pad;
  const sx = (v) => m.l + (v - xs[0]) / (xs[1] - xs[0]) * (width - m.l - m.r);
  const sy = (v) => height - m.b - (v - ys[0]) / (ys[1] - ys[0]) * (height - m.t - m.b);
  const f = (v) => v.toFixed(1);

  el('text', { x: m.l, y: 16, class: 'chart-title' }, svg).textContent = title;
  const axes = el('g', { class: 'axes' }, svg);
  for (const t of niceTicks(ys[0], ys[1])) {
    el('line', { x1: m.l, x2: width - m.r, y1: f(sy(t)), y2: f(sy(t)), class: 'grid' }, axes);
    el('text', { x: m.l - 6, y: f(sy(t) + 4), 'text-anchor': 'end' }, axes).textContent = fmtTick(t);
  }
  for (const t of niceTicks(xs[0], xs[1], 6)) {
    el('line', { x1: f(sx(t)), x2: f(sx(t)), y1: m.t, y2: height - m.b, class: 'grid' }, axes);
    el('text', { x: f(sx(t)), y: height - m.b + 16, 'text-anchor': 'middle' }, axes).textContent = fmtTick(t);
  }
  el('rect', { x: m.l, y: m.t, width: width - m.l - m.r, height: height - m.t - m.b, class: 'frame' }, axes);
  el('text', { x: (m.l + width - m.r) / 2, y: height - 6, 'text-anchor': 'middle', class: 'label' }, axes)
    .textContent = xLabel;
  el('text', { x: 12, y: (m.t + height - m.b) / 2, 'text-anchor': 'middle', class: 'label',
    transform: `rotate(-90 12 ${(m.t + height - m.b) / 2})` }, axes).textContent = yLabel;

  for (const b of bands) {
    let d = '';
    for (let i = 0; i < b.x.length; i++) d += `${i ? 'L' : 'M'}${f(sx(b.x[i]))},${f(sy(b.hi[i]))}`;
    for (let i = b.x.length - 1; i >= 0; i--) d += `L${f(sx(b.x[i]))},${f(sy(b.lo[i]))}`;
    if (b.x.length) el('path', { d: d + 'Z', fill: b.color, 'fill-opacity': 0.18, stroke: 'none', class: 'band' }, svg);
  }
  for (const s of series) {
    let d = '';
    for (let i = 0; i < s.x.length; i++) d += `${i ? 'L' : 'M'}${f(sx(s.x[i]))},${f(sy(s.y[i]))}`;
    const p = el('path', { d, fill: 'none', stroke: s.color, 'stroke-width': s.width ?? 1.6,
      class: 'curve', 'data-source': s.source ?? '', 'data-points': s.x.length }, svg);
    if (s.dash) p.setAttribute('stroke-dasharray', s.dash);
    el('title', {}, p).textContent = s.name;
  }
  // Legend.
  const named = series.filter((s) => s.name).concat(bands.filter((b) => b.name).map((b) => ({ ...b, band: true })));
  let lx = m.l + 8;
  const legend = el('g', { class: 'legend' }, svg);
  if (named.length > 1) {
    for (const s of named) {
      if (s.band) el('rect', { x: lx, y: m.t - 16, width: 14, height: 8, fill: s.color, 'fill-opacity': 0.3 }, legend);
      else el('line', { x1: lx, x2: lx + 14, y1: m.t - 12, y2: m.t - 12, stroke: s.color, 'stroke-width': 2,
        'stroke-dasharray': s.dash ?? '' }, legend);
      const t = el('text', { x: lx + 18, y: m.t - 8 }, legend);
      t.textContent = s.name;
      lx += 26 + 6.2 * s.name.length;
      if (lx > width - 80) break;
    }
  }
  let cursorLine = null;
  if (cursor) cursorLine = el('line', { x1: m.l, x2: m.l, y1: m.t, y2: height - m.b, class: 'cursor' }, svg);
  return {
    svg,
    setCursor(x) {
      if (!cursorLine) return;
      const px = f(sx(Math.min(Math.max(x, xs[0]), xs[1])));
      cursorLine.setAttribute('x1', px);
      cursorLine.setAttribute('x2', px);
    },
  };
}
