// The page's 3D views: one WebGL renderer on a fixed canvas behind the page,
// drawing each view's scene into the rectangle of its element (scissor), so a
// query's dozen views need one WebGL context, not a dozen.
import * as THREE from '/static/three/three.module.js';
import { OrbitControls } from '/static/three/addons/controls/OrbitControls.js';

const BACKGROUND = new THREE.Color(0xf4f3ef);

// A take as /api/sequences/{id}/positions returns it, turned Y-up.
export class Take {
  constructor(json, colors) {
    this.json = json;
    this.count = json.frames.length;
    this.points = json.parents.length;
    this.parents = json.parents;
    this.nodes = json.nodes;
    this.colors = colors;  // node name -> '#rrggbb'
    const up = this.upAxis();
    const q = new THREE.Quaternion().setFromUnitVectors(up, new THREE.Vector3(0, 1, 0));
    this.xyz = new Float32Array(this.count * this.points * 3);
    const v = new THREE.Vector3();
    let lowest = Infinity;
    const min = new THREE.Vector3(Infinity, Infinity, Infinity), max = min.clone().negate();
    for (let f = 0; f < this.count; f++) {
      const row = json.frames[f];
      for (let j = 0; j < this.points; j++) {
        v.set(row[3 * j], row[3 * j + 1], row[3 * j + 2]).applyQuaternion(q);
        this.xyz.set([v.x, v.y, v.z], (f * this.points + j) * 3);
        lowest = Math.min(lowest, v.y);
        min.min(v); max.max(v);
      }
    }
    this.ground = lowest;
    this.min = min; this.max = max;
    const heights = [];
    for (let f = 0; f < this.count; f += Math.max(1, Math.floor(this.count / 200))) {
      let lo = Infinity, hi = -Infinity;
      for (let j = 0; j < this.points; j++) { const y = this.xyz[(f * this.points + j) * 3 + 1]; lo = Math.min(lo, y); hi = Math.max(hi, y); }
      heights.push(hi - lo);
    }
    heights.sort((a, b) => a - b);
    this.height = heights[Math.floor(heights.length / 2)] || 1;
    this.lookFrom = this.viewDirection();
  }

  // Where the camera stands, as the pictures choose it: across the direction
  // of travel for a take that travels, else in front of the actor, turned 35
  // degrees; 20 degrees above.
  viewDirection() {
    const v = new THREE.Vector3(), side = new THREE.Vector3();
    let mx = 0, mz = 0, sxx = 0, sxz = 0, szz = 0;
    for (let f = 0; f < this.count; f++) { this.at(f, 0, v); mx += v.x; mz += v.z; }
    mx /= this.count; mz /= this.count;
    for (let f = 0; f < this.count; f++) {
      this.at(f, 0, v);
      sxx += (v.x - mx) ** 2; sxz += (v.x - mx) * (v.z - mz); szz += (v.z - mz) ** 2;
    }
    const spread = 2 * Math.sqrt((sxx + szz) / this.count);
    let dir;
    if (spread > 0.5 * this.height) {
      const a = 0.5 * Math.atan2(2 * sxz, sxx - szz);
      dir = new THREE.Vector3(-Math.sin(a), 0, Math.cos(a)).applyAxisAngle(new THREE.Vector3(0, 1, 0), -20 * Math.PI / 180);
    } else {
      const right = ['right_arm', 'right_hand', 'right_leg', 'right_foot'], left = ['left_arm', 'left_hand', 'left_leg', 'left_foot'];
      for (let f = 0; f < this.count; f += Math.max(1, Math.floor(this.count / 50)))
        for (let j = 0; j < this.points; j++) {
          const n = this.nodes[j];
          if (right.includes(n)) side.add(this.at(f, j, v));
          else if (left.includes(n)) side.sub(this.at(f, j, v));
        }
      side.y = 0;
      if (side.lengthSq() === 0) side.set(1, 0, 0);
      dir = new THREE.Vector3(0, 1, 0).cross(side.normalize()).applyAxisAngle(new THREE.Vector3(0, 1, 0), 35 * Math.PI / 180);
    }
    const e = 20 * Math.PI / 180;
    return dir.normalize().multiplyScalar(Math.cos(e)).add(new THREE.Vector3(0, Math.sin(e), 0));
  }

  // The world axis nearest feet -> head (as the pictures find it).
  upAxis() {
    const j = this.json, rise = [0, 0, 0];
    const step = Math.max(1, Math.floor(this.count / 50));
    for (let f = 0; f < this.count; f += step) {
      const mean = (pick) => {
        const s = [0, 0, 0]; let n = 0;
        for (let p = 0; p < this.points; p++) if (pick(j.nodes[p])) { for (let a = 0; a < 3; a++) s[a] += j.frames[f][3 * p + a]; n++; }
        return n ? s.map((x) => x / n) : null;
      };
      const head = mean((n) => n === 'head'), feet = mean((n) => n === 'left_foot' || n === 'right_foot');
      if (head && feet) for (let a = 0; a < 3; a++) rise[a] += head[a] - feet[a];
    }
    let axis = 1;
    if (rise.some((x) => x !== 0)) axis = [0, 1, 2].reduce((b, a) => (Math.abs(rise[a]) > Math.abs(rise[b]) ? a : b), 0);
    const up = new THREE.Vector3();
    up.setComponent(axis, rise[axis] < 0 ? -1 : 1);
    return up;
  }

  at(f, j, out) { const i = (f * this.points + j) * 3; return out.set(this.xyz[i], this.xyz[i + 1], this.xyz[i + 2]); }
}

