// The scene's layers, one builder each: the cloud, the skeleton, the viewpoint frusta, the path,
// the trajectory and the drone. Coordinates are the planner's local frame in metres, z up.
import * as THREE from 'three';
import { Line2 } from 'three/examples/jsm/lines/Line2.js';
import { LineGeometry } from 'three/examples/jsm/lines/LineGeometry.js';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import { LineSegments2 } from 'three/examples/jsm/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/examples/jsm/lines/LineSegmentsGeometry.js';
import * as C from './colours.js';
import { estimateNormals } from './normals.js';

// Colours go to the GPU in linear space; three converts the output back to sRGB.
export function linear(css) {
  const c = new THREE.Color(css);
  return [c.r, c.g, c.b];
}

// First-seen times of points never seen: finite, so that no GPU has to handle infinity.
export const NEVER = 1e30;

// Every fat-line material, so that the caller can keep their resolution in step with the canvas.
export const lineMaterials = [];
function lineMaterial(options) {
  const m = new LineMaterial({ worldUnits: false, ...options });
  lineMaterials.push(m);
  return m;
}

// A round marker for THREE.Points: a filled disc with a dark rim.
let disc = null;
function discTexture() {
  if (disc) return disc;
  const s = 64, cv = document.createElement('canvas');
  cv.width = cv.height = s;
  const g = cv.getContext('2d');
  g.beginPath();
  g.arc(s / 2, s / 2, s / 2 - 3, 0, 2 * Math.PI);
  g.fillStyle = '#ffffff';
  g.fill();
  g.lineWidth = 6;
  g.strokeStyle = 'rgba(0,0,0,0.55)';
  g.stroke();
  disc = new THREE.CanvasTexture(cv);
  disc.colorSpace = THREE.SRGBColorSpace;
  return disc;
}

function markers(positions, colours, sizePx, onTop) {
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geo.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  const mat = new THREE.PointsMaterial({
    size: sizePx, sizeAttenuation: false, vertexColors: true, map: discTexture(), alphaTest: 0.5,
    // Drawn on top, the markers join the transparent pass, which three sorts by renderOrder.
    depthTest: !onTop, transparent: onTop,
  });
  const p = new THREE.Points(geo, mat);
  if (onTop) p.renderOrder = 20;
  return p;
}

// The typical distance between neighbouring cloud points, from how many cells of a coarse grid the
// surface touches (area ~ occupied cells x cell^2, spacing ~ sqrt(area / points)).
export function estimateSpacing(positions) {
  const n = positions.length / 3;
  if (n < 2) return 1;
  const box = new THREE.Box3().setFromArray(positions);
  const diag = box.getSize(new THREE.Vector3()).length() || 1;
  const h = diag / 150;
  const cells = new Set();
  for (let i = 0; i < n; i++) {
    const x = Math.floor((positions[3 * i] - box.min.x) / h);
    const y = Math.floor((positions[3 * i + 1] - box.min.y) / h);
    const z = Math.floor((positions[3 * i + 2] - box.min.z) / h);
    cells.add(x + 1024 * (y + 1024 * z));
  }
  return Math.max(diag * 1e-4, Math.sqrt((cells.size * h * h) / n));
}

