// The 3-D replay: the model's geoms (from MuJoCo, in body frames) moved by the recorded body
// poses, with play/pause, speed, a scrub bar and a camera that follows the torso.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const PLANE_EXTENT = 40;  // m, for MuJoCo's infinite planes (size 0)

function checker() {
  const data = new Uint8Array([215, 222, 230, 255, 170, 182, 196, 255, 170, 182, 196, 255, 215, 222, 230, 255]);
  const t = new THREE.DataTexture(data, 2, 2);
  t.magFilter = THREE.NearestFilter;
  t.minFilter = THREE.NearestFilter;
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  t.needsUpdate = true;
  return t;
}

function geometryOf(g, meshes) {
  const [a, b, c] = g.size;
  switch (g.type) {
    case 'sphere': return new THREE.SphereGeometry(a, 20, 14);
    case 'ellipsoid': return new THREE.SphereGeometry(1, 20, 14).scale(a, b, c);
    case 'capsule': return new THREE.CapsuleGeometry(a, 2 * b, 6, 16).rotateX(Math.PI / 2);
    case 'cylinder': return new THREE.CylinderGeometry(a, a, 2 * b, 20).rotateX(Math.PI / 2);
    case 'box': return new THREE.BoxGeometry(2 * a, 2 * b, 2 * c);
    case 'plane': {
      const w = a > 0 ? 2 * a : PLANE_EXTENT, h = b > 0 ? 2 * b : PLANE_EXTENT;
      return new THREE.PlaneGeometry(w, h);
    }
    case 'mesh': {
      const mesh = meshes[g.mesh];
      const geo = new THREE.BufferGeometry();
      geo.setAttribute('position', new THREE.Float32BufferAttribute(mesh.vert, 3));
      geo.setIndex(mesh.face);
      geo.computeVertexNormals();
      return geo;
    }
    default: return null;
  }
}

export class ReplayView {
  // onFirstFrame: called once the first frame is drawn.
  constructor(container, replay, onTime, onFirstFrame = null) {
    this.onFirstFrame = onFirstFrame;
    this.replay = replay;
    this.onTime = onTime;
    this.nb = replay.bodies.length;
    this.frames = replay.poses.length;
    this.times = replay.series.time;
    this.duration = this.frames > 1 ? this.times[this.frames - 1] - this.times[0] : 0;
    this.t = 0;
    this.speed = 1;
    this.playing = false;
    this.follow = true;

    const wrap = document.createElement('div');
    wrap.className = 'replay';
    container.appendChild(wrap);
    this.canvasBox = document.createElement('div');
    this.canvasBox.className = 'replay-canvas';
    wrap.appendChild(this.canvasBox);
    this.buildControls(wrap);

    const width = 720, height = 420;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.setSize(width, height);
    this.renderer.domElement.id = 'replay-canvas';
    this.canvasBox.appendChild(this.renderer.domElement);

    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xeef2f6);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(2, -3, 5);
    scene.add(sun);
    this.scene = scene;

    // One group per body (the world's geoms stay put).
    this.groups = [];
    for (let i = 0; i < this.nb; i++) {
      const grp = new THREE.Group();
      grp.name = replay.bodies[i];
      scene.add(grp);
      this.groups.push(grp);
    }
    const tex = checker();
    for (const g of replay.geoms) {
      const geo = geometryOf(g, replay.meshes);
      if (!geo) continue;
      const [r, gr, b, alpha] = g.rgba;
      // Lambert, not the physically based MeshStandardMaterial: under software WebGL
      // (SwiftShader) compiling the PBR shaders held up the page's first paint by about a second.
      const mat = new THREE.MeshLambertMaterial({ color: new THREE.Color(r, gr, b), transparent: alpha < 1, opacity: alpha, side: g.type === 'plane' ? THREE.DoubleSide : THREE.FrontSide });
      if (g.type === 'plane') {
        mat.map = tex.clone();
        mat.map.needsUpdate = true;
        const p = geo.parameters;
        mat.map.repeat.set(p.width / 0.5, p.height / 0.5);  // 0.5 m squares, to see progress
        mat.color = new THREE.Color(1, 1, 1);
      }
      const mesh = new THREE.Mesh(geo, mat);
      mesh.position.set(g.pos[0], g.pos[1], g.pos[2]);
      mesh.quaternion.set(g.quat[1], g.quat[2], g.quat[3], g.quat[0]);
      if (g.body === 0) scene.add(mesh); else this.groups[g.body - 1].add(mesh);
    }

    this.setTime(0);  // bodies in place before the camera looks at them
    const torso0 = this.bodyPosition(0, replay.torso);
    const size = Math.max(0.3, this.robotSize());
    this.camera = new THREE.PerspectiveCamera(45, width / height, 0.01, 200);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(torso0.x - 1.6 * size, torso0.y - 2.2 * size, torso0.z + 1.1 * size);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.copy(torso0);
    this.controls.update();

