// node web/screenshot.mjs PAGE.html OUT.png [FRAME]: opens a clearance page
// in headless Chromium, moves the timeline to FRAME (default: the frame of
// least clearance, else the middle one), and saves a screenshot. Exits
// non-zero, saying why, if the page reports an error or the picture is blank.
import { launch, openPage, screenshot } from './browser.mjs';

const [page_file, out, frame_arg] = process.argv.slice(2);
if (!page_file || !out) {
  console.error('usage: node web/screenshot.mjs PAGE.html OUT.png [FRAME]');
  process.exit(2);
}
const browser = await launch();
try {
  const { page, errors } = await openPage(browser, page_file);
  if (errors.length) throw new Error(`${page_file}: ${errors.join('; ')}`);
  await page.evaluate((frame) => {
    const v = window.clearanceViewer;
    if (v.kind !== 'simulation') return;
    if (frame !== null) {
      v.setFrame(frame);
      return;
    }
    // The frame where the closest pair of any class is closest.
    let best = Math.floor(v.frameCount() / 2);
    let least = Infinity;
    for (let i = 0; i < v.frameCount(); ++i) {
      v.setFrame(i);
      for (const d of Object.values(v.distances())) {
        if (d !== null && d < least) {
          least = d;
          best = i;
        }
      }
    }
    v.setFrame(best);
  }, frame_arg === undefined ? null : Number(frame_arg));
  const { variance } = await screenshot(page, out);
  if (!(variance > 1)) throw new Error(`${out}: blank screenshot (grey-level variance ${variance})`);
  console.log(`screenshot.mjs: ${out} (grey-level variance ${variance.toFixed(0)})`);
} finally {
  await browser.close();
}
