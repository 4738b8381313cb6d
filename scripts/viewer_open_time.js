// How long a viewer folder takes to open in headless Chromium with software WebGL (SwiftShader,
// as the browser tests draw): the median over several opens of the time from navigation to the
// first frame, split into the phases the page marks (viewer/viewer.js, performance.mark):
//   scripts    navigation -> the viewer starts (index.html, three.min.js, motion.js and viewer.js
//              loaded and run; the viewer starts after the page's load event)
//   context    -> the WebGL context and the renderer exist
//   scene      -> the scene of the first motion is built (geometry, materials)
//   render     -> the first render() returns (shader programs compiled and linked)
//   presented  -> the next animation frame: the first frame has gone to the screen
// and the CPU time all the browser's processes spent meanwhile (on a busy machine the wall time
// grows with the load; the CPU time much less). Each open starts a fresh browser; by default it first opens a WebGL page, so the GPU process
// is up as in a browser already running (--cold: not, the first page of a fresh browser).
// usage: node scripts/viewer_open_time.js DIR [--runs N] [--cold] [--chromium EXE] [--json]
//        [--flag CHROMIUM_FLAG ...]   (more of chromium's flags, e.g. --flag=--disable-gpu-compositing)
'use strict';
const fs = require('fs');
const path = require('path');
const { openBrowser, sleep } = require('../tests/browser/cdp.js');

const PHASES = ['scripts', 'context', 'scene', 'render', 'presented'];

function parseArgs(argv) {
  const a = { dir: null, runs: 5, cold: false, chromium: 'chromium', json: false, flags: [] };
  for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === '--runs') a.runs = Number(argv[++i]);
    else if (argv[i] === '--cold') a.cold = true;
    else if (argv[i] === '--chromium') a.chromium = argv[++i];
    else if (argv[i] === '--json') a.json = true;
    else if (argv[i] === '--flag') a.flags.push(argv[++i]);
    else if (!a.dir) a.dir = argv[i];
    else throw new Error('unknown argument ' + argv[i]);
  }
  if (!a.dir || !(a.runs >= 1)) throw new Error('usage: viewer_open_time.js DIR [--runs N] [--cold]');
  return a;
}

// The page's marks (ms after navigation start), once the first frame is presented.
const MARKS = `new Promise((resolve, reject) => {
  const started = performance.now();
  const poll = () => {
    if (performance.now() - started > 30000) reject(new Error('no first frame within 30 s'));
    const m = {};
    for (const e of performance.getEntriesByType('mark'))
      if (e.name.startsWith('flapbody:')) m[e.name.slice(9)] = e.startTime;
    if (m.presented !== undefined) resolve(JSON.stringify(m)); else setTimeout(poll, 20);
  };
  poll();
})`;

// CPU time [ms] of a process and all its descendants so far, from /proc (Linux).
function treeCpuMs(root) {
  const stats = [];
  for (const d of fs.readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try {
      // Fields after the command name: state ppid ... utime (14) stime (15), in clock ticks.
      const f = fs.readFileSync(`/proc/${d}/stat`, 'utf8').split(') ')[1].split(' ');
      stats.push({ pid: Number(d), ppid: Number(f[1]), ticks: Number(f[11]) + Number(f[12]) });
    } catch (e) { /* the process ended meanwhile */ }
  }
  const inTree = new Set([root]);
  for (let grew = true; grew;) {
    grew = false;
    for (const s of stats) if (!inTree.has(s.pid) && inTree.has(s.ppid)) { inTree.add(s.pid); grew = true; }
  }
  const TICK_MS = 10;  // USER_HZ is 100 on Linux
  return stats.filter((s) => inTree.has(s.pid)).reduce((sum, s) => sum + s.ticks * TICK_MS, 0);
}

// The page's marks, or the page's first error (which stops the viewer before its first frame).
async function marksOrError(b) {
  let waiting = true;
  const failed = (async () => {
    for (; waiting; await sleep(50)) {
      const errors = b.errors();
      if (errors.length) throw new Error('page error: ' + JSON.stringify(errors[0].params).slice(0, 300));
    }
  })();
  try {
    return JSON.parse(await Promise.race([b.evaluate(MARKS), failed]));
  } finally {
    waiting = false;
  }
}

async function openOnce(a) {
  const b = await openBrowser(a.chromium, { flags: a.flags });
  try {
    if (!a.cold) {
      await b.navigate('data:text/html,<canvas id=c></canvas><script>' +
                       'document.getElementById("c").getContext("webgl2")</script>');
      await sleep(300);
    }
    const cpuBefore = treeCpuMs(b.pid);
    await b.navigate('file://' + path.resolve(a.dir, 'index.html') + '?paused=1');
    const marks = await marksOrError(b);
    marks.cpu = treeCpuMs(b.pid) - cpuBefore;
    return marks;
  } finally {
    await b.close();
  }
}

const median = (xs) => {
  const s = xs.slice().sort((x, y) => x - y), n = s.length;
  return n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
};

async function main() {
  const a = parseArgs(process.argv.slice(2));
  const runs = [];
  for (let k = 0; k < a.runs; ++k) {
    const m = await openOnce(a);
    const phases = {};
    PHASES.forEach((p, i) => { phases[p] = m[p] - (i ? m[PHASES[i - 1]] : 0); });
    runs.push({ first_frame: m.presented, phases, cpu: m.cpu });
    console.error(`open ${k + 1}/${a.runs}: first frame at ${m.presented.toFixed(0)} ms (` +
                  PHASES.map((p) => `${p} ${phases[p].toFixed(0)}`).join(', ') +
                  `), browser CPU ${m.cpu} ms`);
  }
  const result = { runs: a.runs, gpu_process: a.cold ? 'cold' : 'warm',
                   first_frame_ms: median(runs.map((r) => r.first_frame)),
                   browser_cpu_ms: median(runs.map((r) => r.cpu)), phases_ms: {} };
  for (const p of PHASES) result.phases_ms[p] = median(runs.map((r) => r.phases[p]));
  if (a.json) { console.log(JSON.stringify(result, null, 1)); return; }
  console.log(`median of ${a.runs} opens (${result.gpu_process} GPU process): first frame ` +
              `${result.first_frame_ms.toFixed(0)} ms after navigation; browser CPU ` +
              `${result.browser_cpu_ms.toFixed(0)} ms`);
  for (const p of PHASES) console.log(`  ${p.padEnd(10)} ${result.phases_ms[p].toFixed(0).padStart(5)} ms`);
}

main().catch((e) => { console.error('viewer_open_time: ' + e.message); process.exit(1); });
