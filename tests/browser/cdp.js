// Headless Chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe:
// messages are JSON, each ended by a NUL byte, on file descriptors 3 and 4), so the browser
// tests need no npm package. One page, with the checks every browser test makes.
//
//   const b = await openBrowser(chromium, { width: 900, height: 640 });
//   await b.navigate('file:///.../index.html?paused=1');
//   const v = await b.evaluate('document.title');
//   fs.writeFileSync('shot.png', await b.screenshot());
//   b.errors();   // console errors, uncaught exceptions, failed loads so far
//   await b.close();
// b.command(method, params) sends any other DevTools command to the page (scripts/
// viewer_open_time.js traces with it); b.trace(categories, run) records a trace around run().
'use strict';
const { spawn } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function openBrowser(chromium, { width = 900, height = 640, flags = [] } = {}) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'flapbody-chromium-'));
  const browser = spawn(chromium, [
    '--headless', '--no-sandbox', '--remote-debugging-pipe', '--no-first-run',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader', `--window-size=${width},${height}`,
    ...flags, '--user-data-dir=' + profile, 'about:blank'],
    { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
  let log = '';
  browser.stdio[2].on('data', (d) => { log += d; });
  let nextId = 1, buffer = Buffer.alloc(0);
  const pending = new Map();
  const events = [];
  browser.stdio[4].on('data', (chunk) => {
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
  const send = (method, params = {}, sessionId) => {
    const id = nextId++;
    browser.stdio[3].write(JSON.stringify({ id, method, params, sessionId }) + '\0');
    return new Promise((resolve, reject) => pending.set(id, { resolve, reject }));
  };
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' });
  const { sessionId } = await send('Target.attachToTarget', { targetId, flatten: true });
  const s = (m, p) => send(m, p, sessionId);
  for (const domain of ['Page', 'Runtime', 'Log', 'Network']) await s(domain + '.enable');

  return {
    log: () => log,
    pid: browser.pid,
    command: s,
    async trace(categories, run) {
      const before = events.length;
      await send('Tracing.start', { traceConfig: { includedCategories: categories },
                                    transferMode: 'ReportEvents' });
      await run();
      await send('Tracing.end');
      for (;;) {
        const done = events.slice(before).findIndex((e) => e.method === 'Tracing.tracingComplete');
        if (done >= 0) break;
        await sleep(50);
      }
      return events.slice(before).filter((e) => e.method === 'Tracing.dataCollected')
        .flatMap((e) => e.params.value);
    },
    async navigate(url, timeout = 20000) {
      const before = events.length;
      await s('Page.navigate', { url });
      for (const t0 = Date.now(); Date.now() - t0 < timeout; await sleep(50))
        if (events.slice(before).some((e) => e.method === 'Page.loadEventFired')) return;
      throw new Error('timed out loading ' + url);
    },
    /// contextId: another frame's context (frameContexts), else the page's.
    async evaluate(expression, contextId) {
      const r = await s('Runtime.evaluate',
                        { expression, awaitPromise: true, returnByValue: true, contextId });
      if (r.exceptionDetails) throw new Error('page: ' + JSON.stringify(r.exceptionDetails));
      return r.result.value;
    },
    /// The default execution contexts of the frames (iframes included): [{id, frameId, origin}].
    frameContexts() {
      return events.filter((e) => e.method === 'Runtime.executionContextCreated' &&
                                  e.params.context.auxData && e.params.context.auxData.isDefault)
        .map((e) => ({ id: e.params.context.id, frameId: e.params.context.auxData.frameId,
                       name: e.params.context.name }));
    },
    async screenshot() {
      return Buffer.from((await s('Page.captureScreenshot', { format: 'png' })).data, 'base64');
    },
    errors() {
      return events.filter((e) =>
        e.method === 'Runtime.exceptionThrown' ||
        (e.method === 'Runtime.consoleAPICalled' && ['error', 'assert'].includes(e.params.type)) ||
        (e.method === 'Log.entryAdded' && e.params.entry.level === 'error') ||
        e.method === 'Network.loadingFailed');
    },
    async close() {
      const exited = new Promise((r) => browser.once('exit', r));
      browser.kill();
      await Promise.race([exited, sleep(5000)]);
      try { fs.rmSync(profile, { recursive: true, force: true }); } catch (e) { /* a late write */ }
    },
  };
}

// A test's checks: each printed, failures counted; finish() exits with the status.
function checks(outDir) {
  const failures = [];
  return {
    check(ok, what) { console.log((ok ? 'ok   ' : 'FAIL ') + what); if (!ok) failures.push(what); },
    fail(e) { failures.push(String(e)); console.log('FAIL ' + e); },
    finish(browserLog) {
      if (failures.length) {
        if (browserLog) fs.writeFileSync(path.join(outDir, 'chromium_stderr.txt'), browserLog);
        console.log(`${failures.length} check(s) failed`);
        process.exit(1);
      }
      console.log('all checks passed');
      process.exit(0);
    },
  };
}

// Pixel statistics of a canvas drawn into 160 x 100 (the WebGL canvas keeps its drawing buffer).
const CANVAS_STATS = (selector) => `(() => {
  const src = document.querySelector(${JSON.stringify(selector)});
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

// Resolves with the viewer's self-test (viewer/viewer.js, #selftest) once the viewer has drawn
// its first frame (it starts after the page's load event); rejects after 30 s or in a page
// without a viewer.
const VIEWER_READY = `new Promise((resolve, reject) => {
  const t0 = Date.now();
  (function poll() {
    const text = document.getElementById('selftest').textContent;
    if (text) resolve(text);
    else if (Date.now() - t0 > 30000) reject(new Error('the viewer did not start within 30 s'));
    else setTimeout(poll, 20);
  })();
})`;

module.exports = { openBrowser, checks, sleep, CANVAS_STATS, VIEWER_READY };
