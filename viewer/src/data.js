// The page's data block, written by fcplan (src/io/view_html.cpp). Large arrays arrive as
// {"dtype": "f32" | "i32" | "u32", "b64": "..."}: base64 of little-endian bytes, so that a
// 75,000-point cloud costs a few MB instead of a JSON list of numbers.

const TYPES = { f32: Float32Array, i32: Int32Array, u32: Uint32Array };

function decodeArray(a) {
  const T = TYPES[a.dtype];
  if (!T) throw new Error(`unknown array type "${a.dtype}"`);
  const bin = atob(a.b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  if (bytes.length % T.BYTES_PER_ELEMENT !== 0) throw new Error(`array of ${bytes.length} bytes is not ${a.dtype}`);
  return new T(bytes.buffer, 0, bytes.length / T.BYTES_PER_ELEMENT);
}

// Replaces every packed array in the parsed JSON by its typed array.
function decodeTree(v) {
  if (Array.isArray(v)) return v.map(decodeTree);
  if (v && typeof v === 'object') {
    if (typeof v.dtype === 'string' && typeof v.b64 === 'string') return decodeArray(v);
    const out = {};
    for (const [k, x] of Object.entries(v)) out[k] = decodeTree(x);
    return out;
  }
  return v;
}

const EMPTY_F32 = new Float32Array(0);
const EMPTY_I32 = new Int32Array(0);
const EMPTY_U32 = new Uint32Array(0);

// The plan with every part present (empty arrays for what the file lacks).
export function readPlanData(doc = document) {
  const el = doc.getElementById('fcplan-data');
  const text = el ? el.textContent.trim() : '';
  if (!text || text.startsWith('/*')) {
    throw new Error('This page is the viewer template without a plan: open a view.html written by fcplan.');
  }
  const d = decodeTree(JSON.parse(text));
  if (d.format !== 'fcplan-view') throw new Error('The data block is not an fcplan view (format field).');
  const cloud = d.cloud || {};
  const sk = d.skeleton || {};
  const vp = d.viewpoints || {};
  const path = d.path || {};
  const tr = d.trajectory || {};
  const rec = d.reconstruction || {};
  const air = d.airspace || {};
  const ph = d.photos || {};
  const trajectory = (t) => ({
    t: t.t_s || EMPTY_F32,
    positions: t.positions || EMPTY_F32,
    pitch: t.pitch || EMPTY_F32,
    yaw: t.yaw || EMPTY_F32,
    speed: t.speed_mps || EMPTY_F32,
  });
  return {
    title: d.title || 'fcplan plan',
    subtitle: d.subtitle || '',
    camera: { hfov_deg: 75, vfov_deg: 55, max_range_m: 10, ...(d.camera || {}) },
    report: d.report || {},
    cloud: {
      positions: cloud.positions || EMPTY_F32,
      subspace: cloud.subspace || null,
      firstSeen: cloud.first_seen_s || null,
      photoViews: cloud.photo_views || null,  // per point: photos that see it (null = unknown)
      unseenReason: cloud.unseen_reason || null,  // per point: why no viewpoint sees it (255: seen)
      reasonNames: cloud.unseen_reason_names || [],
      airspaceOnly: air.only_points || EMPTY_U32,  // seen only from forbidden space
    },
    airspace: { edges: air.edges || EMPTY_F32 },  // the limits' outlines, pairs of ends
    skeleton: {
      vertices: sk.vertices || EMPTY_F32,
      edges: sk.edges || EMPTY_U32,
      joints: sk.joints || EMPTY_U32,
      branch: sk.branch || null,
    },
    viewpoints: {
      poses: vp.poses || EMPTY_F32,  // x, y, z, pitch, yaw per viewpoint
      subspace: vp.subspace || EMPTY_I32,
      seen: vp.seen_points || null,
    },
    path: { positions: path.positions || EMPTY_F32, viewpoint: path.viewpoint || EMPTY_I32 },
    reconstruction: { positions: rec.positions || EMPTY_F32, error: rec.error_m || null },
    photos: { t: ph.t_s || EMPTY_F32, positions: ph.positions || EMPTY_F32 },  // the photo schedule
    trajectory: trajectory(tr),
    // A plan of several sorties: each with its trajectory, times on the mission's timeline (from the
    // first take-off); empty for a single flight.
    sorties: (d.sorties || []).map((s) => ({
      id: s.id, drone: s.drone, start: s.start_s, duration: s.duration_s, trajectory: trajectory(s.trajectory || {}),
    })),
  };
}
