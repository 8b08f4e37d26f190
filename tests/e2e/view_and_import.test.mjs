// Issue 2's front-end checks through the real page: the default scenario is drawn, fixture
// files import (one file, and a map plus agents pair), and a broken file shows the core's
// message while the previous scenario stays.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { sharedPlayground, openPlayground, screenshot, fixture, walls, robotRows, eventually } from './harness.mjs';

const { server, browser } = sharedPlayground();

test('the final challenge is drawn: 10 × 10 cells, walls, two robots with fetch points', async () => {
  const started = Date.now();
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  const firstGridMs = await page.evaluate(() => performance.now());
  console.log(`first grid drawn ${firstGridMs.toFixed(0)} ms after navigation start (test saw ${Date.now() - started} ms)`);
  const svg = page.locator('svg.grid-view');
  assert.equal(await svg.getAttribute('data-width'), '10');
  assert.equal(await svg.getAttribute('data-height'), '10');
  assert.equal(await page.locator('rect.cell').count(), 100);
  assert.equal((await walls(page)).length, 26);
  assert.equal(await page.locator('g.robot').count(), 2);
  assert.equal(await page.locator('g.robot .marker-start').count(), 2);
  assert.equal(await page.locator('g.robot .marker-fetch').count(), 2);
  assert.equal(await page.locator('g.robot .marker-goal').count(), 2);
  // Every robot's dotted stop order lies under every robot's markers (no line over a label).
  assert.ok(await svg.evaluate((el) => {
    const lines = [...el.querySelectorAll('g.robot-lines')];
    const markers = [...el.querySelectorAll('g.robot')];
    return lines.length === 2 && lines.every((l) => markers.every((m) => l.compareDocumentPosition(m) & Node.DOCUMENT_POSITION_FOLLOWING));
  }));
  assert.equal(await page.locator('g.robot-lines .route').first().getAttribute('stroke-dasharray'), '0 0.22');
  // y is up: row 9 is drawn above row 0.
  const top = await page.locator('rect.cell[data-x="0"][data-y="9"]').boundingBox();
  const bottom = await page.locator('rect.cell[data-x="0"][data-y="0"]').boundingBox();
  assert.ok(top.y < bottom.y, 'row 9 must be above row 0');
  // Robot 1 starts at (9, 9): its start marker is inside that cell.
  const cell = await page.locator('rect.cell[data-x="9"][data-y="9"]').boundingBox();
  const start = await page.locator('g.robot[data-robot="1"] .marker-start').boundingBox();
  assert.ok(Math.abs(start.x + start.width / 2 - (cell.x + cell.width / 2)) < 2);
  assert.ok(Math.abs(start.y + start.height / 2 - (cell.y + cell.height / 2)) < 2);
  assert.match(await page.locator('.problems').innerText(), /valid/);
  assert.equal(await page.locator('.legend li').count(), 5);
  await screenshot(page, '01-default-scenario');
  await page.setViewportSize({ width: 390, height: 844 });
  await screenshot(page, '01-default-scenario-phone');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('a lab fixture file imports and replaces the scenario', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  await page.setInputFiles('#file-input', fixture('lab/course/turtlebot_simulation_pybullet/test_cases/input_9.yaml'));
  await page.waitForFunction(() => document.querySelectorAll('rect.cell').length === 81);
  assert.equal(await page.locator('g.robot').count(), 2);
  assert.match(await page.locator('.app-header .source').innerText(), /input_9\.yaml · 9 × 9/);
  assert.equal(await page.locator('.import-error').count(), 0);
  await screenshot(page, '02-imported-input_9');
  await page.close();
});

test('a map-only file and an agents-only file import together', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  const dir = 'lab/course/turtlebot_simulation_pybullet/final_challenge';
  await page.setInputFiles('#file-input', [fixture(`${dir}/env.yaml`), fixture(`${dir}/actors.yaml`)]);
  await page.waitForFunction(() => /env\.yaml \+ actors\.yaml/.test(document.querySelector('.source').innerText));
  assert.equal(await page.locator('rect.cell').count(), 100);
  assert.ok(await page.locator('g.robot').count() >= 1);
  await page.close();
});

