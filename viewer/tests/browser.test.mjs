// Browser test of robopack's HTML report (issue 6), run by CTest (tests/report) or by hand:
//
//   node viewer/tests/browser.test.mjs --robopack build/robopack --out /tmp/report-test
//        [--viewer-js viewer/dist/viewer.js] [--chromium /usr/bin/chromium]
//
// It writes reports with `robopack report` from the fixtures beside this file, opens them
// from file:// in headless Debian Chromium (playwright-core, executablePath
// /usr/bin/chromium, network off: offline context, background networking disabled, and any
// request that is not file: or data: fails the test), and checks: one mesh per packed item,
// the step slider drives the visible count, play lowers the items one by one, hover shows a
// name, the screenshot is not blank; a plan with a rule violation shows the violation and
// its two items; a physics check shows the settled poses. It prints the report size and
// the time to open it (the targets: < 2 MB, < 1 s).

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const repo = path.resolve(here, '..', '..');
const arg = (name, fallback) => {
  const i = process.argv.indexOf(name);
  return i > 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
};
const robopack = path.resolve(arg('--robopack', path.join(repo, 'build', 'robopack')));
// The temporary directory only when --out is not given (a default argument would be made on every run).
const outDir = path.resolve(arg('--out', null) ?? fs.mkdtempSync(path.join(os.tmpdir(), 'robopack-report-test-')));
const chromiumPath = arg('--chromium', '/usr/bin/chromium');
// A viewer script to inline instead of the one built into robopack (e.g. viewer/dist/viewer.js).
const viewerJs = arg('--viewer-js', '');
const order = path.join(repo, 'examples', 'paper', 'order.json');
const fixture = (name) => path.join(here, 'fixtures', name);

let context;
let userDataDir;
const offNetwork = [];  // every request that was not file: or data:

function writeReport(name, planFile, extra = []) {
  const out = path.join(outDir, `${name}.html`);
  const js = viewerJs ? ['--viewer-js', path.resolve(viewerJs)] : [];
  execFileSync(robopack, ['report', order, planFile, ...extra, ...js, '-o', out], { stdio: 'pipe' });
  return out;
}

async function open(file) {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  const t0 = Date.now();
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => window.__robopack && window.__robopack.ready, null, { timeout: 20000 });
  const wallMs = Date.now() - t0;
  const info = await page.evaluate(() => ({ error: window.__robopack.error || null,
    webgl: window.__robopack.webgl, openMs: window.__robopack.openMs, timing: window.__robopack.timing }));
  assert.equal(info.error, null, `the viewer reported an error: ${info.error}`);
  return { page, errors, wallMs, openMs: info.openMs, webgl: info.webgl, timing: info.timing };
}

const hook = (page, fn, a) => page.evaluate(fn, a);

before(async () => {
  fs.mkdirSync(outDir, { recursive: true });
  assert.ok(fs.existsSync(robopack), `no robopack executable at ${robopack} (pass --robopack)`);
  assert.ok(fs.existsSync(chromiumPath),
    `no Chromium at ${chromiumPath}: install Debian's chromium (scripts/install-deps)`);
  userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'robopack-chromium-'));
  context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: chromiumPath,
    headless: true,
    viewport: { width: 1280, height: 800 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
  });
  await context.setOffline(true);
  context.on('request', (r) => {
    if (!/^(file|data|blob|about):/.test(r.url())) offNetwork.push(r.url());
  });
});

after(async () => {
  if (context) await context.close();
  if (userDataDir) fs.rmSync(userDataDir, { recursive: true, force: true });
});

