// The arm 3-D view in the designer's arm project, in headless Chromium (--disable-gpu: WebGL
// through SwiftShader): the scene is drawn before any run; Run shows the planned trajectory; the
// waypoint slider (keyboard: End) and Play move the arm. Screenshots of the canvas are saved and
// checked not blank: many distinct colours and a large share of pixels unlike the background,
// both in the saved PNG (decoded in the page) and in the WebGL canvas read back; moving the arm
// changes the pixels.

import assert from 'node:assert/strict';
import { appendFileSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { test } from 'node:test';
import { projectFile, withStudio } from './support.mjs';

const TIMEOUT = 60_000;

// Pixel statistics of `el` (a canvas), or of the image `dataUrl` when given, computed in the
// page: distinct colours (quantised to 5 bits per channel), the share of pixels farther than 24
// (sum over channels) from the most common colour (the background), and a sample of the bytes.
async function measure(el, { dataUrl }) {
  let source = el;
  if (dataUrl) {
    source = new Image();
    source.src = dataUrl;
    await source.decode();
  }
  const w = dataUrl ? source.naturalWidth : source.width;
  const h = dataUrl ? source.naturalHeight : source.height;
  const c = document.createElement('canvas');
  c.width = w;
  c.height = h;
  const g = c.getContext('2d', { willReadFrequently: true });
  g.drawImage(source, 0, 0);
  const d = g.getImageData(0, 0, w, h).data;
  const counts = new Map();
  for (let i = 0; i < d.length; i += 4) {
    const key = ((d[i] >> 3) << 10) | ((d[i + 1] >> 3) << 5) | (d[i + 2] >> 3);
    counts.set(key, (counts.get(key) ?? 0) + 1);
  }
  let bg = 0;
  let best = -1;
  for (const [k, n] of counts) if (n > best) [bg, best] = [k, n];
  const rgb = [(bg >> 10) << 3, ((bg >> 5) & 31) << 3, (bg & 31) << 3];
  let far = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (Math.abs(d[i] - rgb[0]) + Math.abs(d[i + 1] - rgb[1]) + Math.abs(d[i + 2] - rgb[2]) > 24) far += 1;
  }
  const sample = [];
  for (let i = 0; i < d.length; i += 4 * 37) sample.push(d[i], d[i + 1], d[i + 2]);
  return { width: w, height: h, colours: counts.size, foreground: far / (w * h), sample };
}

function assertNotBlank(stats, what) {
  assert.ok(stats.width > 100 && stats.height > 100, `${what}: ${stats.width}x${stats.height}`);
  assert.ok(stats.colours >= 40, `${what}: only ${stats.colours} distinct colours`);
  assert.ok(stats.foreground >= 0.1,
    `${what}: only ${(100 * stats.foreground).toFixed(1)} % of the pixels differ from the background`);
}

// The share of sampled bytes that differ by more than 8 between two measurements.
function changed(a, b) {
  let n = 0;
  for (let i = 0; i < a.sample.length; ++i) if (Math.abs(a.sample[i] - b.sample[i]) > 8) n += 1;
  return n / a.sample.length;
}

// A click-to-drawn timing (docs/benchmarks.md, "Studio in the browser"): measured, printed and
// kept in the output folder, never asserted.
function recordTiming(out, name, ms) {
  console.log(`timing ${name}: ${ms.toFixed(0)} ms`);
  appendFileSync(join(out, 'timings.jsonl'), `${JSON.stringify({ name, ms, at: new Date().toISOString() })}\n`);
}

// Every WebGL context the page makes, and every shader program it links, counted in
// window.__webglContexts and window.__programsLinked.
async function countWebGL(page) {
  await page.addInitScript(() => {
    window.__webglContexts = 0;
    window.__programsLinked = 0;
    for (const gl of [globalThis.WebGLRenderingContext, globalThis.WebGL2RenderingContext].filter(Boolean)) {
      const link = gl.prototype.linkProgram;
      gl.prototype.linkProgram = function (...args) {
        window.__programsLinked += 1;
        return link.apply(this, args);
      };
    }
    for (const proto of [HTMLCanvasElement.prototype, globalThis.OffscreenCanvas?.prototype].filter(Boolean)) {
      const get = proto.getContext;
      proto.getContext = function (kind, ...rest) {
        const ctx = get.call(this, kind, ...rest);
        if (ctx && /^(webgl|webgl2|experimental-webgl)$/.test(kind) && !this.__counted) {
          this.__counted = true;
          window.__webglContexts += 1;
        }
        return ctx;
      };
    }
  });
}

