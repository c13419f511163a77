// The 3-D replay: the model's geoms (from MuJoCo, in body frames) moved by the recorded body
// poses, with play/pause, speed, a scrub bar, a camera that follows the torso, a sky, the
// robot's shadow on a checker floor and an overlay of the run, time, speed and state.
// It must stay cheap: in CI it renders through software WebGL (SwiftShader).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const PLANE_EXTENT = 40;  // m, for MuJoCo's infinite planes (size 0) and the floor added if none
const SQUARE = 0.5;  // m, the side of a floor square
const SKY_ZENITH = new THREE.Color(0x4f8fd6);
const SKY_HORIZON = new THREE.Color(0xd3e4f4);
const SUN_DIR = new THREE.Vector3(2, -3, 5).normalize();

// 2 x 2 texels: one repeat is 2 x 2 squares. Mipmapped, so far squares blend to grey instead of
// shimmering; magnified (near) they stay sharp. (Nearest within a level: trilinear filtering
// made SwiftShader's frame about a quarter slower.)
function checker() {
  const a = [222, 228, 235, 255], b = [160, 172, 188, 255];
  const t = new THREE.DataTexture(new Uint8Array([...a, ...b, ...b, ...a]), 2, 2);
  t.colorSpace = THREE.SRGBColorSpace;
  t.magFilter = THREE.NearestFilter;
  t.minFilter = THREE.NearestMipmapLinearFilter;
  t.generateMipmaps = true;
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  t.needsUpdate = true;
  return t;
}

// The sky: a dome around the camera, coloured per vertex by the height of the direction. Only the
// upper half (below the horizon the clear colour, the horizon's, shows past the fogged floor),
// drawn last of the opaque things and on the far plane, so that SwiftShader fills only the pixels
// of the sky that nothing covers: a full-screen sky cost it about a quarter of the frame.
function sky() {
  const mat = new THREE.ShaderMaterial({
    uniforms: { zenith: { value: SKY_ZENITH }, horizon: { value: SKY_HORIZON } },
    vertexShader: `uniform vec3 zenith; uniform vec3 horizon; varying vec3 vColour;
      void main() {
        vColour = mix(horizon, zenith, pow(max(normalize(position).z, 0.0), 0.6));
        gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
        gl_Position.z = gl_Position.w;
      }`,
    fragmentShader: `varying vec3 vColour;
      void main() {
        gl_FragColor = vec4(vColour, 1.0);
        #include <colorspace_fragment>
      }`,
    side: THREE.BackSide,
    depthWrite: false,
  });
  const dome = new THREE.SphereGeometry(100, 24, 16, 0, 2 * Math.PI, 0, Math.PI / 2).rotateX(Math.PI / 2);
  const m = new THREE.Mesh(dome, mat);
  m.renderOrder = 1e6;
  m.frustumCulled = false;
  return m;
}