test('a broken file shows the core message inline and keeps the previous scenario', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  const before = await walls(page);
  await page.setInputFiles('#file-input', {
    name: 'broken.yaml',
    mimeType: 'application/x-yaml',
    buffer: Buffer.from('agents:\n- name: 1\n  start: [0, "a"]\n  goal: [1, 1]\nmap:\n  dimensions: [4, 4]\n  obstacles: []\n'),
  });
  const error = page.locator('.import-error');
  await error.waitFor();
  const message = await error.innerText();
  assert.match(message, /broken\.yaml/);
  assert.match(message, /agents\[0\]\.start/);
  assert.equal(await page.locator('rect.cell').count(), 100, 'the 10 × 10 scenario stays');
  assert.deepEqual(await walls(page), before);
  assert.match(await page.locator('.source').innerText(), /Final challenge/);
  await screenshot(page, '03-broken-import');

  // YAML syntax errors name the line.
  await page.setInputFiles('#file-input', {
    name: 'syntax.yaml',
    mimeType: 'application/x-yaml',
    buffer: Buffer.from('agents: [\n  - name: 1\nmap: {\n'),
  });
  await page.waitForFunction(() => /syntax\.yaml/.test(document.querySelector('.import-error')?.innerText ?? ''));
  assert.match(await error.innerText(), /line \d+/);
  assert.equal(await page.locator('rect.cell').count(), 100);
  // Escape dismisses the message.
  await page.keyboard.press('Escape');
  await error.waitFor({ state: 'detached' });
  await page.close();
});

test('a two-stage pair imports as one scenario with fetch points, in either order', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  await page.click('[data-cmd=clear]');
  const dir = 'lab/student/turtlebot_simulation_pybullet/final_challenge';
  await page.setInputFiles('#file-input', [fixture(`${dir}/env_2_stage.yaml`), fixture(`${dir}/env_2.yaml`)]);
  await page.waitForFunction(() => /env_2_stage\.yaml \+ env_2\.yaml/.test(document.querySelector('.source').innerText));
  const rows = await robotRows(page);
  assert.deepEqual(rows.map((r) => r.cells), [
    'start (9, 9) → fetch 1 (9, 6) → goal (3, 0)',
    'start (0, 9) → fetch 1 (0, 6) → goal (6, 0)',
  ]);
  assert.equal((await walls(page)).length, 26);
  await page.close();
});

test('a MovingAI map with its scen, and pasted YAML, import', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  const map = 'type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n';
  const scen = 'version 1\n0\tt.map\t4\t3\t0\t0\t3\t2\t5\n0\tt.map\t4\t3\t3\t0\t0\t2\t5\n';
  await page.setInputFiles('#file-input', [
    { name: 't.map', mimeType: 'text/plain', buffer: Buffer.from(map) },
    { name: 't.scen', mimeType: 'text/plain', buffer: Buffer.from(scen) },
  ]);
  await page.waitForFunction(() => document.querySelectorAll('rect.cell').length === 12);
  // MovingAI row 0 is the top: the walls of row 1 stay in the middle row, y up.
  assert.deepEqual(await walls(page), ['1,1', '2,1']);
  assert.equal(await page.locator('g.robot').count(), 2);

  await page.click('.paste summary');
  await page.fill('.paste textarea', 'agents:\n- name: a\n  start: [0, 0]\n  goal: [2, 0]\nmap:\n  dimensions: [3, 2]\n  obstacles: [[1, 1]]\n');
  await page.click('[data-cmd=import-paste]');
  await page.waitForFunction(() => document.querySelectorAll('rect.cell').length === 6);
  assert.deepEqual(await walls(page), ['1,1']);
  await page.close();
});

