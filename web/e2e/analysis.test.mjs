// The study's results and analysis on the admin page, as people use it: the admin creates a
// study through the form, two participants do the whole study on their pages (sliders by
// keyboard, Run, Submit, the questionnaire), the admin opens the study's results, sees a row
// per participant and condition, waits for the scoring and the analysis, and presses
// Download report and Download CSV. The report is the same file `ird analyze` writes of that
// CSV (docs/analysis.md), byte for byte.

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test } from 'node:test';
import { repo, withStudio } from './support.mjs';

const ADMIN_TOKEN = 'e2e-analysis-admin-token';
const TIMEOUT = 60_000;

// The grid project with small inference settings, so each submission is scored in seconds.
function smallProject() {
  const dir = mkdtempSync(join(tmpdir(), 'ird-e2e-analysis-'));
  const file = join(dir, 'grid-small.json');
  writeFileSync(file, JSON.stringify({
    format: 'ird.project', id: 'grid', title: 'grid (small)', world: join(repo, 'examples', 'grid', 'train5.json'),
    preview: { count: 1, seed: 3 },
    inference: { beta: 20, proxies: 150, seed: 1, sampler: { chains: 2, warmup: 200, samples: 200 }, risk_averse: { samples: 4 } },
    study: { test_count: 4, seed: 5 },
  }));
  return file;
}

// Each participant's answers (Q1..Q6 per condition) and the ease of use they give.
const ANSWERS = [
  { independent: [6, 2, 6, 5, 2, 3], joint: [2, 6, 3, 2, 6, 5] },
  { independent: [5, 3, 6, 6, 1, 2], joint: [3, 5, 2, 3, 5, 6] },
];
const ease = (q) => (q[0] + (8 - q[1]) + q[2] + q[3] + (8 - q[4]) + (8 - q[5])) / 6;
const shown = (x) => Number(x.toFixed(3)).toString();  // as the page prints it (displayNumber)

/** The admin signs in and creates a study of `participants` links through the form. */
async function createStudy(page, url, participants) {
  await page.goto(new URL('admin', url).href);
  await page.fill('#token', ADMIN_TOKEN);
  await page.press('#token', 'Enter');
  await page.waitForSelector('#create:not([hidden])', { timeout: TIMEOUT });
  await page.waitForSelector('#study-project option[value="grid"]', { state: 'attached' });
  await page.selectOption('#study-project', 'grid');
  await page.fill('#study-title', 'analysis e2e');
  await page.fill('#study-participants', String(participants));
  await page.check('input[name="order"][value="independent_first"]');
  await page.click('#create-submit');
  await page.waitForSelector('#detail:not([hidden]) #participant-table tbody tr', { timeout: TIMEOUT });
  const rows = page.locator('#participant-table tbody tr');
  assert.equal(await rows.count(), participants);
  const people = [];
  for (let i = 0; i < participants; ++i) {
    people.push({
      id: await rows.nth(i).getAttribute('data-participant'),
      href: await rows.nth(i).locator('a.participant-link').getAttribute('href'),
    });
  }
  return { study: await page.getAttribute('#detail', 'data-study'), people };
}

/** Moves a slider set's first slider by keyboard (`steps` to the right) and presses its Run. */
async function tuneAndRun(scope, page, steps) {
  const range = scope.locator('input[type="range"]').first();
  await range.focus();
  for (let i = 0; i < steps; ++i) await page.keyboard.press('ArrowRight');
  const before = Number(await scope.locator('.run-count').getAttribute('data-runs'));
  await scope.locator('button.run').click();
  await scope.locator(`.run-count:not([data-runs="${before}"])`).waitFor({ timeout: TIMEOUT });
}

/** A participant does the whole study on their own page and answers `answers`. */
async function participate(page, href, answers, steps) {
  await page.goto(href);
  await page.waitForSelector('#stage[data-stage="instructions"]', { timeout: TIMEOUT });
  await page.click('#start');
  for (let part = 0; part < 2; ++part) {
    const section = page.locator('#condition');
    await section.waitFor({ timeout: TIMEOUT });
    const condition = await section.getAttribute('data-condition');
    if (condition === 'independent') {
      const panels = page.locator('#condition article.panel');
      await panels.first().waitFor({ timeout: TIMEOUT });
      await tuneAndRun(panels.first(), page, steps);  // one environment tuned, the rest as they start
    } else {
      await tuneAndRun(page.locator('#condition .joint-controls'), page, steps);
    }
    await page.click('#submit-condition');
    if (part === 0) await page.waitForFunction((c) => document.querySelector('#condition')?.dataset.condition !== c, condition, { timeout: TIMEOUT });
  }
  await page.waitForSelector('#stage[data-stage="questionnaire"]', { timeout: TIMEOUT });
  for (const [condition, q] of Object.entries(answers))
    for (let i = 0; i < 6; ++i) await page.check(`input[name="${condition}-q${i + 1}"][value="${q[i]}"]`);
  await page.click('#submit-questionnaire');
  await page.waitForSelector('#stage[data-stage="done"]', { timeout: TIMEOUT });
}

/** Presses `button` and saves the download in `out`; returns {name, file}. */
async function download(page, button, out) {
  const [d] = await Promise.all([page.waitForEvent('download', { timeout: TIMEOUT }), page.click(button)]);
  const file = join(out, d.suggestedFilename());
  await d.saveAs(file);
  return { name: d.suggestedFilename(), file };
}

