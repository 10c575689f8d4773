// Browser test of the run report: writes the synthetic sample report, opens index.html and
// viewer.html from disk (file://) in headless Chromium (Debian's /usr/bin/chromium through
// playwright-core; no browser is downloaded) with the network blocked, and checks:
//   - no console error, no page error, no request other than file://;
//   - index.html: every section of summary.json is there, every <img> decoded;
//   - viewer.html: WebGL (SwiftShader) draws: the canvas is not blank, hiding every layer blanks
//     it, the boxes alone draw their ids' colours, moving the slider changes the boxes;
// and saves screenshots (index.png, viewer.png) next to the report.
// Usage: node browser_test.mjs --sample REPORT_SAMPLE_EXE --viewer-script BUNDLE.js --out DIR
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import zlib from 'node:zlib';
import { chromium } from 'playwright-core';

const args = Object.fromEntries(process.argv.slice(2).reduce((acc, a, i, all) => {
  if (a.startsWith('--')) acc.push([a.slice(2), all[i + 1]]);
  return acc;
}, []));
const chromiumPath = process.env.LIOTRACK_CHROMIUM || '/usr/bin/chromium';
const failures = [];
const pageErrors = [];  // every page's console errors, printed when the test stops on an exception
let passed = 0;
const check = (ok, what) => {
  if (ok) ++passed;
  else failures.push(what);
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
};
const finish = () => {
  console.log(`${passed} passed, ${failures.length} failed`);
  process.exit(failures.length ? 1 : 0);
};
setTimeout(() => { failures.push('timed out after 240 s'); finish(); }, 240000).unref();

/** RGBA pixels of an 8-bit, non-interlaced PNG (what Chromium's screenshots are). */
function decodePng(buf) {
  let pos = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('ascii', pos + 4, pos + 8);
    const body = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      if (body[8] !== 8 || body[12] !== 0) throw new Error('PNG: only 8-bit non-interlaced');
      channels = { 2: 3, 6: 4 }[body[9]];
      if (!channels) throw new Error('PNG: colour type ' + body[9]);
    } else if (type === 'IDAT') {
      idat.push(body);
    }
    pos += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const out = Buffer.alloc(width * height * 4);
  const prev = Buffer.alloc(stride), cur = Buffer.alloc(stride);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    raw.copy(cur, 0, y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; ++i) {
      const a = i >= channels ? cur[i - channels] : 0, b = prev[i], c = i >= channels ? prev[i - channels] : 0;
      const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
      const pred = [0, a, b, (a + b) >> 1, pa <= pb && pa <= pc ? a : pb <= pc ? b : c][filter];
      cur[i] = (cur[i] + pred) & 255;
    }
    for (let x = 0; x < width; ++x) {
      for (let k = 0; k < 3; ++k) out[4 * (y * width + x) + k] = cur[channels * x + k];
      out[4 * (y * width + x) + 3] = channels === 4 ? cur[channels * x + 3] : 255;
    }
    cur.copy(prev);
  }
  return { width, height, data: out };
}

/** Pixels that differ from the background (r, g, b) by more than 24 in sum, and colour counts. */
function pixelStats(png, bg) {
  let ink = 0;
  const colours = new Map();
  for (let i = 0; i < png.data.length; i += 4) {
    const r = png.data[i], g = png.data[i + 1], b = png.data[i + 2];
    if (Math.abs(r - bg[0]) + Math.abs(g - bg[1]) + Math.abs(b - bg[2]) > 24) ++ink;
    const key = (r << 16) | (g << 8) | b;
    colours.set(key, (colours.get(key) || 0) + 1);
  }
  return { ink, fraction: ink / (png.width * png.height), colours };
}

/**
 * Pixels drawn in "#rrggbb" over the background: antialiased lines blend the colour c with the
 * background b, p = b + s (c - b) for a coverage s; a pixel counts when s >= 0.35 and p lies
 * within 20 (Euclidean, 8-bit) of that blend.
 */
function countBlended(stats, hex, bg) {
  const v = parseInt(hex.slice(1), 16);
  const e = [(v >> 16) - bg[0], ((v >> 8) & 255) - bg[1], (v & 255) - bg[2]];
  const ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
  let n = 0;
  for (const [key, count] of stats.colours) {
    const d = [(key >> 16) - bg[0], ((key >> 8) & 255) - bg[1], (key & 255) - bg[2]];
    const s = (d[0] * e[0] + d[1] * e[1] + d[2] * e[2]) / ee;
    const r = Math.hypot(d[0] - s * e[0], d[1] - s * e[1], d[2] - s * e[2]);
    if (s >= 0.35 && s <= 1.1 && r <= 20) n += count;
  }
  return n;
}

