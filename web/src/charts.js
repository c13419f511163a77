// Line charts in plain SVG, with hover, drag-zoom, log y, smoothing, legend toggles and export.
// Every drawn curve is a <path class="curve"> with one vertex per data point (in the default
// state) and data-source naming where its values come from in the report data
// ("runs/0/log/best"), so a test can check that each curve has all its points.
const NS = 'http://www.w3.org/2000/svg';

// Tableau 10, then 10 more that differ from them and from their neighbours (no second red).
export const PALETTE = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b',
  '#e377c2', '#7f7f7f', '#bcbd22', '#17becf', '#000075', '#e7ba52', '#637939', '#f032e6',
  '#98df8a', '#911eb4', '#aec7e8', '#000000', '#fabed4', '#00a86b'];

const set = (e, attrs) => {
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
};
const mk = (e, attrs, parent, text) => {
  set(e, attrs);
  if (text) e.textContent = text;
  parent?.appendChild(e);
  return e;
};
const sv = (name, attrs = {}, parent, text) =>
  mk(document.createElementNS(NS, name), attrs, parent, text);
const ht = (tag, attrs = {}, parent, text) => mk(document.createElement(tag), attrs, parent, text);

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

// Powers of ten in [lo, hi] (0 < lo < hi), every k-th one when there are many, with the 2 and 5
// multiples when there are few; linear ticks inside one decade.
function logTicks(lo, hi) {
  const a = Math.floor(Math.log10(lo)), b = Math.ceil(Math.log10(hi));
  const step = Math.max(1, Math.ceil((b - a) / 6));
  const ticks = [];
  for (let e = a; e <= b; e += step) {
    for (const k of b - a <= 2 ? [1, 2, 5] : [1]) {
      const v = k * 10 ** e;
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push(v);
    }
  }
  return ticks.length >= 2 ? ticks : niceTicks(lo, hi);
}

function fmtTick(v) {
  const a = Math.abs(v);
  if (a === 0) return '0';
  if (a >= 1e4 || a < 1e-3) return v.toExponential(1).replace('.0e', 'e').replace('e+', 'e');
  return String(Number(v.toPrecision(4)));
}

const clampW = (v) => Math.min(0.99, Math.max(0, +v || 0));
const fmtVal = (v) => (Number.isFinite(v) ? String(Number(v.toPrecision(6))) : '-');
const fileName = (t) => (t || 'chart').replace(/[^\w.-]+/g, '_').replace(/^_+|_+$/g, '') || 'chart';