test('the admin page shows results as participants finish, then the analysis and its report', { timeout: 540_000 }, async () => {
  await withStudio('analysis', {
    args: ['--project', smallProject()],
    env: { IRD_STUDIO_ADMIN_TOKEN: ADMIN_TOKEN },
  }, async ({ studio, browser, page, out }) => {
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const { study, people } = await createStudy(page, studio.url, 3);
    // Opened at creation: a row per participant and condition, nobody complete yet.
    await page.waitForSelector(`#results-table tr[data-participant="${people[2].id}"][data-condition="joint"]`, { timeout: TIMEOUT });
    assert.match(await page.textContent('#results-status'), /once 2 participants are complete .*0 so far/);
    assert.equal(await page.isHidden('#analysis'), true);

    const participant = await browser.context.newPage();
    await participant.setViewportSize({ width: 1280, height: 800 });
    await participate(participant, new URL(people[0].href, studio.url).href, ANSWERS[0], 2);

    // The admin opens the study again: the first participant's rows fill in by themselves.
    await page.click('#refresh');
    await page.click(`#study-table tr[data-study="${study}"] button.open-study`);
    const row = (p, c) => `#results-table tr[data-participant="${p}"][data-condition="${c}"]`;
    await page.waitForFunction((sel) => document.querySelector(sel)?.children[1]?.textContent === 'done',
      row(people[0].id, 'joint'), { timeout: TIMEOUT });
    const time = await page.textContent(`${row(people[0].id, 'independent')} td[data-measure="total_seconds"]`);
    assert.ok(Number(time) > 0, `the first participant's time is shown, got "${time}"`);
    assert.equal(await page.textContent(`${row(people[0].id, 'joint')} td[data-measure="ease_of_use"]`), shown(ease(ANSWERS[0].joint)));
    assert.equal(await page.textContent(`${row(people[0].id, 'independent')} td.answers`), ANSWERS[0].independent.join(' '));
    assert.equal(await page.isHidden('#analysis'), true, 'no analysis with one participant');

    await participate(participant, new URL(people[1].href, studio.url).href, ANSWERS[1], 3);
    await participant.close();

    // Both scored: the analysis appears without a reload (the page asks every 5 s), and the
    // participant list and progress follow by themselves.
    await page.waitForSelector('#analysis:not([hidden])', { timeout: 240_000 });
    await page.waitForFunction((id) => document.querySelector(`#participant-table tr[data-participant="${id}"] .stage`)?.textContent.startsWith('done'),
      people[1].id, { timeout: TIMEOUT });
    await page.waitForFunction(() => document.querySelector('#detail-info')?.textContent.includes('2 of 3 done'), null, { timeout: TIMEOUT });
    assert.match(await page.textContent('#results-status'), /^2 complete participants/);
    assert.equal(await page.locator('#results-table tbody tr').count(), 6, 'three participants × two conditions');
    assert.equal(await page.textContent(`${row(people[2].id, 'independent')} td[data-measure="total_seconds"]`), '–');
    assert.equal(await page.locator('#effects-table tbody tr').count(), 6, 'one condition effect per measure');
    const easeRow = await page.textContent('#effects-table tr[data-measure="ease_of_use"]');
    const mean = (c) => shown((ease(ANSWERS[0][c]) + ease(ANSWERS[1][c])) / 2);
    assert.ok(easeRow.includes(`${mean('independent')} ±`) && easeRow.includes(`${mean('joint')} ±`),
      `ease of use means ${mean('independent')}, ${mean('joint')} in "${easeRow}"`);
    assert.match(easeRow, /F\(1, 1\) = /);
    const figure = page.locator('#analysis-figures img[data-file="conditions.svg"]');
    await figure.waitFor({ timeout: TIMEOUT });
    assert.ok((await figure.evaluate((img) => img.naturalWidth)) > 100, 'the figure is drawn');
    await page.locator('#analysis').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(out, 'analysis-admin.png'), fullPage: true });

    // Download report: self-contained HTML with the figures inline ...
    const report = await download(page, '#download-report', out);
    assert.equal(report.name, `analysis-${study}.html`);
    const html = readFileSync(report.file, 'utf8');
    assert.match(html, /<b>2<\/b> complete participants/);
    assert.match(html, /<svg/);
    assert.doesNotMatch(html, /<script/);
    assert.match(await page.textContent('#report-status'), new RegExp(`Downloaded analysis-${study}.html`));
    // ... and the very file `ird analyze` writes of the CSV the admin downloads.
    const csv = await download(page, '#export-csv', out);
    assert.equal(csv.name, `study-${study}.csv`);
    execFileSync(process.env.IRD_BIN, ['analyze', csv.name, '--out-dir', 'cli'], { cwd: out });
    assert.equal(readFileSync(join(out, 'cli', 'report.html'), 'utf8'), html, 'the page\'s report is ird analyze\'s');

    // A study without participants (possible through the API only) says so where the rows go.
    const auth = { 'Content-Type': 'application/json', Authorization: `Bearer ${ADMIN_TOKEN}` };
    const { truth } = await (await fetch(new URL(`/api/admin/studies/${study}`, studio.url), { headers: auth })).json();
    const r = await fetch(new URL('/api/admin/studies', studio.url), {
      method: 'POST',
      headers: auth,
      body: JSON.stringify({ title: 'empty', project: 'grid', truth, order: 'independent_first', participants: 0 }),
    });
    const body = await r.text();
    assert.equal(r.status, 201, body);
    const empty = JSON.parse(body).study;
    await page.click('#refresh');
    await page.click(`#study-table tr[data-study="${empty}"] button.open-study`);
    await page.waitForFunction(() => document.querySelector('#results-status')?.textContent.startsWith('No participants yet'), null, { timeout: TIMEOUT });
    assert.equal(await page.locator('#results-table tbody tr').count(), 0);
    assert.equal(await page.isHidden('#analysis'), true);
    assert.equal(await page.isHidden('#error'), true, 'no error banner for an empty study');
    assert.deepEqual(errors, [], 'no page errors');
  });
});
