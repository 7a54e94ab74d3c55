// The viewer's browser test: opens a view.html (a synthetic plan from viewer/test/make_fixture.cpp,
// or a real one such as the Pipe scene's) in Debian's chromium (software WebGL) and checks what a
// person would: the page opens without errors or network, the canvas shows something, every layer
// switch changes the picture, the panel shows the report's figures and stage times, the colour
// switch works, hovering a viewpoint names it, orbit, zoom and pan move the view, and playing the
// timeline raises the coverage figure up to the report's trajectory coverage. The time to open is
// printed.
//
//   node viewer/test/run.mjs VIEW.html [--large BIG.html] [--shots DIR] [--picture OUT.png [--picture-time S]]
//
// --picture saves, after the checks, a 1600x900 picture of the whole page (the panel too), framed as
// on opening, at S seconds into the flight (default: its end); the README's picture of the Pipe
// scene is this one (docs/viewer.md says how to regenerate it).
// Exit code 0 when every check passed, 1 otherwise (a missing chromium is a failure, not a skip).
import fs from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import { launch, openView, settle } from './browser.mjs';

const argv = process.argv.slice(2);
const opts = { html: null, large: null, shots: null, picture: null, pictureTime: null };
for (let i = 0; i < argv.length; i++) {
  if (argv[i] === '--large') opts.large = argv[++i];
  else if (argv[i] === '--shots') opts.shots = argv[++i];
  else if (argv[i] === '--picture') opts.picture = argv[++i];
  else if (argv[i] === '--picture-time') opts.pictureTime = Number(argv[++i]);
  else opts.html = argv[i];
}
if (!opts.html) {
  console.error('usage: node viewer/test/run.mjs VIEW.html [--large BIG.html] [--shots DIR] [--picture OUT.png [--picture-time S]]');
  process.exit(2);
}

const failures = [];
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
}

// ---- pictures ----
function decode(buf) {
  return PNG.sync.read(buf);
}
// Share of pixels whose colour moved by more than `tol` in any channel.
function changed(a, b, tol = 24) {
  if (a.width !== b.width || a.height !== b.height) return 1;
  let n = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    if (Math.abs(a.data[i] - b.data[i]) > tol || Math.abs(a.data[i + 1] - b.data[i + 1]) > tol ||
        Math.abs(a.data[i + 2] - b.data[i + 2]) > tol) n++;
  }
  return n / (a.width * a.height);
}
// The standard deviation of luminance: a blank or uniform canvas has almost none.
function luminanceStd(img) {
  let s = 0, s2 = 0;
  const n = img.width * img.height;
  for (let i = 0; i < img.data.length; i += 4) {
    const y = 0.2126 * img.data[i] + 0.7152 * img.data[i + 1] + 0.0722 * img.data[i + 2];
    s += y;
    s2 += y * y;
  }
  const m = s / n;
  return Math.sqrt(Math.max(0, s2 / n - m * m));
}

