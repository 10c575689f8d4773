// Pure functions of the viewer: decoding the report's viewer_data.js and building the vertex
// arrays of points, boxes and trails. No three.js and no DOM here, so that node's test runner
// checks them (viewer/test/data.test.mjs).

/** Bytes of a base64 string (atob in browsers, Buffer in node). */
export function decodeBase64(b64) {
  if (!b64) return new Uint8Array(0);
  if (typeof atob === 'function') {
    const s = atob(b64);
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
    return out;
  }
  return new Uint8Array(Buffer.from(b64, 'base64'));
}

/** Float32 little-endian array of a base64 string (the report writes x86 floats). */
export function decodeFloat32(b64) {
  const bytes = decodeBase64(b64);
  if (bytes.length % 4 !== 0) throw new Error('float32 data of ' + bytes.length + ' bytes');
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const out = new Float32Array(bytes.length / 4);
  for (let i = 0; i < out.length; ++i) out[i] = view.getFloat32(4 * i, true);
  return out;
}

// Nine samples of matplotlib's viridis, as report::Color::viridis (src/report/figure.cpp).
const VIRIDIS = [
  [0.267, 0.005, 0.329], [0.283, 0.141, 0.458], [0.254, 0.265, 0.530],
  [0.207, 0.372, 0.553], [0.164, 0.471, 0.558], [0.128, 0.567, 0.551],
  [0.135, 0.659, 0.518], [0.478, 0.821, 0.318], [0.993, 0.906, 0.144],
];

/** Viridis colour [r, g, b] in [0, 1] for t in [0, 1] (clamped; NaN gives the low end). */
export function viridis(t) {
  if (!Number.isFinite(t)) t = 0;
  t = Math.min(1, Math.max(0, t)) * (VIRIDIS.length - 1);
  const i = Math.min(Math.floor(t), VIRIDIS.length - 2);
  const f = t - i;
  return [0, 1, 2].map((k) => VIRIDIS[i][k] + f * (VIRIDIS[i + 1][k] - VIRIDIS[i][k]));
}

/** [r, g, b] in [0, 1] of "#rrggbb". */
export function hexToRgb(hex) {
  const v = parseInt(hex.slice(1), 16);
  return [((v >> 16) & 255) / 255, ((v >> 8) & 255) / 255, (v & 255) / 255];
}

/** sRGB component in [0, 1] to linear light (three.js expects vertex colours in linear). */
export function srgbToLinear(c) {
  return c <= 0.04045 ? c / 12.92 : Math.pow((c + 0.055) / 1.055, 2.4);
}

/** The same array with every component converted by srgbToLinear (in place). */
export function toLinear(rgb) {
  for (let i = 0; i < rgb.length; ++i) rgb[i] = srgbToLinear(rgb[i]);
  return rgb;
}

export const STATIC_RGB = [0.62, 0.64, 0.67];
export const DYNAMIC_RGB = [0.91, 0.27, 0.24];

/**
 * Per-point colours (Float32Array, rgb) of a map: by height over zRange, or by the static /
 * dynamic label (all static when the map has no labels).
 */
export function pointColors(positions, dynamic, mode, zRange) {
  const n = positions.length / 3;
  const out = new Float32Array(3 * n);
  const span = Math.max(zRange[1] - zRange[0], 1e-6);
  for (let i = 0; i < n; ++i) {
    const c = mode === 'height' ? viridis((positions[3 * i + 2] - zRange[0]) / span)
                                : (dynamic && dynamic[i] ? DYNAMIC_RGB : STATIC_RGB);
    out[3 * i] = c[0];
    out[3 * i + 1] = c[1];
    out[3 * i + 2] = c[2];
  }
  return out;
}

/** The 8 corners of box [x, y, z, l, w, h, yaw]: bottom face counter-clockwise, then top. */
export function boxCorners(x, y, z, l, w, h, yaw) {
  const c = Math.cos(yaw), s = Math.sin(yaw);
  const local = [[1, 1], [-1, 1], [-1, -1], [1, -1]];
  const out = [];
  for (const dz of [-0.5, 0.5]) {
    for (const [a, b] of local) {
      const px = 0.5 * a * l, py = 0.5 * b * w;
      out.push([x + c * px - s * py, y + s * px + c * py, z + dz * h]);
    }
  }
  return out;
}

// Corner pairs of the 12 edges, then the heading mark: a line across the front face's bottom
// to its top centre (the box x axis points to the front).
const EDGES = [[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4], [0, 4], [1, 5], [2, 6], [3, 7]];
export const SEGMENTS_PER_BOX = EDGES.length + 2;

/**
 * Line-segment vertices of every box of every frame, frame by frame, with per-vertex colour of
 * its id; `start[f]`, `count[f]` give the vertex range of frame f (for setDrawRange).
 * boxes[f] = [[id, class, x, y, z, l, w, h, yaw], ...].
 */
export function buildBoxSegments(boxes, idColor) {
  let total = 0;
  for (const frame of boxes) total += frame.length;
  const positions = new Float32Array(total * SEGMENTS_PER_BOX * 2 * 3);
  const colors = new Float32Array(positions.length);
  const start = [], count = [];
  let v = 0;
  const put = (p, rgb) => {
    positions.set(p, 3 * v);
    colors.set(rgb, 3 * v);
    ++v;
  };
  for (const frame of boxes) {
    start.push(v);
    for (const [id, , x, y, z, l, w, h, yaw] of frame) {
      const k = boxCorners(x, y, z, l, w, h, yaw);
      const rgb = idColor(id);
      for (const [a, b] of EDGES) {
        put(k[a], rgb);
        put(k[b], rgb);
      }
      const topFront = [0.5 * (k[4][0] + k[7][0]), 0.5 * (k[4][1] + k[7][1]), k[4][2]];
      put(k[0], rgb);
      put(topFront, rgb);
      put(k[3], rgb);
      put(topFront, rgb);
    }
    count.push(v - start[start.length - 1]);
  }
  return { positions, colors, start, count };
}

/**
 * Trail segments: for each id, the segment between its centres in consecutive frames f-1, f,
 * ordered by f. `upTo[f]` = number of vertices of the segments ending at or before frame f.
 */
export function buildTrails(boxes, idColor) {
  const last = new Map();  // id -> [frame, x, y, z]
  const segs = [];
  boxes.forEach((frame, f) => {
    for (const [id, , x, y, z] of frame) {
      const prev = last.get(id);
      if (prev && prev[0] === f - 1) segs.push([prev[1], prev[2], prev[3], x, y, z, id]);
      last.set(id, [f, x, y, z]);
    }
    segs.push(f);  // a frame marker
  });
  const n = segs.filter((s) => typeof s !== 'number').length;
  const positions = new Float32Array(n * 6);
  const colors = new Float32Array(n * 6);
  const upTo = [];
  let v = 0;
  for (const s of segs) {
    if (typeof s === 'number') {
      upTo.push(v);
      continue;
    }
    const rgb = idColor(s[6]);
    positions.set(s.slice(0, 6), 3 * v);
    colors.set([...rgb, ...rgb], 3 * v);
    v += 2;
  }
  return { positions, colors, upTo };
}

/** Axis-aligned bounds [min, max] of xyz float arrays; null when all are empty. */
export function bounds(arrays) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (const a of arrays) {
    for (let i = 0; i + 2 < a.length; i += 3) {
      for (let k = 0; k < 3; ++k) {
        lo[k] = Math.min(lo[k], a[i + k]);
        hi[k] = Math.max(hi[k], a[i + k]);
      }
    }
  }
  return lo[0] <= hi[0] ? [lo, hi] : null;
}
