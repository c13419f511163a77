// Times opening an evogait report in headless Debian chromium: from navigation to the viewer's
// ready flag (data parsed, curves drawn, 3-D scene built), median of N fresh pages.
//   node bench/report_open.mjs REPORT.html [N]
import { createRequire } from 'node:module';
import { dirname, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const { chromium } = createRequire(resolve(here, '../web/package.json'))('playwright-core');
const [report, n = '5'] = process.argv.slice(2);
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium', headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const times = [], marks = [];
for (let i = 0; i < Number(n); i++) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const t0 = performance.now();
  await page.goto(pathToFileURL(resolve(report)).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.evogaitReady === true, null, { timeout: 60000 });
  times.push(performance.now() - t0);
  marks.push(await page.evaluate(() => Object.fromEntries(performance.getEntriesByType('mark')
    .filter((m) => m.name.startsWith('evogait-')).map((m) => [m.name.slice(8), Math.round(m.startTime)])
    .concat(performance.getEntriesByType('paint').map((p) => [p.name, Math.round(p.startTime)])))));
  await page.close();
}
await browser.close();
times.sort((a, b) => a - b);
console.log(JSON.stringify({ open_ms_median: Math.round(times[times.length >> 1]),
  open_ms_min: Math.round(times[0]),
  // In-page milestones (ms from navigation start) of the median open, by the page's own clock.
  marks: marks.map((m, i) => [times[i], m]).sort((a, b) => a[0] - b[0])[marks.length >> 1][1], open_ms_max: Math.round(times[times.length - 1]), opens: times.length }));