async function run() {
  const browser = await launch({ width: 1280, height: 800 });
  const errors = [], external = [];
  browser.context.on('request', (r) => {
    const u = r.url();
    if (!/^(file|data|blob):/.test(u)) external.push(u);
  });
  try {
    const { page, wallMs, pageMs } = await openView(browser.context, opts.html, {
      onPage(p) {
        p.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
        p.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
      },
    });
    const size = fs.statSync(opts.html).size;
    console.log(`time to open ${path.basename(opts.html)} (${(size / 1e6).toFixed(2)} MB): ${wallMs.toFixed(0)} ms ` +
      `until the first frame (${pageMs.toFixed(0)} ms of it in the page)`);
    await settle(page);
    const canvas = page.locator('#view');
    const shot = async (name) => {
      await settle(page);
      const buf = await canvas.screenshot();
      if (opts.shots) {
        fs.mkdirSync(opts.shots, { recursive: true });
        fs.writeFileSync(path.join(opts.shots, `${name}.png`), buf);
      }
      return decode(buf);
    };
    const info = await page.evaluate(() => {
      const v = window.fcplanViewer;
      return { layers: v.layers, flight: v.flight, report: JSON.parse(document.getElementById('fcplan-data').textContent).report };
    });

    // The canvas shows something.
    const base = await shot('open');
    const std = luminanceStd(base);
    check(std > 12, `canvas is not blank (luminance std ${std.toFixed(1)} > 12)`);

    // Framing: every viewpoint is on screen when the page opens.
    const offscreen = await page.evaluate(() => {
      const v = window.fcplanViewer, c = document.getElementById('view');
      let out = 0;
      for (let i = 0; i < v.state.viewpointCount; i++) {
        const s = v.viewpointScreen(i);
        if (!s.inFront || s.x < 0 || s.y < 0 || s.x > c.clientWidth || s.y > c.clientHeight) out++;
      }
      return out;
    });
    check(offscreen === 0, `the opening view frames the scene (${offscreen} viewpoints off screen)`);

    // Every layer switch changes the picture, and switching back restores it.
    for (const id of info.layers) {
      const disabled = await page.locator(`#layer-${id}`).isDisabled();
      if (disabled) { check(false, `layer ${id} has data in the fixture`); continue; }
      await page.click(`label[for=layer-${id}]`);
      const off = await shot(`layer-${id}-off`);
      const d = changed(base, off);
      // At least about a hundred pixels (0.01 %): the drone, far off at the start of a long flight, is small.
      check(d > 0.0001, `hiding layer "${id}" changes the picture (${(100 * d).toFixed(2)} % of pixels)`);
      await page.click(`label[for=layer-${id}]`);
      const back = changed(base, await shot(`layer-${id}-on`));
      check(back < 0.0005, `showing layer "${id}" again restores the picture (${(100 * back).toFixed(3)} % differ)`);
    }

    // The side panel: the report's key figures and the computation time of each stage.
    const panel = await page.evaluate(() => ({
      figures: document.getElementById('figures').textContent,
      timings: document.querySelectorAll('#timings .timing').length,
    }));
    const m = info.report.metrics, t = info.report.timings_ms || {};
    const fig = (v, d) => v.toLocaleString('en-US', { minimumFractionDigits: d, maximumFractionDigits: d });
    const shown = [fig(m.trajectory_coverage, 2), fig(m.path_length_m, 1), fig(m.execution_time_s, 1)];
    check(shown.every((v) => panel.figures.includes(v)),
      `the panel shows the report's coverage, path length and flight time (${shown.join(', ')})`);
    const stages = ['decomposition', 'viewpoints', 'planning', 'trajectory', 'path_total'].filter((k) => typeof t[k] === 'number');
    check(stages.length === 5 && panel.timings === stages.length,
      `the panel shows the computation time of each stage (${panel.timings} rows for ${stages.join(', ')})`);

    // The colour switch.
    await page.click('#colour-mode label:has(#colour-seen)');
    const seen = await shot('colour-seen');
    check(changed(base, seen) > 0.001, 'colouring by seen / unseen changes the picture');
    check((await page.textContent('#legend')).includes('never seen'), 'the legend explains seen / unseen');
    // The photo colouring (0, 1, 2, 3 or more photos) and the photos' ticks under the timeline.
    if (!(await page.isDisabled('#colour-photos'))) {
      await page.click('#colour-mode label:has(#colour-photos)');
      const photos = await shot('colour-photos');
      check(changed(base, photos) > 0.001, 'colouring by the photos that see each point changes the picture');
      check((await page.textContent('#legend')).includes('Photos that see a point'), 'the legend explains the photo colouring');
      const ticks = await page.evaluate(() => {
        const c = document.getElementById('photo-marks');
        if (c.hidden || c.width === 0) return 0;
        const px = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let n = 0;
        for (let i = 3; i < px.length; i += 4) n += px[i] > 0;
        return n;
      });
      check(ticks > 0, `the photos are marked under the timeline (${ticks} pixels)`);
    } else {
      console.log('note: this page has no per-point photo views (no photos.csv): photo colouring not checked');
    }
    // The unseen points coloured by why no viewpoint sees them, with the reasons' counts.
    if (!(await page.isDisabled('#colour-reasons'))) {
      await page.click('#colour-mode label:has(#colour-reasons)');
      const reasons = await shot('colour-reasons');
      check(changed(base, reasons) > 0.001, 'colouring by why a point is unseen changes the picture');
      const text = await page.textContent('#legend');
      check(text.includes('Why no viewpoint sees a point') && text.includes('not chosen') && text.includes('enclosed'),
        'the legend names the reasons');
    } else {
      console.log('note: this page has no unseen reasons (no unseen.csv): reason colouring not checked');
    }
    await page.click('#colour-mode label:has(#colour-subspace)');

    // Hovering a viewpoint shows its tooltip and highlights its frustum.
    const target = await page.evaluate(() => {
      const v = window.fcplanViewer;
      for (let i = 0; i < v.state.viewpointCount; i++) {
        const s = v.viewpointScreen(i);
        if (s.inFront) return { i, ...s };
      }
      return null;
    });
    const box = await canvas.boundingBox();
    await page.mouse.move(box.x + target.x, box.y + target.y);
    await page.waitForFunction(() => !document.getElementById('tooltip').hidden, null, { timeout: 10000 }).catch(() => {});
    const tip = (await page.textContent('#tooltip')) || '';
    const hovered = await page.evaluate(() => window.fcplanViewer.state.hovered);
    check(await page.isVisible('#tooltip') && /Viewpoint \d+/.test(tip) && /sees [\d,]+ points/.test(tip) && /pitch/.test(tip),
      `hovering viewpoint ${hovered} shows its index, pose and seen count ("${tip.replace(/\s+/g, ' ').slice(0, 80)}")`);
    check(changed(base, await shot('hover')) > 0.0002, 'the hovered viewpoint is highlighted');
    await page.mouse.click(box.x + target.x, box.y + target.y);
    const fly = await page.evaluate((i) => {
      const v = window.fcplanViewer, p = v.dronePose();
      return { t: v.state.t, end: v.flight.end, p, i };
    }, hovered);
    const vp = await page.evaluate((i) => window.fcplanViewer.viewpointPose(i), hovered);
    const gap = Math.hypot(fly.p.x - vp[0], fly.p.y - vp[1], fly.p.z - vp[2]);
    check(fly.t < fly.end && gap < 0.5, `clicking viewpoint ${hovered} puts the drone there (t = ${fly.t.toFixed(1)} s, ${gap.toFixed(2)} m away)`);
    await page.evaluate(() => window.fcplanViewer.seek(window.fcplanViewer.flight.end));
    await page.mouse.move(box.x + 4, box.y + box.height - 120);
    await page.waitForFunction(() => document.getElementById('tooltip').hidden, null, { timeout: 10000 }).catch(() => {});
    check(await page.isHidden('#tooltip'), 'the tooltip goes away with the pointer');

    // Orbit (drag) and zoom (wheel) move the view; F frames it again.
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 30, { steps: 6 });
    await page.mouse.up();
    check(changed(base, await shot('orbit')) > 0.01, 'dragging orbits the view');
    await page.mouse.wheel(0, -400);
    check(changed(base, await shot('zoom')) > 0.01, 'the wheel zooms');
    // A pan moves every viewpoint on screen the way of the drag (an orbit would move the near and
    // the far side in opposite directions).
    const screen = () => page.evaluate(() => {
      const v = window.fcplanViewer;
      return Array.from({ length: v.state.viewpointCount }, (_, i) => v.viewpointScreen(i));
    });
    const before = await screen();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down({ button: 'right' });
    await page.mouse.move(box.x + box.width / 2 + 150, box.y + box.height / 2 + 40, { steps: 6 });
    await page.mouse.up({ button: 'right' });
    await settle(page);
    const after = await screen();
    const along = before.map((b, i) => (after[i].x - b.x) * 150 + (after[i].y - b.y) * 40).filter((_, i) => before[i].inFront);
    check(along.length > 0 && along.every((d) => d > 0), `right-dragging pans the view (${along.filter((d) => d > 0).length} of ${along.length} viewpoints moved with the drag)`);
    await page.keyboard.press('f');
    check(changed(base, await shot('frame')) < 0.002, 'F frames the scene as it opened');

    // The timeline: from the start, playing raises the coverage figure; the end matches the report.
    const coverage = async () => parseFloat((await page.textContent('#coverage-value')).replace(/,/g, ''));
    await page.locator('#scrub').fill('0');
    const c0 = await coverage();
    const start = await shot('timeline-start');
    check(changed(base, start) > 0.01, 'at the start of the timeline the unseen points are grey');
    const pose0 = await page.evaluate(() => window.fcplanViewer.state.t);
    await page.click('#play');
    // Until 20 s of flight have played (a few frames; software WebGL on a loaded machine is slow).
    await page.waitForFunction((t0) => window.fcplanViewer.state.t > t0 + 20, pose0, { timeout: 90000 }).catch(() => {});
    await page.click('#play');
    const c1 = await coverage();
    const t1 = await page.evaluate(() => window.fcplanViewer.state.t);
    check(t1 > pose0, `playing moves the playhead (${pose0.toFixed(1)} s -> ${t1.toFixed(1)} s)`);
    check(c1 > c0, `playing raises the coverage figure (${c0} % -> ${c1} %)`);
    check(changed(start, await shot('timeline-played')) > 0.002, 'points turn from grey to colour and the drone moves');
    await page.evaluate(() => window.fcplanViewer.seek(window.fcplanViewer.flight.end));
    const cEnd = await coverage();
    const expected = info.report.metrics.trajectory_coverage;
    check(Math.abs(cEnd - expected) < 0.051, `coverage at the end (${cEnd} %) is the report's trajectory coverage (${expected.toFixed(2)} %)`);

    check(errors.length === 0, `no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
    check(external.length === 0, `no network requests${external.length ? ': ' + external.slice(0, 3).join(', ') : ''}`);

    if (opts.picture) {
      const narrow = await page.evaluate(() => document.getElementById('view').clientWidth);
      await page.setViewportSize({ width: 1600, height: 900 });
      // The page resizes its canvas from a ResizeObserver: frame the view once it has.
      await page.waitForFunction((w) => document.getElementById('view').clientWidth > w, narrow, { timeout: 10000 });
      await settle(page);
      await page.evaluate((time) => {
        const v = window.fcplanViewer;
        v.setMode('subspace');
        v.frameAll();
        v.seek(time === null ? v.flight.end : v.flight.start + time);
      }, opts.pictureTime);
      await settle(page);
      fs.mkdirSync(path.dirname(path.resolve(opts.picture)), { recursive: true });
      await page.screenshot({ path: opts.picture });
      check(luminanceStd(decode(fs.readFileSync(opts.picture))) > 12, `saved the picture ${opts.picture} (not blank)`);
    }

    if (opts.large) {
      const { wallMs: w2, pageMs: p2 } = await openView(browser.context, opts.large);
      const n = await (browser.context.pages()[0]).evaluate(() => document.getElementById('layer-cloud').closest('label').textContent);
      const mb = fs.statSync(opts.large).size / 1e6;
      console.log(`time to open ${path.basename(opts.large)} (${mb.toFixed(2)} MB, ${n.replace(/\D+/g, ' ').trim()} points): ` +
        `${w2.toFixed(0)} ms until the first frame (${p2.toFixed(0)} ms of it in the page)`);
      check(mb < 5, `the large scene's page stays a few MB (${mb.toFixed(2)} MB < 5 MB)`);
      check(errors.length === 0, `no console errors on the large scene${errors.length ? ': ' + errors.join(' | ') : ''}`);
    }
  } finally {
    await browser.close();
  }
}

try {
  await run();
} catch (e) {
  check(false, `the browser test ran to the end: ${e.message}`);
}
console.log(failures.length ? `\n${failures.length} check(s) FAILED` : '\nall viewer checks passed');
process.exit(failures.length ? 1 : 0);
