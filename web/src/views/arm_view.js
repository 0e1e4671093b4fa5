// An arm scene in 3-D (three.js, WebGL): the table (box), the vase (vertical capsule), the
// person (head sphere, torso capsule), a floor grid, and per plan the Jaco arm drawn as capsules
// between its link frames, animated along the trajectory, with the end effector's path as a line.
// Layout: an arm scene as in `ird plan` / the API (docs/arm.md "Scenes"), metres, z up, the
// robot's base at the origin. A plan's trajectory: {waypoints, end_effector: [[x,y,z]…],
// frames: [[{position, quaternion}×9]…]} (base, links 1–7, end effector, per waypoint).
// Controls under the canvas: Play/Pause, a waypoint slider (arrows, Home/End), Reset view.
// Camera: drag to rotate, wheel to zoom, right-drag (or shift-drag) to pan (OrbitControls).
// The container gets data-rendered="true" once a frame has been drawn, data-frames="N" (frames
// drawn so far) and data-shown-plans="N" (the plans of the last show() drawn so far), which
// browser tests wait on.
// Every view of the page draws with one WebGL renderer (one context, its shader programs
// compiled once) and copies each frame into its own 2-D canvas: a WebGL context per view cost
// its creation and a compile of every program each (seconds for the six views of the arm
// project in a software renderer), and a page may hold at most 16 contexts. A view that is
// hidden (zero size, e.g. the other design mode's) is drawn when it is shown.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { el } from '../common/dom.js';
import {
  BASE_HEIGHT, BASE_RADIUS, LINK_RADII, addLights, floorGrid, frameOrigins, geometryCache, makeCapsule, pageRenderer,
  pathMaterial, placeCapsule, surfaceMaterial, vec,
} from './arm_parts.js';

export { frameOrigins, warmUp } from './arm_parts.js';

// How each plan style is drawn (the grid view's colours): arm and path colour, path dash,
// arm opacity, legend text when the plan has no label.
const PLAN_STYLES = {
  run: { colour: 0x2b4c9b, dash: false, opacity: 1, label: 'your run' },
  desired: { colour: 0xc2187a, dash: true, opacity: 0.35, label: 'desired' },
  mean: { colour: 0x1d4ed8, dash: false, opacity: 1, label: 'posterior mean' },
  risk_averse: { colour: 0xc2410c, dash: true, opacity: 0.6, label: 'risk-averse' },
};
const EXTRA_COLOURS = [0x6d28d9, 0x0f766e, 0xa16207];

function planStyle(plan, index) {
  const base = PLAN_STYLES[plan.style] ?? {
    colour: EXTRA_COLOURS[index % EXTRA_COLOURS.length], dash: false, opacity: 1, label: `plan ${index + 1}`,
  };
  return { ...base, label: plan.label ?? base.label };
}


/**
 * Draws the arm scene `layout` into `container` (emptied first). Returns {show(plans),
 * dispose(), setWaypoint(i), element}: `show` replaces the arms and paths by `plans`
 * ([{trajectory, label, style}], style run / desired / mean / risk_averse); with no plans the
 * arm stands at the scene's start. Throws an Error if WebGL is unavailable.
 */
