// What the browser tests share: Debian's headless chromium through playwright-core (never a
// downloaded browser) with the flags of PLATFORM.md (three.js WebGL renders through SwiftShader
// with them), ok/FAIL lines, and a page's console errors and outside requests.
import { createRequire } from 'node:module';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
// The viewer's npm packages (web/node_modules: playwright-core, esbuild).
export const webRequire = createRequire(resolve(here, '../../web/package.json'));
const { chromium } = webRequire('playwright-core');

export function launch() {
  return chromium.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}

// check(ok, what) prints an ok or FAIL line; check.finish() the count, and exits 1 on a failure.
export function checker() {
  let failed = 0, passed = 0;
  const check = (ok, what) => {
    if (ok) { passed++; console.log(`ok   ${what}`); } else { failed++; console.log(`FAIL ${what}`); }
  };
  check.finish = () => {
    console.log(`${passed} passed, ${failed} failed`);
    process.exit(failed ? 1 : 0);
  };
  return check;
}

// The page's console errors and the requests `allowed(url)` refuses, as they come.
export function watch(page, allowed) {
  const errors = [], requests = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (!allowed(r.url())) requests.push(r.url()); });
  return { errors, requests };
}