function floorMaterial(tex, width, height) {
  const map = tex.clone();
  map.needsUpdate = true;
  map.repeat.set(width / (2 * SQUARE), height / (2 * SQUARE));
  return new THREE.MeshLambertMaterial({ map, side: THREE.DoubleSide });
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
  // onTime(t): the replay's time changed. onFirstFrame: called once the first frame is drawn.
  // options.label: a name for the run, shown in the overlay.
  constructor(container, replay, onTime, onFirstFrame = null, options = {}) {
    this.onFirstFrame = onFirstFrame;
    this.options = options || {};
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
    this.frame = 0;
    window.evogaitReplay = this;  // for tests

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
    this.renderer.shadowMap.enabled = true;
    // PCFSoftShadowMap is gone from three r187 (it warns and falls back): its PCF is the soft one.
    this.renderer.shadowMap.type = THREE.PCFShadowMap;
    this.renderer.shadowMap.autoUpdate = false;  // redrawn when the bodies move (setTime)
    this.renderer.shadowMap.needsUpdate = true;
    this.canvasBox.appendChild(this.renderer.domElement);
    this.buildOverlay();

    const scene = new THREE.Scene();
    scene.background = SKY_HORIZON.clone();
    this.sky = sky();
    scene.add(this.sky);
    scene.add(new THREE.HemisphereLight(0xf2f6ff, 0x6b7480, 1.25));
    // The sun and its small shadow camera follow the torso (updateSun), so the shadow stays
    // sharp from a 1024 map wherever the robot walks.
    const sun = new THREE.DirectionalLight(0xfffaf0, 2.1);
    sun.castShadow = true;
    sun.shadow.mapSize.set(1024, 1024);
    sun.shadow.bias = -0.0005;
    sun.shadow.normalBias = 0.01;
    sun.shadow.radius = 2;
    scene.add(sun);
    scene.add(sun.target);
    this.sun = sun;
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
    let planes = 0;
    for (const g of replay.geoms) {
      const geo = geometryOf(g, replay.meshes);
      if (!geo) continue;
      const [r, gr, b, alpha] = g.rgba;
      let mat;
      if (g.type === 'plane') {
        mat = floorMaterial(tex, geo.parameters.width, geo.parameters.height);
        planes++;
      } else {
        // Lambert, not the physically based MeshStandardMaterial: under software WebGL
        // (SwiftShader) compiling the PBR shaders held up the page's first paint by about a second.
        mat = new THREE.MeshLambertMaterial({ color: new THREE.Color(r, gr, b), transparent: alpha < 1, opacity: alpha });
      }
      const mesh = new THREE.Mesh(geo, mat);
      mesh.position.set(g.pos[0], g.pos[1], g.pos[2]);
      mesh.quaternion.set(g.quat[1], g.quat[2], g.quat[3], g.quat[0]);
      // The floor takes shadows; the rest casts them (the robot does not shade itself: cheaper,
      // and no shadow acne on its thin parts).
      if (g.type === 'plane') mesh.receiveShadow = true; else mesh.castShadow = alpha > 0.3;
      if (g.body === 0) scene.add(mesh); else this.groups[g.body - 1].add(mesh);
    }
    if (!planes) {  // the model relies on a floor of its own: give it one at z = 0
      const floor = new THREE.Mesh(new THREE.PlaneGeometry(PLANE_EXTENT, PLANE_EXTENT),
                                   floorMaterial(tex, PLANE_EXTENT, PLANE_EXTENT));
      floor.name = 'floor';
      floor.receiveShadow = true;
      scene.add(floor);
    }

    this.setTime(0);  // bodies in place before the camera looks at them
    const torso0 = this.bodyPosition(0, replay.torso);
    const size = Math.max(0.3, this.robotSize());
    this.camera = new THREE.PerspectiveCamera(45, width / height, 0.01, 200);
    this.camera.up.set(0, 0, 1);
    this.camera.position.set(torso0.x - 1.6 * size, torso0.y - 2.2 * size, torso0.z + 0.9 * size);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.copy(torso0);
    this.controls.update();
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.dirty = true;
    // Fog of the horizon's colour: the floor fades into the sky instead of ending at an edge.
    const view = this.camera.position.distanceTo(torso0);
    scene.fog = new THREE.Fog(SKY_HORIZON, view + 4, view + 18);
    const shadowCam = sun.shadow.camera;  // about 3 m around the robot
    const half = Math.max(1.5, 1.2 * size);
    shadowCam.left = shadowCam.bottom = -half;
    shadowCam.right = shadowCam.top = half;
    shadowCam.near = 0.1;
    this.sunDistance = 4 * half;
    shadowCam.far = 8 * half;
    shadowCam.updateProjectionMatrix();

    this.last = null;
    const loop = (now) => {
      if (this.disposed) return;
      if (this.playing && this.last !== null) {
        let t = this.t + (now - this.last) / 1000 * this.speed;
        if (t > this.duration) t = this.duration > 0 ? t % this.duration : 0;
        this.setTime(t);
      }
      this.last = now;
      this.updateOverlay();
      // Drawn only when something moved: a still replay costs nothing (software WebGL in CI
      // shares the machine's cores with everything else).
      if (this.dirty) {
        this.dirty = false;
        this.updateSun();
        this.sky.position.copy(this.camera.position);
        this.renderer.render(this.scene, this.camera);
      }
      if (this.onFirstFrame) { const f = this.onFirstFrame; this.onFirstFrame = null; f(); }
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  dispose() {
    this.disposed = true;
    this.controls.dispose();
    this.scene.traverse((o) => {
      if (!o.isMesh) return;
      o.geometry.dispose();
      o.material.map?.dispose();
      o.material.dispose();
    });
    this.sun.shadow.dispose();
    this.renderer.dispose();
    this.renderer.forceContextLoss();  // browsers keep only a few WebGL contexts alive
    if (window.evogaitReplay === this) window.evogaitReplay = null;
  }

  updateSun() {
    const p = this.groups[this.replay.torso].position;
    this.sun.target.position.set(p.x, p.y, 0);
    this.sun.position.copy(SUN_DIR).multiplyScalar(this.sunDistance).add(this.sun.target.position);
    this.sun.target.updateMatrixWorld();
  }

  buildOverlay() {
    const o = document.createElement('div');
    o.className = 'replay-overlay';
    const line = (id, cls) => {
      const e = document.createElement('div');
      if (id) e.id = id;
      e.className = cls;
      o.appendChild(e);
      return e;
    };
    if (this.options.label != null && this.options.label !== '') {
      line('replay-overlay-label', 'replay-overlay-label').textContent = String(this.options.label);
    }
    this.overlayTime = line('replay-overlay-time', 'replay-overlay-value');
    this.overlaySpeed = line('replay-overlay-speed', 'replay-overlay-value');
    const fallen = this.replay.series.fallen;
    this.overlayState = Array.isArray(fallen) && fallen.length ? line('replay-overlay-state', 'replay-overlay-value') : null;
    this.canvasBox.appendChild(o);
    this.overlay = o;
  }

  // The overlay at the frame shown; it touches the DOM only when a text changes.
  updateOverlay() {
    const set = (e, text) => { if (e && e.textContent !== text) e.textContent = text; };
    const f = this.frame, s = this.replay.series;
    set(this.overlayTime, `t = ${this.t.toFixed(2)} s`);
    const v = s.speed ? s.speed[f] : undefined;
    set(this.overlaySpeed, `v = ${Number.isFinite(v) ? v.toFixed(2) : '-'} m/s`);
    if (this.overlayState) {
      const fell = s.fallen[Math.min(f, s.fallen.length - 1)] ? 'fallen' : 'standing';
      set(this.overlayState, fell);
      this.overlayState.classList.toggle('fallen', fell === 'fallen');
    }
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
    this.frame = i;
    this.dirty = true;
    this.renderer.shadowMap.needsUpdate = true;
    this.scrub.value = String(i);
    this.timeLabel.textContent = `${this.t.toFixed(2)} / ${this.duration.toFixed(2)} s`;
    if (this.onTime) this.onTime(abs);
  }

  bodyAt(b) { return this.groups[b].position.clone(); }
}
