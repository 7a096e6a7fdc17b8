// The viewer's pages in a real browser (Debian's headless Chromium through
// playwright-core; web/browser.mjs). Run by CTest as viewer_browser:
//   node tests/viewer/browser_test.mjs CLEARANCE_PROGRAM PROJECT_DIR WORK_DIR
// Each page is written by the program here, opened from file:// and checked:
// no console or page error, no request leaving the page, the page ready, as
// many primitives drawn as the model has collision elements (counted from
// `clearance inspect`'s table, not from the page), the page's forward
// kinematics equal to the library's, and a screenshot that is not blank.
// The simulation page's timeline moves the drawn distances to the values of
// trajectory.csv (read here); a run that collides at step 0 shows the
// collision; a mesh past the page's triangle limit leaves a note and its
// primitive.
import { execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { canvasVariance, launch, openPage, screenshot } from '../../web/browser.mjs';

const [program, project, work] = process.argv.slice(2);
if (!program || !project || !work) {
  console.error('usage: node browser_test.mjs CLEARANCE_PROGRAM PROJECT_DIR WORK_DIR');
  process.exit(2);
}
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });

/** Forward kinematics of the page against the library's (m). */
const kKinematicsTolerance = 1e-9;
/** trajectory.csv holds 9 significant digits. */
const distanceTolerance = (d) => 2e-8 * Math.max(1, Math.abs(d));
/** Grey-level variance (0..255 squared) below which a picture is blank. */
const kBlankVariance = 1;

let failures = 0;
function check(condition, what) {
  if (condition) {
    console.log(`  ok   ${what}`);
  } else {
    console.log(`  FAIL ${what}`);
    ++failures;
  }
}

