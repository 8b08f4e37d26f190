// Planning in the page: A* for one robot stepped, watched and run through the real buttons,
// with the searched cells drawn, the outcome in plain words and the plan played back.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { sharedPlayground, serveDist, openPlayground, screenshot, showMode, eventually, fixture } from './harness.mjs';

const { server, browser } = sharedPlayground();

const expansions = async (page) => Number(await page.locator('[data-stat=expansions]').innerText());

test('two robots: A* is not offered and says why', async () => {
  const page = await openPlayground(browser.context, server.url);
  await page.selectOption('select[aria-label="Planner"]', 'astar');
  assert.ok(await page.locator('[data-cmd=plan-run]').isDisabled());
  assert.match(await page.locator('[data-outcome=blocked]').innerText(), /A\* plans one robot; this scenario has 2: choose CBS/);
  await page.close();
});

test('one robot of the final challenge: step, watch, run, then play back', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  await page.locator('.robot-row[data-robot="2"] button.danger').click();
  await eventually(async () => assert.equal(await page.locator('g.robot').count(), 1));
  await showMode(page, 'grid');
  await page.selectOption('select[aria-label="Planner"]', 'astar');
  for (let i = 0; i < 3; i++) await page.click('[data-cmd=plan-step]');
  await eventually(async () => assert.equal(await expansions(page), 3));
  assert.ok(await page.locator('rect.closed').count() >= 1);
  assert.ok(await page.locator('rect.open').count() >= 1);
  // Slowest watch speed: one expansion per frame.
  for (let i = 0; i < 5; i++) await page.click('button[aria-label="Slower search"]');
  assert.match(await page.locator('.planner-speed .speed-value').innerText(), /^1\/frame/);
  // Watch, and pause at the first expansion the watch adds. Both clicks happen in the page, in
  // the render that shows that expansion: this search is 27 expansions long, so on a busy
  // machine a pause sent from the test process can arrive after the watch has finished.
  const paused = await page.evaluate(() => new Promise((resolve) => {
    const shown = () => Number(document.querySelector('[data-stat=expansions]').innerText);
    const before = shown();
    const observer = new MutationObserver(() => {
      if (shown() <= before) return;
      observer.disconnect();
      document.querySelector('[data-cmd=plan-pause]').click();
      resolve(shown());
    });
    observer.observe(document.body, { subtree: true, childList: true, characterData: true });
    document.querySelector('[data-cmd=plan-watch]').click();
  }));
  assert.ok(paused > 3 && paused < 27, `paused at ${paused} expansions`);
  // The worker may take a tick's step more before the pause reaches it; then it stays.
  await new Promise((r) => setTimeout(r, 200));
  const stopped = await expansions(page);
  assert.ok(stopped >= paused && stopped < 27, `stopped at ${stopped} expansions, paused at ${paused}`);
  await new Promise((r) => setTimeout(r, 300));
  assert.equal(await expansions(page), stopped, 'pause stops the search');
  await screenshot(page, '20-astar-watching');
  await page.click('[data-cmd=plan-run]');
  const outcome = page.locator('[data-outcome=solved]');
  await outcome.waitFor();
  // (9, 9) → fetch (9, 6) → goal (3, 0): 3 steps down, then around the walls.
  assert.match(await outcome.innerText(), /Solved: lab cost \d+, makespan \d+/);
  await page.locator('.timeline').waitFor();
  assert.equal(await page.locator('.robot-body').count(), 1);
  const makespan = Number(await page.locator('[data-stat=makespan]').innerText());
  assert.ok(makespan >= 3 + 12, `makespan ${makespan}`);
  await screenshot(page, '21-astar-solved');
  // The plan is live: an edit of this small scenario replans at once (a new search, solved).
  await page.keyboard.press('w');
  const cell = await page.locator('rect.cell[data-x="5"][data-y="0"]').boundingBox();
  await page.mouse.click(cell.x + cell.width / 2, cell.y + cell.height / 2);
  await eventually(async () => assert.ok((await page.locator('rect.cell.wall[data-x="5"][data-y="0"]').count()) === 1));
  await page.locator('[data-outcome=solved]').waitFor();
  await page.locator('.timeline').waitFor();
  // Reset ends live replanning: the next edit leaves the search alone.
  await page.click('[data-cmd=plan-reset]');
  await page.keyboard.press('e');
  await page.mouse.click(cell.x + cell.width / 2, cell.y + cell.height / 2);
  await eventually(async () => assert.equal(await page.locator('rect.closed').count(), 0));
  assert.equal(await page.locator('[data-stat=expansions]').count(), 0);
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('a robot walled off from its goal is reported as unsolvable', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  await page.locator('.robot-row[data-robot="2"] button.danger').click();
  await page.click('text=Paste YAML');
  await page.fill('.paste textarea', 'agents:\n- name: 7\n  start: [0, 0]\n  goal: [2, 0]\nmap:\n  dimensions: [3, 1]\n  obstacles: [[1, 0]]\n');
  await page.click('[data-cmd=import-paste]');
  await page.waitForFunction(() => document.querySelectorAll('rect.cell').length === 3);
  await showMode(page, 'grid');
  await page.selectOption('select[aria-label="Planner"]', 'astar');
  await page.click('[data-cmd=plan-run]');
  const failed = page.locator('[data-outcome=failed]');
  await failed.waitFor();
  assert.match(await failed.innerText(), /unsolvable: robot 7 cannot reach its goal \(2, 0\)/);
  await page.close();
});

