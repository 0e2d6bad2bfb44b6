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
// The link frames' rotations: quaternions as i16 of 32767 times each component (drawn only).
function unpackSnorm16(base64) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  const view = new DataView(bytes.buffer);
  const values = new Float64Array(bytes.length / 2);
  for (let k = 0; k < values.length; k++) values[k] = view.getInt16(2 * k, true) / 32767;
  return values;
}
const links = data.links ? unpackSnorm16(data.links) : new Float64Array(0);
const slots = data.links ? links.length / (4 * count) : 0;
function unpackIndices(base64) {
  const bytes = Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
  const view = new DataView(bytes.buffer);
  const values = new Uint32Array(bytes.length / 4);
  for (let k = 0; k < values.length; k++) values[k] = view.getUint32(4 * k, true);
  return values;
}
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

// The collision check's bodies (crates/report/src/bodies.rs): each a group of its shapes in
// its frame, placed per frame as its link, tool or fixed frame; drawn red at the frames where
// the check, measuring exactly at that instant, finds it in contact.
const CONTACT = 0xff1a1a;
const BODY_COLOURS = { link: 0xaab4be, tool: 0x8f9aa6, object: 0xd8b070, obstacle: 0x6f7c88, floor: 0xc3c9cf };
const BODY_OPACITY = { link: 0.45, tool: 0.6, object: 0.85, obstacle: 0.8, floor: 0.3 };
const yAxis = new THREE.Vector3(0, 1, 0);
const edgeMaterial = new THREE.LineBasicMaterial({ color: 0x3a4048 });
// One shape of a body as a mesh in an object at the shape's pose in the body's frame; the mesh
// carries the shape's own turn (three's cylinders and capsules run along y). The floor (null
// here) is drawn once the scene's extent is known.
function partMesh(part, material) {
  let geometry;
  const turn = new THREE.Object3D();
  switch (part.shape) {
    case 'box':
      geometry = new THREE.BoxGeometry(...part.size);
      break;
    case 'sphere':
      geometry = new THREE.SphereGeometry(part.radius, 24, 16);
      break;
    case 'cylinder':
      geometry = new THREE.CylinderGeometry(part.radius, part.radius, part.length, 24);
      turn.rotation.x = Math.PI / 2; // y to z
      break;
    case 'capsule': {
      const a = new THREE.Vector3(...part.a);
      const b = new THREE.Vector3(...part.b);
      const length = a.distanceTo(b);
      geometry = new THREE.CapsuleGeometry(part.radius, length, 6, 16);
      turn.position.copy(a).add(b).multiplyScalar(0.5);
      if (length > 1e-12) turn.quaternion.setFromUnitVectors(yAxis, b.clone().sub(a).divideScalar(length));
      break;
    }
    case 'hull': {
      const indexed = new THREE.BufferGeometry();
      indexed.setAttribute('position', new THREE.BufferAttribute(new Float32Array(unpack(part.vertices, 4)), 3));
      indexed.setIndex(new THREE.BufferAttribute(unpackIndices(part.triangles), 1));
      geometry = indexed.toNonIndexed(); // a normal per face: flat faces, as a hull has
      geometry.computeVertexNormals();
      break;
    }
    default:
      return null;
  }
  const mesh = new THREE.Mesh(geometry, material);
  mesh.position.copy(turn.position);
  mesh.quaternion.copy(turn.quaternion);
  if (part.shape === 'box' || part.shape === 'hull') {
    mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry), edgeMaterial));
  }
  const placed = new THREE.Object3D();
  placed.add(mesh);
  placed.position.set(part.pose[0], part.pose[1], part.pose[2]);
  placed.quaternion.set(part.pose[3], part.pose[4], part.pose[5], part.pose[6]);
  return placed;
}
const bodies = data.bodies.map((body) => {
  const material = new THREE.MeshStandardMaterial({
    color: BODY_COLOURS[body.role], roughness: 0.7, transparent: true,
    opacity: BODY_OPACITY[body.role], depthWrite: body.role !== 'link' && body.role !== 'floor',
    side: body.role === 'floor' ? THREE.DoubleSide : THREE.FrontSide,
  });
  const group = new THREE.Group();
  group.name = body.name;
  for (const part of body.parts) {
    const mesh = partMesh(part, material);
    if (mesh) group.add(mesh);
  }
  if (body.attach.kind === 'fixed') {
    const p = body.attach.pose;
    group.position.set(p[0], p[1], p[2]);
    group.quaternion.set(p[3], p[4], p[5], p[6]);
  }
  scene.add(group);
  return { body, group, material, red: false };
});
const objectBody = bodies.some((b) => b.body.role === 'object');
// Per frame, the bodies in contact (from each pair's frame ranges).
const contactAt = Array.from({ length: count }, () => new Set());
const pairsAt = Array.from({ length: count }, () => []);
for (const contact of data.contacts) {
  for (const [first, last] of contact.frames) {
    for (let k = first; k <= last; k++) {
      contactAt[k].add(contact.a).add(contact.b);
      pairsAt[k].push(contact);
    }
  }
}

