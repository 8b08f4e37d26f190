// CBS through the real UI, as issue 4 describes it: draw a wall, place two robots with fetch
// points, step through constraint-tree nodes and check the tree and the marked conflict, run
// to the end, play back, export cbs_output.yaml and check it with `planlab check`; and the
// page keeps answering (short frames) while a long CBS runs.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import {
  sharedPlayground, scratchDir, openPlayground, screenshot, showMode, clickCell, dragCells, walls, eventually,
  startFrames, stopFrames, corridorWithPlainCbs, ctGeometry, clickCtNode,
} from './harness.mjs';

const { server, browser } = sharedPlayground();
const dir = scratchDir('planlab-cbs-');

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
  await showMode(page, 'edit');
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
  await showMode(page, 'grid');
  for (let i = 0; i < 3; i++) await page.click('[data-cmd=plan-step]');
  await eventually(async () => assert.ok((await ctGeometry(page)).boxes.length >= 3));
  const stepped = await ctGeometry(page);
  assert.equal(stepped.boxes.filter((b) => b.expanded).length, 1, 'the node expanded last is highlighted');
  assert.ok(stepped.boxes.filter((b) => b.constraint).length >= 2, 'edges carry their constraints');
  assert.match(await page.locator('.node-conflict').innerText(), /split on: robots 1 and 2 (both at|swap)/);
  assert.equal(await page.locator('.conflict-mark').count(), 1, 'the conflict is marked on the grid');
  assert.equal(await page.locator('.node-path').count(), 2);
  await screenshot(page, '30-cbs-stepping');
  // Clicking the root shows the root's paths and its conflict; it has no constraints.
  await clickCtNode(page, 0);
  await eventually(async () => assert.match(await page.locator('.node-details').innerText(), /Node 0/));
  assert.match(await page.locator('.node-details').innerText(), /no constraints/);
  assert.ok((await ctGeometry(page)).boxes.find((b) => b.id === 0).shown, 'the picked node is filled');
  const child = stepped.boxes[1].id;
  await clickCtNode(page, child);
  await eventually(async () => assert.ok((await page.locator('.constraints li').count()) >= 1));
  // The child's low-level search: the replanned robot's space-time A* under the child's
  // constraints, its cells coloured as the A* view colours them. None before the button.
  assert.equal(await page.locator('rect.closed').count(), 0);
  await page.click('.node-details .show-search');
  await eventually(async () => assert.ok((await page.locator('rect.closed').count()) > 0));
  assert.match(await page.locator('.node-search').innerText(), /robot [12]'s search: [1-9]\d* states expanded/);
  await screenshot(page, '30b-cbs-node-search');
  // Picking another node clears it.
  await clickCtNode(page, 0);
  await eventually(async () => assert.equal(await page.locator('rect.closed').count(), 0));
  assert.equal(await page.locator('.show-search').count(), 0, 'the root replanned no single robot');
  await clickCtNode(page, child);

  await page.click('[data-cmd=plan-run]');
  await page.locator('[data-outcome=solved]').waitFor({ timeout: 20000 });
  await page.locator('.timeline').waitFor();
  await page.click('[data-cmd=play]');
  await page.waitForFunction(() => /Play/.test(document.querySelector('[data-cmd=play]').innerText), null, { timeout: 20000 });
  await screenshot(page, '31-cbs-solved-played');

  const plan = await download(page, '[data-cmd=export-plan]', 'cbs_output.yaml');
  await showMode(page, 'edit');
  const env = await download(page, '[data-cmd=export-env]', 'env.yaml');
  await showMode(page, 'grid');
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
  await corridorWithPlainCbs(page, 9, 4, [[0, 8], [8, 0], [1, 7], [7, 1]]);
  await page.fill('.cbs-options input[name=max-nodes]', '1000000');
  await page.locator('.cbs-options input[name=max-nodes]').dispatchEvent('change');
  // Record, in the page, the gaps between animation frames while CBS runs, and the main
  // thread's long tasks; recording stops before Pause.
  await startFrames(page);
  await page.click('[data-cmd=plan-run]');
  await new Promise((r) => setTimeout(r, 150));
  // Clicks are answered while it runs: switch to the edit mode and select robot 2 (the
  // search goes on meanwhile), then back.
  const clicked = Date.now();
  await showMode(page, 'edit');
  await page.click('.robot-row[data-robot="2"] .robot-select');
  await page.locator('.robot-row[data-robot="2"].selected').waitFor();
  const answerMs = Date.now() - clicked;
  await showMode(page, 'grid');
  // Let it run a while longer, so the measurement covers many frames of planning.
  await new Promise((r) => setTimeout(r, 600));
  const running = await page.locator('[data-outcome]').count() === 0;
  const { gaps, longTasks } = await stopFrames(page);
  if (running) {
    await page.click('[data-cmd=plan-pause]');
    // The search runs in the planners' worker: the count it had reached when Pause got there
    // may still be on its way to the page. Once it has come, the count stays put.
    const expansions = async () => Number(await page.locator('[data-stat=expansions]').innerText());
    await eventually(async () => {
      const paused = await expansions();
      await new Promise((r) => setTimeout(r, 300));
      assert.equal(await expansions(), paused, 'pause stops the search');
    });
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

// Issue 11: the constraint tree of a 100+-node plain-CBS run is readable. Three robots in a
// 6 × 3 corridor with one passing pocket; plain CBS solves it after 76 expansions (147 nodes,
// all drawn). The tree is checked from what its canvas reports having drawn.
test('a 100+-node plain-CBS tree: tidy (no overlaps, no crossings), follows the expanding node, keyboard inspect', async () => {
  const page = await openPlayground(browser.context, server.url);
  await corridorWithPlainCbs(page, 6, 3, [[0, 4], [5, 1], [2, 5]]);

  // The view follows the node being expanded: after each of a run of single steps, the
  // ringed node lies inside the canvas.
  const expandedInView = async () => {
    const geo = await ctGeometry(page);
    const node = geo.boxes.find((b) => b.expanded);
    return { inside: node.x >= 0 && node.x + node.w <= geo.width && node.y >= 0 && node.y + node.h <= geo.height,
      canvas: [geo.width, geo.height], node: [node.id, node.x, node.y, node.w, node.h] };
  };
  for (let i = 0; i < 40; i++) {
    await page.click('[data-cmd=plan-step]');
    // Every step is told in words beside the tree: the node expanded, the conflict, what
    // each child forbids and the cost it came to.
    await eventually(async () => {
      const told = await page.locator('.ct-narration').innerText();
      const id = (await ctGeometry(page)).boxes.find((b) => b.expanded)?.id;
      if (i === 0) assert.match(told, /^Last step: Node 0, the root: every robot planned alone/);
      else assert.match(told, new RegExp(`^Last step: Node ${id} \\(cost \\d+.*\\) is expanded: robot \\d+ (and robot \\d+ both want|moves).*Child A .*(replans: cost \\d+ → \\d+|pruned)`, 's'));
    });
    if (i % 8 === 7) {
      await eventually(async () => {
        const seen = await expandedInView();
        assert.ok(seen.inside, `step ${i + 1}: expanded node out of view ${JSON.stringify(seen)}`);
      });
    }
  }
  await page.click('[data-cmd=plan-run]');
  await page.locator('[data-outcome=solved]').waitFor({ timeout: 30000 });
  await eventually(async () => {
    const geo = await ctGeometry(page);
    assert.ok(geo.boxes.length >= 100, `only ${geo.boxes.length} nodes drawn`);
    const seen = await expandedInView();
    assert.ok(seen.inside, `the last expanded node is out of view ${JSON.stringify(seen)}`);
    assert.equal(geo.boxes.filter((b) => b.solution).length, 1, 'the solution node is marked');
  });

  // Geometry, in CSS px: every box, every edge, every label's measured extent.
  const geo = await ctGeometry(page);
  const eps = 0.01 * geo.scale;
  assert.match(geo.boxes.find((b) => b.solution).title, /0 conflicts \(the solution\)/);
  assert.equal(geo.edges.length, geo.boxes.length - 1, 'one edge per child');
  geo.boxes.forEach((b) => assert.match(b.head, new RegExp(`^#${b.id} · \\d+`), 'each box names its node id and cost'));
  for (let i = 0; i < geo.boxes.length; i++) {
    for (let j = i + 1; j < geo.boxes.length; j++) {
      const [a, b] = [geo.boxes[i], geo.boxes[j]];
      const apart = a.x + a.w <= b.x + eps || b.x + b.w <= a.x + eps || a.y + a.h <= b.y + eps || b.y + b.h <= a.y + eps;
      assert.ok(apart, `boxes #${a.id} and #${b.id} overlap`);
    }
  }
  // Each constraint label fits inside its own box, so sibling labels cannot run together;
  // none had to be squeezed to fit.
  assert.equal(geo.labels.length, geo.boxes.length - 1, 'every child box has its constraint written');
  for (const l of geo.labels) {
    assert.ok(l.l >= l.bl - eps && l.r <= l.br + eps, `label of #${l.id} spills out of its box`);
    assert.equal(l.squeezed, false, `label of #${l.id} is squeezed into its box`);
  }
  const cross = (e, f) => {
    const side = (p, q, r) => Math.sign((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]));
    const [p1, p2, q1, q2] = [[e.x1, e.y1], [e.x2, e.y2], [f.x1, f.y1], [f.x2, f.y2]];
    return side(p1, p2, q1) * side(p1, p2, q2) < 0 && side(q1, q2, p1) * side(q1, q2, p2) < 0;
  };
  for (let i = 0; i < geo.edges.length; i++) {
    for (let j = i + 1; j < geo.edges.length; j++) {
      assert.ok(!cross(geo.edges[i], geo.edges[j]), `edges ${JSON.stringify(geo.edges[i])} and ${JSON.stringify(geo.edges[j])} cross`);
    }
  }
  // Children under their parent: each parent centred over its first and last child.
  const byId = Object.fromEntries(geo.boxes.map((b) => [b.id, b]));
  const kids = {};
  for (const e of geo.edges) (kids[e.from] ??= []).push(byId[e.to]);
  for (const [parent, children] of Object.entries(kids)) {
    const xs = children.map((c) => c.x + c.w / 2);
    const mid = (Math.min(...xs) + Math.max(...xs)) / 2;
    const p = byId[parent];
    assert.ok(Math.abs(p.x + p.w / 2 - mid) < eps, `#${parent} is not centred over its children`);
    children.forEach((c) => assert.ok(c.y > p.y + p.h, `#${c.id} is not below #${parent}`));
  }
  await page.locator('.ct-legend').waitFor();
  assert.match(await page.locator('.ct-legend').innerText(), /∉.*@.*Lower bound/s);
  await page.locator('.ct-panel').scrollIntoViewIfNeeded();
  await screenshot(page, '33-cbs-tidy-tree');

  // Fit: the whole tree in the canvas, filling it one way; + and − zoom by a quarter.
  await page.click('[data-cmd=ct-fit]');
  await eventually(async () => {
    const fit = await ctGeometry(page);
    const left = Math.min(...fit.boxes.map((b) => b.x));
    const right = Math.max(...fit.boxes.map((b) => b.x + b.w));
    const top = Math.min(...fit.boxes.map((b) => b.y));
    const bottom = Math.max(...fit.boxes.map((b) => b.y + b.h));
    assert.ok(left >= -1 && top >= -1 && right <= fit.width + 1 && bottom <= fit.height + 1,
      `fitted tree [${left}, ${right}] × [${top}, ${bottom}] in a ${fit.width}×${fit.height} canvas`);
    assert.ok(right - left >= fit.width - 2 || bottom - top >= 0.75 * fit.height, 'Fit fills the canvas one way');
  });
  await screenshot(page, '33b-cbs-tree-fitted');
  const zoomOf = async () => Number(await page.locator('.ct-zoom .zoom-value').getAttribute('data-zoom'));
  const fitted = await zoomOf();
  await page.click('[data-cmd=ct-zoom-in]');
  await eventually(async () => assert.ok(Math.abs(await zoomOf() - fitted * 1.25) < 0.002));
  // Dragging pans the tree by as much, and the drag is not taken for a click on the node
  // under it.
  await page.click('[data-cmd=ct-zoom-in]');
  await page.click('[data-cmd=ct-zoom-in]');
  const box = await page.locator('.ct-tree canvas').boundingBox();
  const rootAt = async () => (await ctGeometry(page)).boxes.find((b) => b.id === 0).x;
  const before = await rootAt();
  const details = await page.locator('.node-details').innerText();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 150, box.y + box.height / 2, { steps: 6 });
  await page.mouse.up();
  await eventually(async () => assert.ok(Math.abs(await rootAt() - (before + 150)) <= 1, `a 150 px drag moved the root from ${before} to ${await rootAt()}`));
  assert.equal(await page.locator('.node-details').innerText(), details, 'a pan picks no node');
  // Folding a subtree hides its nodes (the button says how many) and unfolding shows them.
  // At 100 % (the zoom value's button), the keyboard brings node 1 into view (Home, then
  // down to the root's first child), and + unfolds the node under the cursor.
  await page.click('[data-cmd=ct-zoom-reset]');
  await eventually(async () => assert.equal(await zoomOf(), 1));
  await page.focus('[data-cmd=ct-fit]');
  await page.keyboard.press('Tab');
  await page.keyboard.press('Home');
  await page.keyboard.press('ArrowDown');
  const drawn = (await ctGeometry(page)).boxes.length;
  const hidden = (await ctGeometry(page)).folds.find((f) => f.node === 1)?.hidden;
  assert.ok(hidden >= 1, 'node 1 has a subtree');
  await eventually(() => clickCtNode(page, 1, { fold: true }));
  await eventually(async () => assert.equal((await ctGeometry(page)).boxes.length, drawn - hidden));
  assert.equal((await ctGeometry(page)).folds.find((f) => f.node === 1).folded, true);
  await page.keyboard.press('+');
  await eventually(async () => assert.equal((await ctGeometry(page)).boxes.length, drawn));

  // Keyboard: Tab reaches the tree (one stop, after the zoom buttons); the arrow keys move
  // a ringed cursor (up: parent, down: first child, left and right: the row), Enter and
  // Space show the node under it, and the page's own arrow keys (play back) stay still.
  await page.focus('[data-cmd=ct-fit]');
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement?.tagName), 'CANVAS');
  const cursor = () => page.evaluate(() => document.querySelector('.ct-tree canvas').dataset.cursor);
  const time = await page.locator('.timeline').innerText();
  await page.keyboard.press('Home');
  await eventually(async () => assert.equal(await cursor(), '0'));
  await page.keyboard.press('ArrowDown');
  await eventually(async () => assert.equal(await cursor(), '1'));
  await page.keyboard.press('ArrowRight');
  await eventually(async () => assert.equal(await cursor(), '2'));
  await page.keyboard.press('Enter');
  await eventually(async () => assert.match(await page.locator('.node-details').innerText(), /Node 2\b/));
  const ringed = (await ctGeometry(page)).boxes.filter((b) => b.ring).map((b) => b.id);
  assert.deepEqual(ringed, [2], 'the cursor is ringed in the focus colour');
  assert.match(await page.locator('.ct-tree [aria-live]').innerText(), /node 2: cost \d+/);
  await page.keyboard.press('ArrowDown');
  await eventually(async () => assert.notEqual(await cursor(), '2'));
  const below = await cursor();
  await page.keyboard.press(' ');
  await eventually(async () => assert.match(await page.locator('.node-details').innerText(), new RegExp(`Node ${below}\\b`)));
  await page.keyboard.press('ArrowUp');
  await eventually(async () => assert.equal(await cursor(), '2'));
  assert.equal(await page.locator('.timeline').innerText(), time, 'the tree\'s arrow keys are not play back\'s');
  await page.locator('.ct-panel').scrollIntoViewIfNeeded();
  await screenshot(page, '33b-cbs-tree-keyboard');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('two rooms, one door: classic CBS and every improvement, one click each, and the trees they grow', async () => {
  const page = await openPlayground(browser.context, server.url);
  await page.selectOption('select[aria-label="Load an example scenario"]', { label: 'Two rooms, one door' });
  await page.waitForFunction(() => document.querySelectorAll('rect.cell').length === 45);
  // Classic CBS as published: every option off, no heuristic.
  await page.click('[data-cmd=cbs-classic]');
  for (const option of ['prioritize', 'bypass', 'target-reasoning', 'rectangle-reasoning', 'corridor-reasoning', 'pseudo-corridor-reasoning', 'shared-target-reasoning']) {
    assert.equal(await page.isChecked(`.cbs-options input[name=${option}]`), false, option);
  }
  assert.equal(await page.locator('select[aria-label="CBS heuristic"]').inputValue(), 'none');
  assert.match(await page.locator('[data-cmd=cbs-classic]').getAttribute('class'), /chosen/);
  await page.click('[data-cmd=plan-run]');
  await page.locator('[data-outcome=solved]').waitFor({ timeout: 30000 });
  // As planlab plan with the same switches off: 255 expansions, cost 48.
  assert.equal(await page.locator('[data-stat=expansions]').innerText(), '255');
  assert.match(await page.locator('[data-outcome=solved]').innerText(), /lab cost 48/);
  await eventually(async () => assert.ok((await ctGeometry(page)).boxes.length >= 100, 'a tree worth showing'));
  await screenshot(page, '34-two-rooms-classic-cbs');
  // Every improvement on: the same cost from far fewer nodes.
  await page.click('[data-cmd=cbs-improved]');
  assert.equal(await page.isChecked('.cbs-options input[name=corridor-reasoning]'), true);
  assert.equal(await page.isChecked('.cbs-options input[name=pseudo-corridor-reasoning]'), true);
  assert.equal(await page.isChecked('.cbs-options input[name=shared-target-reasoning]'), true);
  await page.click('[data-cmd=plan-run]');
  await page.locator('[data-outcome=solved]').waitFor({ timeout: 30000 });
  // As `planlab plan static/scenarios/two_rooms_one_door.yaml --algo cbs`: 13 expansions (8
  // without pseudo-corridor reasoning, the playground's default).
  assert.equal(await page.locator('[data-stat=expansions]').innerText(), '13');
  assert.match(await page.locator('[data-outcome=solved]').innerText(), /lab cost 48/);
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

// Issue 14: EECBS is one more planner with a w slider; its CT view lists the focal list, and
// its plan says (on the page and in the file it exports) the proven lower bound and the
// ratio, as `planlab plan --algo eecbs` writes them.
test('EECBS with w = 1.5: the slider, the focal list, the bound and ratio on the page and in the file', async () => {
  const page = await openPlayground(browser.context, server.url);
  await page.selectOption('select[aria-label="Load an example scenario"]', { label: 'Two rooms, one door' });
  await page.waitForFunction(() => document.querySelectorAll('rect.cell').length === 45);
  await page.selectOption('select[aria-label="Planner"]', 'eecbs');
  const slider = page.locator('input[name=suboptimality]');
  await slider.evaluate((input) => {
    input.value = '1.5';
    input.dispatchEvent(new Event('change', { bubbles: true }));
  });
  await eventually(async () => assert.match(await page.locator('.cbs-options').innerText(), /w = 1\.50/));
  // The root's expansion leaves its children on the focal list.
  await page.click('[data-cmd=plan-step]');
  await page.click('[data-cmd=plan-step]');
  const focal = page.locator('.focal-list');
  await focal.waitFor();
  assert.ok(Number(await focal.getAttribute('data-focal')) >= 1);
  assert.match(await focal.innerText(), /^focal list \(\d+ nodes?, dashed; best first\): #\d+/);
  await screenshot(page, '35-eecbs-focal-list');
  await page.click('[data-cmd=plan-run]');
  const solved = page.locator('[data-outcome=solved]');
  await solved.waitFor({ timeout: 30000 });
  const [, soc, ratio, bound] = (await solved.innerText())
    .match(/Sum of costs (\d+), at most (\d+\.\d+) × the optimum \(proven lower bound (\d+)\)\./)
    .map(Number);
  assert.ok(ratio <= 1.5 && Math.abs(ratio - soc / bound) < 1e-3, `${soc} / ${bound} = ${ratio}`);
  // Two rooms' optimal sum of costs is 44 (lab cost 48 in the test above): the plan is
  // within w of it, and the bound is at most it.
  assert.ok(soc <= 1.5 * 44 && bound <= 44, `sum of costs ${soc}, bound ${bound}`);
  await screenshot(page, '36-eecbs-solved');
  const file = await download(page, '[data-cmd=export-plan]', 'eecbs_output.yaml');
  const written = fs.readFileSync(file, 'utf8');
  assert.match(written, new RegExp(`lower_bound: ${bound}\\n`));
  if (process.env.PLANLAB_CLI) {
    const env = path.join(process.cwd(), 'static/scenarios/two_rooms_one_door.yaml');
    const cli = path.join(dir, 'eecbs_cli.yaml');
    execFileSync(process.env.PLANLAB_CLI, ['plan', env, '--algo', 'eecbs', '--suboptimality', '1.5', '-o', cli]);
    const statistic = (text, name) => text.match(new RegExp(`${name}: (\\S+)`))[1];
    for (const name of ['sum_of_costs', 'lower_bound', 'suboptimality_ratio', 'high_level_expanded']) {
      assert.equal(statistic(written, name), statistic(fs.readFileSync(cli, 'utf8'), name), name);
    }
  }
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});