// A host that lost planlab-worker.js: Run must not just do nothing. The page says, in view,
// that the planners' worker did not answer.
test('without its worker script the page says the grid planners cannot run', async () => {
  const lost = await serveDist({ missing: /planlab-worker/ });
  const page = await openPlayground(browser.context, lost.url, { mode: 'grid' });
  await page.click('[data-cmd=plan-run]');
  const failed = page.locator('[data-outcome=failed]');
  await failed.waitFor({ timeout: 30000 });
  assert.match(await failed.innerText(), /worker has not answered: planlab-worker\.js.* may have failed to load/);
  assert.ok(await failed.isVisible());
  await screenshot(page, '16-worker-missing');
  await page.close();
  await lost.close();
});

test('the final challenge with the staged lab variant and with prioritised planning', async () => {
  const page = await openPlayground(browser.context, server.url);
  // The staged plan's robots meet at the seam (as `planlab plan --algo cbs-staged` reports,
  // exit 1): planned, not solved. Prioritised planning's plan is sound.
  for (const [planner, outcome, said] of [
    ['staged', 'violations', /^Planned \(lab cost \d+, makespan \d+\), but the independent check finds 1 problem/],
    ['prioritised', 'solved', /Solved: lab cost \d+/],
  ]) {
    await page.selectOption('select[aria-label="Planner"]', planner);
    await page.click('[data-cmd=plan-run]');
    const verdict = page.locator(`[data-outcome=${outcome}]`);
    await verdict.waitFor({ timeout: 20000 });
    assert.match(await verdict.innerText(), said);
    await page.locator('.timeline').waitFor();
    await page.click('[data-cmd=plan-reset]');
  }
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('the staged plan of the lab pair: its seam conflict marked on the timeline and listed; a click seeks there', async () => {
  const stages = 'lab/student/turtlebot_simulation_pybullet/final_challenge';
  const page = await openPlayground(browser.context, server.url);
  await page.setInputFiles('#file-input', [fixture(`${stages}/env_2.yaml`), fixture(`${stages}/env_2_stage.yaml`)]);
  await page.waitForFunction(() => /env_2\.yaml \+ env_2_stage\.yaml/.test(document.querySelector('.source').innerText));
  await page.selectOption('select[aria-label="Planner"]', 'staged');
  await page.click('[data-cmd=plan-run]');
  // Not "Solved": the planner's verdict is the independent check's, as `planlab plan`'s.
  await page.locator('[data-outcome=violations]').waitFor({ timeout: 20000 });
  assert.equal(await page.locator('[data-outcome=solved]').count(), 0);
  // `planlab check` finds the same one: "t = 24: robots 1 and 2 are both at (6, 0)".
  const items = page.locator('.plan-conflicts li');
  await items.first().waitFor();
  assert.equal(await items.count(), 1);
  assert.equal(await items.first().innerText(), 't = 24: robots 1 and 2 both at (6, 0)');
  assert.equal(await page.locator('.conflict-tick').count(), 1);
  await screenshot(page, '24-staged-seam-conflict');
  await page.click('.plan-conflicts li button');
  await eventually(async () => assert.match(await page.locator('.timeline .time').innerText(), /^t = 24\.0 \//));
  // At that time the grid marks the cell.
  await eventually(async () => assert.equal(await page.locator('.conflict-mark').count(), 1));
  await screenshot(page, '25-staged-seam-conflict-on-grid');
  await page.click('[data-cmd=reset]');
  await eventually(async () => assert.equal(await page.locator('.conflict-mark').count(), 0));
  await page.click('.conflict-tick');
  await eventually(async () => assert.match(await page.locator('.timeline .time').innerText(), /^t = 24\.0 \//));
  // The optimal plan of the same scenario has none.
  await page.selectOption('select[aria-label="Planner"]', 'cbs');
  await page.click('[data-cmd=plan-run]');
  await page.locator('[data-outcome=solved]').waitFor({ timeout: 20000 });
  await eventually(async () => assert.equal(await page.locator('.plan-conflicts').count(), 0));
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

// Issue 14: the same CBS in the page as natively. The page times one benchmark instance
// (32 × 32, 40 robots) three times in a worker of its own (after one timing stopped early, so
// a stopped worker's last words are seen to change nothing); the nodes it expands must be the
// native run's, and the fastest of three runs each way is printed side by side (a
// measurement, not an assertion).
test('CBS on a benchmark instance in this browser: the native run\'s nodes, and its time next to native', async () => {
  const page = await openPlayground(browser.context, server.url);
  // A timing runs for seconds: it can be stopped, and started again afresh.
  await page.click('[data-cmd=time-benchmark]');
  await page.locator('.speed .progress').waitFor();
  assert.match(await page.locator('.speed .progress').innerText(), /^run 1 of 3: /);
  await page.click('[data-cmd=stop-benchmark]');
  await eventually(async () => assert.match(await page.locator('.speed .progress').innerText(), /^Stopped during run [123] of 3\.$/));
  // What the stopped run's worker still sends changes nothing.
  await page.waitForTimeout(300);
  assert.match(await page.locator('.speed .progress').innerText(), /^Stopped during run/);
  assert.equal(await page.locator('.speed-result').count(), 0);
  await page.click('[data-cmd=time-benchmark]');
  await page.locator('.speed [role=status]').waitFor();
  assert.match(await page.locator('.speed .progress').innerText(), /^run 1 of 3: /);
  const result = page.locator('.speed-result');
  await result.waitFor({ timeout: 120000 });
  const number = async (name) => Number(await result.getAttribute(name));
  const wasm = { ms: await number('data-ms'), first: await number('data-first-ms'), nodes: await number('data-nodes'), soc: await number('data-sum-of-costs') };
  assert.ok(wasm.ms > 0 && wasm.ms <= wasm.first, `the fastest run ${wasm.ms} ms, the first ${wasm.first} ms`);
  assert.match(await result.innerText(), /3770 nodes expanded, sum of costs 983; \d+, \d+, \d+ ms in this browser/);
  await result.scrollIntoViewIfNeeded();
  await screenshot(page, '17-speed-in-this-browser');
  const cli = process.env.PLANLAB_RELEASE_CLI ?? process.env.PLANLAB_CLI;
  if (!cli) {
    console.log(`benchmark in the browser: ${wasm.nodes} nodes, sum of costs ${wasm.soc}, fastest ${wasm.ms} ms, first ${wasm.first} ms (no CLI to compare with)`);
  } else {
    const runs = [0, 1, 2].map(() => {
      const out = execFileSync(cli, ['bench', fixture('benchmark'), '--algo', 'cbs', '--filter', 'agents40_ex10'], { encoding: 'utf8' });
      const row = out.split('\n').find((l) => l.includes('agents40_ex10'));
      const [, , soc, , seconds, nodes] = row.trim().split(/\s+/);
      assert.equal(wasm.nodes, Number(nodes), `the browser expanded ${wasm.nodes} nodes, natively ${nodes}`);
      assert.equal(wasm.soc, Number(soc));
      return Number(seconds) * 1000;
    });
    const native = Math.min(...runs);
    const kind = process.env.PLANLAB_RELEASE_CLI ? 'release' : 'debug';
    console.log(`benchmark agents40_ex10: ${wasm.nodes} nodes, sum of costs ${wasm.soc}; fastest of 3: browser (wasm) ${wasm.ms.toFixed(0)} ms, native ${kind} ${native.toFixed(0)} ms, ratio ${(wasm.ms / native).toFixed(2)}; first runs ${wasm.first.toFixed(0)} and ${runs[0].toFixed(0)} ms`);
  }
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});
