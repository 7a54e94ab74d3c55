// The side panel: the report's key figures, the computation time per stage, the layer switches
// and the legend.
import * as C from './colours.js';

const $ = (id) => document.getElementById(id);

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k === 'style') e.style.cssText = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

const num = (v) => typeof v === 'number' && Number.isFinite(v);
export function fmt(v, digits = 1, unit = '') {
  if (!num(v)) return '\u2013';
  return v.toLocaleString('en-US', { minimumFractionDigits: digits, maximumFractionDigits: digits }) + (unit ? `\u202f${unit}` : '');
}
function fmtMs(ms) {
  if (!num(ms)) return '\u2013';
  return ms >= 10000 ? fmt(ms / 1000, 1, 's') : fmt(ms, ms < 10 ? 1 : 0, 'ms');
}

// The report's figures, with what the page itself knows (counts, flight time) where the report
// has nothing.
export function fillFigures(report, fallback) {
  const m = report.metrics || {}, c = report.counts || {};
  const rows = [
    ['Trajectory coverage', fmt(m.trajectory_coverage, 2, '%'), true],
    ['Viewpoint coverage', fmt(m.viewpoint_coverage, 2, '%')],
    ['Path length', fmt(m.path_length_m ?? fallback.pathLength, 1, 'm'), true],
    ['Flight time', fmt(m.execution_time_s ?? fallback.flightTime, 1, 's'), true],
    ['Min clearance', fmt(m.min_clearance_m, 2, 'm')],
    ['Points', fmt(c.points ?? fallback.points, 0)],
    ['Subspaces', fmt(c.subspaces ?? fallback.subspaces, 0)],
    ['Viewpoints', fmt(c.viewpoints ?? fallback.viewpoints, 0)],
  ];
  if (num(m.unsafe_samples) && m.unsafe_samples > 0) rows.push(['Unsafe samples', fmt(m.unsafe_samples, 0)]);
  // A plan of several sorties: how many, the sum of their flights and when the last drone lands.
  if (fallback.sorties) {
    const so = fallback.sorties;
    const total = so.reduce((t, x) => t + x.duration, 0);
    const makespan = Math.max(...so.map((x) => x.start + x.duration));
    rows.splice(3, 1, ['Sorties', fmt(so.length, 0), true], ['Total flight', fmt(total, 1, 's'), true],
      ['Makespan', fmt(makespan, 1, 's'), true]);
  }
  // `fcplan export`'s estimate of the mission as flown, beside the trajectory's flight time.
  const names = { qgc: 'QGC', wpml: 'DJI', kml: 'KML' };
  let at = 4;  // after the flight time
  for (const e of (report.mission && report.mission.exports) || []) {
    if (e.format === 'kml') continue;
    rows.splice(at++, 0, [`Mission, ${report.mission.mode} (${names[e.format] || e.format})`, fmt(e.estimated_flight_s, 0, 's')]);
  }
  const dl = $('figures');
  dl.replaceChildren();
  for (const [name, value, big] of rows) {
    dl.append(el('dt', {}, name), el('dd', big ? { class: 'big' } : {}, value));
  }
}

// Stage times as bars; "cloud to path" is the paper's computation time (BENCHMARK.md).
export function fillTimings(report) {
  const t = report.timings_ms || {};
  const stages = [['decomposition', 'decomposition'], ['viewpoints', 'viewpoints'], ['planning', 'path planning'],
    ['trajectory', 'trajectory']];
  const present = stages.filter(([k]) => num(t[k]));
  const box = $('timings');
  box.replaceChildren();
  if (!present.length && !num(t.path_total)) {
    $('timing-section').hidden = true;
    return;
  }
  const max = Math.max(...present.map(([k]) => t[k]), num(t.path_total) ? t.path_total : 0, 1e-9);
  const row = (name, ms, cls = '') => box.append(el('div', { class: `timing ${cls}` }, el('span', { class: 'name' }, name),
    el('div', { class: 'bar' }, el('div', { style: `width:${(100 * ms) / max}%` })), el('span', { class: 'ms' }, fmtMs(ms))));
  for (const [k, name] of present) row(name, t[k]);
  if (num(t.path_total)) row('cloud \u2192 path', t.path_total, 'total');
}

// One switch per layer; `layers` is [{id, name, count, key (CSS background), visible}].
export function fillLayers(layers, onToggle) {
  const box = $('layers');
  box.replaceChildren();
  for (const L of layers) {
    const input = el('input', { type: 'checkbox', id: `layer-${L.id}`, 'data-layer': L.id });
    input.checked = L.visible && L.count > 0;
    input.disabled = L.count === 0;
    input.addEventListener('change', () => onToggle(L.id, input.checked));
    const label = el('label', { for: `layer-${L.id}`, class: L.count === 0 ? 'absent' : '' }, input,
      el('span', { class: 'key', style: `background:${L.key}` }), L.name, el('span', { class: 'count' }, L.countText ?? fmt(L.count, 0)));
    box.append(label);
  }
}