export function createArmView(container, layout) {
  container.replaceChildren();
  const canvasBox = el('div', {
    class: 'arm-canvas',
    style: { position: 'relative', width: '100%', aspectRatio: '4 / 3', touchAction: 'none' },
  });
  const root = el('div', { class: 'arm-view' }, canvasBox);
  container.appendChild(root);

  const renderer = pageRenderer();
  const canvas = el('canvas', { class: 'arm-view-canvas' });
  const offscreen = typeof renderer.domElement.transferToImageBitmap === 'function';
  const context2d = canvas.getContext(offscreen ? 'bitmaprenderer' : '2d');
  canvas.style.display = 'block';
  canvas.style.width = '100%';
  canvas.style.height = '100%';
  canvas.tabIndex = 0;
  canvas.setAttribute('role', 'img');
  canvasBox.appendChild(canvas);

  // Scene, camera, lights. z is up, as in the layout.
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, 4 / 3, 0.02, 50);
  camera.up.set(0, 0, 1);
  const target = new THREE.Vector3(0.4, 0, 0.2);
  const home = new THREE.Vector3(-0.8, -1.6, 1.3);
  addLights(scene);

  const disposables = [];
  const geometries = geometryCache();
  const material = (colour, opacity = 1) => {
    const m = surfaceMaterial(colour, opacity);
    disposables.push(m);
    return m;
  };
  const capsule = (a, b, radius, mat) => {
    const group = makeCapsule(geometries, radius, mat);
    placeCapsule(group, a, b);
    return group;
  };

  // The static scene: table, vase, person, floor grid under the table.
  const world = new THREE.Group();
  scene.add(world);
  let floorZ = 0;
  if (layout.table) {
    const { center, half_extent: h } = layout.table;
    const g = new THREE.BoxGeometry(2 * h[0], 2 * h[1], 2 * h[2]);
    disposables.push(g);
    const table = new THREE.Mesh(g, material(0xc8a77a));
    table.position.copy(vec(center));
    world.add(table);
    floorZ = center[2] - h[2];
  }
  if (layout.vase) {
    const { base, height, radius } = layout.vase;
    const b = vec(base);
    world.add(capsule(b.clone().setZ(b.z + radius), b.clone().setZ(b.z + height - radius), radius,
      material(0x2f9e8f)));
  }
  if (layout.person) {
    const skin = material(0xe0ac8a);
    const { head, torso } = layout.person;
    if (head) {
      const g = new THREE.SphereGeometry(head.radius, 24, 16);
      disposables.push(g);
      const mesh = new THREE.Mesh(g, skin);
      mesh.position.copy(vec(head.center));
      world.add(mesh);
    }
    if (torso) world.add(capsule(vec(torso.base), vec(torso.top), torso.radius, material(0x6b7fa8)));
  }
  // The camera's home: looking at the scene above the table top (objects and the arm's reach),
  // from behind the robot's left, far enough to see all of it.
  {
    const box = new THREE.Box3().setFromObject(world);
    box.expandByPoint(new THREE.Vector3(0, 0, 0.9)); // the arm raised
    box.min.z = Math.max(box.min.z, floorZ + 0.5 * (0 - floorZ));
    const sphere = box.getBoundingSphere(new THREE.Sphere());
    target.copy(sphere.center);
    const distance = sphere.radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2)) * 0.85;
    home.copy(target).addScaledVector(new THREE.Vector3(-0.55, -1, 0.7).normalize(), distance);
  }
  camera.position.copy(home);
  camera.lookAt(target);
  const grid = floorGrid();
  grid.rotation.x = Math.PI / 2;
  grid.position.set(0.4, 0, floorZ - 1e-3);
  world.add(grid);
  disposables.push(grid.geometry, grid.material);
  // The robot's fixed base.
  {
    const g = new THREE.CylinderGeometry(BASE_RADIUS, BASE_RADIUS * 1.15, BASE_HEIGHT, 24);
    disposables.push(g);
    const base = new THREE.Mesh(g, material(0x3b3f47));
    base.rotation.x = Math.PI / 2;
    base.position.set(0, 0, BASE_HEIGHT / 2);
    world.add(base);
  }

  // Controls: the waypoint slider, Play/Pause, Reset view, a legend and a description.
  const play = el('button', { type: 'button', class: 'arm-play', textContent: 'Play' });
  const slider = el('input', {
    type: 'range', class: 'arm-waypoint', min: '0', max: '0', step: '1', value: '0',
    style: { flex: '1', minWidth: '6rem' }, attrs: { 'aria-label': `${layout.name ?? 'scene'}: waypoint` },
  });
  const readout = el('output', { class: 'arm-waypoint-value' });
  const reset = el('button', {
    type: 'button', class: 'arm-reset', textContent: 'Reset view',
    title: 'Back to the first camera position (drag rotates, wheel zooms, right-drag pans)',
  });
  const bar = el('div', {
    class: 'arm-controls',
    style: { display: 'flex', flexWrap: 'wrap', alignItems: 'center', gap: '0.4rem', marginTop: '0.3rem', whiteSpace: 'nowrap' },
  }, [play, slider, readout, reset]);
  const legend = el('ul', { class: 'legend paths-legend' });
  root.append(bar, legend);

  // Per plan: an arm (capsules + base-to-shoulder) and its end-effector path.
  const planGroup = new THREE.Group();
  scene.add(planGroup);
  let arms = []; // [{links, frames: [[Vector3×9]…], opacity}]
  let waypointCount = 1;
  let position = 0; // the current waypoint as a real number in [0, waypointCount − 1]
  let shownPlans = 0; // plans with a trajectory in the last show() (data-shown-plans once drawn)

  let planResources = []; // materials and line geometries of the shown plans
  function clearPlans() {
    planGroup.clear();
    for (const r of planResources) r.dispose();
    planResources = [];
    arms = [];
  }
  const planMaterial = (colour, opacity) => {
    const m = material(colour, opacity);
    disposables.pop();
    planResources.push(m);
    return m;
  };

  function addArm(frames, style) {
    const mat = planMaterial(style.colour, style.opacity);
    const links = LINK_RADII.map((r) => {
      const group = makeCapsule(geometries, r, mat);
      planGroup.add(group);
      return group;
    });
    arms.push({ links, frames, opacity: style.opacity });
  }

  function addPath(points, style) {
    if (points.length < 2) return;
    const g = new THREE.BufferGeometry().setFromPoints(points);
    const m = pathMaterial(style);
    planResources.push(g, m);
    const line = new THREE.Line(g, m);
    if (style.dash) line.computeLineDistances();
    planGroup.add(line);
    // A dot at each waypoint of the path.
    const dotMat = planMaterial(style.colour, 1);
    for (const p of points) {
      const dot = new THREE.Mesh(geometries.sphere(0.008, 8, 6), dotMat); // 8 mm: a few faces do
      dot.position.copy(p);
      planGroup.add(dot);
    }
  }

  // Poses every arm at `position` (interpolated between waypoints; plans with other waypoint
  // counts are mapped by fraction of their length).
  function pose() {
    const f = waypointCount > 1 ? position / (waypointCount - 1) : 0;
    const a = new THREE.Vector3();
    const b = new THREE.Vector3();
    for (const arm of arms) {
      const n = arm.frames.length;
      const x = f * (n - 1);
      const i = Math.min(Math.floor(x), n - 1);
      const j = Math.min(i + 1, n - 1);
      const t = x - i;
      arm.links.forEach((group, k) => {
        a.lerpVectors(arm.frames[i][k + 1], arm.frames[j][k + 1], t);
        b.lerpVectors(arm.frames[i][k + 2], arm.frames[j][k + 2], t);
        placeCapsule(group, a, b);
      });
    }
    const shown = Math.round(position);
    if (Number(slider.value) !== shown) slider.value = String(shown);
    readout.textContent = `${shown + 1} / ${waypointCount}`;
    slider.setAttribute('aria-valuetext', `waypoint ${shown + 1} of ${waypointCount}`);
  }

  // Rendering on demand: one frame per request, coalesced.
  let frameRequested = false;
  let frames = 0; // drawn so far (data-frames: the browser test checks nothing is drawn twice)
  let disposed = false;
  let rafId = 0;
  function draw() {
    frameRequested = false;
    if (disposed || canvas.width === 0 || canvasBox.clientWidth === 0) return; // hidden: drawn when shown
    // The shared renderer at this view's size, then its frame handed to this view's canvas (in
    // the same task, so the drawing buffer is still there).
    const size = renderer.getSize(new THREE.Vector2());
    if (size.x !== drawSize.w || size.y !== drawSize.h) renderer.setSize(drawSize.w, drawSize.h, false);
    renderer.render(scene, camera);
    if (offscreen) context2d.transferFromImageBitmap(renderer.domElement.transferToImageBitmap());
    else context2d.drawImage(renderer.domElement, 0, 0, canvas.width, canvas.height);
    container.dataset.rendered = 'true';
    container.dataset.frames = String(++frames);
    container.dataset.shownPlans = String(shownPlans);
  }
  function requestDraw() {
    if (frameRequested || disposed) return;
    frameRequested = true;
    rafId = requestAnimationFrame(draw);
  }

  // Sizing: the canvas follows its box (CSS pixels × the renderer's pixel ratio).
  const drawSize = { w: 1, h: 1 };
  function resize() {
    if (canvasBox.clientWidth === 0) return; // hidden
    const w = canvasBox.clientWidth;
    const h = Math.max(1, canvasBox.clientHeight || Math.round(w * 0.75));
    // Unchanged (the observer's first call after the view was sized at creation): nothing to
    // do; setting a canvas's size, even to the same, clears it and would cost a redraw.
    if (w === drawSize.w && h === drawSize.h && canvas.width === Math.floor(w * renderer.getPixelRatio())) return;
    drawSize.w = w;
    drawSize.h = h;
    const ratio = renderer.getPixelRatio();
    canvas.width = Math.floor(w * ratio);
    canvas.height = Math.floor(h * ratio);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    requestDraw();
  }
  const observer = new ResizeObserver(resize);
  observer.observe(canvasBox);

  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(target);
  controls.enableDamping = false;
  controls.minDistance = 0.4;
  controls.maxDistance = 8;
  controls.listenToKeyEvents?.(canvas); // arrow keys pan when the canvas has focus
  controls.addEventListener('change', requestDraw);
  controls.update();

  // Playback: about 2.5 s for the whole trajectory, looping back to the start when replayed.
  let playing = false;
  let lastTime = 0;
  function tick(time) {
    if (!playing || disposed) return;
    const dt = lastTime ? (time - lastTime) / 1000 : 0;
    lastTime = time;
    position += dt * Math.max(1, waypointCount - 1) / 2.5;
    if (position >= waypointCount - 1) {
      position = waypointCount - 1;
      setPlaying(false);
    }
    pose();
    draw();
    if (playing) rafId = requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on && waypointCount > 1;
    play.textContent = playing ? 'Pause' : 'Play';
    play.setAttribute('aria-pressed', String(playing));
    if (playing) {
      if (position >= waypointCount - 1) position = 0;
      lastTime = 0;
      rafId = requestAnimationFrame(tick);
    }
  }
  play.addEventListener('click', () => setPlaying(!playing));
  slider.addEventListener('input', () => {
    setPlaying(false);
    position = Number(slider.value);
    pose();
    requestDraw();
  });
  reset.addEventListener('click', () => {
    camera.position.copy(home);
    controls.target.copy(target);
    controls.update();
    requestDraw();
  });
  canvas.addEventListener('keydown', (e) => {
    if (e.key === ' ' || e.key === 'k') {
      e.preventDefault();
      setPlaying(!playing);
    }
  });

  function describe(shown) {
    const parts = [`${layout.name ?? 'Arm scene'}: 3-D view of the table, vase and person`];
    for (const s of shown) parts.push(`${s.label}: ${s.waypoints} waypoints`);
    canvas.setAttribute('aria-label', parts.join('; '));
  }

  const view = {
    element: root,
    show(plans) {
      setPlaying(false);
      clearPlans();
      legend.replaceChildren();
      const shown = [];
      const list = (plans ?? []).filter((p) => p && p.trajectory);
      list.forEach((plan, index) => {
        const style = planStyle(plan, index);
        const t = plan.trajectory;
        const frames = Array.isArray(t.frames)
          ? t.frames.map((fs) => fs.map((f) => vec(f.position)))
          : (t.waypoints ?? []).map(frameOrigins);
        const ee = Array.isArray(t.end_effector) ? t.end_effector.map(vec) : frames.map((fs) => fs[8]);
        if (frames.length === 0) return;
        addArm(frames, style);
        addPath(ee, style);
        shown.push({ label: style.label, waypoints: frames.length, colour: style.colour, dash: style.dash });
      });
      // Translucent arms (the desired one) are drawn after the solid ones.
      for (const arm of arms) for (const g of arm.links) g.renderOrder = arm.opacity < 1 ? 1 : 0;
      if (arms.length === 0 && Array.isArray(layout.start) && layout.start.length === 7) {
        addArm([frameOrigins(layout.start)], { colour: 0x6b7280, opacity: 1 });
        shown.push({ label: 'start', waypoints: 1, colour: 0x6b7280, dash: false });
      }
      waypointCount = Math.max(1, ...arms.map((a) => a.frames.length));
      slider.max = String(waypointCount - 1);
      slider.disabled = waypointCount < 2;
      play.disabled = waypointCount < 2;
      position = 0;
      for (const s of shown) {
        legend.appendChild(el('li', {}, [
          el('span', {
            class: 'swatch line',
            style: { borderTopColor: `#${s.colour.toString(16).padStart(6, '0')}`, borderTopStyle: s.dash ? 'dashed' : 'solid' },
          }),
          s.label,
        ]));
      }
      describe(shown);
      shownPlans = list.length;
      pose();
      requestDraw();
    },
    /** Shows waypoint `i` (0-based) of the longest plan. */
    setWaypoint(i) {
      setPlaying(false);
      position = Math.max(0, Math.min(waypointCount - 1, Math.round(i)));
      pose();
      requestDraw();
    },
    dispose() {
      disposed = true;
      playing = false;
      cancelAnimationFrame(rafId);
      observer.disconnect();
      controls.dispose();
      clearPlans();
      geometries.dispose();
      for (const d of disposables) d.dispose();
      container.replaceChildren();
      delete container.dataset.rendered;
      delete container.dataset.shownPlans;
      delete container.dataset.frames;
    },
  };
  view.show([]);
  resize();
  return view;
}

export default createArmView;
