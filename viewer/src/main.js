// robopack's report viewer: reads the JSON data blob of the page (a <script
// type="application/json" id="robopack-data"> element), draws the container and the packed
// items with three.js, and fills the side panels (problems, items, metrics, planner
// summary, physics check). Exposes a small test hook, window.__robopack (docs/viewer.md).

import css from './style.css?inline';
import { readReport } from './data.js';
import { buildPanels } from './panels.js';
import { Viewer } from './scene.js';

function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function fail(message) {
  const box = el('pre', { id: 'rp-fatal', style: 'color:#c62828;padding:20px;white-space:pre-wrap' },
    `robopack report: ${message}`);
  document.body.appendChild(box);
  window.__robopack = { ready: true, error: message, meshCount: () => 0, visibleCount: () => 0 };
}

const scriptStart = performance.now();

function start() {
  const t0 = performance.now();
  const style = document.createElement('style');
  style.textContent = css;
  document.head.appendChild(style);

  const node = document.getElementById('robopack-data');
  if (!node) return fail('no data element #robopack-data in the page');
  let report;
  let tData;
  try {
    report = readReport(JSON.parse(node.textContent));
    tData = performance.now();
  } catch (e) {
    return fail(e.message);
  }
  document.title = report.title;

  // Page skeleton.
  const app = el('div', { id: 'rp-app' });
  const header = el('header', { id: 'rp-header' });
  header.appendChild(el('h1', {}, report.title));
  const packedCount = report.sequence.length;
  header.appendChild(el('span', { class: 'rp-sub' },
    `${packedCount} of ${report.items.length} items packed · container ` +
    report.container.size.map((x) => (x * 1e3).toFixed(0)).join(' × ') + ' mm'));
  const main = el('div', { id: 'rp-main' });
  const view = el('div', { id: 'rp-view' });
  const aside = el('aside', { id: 'rp-aside' });
  main.append(view, aside);
  app.append(header, main);
  document.body.appendChild(app);

  const viewer = new Viewer(view, report);
  const panels = buildPanels(aside, report, viewer);
  viewer.onSelect = (sel) => panels.showSelection(sel);

  window.__robopack = {
    ready: true,
    webgl: viewer.ok,
    openMs: 0,
    report,
    packedCount,
    stepCount: packedCount,
    problemCount: report.problems.length,
    violationCount: report.problems.filter((p) => p.kind === 'violation').length,
    /** Item meshes in the scene (one per packed item). */
    meshCount: () => viewer.itemMeshCount(),
    /** Item meshes currently visible. */
    visibleCount: () => viewer.visibleItemCount(),
    step: () => viewer.step,
    setStep: (k) => viewer.setStep(k),
    play: () => viewer.play(),
    isPlaying: () => viewer.playing,
    playLog: () => (viewer.playLog ? [...viewer.playLog] : []),
    setPlaySeconds: (s) => { viewer.dropSeconds = Math.max(0.01, Number(s) || 0.55); },
    selectProblem: (i) => viewer.selectProblem(i),
    settledShown: () => viewer.settledShown(),
    robotLinks: () => viewer.robotShown(),
    linkPosition: (k) => (viewer.robotLinks[k] ? viewer.robotLinks[k].position.toArray() : null),
    setRobotSpeed: (x) => { viewer.robotSpeed = Math.max(0.1, Number(x) || 2); },
    selectedItems: () => (viewer.selection ? [...viewer.selection.items].sort((a, b) => a - b) : []),
    screenPosition: (i) => viewer.screenPosition(i),
    itemIndex: (id) => report.items.findIndex((it) => it.id === id),
    frames: () => viewer.frames,
  };
  const tScene = performance.now();
  viewer.render();
  viewer.renderer?.getContext().finish();
  const tFrame = performance.now();
  // Milliseconds since navigation start: script evaluated, data read, scene and panels
  // built, first frame drawn.
  window.__robopack.timing = { script: scriptStart, start: t0, data: tData, scene: tScene, frame: tFrame };
  window.__robopack.openMs = tFrame;
}

if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start);
else start();
