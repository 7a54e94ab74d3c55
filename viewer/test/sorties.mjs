// The viewer's browser test of a plan of several sorties (issue 22): the page of
// `fcplan_view_fixture OUT.html --sorties` (two sorties: drone 1 from 0 s, drone 2 from 5 s) opens
// without errors, its timeline runs from the first take-off to the last landing, both drones fly at
// once where their sorties overlap and only one before the second takes off, each sortie is drawn
// (switching the sorties off changes the picture), the legend names each sortie with its drone and
// duration, and playing raises the coverage figure.
//
//   node viewer/test/sorties.mjs VIEW.html
import { launch, openView, settle } from './browser.mjs';

const html = process.argv[2];
if (!html) {
  console.error('usage: node viewer/test/sorties.mjs VIEW.html');
  process.exit(2);
}
const failures = [];
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
}

const browser = await launch();
try {
  const errors = [];
  const { page } = await openView(browser.context, html, {
    onPage: (p) => {
      p.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
      p.on('pageerror', (e) => errors.push(String(e)));
    },
  });
  await settle(page);
  check(errors.length === 0, `no console errors (${errors.join('; ')})`);
  const info = await page.evaluate(() => {
    const v = window.fcplanViewer;
    const rows = [...document.querySelectorAll('#legend .row.sortie')].map((r) => r.textContent);
    return { flight: v.flight, rows, layers: v.layers };
  });
  check(info.rows.length === 2, `the legend lists two sorties (${info.rows.join(' | ')})`);
  check(/sortie 01 · drone 1 · [\d.,]+\u202fs from 0\.0\u202fs/.test(info.rows[0] ?? ''), `sortie 01 named: "${info.rows[0]}"`);
  check(/sortie 02 · drone 2 · [\d.,]+\u202fs from 5\.0\u202fs/.test(info.rows[1] ?? ''), `sortie 02 named: "${info.rows[1]}"`);
  check(info.flight.start === 0, `the timeline starts at the first take-off (${info.flight.start} s)`);

  const airborne = (t) => page.evaluate((time) => {
    window.fcplanViewer.seek(time);
    return window.fcplanViewer.dronePoses().map((p) => p !== null);
  }, t);
  const early = await airborne(2.0);
  check(early[0] && !early[1], `at 2 s only drone 1 flies (${early})`);
  const both = await airborne(6.0);
  check(both[0] && both[1], `at 6 s both drones fly together (${both})`);
  const late = await airborne(info.flight.end - 0.05);
  check(!late[0] && late[1], `near the end only drone 2 flies (${late})`);

  // Sortie 2 starts at 5 s and lasts the second half: the timeline ends at its landing.
  const legendDuration = Number((info.rows[1].match(/drone 2 · ([\d.,]+)/) || [])[1]?.replace(/,/g, ''));
  check(Math.abs(info.flight.end - (5 + legendDuration)) < 0.1, `the timeline ends at the last landing (${info.flight.end} s)`);

  const shot = async () => { await settle(page); return (await page.locator('#view').screenshot()).toString('base64'); };
  await page.evaluate(() => window.fcplanViewer.seek(window.fcplanViewer.flight.end));
  const on = await shot();
  await page.evaluate(() => window.fcplanViewer.setLayer('trajectory', false));
  const off = await shot();
  await page.evaluate(() => window.fcplanViewer.setLayer('trajectory', true));
  check(on !== off, 'switching the sorties off changes the picture');

  const cov = await page.evaluate(async () => {
    const v = window.fcplanViewer;
    v.seek(0);
    const start = v.coverage();
    v.seek(v.flight.end);
    return { start, end: v.coverage() };
  });
  check(cov.end > cov.start && cov.end > 50, `coverage rises along the timeline (${cov.start} -> ${cov.end} %)`);
} finally {
  await browser.close();
}
if (failures.length) {
  console.error(`${failures.length} check(s) failed`);
  process.exit(1);
}
console.log('all sortie checks passed');
