// The 3D animation of report.html (written by `coop report`, crates/report/src/html.rs, started
// by boot.js once three.js is unpacked). The report writer computed every pose in Rust (forward
// kinematics of the planned joints); this file only draws them with three.js: no kinematics
// here. Positions are world-frame metres, z up (docs/architecture.md, conventions).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const data = JSON.parse(document.getElementById('coop-data').textContent);

// The numbers travel packed (crates/report/src/scene.rs): base64 of little-endian f64 (times,
// errors) or f32 (positions, quaternions), read through a DataView whatever the machine's order.
function unpack(base64, width) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  const view = new DataView(bytes.buffer);
  const values = new Float64Array(bytes.length / width);
  for (let k = 0; k < values.length; k++) {
    values[k] = width === 4 ? view.getFloat32(4 * k, true) : view.getFloat64(8 * k, true);
  }
  return values;
}
const count = data.frames;
const times = unpack(data.t, 8);
const epsP = unpack(data.eps_p_mm, 8);
const epsO = unpack(data.eps_o_deg, 8);
const points = unpack(data.points, 4);
const tools = unpack(data.tools, 4);
const poses = data.object ? unpack(data.object, 4) : null;
const degraded = new Set(data.degraded);
// Where each arm's points start within a frame, and how many numbers a frame has.
const starts = [];
let stride = 0;
for (const arm of data.arms) {
  starts.push(stride);
  stride += 3 * arm.points;
}

const status = document.getElementById('viewer-status');
const view = document.getElementById('viewer');
const slider = document.getElementById('time');
const play = document.getElementById('play');
const readout = document.getElementById('readout');

let renderer;
try {
  // preserveDrawingBuffer lets the browser test read the canvas back.
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (e) {
  status.textContent = 'This browser cannot draw WebGL, so the 3D view is off: ' + e.message;
  throw e;
}
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(view.clientWidth, view.clientHeight);
renderer.setClearColor(0xf4f6f8);
view.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(3, -4, 6);
scene.add(sun);

// The scene's extent over the whole plan: camera, grid and joint sizes follow it.
const box = new THREE.Box3();
const point = new THREE.Vector3();
for (let k = 0; k < points.length; k += 3) {
  box.expandByPoint(point.set(points[k], points[k + 1], points[k + 2]));
}
const centre = box.getCenter(new THREE.Vector3());
const size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.1);

const grid = new THREE.GridHelper(1.5 * size, 15, 0x9aa4ae, 0xd0d6dc);
grid.rotation.x = Math.PI / 2; // GridHelper lies in x-z; the world's floor is x-y.
grid.position.set(centre.x, centre.y, Math.min(box.min.z, 0));
scene.add(grid);
scene.add(new THREE.AxesHelper(0.15 * size));

const camera = new THREE.PerspectiveCamera(40, view.clientWidth / view.clientHeight, size / 100, size * 20);
camera.up.set(0, 0, 1);
// An oblique view from the front right, as Fig. 6, the scene filling most of the frame.
camera.position.copy(centre).add(new THREE.Vector3(0.5 * size, -0.95 * size, 0.55 * size));
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(centre);
controls.update();

// One arm: a sphere per joint origin, a cylinder per link, axes at the tool.
const linkRadius = 0.012 * size;
const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 16); // along y, height 1
const unitSphere = new THREE.SphereGeometry(1, 16, 12);
const arms = data.arms.map((arm) => {
  const material = new THREE.MeshStandardMaterial({ color: arm.colour, roughness: 0.6 });
  const joint = new THREE.MeshStandardMaterial({ color: 0x30343a, roughness: 0.5 });
  const links = [];
  const spheres = [];
  for (let k = 0; k < arm.points; k++) {
    const s = new THREE.Mesh(unitSphere, joint);
    s.scale.setScalar(k === 0 ? 2 * linkRadius : 1.3 * linkRadius);
    scene.add(s);
    spheres.push(s);
    if (k + 1 < arm.points) {
      const c = new THREE.Mesh(unitCylinder, material);
      scene.add(c);
      links.push(c);
    }
  }
  const tool = new THREE.AxesHelper(0.06 * size);
  scene.add(tool);
  return { links, spheres, tool };
});