function niceStep(x) {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  for (const m of [1, 2, 5, 10]) if (m * p >= x) return m * p;
  return 10 * p;
}

// One view: a take's scene in an element's rectangle.
export class View {
  constructor(stage, element, take, highlight, interactive) {
    this.element = element;
    this.take = take;
    this.scene = new THREE.Scene();
    this.scene.background = BACKGROUND;
    const h = take.height;
    const size = Math.max(take.max.x - take.min.x, take.max.z - take.min.z) + h;
    const step = niceStep(h / 2);
    const divisions = Math.max(2, Math.min(200, Math.ceil(size / step)));
    const grid = new THREE.GridHelper(divisions * step, divisions, 0xc8c8c8, 0xdedede);
    grid.position.set((take.min.x + take.max.x) / 2, take.ground, (take.min.z + take.max.z) / 2);
    this.scene.add(grid);
    // Bones: one segment from each point to its parent, in its parent's leaf colour.
    this.bones = [];
    for (let j = 0; j < take.points; j++) if (take.parents[j] >= 0) this.bones.push([take.parents[j], j]);
    // Each bone a cylinder (WebGL draws lines one pixel wide), the chosen
    // node's leaves thicker, the others paler.
    const lit = new Set(highlight.leaves), c = new THREE.Color();
    this.radius = [];
    this.mesh = new THREE.InstancedMesh(new THREE.CylinderGeometry(1, 1, 1, 8), new THREE.MeshLambertMaterial(),
                                        Math.max(1, this.bones.length));
    this.bones.forEach(([p], i) => {
      const node = take.nodes[p], on = highlight.name === 'body' || lit.has(node);
      c.set(take.colors[node] || '#999999');
      if (!on) c.lerp(new THREE.Color(0xffffff), 0.65);
      this.mesh.setColorAt(i, c);
      this.radius.push(h / 110 * (on && highlight.name !== 'body' ? 1.6 : 1));
    });
    this.scene.add(this.mesh);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.2);
    sun.position.set(1, 2, 1.5);
    this.scene.add(sun);
    // The root's trajectory on the ground.
    const track = [], v = new THREE.Vector3();
    for (let f = 0; f < take.count; f++) { take.at(f, 0, v); track.push(v.x, take.ground + h / 500, v.z); }
    const trackGeometry = new THREE.BufferGeometry();
    trackGeometry.setAttribute('position', new THREE.Float32BufferAttribute(track, 3));
    this.scene.add(new THREE.Line(trackGeometry, new THREE.LineBasicMaterial({ color: 0x8a8a8a })));
    // A camera framing the whole take, from the front-side and a little above.
    const center = take.min.clone().add(take.max).multiplyScalar(0.5);
    const extent = Math.max(take.max.x - take.min.x, take.max.z - take.min.z, h);
    this.camera = new THREE.PerspectiveCamera(40, 1, h / 100, extent * 50);
    this.camera.position.copy(center).add(take.lookFrom.clone().multiplyScalar(extent * 1.7));
    this.camera.lookAt(center);
    if (interactive) {
      this.controls = new OrbitControls(this.camera, element);
      this.controls.target.copy(center);
      this.controls.update();
    }
    this.frame = -1;
    this.show(0);
    stage.add(this);
  }

  show(f) {
    f = Math.max(0, Math.min(this.take.count - 1, f | 0));
    if (f === this.frame) return;
    this.frame = f;
    const a = new THREE.Vector3(), b = new THREE.Vector3(), d = new THREE.Vector3(), y = new THREE.Vector3(0, 1, 0);
    const m = new THREE.Matrix4(), q = new THREE.Quaternion(), s = new THREE.Vector3();
    this.bones.forEach(([p, j], i) => {
      this.take.at(f, p, a); this.take.at(f, j, b);
      d.subVectors(b, a);
      const len = d.length();
      q.setFromUnitVectors(y, len > 0 ? d.divideScalar(len) : y);
      s.set(this.radius[i], len, this.radius[i]);
      m.compose(a.add(b).multiplyScalar(0.5), q, s);
      this.mesh.setMatrixAt(i, m);
    });
    this.mesh.instanceMatrix.needsUpdate = true;
  }

  dispose() {
    this.scene.traverse((o) => { if (o.geometry) o.geometry.dispose(); if (o.material) o.material.dispose(); });
    if (this.controls) this.controls.dispose();
  }
}

// The renderer behind the page and its views.
export class Stage {
  constructor(canvas) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, alpha: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.views = new Set();
    this.onFrame = null;
    const loop = (t) => { this.render(t); requestAnimationFrame(loop); };
    requestAnimationFrame(loop);
  }
  add(view) { this.views.add(view); }
  remove(view) { if (this.views.delete(view)) view.dispose(); }
  render(t) {
    const r = this.renderer, w = window.innerWidth, h = window.innerHeight;
    const size = r.getSize(new THREE.Vector2());
    if (size.x !== w || size.y !== h) r.setSize(w, h, false);
    if (this.onFrame) this.onFrame(t);
    r.setScissorTest(false);
    r.setClearColor(0x000000, 0);
    r.clear();
    r.setScissorTest(true);
    for (const view of this.views) {
      const rect = view.element.getBoundingClientRect();
      if (rect.bottom < 0 || rect.top > h || rect.right < 0 || rect.left > w || rect.width < 2 || rect.height < 2) continue;
      view.camera.aspect = rect.width / rect.height;
      view.camera.updateProjectionMatrix();
      r.setViewport(rect.left, h - rect.bottom, rect.width, rect.height);
      r.setScissor(rect.left, h - rect.bottom, rect.width, rect.height);
      r.render(view.scene, view.camera);
    }
  }
}
