// A designer can see how the planner fared (issue 8, part 2): in an arm project whose planner may
// take only one convex step, a Run's plan and a Combine's proxy tables say "not converged" in the
// page, as a person sees it, instead of passing as good plans.

import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { test } from 'node:test';
import { repo, withStudio } from './support.mjs';

const TIMEOUT = 240_000;

// The bundled arm training set with a planner stopped after one convex step, and a small project.
function limitedProject() {
  const dir = mkdtempSync(join(tmpdir(), 'ird-e2e-status-'));
  const world = JSON.parse(readFileSync(join(repo, 'examples', 'arm', 'train3.json'), 'utf8'));
  world.domain.planner = { ...(world.domain.planner ?? {}), max_convexify_iterations: 1 };
  writeFileSync(join(dir, 'world.json'), JSON.stringify(world));
  writeFileSync(join(dir, 'project.json'), JSON.stringify({
    format: 'ird.project',
    id: 'arm-limited',
    title: 'Arm, one convex step',
    world: 'world.json',
    preview: { count: 1, seed: 11 },
    inference: { beta: 20, proxies: 12, seed: 1, sampler: { chains: 2, warmup: 200, samples: 200 }, risk_averse: { samples: 4 } },
  }));
  return dir;
}

test('plans that did not converge say so after Run and after Combine', { timeout: 600_000 }, async () => {
  const dir = limitedProject();
  try {
    await withStudio('plan_status', { args: ['--project', join(dir, 'project.json')] }, async ({ studio, page, browser }) => {
      await page.goto(studio.url);
      await page.waitForSelector('body[data-ready=true]', { timeout: TIMEOUT });
      await page.selectOption('#project', 'arm-limited');
      await page.click('#start');
      await page.waitForSelector('#design:not([hidden]) .panel', { timeout: TIMEOUT });
      const panel = page.locator('.panel').first();

      // Run: the plan's text names its status and the planner's reason.
      await panel.locator('button.run').click();
      const info = panel.locator('.plan-info', { hasText: 'waypoints' });
      await info.waitFor({ timeout: TIMEOUT });
      assert.match(await info.innerText(), /Not converged: /, 'the Run reports the iteration limit');

      // Combine: the posterior's line counts the proxy tables' plans that did not converge.
      await page.getByRole('button', { name: 'Combine' }).click();
      await page.waitForSelector('#combine-progress[data-state=done]', { timeout: TIMEOUT });
      const status = await page.locator('#posterior .posterior-status').innerText();
      assert.match(status, /of 12 plans in the proxy table of \S+: \d+ did not converge/, status);
      assert.deepEqual(browser.errors, [], 'no errors in the page');
    });
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