function clearance(...args) {
  return execFileSync(program, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

/** Collision elements of a robot, counted from `clearance inspect`'s shape table. */
function elementCount(urdf) {
  const text = clearance('inspect', urdf);
  const counts = [...text.matchAll(/^\s*\d+ \S+ .* (\d+) collision element\(s\)$/gm)].map((m) => Number(m[1]));
  if (counts.length === 0) throw new Error(`clearance inspect ${urdf}: no "N collision element(s)" rows in\n${text}`);
  return counts.reduce((a, b) => a + b, 0);
}

function readCsv(path) {
  const [header, ...lines] = readFileSync(path, 'utf8').trim().split('\n');
  const columns = header.split(',');
  const rows = lines.map((line) => line.split(',').map((cell) => (cell === '' ? null : Number(cell))));
  return { columns, rows, column: (name) => columns.indexOf(name) };
}

async function commonChecks(opened, name, expectedElements) {
  const { page, errors, requests } = opened;
  check(errors.length === 0, `${name}: no console or page error${errors.length ? `: ${errors.join('; ')}` : ''}`);
  check(requests.length === 0, `${name}: no request leaves the page${requests.length ? `: ${requests.join(', ')}` : ''}`);
  const ready = await page.evaluate(() => document.body.dataset.ready === 'true' && window.clearanceViewer.ready);
  check(ready, `${name}: the page reports ready`);
  const drawn = await page.evaluate(() => window.clearanceViewer.primitiveCount());
  check(drawn === expectedElements, `${name}: ${drawn} primitives drawn, the model has ${expectedElements} collision elements`);
  const fk = await page.evaluate(() => window.clearanceViewer.kinematicsError());
  check(fk !== null && fk < kKinematicsTolerance, `${name}: page kinematics within ${kKinematicsTolerance} m of the library's (${fk})`);
  const { variance } = await screenshot(page, join(work, `${name}.png`));
  const view = await canvasVariance(page);
  check(variance > kBlankVariance && view > kBlankVariance, `${name}: screenshot not blank (variance ${variance.toFixed(1)}, 3-D view ${view.toFixed(1)})`);
}

const browser = await launch();
try {
  // --- The robot page: the mobile manipulator with its SRDF.
  const urdf = join(project, 'robots/mobile_manipulator.urdf');
  const robotHtml = join(work, 'robot.html');
  clearance('view', urdf, '--srdf', join(project, 'robots/mobile_manipulator.srdf'), '--samples', '9', '--out', robotHtml);
  {
    const opened = await openPage(browser, robotHtml);
    await commonChecks(opened, 'robot', elementCount(urdf));
    const { page } = opened;
    const before = await page.evaluate(() => window.clearanceViewer.distances());
    // Slide the first arm joint to its last value: the pairs must follow.
    const slider = page.locator('input[data-joint^="left_joint_2"], input[data-joint*="joint_2"]').first();
    const max = await slider.getAttribute('max');
    await slider.fill(max);
    const after = await page.evaluate(() => ({ d: window.clearanceViewer.distances(), frame: window.clearanceViewer.frameIndex() }));
    check(after.frame !== 0, `robot: a joint slider shows another configuration (frame ${after.frame})`);
    check(
      Object.keys(before).some((k) => before[k] !== after.d[k]),
      `robot: the slider changes a drawn distance (${JSON.stringify(before)} -> ${JSON.stringify(after.d)})`,
    );
    await opened.page.close();
  }

  // --- The simulation page of the default scenario.
  const run = join(work, 'simulation');
  clearance('simulate', join(project, 'robots/scenarios/mobile_manipulator.yaml'), '--out', run, '--no-plots', '--quiet');
  {
    const opened = await openPage(browser, join(run, 'scene.html'));
    await commonChecks(opened, 'simulation', elementCount(urdf));
    const { page } = opened;
    const csv = readCsv(join(run, 'trajectory.csv'));
    const frames = await page.evaluate(() => window.clearanceViewer.frameCount());
    check(frames > 2, `simulation: ${frames} frames on the timeline`);
    const start = await page.evaluate(() => window.clearanceViewer.distances());
    const target = Math.floor((frames * 2) / 3);
    await page.locator('#timeline').fill(String(target));
    const shown = await page.evaluate(() => ({
      frame: window.clearanceViewer.frameIndex(),
      t: window.clearanceViewer.frameTime(window.clearanceViewer.frameIndex()),
      text: Object.fromEntries([...document.querySelectorAll('.pair-label')].map((e) => [e.dataset.class, e.dataset.distance === undefined ? null : Number(e.dataset.distance)])),
      time: document.getElementById('time').textContent,
    }));
    check(shown.frame === target, `simulation: the timeline moved to frame ${target} (${shown.time})`);
    const t = csv.column('t');
    const row = csv.rows.find((r) => Math.abs(r[t] - shown.t) <= 1e-9 * Math.max(1, shown.t));
    check(row !== undefined, `simulation: trajectory.csv has a row at t = ${shown.t} s`);
    let compared = 0;
    for (const [name, d] of Object.entries(shown.text)) {
      const c = csv.column(`clearance_${name}`);
      if (!row || c < 0 || row[c] === null) continue;
      ++compared;
      check(
        d !== null && Math.abs(d - row[c]) <= distanceTolerance(row[c]),
        `simulation: drawn ${name} distance ${d} m equals trajectory.csv's ${row[c]} m at t = ${shown.t} s`,
      );
    }
    check(compared >= 3, `simulation: ${compared} classes compared with trajectory.csv`);
    check(
      Object.keys(start).some((k) => start[k] !== shown.text[k]),
      'simulation: moving the timeline changed the drawn distances',
    );
    await page.close();
  }

  // --- A run that collides at step 0: the page shows the collision.
  const collided = join(work, 'collided');
  clearance('simulate', join(project, 'tests/viewer/data/collide_at_start.yaml'), '--out', collided, '--no-plots', '--quiet');
  {
    const opened = await openPage(browser, join(collided, 'scene.html'));
    await commonChecks(opened, 'collided', elementCount(join(project, 'robots/gen3.urdf')));
    const { page } = opened;
    const banner = await page.evaluate(() => document.getElementById('collision')?.textContent ?? '');
    check(/^Collision at t = 0\.000 s: link .+ - obstacle/.test(banner), `collided: the banner says so ("${banner}")`);
    const csv = readCsv(join(collided, 'trajectory.csv'));
    const least = csv.rows[0][csv.column('clearance_min')];
    const drawn = await page.evaluate(() => Math.min(...Object.values(window.clearanceViewer.distances()).filter((d) => d !== null)));
    check(least < 0 && Math.abs(drawn - least) <= distanceTolerance(least), `collided: drawn ${drawn} m, trajectory.csv ${least} m (< 0)`);
    const red = await page.evaluate(() => document.querySelectorAll('.pair-label.colliding').length);
    check(red >= 1, 'collided: the colliding pair is drawn as such');
    await page.close();
  }

  // --- A mesh drawn under its primitive; past the triangle limit, a note.
  const meshUrdf = join(project, 'tests/viewer/data/mesh_arm.urdf');
  for (const [name, extra, meshes] of [
    ['mesh', [], 1],
    ['mesh_limit', ['--max-mesh-triangles', '1'], 0],
  ]) {
    const html = join(work, `${name}.html`);
    clearance('view', meshUrdf, '--out', html, ...extra);
    const opened = await openPage(browser, html);
    await commonChecks(opened, name, elementCount(meshUrdf));
    const { page } = opened;
    const drawnMeshes = await page.evaluate(() => window.clearanceViewer.meshCount());
    check(drawnMeshes === meshes, `${name}: ${drawnMeshes} collision meshes drawn (expected ${meshes})`);
    const notes = await page.evaluate(() => [...document.querySelectorAll('.note')].map((e) => e.textContent));
    const noted = notes.some((n) => /wheel_mesh.*not drawn \(\d+ triangles would pass the page's limit of 1\)/.test(n));
    check(noted === (meshes === 0), `${name}: ${meshes === 0 ? 'a note names the mesh left out' : 'no note'} (${JSON.stringify(notes)})`);
    await page.close();
  }
} finally {
  await browser.close();
}
console.log(failures === 0 ? 'browser_test: all checks passed' : `browser_test: ${failures} checks failed`);
process.exit(failures === 0 ? 0 : 1);
