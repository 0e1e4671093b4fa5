// The arm view's parts, shared by every view of a page: the Jaco's geometry and kinematics (to
// pose it before any plan), cached capsule geometry, the lights and materials every scene is
// made of, and the page's one WebGL renderer with its warm-up (arm_view.js says why one).

import * as THREE from 'three';

// Link capsule radii (docs/arm.md "Capsules"): segment k joins frame k's origin to frame k+1's
// (k = 1..7; the last is the hand, frame 7 → end effector).
export const LINK_RADII = [0.06, 0.06, 0.05, 0.05, 0.04, 0.04, 0.05];
export const BASE_HEIGHT = 0.15675;
export const BASE_RADIUS = 0.075;

// Jaco j2s7s300 joint origins (docs/arm.md "Kinematics"): xyz (m), rpy (rad); the last row is
// the fixed end-effector origin. Used only to pose the arm at the scene's start before any plan.
const JOINT_ORIGINS = [
  [[0, 0, 0.15675], [0, Math.PI, 0]],
  [[0, 0.0016, -0.11875], [-Math.PI / 2, 0, Math.PI]],
  [[0, -0.205, 0], [-Math.PI / 2, 0, 0]],
  [[0, 0, -0.205], [Math.PI / 2, 0, Math.PI]],
  [[0, 0.2073, -0.0114], [-Math.PI / 2, 0, Math.PI]],
  [[0, 0, -0.10375], [Math.PI / 2, 0, Math.PI]],
  [[0, 0.10375, 0], [-Math.PI / 2, 0, Math.PI]],
  [[0, 0, -0.16], [Math.PI, 0, Math.PI / 2]],
];

/**
 * The 9 frame origins (base, links 1–7, end effector) of joint angles `q` (7, rad) in the base
 * frame, as THREE.Vector3: frame i = frame i−1 · origin_i · Rz(q_i), R = Rz(yaw)·Ry(pitch)·Rx(roll).
 */
export function frameOrigins(q) {
  const out = [new THREE.Vector3()];
  const m = new THREE.Matrix4();
  const step = new THREE.Matrix4();
  const rot = new THREE.Matrix4();
  JOINT_ORIGINS.forEach(([xyz, rpy], i) => {
    const [roll, pitch, yaw] = rpy;
    step.makeTranslation(xyz[0], xyz[1], xyz[2]);
    step.multiply(rot.makeRotationZ(yaw));
    step.multiply(rot.makeRotationY(pitch));
    step.multiply(rot.makeRotationX(roll));
    if (i < 7) step.multiply(rot.makeRotationZ(q[i]));
    m.multiply(step);
    out.push(new THREE.Vector3().setFromMatrixPosition(m));
  });
  return out;
}

export const vec = (a) => new THREE.Vector3(a[0], a[1], a[2]);


// Cylinders (height 1 along +y) and spheres per radius, cached: a capsule is a cylinder scaled
// to its length plus a sphere at each end, so its caps stay round at any length.
export function geometryCache() {
  const cylinders = new Map();
  const spheres = new Map();
  return {
    cylinder(r) {
      if (!cylinders.has(r)) cylinders.set(r, new THREE.CylinderGeometry(r, r, 1, 20, 1, true));
      return cylinders.get(r);
    },
    sphere(r, segments = 20, rings = 14) {
      const key = `${r}/${segments}/${rings}`;
      if (!spheres.has(key)) spheres.set(key, new THREE.SphereGeometry(r, segments, rings));
      return spheres.get(key);
    },
    dispose() {
      for (const g of [...cylinders.values(), ...spheres.values()]) g.dispose();
    },
  };
}

// A capsule of radius r (material mat) as a group: cylinder, sphere at a, sphere at b.
export function makeCapsule(geometries, r, mat) {
  const group = new THREE.Group();
  group.add(new THREE.Mesh(geometries.cylinder(r), mat), new THREE.Mesh(geometries.sphere(r), mat),
    new THREE.Mesh(geometries.sphere(r), mat));
  return group;
}

