// Issue 5's "CBS tree view for CBS-RRT*" through the real page: the continuous CBS panel
// steps cbs-rrt-star on the final challenge one constraint-tree node at a time, draws the tree
// with the grid CBS tree component, shows a clicked node's continuous paths, conflict and
// constraints, then runs to the end and the plan plays back on the main grid at float
// positions (and matches the command line's plan for the same seed and samples).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { sharedPlayground, openPlayground, screenshot, showMode, eventually, repoRoot, ctGeometry, clickCtNode } from './harness.mjs';

const { server, browser } = sharedPlayground();

const panel = '.continuous-cbs-panel';

async function nodesShown(page) {
  return Number(await page.locator(`${panel} .ccbs-nodes`).getAttribute('data-nodes'));
}

test('cbs-rrt-star on the final challenge: step the tree, inspect a node, finish and play back', async () => {
  const page = await openPlayground(browser.context, server.url);
  await showMode(page, 'ccbs');
  assert.equal(await page.locator('#ccbs-algo').inputValue(), '0', 'cbs-rrt-star is the first planner');
  assert.equal(await nodesShown(page), 0);

  // Step 1 plans every robot alone (the root); each further step splits one node into up to
  // two children (a child whose robot cannot obey its constraints, or whose constraint set
  // is already in the tree, is dropped). A step may take several frames: the page does one
  // low-level search at a time.
  await page.click('#ccbs-step');
  await eventually(async () => assert.equal(await nodesShown(page), 1), 20000);
  // Step until the root is split (the final challenge needs one split since the pairwise
  // bounds and keep-clear splits; the next node is the plan). A step that takes a bypass
  // keeps the tree as it is (the node stays, one robot's path is replaced) and counts the
  // bypass instead.
  const bypasses = async () => Number(await page.locator(`${panel} .ccbs-bypasses`).getAttribute('data-bypasses'));
  while (await nodesShown(page) === 1) {
    const before = await bypasses();
    await page.click('#ccbs-step');
    await eventually(async () => assert.ok(await nodesShown(page) > 1 || await bypasses() > before), 20000);
  }
  assert.ok(!(await page.locator('#ccbs-step').isDisabled()), 'the split is not yet the plan');
  const shown = await nodesShown(page);
  const tree = await ctGeometry(page, panel);
  assert.equal(tree.boxes.length, shown);
  assert.equal(tree.boxes.filter((b) => b.expanded).length, 1, 'the node expanded last is ringed');
  const constraints = tree.boxes.filter((b) => b.constraint).map((b) => b.constraint);
  assert.equal(constraints.length, shown - 1, 'each edge carries its constraint');
  assert.match(constraints[0], /^R\d+ (∉|↛) \(\d+\.\d, \d+\.\d\)/);
  await screenshot(page, 'cbs-rrt-stepped');

  // The root: every robot's path, its conflict marked on the node's arena, no constraints.
  await clickCtNode(page, 0, { scope: panel });
  await eventually(async () => assert.equal(await page.locator(`${panel} svg.ccbs-arena`).getAttribute('data-node'), '0'));
  const details = page.locator(`${panel} .ccbs-details`);
  assert.match(await details.innerText(), /Node 0/);
  assert.match(await details.innerText(), /no constraints/);
  assert.match(await details.innerText(), /conflict: robots \d+ and \d+ come within 0\.\d{3} \(less than 2r = 0\.40\) at t = \d+\.\d\d, near \(\d+\.\d\d, \d+\.\d\d\)/);
  assert.equal(await page.locator(`${panel} .ccbs-path`).count(), 2, 'one path per robot (two robots)');
  assert.equal(await page.locator(`${panel} .ccbs-conflict g`).count(), 2, 'both robots of the conflict marked');
  assert.equal(await page.locator(`${panel} .ccbs-constraint`).count(), 0);
  await page.locator(`${panel} .ccbs-node`).scrollIntoViewIfNeeded();
  await screenshot(page, 'cbs-rrt-root');

  // A child: its constraints (one, or a multi-constraint's several), drawn and listed.
  // The tree's box is narrow here: the keyboard brings the root's first child into view
  // (the click on the root gave the tree focus), then a click picks it.
  await page.keyboard.press('ArrowDown');
  await eventually(() => clickCtNode(page, 1, { scope: panel }));
  await eventually(async () => assert.match(await details.innerText(), /Node 1/));
  assert.match(await details.innerText(), /child of node 0/);
  const listed = await page.locator(`${panel} .ccbs-details .constraints li`).count();
  assert.ok(listed >= 1);
  assert.match(await page.locator(`${panel} .ccbs-details .constraints li`).nth(0).innerText(), /robot \d+ may not (start the move|be on)/);
  assert.equal(await page.locator(`${panel} .ccbs-constraint`).count(), listed);
  await screenshot(page, 'cbs-rrt-child');

  // Run to the end: the plan is played back on the main grid at float positions.
  await page.click('#ccbs-run');
  await eventually(async () => assert.match(await page.locator(`${panel} .ccbs-status`).innerText(), /found a conflict-free plan/), 30000);
  assert.ok(await page.locator('#ccbs-step').isDisabled());
  await page.locator('.timeline').waitFor();
  assert.match(await page.locator('.stats .note').innerText(), /continuous CBS in the browser/);
  assert.equal(await page.locator('.robot-body').count(), 2);
  for (let i = 0; i < 3; i++) await page.click('.timeline button[data-cmd="step-forward"]');
  const xs = await page.locator('.robot-body').evaluateAll((els) => els.map((e) => Number(e.dataset.x) + Number(e.dataset.y)));
  assert.ok(xs.some((v) => !Number.isInteger(v)), `some robot between cell centres: ${xs}`);
  const browserCost = Number(await page.locator('[data-stat="lab-cost"]').innerText());
  const browserNodes = await nodesShown(page);
  await page.locator('svg.grid-view').scrollIntoViewIfNeeded();
  await screenshot(page, 'cbs-rrt-playback');

  // The same seed and samples natively give the same search and plan.
  if (process.env.PLANLAB_CLI) {
    const out = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'planlab-cbsrrt-')), 'cbs_output.yaml');
    const env = path.join(repoRoot, 'static/scenarios/final_challenge.yaml');
    execFileSync(process.env.PLANLAB_CLI, ['plan', env, '--algo', 'cbs-rrt-star', '--samples', '2000', '--seed', '0', '-o', out]);
    const yaml = fs.readFileSync(out, 'utf8');
    assert.equal(Number(yaml.match(/cbs_nodes: (\d+)/)[1]), browserNodes);
    assert.equal(Number(yaml.match(/^cost: (\d+)/m)[1]), browserCost);
  }
  assert.deepEqual(page.pageErrors, []);
});
