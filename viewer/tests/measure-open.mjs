// Measures how fast a report opens (the target: under 1 s), not a test:
//
//   node viewer/tests/measure-open.mjs REPORT.html [runs]
//
// Opens the page `runs` times (default 5) in one headless Debian Chromium (network off) and
// prints, per run and as medians: the time from navigation start to the first frame drawn
// (the viewer's own performance.now() mark) and its parts, with the machine's load average
// (on a loaded machine the times grow with it).

import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const file = path.resolve(process.argv[2] || '');
const runs = Number(process.argv[3] || 5);
if (!fs.existsSync(file)) {
  console.error('usage: node viewer/tests/measure-open.mjs REPORT.html [runs]');
  process.exit(2);
}
const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'robopack-chromium-'));
const context = await chromium.launchPersistentContext(dir, {
  executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 800 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--no-first-run'],
});
await context.setOffline(true);
const median = (a) => [...a].sort((x, y) => x - y)[Math.floor(a.length / 2)];
const frame = [];
for (let r = 0; r < runs; ++r) {
  const page = await context.newPage();
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => window.__robopack && window.__robopack.ready);
  const t = await page.evaluate(() => window.__robopack.timing);
  frame.push(t.frame);
  console.log(`run ${r + 1}: first frame ${t.frame.toFixed(0)} ms (script evaluated ${t.script.toFixed(0)}, ` +
    `data read ${t.data.toFixed(0)}, scene built ${t.scene.toFixed(0)})`);
  await page.close();
}
await context.close();
fs.rmSync(dir, { recursive: true, force: true });
console.log(`${path.basename(file)}: ${(fs.statSync(file).size / 1e6).toFixed(3)} MB; median first frame ` +
  `${median(frame).toFixed(0)} ms over ${runs} runs (min ${Math.min(...frame).toFixed(0)} ms); ` +
  `load average ${os.loadavg()[0].toFixed(1)}`);
