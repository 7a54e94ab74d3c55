// fcplan's plan viewer: one self-contained page (view.html) that shows a coverage plan in 3D.
// The data block is filled in by fcplan (src/io/view_html.cpp); everything else is bundled here.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import * as C from './colours.js';
import { readPlanData } from './data.js';
import * as L from './layers.js';
import * as P from './panel.js';
import { Fleet, Flight } from './timeline.js';

const $ = (id) => document.getElementById(id);
const RATES = [1, 2, 5, 10, 20, 50, 100, 200];

function showMessage(text) {
  const m = $('message');
  m.textContent = text;
  m.hidden = false;
}

// The box around everything the page draws.
function sceneBounds(d) {
  const box = new THREE.Box3();
  const add = (a, stride) => {
    for (let i = 0; i + 2 < a.length; i += stride) box.expandByPoint(new THREE.Vector3(a[i], a[i + 1], a[i + 2]));
  };
  add(d.cloud.positions, 3);
  add(d.skeleton.vertices, 3);
  add(d.viewpoints.poses, 5);
  add(d.path.positions, 3);
  add(d.trajectory.positions, 3);
  for (const so of d.sorties) add(so.trajectory.positions, 3);
  if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, -1), new THREE.Vector3(1, 1, 1));
  return box;
}

function polylineLength(p) {
  let s = 0;
  for (let i = 3; i + 2 < p.length; i += 3) s += Math.hypot(p[i] - p[i - 3], p[i + 1] - p[i - 2], p[i + 2] - p[i - 1]);
  return s;
}

function maxOf(a, init = -Infinity) {
  let m = init;
  for (let i = 0; i < a.length; i++) if (a[i] > m) m = a[i];
  return m;
}