async function main() {
  for (const [flag, file] of [['--sample', args.sample], ['--viewer-script', args['viewer-script']],
    ['chromium', chromiumPath]]) {
    if (!file || !fs.existsSync(file)) {
      check(false, `${flag} ${file}: not found` + (flag === 'chromium'
        ? ' (install it: LIOTRACK_SETUP_EXTRA=browser scripts/setup.sh)'
        : flag === '--viewer-script' ? ' (the viewer bundle: scripts/setup_viewer.sh)' : ''));
      return finish();
    }
  }
  const out = path.resolve(args.out);
  const reportDir = path.join(out, 'report');
  fs.rmSync(out, { recursive: true, force: true });
  fs.mkdirSync(out, { recursive: true });
  const gen = spawnSync(args.sample, [reportDir, args['viewer-script']], { encoding: 'utf8' });
  check(gen.status === 0, 'the sample report is written' + (gen.status ? ': ' + gen.stderr : ''));
  if (gen.status !== 0) return finish();
  const summary = JSON.parse(fs.readFileSync(path.join(reportDir, 'summary.json'), 'utf8'));

  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'liotrack-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath: chromiumPath,
    headless: true,
    viewport: { width: 1280, height: 800 },
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run', '--disable-quic', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  try {
    const network = [];
    await context.route('**/*', (route) => {
      const url = route.request().url();
      if (url.startsWith('file:')) return route.continue();
      network.push(url);
      return route.abort();
    });
    const open = async (file) => {
      const page = await context.newPage();
      page.setDefaultTimeout(60000);
      const errors = [];
      const note = (e) => { errors.push(e); pageErrors.push(file + ': ' + e); };
      page.on('console', (m) => { if (m.type() === 'error') note('console: ' + m.text()); });
      page.on('pageerror', (e) => note('page error: ' + e.message));
      page.on('requestfailed', (r) => note('request failed: ' + r.url()));
      await page.goto(pathToFileURL(path.join(reportDir, file)).href, { waitUntil: 'load' });
      return { page, errors };
    };

    // The report page.
    const index = await open('index.html');
    const sections = await index.page.$$eval('section[id]', (s) => s.map((e) => e.id));
    check(summary.sections.every((id) => sections.includes(id)), `index.html has every section (${summary.sections})`);
    const images = await index.page.$$eval('img', (imgs) => imgs.map((i) => [i.getAttribute('src'), i.complete && i.naturalWidth > 0]));
    check(images.length === summary.images.filter((i) => i.endsWith('.png')).length, `index.html shows ${images.length} figures`);
    check(images.every(([, ok]) => ok), 'every figure decodes: ' + images.filter(([, ok]) => !ok).map(([s]) => s));
    await index.page.screenshot({ path: path.join(out, 'index.png'), fullPage: true });
    check(index.errors.length === 0, 'index.html: no console errors ' + index.errors.join('; '));

    // The viewer page.
    const viewer = await open('viewer.html');
    await viewer.page.waitForFunction(() => window.liotrackViewer && 'ready' in window.liotrackViewer, null, { timeout: 30000 });
    const ready = await viewer.page.evaluate(() => window.liotrackViewer.ready || window.liotrackViewer.error);
    check(ready === true, 'the viewer starts (WebGL through SwiftShader): ' + ready);
    if (ready !== true) return;
    const renderer = await viewer.page.evaluate(() => {
      const gl = window.liotrackViewer.canvas.getContext('webgl2');
      const ext = gl && gl.getExtension('WEBGL_debug_renderer_info');
      return gl ? gl.getParameter(ext ? ext.UNMASKED_RENDERER_WEBGL : gl.RENDERER) : 'none';
    });
    console.log('     WebGL renderer: ' + renderer);
    const bg = [0x14, 0x16, 0x1a];
    const shot = async () => {
      await viewer.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      return pixelStats(decodePng(await viewer.page.locator('canvas').screenshot()), bg);
    };
    // The canvas alone: the panel and the id labels are HTML over it.
    const hideUi = await viewer.page.addStyleTag({ content: '.lv-panel,.lv-time,.lv-labels{visibility:hidden}' });
    const layers = await viewer.page.evaluate(() => window.liotrackViewer.layers());
    check(['map_after', 'map_before', 'estimate', 'ground_truth', 'boxes', 'ids', 'trails'].every((l) => layers.includes(l)),
      'the viewer has every layer: ' + layers);
    await viewer.page.evaluate(() => window.liotrackViewer.setFrame(100));
    const full = await shot();
    check(full.fraction > 0.05 && full.colours.size > 50,
      `the canvas is drawn: ${(100 * full.fraction).toFixed(1)} % non-background pixels, ${full.colours.size} colours`);
    await viewer.page.evaluate((ls) => ls.forEach((l) => window.liotrackViewer.setLayer(l, false)), layers);
    const blank = await shot();
    check(blank.ink === 0, `every layer hidden: a blank canvas (${blank.ink} pixels drawn)`);
    await viewer.page.evaluate(() => window.liotrackViewer.setLayer('boxes', true));
    const boxes = await shot();
    const ids = summary.tracking.index_map;
    const drawn = ids.map((e) => countBlended(boxes, e.color, bg));
    check(boxes.ink > 200 && drawn.every((n) => n > 20),
      `the boxes alone draw each id's colour (${ids.map((e, i) => e.id + ': ' + drawn[i]).join(', ')} px)`);
    await viewer.page.evaluate(() => window.liotrackViewer.setFrame(10));
    const moved = await shot();
    const stats = await viewer.page.evaluate(() => window.liotrackViewer.stats());
    check(moved.ink > 200 && JSON.stringify([...moved.colours]) !== JSON.stringify([...boxes.colours]),
      'the time slider moves the boxes');
    check(stats.boxes === 5, `frame 10 has the 5 boxes of the input (${stats.boxes})`);
    await viewer.page.evaluate((ls) => ls.forEach((l) => window.liotrackViewer.setLayer(l, true)), layers);
    await viewer.page.evaluate(() => window.liotrackViewer.setLayer('map_before', false));
    const heights = await shot();
    await viewer.page.evaluate(() => window.liotrackViewer.setColorMode('label'));
    const labels = await shot();
    check(countBlended(heights, '#fde725', bg) > 10 * Math.max(1, countBlended(labels, '#fde725', bg)),
      'colour by label replaces the height colours (fewer viridis-yellow pixels)');
    await hideUi.evaluate((e) => e.remove());
    // Orbit and zoom with the mouse, as a person would (OrbitControls on the label layer).
    const page = viewer.page;
    const before = decodePng(await page.screenshot());
    await page.mouse.move(800, 420);
    await page.mouse.down();
    await page.mouse.move(900, 380, { steps: 8 });
    await page.mouse.up();
    await page.mouse.wheel(0, -400);
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const after = decodePng(await page.screenshot());
    let changed = 0;
    for (let i = 0; i < before.data.length; i += 4) {
      if (Math.abs(before.data[i] - after.data[i]) + Math.abs(before.data[i + 1] - after.data[i + 1]) > 30) ++changed;
    }
    check(changed > 0.02 * before.width * before.height,
      `dragging and scrolling moves the camera (${(100 * changed / (before.width * before.height)).toFixed(1)} % of pixels changed)`);
    // The label renderer hides the elements when it draws, on the next animation frame.
    await page.evaluate(() => {
      window.liotrackViewer.setLayer('ids', false);
      return new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    });
    const hiddenLabels = await page.$$eval('.lv-id', (l) => l.filter((e) => getComputedStyle(e).display !== 'none').length);
    check(hiddenLabels === 0, `the ids layer hides the labels (${hiddenLabels} left)`);
    await page.evaluate(() => window.liotrackViewer.setLayer('ids', true));
    await page.click('text=Reset view');
    await viewer.page.evaluate(() => { window.liotrackViewer.setColorMode('height'); window.liotrackViewer.setFrame(100); });
    await viewer.page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    await viewer.page.screenshot({ path: path.join(out, 'viewer.png') });
    const labelCount = await viewer.page.$$eval('.lv-id', (l) => l.filter((e) => e.textContent && e.parentElement &&
      getComputedStyle(e).display !== 'none').length);
    check(labelCount >= 5, `the ids are labelled (${labelCount} labels)`);
    check(viewer.errors.length === 0, 'viewer.html: no console errors ' + viewer.errors.join('; '));
    check(network.length === 0, 'no request left the disk ' + network.join(' '));
  } finally {
    await context.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
  }
  console.log('     screenshots: ' + path.join(out, 'index.png') + ', ' + path.join(out, 'viewer.png'));
}

main().then(finish, (e) => {
  failures.push(String(e && e.stack || e));
  console.log('FAIL ' + e);
  for (const m of pageErrors) console.log('     ' + m);
  finish();
});