// [lo, hi] of the values that pass keep(), null when none does.
function extent(arrays, keep = Number.isFinite) {
  let lo = Infinity, hi = -Infinity;
  for (const a of arrays) {
    for (const v of a) if (keep(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  }
  return Number.isFinite(lo) ? [lo, hi] : null;
}

// TensorBoard's smoothing: an exponential moving average, debiased so it starts at the data.
function ema(y, w) {
  let last = 0, n = 0;
  return y.map((v) => {
    if (!Number.isFinite(v)) return v;
    last = last * w + (1 - w) * v;
    return last / (1 - w ** ++n);
  });
}

// Index of the element of sorted xs nearest to v (-1 when empty).
function nearest(xs, v) {
  let lo = 0, hi = xs.length - 1;
  if (hi < 0) return -1;
  while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (xs[mid] < v) lo = mid; else hi = mid; }
  return Math.abs(xs[lo] - v) <= Math.abs(xs[hi] - v) ? lo : hi;
}

function download(blob, name) {
  const a = ht('a', { download: name, href: URL.createObjectURL(blob) });
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

function csvCell(v) {
  if (typeof v !== 'string') return Number.isFinite(v) ? String(v) : '';  // gaps stay empty
  return /[",\n]/.test(v) ? `"${v.replace(/"/g, '""')}"` : v;
}

// Wide (x, one column per series) when all series share their x values, long otherwise.
function toCsv(series) {
  const names = series.map((s, i) => s.name || s.source || `series${i + 1}`);
  const x0 = series[0]?.x ?? [];
  const shared = series.every((s) => s.x.length === x0.length && s.x.every((v, i) => v === x0[i]));
  const rows = [];
  if (shared) {
    rows.push(['x', ...names]);
    x0.forEach((x, i) => rows.push([x, ...series.map((s) => s.y[i])]));
  } else {
    rows.push(['series', 'x', 'y']);
    series.forEach((s, k) => s.x.forEach((x, i) => rows.push([names[k], x, s.y[i]])));
  }
  return rows.map((r) => r.map(csvCell).join(',')).join('\n') + '\n';
}

// The styles that matter for drawing, copied onto a clone, since an SVG drawn as an image sees
// no page stylesheet.
const STYLES = ['fill', 'fill-opacity', 'stroke', 'stroke-width', 'stroke-dasharray', 'opacity',
  'font-size', 'font-weight', 'font-family', 'display'];

function toPng(svg, width, height, name) {
  const clone = svg.cloneNode(true);
  const src = svg.querySelectorAll('*'), dst = clone.querySelectorAll('*');
  src.forEach((e, i) => {
    if (e.closest('defs') || e.tagName === 'title') return;  // display:none would unclip
    const cs = getComputedStyle(e);
    dst[i].setAttribute('style', STYLES.map((p) => `${p}:${cs.getPropertyValue(p)}`).join(';'));
  });
  clone.querySelectorAll('.chart-hit,.chart-sel,.chart-xhair').forEach((e) => e.remove());
  clone.setAttribute('width', width);
  clone.setAttribute('height', height);
  clone.removeAttribute('style');
  const img = new Image();
  img.onload = () => {
    const c = document.createElement('canvas');
    c.width = 2 * width; c.height = 2 * height;
    const ctx = c.getContext('2d');
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, c.width, c.height);
    ctx.drawImage(img, 0, 0, c.width, c.height);
    c.toBlob((b) => download(b, `${name}.png`), 'image/png');
  };
  img.src = 'data:image/svg+xml;charset=utf-8,' +
    encodeURIComponent(new XMLSerializer().serializeToString(clone));
}

let uid = 0;

// series: [{name, x: [], y: [], color, source, width, dash}]; bands: [{name, x, lo: [], hi: [],
// color}]. logY, smoothing: the initial state of the toolbar; id: the box's data-chart.
// Returns {el: the box (toolbar, svg, tooltip), svg, setCursor(x), setData({series, bands})}.
export function lineChart({ title, xLabel, yLabel, series, bands = [], width = 560, height = 260,
  cursor = false, logY = false, smoothing = 0, id }) {
  const box = ht('div', { class: 'chart-box' });
  if (id != null) box.dataset.chart = id;
  const tools = ht('div', { class: 'chart-tools' }, box);
  const btn = (cls, text, title = '') => ht('button', { class: cls, title }, tools, text);
  const bReset = btn('chart-reset', 'reset', 'full extent (or double-click the plot)');
  const bLog = btn('chart-log', 'log y');
  ht('span', {}, tools, 'smooth');
  const smooth = ht('input', { class: 'chart-smooth', type: 'range', min: 0, max: 0.99,
    step: 0.01, title: 'smoothing (exponential moving average)' }, tools);
  const sLabel = ht('span', { class: 'chart-smooth-val' }, tools);
  const bPng = btn('chart-png', 'png', 'download as PNG');
  const bCsv = btn('chart-csv', 'csv', 'download the data as CSV');

  const svg = sv('svg', { viewBox: `0 0 ${width} ${height}`, class: 'chart', role: 'img',
    style: `width: ${width}px` }, box);
  const tip = ht('div', { class: 'chart-tip', style: 'display: none' }, box);
  sv('title', {}, svg, title);
  sv('text', { x: 58, y: 16, class: 'chart-title' }, svg, title);
  const clipId = `chart-clip-${++uid}`;
  const clipRect = sv('rect', {}, sv('clipPath', { id: clipId }, sv('defs', {}, svg)));
  const axes = sv('g', { class: 'axes' }, svg);
  const plot = sv('g', { class: 'plot', 'clip-path': `url(#${clipId})` }, svg);
  const cursorLine = cursor ? sv('line', { class: 'cursor' }, svg) : null;
  const xhair = sv('g', { class: 'chart-xhair', display: 'none' }, svg);
  const legend = sv('g', { class: 'legend' }, svg);
  const hit = sv('rect', { class: 'chart-hit', fill: 'transparent' }, svg);
  const sel = sv('rect', { class: 'chart-sel', display: 'none' }, svg);

  const m = { l: 58, r: 12, t: 38, b: 40 };
  let view = { x: null, y: null };  // null: the full extent of what is shown
  let log = false, w = clampW(smoothing), cursorX = null, cur, xAll;
  smooth.value = w;
  const hidden = new Set(), entries = new Map();  // entries: legend entry of each named one
  const key = (s) => (s.lo ? 'b:' : 's:') + s.name;
  const shown = (s) => !s.name || !hidden.has(key(s));

  // For new data: the legend, in rows that wrap (the plot starts below them), the x extent and
  // whether a log axis can show anything.
  function prepare() {
    xAll = extent(series.concat(bands).map((s) => s.x)) ?? [0, 1];
    legend.replaceChildren();
    entries.clear();
    const named = series.concat(bands).filter((s) => s.name);
    let lx = m.l + 8, row = 0;
    if (named.length > 1) {
      for (const s of named) {
        const wEntry = 26 + 6.2 * s.name.length;
        if (lx + wEntry > width - m.r && lx > m.l + 8) { lx = m.l + 8; row++; }
        const y = 30 + 14 * row;
        const g = sv('g', { class: 'legend-item' }, legend);
        const c = s.color;
        if (s.lo) {
          sv('rect', { x: lx, y: y - 4, width: 14, height: 8, fill: c, 'fill-opacity': 0.3 }, g);
        } else {
          sv('line', { x1: lx, x2: lx + 14, y1: y, y2: y, stroke: c, 'stroke-width': 2,
            'stroke-dasharray': s.dash ?? '' }, g);
        }
        sv('text', { x: lx + 18, y: y + 4 }, g, s.name);
        sv('rect', { x: lx - 2, y: y - 7, width: wEntry - 6, height: 14, fill: 'transparent' }, g);
        g.addEventListener('click', () => {
          if (hidden.has(key(s))) hidden.delete(key(s)); else hidden.add(key(s));
          render();
        });
        entries.set(s, g);
        lx += wEntry;
      }
    }
    m.t = 38 + 14 * row;
    for (const e of [clipRect, hit]) set(e, { x: m.l, y: m.t, width: pw(), height: ph() });
    const pos = series.concat(bands).some((s) =>
      [s.y, s.lo, s.hi].some((a) => a?.some((v) => v > 0)));
    bLog.disabled = !pos;
    bLog.title = pos ? 'logarithmic y axis' : 'no positive values: a log axis cannot show them';
    if (!pos) log = false;
  }

  // The ranges shown: the view where zoomed, else the extent of what is visible (x of all).
  function ranges() {
    const [x0, x1] = view.x ?? xAll;
    let y = view.y;
    if (!y) {
      const vis = series.filter(shown).map((s) => s.y)
        .concat(...bands.filter(shown).map((b) => [b.lo, b.hi]));
      // 5 % margins, in log10 units on a log axis.
      const e = extent(vis, log ? (v) => v > 0 : Number.isFinite);
      const [a, b] = e ? e.map(T) : log ? [-1, 1] : [0, 1];
      const pad = b > a ? (b - a) * 0.05 : log ? 0.5 : Math.abs(a) * 0.1 || 1;
      y = [a - pad, b + pad].map((v) => (log ? 10 ** v : v));
    }
    return { x0: x1 > x0 ? x0 : x0 - 0.5, x1: x1 > x0 ? x1 : x0 + 0.5, y0: y[0], y1: y[1] };
  }

  const T = (v) => (log ? Math.log10(v) : v);
  const f = (v) => Math.max(-1e7, Math.min(1e7, v)).toFixed(1);  // far-off points stay short
  const pw = () => width - m.l - m.r, ph = () => height - m.t - m.b;
  const sx = (v) => m.l + (v - cur.x0) / (cur.x1 - cur.x0) * pw();
  const sy = (v) => height - m.b - (T(v) - T(cur.y0)) / (T(cur.y1) - T(cur.y0)) * ph();
  const ix = (px) => cur.x0 + (px - m.l) / pw() * (cur.x1 - cur.x0);
  const iy = (py) => {
    const t = T(cur.y0) + (height - m.b - py) / ph() * (T(cur.y1) - T(cur.y0));
    return log ? 10 ** t : t;
  };
  const drawable = (v) => Number.isFinite(v) && (!log || v > 0);
  let smoothed = new Map();  // series -> its smoothed values, made once per render
  const shownY = (s) => smoothed.get(s) ?? s.y;

  // A curve through the drawable points; an undrawable one breaks it (the next starts with M).
  function curve(xs, ys) {
    let d = '', pen = false;
    for (let i = 0; i < xs.length; i++) {
      if (!drawable(ys[i]) || !Number.isFinite(xs[i])) { pen = false; continue; }
      d += `${pen ? 'L' : 'M'}${f(sx(xs[i]))},${f(sy(ys[i]))}`;
      pen = true;
    }
    return d;
  }

  function render() {
    cur = ranges();
    smoothed = new Map(w > 0 ? series.map((s) => [s, ema(s.y, w)]) : []);
    axes.replaceChildren();
    plot.replaceChildren();
    const yt = log ? logTicks(cur.y0, cur.y1) : niceTicks(cur.y0, cur.y1);
    for (const t of yt) {
      sv('line', { x1: m.l, x2: width - m.r, y1: f(sy(t)), y2: f(sy(t)), class: 'grid' }, axes);
      sv('text', { x: m.l - 6, y: f(sy(t) + 4), 'text-anchor': 'end', class: 'tick-y' }, axes,
        fmtTick(t));
    }
    for (const t of niceTicks(cur.x0, cur.x1, 6)) {
      sv('line', { x1: f(sx(t)), x2: f(sx(t)), y1: m.t, y2: height - m.b, class: 'grid' }, axes);
      sv('text', { x: f(sx(t)), y: height - m.b + 16, 'text-anchor': 'middle', class: 'tick-x' },
        axes, fmtTick(t));
    }
    sv('rect', { x: m.l, y: m.t, width: pw(), height: ph(), class: 'frame' }, axes);
    const mid = (m.t + height - m.b) / 2;
    sv('text', { x: (m.l + width - m.r) / 2, y: height - 6, 'text-anchor': 'middle',
      class: 'label' }, axes, xLabel);
    sv('text', { x: 12, y: mid, 'text-anchor': 'middle', class: 'label',
      transform: `rotate(-90 12 ${mid})` }, axes, yLabel);

    // Bands: on a log axis a non-positive bound sits at the bottom of the plot.
    const by = (v) => (drawable(v) ? v : cur.y0);
    for (const b of bands.filter(shown)) {
      if (!b.x.length) continue;
      let d = '';
      const pt = (i, v) => `${f(sx(b.x[i]))},${f(sy(by(v)))}`;
      for (let i = 0; i < b.x.length; i++) d += `${i ? 'L' : 'M'}${pt(i, b.hi[i])}`;
      for (let i = b.x.length - 1; i >= 0; i--) d += `L${pt(i, b.lo[i])}`;
      sv('path', { d: d + 'Z', fill: b.color, 'fill-opacity': 0.18, stroke: 'none', class: 'band' },
        plot);
    }
    for (const s of series.filter(shown)) {
      const attrs = { fill: 'none', stroke: s.color, 'stroke-width': s.width ?? 1.6 };
      if (s.dash) attrs['stroke-dasharray'] = s.dash;
      // The raw curve stays, faint, under the smoothed one (not class curve: it is no data).
      if (w > 0) sv('path', { ...attrs, d: curve(s.x, s.y), class: 'curve-raw', opacity: 0.25 },
        plot);
      const p = sv('path', { ...attrs, d: curve(s.x, shownY(s)), class: 'curve',
        'data-source': s.source ?? '', 'data-points': s.x.length }, plot);
      sv('title', {}, p, s.name);
    }
    for (const [s, g] of entries) g.classList.toggle('off', !shown(s));
    bLog.classList.toggle('on', log);
    sLabel.textContent = w.toFixed(2);
    placeCursor();
  }

  function placeCursor() {
    if (!cursorLine) return;
    const x = Math.min(Math.max(cursorX ?? -Infinity, xAll[0]), xAll[1]);
    const px = f(sx(x));
    set(cursorLine, { x1: px, x2: px, y1: m.t, y2: height - m.b });
    cursorLine.style.display = x >= cur.x0 && x <= cur.x1 ? '' : 'none';
  }

  // Pointer position in the svg's own coordinates (it may be scaled to fit its container).
  const local = (e) => {
    const r = svg.getBoundingClientRect();
    return [(e.clientX - r.left) * width / r.width, (e.clientY - r.top) * height / r.height];
  };
  const clampP = ([px, py]) => [Math.min(Math.max(px, m.l), width - m.r),
    Math.min(Math.max(py, m.t), height - m.b)];

  function hover(e) {
    const xd = ix(local(e)[0]);
    const vis = series.filter(shown).concat(bands.filter(shown));
    let xn = null;
    for (const s of vis) {
      const i = nearest(s.x, xd);
      if (i >= 0 && (xn == null || Math.abs(s.x[i] - xd) < Math.abs(xn - xd))) xn = s.x[i];
    }
    if (xn == null) return leave();
    xhair.replaceChildren();
    xhair.removeAttribute('display');
    sv('line', { x1: f(sx(xn)), x2: f(sx(xn)), y1: m.t, y2: height - m.b }, xhair);
    tip.replaceChildren();
    ht('div', { class: 'chart-tip-x' }, tip, `${xLabel || 'x'}: ${fmtVal(xn)}`);
    for (const s of vis) {
      const i = nearest(s.x, xn);
      const row = ht('div', {}, tip);
      ht('i', { style: `background:${s.color}` }, row);
      const name = s.name || yLabel || 'y';
      if (s.lo) { row.append(`${name}: ${fmtVal(s.lo[i])} .. ${fmtVal(s.hi[i])}`); continue; }
      const v = shownY(s)[i];
      row.append(`${name}: ${fmtVal(v)}${w > 0 ? ` (raw ${fmtVal(s.y[i])})` : ''}`);
      if (drawable(v)) {
        sv('circle', { cx: f(sx(s.x[i])), cy: f(sy(v)), r: 3, fill: s.color }, xhair);
      }
    }
    const br = box.getBoundingClientRect();
    tip.style.display = '';
    let left = e.clientX - br.left + 14;
    if (left + tip.offsetWidth > br.width) left = e.clientX - br.left - tip.offsetWidth - 14;
    tip.style.left = `${Math.max(0, left)}px`;
    tip.style.top = `${e.clientY - br.top + 12}px`;
  }
  function leave() {
    xhair.setAttribute('display', 'none');
    tip.style.display = 'none';
  }

  // Drag a rectangle to zoom into it; a side under 5 px keeps that axis as it is (a click
  // changes nothing).
  let start = null;
  const selRect = (a, b) => ({ x: Math.min(a[0], b[0]), y: Math.min(a[1], b[1]),
    width: Math.abs(a[0] - b[0]), height: Math.abs(a[1] - b[1]) });
  const drag = (e) => set(sel, selRect(start, clampP(local(e))));
  function drop(e) {
    window.removeEventListener('mousemove', drag);
    window.removeEventListener('mouseup', drop);
    sel.setAttribute('display', 'none');
    const r = selRect(start, clampP(local(e)));
    start = null;
    if (r.width < 5 && r.height < 5) return;
    view = {
      x: r.width >= 5 ? [ix(r.x), ix(r.x + r.width)] : [cur.x0, cur.x1],
      y: r.height >= 5 ? [iy(r.y + r.height), iy(r.y)] : [cur.y0, cur.y1],
    };
    render();
  }
  hit.addEventListener('mousemove', (e) => { if (!start) hover(e); });
  hit.addEventListener('mouseleave', leave);
  hit.addEventListener('mousedown', (e) => {
    if (e.button !== 0) return;
    e.preventDefault();  // no text selection while dragging
    leave();
    start = clampP(local(e));
    sel.removeAttribute('display');
    drag(e);
    window.addEventListener('mousemove', drag);
    window.addEventListener('mouseup', drop);
  });
  const reset = () => { view = { x: null, y: null }; render(); };
  hit.addEventListener('dblclick', reset);
  bReset.addEventListener('click', reset);
  bLog.addEventListener('click', () => { log = !log; view.y = null; render(); });
  smooth.addEventListener('input', () => { w = clampW(smooth.value); render(); });
  bPng.addEventListener('click', () => toPng(svg, width, height, fileName(title)));
  bCsv.addEventListener('click', () =>
    download(new Blob([toCsv(series)], { type: 'text/csv' }), `${fileName(title)}.csv`));

  prepare();
  log = !!logY && !bLog.disabled;
  render();
  return {
    el: box,
    svg,
    setCursor(x) { cursorX = x; placeCursor(); },
    // New data (e.g. another x axis): the zoom is reset unless keepView (more of the same
    // data, as a live run grows); the toolbar and hidden entries stay.
    setData(d, { keepView = false } = {}) {
      series = d.series ?? series;
      bands = d.bands ?? bands;
      if (!keepView) view = { x: null, y: null };
      prepare();
      render();
    },
  };
}
