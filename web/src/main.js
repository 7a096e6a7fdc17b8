// The clearance viewer: draws the scene the page carries (the JSON in
// <script id="clearance-scene">, written by web/cpp/scene_page.cpp) with
// three.js. Z up as in ROS, metres, seconds. Nothing is fetched: the page
// works from file://.
//
// For tests and scripts the page exposes window.clearanceViewer (ready,
// primitiveCount, frameCount, setFrame, distances, kinematicsError) and sets
// document.body.dataset.ready once drawn.
import {
  AmbientLight,
  AxesHelper,
  BufferGeometry,
  Color,
  DirectionalLight,
  Float32BufferAttribute,
  GridHelper,
  Group,
  Line,
  LineBasicMaterial,
  Mesh,
  MeshBasicMaterial,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Raycaster,
  Scene,
  SphereGeometry,
  Vector2,
  Vector3,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { CSS2DObject, CSS2DRenderer } from 'three/addons/renderers/CSS2DRenderer.js';

import { forwardKinematics, kinematicsError } from './kinematics.js';
import { ClearancePlot } from './plot.js';
import { material, shapeMesh, triangleMesh } from './shapes.js';
import { css } from './style.js';

const kGroupColors = [0x7f8c9a, 0xe67e22, 0x27ae60, 0x8e44ad, 0x2980b9, 0xc0392b, 0x16a085];
const kClassColors = {
  self: '#8e44ad',
  arm_arm: '#e67e22',
  arm_base: '#2980b9',
  arm_obstacle: '#c0392b',
  base_obstacle: '#16a085',
};
const kPrimitiveOpacity = 0.45;
const kObstacleColor = 0xb03a2e;
const kWitnessRadius = 0.012;
const kSpeeds = [0.1, 0.25, 0.5, 1, 2, 4];

function element(tag, attributes = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function formatDistance(d) {
  return `${d.toFixed(4)} m`;
}

class Viewer {
  constructor(scene) {
    this.data = scene;
    this.robot = scene.robot;
    this.frames = scene.frames;
    this.frameIndex = 0;
    this.playing = false;
    this.speed = 1;
    this.primitives = [];
    this.meshCount = 0;
    this.buildPage();
    this.buildScene();
    this.buildRobot();
    this.buildObstacles();
    this.buildPairs();
    this.buildPaths();
    if (scene.kind === 'simulation') this.buildTimeline();
    else this.buildSliders();
    this.setFrame(0);
    this.fitCamera();
    this.animate();
  }

  // --- Page layout: the 3-D view on the left, the panel on the right.
  buildPage() {
    document.head.appendChild(element('style', {}, css));
    this.root = element('div', { id: 'viewer' });
    this.view = element('div', { id: 'view' });
    this.panel = element('div', { id: 'panel' });
    this.root.append(this.view, this.panel);
    document.body.appendChild(this.root);
    this.panel.appendChild(element('h1', {}, this.data.title));
    if (this.data.description) this.panel.appendChild(element('p', { class: 'description' }, this.data.description));
    if (this.data.collision) {
      const c = this.data.collision;
      const t = c.t === null || c.t === undefined ? '?' : Number(c.t).toFixed(3);
      this.panel.appendChild(element('div', { id: 'collision', class: 'banner' }, `Collision at t = ${t} s: ${c.pair}`));
    }
    if (this.data.summary) {
      const s = this.data.summary;
      const parts = [];
      if ('reached_goal' in s) parts.push(s.reached_goal ? 'reached its goals' : 'did not reach its goals');
      if (typeof s.min_clearance_m === 'number') parts.push(`min clearance ${formatDistance(s.min_clearance_m)}`);
      if (typeof s.simulated_s === 'number') parts.push(`${s.simulated_s.toFixed(2)} s simulated`);
      this.panel.appendChild(element('p', { id: 'summary' }, parts.join(', ')));
    }
    for (const note of this.data.notes || []) this.panel.appendChild(element('p', { class: 'note' }, note));
    this.table = element('table', { id: 'pairs' });
    this.table.appendChild(element('caption', {}, 'Closest pair of each class (the monitor)'));
    this.rows = {};
    for (const name of this.data.classes) {
      const row = element('tr', { 'data-class': name });
      const swatch = element('td', { class: 'swatch' });
      swatch.style.background = kClassColors[name];
      row.append(swatch, element('td', {}, name), element('td', { class: 'distance' }), element('td', { class: 'bodies' }));
      this.table.appendChild(row);
      this.rows[name] = row;
    }
    this.panel.appendChild(this.table);
    this.controls = element('div', { id: 'controls' });
    this.panel.appendChild(this.controls);
    this.tooltip = element('div', { id: 'tooltip' });
    this.tooltip.hidden = true;
    document.body.appendChild(this.tooltip);
  }

  buildScene() {
    this.scene = new Scene();
    this.scene.background = new Color(0xf4f5f7);
    this.camera = new PerspectiveCamera(45, 1, 0.01, 200);
    this.camera.up.set(0, 0, 1);
    this.renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.view.appendChild(this.renderer.domElement);
    this.labels = new CSS2DRenderer();
    this.labels.domElement.id = 'labels';
    this.view.appendChild(this.labels.domElement);
    this.orbit = new OrbitControls(this.camera, this.labels.domElement);
    this.scene.add(new AmbientLight(0xffffff, 1.2));
    const sun = new DirectionalLight(0xffffff, 1.8);
    sun.position.set(3, -4, 6);
    this.scene.add(sun);
    // Grid floor in the XY plane (1 m squares, 10 m), axes 0.5 m long (x red, y green, z blue).
    const grid = new GridHelper(10, 10, 0x999999, 0xcccccc);
    grid.rotation.x = Math.PI / 2;
    this.scene.add(grid);
    this.scene.add(new AxesHelper(0.5));
    const resize = () => {
      const w = Math.max(1, this.view.clientWidth);
      const h = Math.max(1, this.view.clientHeight);
      this.renderer.setSize(w, h);
      this.labels.setSize(w, h);
      this.camera.aspect = w / h;
      this.camera.updateProjectionMatrix();
    };
    window.addEventListener('resize', resize);
    resize();
    this.raycaster = new Raycaster();
    this.labels.domElement.addEventListener('pointermove', (event) => this.hover(event));
    this.labels.domElement.addEventListener('pointerleave', () => {
      this.tooltip.hidden = true;
    });
  }

  buildRobot() {
    this.linkGroups = this.robot.links.map((link) => {
      const group = new Group();
      group.matrixAutoUpdate = false;
      group.name = link.name;
      this.scene.add(group);
      return group;
    });
    const meshMaterial = material(0x9aa3ad, 1);
    this.robot.links.forEach((link, l) => {
      const color = kGroupColors[link.group % kGroupColors.length];
      for (const e of link.elements) {
        const mesh = shapeMesh(e.shape, material(color, kPrimitiveOpacity));
        mesh.renderOrder = 1;
        mesh.userData = { primitive: true, link: link.name, element: e, group: this.robot.groups[link.group] };
        this.linkGroups[l].add(mesh);
        this.primitives.push(mesh);
        if (e.mesh >= 0) {
          this.linkGroups[l].add(triangleMesh(this.robot.meshes[e.mesh], meshMaterial));
          ++this.meshCount;
        }
      }
    });
    const legend = element('p', { id: 'legend' });
    this.robot.groups.forEach((g, i) => {
      const s = element('span', { class: 'chip' }, g);
      s.style.background = `#${kGroupColors[i % kGroupColors.length].toString(16).padStart(6, '0')}`;
      legend.appendChild(s);
    });
    this.panel.insertBefore(legend, this.table);
  }

  buildObstacles() {
    this.obstacles = this.data.obstacles.map((o) => {
      const mesh = shapeMesh(o.shape, material(kObstacleColor, o.shape.type === 'halfspace' ? 0.15 : 0.55));
      mesh.userData = { obstacle: o, origin: mesh.position.clone() };
      this.scene.add(mesh);
      return mesh;
    });
    this.points = new Points(new BufferGeometry(), new PointsMaterial({ color: 0x34495e, size: 0.01 }));
    this.scene.add(this.points);
  }

  buildPairs() {
    this.pairObjects = {};
    for (const name of this.data.classes) {
      const color = new Color(kClassColors[name]);
      const geometry = new BufferGeometry();
      geometry.setAttribute('position', new Float32BufferAttribute([0, 0, 0, 0, 0, 0], 3));
      const line = new Line(geometry, new LineBasicMaterial({ color, depthTest: false }));
      line.renderOrder = 3;
      const dots = [0, 1].map(() => {
        const dot = new Mesh(new SphereGeometry(kWitnessRadius, 12, 8), new MeshBasicMaterial({ color, depthTest: false }));
        dot.renderOrder = 3;
        return dot;
      });
      const div = element('div', { class: 'pair-label', 'data-class': name });
      div.style.borderColor = kClassColors[name];
      const label = new CSS2DObject(div);
      const group = new Group();
      group.add(line, dots[0], dots[1], label);
      group.visible = false;
      this.scene.add(group);
      this.pairObjects[name] = { group, line, dots, label, div };
    }
  }

  buildPaths() {
    const paths = this.data.paths || {};
    const addPath = (points, color) => {
      if (!points || points.length < 2) return;
      const geometry = new BufferGeometry();
      geometry.setAttribute('position', new Float32BufferAttribute(points.flat(), 3));
      this.scene.add(new Line(geometry, new LineBasicMaterial({ color })));
    };
    addPath(paths.base, 0x2c3e50);
    Object.values(paths.end_effectors || {}).forEach((p, i) => addPath(p, kGroupColors[(i + 1) % kGroupColors.length]));
  }

  buildTimeline() {
    const c = this.controls;
    const times = this.frames.map((f) => f.t);
    this.slider = element('input', { type: 'range', id: 'timeline', min: 0, max: this.frames.length - 1, step: 1, value: 0 });
    this.timeText = element('span', { id: 'time' });
    this.playButton = element('button', { id: 'play' }, 'Play');
    const speed = element('select', { id: 'speed' });
    for (const s of kSpeeds) {
      const o = element('option', { value: s }, `${s}x`);
      if (s === 1) o.selected = true;
      speed.appendChild(o);
    }
    speed.addEventListener('change', () => {
      this.speed = Number(speed.value);
    });
    this.slider.addEventListener('input', () => {
      this.playing = false;
      this.playButton.textContent = 'Play';
      this.setFrame(Number(this.slider.value));
    });
    this.playButton.addEventListener('click', () => {
      this.playing = !this.playing;
      if (this.playing && this.frameIndex === this.frames.length - 1) this.setFrame(0);
      this.playButton.textContent = this.playing ? 'Pause' : 'Play';
      this.playTime = times[this.frameIndex];
      this.lastTick = performance.now();
    });
    const row = element('div', { class: 'timeline' });
    row.append(this.playButton, speed, this.timeText);
    c.append(element('h2', {}, 'Timeline'), this.slider, row);
    if (this.data.plot) {
      const canvas = element('canvas', { id: 'plot', width: 420, height: 200 });
      c.append(element('h2', {}, 'Clearance (m) over time (s)'), canvas);
      this.plot = new ClearancePlot(canvas, this.data.plot, kClassColors, (t) => {
        this.playing = false;
        this.playButton.textContent = 'Play';
        this.setFrame(this.frameAt(t));
      });
    }
  }

  /** The last frame at or before time t (s). */
  frameAt(t) {
    let lo = 0;
    let hi = this.frames.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.frames[mid].t <= t) lo = mid;
      else hi = mid - 1;
    }
    return lo;
  }

  buildSliders() {
    const c = this.controls;
    c.appendChild(element('h2', {}, 'Joints'));
    c.appendChild(
      element(
        'p',
        { class: 'hint' },
        'One joint at a time from the configuration given: the closest pairs were computed by the monitor for each value a slider offers.',
      ),
    );
    this.jointSliders = (this.data.sliders || []).map((s) => {
      const input = element('input', { type: 'range', min: 0, max: s.values.length - 1, step: 1, value: s.initial });
      input.dataset.joint = s.joint;
      const value = element('span', { class: 'value' });
      const unit = s.type === 'prismatic' ? 'm' : 'rad';
      const show = () => {
        value.textContent = `${s.values[Number(input.value)].toFixed(3)} ${unit}`;
      };
      input.addEventListener('input', () => {
        for (const other of this.jointSliders) {
          if (other.input !== input) {
            other.input.value = other.spec.initial;
            other.show();
          }
        }
        show();
        this.setFrame(s.frames[Number(input.value)]);
      });
      show();
      const row = element('label', { class: 'joint' });
      row.append(element('span', { class: 'name' }, s.joint), input, value);
      c.appendChild(row);
      return { spec: s, input, show };
    });
  }

  setFrame(index) {
    const i = Math.min(this.frames.length - 1, Math.max(0, Math.round(index)));
    this.frameIndex = i;
    const frame = this.frames[i];
    const X_WL = forwardKinematics(this.robot, frame.q, frame.base);
    X_WL.forEach((X, l) => {
      this.linkGroups[l].matrix.copy(X);
      this.linkGroups[l].matrixWorldNeedsUpdate = true;
    });
    this.data.obstacles.forEach((o, k) => {
      if (o.moving < 0) return;
      const p = new Vector3(...frame.obstacles[o.moving]).sub(new Vector3(...o.reference));
      this.obstacles[k].position.copy(this.obstacles[k].userData.origin).add(p);
    });
    this.points.geometry.dispose();
    this.points.geometry = new BufferGeometry();
    if (frame.points && frame.points.length) {
      this.points.geometry.setAttribute('position', new Float32BufferAttribute(frame.points, 3));
    }
    this.data.classes.forEach((name, c) => {
      const pair = frame.pairs[c];
      const o = this.pairObjects[name];
      const row = this.rows[name];
      const cell = row.querySelector('.distance');
      const bodies = row.querySelector('.bodies');
      if (!pair) {
        o.group.visible = false;
        cell.textContent = 'no pair';
        delete row.dataset.distance;
        bodies.textContent = '';
        return;
      }
      const a = new Vector3(...pair.a);
      const b = new Vector3(...pair.b);
      o.line.geometry.attributes.position.setXYZ(0, a.x, a.y, a.z);
      o.line.geometry.attributes.position.setXYZ(1, b.x, b.y, b.z);
      o.line.geometry.attributes.position.needsUpdate = true;
      o.line.geometry.computeBoundingSphere();
      o.dots[0].position.copy(a);
      o.dots[1].position.copy(b);
      o.label.position.copy(a.clone().add(b).multiplyScalar(0.5));
      o.div.textContent = `${name} ${formatDistance(pair.d)}`;
      o.div.dataset.distance = String(pair.d);
      o.div.classList.toggle('colliding', pair.d < 0);
      o.group.visible = true;
      cell.textContent = formatDistance(pair.d);
      row.dataset.distance = String(pair.d);
      row.classList.toggle('colliding', pair.d < 0);
      bodies.textContent = `${pair.na} to ${pair.nb}`;
    });
    if (this.slider) {
      this.slider.value = String(i);
      this.timeText.textContent = `t = ${frame.t.toFixed(3)} s (frame ${i + 1} of ${this.frames.length})`;
    }
    if (this.plot) this.plot.draw(frame.t);
  }

  fitCamera() {
    const box = { min: new Vector3(Infinity, Infinity, Infinity), max: new Vector3(-Infinity, -Infinity, -Infinity) };
    this.scene.updateMatrixWorld(true);
    const extend = (object) => {
      object.geometry.computeBoundingBox();
      const b = object.geometry.boundingBox.clone().applyMatrix4(object.matrixWorld);
      box.min.min(b.min);
      box.max.max(b.max);
    };
    this.primitives.forEach(extend);
    this.obstacles.filter((o) => o.userData.obstacle.shape.type !== 'halfspace').forEach(extend);
    const center = box.min.clone().add(box.max).multiplyScalar(0.5);
    const size = Math.max(0.5, box.max.clone().sub(box.min).length());
    this.orbit.target.copy(center);
    // Far enough for the bounding sphere (diameter size) to fill the 45 degree field of view: (size / 2) / sin(22.5 deg).
    this.camera.position.copy(center).add(new Vector3(1.1, -1.5, 0.9).normalize().multiplyScalar(size * 1.3));
    this.camera.lookAt(center);
    this.orbit.update();
  }

  hover(event) {
    const rect = this.labels.domElement.getBoundingClientRect();
    const ndc = new Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hit = this.raycaster.intersectObjects(this.primitives, false)[0];
    if (!hit) {
      this.tooltip.hidden = true;
      return;
    }
    const u = hit.object.userData;
    const e = u.element;
    const lines = [`link ${u.link} (${u.group})`, `${e.name}: ${e.shape.type} from ${e.source}`];
    if (typeof e.tightness === 'number') lines.push(`fit tightness ${e.tightness.toFixed(3)} (volume / source's)`);
    if (e.mesh_file) lines.push(e.mesh_file);
    this.tooltip.textContent = lines.join('\n');
    this.tooltip.style.left = `${event.clientX + 12}px`;
    this.tooltip.style.top = `${event.clientY + 12}px`;
    this.tooltip.hidden = false;
  }

  animate() {
    const tick = () => {
      if (this.playing) {
        const now = performance.now();
        this.playTime += ((now - this.lastTick) / 1000) * this.speed;
        this.lastTick = now;
        const last = this.frames.length - 1;
        if (this.playTime >= this.frames[last].t) {
          this.playing = false;
          this.playButton.textContent = 'Play';
          this.setFrame(last);
        } else {
          const i = this.frameAt(this.playTime);
          if (i !== this.frameIndex) this.setFrame(i);
        }
      }
      this.orbit.update();
      this.renderer.render(this.scene, this.camera);
      this.labels.render(this.scene, this.camera);
      requestAnimationFrame(tick);
    };
    this.renderer.render(this.scene, this.camera);
    this.labels.render(this.scene, this.camera);
    requestAnimationFrame(tick);
  }
}

