// The synthesised scene in 3D: scene.glb as the server wrote it (the same bytes as the
// download), loaded with three's GLTFLoader: every player's skinned mesh and the ball, played by
// one AnimationMixer over a FIBA court on the floor (lines from courtShapes) with the hoop.
import * as THREE from 'three';
import { OrbitControls } from '/vendor/OrbitControls.js';
import { GLTFLoader } from '/vendor/loaders/GLTFLoader.js';
import { courtShapes } from '/board-court.js';

const kRimHeight = 3.05;
const kLabelAbove = 0.45;                 // metres above the head joint
const kLabelSize = [0.7, 0.35];           // metres, the sprite's width and height
const kLabelTop = 2.6;                    // metres: the highest a label goes (a jump shot's head + kLabelAbove)
const kViewMargin = 0.97;                 // labels keep inside this part of the view (NDC)

// Lines split into pieces of at most 1 m: software rasterisers (headless Chromium) drop long
// lines that cross the camera plane (the annotator's grid does the same).
function lineSegments(polylines, y, color) {
  const v = [];
  for (const line of polylines) {
    for (let i = 1; i < line.length; ++i) {
      const [x0, z0] = line[i - 1], [x1, z1] = line[i];
      const n = Math.max(1, Math.ceil(Math.hypot(x1 - x0, z1 - z0)));
      for (let k = 0; k < n; ++k) {
        const a = k / n, b = (k + 1) / n;
        v.push(x0 + (x1 - x0) * a, y, z0 + (z1 - z0) * a, x0 + (x1 - x0) * b, y, z0 + (z1 - z0) * b);
      }
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
  return new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color }));
}

function labelSprite(text, color) {
  const canvas = document.createElement('canvas');
  canvas.width = 128; canvas.height = 64;
  const ctx = canvas.getContext('2d');
  ctx.fillStyle = 'rgba(0,0,0,0.55)';
  ctx.beginPath(); ctx.roundRect(14, 8, 100, 48, 12); ctx.fill();
  ctx.fillStyle = color; ctx.font = 'bold 34px system-ui, sans-serif';
  ctx.textAlign = 'center'; ctx.textBaseline = 'middle';
  ctx.fillText(text, 64, 33);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false }));
  sprite.scale.set(kLabelSize[0], kLabelSize[1], 1);
  sprite.renderOrder = 10;
  return sprite;
}

