// Checks the 3-D replay of an evogait report in Debian's headless chromium (playwright-core,
// never a downloaded browser), with the viewer rebuilt from web/src: a sky above, a checker
// floor below, the robot's shadow on it, the overlay (time, speed, state) following the replay,
// the camera and the sun following the torso.
//   node tests/report/replay_test.mjs REPORT.html [SCREENSHOT.png] [--no-fallen-check]
// The viewer bundle is spliced into a copy of REPORT.html in place of its inline viewer script.
// Unless --no-fallen-check, a synthetic series.fallen (0 for the first half of the frames, 1
// after) is put into the copy's data so the state can be checked.
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

import { checker, launch, watch, webRequire } from './chromium.mjs';

const here = dirname(fileURLToPath(import.meta.url));
const esbuild = webRequire('esbuild');

const args = process.argv.slice(2);
const noFallen = args.includes('--no-fallen-check');
const [report, screenshot] = args.filter((a) => !a.startsWith('--'));
if (!report) {
  console.error('usage: replay_test.mjs REPORT.html [SCREENSHOT.png] [--no-fallen-check]');
  process.exit(2);
}
const check = checker();

// The viewer, built as web/build.mjs builds it.
const built = await esbuild.build({
  entryPoints: [resolve(here, '../../web/src/main.js')],
  bundle: true, minify: true, format: 'iife', target: 'es2020', charset: 'ascii',
  legalComments: 'none', write: false, logLevel: 'warning',
});
const bundle = built.outputFiles[0].text;
if (/<\/script/i.test(bundle)) throw new Error('bundle contains </script');

let html = readFileSync(report, 'utf8');
const open = html.lastIndexOf('<script');
const bodyStart = html.indexOf('>', open) + 1;
const bodyEnd = html.lastIndexOf('</script>');
if (open < 0 || bodyEnd < bodyStart) throw new Error(`${report}: no inline viewer script`);
html = html.slice(0, bodyStart) + '\n' + bundle + '\n' + html.slice(bodyEnd);

const dataRe = /(<script type="application\/json" id="evogait-data">)([\s\S]*?)(<\/script>)/;
const m = dataRe.exec(html);
if (!m) throw new Error(`${report}: no evogait-data`);
const data = JSON.parse(m[2]);
const run0 = data.runs[0];
if (!run0?.replay) throw new Error(`${report}: its first run has no replay`);
const frames = run0.replay.poses.length;
if (!noFallen) {
  for (const r of data.runs) {
    if (!r.replay) continue;
    const n = r.replay.poses.length;
    r.replay.series.fallen = Array.from({ length: n }, (_, i) => (i >= n / 2 ? 1 : 0));
  }
}
const hasFallen = Array.isArray(run0.replay.series.fallen);
const withData = (d) => html.slice(0, m.index) + m[1] + JSON.stringify(d).replace(/</g, '\\u003c') + m[3] +
  html.slice(m.index + m[0].length);
const dir = mkdtempSync(join(tmpdir(), 'replay-test-'));
const page0 = join(dir, 'report.html');
writeFileSync(page0, withData(data));
// The same without the model's planes: the view must add a floor of its own.
const planes = run0.replay.geoms.filter((g) => g.type === 'plane').length;
const noPlane = structuredClone(data);
for (const r of noPlane.runs) if (r.replay) r.replay.geoms = r.replay.geoms.filter((g) => g.type !== 'plane');
const page1 = join(dir, 'no-plane.html');
writeFileSync(page1, withData(noPlane));