function swatch(colour) {
  return el('span', { class: 'sw', style: `background:${colour}` });
}

export function fillLegend({ mode, subspaces, vmax, hasSkeleton, hasTimeline, hasPath, hasTrajectory, hasForbidden,
  photos = 0, hasPhotoViews = false, reasonCounts = null, reasonNames = [], sorties = [] }) {
  const box = $('legend');
  box.replaceChildren();
  if (mode === 'reasons' && reasonCounts) {
    box.append(el('div', {}, 'Why no viewpoint sees a point'));
    reasonNames.forEach((name, k) => box.append(el('div', { class: 'row' }, swatch(C.REASONS[k]),
      `${name.replace(/_/g, ' ')} (${fmt(reasonCounts[k], 0)})`)));
    box.append(el('div', { class: 'row' }, swatch(C.REASON_SEEN), 'seen by a viewpoint'));
  } else if (mode === 'photos' && hasPhotoViews) {
    box.append(el('div', {}, `Photos that see a point (of ${photos})`));
    ['none', '1', '2', '3 or more'].forEach((label, k) => box.append(el('div', { class: 'row' }, swatch(C.PHOTO_VIEWS[k]), label)));
  } else if (mode === 'seen') {
    box.append(el('div', { class: 'row' }, swatch(C.SEEN), 'seen by the flight'));
    box.append(el('div', { class: 'row' }, swatch(C.UNSEEN), 'never seen'));
    if (hasForbidden) box.append(el('div', { class: 'row' }, swatch(C.FORBIDDEN), 'seen only from forbidden airspace'));
  } else if (subspaces > 0) {
    box.append(el('div', {}, `Subspaces (${subspaces})`));
    const grid = el('div', { class: 'swatches' });
    const shown = Math.min(subspaces, 32);
    for (let i = 0; i < shown; i++) grid.append(el('span', {}, swatch(C.subspaceColour(i)), String(i)));
    box.append(grid);
    if (subspaces > shown) box.append(el('div', { class: 'sub' }, `and ${subspaces - shown} more`));
  } else {
    box.append(el('div', { class: 'row' }, swatch(C.subspaceColour(-1)), 'cloud (no decomposition in the plan)'));
  }
  if (hasTimeline && mode !== 'photos' && mode !== 'reasons') box.append(el('div', { class: 'row' }, swatch(C.NOT_YET), 'not seen yet (timeline)'));
  if (photos > 0) box.append(el('div', { class: 'row' }, el('span', { class: 'sw', style: `background:${C.PHOTO_MARK};width:3px` }),
    `photo (${photos}, ticks under the timeline)`));
  if (hasSkeleton) {
    box.append(el('div', { class: 'row' }, el('span', { class: 'sw', style: 'background:#fff;border-radius:50%;border:2px solid #555' }),
      'skeleton joint'));
  }
  if (hasPath) {
    box.append(el('div', { class: 'row' }, el('span', { class: 'sw', style: 'background:#3ecf8e;border-radius:50%' }), 'start'));
    box.append(el('div', { class: 'row' }, el('span', { class: 'sw', style: 'background:#ffb02e;border-radius:50%' }),
      'pass-through point'));
  }
  if (sorties.length > 0) {
    // Each sortie's colour, its drone, and when it flies on the timeline.
    box.append(el('div', { class: 'sub' }, `Sorties (${sorties.length})`));
    for (const so of sorties) {
      box.append(el('div', { class: 'row sortie', 'data-sortie': String(so.id) }, swatch(so.colour),
        `sortie ${String(so.id).padStart(2, '0')} \u00b7 drone ${so.drone} \u00b7 ${fmt(so.duration, 1, 's')}` +
        ` from ${fmt(so.start, 1, 's')}`));
    }
  } else if (hasTrajectory) {
    box.append(el('div', { class: 'sub' }, 'Trajectory speed'));
    box.append(el('div', { class: 'ramp', style: `background:${C.rampCss()}` }));
    box.append(el('div', { class: 'ramp-labels' }, el('span', {}, '0'), el('span', {}, fmt(vmax / 2, 1)),
      el('span', {}, fmt(vmax, 1, 'm/s'))));
  }
}

const deg = (r) => (r * 180) / Math.PI;
export function viewpointTooltip(i, pose, subspace, seen) {
  const [x, y, z, pitch, yaw] = pose;
  return `<b>Viewpoint ${i}</b> &middot; <span class="sw" style="background:${C.subspaceColour(subspace)}"></span>subspace ${subspace}<br>` +
    `x ${fmt(x, 2)} &nbsp;y ${fmt(y, 2)} &nbsp;z ${fmt(z, 2)} m<br>` +
    `pitch ${fmt(deg(pitch), 1)}&deg; &nbsp;yaw ${fmt(deg(yaw), 1)}&deg;<br>` +
    (seen ? `sees <b>${fmt(seen[i], 0)}</b> points` : 'points seen: not recorded');
}