const CLOUD_VERTEX = /* glsl */ `
attribute vec3 baseColor;
// (normal: three declares it; here unoriented, zero where unknown)
attribute float firstSeen;
attribute float forbidden;  // 1: seen only from forbidden space (the airspace)
attribute float photoViews; // photos that see the point, at most 3
attribute float reason;     // why no viewpoint sees the point (0-5), or 6: seen
uniform float uTime;      // the playhead (s)
uniform float uTimeline;  // 1 while the playhead is before the end of the flight
uniform float uMode;      // 0: subspace colours, 1: seen / unseen, 2: photos that see it, 3: why unseen
uniform float uSize;      // point diameter (m)
uniform float uScale;     // drawing-buffer pixels per metre at unit depth
uniform vec3 uSeen, uUnseen, uNotYet, uForbidden;
uniform vec3 uViews[4];   // 0, 1, 2, 3 or more photos
uniform vec3 uReasons[7]; // the six reasons, then seen
uniform vec2 uDepth;      // view depth of the scene's near and far side
varying vec3 vColor;
varying float vShade;
void main() {
  vec4 mv = modelViewMatrix * vec4(position, 1.0);
  gl_Position = projectionMatrix * mv;
  gl_PointSize = clamp(uSize * uScale / -mv.z, 1.5, 28.0);
  // A headlight on the estimated surface, and farther points darker: the cues that show the shape.
  vec3 n = normalMatrix * normal;
  float facing = dot(n, n) > 0.5 ? abs(dot(normalize(n), normalize(-mv.xyz))) : 0.8;
  float depth = clamp((-mv.z - uDepth.x) / max(1e-6, uDepth.y - uDepth.x), 0.0, 1.0);
  vShade = (0.38 + 0.62 * facing) * (1.0 - 0.35 * depth);
  bool never = firstSeen > 1e29;
  vec3 c = uMode < 0.5 ? baseColor : (never ? (forbidden > 0.5 ? uForbidden : uUnseen) : uSeen);
  if (uMode > 1.5) c = uViews[int(clamp(photoViews, 0.0, 3.0) + 0.5)];
  if (uMode > 2.5) c = uReasons[int(clamp(reason, 0.0, 6.0) + 0.5)];
  // On the timeline a point keeps its colour once a pose has seen it; before that it is grey
  // (a point no pose ever sees stays red in the seen / unseen colouring). The photo colouring and
  // the reasons are the whole plan's: the timeline does not change them.
  if (uTimeline > 0.5 && firstSeen > uTime && uMode < 1.5 && !(uMode > 0.5 && never)) c = uNotYet;
  vColor = c;
}`;

const CLOUD_FRAGMENT = /* glsl */ `
varying vec3 vColor;
varying float vShade;
void main() {
  vec2 d = gl_PointCoord - 0.5;
  float r2 = dot(d, d);
  if (r2 > 0.25) discard;
  float rim = 1.0 - 0.3 * smoothstep(0.08, 0.25, r2);  // a darker rim sets neighbouring points apart
  gl_FragColor = vec4(vColor * rim * vShade, 1.0);
  #include <colorspace_fragment>
}`;

export function makeCloud(cloud) {
  const n = cloud.positions.length / 3;
  const base = new Float32Array(3 * n);
  const cache = new Map();
  for (let i = 0; i < n; i++) {
    const s = cloud.subspace ? cloud.subspace[i] : -1;
    if (!cache.has(s)) cache.set(s, linear(C.subspaceColour(s)));
    base.set(cache.get(s), 3 * i);
  }
  const first = new Float32Array(n);
  for (let i = 0; i < n; i++) {
    const t = cloud.firstSeen ? cloud.firstSeen[i] : 0;
    first[i] = Number.isFinite(t) ? t : NEVER;
  }
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.BufferAttribute(cloud.positions, 3));
  geo.setAttribute('baseColor', new THREE.BufferAttribute(base, 3));
  geo.setAttribute('firstSeen', new THREE.BufferAttribute(first, 1));
  const forbidden = new Float32Array(n);
  for (const i of cloud.airspaceOnly) if (i < n) forbidden[i] = 1;
  geo.setAttribute('forbidden', new THREE.BufferAttribute(forbidden, 1));
  const views = new Float32Array(n);
  if (cloud.photoViews) for (let i = 0; i < n && i < cloud.photoViews.length; i++) views[i] = Math.min(3, cloud.photoViews[i]);
  geo.setAttribute('photoViews', new THREE.BufferAttribute(views, 1));
  const reason = new Float32Array(n).fill(6);
  if (cloud.unseenReason) for (let i = 0; i < n && i < cloud.unseenReason.length; i++) if (cloud.unseenReason[i] < 6) reason[i] = cloud.unseenReason[i];
  geo.setAttribute('reason', new THREE.BufferAttribute(reason, 1));
  const spacing = estimateSpacing(cloud.positions);
  geo.setAttribute('normal', new THREE.BufferAttribute(estimateNormals(cloud.positions, 2.5 * spacing), 3));
  performance.mark('fcplan:normals');
  const material = new THREE.ShaderMaterial({
    vertexShader: CLOUD_VERTEX,
    fragmentShader: CLOUD_FRAGMENT,
    uniforms: {
      uTime: { value: 0 }, uTimeline: { value: 0 }, uMode: { value: 0 },
      uSize: { value: 1.25 * spacing }, uScale: { value: 500 },
      uSeen: { value: new THREE.Color(C.SEEN) }, uUnseen: { value: new THREE.Color(C.UNSEEN) },
      uNotYet: { value: new THREE.Color(C.NOT_YET) }, uForbidden: { value: new THREE.Color(C.FORBIDDEN) }, uDepth: { value: new THREE.Vector2(0, 1) },
      uViews: { value: C.PHOTO_VIEWS.map((c) => new THREE.Color(c)) },
      uReasons: { value: [...C.REASONS, C.REASON_SEEN].map((c) => new THREE.Color(c)) },
    },
  });
  const object = new THREE.Points(geo, material);
  object.frustumCulled = false;
  const u = material.uniforms;
  return {
    object, spacing,
    setMode(mode) { u.uMode.value = { seen: 1, photos: 2, reasons: 3 }[mode] ?? 0; },
    setTime(t, active) { u.uTime.value = t; u.uTimeline.value = active ? 1 : 0; },
    setPixelScale(s) { u.uScale.value = s; },
    setDepthRange(near, far) { u.uDepth.value.set(near, far); },
  };
}

