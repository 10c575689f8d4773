// Screenshots of a written report (for the README): opens REPORT/index.html and
// REPORT/viewer.html from disk in headless Chromium (Debian's /usr/bin/chromium through
// playwright-core, network blocked) and saves index.png and viewer.png into OUT.
// Usage: node viewer/tools/screenshot.mjs REPORT_DIR OUT_DIR
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const [report, out] = process.argv.slice(2);
if (!report || !out) {
  console.error('usage: node screenshot.mjs REPORT_DIR OUT_DIR');
  process.exit(2);
}
fs.mkdirSync(out, { recursive: true });
const browser = await chromium.launch({
  executablePath: process.env.LIOTRACK_CHROMIUM || '/usr/bin/chromium',
  args: ['--use-gl=swiftshader', '--enable-unsafe-swiftshader', '--allow-file-access-from-files'],
});
try {
  const shoot = async (page_name, png, opts) => {
    const file = path.join(report, page_name);
    if (!fs.existsSync(file)) {
      console.error(`no ${file}: skipped`);
      return;
    }
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    await page.route(/^(?!file:)/, (route) => route.abort());
    await page.goto(pathToFileURL(file).href);
    await page.waitForTimeout(opts.wait);
    if (opts.middleFrame) {
      // The time slider to the middle of the sequence, so that tracked boxes show.
      await page.evaluate(() => {
        const slider = document.querySelector('input[type=range][max]:not([max="1"])');
        const sliders = [...document.querySelectorAll('input[type=range]')];
        const time = sliders.reduce((a, b) => (Number(b.max) > Number(a.max) ? b : a), slider || sliders[0]);
        if (!time) return;
        time.value = String(Math.round(Number(time.max) / 2));
        time.dispatchEvent(new Event('input', { bubbles: true }));
      });
      await page.waitForTimeout(1000);
    }
    await page.screenshot({ path: path.join(out, png), fullPage: opts.full });
    console.log(path.join(out, png));
  };
  await shoot('index.html', 'report.png', { wait: 500, full: false });
  await shoot('viewer.html', 'viewer.png', { wait: 3000, full: false, middleFrame: true });
} finally {
  await browser.close();
}
