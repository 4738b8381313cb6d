// The viewer in a real browser (headless Chromium, tests/browser/cdp.js). Opens
// DIR/index.html from the file system and checks
//  - no console error, no uncaught exception, no failed load;
//  - for every motion, the viewer's own count of frames equals the motion data's, and the
//    stroke reversals it finds from the wings' branches in the frames equal, in number and time,
//    the reversal times flapbody located (motion.js, reversal_times);
//  - the canvas renders: not blank (many pixels off the background, many colours), and the
//    pixels differ between two animation times (t = 0 and t = T/4);
//  - the screenshots are kept: OUT/viewer_<motion>_t0.png, _t025.png.
// usage: node viewer_test.js CHROMIUM VIEWER_DIR OUT_DIR [EXPECTED_MOTIONS [TOLERANCE]]
// TOLERANCE: how far after a located reversal the first frame with the new branch may lie, in
// periods (default 1e-9: the orbit's frames include each reversal's own state).
'use strict';
const fs = require('fs');
const path = require('path');
const vm = require('vm');
const { openBrowser, checks, sleep, CANVAS_STATS, VIEWER_READY } = require('./cdp.js');

const [chromium, viewerDir, outDir, expectedMotions, toleranceArg] = process.argv.slice(2);
if (!chromium || !viewerDir || !outDir) {
  console.error('usage: node viewer_test.js CHROMIUM VIEWER_DIR OUT_DIR [EXPECTED_MOTIONS [TOLERANCE]]');
  process.exit(2);
}
const tolerance = toleranceArg ? Number(toleranceArg) : 1e-9;
fs.mkdirSync(outDir, { recursive: true });
const { check, fail, finish } = checks(outDir);

// The motion data as the page gets it: motion.js run in a sandbox with a `window`.
const sandbox = { window: {} };
vm.runInNewContext(fs.readFileSync(path.join(viewerDir, 'motion.js'), 'utf8'), sandbox);
const data = sandbox.window.FLAPBODY_MOTION;

function checkReversals(m, v) {
  check(v.frames === m.frames.time.length, `${m.name}: viewer has ${v.frames} frames, data ${m.frames.time.length}`);
  const want = m.reversal_times.slice().sort((a, b) => a - b), got = v.reversal_times;
  check(got.length === want.length, `${m.name}: ${got.length} reversals seen in the frames, ${want.length} located`);
  const worst = want.reduce((w, t, i) => Math.max(w, Math.abs((got[i] ?? Infinity) - t)), 0);
  check(worst <= tolerance * m.period && got.every((t, i) => t >= want[i] - 1e-9 * m.period),
        `${m.name}: reversal times agree to ${worst.toExponential(2)} s (${tolerance} T allowed)`);
}

async function checkRendering(b, k, m) {
  const stats = [];
  for (const [tag, t] of [['t0', 0], ['t025', 0.25]]) {
    await b.evaluate(`flapbodyViewer.select(${k}); flapbodyViewer.setTime(${t * m.period});` +
                     'new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))');
    const file = path.join(outDir, `viewer_${m.name.replace(/\W+/g, '_')}_${tag}.png`);
    fs.writeFileSync(file, await b.screenshot());
    stats.push(JSON.parse(await b.evaluate(CANVAS_STATS('#view canvas'))));
  }
  for (const [i, st] of stats.entries())
    check(st.off > 0.02 && st.colours > 30,
          `${m.name}: canvas not blank at time ${i} (${(100 * st.off).toFixed(1)} % drawn, ${st.colours} colours)`);
  const changed = stats[0].px.filter((v, i) => Math.abs(v - stats[1].px[i]) > 24).length / stats[0].px.length;
  check(changed > 0.003, `${m.name}: ${(100 * changed).toFixed(2)} % of the pixels change between t = 0 and T/4`);
}

let browser = null;
async function main() {
  browser = await openBrowser(chromium);
  const url = 'file://' + path.resolve(viewerDir, 'index.html') + '?paused=1';
  // Twice: the first load also starts the browser's GPU process; the second is the page's own.
  for (const pass of ['first', 'second']) {
    const t0 = Date.now();
    await browser.navigate(url);
    console.log(`${pass} load: ${Date.now() - t0} ms`);
  }
  const self = JSON.parse(await browser.evaluate(VIEWER_READY));
  console.log('page timings (ms): ' + JSON.stringify(self.ms));
  check(self.webgl === true, 'WebGL context created (three.js r' + self.three + ')');
  check(Array.isArray(self.motions) && self.motions.length === data.motions.length,
        `viewer lists ${self.motions && self.motions.length} motions, motion.js has ${data.motions.length}`);
  if (expectedMotions) check(data.motions.length === Number(expectedMotions), `motions: ${data.motions.length} == ${expectedMotions}`);
  for (let k = 0; k < data.motions.length; ++k) {
    checkReversals(data.motions[k], self.motions[k]);
    await checkRendering(browser, k, data.motions[k]);
  }
  await sleep(200);
  const errors = browser.errors();
  for (const e of errors) console.log('  console: ' + JSON.stringify(e.params).slice(0, 300));
  check(errors.length === 0, `no console errors (${errors.length})`);
}

const started = Date.now();
main().catch(fail).finally(async () => {
  console.log(`browser checks took ${Date.now() - started} ms`);
  const log = browser ? browser.log() : '';
  if (browser) await browser.close();
  finish(log);
});