// The airspace's keep-outs, fence and ceiling as outlines (segments from view_html.cpp).
export function makeAirspace(airspace) {
  const geo = new THREE.BufferGeometry();
  geo.setAttribute('position', new THREE.BufferAttribute(airspace.edges, 3));
  const lines = new THREE.LineSegments(geo, new THREE.LineBasicMaterial({ color: C.AIRSPACE, transparent: true, opacity: 0.85 }));
  lines.frustumCulled = false;
  return lines;
}

// The points reconstructed from the flight's photos, each coloured by its distance to the cloud:
// where the cloud shows through without them, the photos left a hole.
export function makeReconstruction(rec) {
  const n = rec.positions.length / 3;
  const colours = new Float32Array(3 * n);
  for (let i = 0; i < n; i++) {
    const c = new THREE.Color().setRGB(...C.errorRgb(rec.error ? rec.error[i] : 0), THREE.SRGBColorSpace);
    colours[3 * i] = c.r; colours[3 * i + 1] = c.g; colours[3 * i + 2] = c.b;
  }
  return markers(rec.positions, colours, 3, false);
}

// Branch colours lifted towards white, so that the skeleton stands out from the cloud of the same
// subspace behind it.
function branchColours(branch, count) {
  const out = new Float32Array(3 * count);
  const white = new THREE.Color(1, 1, 1);
  for (let i = 0; i < count; i++) {
    const c = new THREE.Color(C.subspaceColour(branch ? branch[i] : -1)).lerp(white, 0.35);
    out[3 * i] = c.r; out[3 * i + 1] = c.g; out[3 * i + 2] = c.b;
  }
  return out;
}

// The skeleton is drawn over the cloud (no depth test): it runs inside the structure.
export function makeSkeleton(sk) {
  const group = new THREE.Group();
  const nv = sk.vertices.length / 3;
  if (nv === 0) return group;
  const vcol = branchColours(sk.branch, nv);
  const ne = sk.edges.length / 2;
  if (ne > 0) {
    const pos = new Float32Array(6 * ne), col = new Float32Array(6 * ne);
    for (let e = 0; e < ne; e++) {
      let a = sk.edges[2 * e], b = sk.edges[2 * e + 1];
      // An edge takes its branch's colour; an edge into a joint takes the colour of its other end.
      const ba = sk.branch ? sk.branch[a] : -1, bb = sk.branch ? sk.branch[b] : -1;
      const c = ba >= 0 ? a : bb >= 0 ? b : a;
      for (const [k, v] of [[0, a], [1, b]]) {
        pos.set(sk.vertices.subarray(3 * v, 3 * v + 3), 6 * e + 3 * k);
        col.set(vcol.subarray(3 * c, 3 * c + 3), 6 * e + 3 * k);
      }
    }
    const geo = new LineSegmentsGeometry();
    geo.setPositions(pos);
    geo.setColors(col);
    // A dark halo under the coloured line keeps it readable over any background.
    const halo = new LineSegments2(geo, lineMaterial({ linewidth: 6.5, color: 0x0b0d10, transparent: true, opacity: 0.7,
      depthTest: false }));
    halo.renderOrder = 18;
    const lines = new LineSegments2(geo, lineMaterial({ linewidth: 3, vertexColors: true, depthTest: false,
      transparent: true }));
    lines.renderOrder = 19;
    group.add(halo, lines);
  }
  group.add(markers(sk.vertices, vcol, 6, true));
  if (sk.joints.length > 0) {
    const jp = new Float32Array(3 * sk.joints.length), jc = new Float32Array(3 * sk.joints.length);
    sk.joints.forEach((v, k) => {
      jp.set(sk.vertices.subarray(3 * v, 3 * v + 3), 3 * k);
      jc.set(linear(C.JOINT), 3 * k);
    });
    const j = markers(jp, jc, 13, true);
    j.renderOrder = 21;
    group.add(j);
  }
  return group;
}