export class View3D {
  constructor(el, court, rim = [0, 0]) {
    this.el = el;
    this.time = 0; this.duration = 0; this.speed = 1; this.playing = false;
    this.cameraMode = 'broadcast';
    this.players = [];  // {id, team, mesh, root, head, label}
    this.ball = null;
    this.onTime = () => {};
    this.frameWaiters = [];
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x1b1d22);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.1, 200);
    try {
      this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
      this.renderer.setPixelRatio(window.devicePixelRatio);
      el.appendChild(this.renderer.domElement);
    } catch (err) {
      this.renderer = null;
      el.insertAdjacentHTML('beforeend', `<p class="no-webgl">No WebGL in this browser (${err.message}): the 3D view is off.</p>`);
    }
    this.controls = new OrbitControls(this.camera, this.renderer ? this.renderer.domElement : el);
    this.controls.addEventListener('start', () => { if (this.cameraMode === 'follow') this.cameraMode = 'free'; });
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x444444, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(6, 12, 8);
    this.scene.add(sun);
    this.buildCourt(court, rim);
    this.setCamera('broadcast');
    new ResizeObserver(() => this.resize()).observe(el);
    this.resize();
    this.last = performance.now();
    this.dirty = true;  // draw only when something changed: a software rasteriser pays per frame
    this.controls.addEventListener('change', () => { this.dirty = true; });
    const loop = (now) => { this.tick(now); requestAnimationFrame(loop); };
    requestAnimationFrame(loop);
  }

  buildCourt(court, rim) {
    const s = courtShapes(court, rim);
    const b = s.bounds;
    this.bounds = b;
    this.rim = rim;
    const floor = new THREE.Mesh(new THREE.PlaneGeometry(b.x1 - b.x0 + 2, b.z1 - b.z0 + 2),
      new THREE.MeshStandardMaterial({ color: 0xc9a06a, roughness: 0.8 }));
    floor.rotation.x = -Math.PI / 2;
    floor.position.set((b.x0 + b.x1) / 2, 0, (b.z0 + b.z1) / 2);
    this.scene.add(floor);
    const paint = new THREE.Mesh(new THREE.PlaneGeometry(s.key[2] - s.key[0], s.key[3] - s.key[1]),
      new THREE.MeshStandardMaterial({ color: 0xa8743f, roughness: 0.8 }));
    paint.rotation.x = -Math.PI / 2;
    paint.position.set((s.key[0] + s.key[2]) / 2, 0.002, (s.key[1] + s.key[3]) / 2);
    this.scene.add(paint);
    this.scene.add(lineSegments(s.lines, 0.006, 0xffffff));
    // The hoop: rim, backboard, pole.
    const ring = new THREE.Mesh(new THREE.TorusGeometry(court.rim_radius, 0.012, 8, 32),
      new THREE.MeshStandardMaterial({ color: 0xe6550d }));
    ring.rotation.x = Math.PI / 2;
    ring.position.set(rim[0], kRimHeight, rim[1]);
    this.scene.add(ring);
    const boardZ = s.backboard[0][1];
    const backboard = new THREE.Mesh(new THREE.BoxGeometry(court.backboard_half_width * 2, 1.05, 0.03),
      new THREE.MeshStandardMaterial({ color: 0xffffff, transparent: true, opacity: 0.55 }));
    backboard.position.set(rim[0], kRimHeight + 0.35, boardZ);
    this.scene.add(backboard);
    const pole = new THREE.Mesh(new THREE.CylinderGeometry(0.06, 0.06, kRimHeight + 0.6, 12),
      new THREE.MeshStandardMaterial({ color: 0x555555 }));
    pole.position.set(rim[0], (kRimHeight + 0.6) / 2, b.z0 - 0.4);
    this.scene.add(pole);
  }

  resize() {
    const w = this.el.clientWidth, h = this.el.clientHeight;
    if (!w || !h) return;
    this.dirty = true;
    if (this.renderer) this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  // The part of the court the play uses (court points [x, z]): the cameras frame it.
  setFocus(points) {
    const pts = points.length ? points : [[this.bounds.x0, this.bounds.z0], [this.bounds.x1, this.bounds.z1]];
    let x0 = Infinity, x1 = -Infinity, z0 = Infinity, z1 = -Infinity;
    for (const [x, z] of pts) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); z0 = Math.min(z0, z); z1 = Math.max(z1, z); }
    this.focus = { x: (x0 + x1) / 2, z: (z0 + z1) / 2, r: Math.max(3, Math.hypot(x1 - x0, z1 - z0) / 2 + 0.5) };
    if (this.cameraMode !== 'free' && this.cameraMode !== 'follow') this.setCamera(this.cameraMode);
  }

  setCamera(mode) {
    this.cameraMode = mode;
    const f = this.focus || { x: 0, z: 4.5, r: 7 };
    // The focus circle fits the narrower of the two fields of view; seen at a slant, the ground
    // looks shorter, so the broadcast view comes closer than a sphere fit.
    const halfV = THREE.MathUtils.degToRad(this.camera.fov) / 2;
    const halfH = Math.atan(Math.tan(halfV) * this.camera.aspect);
    const distance = f.r / Math.sin(Math.min(halfV, halfH));
    if (mode === 'broadcast') {  // from the sideline, raised ~28°, as on television
      const dir = new THREE.Vector3(1, 0.55, 0.12).normalize();
      this.controls.target.set(f.x, 0.9, f.z);
      this.camera.position.copy(this.controls.target).addScaledVector(dir, distance * 0.78);
    } else if (mode === 'top') {
      // High enough that a label over a player at the edge of the play (kLabelTop up, closer to
      // the camera, so further out in the picture) still fits; placeLabels keeps any other in.
      const reach = f.r + kLabelSize[0] / 2;
      const height = reach / Math.tan(Math.min(halfV, halfH)) + kLabelTop;
      this.controls.target.set(f.x, 0, f.z);
      this.camera.position.set(f.x, height, f.z + 0.01);
    } else if (mode === 'follow') {
      this.followAt = null;
    }
    this.controls.update();
    this.dirty = true;
  }

  clear() {
    if (this.root) this.scene.remove(this.root);
    for (const p of this.players) if (p.label) this.scene.remove(p.label);
    this.root = null; this.players = []; this.ball = null; this.mixer = null;
  }

  // Loads scene.glb bytes; resolves once the first frame of the new scene has been drawn.
  load(buffer) {
    return new Promise((resolve, reject) => {
      new GLTFLoader().parse(buffer, '', (gltf) => {
        this.clear();
        this.root = gltf.scene;
        this.scene.add(this.root);
        this.root.traverse((o) => { o.frustumCulled = false; });
        for (const child of this.root.children) {
          const extras = child.userData || {};
          if (!extras.player) continue;
          const team = extras.team === 'defense' ? 'defense' : 'offense';
          // GLTFLoader names objects as three sanitises them ("A1:body" becomes "A1body").
          const named = (n) => this.root.getObjectByName(THREE.PropertyBinding.sanitizeNodeName(n));
          const mesh = named(`${extras.player}:body`);
          // scene.glb carries each player's kit (materials "<player>:jersey" and ":shorts") and
          // its colour in the extras (synth/player_colours.h): the board shows them as they are.
          const colour = typeof extras.colour === 'string' ? extras.colour : '#888888';
          const head = named(`${extras.player}:Head`) || child.children[0] || child;
          const label = labelSprite(extras.player, colour);
          this.scene.add(label);
          const skinned = [];
          if (mesh) mesh.traverse((o) => { if (o.isSkinnedMesh) skinned.push(o); });
          this.players.push({ id: extras.player, team, extras, mesh, skinned, root: child, head, label });
        }
        this.ball = this.root.getObjectByName('ball') || null;
        if (this.ball) this.ball.traverse((o) => { if (o.isMesh) o.material = new THREE.MeshStandardMaterial({ color: 0xf07f1a, roughness: 0.5 }); });
        this.mixer = new THREE.AnimationMixer(this.root);
        const clip = gltf.animations[0];
        this.duration = clip ? clip.duration : 0;
        if (clip) this.mixer.clipAction(clip).play();
        this.time = Math.min(this.time, this.duration);
        if (this.time >= this.duration - 1e-3) this.time = 0;
        this.apply();
        this.frameWaiters.push(resolve);
      }, (err) => reject(err instanceof Error ? err : new Error(String(err && err.message || err))));
    });
  }

  apply() {
    this.dirty = true;
    // The action loops (LoopRepeat), and setTime(duration) wraps to the first frame: the end of
    // the scene is shown a hair before it (a clamped LoopOnce action ignores later setTime calls).
    if (this.mixer) this.mixer.setTime(Math.min(this.time, Math.max(0, this.duration - 1e-4)));
    this.root && this.root.updateMatrixWorld(true);
    this.onTime(this.time, this.duration);
  }

  // Each label over its player's head, pulled back inside the view when it would be cut at an
  // edge (a player near the border of a top-down view). A player out of the picture keeps its
  // label out of it too (a close camera would otherwise stack them on the border).
  placeLabels() {
    const cam = this.camera;
    cam.updateMatrixWorld();
    const right = new THREE.Vector3().setFromMatrixColumn(cam.matrixWorld, 0);
    const up = new THREE.Vector3().setFromMatrixColumn(cam.matrixWorld, 1);
    const v = new THREE.Vector3(), c = new THREE.Vector3(), e = new THREE.Vector3();
    for (const p of this.players) {
      p.head.getWorldPosition(v);
      v.y += kLabelAbove;
      c.copy(v).project(cam);
      const head = new THREE.Vector3(v.x, v.y - kLabelAbove, v.z).project(cam);
      if (c.z < -1 || c.z > 1 || Math.abs(head.x) > 1 || Math.abs(head.y) > 1) {  // out of view
        p.label.position.copy(v);
        continue;
      }
      // Half the sprite's extent on screen, in NDC.
      e.copy(v).addScaledVector(right, kLabelSize[0] / 2).addScaledVector(up, kLabelSize[1] / 2).project(cam);
      const hx = Math.abs(e.x - c.x), hy = Math.abs(e.y - c.y);
      const x = Math.max(-kViewMargin + hx, Math.min(kViewMargin - hx, c.x));
      const y = Math.max(-kViewMargin + hy, Math.min(kViewMargin - hy, c.y));
      if (x !== c.x || y !== c.y) v.set(x, y, c.z).unproject(cam);
      p.label.position.copy(v);
    }
  }

  // For tests: every label's box on screen in NDC, [{id, x0, y0, x1, y1, head: [x, y]}] (the view
  // is [-1, 1]²; head: where the player's head is in it).
  labelBoxes() {
    this.placeLabels();
    const cam = this.camera;
    const right = new THREE.Vector3().setFromMatrixColumn(cam.matrixWorld, 0);
    const up = new THREE.Vector3().setFromMatrixColumn(cam.matrixWorld, 1);
    return this.players.map((p) => {
      const c = p.label.position.clone().project(cam);
      const e = p.label.position.clone().addScaledVector(right, kLabelSize[0] / 2).addScaledVector(up, kLabelSize[1] / 2).project(cam);
      const hx = Math.abs(e.x - c.x), hy = Math.abs(e.y - c.y);
      const h = p.head.getWorldPosition(new THREE.Vector3()).project(cam);
      return { id: p.id, x0: c.x - hx, y0: c.y - hy, x1: c.x + hx, y1: c.y + hy, head: [h.x, h.y] };
    });
  }

  play() { if (this.duration > 0) { if (this.time >= this.duration - 1e-3) this.time = 0; this.playing = true; } }
  pause() { this.playing = false; }
  toggle() { if (this.playing) this.pause(); else this.play(); }
  seek(t) { this.time = Math.max(0, Math.min(this.duration, t)); this.apply(); }

  tick(now) {
    const dt = Math.min(0.1, (now - this.last) / 1000);
    this.last = now;
    if (this.playing && this.duration > 0) {
      this.time += dt * this.speed;
      if (this.time >= this.duration) { this.time = this.duration; this.playing = false; }
      this.apply();
    }
    if (this.cameraMode === 'follow' && this.ball) {
      const b = new THREE.Vector3();
      this.ball.getWorldPosition(b);
      b.y = Math.max(0.8, Math.min(b.y, 2.5));
      this.followAt = this.followAt ? this.followAt.lerp(b, 0.12) : b.clone();
      this.controls.target.copy(this.followAt);
      this.camera.position.set(this.followAt.x + 6.5, this.followAt.y + 4.2, this.followAt.z + 6.5);
    }
    this.controls.update();
    if (!this.dirty && this.cameraMode !== 'follow') return;
    this.dirty = false;
    this.placeLabels();
    if (this.renderer) this.renderer.render(this.scene, this.camera);
    const waiters = this.frameWaiters;
    this.frameWaiters = [];
    for (const w of waiters) w(performance.now());
  }

  // For tests: every player's joint world positions at each time, [time][player] → Float32Array.
  samplePlayers(times) {
    const saved = this.time;
    const out = [];
    const v = new THREE.Vector3();
    for (const t of times) {
      this.time = t;
      this.apply();
      out.push(this.players.map((p) => {
        const bones = p.skinned.length ? p.skinned[0].skeleton.bones : [];
        const a = new Float32Array(bones.length * 3);
        bones.forEach((b, i) => { b.getWorldPosition(v); a[i * 3] = v.x; a[i * 3 + 1] = v.y; a[i * 3 + 2] = v.z; });
        return Array.from(a);
      }));
    }
    this.time = saved;
    this.apply();
    return out;
  }
}
