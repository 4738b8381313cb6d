// The report's first screen in a real browser (headless Chromium, tests/browser/cdp.js): opens
// DIR/report.html from the file system at 1280 x 900 and checks that it opens with the
// verdict table, the 3-D view (an iframe whose canvas renders: checked inside the iframe) and
// Figure 3 beside it, all within the first screen; that every link of the contents leads to a
// heading; that the console has no error (the viewer's included). Keeps the screenshot of the
// first screen: OUT/report_first_screen.png.
// usage: node report_page_test.js CHROMIUM REPORT_DIR OUT_DIR
'use strict';
const fs = require('fs');
const path = require('path');
const { openBrowser, checks, sleep, CANVAS_STATS, VIEWER_READY } = require('./cdp.js');

const [chromium, reportDir, outDir] = process.argv.slice(2);
if (!chromium || !reportDir || !outDir) {
  console.error('usage: node report_page_test.js CHROMIUM REPORT_DIR OUT_DIR');
  process.exit(2);
}
fs.mkdirSync(outDir, { recursive: true });
const { check, fail, finish } = checks(outDir);

const LAYOUT = `JSON.stringify((() => {
  const top = (el) => (el ? el.getBoundingClientRect().top : Infinity);
  const h2 = document.querySelector('h2');
  const iframe = document.querySelector('iframe');
  const fig3 = document.querySelector('img[src="figure3_eigenvalues.svg"]');
  const links = [...document.querySelectorAll('nav a')].map((a) => a.getAttribute('href'));
  return { screen: innerHeight, first_heading: h2 && h2.textContent,
           table: top(h2 && h2.nextElementSibling), iframe: top(iframe), figure3: top(fig3),
           figure3_loaded: !!fig3 && fig3.complete && fig3.naturalWidth > 0,
           links: links.length, dead: links.filter((h) => !document.getElementById(h.slice(1))) };
})())`;

let browser = null;
async function main() {
  browser = await openBrowser(chromium, { width: 1280, height: 900 });
  await browser.navigate('file://' + path.resolve(reportDir, 'report.html'));
  await sleep(1500);  // the iframe's viewer loads after the page
  const l = JSON.parse(await browser.evaluate(LAYOUT));
  console.log('layout: ' + JSON.stringify(l));
  check(l.first_heading === 'Verdicts', `the first section is "${l.first_heading}"`);
  check(l.table < l.screen, `the verdict table starts on the first screen (${l.table} px)`);
  check(l.iframe < l.screen, `the 3-D view starts on the first screen (${l.iframe} px)`);
  check(l.figure3 < l.screen && l.figure3_loaded, `Figure 3 beside it is drawn (${l.figure3} px)`);
  check(l.links >= 8 && l.dead.length === 0, `${l.links} contents links, dead: ${l.dead.join(' ')}`);
  const viewer = browser.frameContexts().filter((c) => c.frameId !== browser.frameContexts()[0].frameId);
  let rendered = null;
  for (const c of viewer) {
    try {
      await browser.evaluate(VIEWER_READY, c.id);
      rendered = JSON.parse(await browser.evaluate(CANVAS_STATS('#view canvas'), c.id));
      break;
    } catch (e) { /* not the viewer's frame */ }
  }
  check(rendered && rendered.off > 0.02 && rendered.colours > 30,
        `the viewer's canvas renders inside the report (${rendered ? (100 * rendered.off).toFixed(1) : '-'} % drawn)`);
  fs.writeFileSync(path.join(outDir, 'report_first_screen.png'), await browser.screenshot());
  const errors = browser.errors();
  for (const e of errors) console.log('  console: ' + JSON.stringify(e.params).slice(0, 300));
  check(errors.length === 0, `no console errors (${errors.length})`);
}

main().catch(fail).finally(async () => {
  const log = browser ? browser.log() : '';
  if (browser) await browser.close();
  finish(log);
});
