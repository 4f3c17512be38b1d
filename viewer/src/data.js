// Reads the report's data blob (written by robopack's C++ report writer, format
// "robopack.report/1", see docs/viewer.md) into the model the viewer draws. Everything is in
// SI units in the container frame: origin at the inner floor's corner, x along the width,
// y along the depth, z up. Optional parts (metrics, physics check, trajectories) are read
// defensively: anything malformed there becomes a warning, never a broken page.

/** A finite number, or `fallback`. */
export function num(x, fallback = 0) {
  return typeof x === 'number' && Number.isFinite(x) ? x : fallback;
}

/** A 3-vector of finite numbers, or null. */
export function vec3(x) {
  if (!Array.isArray(x) || x.length !== 3) return null;
  const v = x.map((e) => (typeof e === 'number' && Number.isFinite(e) ? e : NaN));
  return v.some(Number.isNaN) ? null : v;
}

/** A unit quaternion [w, x, y, z] from `q`, or null. */
function quat(q) {
  if (!Array.isArray(q) || q.length !== 4) return null;
  const v = q.map((e) => num(e, NaN));
  if (v.some(Number.isNaN)) return null;
  const n = Math.hypot(...v);
  return n > 1e-9 ? v.map((e) => e / n) : null;
}

/** The handling types in drawing priority (the first listed type colours the item). */
export const TYPE_ORDER = ['breakable', 'rigid', 'deformable', 'other'];

/** Item types in TYPE_ORDER, "other" when none of the three is listed. */
function normaliseTypes(types) {
  const t = Array.isArray(types) ? types.filter((x) => typeof x === 'string') : [];
  const known = TYPE_ORDER.filter((k) => k !== 'other' && t.includes(k));
  return known.length ? known : ['other'];
}

/** Overlap length of [a0, a1] and [b0, b1]. */
function overlap1(a0, a1, b0, b1) {
  return Math.max(0, Math.min(a1, b1) - Math.max(a0, b0));
}

/**
 * The viewer's model of a report. Throws an Error naming the bad field when the parts
 * every report must have (order, plan) are missing or malformed.
 */