// Places a capsule group between the points a and b.
const Y = new THREE.Vector3(0, 1, 0);
const scratch = new THREE.Vector3();
export function placeCapsule(group, a, b) {
  const [cyl, sa, sb] = group.children;
  scratch.subVectors(b, a);
  const length = scratch.length();
  cyl.visible = length > 1e-9;
  cyl.position.copy(a).addScaledVector(scratch, 0.5);
  if (cyl.visible) cyl.quaternion.setFromUnitVectors(Y, scratch.divideScalar(length));
  cyl.scale.set(1, Math.max(length, 1e-9), 1);
  sa.position.copy(a);
  sb.position.copy(b);
}

// What every view's scene is made of (also the warm-up's, below: a shader program is compiled per
// kind of material and light set, so both must build them alike).
export function addLights(scene) {
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(-1.5, -2, 3);
  scene.add(sun);
}
export const surfaceMaterial = (colour, opacity = 1) => new THREE.MeshStandardMaterial({
  color: colour, roughness: 0.7, metalness: 0.05, transparent: opacity < 1, opacity, depthWrite: opacity >= 1,
});
export const pathMaterial = (style) => (style.dash
  ? new THREE.LineDashedMaterial({ color: style.colour, dashSize: 0.03, gapSize: 0.02 })
  : new THREE.LineBasicMaterial({ color: style.colour }));
export const floorGrid = () => new THREE.GridHelper(4, 40, 0x9aa1ad, 0xd3d7de);

// The page's one renderer, made on first use and kept for the page's life (a new session's
// views reuse its compiled programs). Its canvas is never in the document: an OffscreenCanvas
// whose frames are handed to a view's canvas as an ImageBitmap (no copy through the CPU), or,
// where there is no OffscreenCanvas, a detached canvas copied with drawImage.
let sharedRenderer = null;
export function pageRenderer() {
  if (!sharedRenderer) {
    const canvas = typeof OffscreenCanvas === 'function' ? new OffscreenCanvas(1, 1) : undefined;
    sharedRenderer = new THREE.WebGLRenderer({ antialias: true, canvas });
    sharedRenderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    sharedRenderer.setClearColor(0xf4f5f7, 1);
  }
  return sharedRenderer;
}

/**
 * Makes the page's renderer and compiles the shader program of every kind of material a view
 * draws (opaque and translucent surfaces, solid and dashed paths, the floor grid) under the
 * views' lights, and renders once so the work is done now (the page calls it when idle,
 * before any view exists). Resolves when done.
 */
export async function warmUp() {
  if (warmUpKept) return;
  const renderer = pageRenderer();
  const scene = new THREE.Scene();
  addLights(scene);
  const sphere = new THREE.SphereGeometry(0.1, 8, 6);
  const line = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3(0, 0, 1)]);
  const grid = floorGrid();
  const materials = [surfaceMaterial(0x888888), surfaceMaterial(0x888888, 0.5),
    pathMaterial({ colour: 0x888888, dash: false }), pathMaterial({ colour: 0x888888, dash: true })];
  scene.add(new THREE.Mesh(sphere, materials[0]), new THREE.Mesh(sphere, materials[1]),
    new THREE.Line(line, materials[2]), new THREE.Line(line, materials[3]).computeLineDistances(), grid);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.02, 50);
  camera.position.set(0, -2, 1);
  camera.lookAt(0, 0, 0);
  if (renderer.compileAsync) await renderer.compileAsync(scene, camera);
  renderer.setSize(1, 1, false);
  renderer.render(scene, camera);
  if (typeof renderer.domElement.transferToImageBitmap === 'function') renderer.domElement.transferToImageBitmap().close();
  // The materials are kept: three.js frees a program once no material uses it.
  warmUpKept = { scene, materials };
}
let warmUpKept = null;