test('the arm 3-D view renders in the designer (not blank, animated)', { timeout: 540_000 }, async () => {
  await withStudio('arm_view', { args: ['--project', projectFile('arm')] }, async ({ studio, page, out }) => {
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    // All views share one renderer (a context per view cost its creation and a shader compile
    // each, seconds in a software renderer).
    await countWebGL(page);
    const webglContexts = () => page.evaluate(() => window.__webglContexts);
    const programsLinked = () => page.evaluate(() => window.__programsLinked);
    await page.goto(studio.url);
    await page.waitForSelector('body[data-ready=true]', { timeout: TIMEOUT });
    // The page has an arm project: once idle it loads the 3-D view and compiles its shaders.
    await page.waitForSelector('html[data-views-preloaded=arm]', { timeout: TIMEOUT });
    const warmed = await programsLinked();
    assert.ok(warmed >= 4, `the warm-up compiled ${warmed} shader programs`);
    await page.selectOption('#project', 'arm');
    const openStart = Date.now();
    await page.click('#start');
    await page.waitForSelector('#design:not([hidden]) .panel', { timeout: TIMEOUT });
    const panel = page.locator('.panel').first();
    const env = await panel.getAttribute('data-environment');

    // 1. The scene before any run: table, vase, person and the arm at its start.
    const view = panel.locator('[data-rendered="true"]');
    await view.waitFor({ timeout: TIMEOUT });
    recordTiming(out, 'arm first canvas drawn after Start designing', Date.now() - openStart);
    const canvas = panel.locator('canvas');
    assert.equal(await canvas.count(), 1, 'one canvas in the panel');
    const views = await page.locator('.arm-view').count();
    assert.ok(views >= 6, `the arm project has ${views} views (3 panels, 3 joint views)`);
    assert.equal(await webglContexts(), 1, 'one WebGL context for every view');
    // Each panel drew its scene once (a resize to the same size used to clear it and draw again).
    const frames = (selector) => page.evaluate(async (sel) => {
      for (let i = 0; i < 3; i++) await new Promise((r) => requestAnimationFrame(r));
      return [...document.querySelectorAll(sel)].map((e) => Number(e.dataset.frames));
    }, selector);
    assert.deepEqual(await frames('.panel [data-rendered="true"]'), [1, 1, 1], 'one frame per panel');
    // The joint mode's views, hidden so far, are drawn once shown (and not blank).
    assert.equal(await page.locator('#joint [data-rendered="true"]').count(), 0, 'hidden views are not drawn');
    await page.getByRole('radio', { name: /^Joint:/ }).check();
    const jointViews = page.locator('#joint .view');
    await page.waitForFunction((n) => document.querySelectorAll('#joint [data-rendered="true"]').length === n,
      await jointViews.count(), { timeout: TIMEOUT });
    assertNotBlank(await jointViews.last().locator('canvas').evaluate(measure, { dataUrl: null }), 'a joint view');
    await page.getByRole('radio', { name: /^Independent: one proxy/ }).check();
    assertNotBlank(await canvas.evaluate(measure, { dataUrl: null }), `${env}: scene before a run (canvas)`);

    // 2. Run: the planned trajectory is drawn (arm at waypoint 1, end-effector path).
    await panel.locator('button.run').click();
    await panel.locator('[data-shown-plans="1"]').waitFor({ timeout: TIMEOUT });
    await panel.locator('.plan-info', { hasText: 'waypoints' }).waitFor({ timeout: TIMEOUT });
    // The smoothness cost the planner also maximised is shown after θ·φ (a move costs: < 0).
    assert.match(await panel.locator('.plan-info').innerText(), /reward −?[\d.]+ under these weights \+ fixed reward −[\d.]+/);
    const readout = panel.locator('.arm-waypoint-value');
    const total = Number((await readout.textContent()).split('/')[1]);
    assert.ok(total >= 2, `the trajectory has ${total} waypoints`);
    const shot = join(out, `arm-view-${env}.png`);
    await canvas.screenshot({ path: shot });
    const png = `data:image/png;base64,${readFileSync(shot).toString('base64')}`;
    const fromPng = await canvas.evaluate(measure, { dataUrl: png });
    assertNotBlank(fromPng, `${env}: saved screenshot ${shot}`);
    const first = await canvas.evaluate(measure, { dataUrl: null });
    assertNotBlank(first, `${env}: canvas after Run`);

    // 3. The waypoint slider by keyboard: End shows the last waypoint; the arm has moved.
    const slider = panel.locator('input.arm-waypoint');
    await slider.focus();
    await page.keyboard.press('End');
    await page.waitForFunction((el) => {
      const [at, of] = el.textContent.split('/').map((x) => Number(x.trim()));
      return at === of;
    }, await readout.elementHandle());
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const last = await canvas.evaluate(measure, { dataUrl: null });
    assert.ok(changed(first, last) > 0.001, `moving to the last waypoint changed ${(100 * changed(first, last)).toFixed(2)} % of the sampled pixels`);
    await canvas.screenshot({ path: join(out, `arm-view-${env}-last-waypoint.png`) });

    // 4. Play runs the animation from the start to the end, then stops (the button reads Play again).
    const play = panel.locator('button.arm-play');
    await play.click();
    await page.waitForFunction((el) => el.textContent === 'Play', await play.elementHandle(), { timeout: TIMEOUT });
    assert.equal(await readout.textContent(), `${total} / ${total}`);

    // 5. Camera: a drag rotates the view (pixels change); Reset view brings it back.
    const box = await canvas.boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2 + 30, { steps: 6 });
    await page.mouse.up();
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const rotated = await canvas.evaluate(measure, { dataUrl: null });
    assert.ok(changed(last, rotated) > 0.01, 'dragging rotated the view');
    assertNotBlank(rotated, `${env}: rotated view`);
    await page.screenshot({ path: join(out, 'arm-view-designer.png'), fullPage: true });

    // 3. Combine (independent) of the arm: click to histograms and preview canvases drawn.
    await page.locator('#independent').evaluate((el) => el.scrollIntoView());
    const combineStart = Date.now();
    await page.getByRole('button', { name: 'Combine' }).click();
    await page.waitForSelector('#combine-progress[data-state=done]', { timeout: 300_000 });
    await page.waitForSelector('#posterior .marginal svg.histogram');
    await page.locator('#previews [data-rendered="true"]').first().waitFor({ timeout: TIMEOUT });
    recordTiming(out, 'arm Combine click to histograms and previews', Date.now() - combineStart);
    assert.ok(await page.locator('#previews .arm-view').count() >= 1, 'preview views');
    await page.waitForFunction(() => [...document.querySelectorAll('#previews .view')].every((v) => v.dataset.rendered === 'true'));
    const previewFrames = await frames('#previews [data-rendered="true"]');
    assert.ok(previewFrames.length >= 1 && previewFrames.every((n) => n === 1), `one frame per preview: ${previewFrames}`);
    assert.equal(await webglContexts(), 1, 'the previews draw with the same WebGL context');
    // Every program the views used was compiled by the warm-up, none after a click.
    assert.equal(await programsLinked(), warmed, 'no shader program compiled after the warm-up');
    assert.deepEqual(errors, [], 'no page errors');
  });
});