export function readReport(raw) {
  if (!raw || typeof raw !== 'object') throw new Error('report data: not a JSON object');
  const order = raw.order;
  const plan = raw.plan;
  if (!order || !Array.isArray(order.items)) throw new Error('report data: order.items missing');
  if (!plan || !Array.isArray(plan.items)) throw new Error('report data: plan.items missing');
  const warnings = [];

  const csize = vec3(order.container && order.container.size);
  if (!csize) throw new Error('report data: order.container.size must hold 3 numbers');
  const container = { size: csize, wall: num(order.container.wall_thickness, 0.005) };

  // Items: the order's description joined with the plan's placement, by id.
  const byId = new Map();
  const items = order.items.map((it, index) => {
    const item = {
      index,
      id: String(it.id),
      name: typeof it.name === 'string' && it.name ? it.name : String(it.id),
      types: normaliseTypes(it.types),
      mass: num(it.mass, 0),
      ownSize: vec3(it.size) || [0, 0, 0],
      packed: false,
      position: null,
      size: null,
      orientation: '',
      reason: '',
      step: -1,
      metrics: null,
      problems: [],
    };
    byId.set(item.id, item);
    return item;
  });
  for (const [k, p] of plan.items.entries()) {
    const item = byId.get(String(p && p.id));
    if (!item) {
      warnings.push(`plan.items[${k}]: no item '${p && p.id}' in the order`);
      continue;
    }
    if (p.packed) {
      const pos = vec3(p.position);
      const size = vec3(p.size);
      if (!pos || !size) {
        warnings.push(`plan.items[${k}] ('${item.id}'): packed without position and size`);
        continue;
      }
      item.packed = true;
      item.position = pos;
      item.size = size;
      item.orientation = typeof p.orientation === 'string' ? p.orientation : '';
    } else {
      item.reason = typeof p.reason === 'string' ? p.reason : '';
    }
  }

  // The packing sequence; packed items it misses are appended bottom-up.
  const sequence = [];
  for (const id of Array.isArray(plan.sequence) ? plan.sequence : []) {
    const item = byId.get(String(id));
    if (item && item.packed && item.step < 0) {
      item.step = sequence.length;
      sequence.push(item.index);
    }
  }
  const missing = items.filter((it) => it.packed && it.step < 0);
  if (missing.length && Array.isArray(plan.sequence))
    warnings.push(`plan.sequence misses ${missing.length} packed item(s); appended bottom-up`);
  missing
    .sort((a, b) => a.position[2] - a.size[2] / 2 - (b.position[2] - b.size[2] / 2))
    .forEach((it) => {
      it.step = sequence.length;
      sequence.push(it.index);
    });

  // Rules and metrics.
  const rules = (Array.isArray(order.rules) ? order.rules : []).map((r) => ({
    id: String(r.id),
    description: typeof r.description === 'string' ? r.description : '',
    relation: typeof r.relation === 'string' ? r.relation : '',
    subject: Array.isArray(r.subject) ? r.subject : [],
    object: Array.isArray(r.object) ? r.object : [],
    penalty: num(r.penalty, 0),
    hard: !!r.hard,
  }));
  const metrics = raw.metrics && typeof raw.metrics === 'object' ? raw.metrics
    : plan.metrics && typeof plan.metrics === 'object' ? plan.metrics : null;
  if (metrics && Array.isArray(metrics.items)) {
    for (const m of metrics.items) {
      const item = byId.get(String(m && m.id));
      if (item) item.metrics = m;
    }
  }

  // Problems, each naming the items involved.
  const problems = [];
  const add = (p) => {
    p.index = problems.length;
    problems.push(p);
    for (const i of p.items) items[i].problems.push(p.index);
  };
  const name = (i) => items[i].name;
  for (const v of metrics && Array.isArray(metrics.violations) ? metrics.violations : []) {
    const a = byId.get(String(v.item));
    const b = byId.get(String(v.other));
    if (!a || !b) continue;
    const rule = rules.find((r) => r.id === v.rule);
    const rel = rule ? rule.relation.replace(/_/g, ' ') : 'related to';
    add({
      kind: 'violation',
      severity: 'error',
      rule: String(v.rule),
      hard: !!v.hard || (rule ? rule.hard : false),
      title: `rule ${v.rule}${rule && rule.description ? ` (${rule.description})` : ''}`,
      text: `${b.name} is ${rel} ${a.name}`,
      items: [a.index, b.index],
    });
  }
  const packed = items.filter((it) => it.packed);
  const lo = (it, a) => it.position[a] - it.size[a] / 2;
  const hi = (it, a) => it.position[a] + it.size[a] / 2;
  const tol = 1e-6;
  for (let i = 0; i < packed.length; ++i) {
    for (let j = i + 1; j < packed.length; ++j) {
      const a = packed[i];
      const b = packed[j];
      const l = [0, 1, 2].map((k) => overlap1(lo(a, k), hi(a, k), lo(b, k), hi(b, k)));
      if (l.every((x) => x > tol)) {
        add({
          kind: 'overlap',
          severity: 'error',
          title: 'overlap',
          text: `${a.name} and ${b.name} overlap by ${(l[0] * l[1] * l[2] * 1e6).toFixed(1)} cm³`,
          items: [a.index, b.index],
        });
      }
    }
  }
  for (const it of packed) {
    const out = Math.max(...[0, 1, 2].map((k) => Math.max(-lo(it, k), hi(it, k) - csize[k])));
    if (out > tol)
      add({ kind: 'outside', severity: 'error', title: 'outside the box',
        text: `${it.name} sticks out of the container by ${(out * 1e3).toFixed(1)} mm`, items: [it.index] });
    const m = it.metrics;
    if (!m) continue;
    if (m.stable === false)
      add({ kind: 'unstable', severity: 'error', title: 'unstable',
        text: `${it.name}: its centre of mass is outside its support`, items: [it.index] });
    const ratio = num(m.support_ratio, 1);
    if (!m.on_floor && ratio < 0.999)
      add({ kind: 'unsupported', severity: ratio < 0.5 ? 'error' : 'warning', title: 'unsupported',
        text: `${it.name}: only ${(ratio * 100).toFixed(0)} % of its base is supported`, items: [it.index] });
  }
  for (const it of items.filter((x) => !x.packed))
    add({ kind: 'unpacked', severity: 'warning', title: 'not packed',
      text: `${it.name}${it.reason ? `: ${it.reason}` : ''}`, items: [it.index] });

  return {
    format: typeof raw.format === 'string' ? raw.format : '',
    title: typeof raw.title === 'string' ? raw.title : `robopack report: ${order.name || ''}`,
    generator: typeof raw.generator === 'string' ? raw.generator : '',
    orderName: typeof order.name === 'string' ? order.name : '',
    container,
    items,
    sequence,
    rules,
    metrics,
    summary: plan.summary && typeof plan.summary === 'object' ? plan.summary : null,
    problems,
    verify: readVerify(raw.verify, byId, warnings),
    trajectories: readTrajectories(raw.trajectories, byId, warnings),
    robot: readRobot(raw.robot, byId, warnings),
    warnings,
  };
}

/**
 * The physics check (`robopack verify --json`): an object with "items", one per packed
 * item, each with "id" and its pose at the end, "final_position_m" (or "final_position",
 * "settled_position") and optionally a unit quaternion [w, x, y, z] "final_quaternion_wxyz"
 * (or "final_quaternion"; without one the box is drawn in its planned orientation), plus
 * "position_error_m", "tilt_rad", "toppled", "at_rest", "within_tolerance" when known. The
 * scalar members of the top level ("stable", "message", ...) form its summary.
 */