test('paper order: one mesh per packed item, step slider, play, hover, screenshot', async () => {
  const planFile = fixture('paper-plan.json');
  const plan = JSON.parse(fs.readFileSync(planFile, 'utf8'));
  const packed = plan.items.filter((it) => it.packed).length;
  const file = writeReport('paper', planFile);
  const bytes = fs.statSync(file).size;
  const { page, errors, wallMs, openMs, webgl, timing } = await open(file);
  const t = (k) => timing[k].toFixed(0);
  console.log(`# report ${path.basename(file)}: ${(bytes / 1e6).toFixed(3)} MB; first frame drawn ` +
    `${openMs.toFixed(0)} ms after navigation start (script ${t('script')}, data read ${t('data')}, ` +
    `scene built ${t('scene')} ms); goto to ready ${wallMs} ms`);
  assert.ok(bytes < 2e6, `the report is ${bytes} bytes (target < 2 MB)`);
  assert.equal(webgl, true, 'WebGL did not start');

  // One mesh per packed item, all visible at first.
  assert.equal(await hook(page, () => window.__robopack.meshCount()), packed);
  assert.equal(await hook(page, () => window.__robopack.visibleCount()), packed);
  assert.equal(await page.locator('#rp-items tr.rp-row').count(), plan.items.length);

  // The step slider, by keyboard as a person would move it.
  const slider = page.locator('#rp-step');
  await slider.focus();
  await page.keyboard.press('Home');
  assert.equal(await hook(page, () => window.__robopack.visibleCount()), 0);
  for (let k = 1; k <= 3; ++k) {
    await page.keyboard.press('ArrowRight');
    assert.equal(await hook(page, () => window.__robopack.visibleCount()), k);
  }
  assert.match(await page.locator('#rp-step-label').textContent(), /^Step 3 \/ 10: /);
  await page.keyboard.press('End');
  assert.equal(await hook(page, () => window.__robopack.visibleCount()), packed);
  assert.equal(await hook(page, () => window.__robopack.setStep(6)), 6);
  assert.equal(await hook(page, () => window.__robopack.visibleCount()), 6);
  assert.equal(await slider.inputValue(), '6');

  // Play from the empty box: the items appear one at a time, in packing order, lowered
  // from above; all are there at the end.
  await hook(page, (n) => window.__robopack.setStep(n), packed);
  await hook(page, () => window.__robopack.setPlaySeconds(0.15));
  await page.locator('#rp-play').click();
  assert.equal(await hook(page, () => window.__robopack.isPlaying()), true);
  await page.waitForFunction(() => !window.__robopack.isPlaying(), null, { timeout: 60000 });
  assert.deepEqual(await hook(page, () => window.__robopack.playLog()),
    Array.from({ length: packed }, (_, k) => k + 1));
  assert.equal(await hook(page, () => window.__robopack.visibleCount()), packed);

  // Hovering an item shows its name.
  const idx = await hook(page, () => window.__robopack.itemIndex('canned-food'));
  const at = await hook(page, (i) => window.__robopack.screenPosition(i), idx);
  await page.mouse.move(at.x, at.y);
  await page.locator('#rp-tip').waitFor({ state: 'visible', timeout: 5000 });
  assert.match(await page.locator('#rp-tip').textContent(), /Canned food/);
  await page.mouse.move(5, 5);

  // The screenshot of the 3D view is not blank.
  const png = await page.locator('#rp-view').screenshot();
  fs.writeFileSync(path.join(outDir, 'paper-view.png'), png);
  await page.screenshot({ path: path.join(outDir, 'paper-page.png') });
  const stats = await imageStats(png);
  console.log(`# screenshot ${stats.width}x${stats.height}: grey std ${stats.std.toFixed(1)}, ` +
    `${stats.distinct} distinct colours`);
  assert.ok(stats.std > 10, `the screenshot looks blank (grey std ${stats.std})`);
  assert.ok(stats.distinct > 50, `the screenshot has only ${stats.distinct} colours`);

  // No problems for this layout beyond its partly supported items and the unpacked one.
  assert.equal(await page.locator('#rp-problems li[data-kind=violation]').count(), 0);
  assert.equal(await page.locator('#rp-problems li[data-kind=unpacked]').count(), 1);
  assert.deepEqual(errors, []);
  await page.close();
});

