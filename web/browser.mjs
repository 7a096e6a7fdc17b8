// Opens clearance's pages in Debian's headless Chromium (playwright-core as
// the driver; no downloaded browser), for the browser tests and for the main
// job's screenshot. WebGL runs on SwiftShader, Chromium's CPU renderer, so no
// GPU is needed.
import { existsSync } from 'node:fs';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

/** Debian's Chromium, or $CHROMIUM. */
export function chromiumPath() {
  const candidates = [process.env.CHROMIUM, '/usr/bin/chromium', '/usr/bin/chromium-browser'].filter(Boolean);
  const found = candidates.find((p) => existsSync(p));
  if (!found) throw new Error(`no Chromium at ${candidates.join(', ')} (apt-get install chromium, or set CHROMIUM)`);
  return found;
}

export async function launch() {
  return chromium.launch({
    executablePath: chromiumPath(),
    // --no-sandbox: CI runs as root, where Chromium's sandbox refuses to start.
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-sandbox'],
  });
}

/**
 * Opens `file` (a path) in a new page of `browser` and waits until the page
 * says it is ready. Returns {page, errors, requests}: console errors and page
 * errors seen, and every URL the page requested other than itself.
 */
export async function openPage(browser, file, { width = 1400, height = 800, timeoutMs = 60000 } = {}) {
  const page = await browser.newPage({ viewport: { width, height } });
  const url = pathToFileURL(file).href;
  const errors = [];
  const requests = [];
  page.on('console', (message) => {
    if (message.type() === 'error') errors.push(`console: ${message.text()}`);
  });
  page.on('pageerror', (error) => errors.push(`page error: ${error.message}`));
  page.on('request', (request) => {
    if (request.url() !== url) requests.push(request.url());
  });
  await page.goto(url);
  try {
    await page.waitForFunction(() => window.clearanceViewer && (window.clearanceViewer.ready || window.clearanceViewer.error), null, {
      timeout: timeoutMs,
    });
  } catch (error) {
    errors.push(`not ready after ${timeoutMs} ms`);
  }
  const error = await page.evaluate(() => window.clearanceViewer && window.clearanceViewer.error);
  if (error) errors.push(`viewer: ${error}`);
  return { page, errors, requests };
}

/**
 * A screenshot of the page (PNG bytes) and the variance of its grey levels
 * (0..255 squared), measured by decoding the PNG in the page itself: a blank
 * or single-colour screenshot has variance 0.
 */
export async function screenshot(page, path) {
  // Two animation frames, so the last state is drawn.
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
  const png = await page.screenshot({ path, fullPage: false });
  const variance = await page.evaluate(async (b64) => {
    const image = new Image();
    image.src = `data:image/png;base64,${b64}`;
    await image.decode();
    const canvas = document.createElement('canvas');
    canvas.width = image.width;
    canvas.height = image.height;
    const g = canvas.getContext('2d');
    g.drawImage(image, 0, 0);
    const { data } = g.getImageData(0, 0, canvas.width, canvas.height);
    let sum = 0;
    let sum2 = 0;
    const n = data.length / 4;
    for (let i = 0; i < data.length; i += 4) {
      const grey = 0.299 * data[i] + 0.587 * data[i + 1] + 0.114 * data[i + 2];
      sum += grey;
      sum2 += grey * grey;
    }
    return sum2 / n - (sum / n) ** 2;
  }, png.toString('base64'));
  return { png, variance };
}

/** The variance of the 3-D view's canvas alone (the WebGL drawing). */
export async function canvasVariance(page) {
  return page.evaluate(() => {
    const source = document.querySelector('#view canvas');
    const canvas = document.createElement('canvas');
    canvas.width = source.width;
    canvas.height = source.height;
    const g = canvas.getContext('2d');
    g.drawImage(source, 0, 0);
    const { data } = g.getImageData(0, 0, canvas.width, canvas.height);
    let sum = 0;
    let sum2 = 0;
    const n = data.length / 4;
    for (let i = 0; i < data.length; i += 4) {
      const grey = 0.299 * data[i] + 0.587 * data[i + 1] + 0.114 * data[i + 2];
      sum += grey;
      sum2 += grey * grey;
    }
    return sum2 / n - (sum / n) ** 2;
  });
}
