// The 3D animation of report.html (written by `coop report`, crates/coop/src/report_html.rs).
// The report writer computed every pose in Rust (forward kinematics of the planned joints); this
// file only draws them with three.js: no kinematics here. Frames are world-frame positions in
// metres, z up (docs/architecture.md, conventions).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const data = JSON.parse(document.getElementById('coop-data').textContent);
const frames = data.frames;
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
for (const f of frames) {
  for (const arm of f.points) {
    for (let k = 0; k < arm.length; k += 3) {
      box.expandByPoint(new THREE.Vector3(arm[k], arm[k + 1], arm[k + 2]));
    }
  }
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
  const count = frames[0].points[0].length / 3;
  const links = [];
  const spheres = [];
  for (let k = 0; k < count; k++) {
    const s = new THREE.Mesh(unitSphere, joint);
    s.scale.setScalar(k === 0 ? 2 * linkRadius : 1.3 * linkRadius);
    scene.add(s);
    spheres.push(s);
    if (k + 1 < count) {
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
  const f = frames[index];
  f.points.forEach((p, i) => {
    const arm = arms[i];
    for (let k = 0; k < arm.spheres.length; k++) {
      arm.spheres[k].position.set(p[3 * k], p[3 * k + 1], p[3 * k + 2]);
    }
    for (let k = 0; k < arm.links.length; k++) {
      from.set(p[3 * k], p[3 * k + 1], p[3 * k + 2]);
      to.set(p[3 * k + 3], p[3 * k + 4], p[3 * k + 5]);
      const link = arm.links[k];
      const length = from.distanceTo(to);
      link.visible = length > 1e-9;
      link.position.copy(from).add(to).multiplyScalar(0.5);
      link.scale.set(linkRadius, length, linkRadius);
      if (link.visible) {
        link.quaternion.setFromUnitVectors(up, to.clone().sub(from).divideScalar(length));
      }
    }
    const t = f.tools[i];
    arm.tool.position.set(t[0], t[1], t[2]);
    arm.tool.quaternion.set(t[3], t[4], t[5], t[6]);
  });
  if (object) {
    const o = f.object;
    object.position.set(o[0], o[1], o[2]);
    object.quaternion.set(o[3], o[4], o[5], o[6]);
  } else {
    outline.geometry.setFromPoints(f.tools.map((t) => new THREE.Vector3(t[0], t[1], t[2])));
  }
  readout.textContent =
    `t = ${f.t.toFixed(3)} s   eps_p = ${f.eps_p_mm.toExponential(3)} mm   ` +
    `eps_o = ${f.eps_o_deg.toExponential(3)} deg` +
    (f.degraded ? '   near a singularity: damped, slowed' : '');
}

// Playback: the plan's t_f takes max(t_f, 4 s) of wall time, looping; the slider and the
// playback share one clock in plan time.
const duration = frames[frames.length - 1].t;
const rate = duration / Math.max(duration, 4);
let playing = false;
let clock = 0;
let last = null;
function frameAt(t) {
  let lo = 0;
  let hi = frames.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frames[mid].t <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}
play.addEventListener('click', () => {
  playing = !playing;
  play.textContent = playing ? 'Pause' : 'Play';
  last = null;
});
slider.max = String(frames.length - 1);
slider.addEventListener('input', () => {
  clock = frames[Number(slider.value)].t;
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
window.coopViewer = { ready: true, frames: frames.length };