test('a rule violation is shown with its rule and both items', async () => {
  const planFile = fixture('violation-plan.json');
  const file = writeReport('violation', planFile);
  const { page, errors } = await open(file);
  const data = await hook(page, () => window.__robopack.report.metrics);
  const expected = data.violations.length;
  assert.ok(expected >= 1, 'the fixture should break a rule');
  const items = page.locator('#rp-problems li[data-kind=violation]');
  assert.equal(await items.count(), expected);
  const text = await items.first().textContent();
  assert.match(text, /nothing-on-deformable/);
  assert.match(text, /Baby wipes/);
  const first = data.violations[0];
  const names = await hook(page, (v) => {
    const r = window.__robopack.report;
    return [v.item, v.other].map((id) => r.items.find((it) => it.id === id).name);
  }, first);
  for (const n of names) assert.ok(text.includes(n), `'${text}' does not name ${n}`);
  assert.match(await page.locator('#rp-problem-count').textContent(), /^[1-9]/);
  assert.equal(await page.locator('#rp-problem-count.err').count(), 1);

  // Clicking it highlights exactly its two items, in the scene and in the item list.
  await items.first().click();
  const want = await hook(page, (v) => [v.item, v.other].map((id) => window.__robopack.itemIndex(id))
    .sort((a, b) => a - b), first);
  assert.deepEqual(await hook(page, () => window.__robopack.selectedItems()), want);
  assert.equal(await page.locator('#rp-items tr.rp-sel').count(), 2);
  assert.equal(await page.locator('#rp-problems li.rp-sel').count(), 1);
  await page.locator('#rp-view').screenshot({ path: path.join(outDir, 'violation-view.png') });
  await page.screenshot({ path: path.join(outDir, 'violation-page.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('a physics check shows planned versus settled poses', async () => {
  const file = writeReport('verify', fixture('paper-plan.json'), ['--verify', fixture('paper-verify.json')]);
  const { page, errors } = await open(file);
  const n = (await page.locator('#rp-verify tr').count()) - 1;
  assert.ok(n >= 1, 'no rows in the physics check table');
  assert.equal(await hook(page, () => window.__robopack.settledShown()), 0);
  await page.locator('#rp-settled').click();
  assert.equal(await hook(page, () => window.__robopack.settledShown()), n);
  await hook(page, () => window.__robopack.setStep(2));
  assert.equal(await hook(page, () => window.__robopack.settledShown()), 2);
  assert.deepEqual(errors, []);
  await page.close();
});

test('trajectories: the arm is drawn and moves item by item', async () => {
  const file = writeReport('robot', fixture('paper-plan.json'),
    ['--trajectories', fixture('paper-trajectories.json')]);
  const { page, errors } = await open(file);
  const robot = await hook(page, () => window.__robopack.report.robot);
  assert.ok(robot && robot.links.length >= 8, 'no arm in the report');
  assert.equal(await hook(page, () => window.__robopack.robotLinks()), robot.links.length);
  assert.equal(await page.locator('#rp-trajectories tr').count(), 1 + 4);
  // One link's pose at step 0 and after the first item's trajectory differ.
  const last = robot.links.length - 1;
  await hook(page, () => window.__robopack.setStep(0));
  const p0 = await hook(page, (k) => window.__robopack.linkPosition(k), last);
  await hook(page, () => window.__robopack.setStep(2));
  const p2 = await hook(page, (k) => window.__robopack.linkPosition(k), last);
  assert.ok(Math.hypot(p0[0] - p2[0], p0[1] - p2[1], p0[2] - p2[2]) < 1e-6,
    'the arm should be back home after the first trajectory');
  await hook(page, (n) => { window.__robopack.setRobotSpeed(8); window.__robopack.setStep(n); }, 10);
  await page.locator('#rp-play').click();
  await page.waitForFunction(() => !window.__robopack.isPlaying(), null, { timeout: 60000 });
  assert.deepEqual(await hook(page, () => window.__robopack.playLog()), Array.from({ length: 10 }, (_, k) => k + 1));
  await page.screenshot({ path: path.join(outDir, 'robot-page.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('no request left the machine', () => {
  assert.deepEqual(offNetwork, []);
});

/** Grey-level standard deviation and distinct colours of a PNG, decoded by the browser. */
async function imageStats(png) {
  const page = await context.newPage();
  try {
    return await page.evaluate(async (b64) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width;
      c.height = img.height;
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      const d = g.getImageData(0, 0, c.width, c.height).data;
      let s = 0;
      let s2 = 0;
      const colours = new Set();
      const n = d.length / 4;
      for (let i = 0; i < d.length; i += 4) {
        const y = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
        s += y;
        s2 += y * y;
        colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      }
      const mean = s / n;
      return { width: c.width, height: c.height, std: Math.sqrt(Math.max(0, s2 / n - mean * mean)),
        distinct: colours.size };
    }, png.toString('base64'));
  } finally {
    await page.close();
  }
}
