// Colours: one distinct colour per subspace, a speed ramp, and the seen / unseen pair.

// Sixteen qualitative colours that stay apart on a dark background; beyond them the hue walks by
// the golden angle so that neighbouring indices still differ.
const QUALITATIVE = [
  '#4e9cf5', '#f5a524', '#3ecf8e', '#f25f9a', '#a78bfa', '#2dd4d4', '#f97316', '#c3e35b',
  '#e879f9', '#60a5fa', '#facc15', '#34d399', '#fb7185', '#818cf8', '#fdba74', '#5eead4',
];

export function subspaceColour(i) {
  if (i < 0) return '#8b929c';
  if (i < QUALITATIVE.length) return QUALITATIVE[i];
  const hue = (i * 137.508) % 360;
  return `hsl(${hue.toFixed(1)}, 72%, ${i % 2 ? 62 : 54}%)`;
}

// A sortie's trajectory and drone (a plan of several sorties): saturated colours that stand out
// from the subspaces' softer ones; past them the hue walks by the golden angle.
const SORTIES = ['#00e5ff', '#ff3df2', '#fff23d', '#7cff3d', '#ff8a00', '#9d8cff', '#ff5c5c', '#3dffc5'];
export function sortieColour(i) {
  if (i < SORTIES.length) return SORTIES[i];
  return `hsl(${((i * 137.508) % 360).toFixed(1)}, 100%, 60%)`;
}

export const SEEN = '#3ecf8e';
// Photos that see a point: none (red), one, two, three or more (green: what photogrammetry needs).
export const PHOTO_VIEWS = ['#ff4d4f', '#f97316', '#facc15', '#3ecf8e'];
export const PHOTO_MARK = '#ffd23f';  // a photo on the timeline
// Why no viewpoint sees a point, in UnseenCause order (pipeline/unseen_reasons.hpp): what a setting
// can fix is warm, what no flight can see is cool; a point the viewpoints see stays dim.
export const REASONS = ['#ff4d4f', '#facc15', '#f97316', '#c084fc', '#60a5fa', '#2dd4d4'];
export const REASON_SEEN = '#3b424c';
export const UNSEEN = '#ff4d4f';
export const NOT_YET = '#4a515c';
export const FORBIDDEN = '#c084fc';  // seen only from forbidden space (the airspace)
export const AIRSPACE = '#ff8a3d';   // the airspace's outlines
export const PATH = '#d9dde3';
export const JOINT = '#ffffff';
export const DRONE = '#ffffff';

// Low speed blue, cruising speed red (RdYlBu reversed); every stop is visible on the dark ground.
const RAMP = ['#4575b4', '#74add1', '#abd9e9', '#fee090', '#fdae61', '#f46d43', '#d73027'];

function hexToRgb(hex) {
  const n = parseInt(hex.slice(1), 16);
  return [((n >> 16) & 255) / 255, ((n >> 8) & 255) / 255, (n & 255) / 255];
}
const RAMP_RGB = RAMP.map(hexToRgb);

// The ramp's colour at u in [0, 1] as [r, g, b] in [0, 1].
export function speedRgb(u) {
  const x = Math.min(1, Math.max(0, u)) * (RAMP_RGB.length - 1);
  const i = Math.min(RAMP_RGB.length - 2, Math.floor(x));
  const f = x - i;
  const a = RAMP_RGB[i], b = RAMP_RGB[i + 1];
  return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f];
}

export function rampCss() {
  return `linear-gradient(to right, ${RAMP.join(', ')})`;
}

// A reconstructed point by its distance to the cloud: green within 0.15 m, yellow at 0.3 m, red
// from 0.5 m (the reconstruction benchmark's thresholds, docs/benchmark.md).
const ERROR_STOPS = [[0.0, '#3ecf8e'], [0.15, '#3ecf8e'], [0.3, '#facc15'], [0.5, '#ff4d4f']];
export function errorRgb(d) {
  for (let i = 1; i < ERROR_STOPS.length; i++) {
    const [d1, c1] = ERROR_STOPS[i];
    if (d <= d1) {
      const [d0, c0] = ERROR_STOPS[i - 1];
      const f = d1 > d0 ? (d - d0) / (d1 - d0) : 0;
      const a = hexToRgb(c0), b = hexToRgb(c1);
      return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f];
    }
  }
  return hexToRgb(ERROR_STOPS[ERROR_STOPS.length - 1][1]);
}
export const ERROR_KEY = 'linear-gradient(to right, #3ecf8e, #3ecf8e 30%, #facc15 60%, #ff4d4f)';
