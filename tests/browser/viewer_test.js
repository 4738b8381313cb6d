// The viewer in a real browser: headless Chromium driven over the DevTools protocol on a pipe
// (no npm package needed). Opens DIR/index.html from the file system and checks
//  - no console error, no uncaught exception, no failed load (Runtime, Log and Network events);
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
const { spawn } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const vm = require('vm');

const [chromium, viewerDir, outDir, expectedMotions, toleranceArg] = process.argv.slice(2);
const tolerance = toleranceArg ? Number(toleranceArg) : 1e-9;
if (!chromium || !viewerDir || !outDir) {
  console.error('usage: node viewer_test.js CHROMIUM VIEWER_DIR OUT_DIR [EXPECTED_MOTIONS]');
  process.exit(2);
}
fs.mkdirSync(outDir, { recursive: true });
const failures = [];
const check = (ok, what) => { console.log((ok ? 'ok   ' : 'FAIL ') + what); if (!ok) failures.push(what); };

// The motion data as the page gets it: motion.js run in a sandbox with a `window`.
const sandbox = { window: {} };
vm.runInNewContext(fs.readFileSync(path.join(viewerDir, 'motion.js'), 'utf8'), sandbox);
const data = sandbox.window.FLAPBODY_MOTION;

const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'flapbody-chromium-'));
const browser = spawn(chromium, [
  '--headless', '--no-sandbox', '--remote-debugging-pipe', '--no-first-run',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--window-size=900,640',
  '--user-data-dir=' + profile, 'about:blank'], { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
let browserLog = '';
browser.stdio[2].on('data', (d) => { browserLog += d; });
const toBrowser = browser.stdio[3], fromBrowser = browser.stdio[4];

let nextId = 1, buffer = Buffer.alloc(0);
const pending = new Map();
const events = [];
fromBrowser.on('data', (chunk) => {
  buffer = Buffer.concat([buffer, chunk]);
  let end;
  while ((end = buffer.indexOf(0)) >= 0) {
    const msg = JSON.parse(buffer.subarray(0, end).toString('utf8'));
    buffer = buffer.subarray(end + 1);
    if (msg.id && pending.has(msg.id)) {
      const { resolve, reject } = pending.get(msg.id);
      pending.delete(msg.id);
      if (msg.error) reject(new Error(JSON.stringify(msg.error))); else resolve(msg.result);
    } else if (msg.method) events.push(msg);
  }
});
function send(method, params = {}, sessionId) {
  const id = nextId++;
  toBrowser.write(JSON.stringify({ id, method, params, sessionId }) + '\0');
  return new Promise((resolve, reject) => pending.set(id, { resolve, reject }));
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
async function waitFor(pred, ms, what) {
  for (const t0 = Date.now(); Date.now() - t0 < ms; await sleep(50)) if (pred()) return;
  throw new Error('timed out waiting for ' + what);
}

// Pixel statistics of the WebGL canvas, computed in the page (preserveDrawingBuffer is on).
const STATS = `(() => {
  const src = document.querySelector('#view canvas');
  const c = document.createElement('canvas'); c.width = 160; c.height = 100;
  const g = c.getContext('2d'); g.drawImage(src, 0, 0, c.width, c.height);
  const p = g.getImageData(0, 0, c.width, c.height).data;
  const bg = [p[0], p[1], p[2]]; const colours = new Set(); let off = 0; const px = [];
  for (let i = 0; i < p.length; i += 4) {
    colours.add((p[i] >> 3) * 1024 + (p[i + 1] >> 3) * 32 + (p[i + 2] >> 3));
    if (Math.abs(p[i] - bg[0]) + Math.abs(p[i + 1] - bg[1]) + Math.abs(p[i + 2] - bg[2]) > 24) ++off;
    px.push(p[i] + p[i + 1] + p[i + 2]);
  }
  return JSON.stringify({ off: off / (p.length / 4), colours: colours.size, px });
})()`;

async function main() {
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  const s = (m, p) => send(m, p, sessionId);
  await s('Page.enable'); await s('Runtime.enable'); await s('Log.enable'); await s('Network.enable');
  const evaluate = async (expr) => {
    const r = await s('Runtime.evaluate', { expression: expr, awaitPromise: true, returnByValue: true });
    if (r.exceptionDetails) throw new Error('page: ' + JSON.stringify(r.exceptionDetails));
    return r.result.value;
  };
  const url = 'file://' + path.resolve(viewerDir, 'index.html') + '?paused=1';
  // Twice: the first load also starts the browser's GPU process; the second is the page's own.
  for (const pass of ['first', 'second']) {
    const loadsBefore = events.length;
    const t0 = Date.now();
    await s('Page.navigate', { url });
    await waitFor(() => events.slice(loadsBefore).some((e) => e.method === 'Page.loadEventFired'), 20000, 'load');
    console.log(`${pass} load: ${Date.now() - t0} ms`);
  }
  const self = JSON.parse(await evaluate("document.getElementById('selftest').textContent || '{}'"));
  console.log('page timings (ms): ' + JSON.stringify(self.ms));
  check(self.webgl === true, 'WebGL context created (three.js r' + self.three + ')');
  check(Array.isArray(self.motions) && self.motions.length === data.motions.length,
        `viewer lists ${self.motions && self.motions.length} motions, motion.js has ${data.motions.length}`);
  if (expectedMotions) check(data.motions.length === Number(expectedMotions), `motions: ${data.motions.length} == ${expectedMotions}`);
  for (let k = 0; k < data.motions.length; ++k) {
    const m = data.motions[k], v = self.motions[k];
    check(v.frames === m.frames.time.length, `${m.name}: viewer has ${v.frames} frames, data ${m.frames.time.length}`);
    const want = m.reversal_times.slice().sort((a, b) => a - b), got = v.reversal_times;
    check(got.length === want.length, `${m.name}: ${got.length} reversals seen in the frames, ${want.length} located`);
    const worst = want.reduce((w, t, i) => Math.max(w, Math.abs((got[i] ?? Infinity) - t)), 0);
    check(worst <= tolerance * m.period && got.every((t, i) => t >= want[i] - 1e-9 * m.period),
          `${m.name}: reversal times agree to ${worst.toExponential(2)} s (${tolerance} T allowed)`);
    const stats = [];
    for (const [tag, t] of [['t0', 0], ['t025', 0.25]]) {
      await evaluate(`flapbodyViewer.select(${k}); flapbodyViewer.setTime(${t * m.period});` +
                     'new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)))');
      const shot = await s('Page.captureScreenshot', { format: 'png' });
      const file = path.join(outDir, `viewer_${m.name.replace(/\W+/g, '_')}_${tag}.png`);
      fs.writeFileSync(file, Buffer.from(shot.data, 'base64'));
      stats.push(JSON.parse(await evaluate(STATS)));
    }
    for (const [i, st] of stats.entries())
      check(st.off > 0.02 && st.colours > 30,
            `${m.name}: canvas not blank at time ${i} (${(100 * st.off).toFixed(1)} % drawn, ${st.colours} colours)`);
    const changed = stats[0].px.filter((v, i) => Math.abs(v - stats[1].px[i]) > 24).length / stats[0].px.length;
    check(changed > 0.003, `${m.name}: ${(100 * changed).toFixed(2)} % of the pixels change between t = 0 and T/4`);
  }
  await sleep(200);
  const errors = events.filter((e) =>
    e.method === 'Runtime.exceptionThrown' ||
    (e.method === 'Runtime.consoleAPICalled' && ['error', 'assert'].includes(e.params.type)) ||
    (e.method === 'Log.entryAdded' && e.params.entry.level === 'error') ||
    e.method === 'Network.loadingFailed');
  for (const e of errors) console.log('  console: ' + JSON.stringify(e.params).slice(0, 300));
  check(errors.length === 0, `no console errors (${errors.length})`);
}

const started = Date.now();
main().catch((e) => { failures.push(String(e)); console.log('FAIL ' + e); }).finally(async () => {
  console.log(`browser checks took ${Date.now() - started} ms`);
  const exited = new Promise((r) => browser.once('exit', r));
  browser.kill();
  await Promise.race([exited, sleep(5000)]);
  try { fs.rmSync(profile, { recursive: true, force: true }); } catch (e) { /* a late write */ }
  if (failures.length) {
    if (browserLog) fs.writeFileSync(path.join(outDir, 'chromium_stderr.txt'), browserLog);
    console.log(`${failures.length} check(s) failed`);
    process.exit(1);
  }
  console.log('all checks passed');
  process.exit(0);
});