// The scene's extent over the whole plan and the fixed bodies: camera, grid and joint sizes
// follow it.
const box = new THREE.Box3();
const point = new THREE.Vector3();
for (let k = 0; k < points.length; k += 3) {
  box.expandByPoint(point.set(points[k], points[k + 1], points[k + 2]));
}
for (const b of bodies) {
  if (b.body.attach.kind === 'fixed' && b.group.children.length) box.expandByObject(b.group);
}
const centre = box.getCenter(new THREE.Vector3());
const size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.1);
// The floor: a square under the scene at the floor's height.
for (const b of bodies) {
  for (const part of b.body.parts) {
    if (part.shape !== 'floor') continue;
    const plane = new THREE.Mesh(new THREE.PlaneGeometry(1.5 * size, 1.5 * size), b.material);
    plane.position.set(centre.x, centre.y, part.pose[2]);
    b.group.add(plane);
  }
}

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
if (objectBody) {
  // The check's object body is drawn, riding on the master's tool as the check places it.
} else if (data.object_size) {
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
} else if (!objectBody) {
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
  } else if (outline) {
    const corners = arms.map((_, i) => {
      const t = (index * arms.length + i) * 7;
      return new THREE.Vector3(tools[t], tools[t + 1], tools[t + 2]);
    });
    outline.geometry.setFromPoints(corners);
  }
  bodies.forEach((b, n) => {
    const attach = b.body.attach;
    if (attach.kind === 'link') {
      const p = index * stride + starts[attach.arm] + 3 * (1 + attach.joint);
      const r = 4 * (index * slots + attach.slot);
      b.group.position.set(points[p], points[p + 1], points[p + 2]);
      b.group.quaternion.set(links[r], links[r + 1], links[r + 2], links[r + 3]).normalize();
    } else if (attach.kind === 'tool') {
      const t = (index * arms.length + attach.arm) * 7;
      b.group.position.set(tools[t], tools[t + 1], tools[t + 2]);
      b.group.quaternion.set(tools[t + 3], tools[t + 4], tools[t + 5], tools[t + 6]);
    }
    b.red = contactAt[index].has(n);
    b.material.color.setHex(b.red ? CONTACT : BODY_COLOURS[b.body.role]);
    b.material.emissive.setHex(b.red ? 0x600000 : 0x000000);
    b.material.opacity = b.red ? 0.9 : BODY_OPACITY[b.body.role];
  });
  const touching = pairsAt[index].map((c) => `${data.bodies[c.a].name} / ${data.bodies[c.b].name}`);
  readout.textContent =
    `t = ${times[index].toFixed(3)} s   eps_p = ${epsP[index].toExponential(3)} mm   ` +
    `eps_o = ${epsO[index].toExponential(3)} deg` +
    (degraded.has(index) ? '   near a singularity: damped, slowed' : '') +
    (touching.length ? `   in contact: ${touching.join(', ')}` : '');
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
// describe(name): a body's meshes, vertices and whether it is drawn red at the frame shown.
window.coopViewer = {
  ready: true,
  frames: count,
  times: Array.from(times),
  describe(name) {
    const b = bodies.find((x) => x.body.name === name);
    if (!b) return null;
    let meshes = 0;
    let vertices = 0;
    b.group.traverse((o) => {
      if (o.isMesh) {
        meshes++;
        vertices += o.geometry.attributes.position.count;
      }
    });
    return {
      inScene: b.group.parent === scene, meshes, vertices, red: b.red,
      colour: b.material.color.getHex(), contactColour: CONTACT,
    };
  },
};