// The camera's axes for a pose (BENCHMARK.md pose convention, roll zero): forward, left, up.
export function cameraFrame(pitch, yaw) {
  const cp = Math.cos(pitch), sp = Math.sin(pitch), cy = Math.cos(yaw), sy = Math.sin(yaw);
  const f = new THREE.Vector3(cp * cy, cp * sy, sp);
  const l = new THREE.Vector3(-sy, cy, 0);
  return { f, l, u: new THREE.Vector3().crossVectors(f, l) };
}

// The 8 segments of a frustum (apex to the 4 corners, and the far rectangle) as 48 floats.
function frustumSegments(eye, pitch, yaw, depth, tanH, tanV, out, offset) {
  const { f, l, u } = cameraFrame(pitch, yaw);
  const corners = [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([a, b]) =>
    eye.clone().addScaledVector(f, depth).addScaledVector(l, a * depth * tanH).addScaledVector(u, b * depth * tanV));
  let o = offset;
  const put = (p) => { out[o++] = p.x; out[o++] = p.y; out[o++] = p.z; };
  for (let k = 0; k < 4; k++) { put(eye); put(corners[k]); }
  for (let k = 0; k < 4; k++) { put(corners[k]); put(corners[(k + 1) % 4]); }
}

export function makeViewpoints(vp, camera, depth) {
  const group = new THREE.Group();
  const n = vp.poses.length / 5;
  const tanH = Math.tan((camera.hfov_deg * Math.PI) / 360), tanV = Math.tan((camera.vfov_deg * Math.PI) / 360);
  const apexes = new Float32Array(3 * n);
  if (n > 0) {
    const pos = new Float32Array(48 * n), col = new Float32Array(48 * n);
    for (let i = 0; i < n; i++) {
      const p = vp.poses.subarray(5 * i, 5 * i + 5);
      apexes.set(p.subarray(0, 3), 3 * i);
      frustumSegments(new THREE.Vector3(p[0], p[1], p[2]), p[3], p[4], depth, tanH, tanV, pos, 48 * i);
      const c = linear(C.subspaceColour(vp.subspace[i]));
      for (let k = 0; k < 16; k++) col.set(c, 48 * i + 3 * k);
    }
    const geo = new LineSegmentsGeometry();
    geo.setPositions(pos);
    geo.setColors(col);
    group.add(new LineSegments2(geo, lineMaterial({ linewidth: 1.6, vertexColors: true })));
  }
  // The hovered viewpoint, drawn thick and white on top.
  const hpos = new Float32Array(48);
  const hgeo = new LineSegmentsGeometry();
  hgeo.setPositions(hpos);
  const highlight = new LineSegments2(hgeo, lineMaterial({ linewidth: 3.5, color: 0xffffff, depthTest: false,
    transparent: true }));
  highlight.renderOrder = 30;
  highlight.visible = false;
  return {
    object: group, highlight, apexes, count: n,
    highlightIndex(i) {
      if (i < 0) { highlight.visible = false; return; }
      const p = vp.poses.subarray(5 * i, 5 * i + 5);
      frustumSegments(new THREE.Vector3(p[0], p[1], p[2]), p[3], p[4], depth * 1.15, tanH, tanV, hpos, 0);
      hgeo.setPositions(hpos);
      highlight.visible = true;
    },
  };
}

export function makePath(path, dash) {
  const group = new THREE.Group();
  const n = path.positions.length / 3;
  if (n < 1) return group;
  if (n >= 2) {
    const geo = new LineGeometry();
    geo.setPositions(path.positions);
    const m = lineMaterial({ linewidth: 1.5, color: new THREE.Color(C.PATH), transparent: true, opacity: 0.75,
      dashed: true, dashSize: dash, gapSize: 0.6 * dash });
    const line = new Line2(geo, m);
    line.computeLineDistances();
    group.add(line);
  }
  // The start (green) and the pass-through points (orange) that the collision-free search added.
  const pts = [], cols = [];
  for (let i = 0; i < n; i++) {
    if (i !== 0 && path.viewpoint[i] >= 0) continue;
    pts.push(...path.positions.subarray(3 * i, 3 * i + 3));
    cols.push(...linear(i === 0 ? '#3ecf8e' : '#ffb02e'));
  }
  if (pts.length) group.add(markers(new Float32Array(pts), new Float32Array(cols), 9, false));
  return group;
}

