// Bundles the report's charts (web/src/charts.js, style.js) into a page of test charts, opens it in
// Debian's headless chromium (playwright-core, never a downloaded browser) and checks what a
// person uses: hover values, drag-zoom and reset, log y, smoothing, legend toggles, PNG and CSV
// downloads; every curve keeps all its points; no console errors, no network requests.
//   node tests/report/charts_test.mjs [SCREENSHOT.png]   (also writes SCREENSHOT-export.png)
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

import { checker, launch, watch, webRequire } from './chromium.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const esbuild = webRequire('esbuild');
const screenshot = process.argv[2];

const check = checker();
// How the tooltip writes a value.
const fmt = (v) => String(Number(v.toPrecision(6)));

// The page: A has 3 series of 200 points (one with negative values) and a band, B only negative
// values on two different x arrays, C 20 series.
const entry = `
import { lineChart, PALETTE } from './charts.js';
import { CSS } from './style.js';
document.head.append(Object.assign(document.createElement('style'), { textContent: CSS }));
const x = Array.from({ length: 200 }, (_, i) => i);
const A = { exp: x.map((i) => Math.exp(i / 40)), sin: x.map((i) => Math.sin(i / 10)),
  lin: x.map((i) => 0.5 * i + 1) };
const a = lineChart({ id: 'a', title: 'test chart A', xLabel: 'step', yLabel: 'value', cursor: true,
  series: Object.entries(A).map(([name, y], i) => ({ name, x, y, color: PALETTE[i],
    source: 'A/' + name })),
  bands: [{ name: 'band', x, lo: A.lin.map((v) => v - 5), hi: A.lin.map((v) => v + 5),
    color: PALETTE[2] }] });
a.setCursor(50);
const neg = (name, n, k) => ({ name, x: x.slice(0, n), y: x.slice(0, n).map((i) => -k - i),
  color: PALETTE[k], source: 'B/' + name });
const b = lineChart({ id: 'b', title: 'test chart B', xLabel: 'step', yLabel: 'value',
  series: [neg('n1', 10, 1), neg('n2', 20, 0)] });
const c = lineChart({ id: 'c', title: 'test chart C', xLabel: 't', yLabel: 'rad', width: 1120,
  height: 320, series: Array.from({ length: 20 }, (_, k) => ({ name: 'joint' + k, x: x.slice(0, 50),
    y: x.slice(0, 50).map((i) => Math.sin(i / 5 + k)), color: PALETTE[k % PALETTE.length],
    source: 'C/' + k })) });
for (const ch of [a, b, c]) document.body.append(ch.el);
window.testData = { A };
`;

