// The 3D view: the container as a translucent open box, one box mesh per packed item
// coloured by handling type, the packing sequence as a step slider with a play button that
// lowers each item from above, hover names, selection and problem highlighting, and the
// settled poses of a physics check as outlines.
//
// All objects live in the group `world`, whose frame is the container frame (x width,
// y depth, z up, metres); the group is turned so that z points up on screen.

import {
  AmbientLight, BoxGeometry, CapsuleGeometry, Color, CylinderGeometry, SphereGeometry, DirectionalLight, EdgesGeometry, GridHelper, Group,
  HemisphereLight, LineBasicMaterial, LineSegments, Mesh, MeshLambertMaterial,
  PerspectiveCamera, Quaternion, Raycaster, Scene, Vector2, Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

/** Colour of each handling type (also used by the panels' swatches). */
export const TYPE_COLOURS = {
  rigid: '#4e79a7',
  deformable: '#59a14f',
  breakable: '#f28e2b',
  other: '#a9a29c',
};
const EDGE = { normal: 0x2b3138, error: 0xd11a1a, warning: 0xe09000, selected: 0x1565c0 };
const DROP_S = 0.55;  // Default time to lower one item during play [s].

function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function mm(x) {
  return `${(x * 1e3).toFixed(0)}`;
}

export class Viewer {
  constructor(host, report) {
    this.host = host;
    this.report = report;
    this.step = report.sequence.length;
    this.playing = false;
    this.frames = 0;
    this.selection = null;  // { items: Set<int>, problem: int|null, item: int|null }
    this.hover = -1;
    this.onSelect = () => {};
    this.meshes = new Map();  // item index -> Mesh
    this.settled = [];        // outline objects of the physics check
    this.showSettled = false;
    this.dropSeconds = DROP_S;  // time to lower one item during play [s]
    this.robotSpeed = 2;        // with the arm: playback speed (1 = real time)

    this.scene = new Scene();
    this.scene.background = new Color(0xf6f7f9);
    this.world = new Group();
    this.world.rotation.x = -Math.PI / 2;  // container z up -> three's y up
    this.scene.add(this.world);
    this.camera = new PerspectiveCamera(40, 1, 0.01, 50);

    this.ok = false;
    try {
      this.renderer = new WebGLRenderer({ antialias: true });
      this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
      host.appendChild(this.renderer.domElement);
      this.ok = true;
    } catch (e) {
      this.renderer = null;
      host.appendChild(el('div', { id: 'rp-nogl' },
        `The 3D view needs WebGL, which this browser could not start (${e.message}). ` +
        'The tables beside it hold the whole plan.'));
    }

    this.buildLights();
    this.buildContainer();
    this.buildItems();
    this.buildSettled();
    this.buildRobot();
    this.buildToolbar();
    this.buildLegend();
    this.tip = el('div', { id: 'rp-tip' });
    host.appendChild(this.tip);

    if (this.renderer) {
      this.controls = new OrbitControls(this.camera, this.renderer.domElement);
      this.controls.addEventListener('change', () => this.render());
      this.resetCamera();
      this.raycaster = new Raycaster();
      this.renderer.domElement.addEventListener('pointermove', (ev) => this.onPointerMove(ev));
      this.renderer.domElement.addEventListener('pointerleave', () => this.setHover(-1, null));
      this.renderer.domElement.addEventListener('pointerdown', (ev) => { this.down = [ev.clientX, ev.clientY]; });
      this.renderer.domElement.addEventListener('pointerup', (ev) => this.onClick(ev));
      const resize = () => this.resize();
      if (typeof ResizeObserver !== 'undefined') new ResizeObserver(resize).observe(host);
      window.addEventListener('resize', resize);
      this.resize();
    }
    this.setStep(this.step);
  }

  // --- building -------------------------------------------------------------------------

  buildLights() {
    this.scene.add(new HemisphereLight(0xffffff, 0x8a8f96, 1.6));
    this.scene.add(new AmbientLight(0xffffff, 0.35));
    const sun = new DirectionalLight(0xffffff, 1.4);
    sun.position.set(0.6, 1.4, 0.9);
    this.scene.add(sun);
  }

  buildContainer() {
    const [W, D, H] = this.report.container.size;
    const t = Math.max(0.001, this.report.container.wall);
    const wallMat = new MeshLambertMaterial({ color: 0xc8a97e, transparent: true, opacity: 0.16,
      depthWrite: false });
    const floorMat = new MeshLambertMaterial({ color: 0xc8a97e, transparent: true, opacity: 0.45,
      depthWrite: false });
    const slab = (size, centre, mat) => {
      const m = new Mesh(new BoxGeometry(...size), mat);
      m.position.set(...centre);
      m.userData.role = 'container';
      m.renderOrder = -1;
      this.world.add(m);
    };
    slab([W + 2 * t, D + 2 * t, t], [W / 2, D / 2, -t / 2], floorMat);
    slab([t, D + 2 * t, H], [-t / 2, D / 2, H / 2], wallMat);
    slab([t, D + 2 * t, H], [W + t / 2, D / 2, H / 2], wallMat);
    slab([W, t, H], [W / 2, -t / 2, H / 2], wallMat);
    slab([W, t, H], [W / 2, D + t / 2, H / 2], wallMat);
    const inner = new LineSegments(new EdgesGeometry(new BoxGeometry(W, D, H)),
      new LineBasicMaterial({ color: 0x8d6e4a }));
    inner.position.set(W / 2, D / 2, H / 2);
    this.world.add(inner);
    const span = Math.max(W, D) * 2.5;
    const grid = new GridHelper(span, 10, 0xc9ced6, 0xe1e5ea);
    grid.position.set(W / 2, -t - 0.0005, -D / 2);  // three's frame: ground below the floor
    this.scene.add(grid);
  }

  buildItems() {
    for (const idx of this.report.sequence) {
      const it = this.report.items[idx];
      const geo = new BoxGeometry(...it.size);
      const colours = it.types.map((t) => TYPE_COLOURS[t] || TYPE_COLOURS.other);
      // Several types: faces ±x and ±z in the first colour, ±y in the second.
      const mats = colours.length > 1
        ? [0, 0, 1, 1, 0, 0].map((k) => new MeshLambertMaterial({ color: colours[k], transparent: true }))
        : new MeshLambertMaterial({ color: colours[0], transparent: true });
      const mesh = new Mesh(geo, mats);
      mesh.position.set(...it.position);
      mesh.userData.item = idx;
      const severity = this.severity(it);
      const edges = new LineSegments(new EdgesGeometry(geo),
        new LineBasicMaterial({ color: EDGE[severity] }));
      edges.userData.role = 'edges';
      mesh.add(edges);
      mesh.userData.edges = edges;
      mesh.userData.severity = severity;
      this.world.add(mesh);
      this.meshes.set(idx, mesh);
    }
  }

  buildSettled() {
    const v = this.report.verify;
    if (!v) return;
    for (const e of v.entries) {
      const it = this.report.items[e.item];
      const colour = e.toppled || e.withinTolerance === false || !e.atRest ? 0xd11a1a
        : e.displacement < 0.005 && e.tilt < 0.09 ? 0x2e7d32 : 0xe09000;
      const obj = new LineSegments(new EdgesGeometry(new BoxGeometry(...it.size)),
        new LineBasicMaterial({ color: colour }));
      obj.position.set(...e.position);
      const [w, x, y, z] = e.quaternion;
      obj.quaternion.copy(new Quaternion(x, y, z, w));
      obj.userData.role = 'settled';
      obj.userData.item = e.item;
      obj.visible = false;
      this.world.add(obj);
      this.settled.push(obj);
    }
  }

  buildRobot() {
    const r = this.report.robot;
    this.robotLinks = [];
    if (!r) return;
    const linkMat = new MeshLambertMaterial({ color: 0xe8862a });
    const baseMat = new MeshLambertMaterial({ color: 0x5b6068 });
    const obstacleMat = new MeshLambertMaterial({ color: 0x9aa3ad, transparent: true, opacity: 0.35,
      depthWrite: false });
    const place = (obj, p) => {
      obj.position.set(p[0], p[1], p[2]);
      obj.quaternion.set(p[4], p[5], p[6], p[3]);
    };
    for (const [k, link] of r.links.entries()) {
      const g = new Group();
      g.userData.role = 'robot';
      for (const sh of link.shapes) {
        let geo;
        const [a, b, c] = sh.size;
        if (sh.kind === 'box') geo = new BoxGeometry(a, b, c);
        else if (sh.kind === 'cylinder') geo = new CylinderGeometry(a, a, b, 20).rotateX(Math.PI / 2);
        else if (sh.kind === 'capsule') geo = new CapsuleGeometry(a, b, 4, 14).rotateX(Math.PI / 2);
        else geo = new SphereGeometry(a, 16, 12);
        const m = new Mesh(geo, k === 0 ? baseMat : linkMat);
        m.userData.role = 'robot';
        place(m, sh.pose);
        g.add(m);
      }
      this.world.add(g);
      this.robotLinks.push(g);
    }
    for (const o of r.obstacles) {
      const m = new Mesh(new BoxGeometry(...o.size), obstacleMat);
      m.userData.role = 'obstacle';
      place(m, o.pose);
      this.world.add(m);
    }
    this.placeLink = place;
  }

  /** Pose the arm at frame `f` of item `idx`'s trajectory (clamped); false if it has none. */
  poseRobot(idx, f) {
    const seg = this.report.robot && this.report.robot.segments.get(idx);
    if (!seg) return false;
    const frame = seg.frames[Math.max(0, Math.min(seg.frames.length - 1, f))];
    for (const [k, g] of this.robotLinks.entries()) this.placeLink(g, frame[k]);
    return true;
  }

  /** Pose the arm as it is after the last shown step (or before the first). */
  poseRobotForStep() {
    if (!this.robotLinks.length) return;
    const seq = this.report.sequence;
    for (let k = this.step - 1; k >= 0; --k) if (this.poseRobot(seq[k], Infinity)) return;
    for (const idx of seq) if (this.poseRobot(idx, 0)) return;
  }

  buildToolbar() {
    const bar = el('div', { id: 'rp-toolbar' });
    this.playButton = el('button', { id: 'rp-play', type: 'button', title: 'Lower the items in packing order' }, '▶ Play');
    this.playButton.addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    const n = this.report.sequence.length;
    this.slider = el('input', { id: 'rp-step', type: 'range', min: '0', max: String(n), step: '1',
      value: String(n), 'aria-label': 'Packing step' });
    this.slider.addEventListener('input', () => {
      this.pause();
      this.setStep(Number(this.slider.value));
    });
    this.stepLabel = el('span', { id: 'rp-step-label' });
    const reset = el('button', { id: 'rp-reset', type: 'button', title: 'Reset the camera' }, 'Reset view');
    reset.addEventListener('click', () => this.resetCamera());
    bar.append(this.playButton, this.slider, this.stepLabel, reset);
    if (this.settled.length) {
      const b = el('button', { id: 'rp-settled', type: 'button',
        title: 'Show the poses the items settled in, in the physics check' }, 'Settled poses');
      b.addEventListener('click', () => {
        this.showSettled = !this.showSettled;
        b.style.background = this.showSettled ? '#dde9f8' : '';
        this.applyVisibility();
      });
      bar.appendChild(b);
    }
    this.host.appendChild(bar);
  }

  buildLegend() {
    const lg = el('div', { id: 'rp-legend' });
    for (const t of ['rigid', 'deformable', 'breakable', 'other']) {
      const row = el('div');
      row.appendChild(el('span', { class: 'sw', style: `background:${TYPE_COLOURS[t]}` }));
      row.appendChild(document.createTextNode(t));
      lg.appendChild(row);
    }
    const red = el('div');
    red.appendChild(el('span', { class: 'sw', style: 'background:#fff;border:2px solid #d11a1a' }));
    red.appendChild(document.createTextNode('problem'));
    lg.appendChild(red);
    this.host.appendChild(lg);
  }

  severity(it) {
    const ps = it.problems.map((i) => this.report.problems[i]);
    if (ps.some((p) => p.severity === 'error')) return 'error';
    if (ps.some((p) => p.severity === 'warning')) return 'warning';
    return 'normal';
  }

  // --- state ----------------------------------------------------------------------------

  itemMeshCount() {
    let n = 0;
    this.scene.traverse((o) => { if (o.isMesh && o.userData.item !== undefined) n += 1; });
    return n;
  }

  visibleItemCount() {
    let n = 0;
    this.scene.traverse((o) => {
      if (o.isMesh && o.userData.item !== undefined && o.visible) n += 1;
    });
    return n;
  }

  /** Where item `idx`'s centre appears on the page [CSS px], or null if not drawn. */
  screenPosition(idx) {
    const mesh = this.meshes.get(idx);
    if (!mesh || !this.renderer) return null;
    const p = mesh.getWorldPosition(new Vector3()).project(this.camera);
    const r = this.renderer.domElement.getBoundingClientRect();
    return { x: r.left + ((p.x + 1) / 2) * r.width, y: r.top + ((1 - p.y) / 2) * r.height };
  }

  robotShown() {
    return this.robotLinks.filter((g) => g.visible).length;
  }

  settledShown() {
    return this.settled.filter((o) => o.visible).length;
  }

  /** Show the first `k` items of the packing sequence (0 <= k <= number packed). */
  setStep(k) {
    const n = this.report.sequence.length;
    this.step = Math.max(0, Math.min(n, Math.round(Number(k) || 0)));
    this.slider.value = String(this.step);
    for (const mesh of this.meshes.values()) mesh.position.z = this.report.items[mesh.userData.item].position[2];
    this.applyVisibility();
    if (!this.playing) this.poseRobotForStep();
    const last = this.step > 0 ? this.report.items[this.report.sequence[this.step - 1]] : null;
    this.stepLabel.textContent = last ? `Step ${this.step} / ${n}: ${last.name}` : `Step 0 / ${n}: empty box`;
    this.render();
    return this.step;
  }

  applyVisibility() {
    for (const [idx, mesh] of this.meshes) mesh.visible = this.report.items[idx].step < this.step;
    for (const o of this.settled)
      o.visible = this.showSettled && this.report.items[o.userData.item].step < this.step;
    this.applyHighlight();
  }

  applyHighlight() {
    const sel = this.selection;
    for (const [idx, mesh] of this.meshes) {
      const focus = !sel || sel.items.has(idx);
      const mats = Array.isArray(mesh.material) ? mesh.material : [mesh.material];
      for (const m of mats) {
        m.opacity = focus ? 1 : 0.18;
        m.depthWrite = focus;
        m.emissive.setHex(idx === this.hover ? 0x333333 : sel && sel.items.has(idx) ? 0x1a2a44 : 0);
      }
      const edgeColour = sel && sel.items.has(idx) ? EDGE.selected : EDGE[mesh.userData.severity];
      mesh.userData.edges.material.color.setHex(edgeColour);
    }
    this.render();
  }

  /** Highlight problem `i` (its items) and show the step where all of them are placed. */
  selectProblem(i) {
    const p = this.report.problems[i];
    if (!p) return this.clearSelection();
    this.selection = { items: new Set(p.items), problem: i, item: null };
    const packedSteps = p.items.map((k) => this.report.items[k].step).filter((s) => s >= 0);
    if (packedSteps.length && Math.max(...packedSteps) >= this.step) this.setStep(Math.max(...packedSteps) + 1);
    this.applyHighlight();
    this.onSelect(this.selection);
    return true;
  }

  selectItem(i) {
    if (i < 0) return this.clearSelection();
    this.selection = { items: new Set([i]), problem: null, item: i };
    const s = this.report.items[i].step;
    if (s >= this.step) this.setStep(s + 1);
    this.applyHighlight();
    this.onSelect(this.selection);
    return true;
  }

  clearSelection() {
    this.selection = null;
    this.applyHighlight();
    this.onSelect(null);
    return false;
  }

  // --- play -----------------------------------------------------------------------------

  /**
   * Lower the items one by one in packing order, from above the rim down to their place,
   * starting from the empty box if all are shown. Each item gets at least one frame, so
   * no step is skipped on a slow machine; `playLog` records the steps shown.
   */
  play() {
    if (this.playing) return;
    const n = this.report.sequence.length;
    if (n === 0) return;
    if (this.step >= n) this.setStep(0);
    this.playing = true;
    this.playLog = [];
    this.playButton.textContent = '❚❚ Pause';
    const H = this.report.container.size[2];
    let k = this.step;  // item being lowered (index in the sequence)
    let start = performance.now();
    const tick = () => {
      if (!this.playing) return;
      const now = performance.now();
      const seg = this.report.robot && this.report.robot.segments.get(this.report.sequence[k]);
      const seconds = seg ? Math.max(0.05, seg.duration / this.robotSpeed) : this.dropSeconds;
      let u = (now - start) / 1000 / seconds;
      if (u >= 1 && this.step === k + 1) {
        k += 1;
        start = now;
        u = 0;
        if (k >= n) {
          this.pause();
          this.setStep(n);
          return;
        }
      }
      const idx = this.report.sequence[k];
      const it = this.report.items[idx];
      if (this.step !== k + 1) {
        this.setStep(k + 1);
        this.playLog.push(this.step);
      }
      const top = H + it.size[2] / 2 + 0.12;
      const mesh = this.meshes.get(idx);
      // With the arm: it moves along the item's trajectory, and the item drops into place
      // over the segment's last 30 %.
      const seg2 = this.report.robot && this.report.robot.segments.get(idx);
      if (seg2) this.poseRobot(idx, Math.floor(Math.min(1, u) * (seg2.frames.length - 1)));
      const v = seg2 ? Math.max(0, (Math.min(1, u) - 0.7) / 0.3) : Math.min(1, u);
      mesh.visible = !seg2 || u >= 0.7;
      const ease = 1 - (1 - v) ** 3;
      mesh.position.z = top + (it.position[2] - top) * ease;
      this.render();
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  pause() {
    if (!this.playing) return;
    this.playing = false;
    this.playButton.textContent = '▶ Play';
    this.setStep(this.step);
  }

  // --- camera, picking, drawing ---------------------------------------------------------

  resetCamera() {
    if (!this.controls) return;
    const [W, D, H] = this.report.container.size;
    const span = Math.max(W, D, H) * (this.robotLinks && this.robotLinks.length ? 2.6 : 1);
    this.world.updateMatrixWorld(true);
    const target = this.world.localToWorld(new Vector3(W / 2, D / 2, H * 0.35));
    const eye = this.world.localToWorld(new Vector3(W / 2 + 1.1 * span, D / 2 - 1.7 * span, H * 0.35 + 1.45 * span));
    this.camera.position.copy(eye);
    this.controls.target.copy(target);
    this.controls.update();
    this.render();
  }

  resize() {
    const w = Math.max(1, this.host.clientWidth);
    const h = Math.max(1, this.host.clientHeight);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.renderer.setSize(w, h);
    this.render();
  }

  pick(ev) {
    const r = this.renderer.domElement.getBoundingClientRect();
    const p = new Vector2(((ev.clientX - r.left) / r.width) * 2 - 1, -((ev.clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(p, this.camera);
    const visible = [...this.meshes.values()].filter((m) => m.visible);
    const hit = this.raycaster.intersectObjects(visible, false)[0];
    return hit ? hit.object.userData.item : -1;
  }

  onPointerMove(ev) {
    const idx = this.pick(ev);
    this.setHover(idx, ev);
  }

  setHover(idx, ev) {
    if (idx !== this.hover) {
      this.hover = idx;
      this.applyHighlight();
    }
    if (idx < 0 || !ev) {
      this.tip.style.display = 'none';
      return;
    }
    const it = this.report.items[idx];
    const r = this.host.getBoundingClientRect();
    this.tip.innerHTML = '';
    this.tip.appendChild(el('b', {}, it.name));
    const lines = [
      `${it.id} · ${it.types.join(', ')} · ${(it.mass * 1e3).toFixed(0)} g`,
      `step ${it.step + 1} · ${it.size.map(mm).join(' × ')} mm (${it.orientation || '?'})`,
    ];
    for (const p of it.problems) lines.push(`⚠ ${this.report.problems[p].text}`);
    for (const l of lines) this.tip.appendChild(el('div', {}, l));
    this.tip.style.display = 'block';
    this.tip.style.left = `${ev.clientX - r.left + 14}px`;
    this.tip.style.top = `${ev.clientY - r.top + 14}px`;
  }

  onClick(ev) {
    if (!this.down || Math.hypot(ev.clientX - this.down[0], ev.clientY - this.down[1]) > 4) return;
    const idx = this.pick(ev);
    if (idx < 0 || (this.selection && this.selection.item === idx)) this.clearSelection();
    else this.selectItem(idx);
  }

  render() {
    if (!this.renderer) return;
    this.renderer.render(this.scene, this.camera);
    this.frames += 1;
  }
}
