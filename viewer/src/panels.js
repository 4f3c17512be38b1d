// The side panels: problems (rule violations, overlaps, unstable or unsupported items,
// items left unpacked), the packing sequence, the metrics table, the planner summary, and
// the physics check and trajectories when the report has them.

import { num } from './data.js';
import { TYPE_COLOURS } from './scene.js';

function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== '') e.textContent = String(text);
  return e;
}

function table(rows, head = null) {
  const t = el('table');
  if (head) {
    const tr = el('tr');
    for (const h of head) tr.appendChild(el('th', {}, h));
    t.appendChild(tr);
  }
  for (const r of rows) {
    const tr = el('tr');
    for (const [k, c] of r.entries()) tr.appendChild(el('td', k > 0 ? { class: 'num' } : {}, c));
    t.appendChild(tr);
  }
  return t;
}

const fixed = (d) => (x) => num(x, NaN).toFixed(d);
const scaled = (f, d) => (x) => (num(x, NaN) * f).toFixed(d);
const sci = (x) => {
  const v = num(x, NaN);
  return Math.abs(v) >= 1e5 || (v !== 0 && Math.abs(v) < 1e-3) ? v.toExponential(3) : v.toFixed(3);
};

// The metrics rows: key in metrics_to_json, label, unit, format.
const METRICS = [
  ['utilization', 'Volume utilisation', '%', scaled(100, 1)],
  ['overlap_volume_m3', 'Overlap volume', 'cm³', scaled(1e6, 2)],
  ['outside_volume_m3', 'Volume outside the box', 'cm³', scaled(1e6, 2)],
  ['unsupported_area_m2', 'Unsupported base area', 'cm²', scaled(1e4, 1)],
  ['paper_unsupported_area_m2', 'Unsupported area, paper’s S_contact', 'cm²', scaled(1e4, 1)],
  ['min_support_ratio', 'Smallest supported fraction', '%', scaled(100, 0)],
  ['unstable_items', 'Unstable items', '', fixed(0)],
  ['rule_violations', 'Rule violations (rule, item)', '', fixed(0)],
  ['cog_height_m', 'Centre of gravity height', 'mm', scaled(1e3, 1)],
  ['cog_offset_m', 'Centre of gravity offset', 'mm', scaled(1e3, 1)],
  ['fill_height_m', 'Fill height', 'mm', scaled(1e3, 1)],
  ['objective_F', 'Objective F (paper, Eq. 1)', '', sci],
];
const PAPER = [
  ['V_overlap', 'V_overlap', 'm³', sci], ['d_COG', 'd_COG', 'm', sci], ['S_contact', 'S_contact', 'm²', sci],
  ['C', 'C (rule penalties)', '', sci], ['F_overlap', 'F_overlap', '', sci], ['F_COG', 'F_COG', '', sci],
  ['F_contact', 'F_contact', '', sci], ['F_type', 'F_type', '', sci], ['F', 'F', '', sci],
];

