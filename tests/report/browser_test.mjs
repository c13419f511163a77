// Opens an evogait report in Debian's headless chromium (playwright-core, never a downloaded
// browser) and checks what a person would: no console errors, no network requests, the 3-D
// canvas is not blank, the replay advances when played, every curve has all its points.
//   node tests/report/browser_test.mjs REPORT.html SCREENSHOT.png [--no-individual]
// With --no-individual: a report of a run stopped before its first generation, which says so
// instead of a replay.
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

import { checker, launch, watch } from './chromium.mjs';

const [report, screenshot, mode] = process.argv.slice(2);
const noIndividual = mode === '--no-individual';
if (!report || !screenshot) {
  console.error('usage: browser_test.mjs REPORT.html SCREENSHOT.png');
  process.exit(2);
}
const check = checker();

const browser = await launch();  // a fresh profile of its own
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const { errors, requests } = watch(page, (u) => /^(file|data):/.test(u));

  const t0 = Date.now();
  await page.goto(pathToFileURL(resolve(report)).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.evogaitReady === true, null, { timeout: 30000 });
  console.log(`     loaded in ${Date.now() - t0} ms`);
  await page.waitForTimeout(500);  // a few animation frames

  if (noIndividual) {
    const warn = await page.$eval('#best', (e) => e.textContent).catch(() => '');
    check(warn.includes('No individual to replay: the run stopped before its first generation was complete.'),
      'a run with no individual says so instead of a replay');
    check((await page.$('#replay-canvas')) === null, 'no 3-D canvas for it');
  } else {
    // Pixels of the WebGL canvas (preserveDrawingBuffer), copied through a 2-D canvas.
    const sample = () => page.evaluate(() => {
      const c = document.getElementById('replay-canvas');
      const w = c.width, h = c.height;
      const tmp = document.createElement('canvas');
      tmp.width = w; tmp.height = h;
      const ctx = tmp.getContext('2d');
      ctx.drawImage(c, 0, 0);
      const d = ctx.getImageData(0, 0, w, h).data;
      const colours = new Set();
      for (let i = 0; i < d.length; i += 4 * 97) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      return { colours: colours.size, pixels: Array.from(d.filter((_, i) => i % (4 * 61) < 3)) };
    });
    const hasCanvas = await page.$('#replay-canvas');
    check(hasCanvas !== null, '3-D canvas present');
    const before = await sample();
    check(before.colours > 20, `3-D canvas not blank (${before.colours} distinct colours sampled)`);

    const t1 = await page.$eval('#replay-time', (e) => e.textContent);
    await page.click('#replay-play');
    // Until a few frames have played: software WebGL on a loaded machine draws slowly, so wait
    // for the replay itself rather than a fixed time.
    await page
      .waitForFunction(() => Number(document.getElementById('replay-scrub').value) >= 3, null,
                       { timeout: 30000 })
      .catch(() => {});
    await page.click('#replay-play');  // pause
    const t2 = await page.$eval('#replay-time', (e) => e.textContent);
    const after = await sample();
    let changed = 0;
    for (let i = 0; i < before.pixels.length; i++) if (before.pixels[i] !== after.pixels[i]) changed++;
    check(changed > 50, `replay advances when played: ${changed} sampled pixel values changed`);
    check(parseFloat(t2) > parseFloat(t1), `replay clock advanced (${t1} -> ${t2})`);
    const scrub = await page.$eval('#replay-scrub', (e) => Number(e.value));
    check(scrub > 0, `scrub bar moved with the replay (frame ${scrub})`);

    // Every curve: as many vertices as its data has points, and all data present. The best
    // individual's series are drawn for the run chosen in the run selector: go through them all.
    const collect = (run) => page.evaluate((run) => {
      const data = JSON.parse(document.getElementById('evogait-data').textContent);
      const resolvePath = (p) => p.split('/').reduce((o, k) => (o == null ? undefined : o[k]), data);
      const out = [];
      for (const p of document.querySelectorAll('path.curve')) {
        const src = p.getAttribute('data-source');
        if (src.startsWith('compare/')) continue;  // computed from several runs: checked below
        const want = resolvePath(src);
        const vertices = (p.getAttribute('d').match(/[ML]/g) || []).length;
        const finite = (p.getAttribute('d').match(/-?\d+(\.\d+)?/g) || []).every((v) => Number.isFinite(Number(v)));
        out.push({ src, want: Array.isArray(want) ? want.length : -1, vertices, finite });
      }
      const expected = [];
      data.runs.forEach((r, i) => {
        for (const k of ['best', 'generation_best', 'mean']) expected.push(`runs/${i}/log/${k}`);
      });
      for (const k of ['forward', 'speed', 'height', 'roll', 'pitch', 'yaw']) expected.push(`runs/${run}/replay/series/${k}`);
      for (const j of Object.keys(data.runs[run].replay.series.joints)) expected.push(`runs/${run}/replay/series/joints/${j}`);
      return { out, expected, runs: data.runs.length };
    }, run);
    let runs = 1;
    for (let run = 0; run < runs; run++) {
      if (run > 0) {
        await page.selectOption('#run-select', String(run));
        await page.waitForFunction(() => window.evogaitReady === true, null, { timeout: 30000 });
      }
      const curves = await collect(run);
      runs = curves.runs;
      check(curves.out.length > 0, `run ${run}: ${curves.out.length} curves drawn`);
      for (const c of curves.out) {
        check(c.want > 0 && c.vertices === c.want && c.finite, `curve ${c.src}: ${c.vertices} of ${c.want} points`);
      }
      const drawn = new Set(curves.out.map((c) => c.src));
      for (const e of curves.expected) check(drawn.has(e), `curve ${e} is drawn`);
    }
    if (runs > 1) {
      await page.selectOption('#run-select', '0');
      await page.waitForFunction(() => window.evogaitReady === true, null, { timeout: 30000 });
    }

    // What the checks name: two runs have two names, the sigma panel of CMA-ES, a hover
    // shows the value, a zoom changes the axis, repeats of one setting drawn as quartiles.
    const names = await page.evaluate(() =>
      JSON.parse(document.getElementById('evogait-data').textContent).runs.map((r) => r.name));
    check(new Set(names).size === names.length, `every run has its own name: ${names.join(' | ')}`);
    if (names.length > 1) {
      const options = await page.$$eval('#run-select option', (os) => os.map((o) => o.textContent));
      check(options.join('|') === names.join('|'), `the run selector names them so: ${options.join(' | ')}`);
      const legend = await page.$$eval('.chart-box[data-chart="all-best"] .legend-item text',
        (ts) => ts.map((t) => t.textContent));
      check(legend.join('|') === names.join('|'), `the overlaid curves' legend too: ${legend.join(' | ')}`);
      const cmp = await page.evaluate(() => {
        const data = JSON.parse(document.getElementById('evogait-data').textContent);
        const xs = new Set(data.runs.flatMap((r) => r.log.evaluations));
        const p = document.querySelector('.chart-box[data-chart="compare"] path.curve');
        return { want: xs.size, got: p ? (p.getAttribute('d').match(/[ML]/g) || []).length : -1,
          bands: document.querySelectorAll('.chart-box[data-chart="compare"] path.band').length,
          rows: document.querySelectorAll('table.compare-table tr').length };
      });
      check(cmp.got === cmp.want && cmp.bands === 1,
        `repeats of one setting: median over ${cmp.got} of ${cmp.want} evaluation counts, a quartile band`);
      check(cmp.rows === 2, `the settings table has one setting (${cmp.rows - 1} rows)`);
    }
    for (let i = 0; i < names.length; i++) {
      const sigma = await page.$eval(`.chart-box[data-chart="sigma-${i}"] path.curve`,
        (p) => p.getAttribute('data-source')).catch(() => null);
      check(sigma === `runs/${i}/log/stats/sigma`, `run ${i}: the CMA-ES sigma panel is drawn (${sigma})`);
    }
    const chart = '.chart-box[data-chart="learning-0"]';
    const hit = await page.$(`${chart} rect.chart-hit`);
    await hit.scrollIntoViewIfNeeded();
    const r = await hit.boundingBox();
    await page.mouse.move(r.x + r.width * 0.99, r.y + r.height / 2);
    const want = await page.evaluate(() => {
      const b = JSON.parse(document.getElementById('evogait-data').textContent).runs[0].log.best;
      return String(Number(b[b.length - 1].toPrecision(6)));
    });
    const tip = await page.$eval(`${chart} .chart-tip`, (e) => (e.style.display === 'none' ? '' : e.textContent));
    check(tip.includes(`best so far: ${want}`), `a hover at the end shows the last best (${want}): ${tip}`);
    const ticks = () => page.$$eval(`${chart} text.tick-x`, (ts) => ts.map((t) => t.textContent).join(' '));
    const full = await ticks();
    await page.mouse.move(r.x + r.width * 0.1, r.y + r.height * 0.2);
    await page.mouse.down();
    await page.mouse.move(r.x + r.width * 0.45, r.y + r.height * 0.8, { steps: 4 });
    await page.mouse.up();
    const zoomed = await ticks();
    check(zoomed !== full, `a drag zooms: x ticks ${full} -> ${zoomed}`);
    await page.click(`${chart} button.chart-reset`);
    check((await ticks()) === full, 'reset restores the axis');

    // The other x axis: wall time.
    await page.click('#axis-wall');
    const wallCurves = await page.$$eval('#learning path.curve', (ps) => ps.length);
    check(wallCurves > 0, `learning curves against wall time (${wallCurves})`);

  }
  await page.screenshot({ path: screenshot, fullPage: true });
  check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
  check(requests.length === 0, `no network requests${requests.length ? ': ' + requests.join(' ') : ''}`);
} finally {
  await browser.close();
}
check.finish();
