// `evogait dashboard` in Debian's headless chromium (playwright-core) while a run is still
// learning into the database: the list shows it running, its page's learning curve gains points
// as generations arrive (server-sent events), the sigma panel of CMA-ES is there, a hover shows
// a value and a drag zooms; nothing is fetched from anywhere but the dashboard.
//   node tests/report/dashboard_browser_test.mjs URL SCREENSHOT.png
import { checker, launch, watch } from './chromium.mjs';

const [url, screenshot] = process.argv.slice(2);
if (!url || !screenshot) {
  console.error('usage: dashboard_browser_test.mjs URL SCREENSHOT.png');
  process.exit(2);
}
const check = checker();

const browser = await launch();
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const { errors, requests: foreign } = watch(page, (u) => u.startsWith(url) || u.startsWith('data:'));

  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.evogaitReady === true, null, { timeout: 30000 });
  const rows = await page.$$eval('#runs-table tr', (trs) => trs.slice(1).map((tr) => tr.textContent));
  check(rows.length === 1 && rows[0].includes('running'), `the list shows the run learning: ${rows[0]}`);
  const name = await page.$eval('#runs-table tr:nth-child(2) td:nth-child(2)', (e) => e.textContent);
  check(/ #?\d*|-/.test(name) && name.length > 0, `the run has its name: ${name}`);

  await page.click('#runs-table a');
  await page.waitForURL(/\/runs\/\d+$/);
  await page.waitForFunction(() => window.evogaitLive && document.querySelector('#learning path.curve'),
    null, { timeout: 30000 });
  const points = () => page.$eval('path.curve[data-source="runs/0/log/best"]',
    (p) => (p.getAttribute('d').match(/[ML]/g) || []).length);
  const before = await points();
  const title = await page.$eval('header h1', (e) => e.textContent);
  check(/#\d+$/.test(title), `the page is named "name #id": ${title}`);
  // Up to 30 s for two more generations to reach the page.
  let after = before;
  const t0 = Date.now();
  while (after < before + 2 && Date.now() - t0 < 30000) {
    await page.waitForTimeout(500);
    after = await points();
  }
  check(after >= before + 2, `the learning curve grows while the run learns: ${before} -> ${after} points in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  const live = await page.$eval('#live-state', (e) => e.textContent);
  check(live.startsWith('live'), `the page says it is live: "${live}"`);
  const events = await page.evaluate(() => window.evogaitLive.events);
  check(events >= 1, `${events} generation events received`);

  const sigma = await page.$('.chart-box[data-chart="sigma-0"] path.curve');
  check(sigma !== null, 'the CMA-ES sigma panel is drawn');
  // Both read at once: another generation may arrive between two reads.
  const both = await page.evaluate(() => {
    const n = (sel) => (document.querySelector(sel).getAttribute('d').match(/[ML]/g) || []).length;
    return { sigma: n('.chart-box[data-chart="sigma-0"] path.curve'),
      best: n('path.curve[data-source="runs/0/log/best"]') };
  });
  check(both.sigma === both.best && both.sigma >= after,
    `the sigma panel grows with the curve (${both.sigma} points, the curve ${both.best})`);

  // Hover and zoom on the learning curve.
  const box = '.chart-box[data-chart="learning-0"]';
  const hit = await page.$(`${box} rect.chart-hit`);
  await hit.scrollIntoViewIfNeeded();
  const r = await hit.boundingBox();
  await page.mouse.move(r.x + r.width * 0.6, r.y + r.height / 2);
  const tip = await page.$eval(`${box} .chart-tip`, (e) => (e.style.display !== 'none' ? e.textContent : ''));
  check(/best so far: -?\d/.test(tip), `a hover shows the values: ${tip}`);
  const ticks = () => page.$$eval(`${box} text.tick-x`, (ts) => ts.map((t) => t.textContent).join(' '));
  const full = await ticks();
  await page.mouse.move(r.x + r.width * 0.2, r.y + r.height * 0.3);
  await page.mouse.down();
  await page.mouse.move(r.x + r.width * 0.5, r.y + r.height * 0.7, { steps: 5 });
  await page.mouse.up();
  const zoomed = await ticks();
  check(zoomed !== full, `a drag zooms: x ticks ${full} -> ${zoomed}`);

  await page.screenshot({ path: screenshot, fullPage: true });
  check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
  check(foreign.length === 0, `nothing fetched but the dashboard${foreign.length ? ': ' + foreign.join(' ') : ''}`);
} finally {
  await browser.close();
}
check.finish();