// Coloured by speed, or in one colour (`colour`, CSS) for one sortie of several.
export function makeTrajectory(tr, vmax, colour = null) {
  const group = new THREE.Group();
  const n = tr.positions.length / 3;
  if (n < 2) return { object: group, setProgress() {} };
  const col = new Float32Array(3 * n);
  const c = new THREE.Color();
  const solid = colour ? new THREE.Color(colour) : null;
  for (let i = 0; i < n; i++) {
    if (solid) c.copy(solid);
    else c.setRGB(...C.speedRgb(vmax > 0 ? tr.speed[i] / vmax : 0), THREE.SRGBColorSpace);
    col[3 * i] = c.r; col[3 * i + 1] = c.g; col[3 * i + 2] = c.b;
  }
  const geo = new LineGeometry();
  geo.setPositions(tr.positions);
  geo.setColors(col);
  // On the timeline, the part still to fly is faint and the part flown is drawn in full.
  const ahead = new Line2(geo, lineMaterial({ linewidth: 2, vertexColors: true, transparent: true, opacity: 0.22,
    depthWrite: false }));
  ahead.visible = false;
  const flownGeo = new LineGeometry();
  flownGeo.setPositions(tr.positions);
  flownGeo.setColors(col);
  const flown = new Line2(flownGeo, lineMaterial({ linewidth: 3, vertexColors: true }));
  group.add(ahead, flown);
  return {
    object: group,
    // `segments`: how many segments have been flown, or null when the whole flight is shown.
    setProgress(segments) {
      ahead.visible = segments !== null;
      flownGeo.instanceCount = segments === null ? n - 1 : Math.max(0, Math.min(n - 1, segments));
    },
  };
}

// The drone: a dot and its camera's frustum out to the camera's range, posed by setPose.
export function makeDrone(camera, dotRadius, colour = '#ffd23f') {
  const group = new THREE.Group();
  const tanH = Math.tan((camera.hfov_deg * Math.PI) / 360), tanV = Math.tan((camera.vfov_deg * Math.PI) / 360);
  const r = camera.max_range_m;
  // Built for pitch = yaw = 0 (forward +x, left +y, up +z) and turned by the pose.
  const apex = [0, 0, 0];
  const corners = [[r, r * tanH, r * tanV], [r, -r * tanH, r * tanV], [r, -r * tanH, -r * tanV], [r, r * tanH, -r * tanV]];
  const seg = [];
  for (let k = 0; k < 4; k++) seg.push(...apex, ...corners[k]);
  for (let k = 0; k < 4; k++) seg.push(...corners[k], ...corners[(k + 1) % 4]);
  const lineGeo = new THREE.BufferGeometry();
  lineGeo.setAttribute('position', new THREE.Float32BufferAttribute(seg, 3));
  group.add(new THREE.LineSegments(lineGeo, new THREE.LineBasicMaterial({ color: C.DRONE, transparent: true, opacity: 0.85 })));
  const faces = [];
  for (let k = 0; k < 4; k++) faces.push(...apex, ...corners[k], ...corners[(k + 1) % 4]);
  const faceGeo = new THREE.BufferGeometry();
  faceGeo.setAttribute('position', new THREE.Float32BufferAttribute(faces, 3));
  group.add(new THREE.Mesh(faceGeo, new THREE.MeshBasicMaterial({
    color: C.DRONE, transparent: true, opacity: 0.09, side: THREE.DoubleSide, depthWrite: false })));
  const body = new THREE.Mesh(new THREE.SphereGeometry(dotRadius, 20, 14), new THREE.MeshBasicMaterial({ color: colour }));
  group.add(body);
  return {
    object: group,
    setPose(p) {
      group.position.set(p.x, p.y, p.z);
      // Yaw about z, then pitch about the camera's left axis (looking up is positive pitch).
      group.rotation.set(0, -p.pitch, p.yaw, 'ZYX');
    },
  };
}
