// The 3D viewer: the skeleton as bones and joints over a ground grid, an orbit camera that can
// follow the root, foot-contact balls and a ring at keyframe events.
import * as THREE from 'three';
import { OrbitControls } from '/vendor/OrbitControls.js';
import { S, $, isContact } from './state.js';

const viewerEl = $('viewer');
// Without WebGL the timeline and the editing still work; the viewer says why it is empty.
let renderer = null;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  viewerEl.appendChild(renderer.domElement);
} catch (err) {
  viewerEl.insertAdjacentHTML('beforeend', `<p style="padding:2em">No WebGL in this browser (${err.message}): the 3D view is off.</p>`);
}
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x202329);
const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 500);
camera.position.set(3, 2, 4);
const controls = new OrbitControls(camera, renderer ? renderer.domElement : viewerEl);
S.camera = camera;
S.controls = controls;
controls.target.set(0, 1, 0);
// The ground grid as 1 m segments: software rasterisers (headless Chromium, SwiftShader) drop
// long lines that cross the camera plane, so GridHelper's 60 m lines vanish near the camera.
{
  const n = 30, v = [], c = [];
  const minor = new THREE.Color(0x4a505c), major = new THREE.Color(0x8a8f99);
  for (let i = -n; i <= n; ++i) {
    for (let j = -n; j < n; ++j) {
      v.push(i, 0, j, i, 0, j + 1, j, 0, i, j + 1, 0, i);
      const col = i === 0 ? major : minor;
      for (let k = 0; k < 4; ++k) c.push(col.r, col.g, col.b);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
  g.setAttribute('color', new THREE.Float32BufferAttribute(c, 3));
  scene.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true })));
}
scene.add(new THREE.AxesHelper(0.5));
let bones = null, joints = null;
const footMarkers = [0, 1].map(() => {
  const m = new THREE.Mesh(new THREE.SphereGeometry(0.06, 12, 8), new THREE.MeshBasicMaterial({ color: 0x33dd66 }));
  m.visible = false; scene.add(m); return m;
});
const eventMarker = new THREE.Mesh(new THREE.TorusGeometry(0.25, 0.02, 8, 32), new THREE.MeshBasicMaterial({ color: 0xffd24a }));
eventMarker.rotation.x = Math.PI / 2; eventMarker.visible = false; scene.add(eventMarker);

export function resizeViewer() {
  const w = viewerEl.clientWidth, h = viewerEl.clientHeight;
  if (renderer) renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
}

export function buildSkeleton() {
  if (bones) { scene.remove(bones); scene.remove(joints); }
  const J = S.skeleton.joints.length;
  // Bones child → parent; not above the pelvis (Bandai Namco's joint_Root stays at the origin).
  const pelvis = S.skeleton.feet ? S.skeleton.feet.pelvis : 0;
  const pairs = S.skeleton.joints.map((j, i) => [i, j.parent]).filter(([i, p]) => p >= 0 && !(i <= pelvis && p < pelvis));
  const bg = new THREE.BufferGeometry();
  bg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(pairs.length * 6), 3));
  bones = new THREE.LineSegments(bg, new THREE.LineBasicMaterial({ color: 0xe0e6f0 }));
  bones.userData.pairs = pairs;
  bones.frustumCulled = false;
  const jg = new THREE.BufferGeometry();
  jg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(J * 3), 3));
  joints = new THREE.Points(jg, new THREE.PointsMaterial({ color: 0x6fb3ff, size: 0.04 }));
  joints.frustumCulled = false;
  scene.add(bones); scene.add(joints);
}

function jointPos(frame, j) {
  const o = frame * S.stride + j * 3;
  return new THREE.Vector3(S.positions[o], S.positions[o + 1], S.positions[o + 2]);
}
const loadedFrame = (frame) => Math.min(Math.floor(frame), Math.max(S.loadedFrames - 1, 0));

// Heights of the left and right foot at a frame (metres), or null when the feet are unknown or
// the frame is not loaded yet.
export function footHeights(frame) {
  const feet = S.skeleton && S.skeleton.feet;
  if (!feet || feet.left < 0 || feet.right < 0 || frame >= S.loadedFrames) return null;
  return { left: jointPos(frame, feet.left).y, right: jointPos(frame, feet.right).y };
}

// Contact state of a foot at a frame: the last contact_/lift_ event before it.
function inContact(side, frame) {
  let state = false;
  for (const e of S.events) {
    if (e.frame > frame) break;
    if (e.kind === `contact_${side}`) state = true;
    else if (e.kind === `lift_${side}`) state = false;
  }
  return state;
}

function drawPose() {
  if (!S.positions || !bones) return;
  const f = loadedFrame(S.frame);
  const bp = bones.geometry.attributes.position.array;
  bones.userData.pairs.forEach(([a, b], i) => {
    for (let k = 0; k < 3; ++k) {
      bp[i * 6 + k] = S.positions[f * S.stride + a * 3 + k];
      bp[i * 6 + 3 + k] = S.positions[f * S.stride + b * 3 + k];
    }
  });
  bones.geometry.attributes.position.needsUpdate = true;
  joints.geometry.attributes.position.array.set(S.positions.subarray(f * S.stride, (f + 1) * S.stride));
  joints.geometry.attributes.position.needsUpdate = true;
  const feet = S.skeleton.feet;
  if (feet) {
    ['left', 'right'].forEach((side, i) => {
      footMarkers[i].visible = feet[side] >= 0 && inContact(side, f);
      if (footMarkers[i].visible) footMarkers[i].position.copy(jointPos(f, feet[side]));
    });
  }
  const near = S.events.filter((e) => !isContact(e.kind) && Math.abs(e.frame - f) <= 3);
  const root = jointPos(f, feet && feet.pelvis >= 0 ? feet.pelvis : 0);
  eventMarker.visible = near.length > 0;
  if (near.length) eventMarker.position.set(root.x, 0.02, root.z);
  $('event-flash').textContent = near.map((e) => e.kind).join(' ');
  if (S.follow) {
    const delta = root.clone().sub(controls.target);
    delta.y = 0;
    controls.target.add(delta);
    camera.position.add(delta);
  }
}

export function frameCamera() {
  const feet = S.skeleton.feet;
  const p = jointPos(0, feet && feet.pelvis >= 0 ? feet.pelvis : 0);
  controls.target.set(p.x, 1, p.z);
  camera.position.set(p.x + 3, 2, p.z + 4);
}

export function renderViewer() {
  drawPose();
  controls.update();
  if (renderer) renderer.render(scene, camera);
}