// The picture: sky rows at the top, the floor's two shades below.
const picture = (page) => page.evaluate(() => {
  const c = document.getElementById('replay-canvas');
  const w = c.width, h = c.height;
  const tmp = document.createElement('canvas');
  tmp.width = w; tmp.height = h;
  const ctx = tmp.getContext('2d');
  ctx.drawImage(c, 0, 0);
  const d = ctx.getImageData(0, 0, w, h).data;
  const colours = new Set();
  for (let i = 0; i < d.length; i += 4 * 97) colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
  let skyN = 0, skyBlue = 0, skyMinDiff = 255, skySum = 0;
  for (let y = 0; y < Math.round(h * 0.04); y++) {
    for (let x = 0; x < w; x += 3) {
      const k = 4 * (y * w + x), diff = d[k + 2] - d[k];
      skyN++; skySum += diff; skyMinDiff = Math.min(skyMinDiff, diff);
      if (diff > 10) skyBlue++;
    }
  }
  const hist = new Map();
  let floorN = 0;
  for (let y = Math.round(h * 0.7); y < h; y += 2) {
    for (let x = 0; x < w; x += 2) {
      const k = 4 * (y * w + x), key = (d[k] << 16) | (d[k + 1] << 8) | d[k + 2];
      hist.set(key, (hist.get(key) || 0) + 1); floorN++;
    }
  }
  const top = [...hist.entries()].sort((a, b) => b[1] - a[1]).slice(0, 2)
    .map(([key, n]) => ({ rgb: [key >> 16, (key >> 8) & 255, key & 255], share: n / floorN }));
  return { w, h, colours: colours.size, skyN, skyBlue, skyMinDiff, skyMean: skySum / skyN, top };
});
const lum = ([r, g, b]) => 0.299 * r + 0.587 * g + 0.114 * b;
const checkFloor = (pic, what) => {
  const [s1, s2] = pic.top;
  check(s1 && s2 && s1.share > 0.08 && s2.share > 0.08 && Math.abs(lum(s1.rgb) - lum(s2.rgb)) > 20,
    `lower rows show the floor's two checker shades, ${what} (${pic.top.map((t) => `rgb(${t.rgb}) ${(100 * t.share).toFixed(0)} %`).join(', ')})`);
};
const shadow = (page) => page.evaluate(() => {
  const v = window.evogaitReplay;
  const c = v.renderer.domElement, w = c.width, h = c.height;
  const tmp = document.createElement('canvas');
  tmp.width = w; tmp.height = h;
  const ctx = tmp.getContext('2d');
  const grab = () => { v.renderer.shadowMap.needsUpdate = true; v.renderer.render(v.scene, v.camera); ctx.drawImage(c, 0, 0); return ctx.getImageData(0, 0, w, h).data; };
  const casters = [];
  v.scene.traverse((o) => { if (o.isMesh && o.castShadow) casters.push(o); });
  const on = grab();
  for (const o of casters) o.castShadow = false;
  const off = grab();
  for (const o of casters) o.castShadow = true;
  grab();
  let darker = 0, brighter = 0, sx = 0, sy = 0;
  const L = (d, k) => 0.299 * d[k] + 0.587 * d[k + 1] + 0.114 * d[k + 2];
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      const k = 4 * (y * w + x), diff = L(on, k) - L(off, k);
      if (diff < -12) { darker++; sx += x; sy += y; } else if (diff > 12) brighter++;
    }
  }
  const p = v.groups[v.replay.torso].position.clone().project(v.camera);
  const tx = (p.x + 1) / 2 * w, ty = (1 - p.y) / 2 * h;
  return { w, h, casters: casters.length, darker, brighter, cx: sx / darker, cy: sy / darker, tx, ty };
});
const checkShadow = (sh, what) => {
  const dist = Math.hypot(sh.cx - sh.tx, sh.cy - sh.ty);
  check(sh.darker > 150 && sh.brighter < sh.darker / 10 && dist < 0.25 * sh.w,
    `robot casts a shadow (${what}): ${sh.darker} pixels darker with it (${sh.brighter} brighter), ` +
    `centred ${dist.toFixed(0)} px from the torso on screen (${sh.casters} casters)`);
};