const dir = mkdtempSync(join(tmpdir(), 'charts-test-'));
const browser = await launch();
try {
  const js = (await esbuild.build({
    stdin: { contents: entry, resolveDir: resolve(here, '../../web/src'), loader: 'js' },
    bundle: true, format: 'iife', target: 'es2020', write: false, logLevel: 'warning',
  })).outputFiles[0].text;
  const html = join(dir, 'charts.html');
  writeFileSync(html, `<!doctype html><meta charset="utf-8"><title>charts</title><body>` +
    `<script>${js}</script></body>`);

  const page = await browser.newPage({ viewport: { width: 1280, height: 1000 },
    acceptDownloads: true });
  const { errors, requests } = watch(page, (u) => /^(file|data|blob):/.test(u));
  await page.goto(pathToFileURL(html).href, { waitUntil: 'load' });

  // Every curve: one M/L per data point, all numbers finite (what browser_test.mjs relies on).
  const curves = () => page.$$eval('path.curve', (ps) => ps.map((p) => {
    const d = p.getAttribute('d');
    return { src: p.dataset.source, name: p.querySelector('title')?.textContent, d,
      stroke: p.getAttribute('stroke'), want: Number(p.dataset.points),
      vertices: (d.match(/[ML]/g) || []).length, moves: (d.match(/M/g) || []).length,
      finite: (d.match(/-?[\d.]+(e[-+]?\d+)?/g) || []).every((v) => Number.isFinite(Number(v))) &&
        !/NaN|Infinity/.test(d) };
  }));
  const all = await curves();
  check(all.length === 25 && all.every((c) => c.vertices === c.want && c.want > 0 && c.finite),
    `default state: ${all.length} curves, each with one vertex per point, all finite`);
  const strokes = new Set(all.filter((c) => c.src.startsWith('C/')).map((c) => c.stroke));
  check(strokes.size === 20, `20 series get 20 distinct colours (${strokes.size})`);
  const dOf = (list, name) => list.find((c) => c.src === name)?.d;
  const A = (s) => `[data-chart=a] ${s}`;

  // Hover at x = 100: the tooltip lists x and each series' value there.
  const box = await page.locator(A('.chart-hit')).boundingBox();
  const px = (x) => box.x + (x / 199) * box.width;
  await page.mouse.move(px(100), box.y + box.height / 2);
  const tip = await page.locator(A('.chart-tip'));
  const want = await page.evaluate(() => [100, testData.A.exp[100], testData.A.sin[100]]);
  const tipText = await tip.innerText();
  check(await tip.isVisible() && tipText.includes(`step: ${want[0]}`) &&
    tipText.includes(`exp: ${fmt(want[1])}`) && tipText.includes(`sin: ${fmt(want[2])}`),
    `hover at x=100 shows the values: ${tipText.replace(/\n/g, ' | ')}`);
  check(await page.$eval(A('.chart-xhair'), (g) => g.getAttribute('display') !== 'none' &&
    g.querySelectorAll('line').length === 1 && g.querySelectorAll('circle').length === 3),
    'hover draws a crosshair and a dot on each series');
  await page.mouse.move(box.x + box.width / 2, box.y + box.height + 60);
  check(!(await tip.isVisible()), 'the tooltip hides when the pointer leaves');

  // Drag-zoom from x = 40 to 120, then reset (button) and double-click.
  const xTicks = () => page.$$eval(A('text.tick-x'), (ts) => ts.map((t) => Number(t.textContent)));
  const before = await xTicks();
  const zoom = async () => {
    await page.mouse.move(px(40), box.y + 10);
    await page.mouse.down();
    await page.mouse.move(px(80), box.y + box.height / 2, { steps: 4 });
    check(await page.locator(A('.chart-sel')).isVisible(), 'a selection rectangle while dragging');
    await page.mouse.move(px(120), box.y + box.height - 10, { steps: 4 });
    await page.mouse.up();
    const t = await xTicks();
    check(t[0] !== before[0] && t.at(-1) !== before.at(-1) && t[0] >= 40 && t.at(-1) <= 120,
      `drag-zoom 40..120: x ticks ${before.join(' ')} -> ${t.join(' ')}`);
    const z = await curves();
    check(z.every((c) => c.vertices === c.want && c.finite), 'zoomed curves keep all their points');
  };
  await zoom();
  await page.click(A('button.chart-reset'));
  const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);
  check(same(await xTicks(), before), 'reset restores the x ticks');
  await zoom();
  await page.mouse.dblclick(px(100), box.y + box.height / 2);
  check(same(await xTicks(), before), 'double-click restores the x ticks');
  await page.mouse.click(px(100), box.y + box.height / 2);
  check(same(await xTicks(), before), 'a click does not zoom');

  // Log y.
  await page.click(A('button.chart-log'));
  const yTicks = await page.$$eval(A('text.tick-y'), (ts) => ts.map((t) => t.textContent));
  check(await page.locator(A('button.chart-log.on')).count() === 1 && yTicks.length >= 3 &&
    yTicks.every((t) => Math.abs(Math.log10(Number(t)) - Math.round(Math.log10(Number(t)))) < 1e-9),
    `log y: ticks are powers of ten (${yTicks.join(' ')})`);
  const logCurves = (await curves()).filter((c) => c.src.startsWith('A/'));
  const sin = logCurves.find((c) => c.src === 'A/sin');
  check(logCurves.every((c) => c.finite && c.d.startsWith('M')) && sin.moves > 1,
    `log y: paths finite, the negative series broken into ${sin.moves} pieces`);
  await page.click(A('button.chart-log'));
  check(dOf(await curves(), 'A/exp') === dOf(all, 'A/exp'), 'log y off restores the curve');
  const bLog = page.locator('[data-chart=b] button.chart-log');
  check(await bLog.isDisabled() && /positive/.test(await bLog.getAttribute('title')),
    `no positive values: log y disabled ("${await bLog.getAttribute('title')}")`);

  // Smoothing.
  const smooth = (v) => page.$eval(A('input.chart-smooth'), (e, v) => {
    e.value = v;
    e.dispatchEvent(new Event('input', { bubbles: true }));
  }, v);
  await smooth('0.9');
  const sm = await curves();
  check(dOf(sm, 'A/exp') !== dOf(all, 'A/exp') && dOf(sm, 'A/lin') !== dOf(all, 'A/lin') &&
    await page.locator(A('path.curve-raw')).count() === 3 &&
    (await page.locator(A('.chart-smooth-val')).innerText()) === '0.90',
    'smoothing 0.9 changes the curves, keeps the raw ones faint, shows 0.90');
  await page.mouse.move(px(100), box.y + box.height / 2);
  check((await tip.innerText()).includes(`(raw ${fmt(want[2])})`),
    'smoothed tooltip gives the raw value too');
  await page.mouse.move(0, 0);
  await smooth('0');
  check(dOf(await curves(), 'A/sin') === dOf(all, 'A/sin') &&
    await page.locator(A('path.curve-raw')).count() === 0,
    'smoothing 0 restores the curves exactly');

  // Legend toggles.
  const entrySin = page.locator(A('.legend-item'), { hasText: /^sin$/ });
  const sinShown = async () => page.$$eval(A('path.curve'), (ps) =>
    ps.some((p) => p.dataset.source === 'A/sin' && getComputedStyle(p).display !== 'none'));
  await entrySin.click();
  check(!(await sinShown()) && /\boff\b/.test(await entrySin.getAttribute('class')),
    'a legend click hides the series and greys its entry');
  await entrySin.click();
  check(await sinShown() && dOf(await curves(), 'A/sin') === dOf(all, 'A/sin'),
    'a second click shows it again');
  const yMax = () => page.$$eval(A('text.tick-y'), (ts) =>
    Math.max(...ts.map((t) => Number(t.textContent))));
  const entryExp = page.locator(A('.legend-item'), { hasText: /^exp$/ });
  const yBefore = await yMax();
  await entryExp.click();
  const yHidden = await yMax();
  await entryExp.click();
  check(yBefore >= 140 && yHidden < 110 && await yMax() === yBefore,
    `a hidden series leaves the y extent (top tick ${yBefore} -> ${yHidden} -> ${await yMax()})`);

  // Downloads.
  const get = async (sel) => {
    const [dl] = await Promise.all([page.waitForEvent('download', { timeout: 10000 }),
      page.click(sel)]);
    return { name: dl.suggestedFilename(), data: readFileSync(await dl.path()) };
  };
  const png = await get(A('button.chart-png'));
  if (screenshot) writeFileSync(screenshot.replace(/(\.png)?$/, '-export.png'), png.data);
  const sig = [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a];
  check(png.name === 'test_chart_A.png' && sig.every((b, i) => png.data[i] === b) &&
    png.data.readUInt32BE(16) === 1120, `PNG download ${png.name}: ${png.data.length} bytes, ` +
    `${png.data.readUInt32BE(16)}x${png.data.readUInt32BE(20)}`);
  const csv = await get(A('button.chart-csv'));
  const lines = csv.data.toString().split('\n');
  const row1 = await page.evaluate(() =>
    [0, ...['exp', 'sin', 'lin'].map((k) => testData.A[k][0])].join(','));
  check(csv.name === 'test_chart_A.csv' && lines[0] === 'x,exp,sin,lin' && lines[1] === row1 &&
    lines.length === 202, `CSV download ${csv.name}: ${lines[0]} / ${lines[1]} / ...`);
  const csvB = (await get('[data-chart=b] button.chart-csv')).data.toString().split('\n');
  check(csvB[0] === 'series,x,y' && csvB[1] === 'n1,0,-1' && csvB.length === 32,
    `series on different x: long CSV (${csvB[0]} / ${csvB[1]})`);

  if (screenshot) {
    await page.mouse.move(px(100), box.y + box.height / 2);
    await page.screenshot({ path: screenshot, fullPage: true });
  }
  check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
  check(requests.length === 0,
    `no network requests${requests.length ? ': ' + requests.join(' ') : ''}`);
} finally {
  await browser.close();
  rmSync(dir, { recursive: true, force: true });
}
check.finish();