// A participant of an arm study: the study page loads the 3-D view and compiles its shaders
// while the instructions are read, so the condition's environments draw with no compile.
test('an arm study page preloads the 3-D view', { timeout: 540_000 }, async () => {
  const token = 'e2e-arm-admin';
  await withStudio('arm_study', { args: ['--project', projectFile('arm')], env: { IRD_STUDIO_ADMIN_TOKEN: token } },
    async ({ studio, page }) => {
      const project = await (await fetch(new URL('api/projects/arm', studio.url))).json();
      const truth = Object.fromEntries(project.features.map((f) => [f, (project.proxy_space.lo[f] + project.proxy_space.hi[f]) / 2]));
      const res = await fetch(new URL('api/admin/studies', studio.url), {
        method: 'POST',
        headers: { Authorization: `Bearer ${token}`, 'Content-Type': 'application/json' },
        body: JSON.stringify({ title: 'arm e2e', project: 'arm', truth, order: 'independent_first', participants: 1 }),
      });
      assert.equal(res.status, 201, await res.clone().text());
      const { participants } = await res.json();
      await countWebGL(page);
      await page.goto(new URL(participants[0].link, studio.url).href);
      await page.waitForSelector('#stage[data-stage="instructions"]', { timeout: TIMEOUT });
      await page.waitForSelector('html[data-views-preloaded=arm]', { timeout: TIMEOUT });
      const warmed = await page.evaluate(() => window.__programsLinked);
      assert.ok(warmed >= 4, `the warm-up compiled ${warmed} shader programs`);
      await page.click('#start');
      const views = page.locator('#condition figure.study-view');
      await views.first().waitFor({ timeout: TIMEOUT });
      const n = await views.count();
      assert.equal(n, project.environments.length, 'one view per environment');
      await page.waitForFunction((k) => document.querySelectorAll('#condition figure.study-view [data-rendered="true"]').length === k,
        n, { timeout: TIMEOUT });
      assert.equal(await page.evaluate(() => window.__webglContexts), 1, 'one WebGL context');
      assert.equal(await page.evaluate(() => window.__programsLinked), warmed, 'no shader program compiled after the warm-up');
    });
});