function start() {
  const api = { ready: false, error: null };
  window.clearanceViewer = api;
  try {
    const source = document.getElementById('clearance-scene');
    if (!source) throw new Error('the page holds no <script id="clearance-scene">');
    const scene = JSON.parse(source.textContent);
    if (scene.format !== 'clearance-scene' || scene.version !== 1) {
      throw new Error(`unsupported scene format ${scene.format} version ${scene.version}`);
    }
    const viewer = new Viewer(scene);
    Object.assign(api, {
      kind: scene.kind,
      primitiveCount: () => viewer.primitives.length,
      meshCount: () => viewer.meshCount,
      frameCount: () => viewer.frames.length,
      frameIndex: () => viewer.frameIndex,
      frameTime: (i) => viewer.frames[i].t,
      setFrame: (i) => viewer.setFrame(i),
      distances: () => Object.fromEntries(Object.entries(viewer.pairObjects).map(([k, o]) => [k, o.group.visible ? Number(o.div.dataset.distance) : null])),
      kinematicsError: () => (scene.check ? kinematicsError(scene.robot, scene.frames[scene.check.frame], scene.check) : null),
    });
    // Ready once the first frame has been drawn.
    requestAnimationFrame(() => {
      api.ready = true;
      document.body.dataset.ready = 'true';
    });
  } catch (error) {
    api.error = String(error && error.message ? error.message : error);
    document.body.appendChild(element('pre', { id: 'error' }, `clearance viewer: ${api.error}`));
    console.error(`clearance viewer: ${api.error}`);
  }
}

start();
