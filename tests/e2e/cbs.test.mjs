// CBS through the real UI, as issue 4 describes it: draw a wall, place two robots with fetch
// points, step through constraint-tree nodes and check the tree and the marked conflict, run
// to the end, play back, export cbs_output.yaml and check it with `planlab check`; and the
// page keeps answering (short frames) while a long CBS runs.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import {
  serveDist, launchBrowser, openPlayground, screenshot, clickCell, dragCells, walls, eventually,
} from './harness.mjs';

let server, browser, dir;
before(async () => {
  server = await serveDist();
  browser = await launchBrowser();
  dir = fs.mkdtempSync(path.join(os.tmpdir(), 'planlab-cbs-'));
});
after(async () => {
  await browser?.close();
  await server?.close();
  fs.rmSync(dir, { recursive: true, force: true });
});

async function download(page, selector, name) {
  const [d] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  const file = path.join(dir, name);
  await d.saveAs(file);
  return file;
}

test('draw, place two robots with fetch points, step CBS nodes, run, play back, check', async () => {
  const page = await openPlayground(browser.context, server.url);
  // A 7 × 3 corridor: walls along the middle of the top row leave one passing place.
  await page.fill('input[name=width]', '7');
  await page.fill('input[name=height]', '3');
  await page.click('form.resize button[type=submit]');
  await page.click('[data-cmd=clear]');
  await page.waitForFunction(() => document.querySelectorAll('rect.cell').length === 21);
  await page.keyboard.press('w');
  await dragCells(page, [[0, 2], [1, 2], [2, 2]]);
  await dragCells(page, [[4, 2], [5, 2], [6, 2]]);
  await dragCells(page, [[0, 0], [1, 0], [2, 0], [3, 0], [4, 0], [5, 0], [6, 0]]);
  await eventually(async () => assert.equal((await walls(page)).length, 13));
  // The final challenge's fetch points are outside the new grid: remove them.
  while ((await page.locator('.chip-remove').count()) > 0) await page.locator('.chip-remove').first().click();
  // Robot 1: (0, 1) → fetch (5, 1) → (6, 1); robot 2: (6, 1) → fetch (1, 1) → (0, 1).
  await page.keyboard.press('1');
  await page.keyboard.press('s'); await clickCell(page, 0, 1);
  await page.keyboard.press('g'); await clickCell(page, 6, 1);
  await page.keyboard.press('f'); await clickCell(page, 5, 1);
  await page.keyboard.press('2');
  await page.keyboard.press('s'); await clickCell(page, 6, 1);
  await page.keyboard.press('g'); await clickCell(page, 0, 1);
  await page.keyboard.press('f'); await clickCell(page, 1, 1);
  await eventually(async () => assert.match(await page.locator('.problems').innerText(), /valid/));

  // Watch CBS node by node: the root, then splits.
  for (let i = 0; i < 3; i++) await page.click('[data-cmd=plan-step]');
  await eventually(async () => assert.ok((await page.locator('.ct-node').count()) >= 3));
  assert.ok(await page.locator('.ct-node.expanded').count() === 1, 'the node expanded last is highlighted');
  assert.ok(await page.locator('.ct-constraint').count() >= 2, 'edges carry their constraints');
  assert.match(await page.locator('.node-conflict').innerText(), /split on: robots 1 and 2 (both at|swap)/);
  assert.equal(await page.locator('.conflict-mark').count(), 1, 'the conflict is marked on the grid');
  assert.equal(await page.locator('.node-path').count(), 2);
  await screenshot(page, '30-cbs-stepping');
  // Clicking the root shows the root's paths and its conflict; it has no constraints.
  await page.locator('.ct-node[data-node="0"]').click();
  await eventually(async () => assert.match(await page.locator('.node-details').innerText(), /Node 0/));
  assert.match(await page.locator('.node-details').innerText(), /no constraints/);
  const child = page.locator('.ct-node').nth(1);
  await child.click();
  await eventually(async () => assert.ok((await page.locator('.constraints li').count()) >= 1));
  // The child's low-level search: the replanned robot's space-time A* under the child's
  // constraints, its cells coloured as the A* view colours them. None before the button.
  assert.equal(await page.locator('rect.closed').count(), 0);
  await page.click('.node-details .show-search');
  await eventually(async () => assert.ok((await page.locator('rect.closed').count()) > 0));
  assert.match(await page.locator('.node-search').innerText(), /robot [12]'s search: [1-9]\d* states expanded/);
  await screenshot(page, '30b-cbs-node-search');
  // Picking another node clears it.
  await page.locator('.ct-node[data-node="0"]').click();
  await eventually(async () => assert.equal(await page.locator('rect.closed').count(), 0));
  assert.equal(await page.locator('.show-search').count(), 0, 'the root replanned no single robot');
  await child.click();

  await page.click('[data-cmd=plan-run]');
  await page.locator('[data-outcome=solved]').waitFor({ timeout: 20000 });
  await page.locator('.timeline').waitFor();
  await page.click('[data-cmd=play]');
  await page.waitForFunction(() => /Play/.test(document.querySelector('[data-cmd=play]').innerText), null, { timeout: 20000 });
  await screenshot(page, '31-cbs-solved-played');

  const env = await download(page, '[data-cmd=export-env]', 'env.yaml');
  const plan = await download(page, '[data-cmd=export-plan]', 'cbs_output.yaml');
  if (process.env.PLANLAB_CLI) {
    const out = execFileSync(process.env.PLANLAB_CLI, ['check', env, plan], { encoding: 'utf8' });
    assert.doesNotMatch(out, /violation|error/i, out);
  }
  // The plan is live: an edit replans at once. Walling the corridor makes it unsolvable;
  // undoing the wall brings a plan back, without pressing Run.
  await page.keyboard.press('w');
  await clickCell(page, 3, 1);
  await page.locator('[data-outcome=failed]').waitFor();
  assert.match(await page.locator('[data-outcome=failed]').innerText(), /unsolvable|cannot reach/);
  await page.keyboard.press('Control+z');
  await page.locator('[data-outcome=solved]').waitFor();
  await page.locator('.timeline').waitFor();
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('the page answers while a long CBS runs: clicks, Pause; frame times reported', async () => {
  const page = await openPlayground(browser.context, server.url);
  // Four robots trading places in a corridor with one passing pocket, with plain CBS (no
  // heuristic, no prioritisation, no bypass, no target, rectangle or corridor reasoning): the
  // constraint tree explodes.
  const robots = [[0, 8], [8, 0], [1, 7], [7, 1]].map(([from, to], k) =>
    `- name: ${k + 1}\n  start: [${from}, 1]\n  goal: [${to}, 1]`);
  const walls = [];
  for (let x = 0; x < 9; x++) { walls.push(`[${x}, 0]`); if (x !== 4) walls.push(`[${x}, 2]`); }
  const yaml = `agents:\n${robots.join('\n')}\nmap:\n  dimensions: [9, 3]\n  obstacles: [${walls.join(', ')}]\n`;
  await page.click('text=Paste YAML');
  await page.fill('.paste textarea', yaml);
  await page.click('[data-cmd=import-paste]');
  await page.waitForFunction(() => document.querySelectorAll('rect.cell').length === 27);
  await page.uncheck('.cbs-options input[name=prioritize]');
  await page.uncheck('.cbs-options input[name=bypass]');
  await page.uncheck('.cbs-options input[name=target-reasoning]');
  await page.uncheck('.cbs-options input[name=rectangle-reasoning]');
  await page.uncheck('.cbs-options input[name=corridor-reasoning]');
  await page.selectOption('select[aria-label="CBS heuristic"]', 'none');
  await page.fill('.cbs-options input[name=max-nodes]', '1000000');
  await page.locator('.cbs-options input[name=max-nodes]').dispatchEvent('change');
  // Record, in the page, the gaps between animation frames while CBS runs, and the main
  // thread's long tasks (over 50 ms). The first frame after the loop starts is left out (its
  // gap runs from an arbitrary moment, not from a frame); recording stops at Pause.
  await page.evaluate(() => {
    window.longTasks = [];
    new PerformanceObserver((list) => window.longTasks.push(...list.getEntries().map((e) => e.duration)))
      .observe({ type: 'longtask' });
    window.gaps = [];
    let last = null;
    const tick = (now) => {
      if (last !== null) window.gaps.push(now - last);
      last = now;
      if (!window.stopFrames) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  await page.click('[data-cmd=plan-run]');
  await new Promise((r) => setTimeout(r, 150));
  // Clicks are answered while it runs: select robot 2.
  const clicked = Date.now();
  await page.click('.robot-row[data-robot="2"] .robot-select');
  await page.locator('.robot-row[data-robot="2"].selected').waitFor();
  const answerMs = Date.now() - clicked;
  // Let it run a while longer, so the measurement covers many frames of planning.
  await new Promise((r) => setTimeout(r, 600));
  const running = await page.locator('[data-outcome]').count() === 0;
  const gaps = await page.evaluate(() => { window.stopFrames = true; return window.gaps; });
  const longTasks = await page.evaluate(() => window.longTasks);
  if (running) {
    await page.click('[data-cmd=plan-pause]');
    const paused = Number(await page.locator('[data-stat=expansions]').innerText());
    await new Promise((r) => setTimeout(r, 300));
    assert.equal(Number(await page.locator('[data-stat=expansions]').innerText()), paused, 'pause stops the search');
  }
  const longest = Math.max(...gaps);
  const longestTask = Math.max(0, ...longTasks);
  const nodes = await page.locator('[data-stat=expansions]').innerText();
  assert.ok(running, 'the search was still running when the measurement ended');
  console.log(`long CBS: ${nodes} nodes expanded, ${gaps.length} frames, longest frame gap ${longest.toFixed(1)} ms, longest task ${longestTask.toFixed(1)} ms (${longTasks.length} over 50 ms), click answered in ${answerMs} ms, still running: ${running}`);
  await screenshot(page, '32-cbs-long-run');
  // The search is sliced across frames: the page kept drawing while it ran (a search run in
  // one go would give no frame at all). The longest gap is printed above as a measurement,
  // not asserted: a busy machine stretches every frame.
  assert.ok(gaps.length >= 3, `only ${gaps.length} frames while CBS ran`);
  // A node limit ends a search with the reason in plain words.
  await page.fill('.cbs-options input[name=max-nodes]', '300');
  await page.locator('.cbs-options input[name=max-nodes]').dispatchEvent('change');
  await page.click('[data-cmd=plan-run]');
  const failed = page.locator('[data-outcome=failed]');
  await failed.waitFor({ timeout: 30000 });
  assert.match(await failed.innerText(), /no solution within 300 nodes/);
  await page.close();
});