test('a bad pasted YAML: its message is brought into view, the scenario kept; file pickers show keyboard focus', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  await page.waitForSelector('rect.cell');
  const before = await page.locator('rect.cell').count();
  await page.click('.paste summary');
  await page.locator('.paste textarea').scrollIntoViewIfNeeded();
  await page.fill('.paste textarea', 'agents:\n- name: a\n  start: [0, 0\n');
  await page.click('[data-cmd=import-paste]');
  const error = page.locator('.import-error');
  await error.waitFor();
  // In the viewport, not hundreds of pixels above it.
  await eventually(async () => {
    const box = await error.boundingBox();
    const height = page.viewportSize().height;
    assert.ok(box && box.y >= -1 && box.y + box.height <= height + 1, `message at ${JSON.stringify(box)}, viewport ${height}`);
  });
  assert.match(await error.innerText(), /line \d+/);
  assert.equal(await page.locator('rect.cell').count(), before);
  await screenshot(page, '15-paste-error-in-view');
  // The hidden file input's focus shows as a ring on its label.
  await page.focus('#file-input');
  await page.keyboard.press('Shift+Tab');
  await page.keyboard.press('Tab');
  const ring = await page.locator('.panel.files .file-pick').evaluate((el) => getComputedStyle(el).outlineStyle);
  assert.equal(ring, 'solid');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('a cbs_output.yaml plays back on the scenario: play, step, seek, keys, download', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  const planFile = fixture('lab/student/turtlebot_simulation_pybullet/final_challenge/cbs_output.yaml');
  await page.setInputFiles('#file-input', planFile);
  await page.locator('.timeline').waitFor();
  assert.equal(await page.locator('.robot-body').count(), 2);
  const makespan = Number(await page.locator('[data-stat=makespan]').innerText());
  assert.ok(makespan > 0);
  // Robot 1 starts at (9, 9).
  const body = page.locator('g.robot[data-robot="1"] .robot-body');
  assert.equal(await body.getAttribute('data-x'), '9.00');
  assert.equal(await body.getAttribute('data-y'), '9.00');
  await page.click('[data-cmd=step-forward]');
  await page.waitForFunction(() => /t = 1\.0 /.test(document.querySelector('.timeline .time').innerText));
  await page.keyboard.press('ArrowRight');
  await page.waitForFunction(() => /t = 2\.0 /.test(document.querySelector('.timeline .time').innerText));
  await page.keyboard.press('ArrowLeft');
  await page.waitForFunction(() => /t = 1\.0 /.test(document.querySelector('.timeline .time').innerText));
  // Play runs on animation frames to the end, then stops.
  for (let i = 0; i < 4; i++) await page.keyboard.press('ArrowUp'); // 16× speed
  // Space plays (when no button has the focus: there it presses the button, as everywhere).
  await page.evaluate(() => document.activeElement.blur());
  await page.keyboard.press(' ');
  await page.waitForFunction((end) => document.querySelector('.timeline .time').innerText.startsWith(`t = ${end.toFixed(1)}`), makespan, { timeout: 15000 });
  assert.match(await page.locator('[data-cmd=play]').innerText(), /Play/);
  await screenshot(page, '04-plan-played-back');
  // At phone width the timeline still fits and plays.
  await page.setViewportSize({ width: 390, height: 844 });
  await page.click('[data-cmd=step-back]');
  assert.ok(await page.locator('[data-cmd=play]').isVisible());
  await screenshot(page, '04-plan-phone');
  await page.setViewportSize({ width: 1280, height: 720 });
  await page.keyboard.press('r');
  await page.waitForFunction(() => /t = 0\.0 /.test(document.querySelector('.timeline .time').innerText));
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-cmd=export-plan]')]);
  assert.equal(download.suggestedFilename(), 'cbs_output.yaml');
  // Editing the scenario hides the plan (it was made for the scenario before the edit); undo brings it back.
  await page.keyboard.press('w');
  const cell = await page.locator('rect.cell[data-x="5"][data-y="5"]').boundingBox();
  await page.mouse.click(cell.x + cell.width / 2, cell.y + cell.height / 2);
  await page.locator('.timeline').waitFor({ state: 'detached' });
  await page.keyboard.press('Control+z');
  await page.locator('.timeline').waitFor();
  await page.close();
});

test('a plan for other robots is refused and the scenario stays', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  await page.setInputFiles('#file-input', {
    name: 'other.yaml', mimeType: 'application/x-yaml',
    buffer: Buffer.from('cost: 2\nschedule:\n  7:\n  - {t: 0, x: 0, y: 0}\n  - {t: 1, x: 1, y: 0}\n'),
  });
  await page.locator('.import-error').waitFor();
  assert.match(await page.locator('.import-error').innerText(), /robot 7/);
  assert.equal(await page.locator('.timeline').count(), 0);
  await page.close();
});

test('files dropped on the grid import', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  const text = 'agents:\n- name: 1\n  start: [0, 0]\n  goal: [3, 0]\nmap:\n  dimensions: [4, 2]\n  obstacles: [[1, 1]]\n';
  const dataTransfer = await page.evaluateHandle((t) => {
    const dt = new DataTransfer();
    dt.items.add(new File([t], 'dropped.yaml', { type: 'application/x-yaml' }));
    return dt;
  }, text);
  await page.dispatchEvent('.stage', 'dragover', { dataTransfer });
  await page.dispatchEvent('.stage', 'drop', { dataTransfer });
  await page.waitForFunction(() => document.querySelectorAll('rect.cell').length === 8);
  assert.match(await page.locator('.source').innerText(), /dropped\.yaml/);
  await page.close();
});
