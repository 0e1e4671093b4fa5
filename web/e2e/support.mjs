// Shared by the browser tests: start `ird studio` on a free port with a fresh database, launch
// Debian's Chromium through playwright-core, and clean both up after.
//
// Environment (set by CTest, web/CMakeLists.txt):
//   IRD_BIN       the ird binary (required)
//   IRD_WEB_DIST  the built front end (default: web/dist next to this folder)
//   IRD_REPO      the source tree (default: two folders up), for examples/studio/*.json
//   IRD_E2E_OUT   where screenshots go (default: a temporary folder)
//   IRD_CHROMIUM  the browser (default: /usr/bin/chromium)

import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { createInterface } from 'node:readline';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
export const repo = resolve(process.env.IRD_REPO ?? join(here, '..', '..'));
export const webDist = resolve(process.env.IRD_WEB_DIST ?? join(here, '..', 'dist'));

/** The bundled project file `name` (examples/studio/NAME.json). */
export const projectFile = (name) => join(repo, 'examples', 'studio', `${name}.json`);

/** A folder for this test file's screenshots and downloads (created). */
export function outDir() {
  const dir = process.env.IRD_E2E_OUT ?? mkdtempSync(join(tmpdir(), 'ird-e2e-out-'));
  mkdirSync(dir, { recursive: true });
  return dir;
}

/**
 * Starts `ird studio --port 0 --db <tmp>/s.db --web <dist>` plus `args` (e.g. ['--project',
 * projectFile('grid')]) and waits for its first stdout line, `ird studio: http://HOST:PORT/`.
 * Resolves to {url, db, dir, stderr(), stop()}; `stop` kills the server and removes the folder.
 */
export async function startStudio({ args = [], env = {}, timeoutMs = 60_000, keepDir = null } = {}) {
  const bin = process.env.IRD_BIN;
  if (!bin) throw new Error('IRD_BIN is not set: run the browser tests through CTest (ctest -R studio_e2e)');
  if (!existsSync(join(webDist, 'index.html'))) throw new Error(`no front end at ${webDist}: build it (npm run build in web/)`);
  const dir = keepDir ?? mkdtempSync(join(tmpdir(), 'ird-e2e-'));
  const db = join(dir, 's.db');
  const proc = spawn(bin, ['studio', '--port', '0', '--db', db, '--web', webDist, ...args], {
    env: { ...process.env, ...env },
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let errText = '';
  proc.stderr.on('data', (d) => {
    errText += d;
    if (errText.length > 200_000) errText = errText.slice(-100_000);
  });
  const exited = new Promise((res) => proc.once('exit', (code, signal) => res({ code, signal })));

  const url = await new Promise((res, rej) => {
    const timer = setTimeout(() => rej(new Error(`ird studio printed no URL in ${timeoutMs} ms; stderr:\n${errText}`)), timeoutMs);
    const lines = createInterface({ input: proc.stdout });
    lines.once('line', (line) => {
      clearTimeout(timer);
      const m = /^ird studio: (http:\/\/\S+\/)$/.exec(line.trim());
      if (m) res(m[1]);
      else rej(new Error(`unexpected first stdout line of ird studio: ${JSON.stringify(line)}`));
    });
    exited.then(({ code, signal }) => {
      clearTimeout(timer);
      rej(new Error(`ird studio exited (code ${code}, signal ${signal}) before printing its URL; stderr:\n${errText}`));
    });
  });

  return {
    url,
    db,
    dir,
    proc,
    stderr: () => errText,
    async stop({ removeDir = true } = {}) {
      if (proc.exitCode === null && proc.signalCode === null) {
        proc.kill('SIGKILL');
        await exited;
      }
      if (removeDir && !keepDir) rmSync(dir, { recursive: true, force: true });
    },
  };
}

/**
 * Launches headless Chromium with a fresh profile. Resolves to {context, page, close()}; the
 * page's console errors and uncaught exceptions are collected in `errors`.
 */
export async function launchBrowser({ viewport = { width: 1440, height: 1000 } } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'ird-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.IRD_CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    viewport,
    acceptDownloads: true,
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--no-first-run',
    ],
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const errors = [];
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() === 'error') errors.push(`console error: ${m.text()}`);
  });
  return {
    context,
    page,
    errors,
    async close() {
      await context.close().catch(() => {});
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/**
 * Runs `fn({studio, browser, page, out})` with a fresh server and browser, and always stops
 * both. On failure a screenshot `<name>-failure.png` is saved in the output folder.
 */
export async function withStudio(name, options, fn) {
  const out = outDir();
  const studio = await startStudio(options);
  let browser = null;
  try {
    browser = await launchBrowser(options?.browser);
    await fn({ studio, browser, page: browser.page, out });
  } catch (e) {
    if (browser) await browser.page.screenshot({ path: join(out, `${name}-failure.png`), fullPage: true }).catch(() => {});
    const tail = studio.stderr().split('\n').slice(-30).join('\n');
    e.message += `\n--- ird studio stderr (last lines) ---\n${tail}`;
    throw e;
  } finally {
    if (browser) await browser.close();
    await studio.stop();
  }
}
