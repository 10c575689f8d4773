// The viewer's pure functions against hand-computed values (node --test).
import assert from 'node:assert/strict';
import test from 'node:test';
import {
  bounds, boxCorners, buildBoxSegments, buildTrails, decodeBase64, decodeFloat32, hexToRgb, pointColors,
  SEGMENTS_PER_BOX, srgbToLinear, toLinear, viridis, DYNAMIC_RGB, STATIC_RGB,
} from '../src/data.js';

const close = (a, b, tol, what) => assert.ok(Math.abs(a - b) <= tol, `${what}: ${a} vs ${b}`);

test('base64 and float32 little endian', () => {
  assert.deepEqual([...decodeBase64('AQID')], [1, 2, 3]);
  assert.deepEqual([...decodeBase64('AQI=')], [1, 2]);
  // 1.0f = 00 00 80 3f, -2.5f = 00 00 20 c0 (little endian)
  const b64 = Buffer.from([0, 0, 0x80, 0x3f, 0, 0, 0x20, 0xc0]).toString('base64');
  assert.deepEqual([...decodeFloat32(b64)], [1.0, -2.5]);
  assert.equal(decodeFloat32('').length, 0);
  assert.throws(() => decodeFloat32('AQID'));  // 3 bytes is not a float array
});

test('viridis matches report::Color::viridis', () => {
  assert.deepEqual(viridis(0), [0.267, 0.005, 0.329]);
  assert.deepEqual(viridis(1), [0.993, 0.906, 0.144]);
  assert.deepEqual(viridis(7), viridis(1));
  assert.deepEqual(viridis(NaN), viridis(0));
  // t = 1/16 is half way between samples 0 and 1 (9 samples, 8 intervals)
  const c = viridis(1 / 16);
  close(c[0], 0.275, 1e-12, 'r');
  close(c[2], 0.3935, 1e-12, 'b');
});

test('point colours by height and by label', () => {
  const pos = new Float32Array([0, 0, 0, 0, 0, 10, 0, 0, 5]);
  const h = pointColors(pos, null, 'height', [0, 10]);
  assert.deepEqual([...h.slice(0, 3)].map((v) => +v.toFixed(3)), [0.267, 0.005, 0.329]);
  assert.deepEqual([...h.slice(3, 6)].map((v) => +v.toFixed(3)), [0.993, 0.906, 0.144]);
  const l = pointColors(pos, new Uint8Array([0, 1, 0]), 'label', [0, 10]);
  assert.deepEqual([...l.slice(3, 6)].map((v) => +v.toFixed(3)), DYNAMIC_RGB);
  assert.deepEqual([...l.slice(6, 9)].map((v) => +v.toFixed(3)), STATIC_RGB);
  const none = pointColors(pos, null, 'label', [0, 10]);  // no labels: all static
  assert.deepEqual([...none.slice(3, 6)].map((v) => +v.toFixed(3)), STATIC_RGB);
  assert.deepEqual(hexToRgb('#ff8000'), [1, 128 / 255, 0]);
});

test('box corners by hand', () => {
  // l = 4 along x, w = 2, h = 2 at (10, 0, 1), yaw 90 deg: the length now runs along y.
  const k = boxCorners(10, 0, 1, 4, 2, 2, Math.PI / 2);
  const want = [[9, 2, 0], [9, -2, 0], [11, -2, 0], [11, 2, 0], [9, 2, 2], [9, -2, 2], [11, -2, 2], [11, 2, 2]];
  k.forEach((p, i) => p.forEach((v, j) => close(v, want[i][j], 1e-12, `corner ${i}`)));
});

test('box segments: ranges per frame and id colours', () => {
  const boxes = [
    [[1, 1, 0, 0, 0, 2, 2, 2, 0], [2, 1, 5, 0, 0, 2, 2, 2, 0]],
    [],
    [[1, 1, 1, 0, 0, 2, 2, 2, 0]],
  ];
  const red = [1, 0, 0], green = [0, 1, 0];
  const s = buildBoxSegments(boxes, (id) => (id === 1 ? red : green));
  const perBox = 2 * SEGMENTS_PER_BOX;
  assert.deepEqual(s.start, [0, 2 * perBox, 2 * perBox]);
  assert.deepEqual(s.count, [2 * perBox, 0, perBox]);
  assert.equal(s.positions.length, 3 * 3 * perBox);
  assert.deepEqual([...s.colors.slice(3 * perBox, 3 * perBox + 3)], green);  // second box
  // Every vertex of the first box lies on its surface: |x| = 1 or |y| = 1 or |z| = 1.
  for (let v = 0; v < perBox; ++v) {
    const [x, y, z] = s.positions.slice(3 * v, 3 * v + 3);
    assert.ok(Math.abs(x) <= 1 + 1e-6 && Math.abs(y) <= 1 + 1e-6 && Math.abs(z) <= 1 + 1e-6);
    assert.ok([x, y, z].some((c) => Math.abs(Math.abs(c) - 1) < 1e-6));
  }
});

test('trails join consecutive frames of an id only', () => {
  const boxes = [
    [[1, 0, 0, 0, 0], [2, 0, 0, 5, 0]],
    [[1, 0, 1, 0, 0]],
    [[1, 0, 2, 0, 0], [2, 0, 2, 5, 0]],  // id 2 skipped frame 1: no segment 0 -> 2
  ];
  const t = buildTrails(boxes, () => [1, 1, 1]);
  assert.deepEqual(t.upTo, [0, 2, 4]);
  assert.deepEqual([...t.positions], [0, 0, 0, 1, 0, 0, 1, 0, 0, 2, 0, 0]);
});

test('bounds', () => {
  assert.equal(bounds([new Float32Array(0)]), null);
  assert.deepEqual(bounds([new Float32Array([1, 2, 3, -1, 5, 0]), new Float32Array([0, 0, 9])]),
    [[-1, 0, 0], [1, 5, 9]]);
});

test('sRGB to linear', () => {
  assert.equal(srgbToLinear(0), 0);
  close(srgbToLinear(1), 1, 1e-12, '1');
  close(srgbToLinear(0.04045), 0.04045 / 12.92, 1e-12, 'knee');
  close(srgbToLinear(0.5), 0.21404114048223255, 1e-12, '0.5');  // ((0.5 + 0.055) / 1.055)^2.4
  assert.deepEqual([...toLinear(new Float32Array([0, 1]))], [0, 1]);
});