export function readVerify(raw, byId, warnings) {
  if (raw === undefined || raw === null) return null;
  const list = Array.isArray(raw) ? raw : raw && Array.isArray(raw.items) ? raw.items : null;
  if (!list) {
    warnings.push('physics check: no "items" list; not shown');
    return null;
  }
  const entries = [];
  for (const [k, e] of list.entries()) {
    const item = e && byId.get(String(e.id));
    if (!item || !item.packed) {
      warnings.push(`physics check: items[${k}]: no packed item '${e && e.id}'`);
      continue;
    }
    const pick = (...keys) => keys.map((key) => e[key]).find((x) => x !== undefined);
    const pos = vec3(pick('final_position_m', 'final_position', 'settled_position_m', 'settled_position'));
    if (!pos) {
      warnings.push(`physics check: items[${k}] ('${item.id}'): no final position`);
      continue;
    }
    const q = quat(pick('final_quaternion_wxyz', 'final_quaternion', 'settled_quaternion'));
    const d = Math.hypot(...[0, 1, 2].map((a) => pos[a] - item.position[a]));
    const tilt = num(e.tilt_rad, q ? 2 * Math.acos(Math.min(1, Math.abs(q[0]))) : 0);
    entries.push({
      item: item.index, position: pos, quaternion: q || [1, 0, 0, 0], hasRotation: !!q,
      displacement: num(e.position_error_m, d), tilt,
      toppled: e.toppled === true, atRest: e.at_rest !== false,
      withinTolerance: typeof e.within_tolerance === 'boolean' ? e.within_tolerance : null,
    });
  }
  const summary = {};
  for (const [key, value] of Object.entries(Array.isArray(raw) ? {} : raw))
    if (value === null || typeof value !== 'object') summary[key] = value;
  return { entries, summary };
}

/** A pose [x, y, z, qw, qx, qy, qz], or null. */
function pose7(p) {
  if (!Array.isArray(p) || p.length !== 7) return null;
  const v = p.map((e) => num(e, NaN));
  return v.some(Number.isNaN) ? null : v;
}

/**
 * The arm (written by robopack's report from the trajectory file and the cell, see
 * io/report_robot.hpp): its links' shapes and, per item, the links' poses every `dt`.
 */
export function readRobot(raw, byId, warnings) {
  if (raw === undefined || raw === null) return null;
  if (!Array.isArray(raw.links) || !Array.isArray(raw.items)) {
    warnings.push('robot: needs "links" and "items"; not drawn');
    return null;
  }
  const links = raw.links.map((l) => ({
    name: String(l && l.name),
    shapes: (l && Array.isArray(l.shapes) ? l.shapes : [])
      .map((sh) => ({ kind: String(sh.kind), size: vec3(sh.size), pose: pose7(sh.pose) }))
      .filter((sh) => sh.size && sh.pose),
  }));
  const obstacles = (Array.isArray(raw.obstacles) ? raw.obstacles : [])
    .map((o) => ({ name: String(o.name), size: vec3(o.size), pose: pose7(o.pose) }))
    .filter((o) => o.size && o.pose);
  const segments = new Map();
  for (const [k, it] of raw.items.entries()) {
    const item = byId.get(String(it && it.id));
    const frames = it && Array.isArray(it.frames) ? it.frames : [];
    const ok = frames.length > 0 && frames.every((f) => Array.isArray(f) && f.length === links.length && f.every(pose7));
    if (!item || !ok) {
      warnings.push(`robot: items[${k}] ('${it && it.id}'): no usable frames; skipped`);
      continue;
    }
    segments.set(item.index, { frames, duration: num(it.duration_s, frames.length * num(raw.dt, 0.1)) });
  }
  return { name: String(raw.name || 'robot'), dt: num(raw.dt, 0.1), links, obstacles, segments };
}

/**
 * Robot trajectories ("robopack.trajectory/1", `robopack motion`): "joints" and "items", each
 * with "id", "status", "success", "message", "duration_s" and "trajectory" {t, q, qd}. Only
 * what the table needs is read here; the arm's animation comes precomputed in "robot".
 */
export function readTrajectories(raw, byId, warnings) {
  if (raw === undefined || raw === null) return null;
  if (!raw || !Array.isArray(raw.items)) {
    warnings.push('trajectories: no "items" list; not shown');
    return null;
  }
  const segments = [];
  for (const it of raw.items) {
    if (!it || typeof it !== 'object') continue;
    const item = byId.get(String(it.id));
    const t = it.trajectory && Array.isArray(it.trajectory.t) ? it.trajectory.t : [];
    segments.push({
      item: item ? item.index : -1,
      label: String(it.id),
      status: typeof it.status === 'string' ? it.status : '',
      success: it.success !== false,
      message: typeof it.message === 'string' ? it.message : '',
      points: t.length,
      duration: num(it.duration_s, t.length ? num(t[t.length - 1], 0) - num(t[0], 0) : 0),
    });
  }
  return { jointNames: Array.isArray(raw.joints) ? raw.joints.map((j) => String(j && (j.name ?? j))) : [], segments };
}