const browser = await launch();
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const { errors, requests } = watch(page, (u) => /^(file|data):/.test(u));

  const t0 = Date.now();
  await page.goto(pathToFileURL(page0).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.evogaitReady === true && window.evogaitReplay, null, { timeout: 30000 });
  console.log(`     loaded in ${Date.now() - t0} ms (${frames} frames)`);
  await page.waitForTimeout(300);

  // Two animation frames: what the loop draws after a change.
  const frame = () => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  const overlay = () => page.evaluate(() => {
    const t = (id) => document.getElementById(id)?.textContent ?? null;
    const st = document.getElementById('replay-overlay-state');
    return {
      box: !!document.querySelector('.replay-overlay'),
      label: t('replay-overlay-label'), time: t('replay-overlay-time'), speed: t('replay-overlay-speed'),
      state: t('replay-overlay-state'), stateColour: st ? getComputedStyle(st).color : null,
      scrub: Number(document.getElementById('replay-scrub').value),
    };
  });
  const scrubTo = async (i) => {
    await page.$eval('#replay-scrub', (e, i) => { e.value = String(i); e.dispatchEvent(new Event('input')); }, i);
    await frame();
  };

  const pic = await picture(page);
  check(pic.colours > 20, `3-D canvas not blank (${pic.colours} distinct colours sampled)`);
  check(pic.skyBlue === pic.skyN && pic.skyMean > 20,
    `top rows are sky (blue - red: mean ${pic.skyMean.toFixed(1)}, least ${pic.skyMinDiff}; ${pic.skyBlue} of ${pic.skyN} bluish)`);
  checkFloor(pic, `${planes} plane(s) of the model`);

  // The overlay.
  const o1 = await overlay();
  check(o1.box, 'overlay present');
  check(/^t = \d+\.\d\d s$/.test(o1.time ?? ''), `overlay shows the time (${o1.time})`);
  check(/^v = -?\d+\.\d\d m\/s$/.test(o1.speed ?? ''), `overlay shows the speed (${o1.speed})`);
  check(o1.label === null || o1.label === run0.name,
    `overlay label absent or the run's name (${o1.label === null ? 'absent' : o1.label})`);
  if (!hasFallen && noFallen) check(o1.state === null, 'no state shown without a fallen series');

  await page.click('#replay-play');
  await page
    .waitForFunction(() => Number(document.getElementById('replay-scrub').value) >= 3, null, { timeout: 20000 })
    .catch(() => {});
  await page.click('#replay-play');  // pause
  await frame();
  const o2 = await overlay();
  check(o2.scrub >= 3, `replay played to frame ${o2.scrub}`);
  check(o2.time !== o1.time && parseFloat(o2.time.slice(4)) > parseFloat(o1.time.slice(4)),
    `overlay time advanced (${o1.time} -> ${o2.time})`);
  const speedAt = (i) => `v = ${run0.replay.series.speed[i].toFixed(2)} m/s`;
  check(o2.speed === speedAt(o2.scrub) && (o2.speed !== o1.speed || speedAt(0) === speedAt(o2.scrub)),
    `overlay speed follows the replay (${o1.speed} -> ${o2.speed}, series: ${speedAt(o2.scrub)})`);

  if (!noFallen) {
    await scrubTo(frames - 1);
    const last = await overlay();
    const red = /rgb\((\d+), (\d+), (\d+)/.exec(last.stateColour ?? '');
    check(last.state === 'fallen' && red && Number(red[1]) > 200 && Number(red[2]) < 130,
      `last frame: state "${last.state}" in ${last.stateColour}`);
    await scrubTo(0);
    const first = await overlay();
    check(first.state === 'standing', `frame 0: state "${first.state}"`);
  }

  // The shadow: frame 0 drawn with and without shadow casters; the floor must darken under the
  // robot, near the torso on screen, and nowhere brighten.
  await scrubTo(0);
  checkShadow(await shadow(page), 'frame 0');

  // The last frame as a person sees it first (no orbiting yet).
  await scrubTo(frames - 1);
  const box = await page.$eval('#replay-canvas', (e) => { const r = e.getBoundingClientRect(); return { x: r.x, y: r.y, w: r.width, h: r.height }; });
  if (screenshot) await page.screenshot({ path: screenshot, clip: { x: box.x - 7, y: box.y - 7, width: box.w + 14, height: box.h + 50 } });

  // Orbit a little by dragging, then go back to frame 0: the camera keeps the user's offset
  // from the torso, and the sun stays over it.
  const pose = () => page.evaluate(() => {
    const v = window.evogaitReplay, t = v.groups[v.replay.torso].position;
    const c = v.camera.position, g = v.controls.target, s = v.sun.target.position;
    return { off: [c.x - g.x, c.y - g.y, c.z - g.z], rel: [g.x - t.x, g.y - t.y], cam: [c.x, c.y],
      sun: [s.x - t.x, s.y - t.y] };
  });
  const a0 = await pose();
  await page.mouse.move(box.x + box.w * 0.7, box.y + box.h * 0.5);
  await page.mouse.down();
  await page.mouse.move(box.x + box.w * 0.55, box.y + box.h * 0.45, { steps: 4 });
  await page.mouse.up();
  await frame();
  const a = await pose();
  await scrubTo(0);
  const b = await pose();
  const near = (p, q, eps = 1e-6) => p.every((x, i) => Math.abs(x - q[i]) < eps);
  const moved = Math.hypot(b.cam[0] - a.cam[0], b.cam[1] - a.cam[1]);
  check(!near(a0.off, a.off, 1e-3) && near(a.off, b.off, 1e-6) && near(a.rel, b.rel, 1e-6),
    `camera follows the torso after orbiting (moved ${moved.toFixed(3)} m, offset kept)`);
  check(near(b.sun, [0, 0], 1e-6), 'sun follows the torso');

  // Without the model's planes: the floor the view adds, with the shadow on it.
  await page.goto(pathToFileURL(page1).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.evogaitReady === true && window.evogaitReplay, null, { timeout: 30000 });
  await frame();
  const added = await page.evaluate(() => !!window.evogaitReplay.scene.getObjectByName('floor'));
  check(added, 'a model without a plane gets a floor');
  checkFloor(await picture(page), 'the added floor');
  checkShadow(await shadow(page), 'on the added floor');

  check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
  check(requests.length === 0, `no network requests${requests.length ? ': ' + requests.join(' ') : ''}`);
} finally {
  await browser.close();
  rmSync(dir, { recursive: true, force: true });
}
check.finish();