// The object: the task's box, or without a size the polygon through the tool points.
let object = null;
let outline = null;
if (data.object_size) {
  const [a, b, c] = data.object_size;
  object = new THREE.Mesh(
    new THREE.BoxGeometry(a, b, c),
    new THREE.MeshStandardMaterial({ color: 0xd8b070, roughness: 0.8, transparent: true, opacity: 0.85 }),
  );
  object.add(new THREE.LineSegments(
    new THREE.EdgesGeometry(object.geometry),
    new THREE.LineBasicMaterial({ color: 0x5a4020 }),
  ));
  scene.add(object);
} else {
  outline = new THREE.LineLoop(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x5a4020 }));
  scene.add(outline);
}

const up = new THREE.Vector3(0, 1, 0);
const from = new THREE.Vector3();
const to = new THREE.Vector3();

function show(index) {
  arms.forEach((arm, i) => {
    const p = index * stride + starts[i];
    for (let k = 0; k < arm.spheres.length; k++) {
      arm.spheres[k].position.set(points[p + 3 * k], points[p + 3 * k + 1], points[p + 3 * k + 2]);
    }
    for (let k = 0; k < arm.links.length; k++) {
      from.set(points[p + 3 * k], points[p + 3 * k + 1], points[p + 3 * k + 2]);
      to.set(points[p + 3 * k + 3], points[p + 3 * k + 4], points[p + 3 * k + 5]);
      const link = arm.links[k];
      const length = from.distanceTo(to);
      link.visible = length > 1e-9;
      link.position.copy(from).add(to).multiplyScalar(0.5);
      link.scale.set(linkRadius, length, linkRadius);
      if (link.visible) {
        link.quaternion.setFromUnitVectors(up, to.clone().sub(from).divideScalar(length));
      }
    }
    const t = (index * arms.length + i) * 7;
    arm.tool.position.set(tools[t], tools[t + 1], tools[t + 2]);
    arm.tool.quaternion.set(tools[t + 3], tools[t + 4], tools[t + 5], tools[t + 6]);
  });
  if (object) {
    const o = index * 7;
    object.position.set(poses[o], poses[o + 1], poses[o + 2]);
    object.quaternion.set(poses[o + 3], poses[o + 4], poses[o + 5], poses[o + 6]);
  } else {
    const corners = arms.map((_, i) => {
      const t = (index * arms.length + i) * 7;
      return new THREE.Vector3(tools[t], tools[t + 1], tools[t + 2]);
    });
    outline.geometry.setFromPoints(corners);
  }
  readout.textContent =
    `t = ${times[index].toFixed(3)} s   eps_p = ${epsP[index].toExponential(3)} mm   ` +
    `eps_o = ${epsO[index].toExponential(3)} deg` +
    (degraded.has(index) ? '   near a singularity: damped, slowed' : '');
}

// Playback: the plan's t_f takes max(t_f, 4 s) of wall time, looping; the slider and the
// playback share one clock in plan time.
const duration = times[count - 1];
const rate = duration / Math.max(duration, 4);
let playing = false;
let clock = 0;
let last = null;
function frameAt(t) {
  let lo = 0;
  let hi = count - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}
play.addEventListener('click', () => {
  playing = !playing;
  play.textContent = playing ? 'Pause' : 'Play';
  last = null;
});
slider.max = String(count - 1);
slider.addEventListener('input', () => {
  clock = times[Number(slider.value)];
  show(Number(slider.value));
});
window.addEventListener('resize', () => {
  camera.aspect = view.clientWidth / view.clientHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(view.clientWidth, view.clientHeight);
});

show(0);
renderer.setAnimationLoop((now) => {
  if (playing) {
    if (last !== null && duration > 0) {
      clock = (clock + ((now - last) / 1000) * rate) % duration;
    }
    last = now;
    const index = frameAt(clock);
    if (String(index) !== slider.value) {
      slider.value = String(index);
      show(index);
    }
  }
  controls.update();
  renderer.render(scene, camera);
});
status.textContent = '';
// For the browser test (crates/cli/tests/browser): the scene is built and drawing.
window.coopViewer = { ready: true, frames: count };