    this.last = null;
    const loop = (now) => {
      if (this.disposed) return;
      if (this.playing && this.last !== null) {
        let t = this.t + (now - this.last) / 1000 * this.speed;
        if (t > this.duration) t = this.duration > 0 ? t % this.duration : 0;
        this.setTime(t);
      }
      this.last = now;
      this.renderer.render(this.scene, this.camera);
      if (this.onFirstFrame) { const f = this.onFirstFrame; this.onFirstFrame = null; f(); }
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  dispose() {
    this.disposed = true;
    this.controls.dispose();
    this.renderer.dispose();
  }

  robotSize() {
    let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let b = 0; b < this.nb; b++) {
      const p = this.bodyPosition(0, b);
      [p.x, p.y, p.z].forEach((v, k) => { lo[k] = Math.min(lo[k], v); hi[k] = Math.max(hi[k], v); });
    }
    return Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  }

  bodyPosition(frame, b) {
    const p = this.replay.poses[frame];
    return new THREE.Vector3(p[7 * b], p[7 * b + 1], p[7 * b + 2]);
  }

  buildControls(wrap) {
    const bar = document.createElement('div');
    bar.className = 'controls';
    wrap.appendChild(bar);
    this.playButton = document.createElement('button');
    this.playButton.id = 'replay-play';
    this.playButton.textContent = 'Play';
    this.playButton.addEventListener('click', () => this.setPlaying(!this.playing));
    bar.appendChild(this.playButton);

    const speedLabel = document.createElement('label');
    speedLabel.textContent = 'speed ';
    this.speedSelect = document.createElement('select');
    this.speedSelect.id = 'replay-speed';
    for (const s of [0.1, 0.25, 0.5, 1, 2, 4]) {
      const o = document.createElement('option');
      o.value = String(s);
      o.textContent = `${s}x`;
      if (s === 1) o.selected = true;
      this.speedSelect.appendChild(o);
    }
    this.speedSelect.addEventListener('change', () => { this.speed = Number(this.speedSelect.value); });
    speedLabel.appendChild(this.speedSelect);
    bar.appendChild(speedLabel);

    this.scrub = document.createElement('input');
    this.scrub.type = 'range';
    this.scrub.id = 'replay-scrub';
    this.scrub.min = '0';
    this.scrub.max = String(Math.max(0, this.frames - 1));
    this.scrub.step = '1';
    this.scrub.value = '0';
    this.scrub.addEventListener('input', () => this.setTime(this.times[Number(this.scrub.value)] - this.times[0]));
    bar.appendChild(this.scrub);

    this.timeLabel = document.createElement('span');
    this.timeLabel.id = 'replay-time';
    this.timeLabel.className = 'time';
    bar.appendChild(this.timeLabel);

    const followLabel = document.createElement('label');
    const follow = document.createElement('input');
    follow.type = 'checkbox';
    follow.checked = true;
    follow.id = 'replay-follow';
    follow.addEventListener('change', () => { this.follow = follow.checked; });
    followLabel.appendChild(follow);
    followLabel.appendChild(document.createTextNode(' follow'));
    bar.appendChild(followLabel);
  }

  setPlaying(on) {
    this.playing = on;
    this.playButton.textContent = on ? 'Pause' : 'Play';
    this.last = null;
  }

  // Shows time t (s from the first frame), interpolating between recorded frames.
  setTime(t) {
    if (!this.frames) return;
    this.t = Math.min(Math.max(t, 0), this.duration);
    const abs = this.times[0] + this.t;
    let i = 0;
    let lo = 0, hi = this.frames - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (this.times[mid] <= abs) lo = mid; else hi = mid - 1; }
    i = lo;
    const j = Math.min(i + 1, this.frames - 1);
    const span = this.times[j] - this.times[i];
    const w = span > 0 ? (abs - this.times[i]) / span : 0;
    const a = this.replay.poses[i], b = this.replay.poses[j];
    const qa = new THREE.Quaternion(), qb = new THREE.Quaternion();
    const before = this.bodyAt(this.replay.torso);
    for (let k = 0; k < this.nb; k++) {
      const o = 7 * k;
      const g = this.groups[k];
      g.position.set(a[o] + w * (b[o] - a[o]), a[o + 1] + w * (b[o + 1] - a[o + 1]), a[o + 2] + w * (b[o + 2] - a[o + 2]));
      qa.set(a[o + 4], a[o + 5], a[o + 6], a[o + 3]);
      qb.set(b[o + 4], b[o + 5], b[o + 6], b[o + 3]);
      g.quaternion.slerpQuaternions(qa, qb, w);
    }
    if (this.follow && this.controls) {
      // Move the camera with the torso over the ground, keeping the user's view angle.
      const after = this.bodyAt(this.replay.torso);
      const d = new THREE.Vector3(after.x - before.x, after.y - before.y, 0);
      this.camera.position.add(d);
      this.controls.target.add(d);
      this.controls.update();
    }
    this.scrub.value = String(i);
    this.timeLabel.textContent = `${this.t.toFixed(2)} / ${this.duration.toFixed(2)} s`;
    if (this.onTime) this.onTime(abs);
  }

  bodyAt(b) { return this.groups[b].position.clone(); }
}