export function buildPanels(aside, report, viewer) {
  const problemEls = [];
  const rowEls = new Map();

  // Problems.
  const errors = report.problems.filter((p) => p.severity === 'error').length;
  const h = el('h2', {}, 'Problems');
  const badge = el('span', { class: `rp-badge ${errors ? 'err' : report.problems.length ? 'warn' : ''}`,
    id: 'rp-problem-count' }, report.problems.length);
  h.appendChild(badge);
  aside.appendChild(h);
  const section = el('section', { id: 'rp-problems' });
  if (!report.problems.length) {
    section.appendChild(el('div', { class: 'rp-ok' },
      'None: no rule violation, overlap, unstable or unsupported item, and every item packed.'));
  } else {
    const ul = el('ul', { class: 'rp-problems' });
    for (const p of report.problems) {
      const li = el('li', { class: p.severity, 'data-kind': p.kind, ...(p.rule ? { 'data-rule': p.rule } : {}) });
      li.appendChild(el('b', {}, p.title + (p.hard ? ' · hard rule' : '')));
      li.appendChild(document.createTextNode(p.text));
      li.addEventListener('click', () => {
        if (viewer.selection && viewer.selection.problem === p.index) viewer.clearSelection();
        else viewer.selectProblem(p.index);
      });
      problemEls.push(li);
      ul.appendChild(li);
    }
    section.appendChild(ul);
  }
  aside.appendChild(section);

  // Items, in packing order, then the unpacked ones.
  aside.appendChild(el('h2', {}, 'Items'));
  const rows = [...report.sequence.map((i) => report.items[i]), ...report.items.filter((it) => !it.packed)];
  const t = el('table', { id: 'rp-items' });
  const hr = el('tr');
  for (const x of ['#', 'item', 'size [mm]', 'at [mm]']) hr.appendChild(el('th', {}, x));
  t.appendChild(hr);
  for (const it of rows) {
    const tr = el('tr', { class: 'rp-row', 'data-id': it.id });
    tr.appendChild(el('td', { class: 'num' }, it.packed ? it.step + 1 : '–'));
    const name = el('td');
    for (const ty of it.types)
      name.appendChild(el('span', { class: 'sw', title: ty, style: `background:${TYPE_COLOURS[ty] || TYPE_COLOURS.other}` }));
    name.appendChild(document.createTextNode(it.name));
    if (it.problems.length) name.appendChild(el('span', { class: 'rp-muted' }, ` ⚠${it.problems.length}`));
    tr.appendChild(name);
    if (it.packed) {
      const mm = (x) => (Math.round(x * 1e3) + 0).toFixed(0);  // + 0: no "-0"
      tr.appendChild(el('td', { class: 'num' }, it.size.map(mm).join('×')));
      const corner = it.position.map((c, a) => c - it.size[a] / 2);
      tr.appendChild(el('td', { class: 'num' }, corner.map(mm).join(', ')));
      tr.addEventListener('click', () => {
        if (viewer.selection && viewer.selection.item === it.index) viewer.clearSelection();
        else viewer.selectItem(it.index);
      });
    } else {
      const td = el('td', { class: 'rp-muted', colspan: '2' }, `not packed${it.reason ? `: ${it.reason}` : ''}`);
      tr.appendChild(td);
    }
    rowEls.set(it.index, tr);
    t.appendChild(tr);
  }
  aside.appendChild(t);

  // Metrics.
  aside.appendChild(el('h2', {}, 'Metrics'));
  const m = report.metrics;
  if (!m) {
    aside.appendChild(el('div', { class: 'rp-muted' }, 'No metrics in this report.'));
  } else {
    const mrows = [['Items packed', `${num(m.items_packed, report.sequence.length)} / ${num(m.items_total, report.items.length)}`]];
    for (const [key, label, unit, f] of METRICS)
      if (typeof m[key] === 'number') mrows.push([label + (unit ? ` [${unit}]` : ''), f(m[key])]);
    const mt = table(mrows);
    mt.id = 'rp-metrics';
    aside.appendChild(mt);
    if (m.paper && typeof m.paper === 'object') {
      const prow = PAPER.filter(([k]) => typeof m.paper[k] === 'number')
        .map(([k, label, unit, f]) => [label + (unit ? ` [${unit}]` : ''), f(m.paper[k])]);
      const details = el('details');
      details.appendChild(el('summary', {}, 'The paper’s terms'));
      details.appendChild(table(prow));
      aside.appendChild(details);
    }
  }

  // Planner summary.
  aside.appendChild(el('h2', {}, 'Planner'));
  const s = report.summary;
  if (!s) {
    aside.appendChild(el('div', { class: 'rp-muted' }, 'No planner summary.'));
  } else {
    const srows = [];
    if (s.planner !== undefined) srows.push(['Planner', s.planner]);
    if (s.seed !== undefined) srows.push(['Seed', s.seed]);
    if (typeof s.time_s === 'number') srows.push(['Time [s]', s.time_s.toFixed(3)]);
    if (s.iterations !== undefined) srows.push(['Iterations', s.iterations]);
    if (s.evaluations !== undefined) srows.push(['Evaluations', s.evaluations]);
    if (s.success !== undefined) srows.push(['Success', s.success ? 'yes' : 'no']);
    const st = table(srows);
    st.id = 'rp-summary';
    aside.appendChild(st);
    if (s.message) aside.appendChild(el('div', { class: 'rp-muted' }, s.message));
  }

  // Physics check.
  if (report.verify) {
    aside.appendChild(el('h2', {}, 'Physics check: planned vs settled'));
    const v = report.verify;
    const status = (e) => (e.toppled ? 'toppled' : !e.atRest ? 'moving'
      : e.withinTolerance === false ? 'moved' : e.withinTolerance ? 'ok' : '');
    const vrows = v.entries.map((e) => [report.items[e.item].name, (e.displacement * 1e3).toFixed(1),
      (e.tilt * 180 / Math.PI).toFixed(1), status(e)]);
    const vt = table(vrows, ['item', 'moved [mm]', 'tilt [°]', '']);
    vt.id = 'rp-verify';
    aside.appendChild(vt);
    const sm = v.summary;
    const parts = [];
    if (typeof sm.message === 'string' && sm.message) parts.push(sm.message);
    if (typeof sm.stable === 'boolean') parts.push(sm.stable ? 'stable' : 'not stable');
    if (typeof sm.items_within_tolerance === 'number' && typeof sm.items_checked === 'number')
      parts.push(`${sm.items_within_tolerance} of ${sm.items_checked} items within tolerance`);
    if (typeof sm.max_displacement_m === 'number') parts.push(`largest move ${(sm.max_displacement_m * 1e3).toFixed(1)} mm`);
    if (sm.simulation_ok === false) parts.push('the simulation reported numerical trouble');
    if (parts.length) aside.appendChild(el('div', { class: 'rp-muted', id: 'rp-verify-summary' }, parts.join(' · ')));
    aside.appendChild(el('div', { class: 'rp-muted' }, '“Settled poses” in the toolbar draws them as outlines.'));
  }

  // Trajectories.
  if (report.trajectories) {
    aside.appendChild(el('h2', {}, 'Robot trajectories'));
    const tr = report.trajectories;
    const total = tr.segments.reduce((a, x) => a + x.duration, 0);
    const trows = tr.segments.map((x) => [x.item >= 0 ? report.items[x.item].name : x.label || '–',
      x.status || (x.success ? 'ok' : 'failed'), x.points, x.duration.toFixed(2)]);
    const tt = table(trows, ['item', 'status', 'points', 'time [s]']);
    tt.id = 'rp-trajectories';
    aside.appendChild(tt);
    for (const x of tr.segments.filter((y) => !y.success && y.message))
      aside.appendChild(el('div', { class: 'rp-warnings' }, `${x.label}: ${x.message}`));
    aside.appendChild(el('div', { class: 'rp-muted' },
      `${tr.segments.length} segments, ${total.toFixed(1)} s in all${tr.jointNames.length ? `, ${tr.jointNames.length} joints` : ''}.`));
  }

  // Rules of the order.
  if (report.rules.length) {
    aside.appendChild(el('h2', {}, 'Rules'));
    const rrows = report.rules.map((r) => [`${r.id}${r.description ? `: ${r.description}` : ''}`,
      `${r.hard ? 'hard' : `a = ${r.penalty}`}`]);
    aside.appendChild(table(rrows));
  }

  if (report.warnings.length) {
    aside.appendChild(el('h2', {}, 'Notes on the data'));
    for (const w of report.warnings) aside.appendChild(el('div', { class: 'rp-warnings' }, w));
  }
  if (report.generator) aside.appendChild(el('p', { class: 'rp-muted' }, `Written by ${report.generator}.`));

  return {
    showSelection(sel) {
      for (const [i, li] of problemEls.entries()) li.classList.toggle('rp-sel', !!sel && sel.problem === i);
      for (const [i, tr] of rowEls) tr.classList.toggle('rp-sel', !!sel && sel.items.has(i));
    },
  };
}
