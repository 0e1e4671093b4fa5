// Click-to-drawn timings of the studio in a real browser (issue 9's targets, docs/benchmarks.md
// "Studio in the browser"): starts `ird studio` on a fresh database, then per repetition a fresh
// Chromium profile (nothing cached, as a first visit) that
//   grid: opens the grid project, presses Run RUNS times in the first environment (click to the
//         run count updated after the path is drawn), then Combine (click to the histograms);
//   arm:  opens the arm project (Start designing to the first panel's first WebGL frame, the
//         three.js chunk's fetch and parse included), then Combine (click to the histograms and
//         the first preview canvas drawn).
// Each measure is taken twice: "page", in the page itself, from the click event's timestamp to
// the frame after the result is in the document (a requestAnimationFrame callback once the DOM
// shows it, then a task after that frame: what a person sees); and "playwright", around
// Playwright's click and wait (adds the automation's round trips and polling, tens of ms on a
// loaded machine). Prints p50 / p95 / max per measure and writes every sample to OUT (JSON lines).
// Measured, never asserted: this is a benchmark, run by hand, not a test.
//
//   cd web && IRD_BIN=../build/apps/ird node bench/click_to_drawn.mjs [--reps 5] [--runs 20]
//       [--cache-dir DIR] [--out FILE] [--only grid|arm] [--label TEXT]
//
// --cache-dir: the proxy tables' disk cache (default: the server's default, so a machine that
// ran the studio once loads them in milliseconds; a fresh folder measures a first start). The
// script waits until the server has its tables before timing and prints how long that took.
// --label: what is measured, for the table's heading (default: the checkout's commit; set it when
// IRD_BIN / IRD_WEB_DIST are another build's).