function start() {
  performance.mark('fcplan:start');
  let data;
  try {
    data = readPlanData();
    performance.mark('fcplan:data');
  } catch (e) {
    showMessage(e.message);
    window.fcplanViewer = { ready: false, error: e.message };
    return;
  }
  document.title = `${data.title} \u00b7 fcplan`;
  $('title').textContent = data.title;
  $('subtitle').textContent = data.subtitle;

  const canvas = $('view');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, alpha: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.setClearColor(0x000000, 0);
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(40, 1, 0.1, 1000);
  camera.up.set(0, 0, 1);  // z is up in the planner's frame
  const controls = new OrbitControls(camera, canvas);
  controls.screenSpacePanning = true;
  controls.zoomToCursor = true;

  const bounds = sceneBounds(data);
  const sphere = bounds.getBoundingSphere(new THREE.Sphere());
  const diag = 2 * sphere.radius;
  const nPoints = data.cloud.positions.length / 3;
  // A plan of several sorties draws each one's trajectory and drone in its own colour on one timeline.
  const fleet = data.sorties.length > 0;
  const tracks = fleet ? data.sorties.map((so) => so.trajectory) : [data.trajectory];
  const vmax = Math.max(0, ...tracks.map((tr) => maxOf(tr.speed, 0)));
  const subspaces = Math.max(maxOf(data.cloud.subspace || [], -1), maxOf(data.viewpoints.subspace, -1)) + 1;

  // ---- layers ----
  const cloud = L.makeCloud(data.cloud);
  const skeleton = L.makeSkeleton(data.skeleton);
  const frustumDepth = Math.max(0.2, Math.min(0.3 * data.camera.max_range_m, 0.03 * diag));
  const viewpoints = L.makeViewpoints(data.viewpoints, data.camera, frustumDepth);
  const path = L.makePath(data.path, diag / 150);
  const droneRadius = Math.max(0.15, diag / 110);
  const colourOf = (i) => (fleet ? C.sortieColour(i) : undefined);
  const trajectories = tracks.map((tr, i) => L.makeTrajectory(tr, vmax, colourOf(i) ?? null));
  const drones = tracks.map((tr, i) => L.makeDrone(data.camera, droneRadius, colourOf(i)));
  const trajectoryGroup = new THREE.Group(), droneGroup = new THREE.Group();
  for (const t of trajectories) trajectoryGroup.add(t.object);
  for (const d of drones) droneGroup.add(d.object);
  const reconstruction = L.makeReconstruction(data.reconstruction);
  const airspace = L.makeAirspace(data.airspace);
  const objects = {
    cloud: cloud.object, skeleton, viewpoints: viewpoints.object, path, trajectory: trajectoryGroup,
    drone: droneGroup, reconstruction, airspace,
  };
  for (const o of Object.values(objects)) scene.add(o);
  scene.add(viewpoints.highlight);

  const flight = fleet ? new Fleet(data.sorties, data.cloud.firstSeen, nPoints)
    : new Flight(data.trajectory, data.cloud.firstSeen, nPoints);
  // Per track, its pose at time t (null while that drone is on the ground) and its own flight.
  const posesAt = (t) => (fleet ? flight.posesAt(t) : [flight.poseAt(t)]);
  const flights = fleet ? flight.flights : [flight];
  performance.mark('fcplan:scene');
  const state = { t: flight.end, playing: false, rate: 1, mode: 'subspace', hovered: -1, frames: 0,
    viewpointCount: viewpoints.count };
  state.rate = RATES.find((r) => flight.duration / r <= 45) ?? RATES[RATES.length - 1];

  // ---- rendering on demand: software WebGL is slow, so frames are drawn only when needed ----
  let pending = false, lastFrame = 0;
  const idleWaiters = [];
  function requestRender() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(frame);
  }
  function frame(now) {
    pending = false;
    if (state.playing) {
      const dt = lastFrame ? Math.min(0.25, (now - lastFrame) / 1000) : 0;
      lastFrame = now;
      setTime(state.t + dt * state.rate, false);
      if (state.t >= flight.end) pause();
    }
    const d = camera.position.distanceTo(sphere.center);
    cloud.setDepthRange(Math.max(0, d - sphere.radius), d + sphere.radius);
    renderer.render(scene, camera);
    if (state.frames++ === 0) performance.mark('fcplan:first-frame');
    if (state.playing) requestRender();
    else while (idleWaiters.length) idleWaiters.shift()();
  }

  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (!w || !h) return;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    for (const m of L.lineMaterials) m.resolution.set(w, h);
    const fov = THREE.MathUtils.degToRad(camera.fov);
    cloud.setPixelScale(renderer.getDrawingBufferSize(new THREE.Vector2()).y / (2 * Math.tan(fov / 2)));
    requestRender();
  }

  // Fits the whole scene in view, seen from the front right and above.
  function frameAll() {
    const vfov = THREE.MathUtils.degToRad(camera.fov);
    const hfov = 2 * Math.atan(Math.tan(vfov / 2) * camera.aspect);
    const dist = (sphere.radius / Math.sin(Math.min(vfov, hfov) / 2)) * 1.02;
    const dir = new THREE.Vector3(0.95, -1.25, 0.7).normalize();
    camera.position.copy(sphere.center).addScaledVector(dir, dist);
    camera.near = Math.max(dist / 1000, sphere.radius / 500);
    camera.far = dist + 4 * sphere.radius;
    camera.updateProjectionMatrix();
    controls.target.copy(sphere.center);
    controls.update();
    requestRender();
  }

  // ---- the timeline ----
  const scrub = $('scrub'), playBtn = $('play');
  const rateSel = $('rate');
  for (const r of RATES) rateSel.append(new Option(`${r}\u00d7`, String(r), false, r === state.rate));
  rateSel.addEventListener('change', () => { state.rate = Number(rateSel.value); });
  if (flight.count < 2) $('timeline').hidden = true;  // no trajectory, no timeline

  // The photos of the schedule as ticks under the slider, at their times.
  const marks = $('photo-marks');
  function drawPhotoMarks() {
    const times = data.photos.t;
    marks.hidden = times.length === 0 || flight.duration <= 0;
    if (marks.hidden) return;
    const w = Math.max(1, Math.round(marks.clientWidth * (window.devicePixelRatio || 1)));
    marks.width = w;
    const g = marks.getContext('2d');
    g.clearRect(0, 0, w, marks.height);
    g.fillStyle = C.PHOTO_MARK;
    for (const t of times) {
      const x = Math.round(((t - flight.start) / flight.duration) * (w - 1));
      g.fillRect(Math.min(w - 1, Math.max(0, x)), 0, 1, marks.height);
    }
  }
  drawPhotoMarks();
  window.addEventListener('resize', drawPhotoMarks);

  function setTime(t, fromScrub) {
    state.t = Math.min(flight.end, Math.max(flight.start, t));
    const active = state.t < flight.end;
    cloud.setTime(state.t, active && flight.known);
    posesAt(state.t).forEach((pose, i) => {
      drones[i].object.visible = !!pose;
      if (pose) drones[i].setPose(pose);
      const waiting = state.t < flights[i].start;  // a sortie not yet taken off: all of it still to fly
      trajectories[i].setProgress(active ? (waiting ? 0 : pose ? pose.segment : null) : null);
    });
    if (!fromScrub && flight.duration > 0) scrub.value = String(Math.round((1000 * (state.t - flight.start)) / flight.duration));
    $('clock').textContent = `${P.fmt(state.t - flight.start, 1)} / ${P.fmt(flight.duration, 1)} s`;
    const cov = flight.coverageAt(state.t);
    $('coverage-value').textContent = cov === null ? '\u2013' : `${P.fmt(cov, 1)} %`;
    $('coverage-fill').style.width = `${cov ?? 0}%`;
    requestRender();
  }
  function play() {
    if (flight.count < 2) return;
    if (state.t >= flight.end) setTime(flight.start, false);
    state.playing = true;
    lastFrame = 0;
    playBtn.classList.add('playing');
    playBtn.setAttribute('aria-label', 'Pause');
    requestRender();
  }
  function pause() {
    state.playing = false;
    playBtn.classList.remove('playing');
    playBtn.setAttribute('aria-label', 'Play');
  }
  playBtn.addEventListener('click', () => (state.playing ? pause() : play()));
  scrub.addEventListener('input', () => {
    pause();
    setTime(flight.start + (Number(scrub.value) / 1000) * flight.duration, true);
  });

  // ---- the panel ----
  P.fillFigures(data.report, {
    pathLength: flight.count > 1 ? tracks.reduce((s, tr) => s + polylineLength(tr.positions), 0) : undefined,
    flightTime: flight.count > 1 ? flight.duration : undefined,
    points: nPoints, subspaces: subspaces || undefined, viewpoints: viewpoints.count,
    sorties: fleet ? data.sorties : undefined,
  });
  P.fillTimings(data.report);
  const subspaceKey = `linear-gradient(to right, ${[0, 1, 2, 3].map(C.subspaceColour).join(', ')})`;
  const layers = [
    { id: 'cloud', name: 'Cloud', count: nPoints, key: subspaceKey },
    { id: 'skeleton', name: 'Skeleton', count: data.skeleton.vertices.length / 3, key: '#ffffff' },
    { id: 'viewpoints', name: 'Viewpoints', count: viewpoints.count, key: subspaceKey },
    { id: 'path', name: 'Coverage path', count: data.path.positions.length / 3, key: C.PATH },
    { id: 'trajectory', name: fleet ? 'Sorties' : 'Trajectory', count: flight.count,
      key: fleet ? `linear-gradient(to right, ${data.sorties.map((so, i) => C.sortieColour(i)).join(', ')})` : C.rampCss() },
    { id: 'drone', name: fleet ? 'Drone cameras' : 'Drone camera', count: flight.count > 0 ? tracks.length : 0,
      countText: fleet ? undefined : '', key: '#ffd23f' },
  ];
  // Shown only for a page made with `fcplan view --recon`.
  if (data.reconstruction.positions.length > 0)
    layers.push({ id: 'reconstruction', name: 'Reconstruction', count: data.reconstruction.positions.length / 3, key: C.ERROR_KEY });
  // Shown only for a plan with an airspace.
  if (data.airspace.edges.length > 0)
    layers.push({ id: 'airspace', name: 'Airspace', count: data.airspace.edges.length / 6, countText: '', key: C.AIRSPACE });
  for (const Ly of layers) {
    Ly.visible = Ly.count > 0;
    objects[Ly.id].visible = Ly.visible;
  }
  function setLayer(id, on) {
    objects[id].visible = on;
    const box = $(`layer-${id}`);
    if (box) box.checked = on;
    if (id === 'viewpoints' && !on) hover(-1);
    requestRender();
  }
  P.fillLayers(layers, setLayer);

  // How many points each reason holds, for the legend of the "why unseen" colouring.
  let reasonCounts = null;
  if (data.cloud.unseenReason) {
    reasonCounts = new Array(data.cloud.reasonNames.length).fill(0);
    for (const r of data.cloud.unseenReason) if (r < reasonCounts.length) reasonCounts[r]++;
  }
  const legend = () => P.fillLegend({
    mode: state.mode, subspaces, vmax, hasSkeleton: data.skeleton.joints.length > 0, hasTimeline: flight.known,
    hasPath: data.path.positions.length > 0, hasTrajectory: flight.count > 1,
    sorties: data.sorties.map((so, i) => ({ ...so, colour: C.sortieColour(i) })),
    hasForbidden: data.cloud.airspaceOnly.length > 0, photos: data.photos.t.length,
    hasPhotoViews: !!data.cloud.photoViews, reasonCounts, reasonNames: data.cloud.reasonNames,
  });
  function setMode(mode) {
    state.mode = mode;
    cloud.setMode(mode);
    $(`colour-${mode}`).checked = true;
    legend();
    requestRender();
  }
  for (const input of document.querySelectorAll('input[name=colour]')) input.addEventListener('change', () => setMode(input.value));
  if (!flight.known) $('colour-seen').disabled = true;
  if (!data.cloud.photoViews) {
    $('colour-photos').disabled = true;
    $('colour-photos').parentElement.title = data.photos.t.length
      ? 'Over a million points: the page leaves out how many photos see each point'
      : 'The plan has no photos.csv';
  }
  if (!data.cloud.unseenReason) {
    $('colour-reasons').disabled = true;
    $('colour-reasons').parentElement.title = 'The plan has no unseen.csv (not evaluated, or evaluated on another cloud)';
  }
  legend();

  // ---- hovering a viewpoint: the nearest frustum apex on screen within a few pixels ----
  const tooltip = $('tooltip');
  let mouse = null;
  function hover(i, x, y) {
    if (i !== state.hovered) {
      state.hovered = i;
      viewpoints.highlightIndex(i);
      requestRender();
    }
    if (i < 0) { tooltip.hidden = true; return; }
    tooltip.innerHTML = P.viewpointTooltip(i, Array.from(data.viewpoints.poses.subarray(5 * i, 5 * i + 5)),
      data.viewpoints.subspace[i], data.viewpoints.seen) + (flight.count > 1 ? '<div class="tip-hint">click: fly there</div>' : '');
    tooltip.hidden = false;
    const W = canvas.clientWidth;
    const tw = tooltip.offsetWidth;
    tooltip.style.left = `${x + 16 + tw > W ? x - 16 - tw : x + 16}px`;
    tooltip.style.top = `${Math.max(4, y - 10)}px`;
  }
  function viewpointScreen(i) {
    const v = new THREE.Vector3().fromArray(viewpoints.apexes, 3 * i).project(camera);
    return { x: ((v.x + 1) / 2) * canvas.clientWidth, y: ((1 - v.y) / 2) * canvas.clientHeight, inFront: v.z < 1 && v.z > -1 };
  }
  function pick() {
    if (!mouse || !objects.viewpoints.visible) return hover(-1);
    let best = -1, bestD = 14 * 14;
    for (let i = 0; i < viewpoints.count; i++) {
      const s = viewpointScreen(i);
      if (!s.inFront) continue;
      const d = (s.x - mouse.x) ** 2 + (s.y - mouse.y) ** 2;
      if (d < bestD) { bestD = d; best = i; }
    }
    hover(best, mouse.x, mouse.y);
  }
  let pickQueued = false;
  canvas.addEventListener('pointermove', (e) => {
    if (e.buttons) { mouse = null; hover(-1); return; }
    const r = canvas.getBoundingClientRect();
    mouse = { x: e.clientX - r.left, y: e.clientY - r.top };
    if (!pickQueued) {
      pickQueued = true;
      requestAnimationFrame(() => { pickQueued = false; pick(); });
    }
  });
  canvas.addEventListener('pointerleave', () => { mouse = null; hover(-1); });

  // Clicking a viewpoint puts the timeline where the drone comes nearest to it.
  function timeAtViewpoint(i) {
    const v = data.viewpoints.poses;
    let best = Infinity, t = flight.start;
    for (const tr of tracks) {
      const p = tr.positions;
      for (let k = 0; k < tr.t.length; k++) {
        const d = (p[3 * k] - v[5 * i]) ** 2 + (p[3 * k + 1] - v[5 * i + 1]) ** 2 + (p[3 * k + 2] - v[5 * i + 2]) ** 2;
        if (d < best) { best = d; t = tr.t[k]; }
      }
    }
    return t;
  }
  let down = null;
  canvas.addEventListener('pointerdown', (e) => { down = { x: e.clientX, y: e.clientY }; });
  canvas.addEventListener('click', (e) => {
    const still = down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < 4;
    if (still && state.hovered >= 0 && flight.count > 1) {
      pause();
      setTime(timeAtViewpoint(state.hovered), false);
    }
  });

  window.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLSelectElement) return;
    if (e.code === 'Space') { e.preventDefault(); state.playing ? pause() : play(); }
    if (e.key === 'f' || e.key === 'F') frameAll();
  });
  controls.addEventListener('change', () => { requestRender(); if (mouse) pick(); });
  new ResizeObserver(resize).observe(canvas);

  resize();
  frameAll();
  setMode('subspace');
  setTime(flight.end, false);

  // ---- the handle the browser tests (viewer/test) and scripts/screenshot.mjs use ----
  const api = {
    ready: false, openMs: NaN, state, layers: layers.map((l) => l.id),
    setLayer, setMode, play, pause, seek: (t) => setTime(t, false), frameAll, viewpointScreen,
    coverage: () => flight.coverageAt(state.t),
    dronePose: () => flight.poseAt(state.t),
    dronePoses: () => posesAt(state.t),  // per sortie (one for a single flight); null on the ground
    viewpointPose: (i) => Array.from(data.viewpoints.poses.subarray(5 * i, 5 * i + 5)),
    flight: { start: flight.start, end: flight.end },
    idle: () => new Promise((res) => { idleWaiters.push(res); requestRender(); }),
  };
  window.fcplanViewer = api;
  requestAnimationFrame(() => requestAnimationFrame(() => {
    api.ready = true;
    api.openMs = performance.now();
    document.body.dataset.ready = 'true';
  }));
}

start();