import { execSync } from 'node:child_process';
import { appendFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { launchBrowser, projectFile, startStudio, outDir } from '../e2e/support.mjs';

const { values: opts } = parseArgs({
  options: {
    reps: { type: 'string', default: '5' },
    runs: { type: 'string', default: '20' },
    'cache-dir': { type: 'string' },
    out: { type: 'string' },
    only: { type: 'string' },
    label: { type: 'string' },
  },
});
const reps = Number(opts.reps);
const runsPerRep = Number(opts.runs);
const out = opts.out ?? join(outDir(), 'click_to_drawn.jsonl');
writeFileSync(out, '');
const samples = new Map(); // measure → [ms]
const load = () => execSync('cat /proc/loadavg').toString().split(' ').slice(0, 3).join(' ');

function record(name, { page, playwright }, rep) {
  if (!samples.has(name)) samples.set(name, { page: [], playwright: [] });
  samples.get(name).page.push(page);
  samples.get(name).playwright.push(playwright);
  appendFileSync(out, `${JSON.stringify({ name, page, playwright, rep, load: load(), at: new Date().toISOString() })}\n`);
}

// Nearest-rank quantile of sorted values.
const quantile = (sorted, q) => sorted[Math.min(sorted.length - 1, Math.max(0, Math.ceil(q * sorted.length) - 1))];

async function waitTables(studio, project) {
  const t0 = Date.now();
  // The server's stderr says when a project's tables are ready ("proxy tables ... in N s").
  const re = new RegExp(`project ${project}: proxy tables .* (loaded from the cache|built and cached) in ([0-9.]+) s`);
  for (;;) {
    const m = re.exec(studio.stderr());
    if (m) return { how: m[1], seconds: Number(m[2]), waited: (Date.now() - t0) / 1000 };
    if (Date.now() - t0 > 900_000) throw new Error(`no tables for ${project} after 15 min`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

// In the page: window.__bench.arm(what, arg) waits for the next click, then resolves to the ms
// from that click's event timestamp to a task after the first frame in which `what` holds.
const PAGE_PROBES = () => {
  const probes = {
    runs: (n) => document.querySelector('.panel .run-count')?.dataset.runs === String(n),
    histograms: (kept) => document.querySelectorAll('#posterior-history option').length > kept &&
      document.querySelector('#posterior .marginal svg.histogram') !== null,
    previews: (kept) => probes.histograms(kept) && document.querySelector('#previews [data-rendered="true"]') !== null,
    canvas: () => document.querySelector('.panel [data-rendered="true"]') !== null,
  };
  window.__bench = {
    arm(what, arg) {
      return new Promise((resolve) => {
        document.addEventListener('click', (e) => {
          const t0 = e.timeStamp;
          window.__lag = performance.now() - t0; // the click's handling delay (diagnostic)
          const check = () => {
            if (!probes[what](arg)) return false;
            requestAnimationFrame(() => {
              const ch = new MessageChannel();
              ch.port1.onmessage = () => resolve(performance.now() - t0);
              ch.port2.postMessage(0);
            });
            return true;
          };
          if (check()) return;
          const mo = new MutationObserver(() => { if (check()) mo.disconnect(); });
          mo.observe(document.documentElement, { subtree: true, childList: true, attributes: true });
        }, { capture: true, once: true });
      });
    },
  };
};

// Clicks `target` (a locator) and resolves to {page, playwright} ms until `what` holds.
async function timedClick(page, target, what, arg, waitOutside) {
  await page.evaluate(([w, a]) => { window.__pending = window.__bench.arm(w, a); }, [what, arg]);
  const t0 = performance.now();
  await target.click();
  await waitOutside();
  const playwright = performance.now() - t0;
  const ms = await page.evaluate(() => window.__pending);
  if (process.env.BENCH_DEBUG) console.log(what, 'lag', await page.evaluate(() => window.__lag), 'page', ms, 'pw', playwright);
  return { page: ms, playwright };
}

async function openProject(page, url, id) {
  await page.addInitScript(PAGE_PROBES);
  await page.goto(url);
  await page.waitForSelector('body[data-ready=true]');
  await page.selectOption('#project', id);
}

// Combine (independent) to its histograms, and with `previews` to the first preview drawn. The
// new posterior is known by the picker listing one more posterior (it keeps every one).
async function combine(page, { previews }) {
  await page.getByRole('radio', { name: /^Independent: the proxies/ }).check();
  const kept = await page.locator('#posterior-history option').count();
  const what = previews ? 'previews' : 'histograms';
  return timedClick(page, page.getByRole('button', { name: 'Combine' }), what, kept, () =>
    page.waitForFunction(([w, k]) => window.__bench && document.querySelectorAll('#posterior-history option').length > k &&
      document.querySelector('#posterior .marginal svg.histogram') &&
      (w === 'histograms' || document.querySelector('#previews [data-rendered="true"]')), [what, kept],
    { timeout: 600_000, polling: 100 }));
}

async function gridRep(studio, rep) {
  const browser = await launchBrowser();
  try {
    const { page } = browser;
    await openProject(page, studio.url, 'grid');
    const first = page.locator('.panel').first();
    const run = first.getByRole('button', { name: 'Run' });
    await page.click('#start');
    await page.waitForSelector('#design:not([hidden]) .panel');
    for (let i = 0; i < runsPerRep + 1; i++) {
      const n = Number(await first.locator('.run-count').getAttribute('data-runs'));
      const t = await timedClick(page, run, 'runs', n + 1, () => first.locator(`.run-count[data-runs="${n + 1}"]`).waitFor());
      if (i > 0) record('grid Run', t, rep); // the first Run warms the page
    }
    // The automation's own cost: Playwright's click on the panel's heading (no handler, nothing
    // to wait for): its actionability checks wait for the element to be stable over two frames.
    for (let i = 0; i < runsPerRep; i++) {
      const t0 = performance.now();
      await first.locator('h3').click();
      record('playwright click alone (no work)', { page: NaN, playwright: performance.now() - t0 }, rep);
    }
    record('grid Combine', await combine(page, { previews: false }), rep);
    record('grid Combine (second)', await combine(page, { previews: false }), rep);
    if (browser.errors.length) console.error(`grid rep ${rep}: page errors: ${browser.errors.join('; ')}`);
  } finally {
    await browser.close();
  }
}

async function armRep(studio, rep) {
  const browser = await launchBrowser();
  try {
    const { page } = browser;
    await openProject(page, studio.url, 'arm');
    record('arm first canvas', await timedClick(page, page.locator('#start'), 'canvas', null, () =>
      page.locator('.panel').first().locator('[data-rendered="true"]').waitFor({ timeout: 120_000 })), rep);
    record('arm Combine', await combine(page, { previews: true }), rep);
    if (browser.errors.length) console.error(`arm rep ${rep}: page errors: ${browser.errors.join('; ')}`);
  } finally {
    await browser.close();
  }
}

const args = ['--project', projectFile('grid'), '--project', projectFile('arm')];
if (opts['cache-dir']) args.push('--cache-dir', opts['cache-dir']);
const loadStart = load();
const studio = await startStudio({ args, timeoutMs: 120_000 });
try {
  for (const p of ['grid', 'arm']) {
    const t = await waitTables(studio, p);
    console.log(`tables ${p}: ${t.how} in ${t.seconds} s (waited ${t.waited.toFixed(1)} s)`);
  }
  for (let rep = 0; rep < reps; rep++) {
    if (opts.only !== 'arm') await gridRep(studio, rep);
    if (opts.only !== 'grid') await armRep(studio, rep);
    console.log(`rep ${rep + 1}/${reps} done (load ${load()})`);
  }
} finally {
  await studio.stop();
}

const commit = (() => {
  try {
    return execSync('git rev-parse --short HEAD').toString().trim();
  } catch {
    return '?';
  }
})();
console.log(`\nclick to drawn, ms (${opts.label ?? `checkout ${commit}`}, ${reps} repetitions, load ${loadStart} at start, ${load()} at end)`);
console.log('| measure | n | page p50 | page p95 | page max | playwright p50 | playwright p95 |');
console.log('| --- | --- | --- | --- | --- | --- | --- |');
for (const [name, { page, playwright }] of samples) {
  const a = [...page].filter(Number.isFinite).sort((x, y) => x - y);
  const b = [...playwright].sort((x, y) => x - y);
  const f = (x) => (x === undefined ? '—' : x.toFixed(0));
  console.log(`| ${name} | ${b.length} | ${f(quantile(a, 0.5))} | ${f(quantile(a, 0.95))} | ${f(a.at(-1))} | ${f(quantile(b, 0.5))} | ${f(quantile(b, 0.95))} |`);
}
console.log(`samples: ${out}`);
