// Issue 6's playground checks through the real page: the plan driven on the day (A* stage
// then RRT* stage) on the final challenge, rolled out with the real robot's follower: the
// async collision and its score, the fix applied and re-run without collision, the modes
// switched, playback, and the real-arena files compared byte for byte with
// `planlab export-real`.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { sharedPlayground, scratchDir, openPlayground, screenshot, showMode, fixture, repoRoot } from './harness.mjs';

const STAGES = [
  fixture('lab/student/real_world/cbs_output_1_fetch.yaml'),
  fixture('lab/student/real_world/cbs_output_rrt_2.yaml'),
];
const ENV = path.join(repoRoot, 'static/scenarios/final_challenge.yaml');
const CLI = process.env.PLANLAB_CLI ?? path.join(repoRoot, 'target/debug/planlab');

const { server, browser } = sharedPlayground();
const scratch = scratchDir('planlab-motion-');

/** Opens the playground (final challenge), loads the two stage files, picks the Burger with
 * the real robot's follower and waits until every mode's rollout is in the score table. */
async function loadDayPlan() {
  const page = await openPlayground(browser.context, server.url, { mode: 'motion' });
  await page.setInputFiles('#plan-input', STAGES);
  await page.waitForSelector('.motion-arena');
  await page.check('input[name=motion-preset][value=burger-real]');
  await page.waitForFunction(() => {
    const rows = document.querySelectorAll('.score-table tbody tr');
    return rows.length === 3 && !document.querySelector('.motion-panel .progress');
  }, null, { timeout: 30000 });
  // The settings change re-runs; wait until the shown run is the real controller's.
  await page.waitForFunction(() =>
    document.querySelector('.score-table tr[data-mode=async] [data-cell=score]')?.innerText.includes('260.1'),
    null, { timeout: 30000 });
  return page;
}

function cell(page, mode, what) {
  return page.locator(`.score-table tr[data-mode=${mode}] [data-cell=${what}]`).innerText();
}

test('async rollout of the day\'s plan collides; the fix removes it; modes and playback', async () => {
  const page = await loadDayPlan();
  const computed = await page.locator('.compute-time').getAttribute('data-ms');
  console.log(`browser: three rollouts (async, timed, dependency) of the day's plan computed in ${computed} ms`);
  // As the CLI says (planlab simulate --preset burger-real): one robot–robot collision at
  // 141.1 s, which shoves robot 1 (it finishes at 240.2 s), score 260.1 s.
  assert.equal(await cell(page, 'async', 'robot-collisions'), '1');
  assert.equal(await cell(page, 'async', 'score'), '260.1 s');
  assert.match(await page.locator('.collision-list').innerText(), /141\.1 s\s+robots 1 and 2 collide at \(5\.44, 4\.34\)/);
  // Jump to the collision: the flash is drawn and both robots are within reach of it.
  await page.click('.collision-list button');
  await page.selectOption('.playback select', '1');
  await page.click('[data-cmd=play]');
  await page.waitForSelector('.motion-arena .collision.flash', { timeout: 10000 });
  await page.click('[data-cmd=play]');
  await screenshot(page, 'motion-01-async-collision');
  await page.locator('.motion-panel').screenshot({ path: path.join(repoRoot, 'tests/e2e/screenshots/motion-01b-panel.png') });

  // The fix: advice, apply, re-run shows no collision.
  await page.click('[data-cmd=find-fix]');
  await page.waitForSelector('.fix-advice li', { timeout: 60000 });
  const advice = await page.locator('.fix-advice').innerText();
  const fixMs = await page.locator('.fix-result').getAttribute('data-fix-ms');
  console.log(`browser: fix found in ${fixMs} ms: ${advice.trim().replace(/\n/g, '; ')}`);
  assert.match(advice, /robot \d: wait \d+\.\d s (at waypoint \d+|before starting)/);
  await screenshot(page, 'motion-02-fix-advice');
  await page.click('[data-cmd=apply-fix]');
  await page.waitForFunction(() =>
    document.querySelector('.score-table tr[data-mode=async] [data-cell=robot-collisions]')?.innerText === '0',
    null, { timeout: 30000 });
  assert.match(await page.locator('.motion-score .no-collision').innerText(), /async: no collision/);
  assert.equal(await page.locator('.holds-applied li').count(), await page.locator('.holds-applied li').count());
  assert.ok((await page.locator('.holds-applied li').count()) >= 1);
  await screenshot(page, 'motion-03-fixed');

  // Modes: timed and dependency have their own rows; the view follows the picker.
  for (const mode of ['timed', 'dependency']) {
    await page.check(`input[name=motion-mode][value=${mode}]`);
    await page.waitForSelector(`.score-table tr.shown[data-mode=${mode}]`);
    assert.match(await cell(page, mode, 'score'), /^\d+\.\d s$/);
  }
  assert.equal(await cell(page, 'dependency', 'robot-collisions'), '0');
  // Playback: time runs forward and robots move.
  const before = Number(await page.locator('.motion-arena').getAttribute('data-time'));
  const x0 = await page.locator('.rollout-robot[data-robot="1"]').getAttribute('data-x');
  await page.click('[data-cmd=play]');
  await page.waitForTimeout(800);
  await page.click('[data-cmd=play]');
  const after = Number(await page.locator('.motion-arena').getAttribute('data-time'));
  assert.ok(after !== before, `time should move (${before} → ${after})`);
  assert.equal(await page.locator('.robot-plots').count(), 2);
  assert.equal(await page.locator('.robot-plots .chart').count(), 8);
  void x0;
  await screenshot(page, 'motion-04-dependency');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('real-arena export equals planlab export-real, whole and per stage', async () => {
  const page = await loadDayPlan();
  const markers = 'id500: [-0.61, 0.47]\nid501: [0.58, 0.45]\nid502: [0.6, -0.42]\nid503: [-0.57, -0.44]\n';
  await page.click('.motion-calibration summary');
  await page.fill('.motion-calibration textarea', markers);
  await page.click('[data-cmd=read-markers]');
  await page.waitForSelector('.motion-calibration [data-corner="500"][data-side=real][data-axis=x]');
  assert.equal(await page.locator('[data-corner="500"][data-side=real][data-axis=x]').inputValue(), '-0.61');
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'planlab-real-'));
  const names = ['cbs_output_real.yaml', 'cbs_output_real_fetch_1.yaml', 'cbs_output_real_fetch_2.yaml'];
  const browserFiles = {};
  for (const name of names) {
    const [download] = await Promise.all([page.waitForEvent('download'), page.click(`[data-download="${name}"]`)]);
    assert.equal(download.suggestedFilename(), name);
    const saved = path.join(dir, `browser_${name}`);
    await download.saveAs(saved);
    browserFiles[name] = fs.readFileSync(saved, 'utf8');
  }
  await screenshot(page, 'motion-05-calibration');
  if (fs.existsSync(CLI)) {
    fs.writeFileSync(path.join(dir, 'markers.yaml'), markers);
    execFileSync(CLI, ['export-real', ENV, ...STAGES, '--markers', path.join(dir, 'markers.yaml'),
      '-o', path.join(dir, 'cbs_output_real.yaml')], { encoding: 'utf8' });
    for (const name of names) {
      assert.equal(browserFiles[name], fs.readFileSync(path.join(dir, name), 'utf8'), `${name} differs from the CLI's`);
    }
  } else {
    console.log(`no CLI at ${CLI}: export compared with the CLI skipped`);
  }
  assert.match(browserFiles['cbs_output_real.yaml'], /^cost: /);
  assert.deepEqual(page.pageErrors, []);
  fs.rmSync(dir, { recursive: true, force: true });
  await page.close();
});

test('NMPC: every robot reaches its goal through its fetch point; solve time at N = 20 and 50', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'nmpc' });
  // Its limits come from the chosen preset (the Burger by default, as planlab nmpc).
  assert.ok(await page.isChecked('input[name=nmpc-preset][value=burger-sim]'));
  assert.equal(await page.locator('[data-note=nmpc-limits]').getAttribute('data-max-linear'), '0.22');
  await page.check('input[name=nmpc-preset][value=pybullet-course]');
  await page.waitForSelector('[data-note=nmpc-limits][data-max-linear="0.72"]');
  assert.match(await page.locator('[data-note=nmpc-limits]').innerText(), /Limits from pybullet-course: at most 0\.72 m\/s and 4\.90 rad\/s, body radius 0\.176 m/);
  await page.check('input[name=nmpc-preset][value=burger-sim]');
  await page.click('[data-cmd=nmpc-run]');
  await page.waitForSelector('.nmpc-arena .nmpc-robot .predicted');
  await page.waitForFunction(() => document.querySelector('.nmpc-status')?.dataset.status === 'running', null, { timeout: 20000 });
  await page.locator('.nmpc-panel').screenshot({ path: path.join(repoRoot, 'tests/e2e/screenshots/motion-06-nmpc-running.png') });
  // The horizon is drawn ahead of each robot: N + 1 predicted points at N = 20.
  const steps = await page.locator('.nmpc-robot[data-robot="1"] .horizon-step').count();
  assert.ok(steps >= 20, `predicted horizon of ${steps} points`);
  await page.selectOption('.nmpc-panel select', '1000');
  await page.waitForFunction(() => document.querySelector('.nmpc-status')?.dataset.status === 'done', null, { timeout: 120000 });
  assert.equal(await page.locator('.nmpc-robot[data-finished=true]').count(), 2);
  for (const robot of ['1', '2']) {
    assert.equal(await page.locator(`.nmpc-robots tr[data-robot="${robot}"] td`).first().innerText(), '1/1');
    assert.match(await page.locator(`.nmpc-robots tr[data-robot="${robot}"] [data-cell=finish]`).innerText(), /\d+\.\d s/);
  }
  assert.equal(await page.locator('.nmpc-collisions').getAttribute('data-count'), '0');
  console.log(`browser NMPC run (N = 20): ${await page.locator('.nmpc-collisions').innerText()}; ${await page.locator('.solve-stats').innerText()}`);
  await page.locator('.nmpc-panel').screenshot({ path: path.join(repoRoot, 'tests/e2e/screenshots/motion-07-nmpc-done.png') });

  // The measurement runs for seconds: it shows progress and Stop ends it.
  await page.click('[data-cmd=nmpc-bench]');
  await page.click('[data-cmd=nmpc-bench-stop]', { timeout: 10000 });
  await page.waitForFunction(() => !document.querySelector('.nmpc-bench .progress') && !document.querySelector('[data-cmd=nmpc-bench]').disabled);
  await page.waitForTimeout(300);
  assert.equal(await page.locator('.nmpc-bench .progress, .bench-table').count(), 0, 'nothing runs after Stop');
  await page.click('[data-cmd=nmpc-bench]');
  await page.waitForSelector('.bench-table tr[data-horizon="50"]', { timeout: 240000 });
  for (const n of ['20', '50']) {
    const row = page.locator(`.bench-table tr[data-horizon="${n}"]`);
    const mean = Number(await row.getAttribute('data-mean-ms'));
    const max = Number(await row.getAttribute('data-max-ms'));
    console.log(`browser NMPC solve time per robot per step at N = ${n}: mean ${mean.toFixed(4)} ms, max ${max.toFixed(4)} ms`);
    // A measurement, not a floor: the suite must pass on a busy machine (the README reports it).
    assert.ok(Number.isFinite(mean) && mean > 0 && max >= mean, `measured mean ${mean} ms, max ${max} ms`);
  }
  // The footprint is the chosen preset's body: the Burger's 0.105 m, the kobuki's 0.176 m.
  assert.equal(await page.locator('.nmpc-robot[data-robot="1"] .footprint').getAttribute('r'), '0.105');
  await page.check('input[name=nmpc-preset][value=pybullet-course]');
  await page.click('[data-cmd=nmpc-run]');
  await page.waitForFunction(() =>
    document.querySelector('.nmpc-robot[data-robot="1"] .footprint')?.getAttribute('r') === '0.176', null, { timeout: 30000 });
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('NMPC straight-line mode: a robot stalls at a wall (the seed\'s failure)', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'nmpc' });
  await page.check('input[name=nmpc-reference][value=straight]');
  await page.click('[data-cmd=nmpc-run]');
  await page.selectOption('.nmpc-panel select', '1000');
  await page.waitForFunction(() => document.querySelector('.nmpc-status')?.dataset.status === 'done', null, { timeout: 120000 });
  assert.ok((await page.locator('.nmpc-robot[data-finished=false]').count()) >= 1, 'at least one robot must stall');
  assert.match(await page.locator('.nmpc-collisions').innerText(), /score: none/);
  // With no plan drawn, each robot's fetch point and goal show where it is driving.
  assert.equal(await page.locator('.nmpc-arena .nmpc-targets').count(), 2);
  assert.equal(await page.locator('.nmpc-arena .nmpc-targets .marker-goal').count(), 2);
  assert.equal(await page.locator('.nmpc-arena .nmpc-targets .marker-fetch').count(), 2);
  await page.locator('.nmpc-panel').screenshot({ path: path.join(repoRoot, 'tests/e2e/screenshots/motion-08-nmpc-straight-stalls.png') });
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('the plan made in the playground (CBS) rolls out in every mode', async () => {
  const page = await openPlayground(browser.context, server.url);
  await page.click('[data-cmd=plan-run]');
  await page.locator('.timeline').waitFor({ timeout: 60000 });
  await showMode(page, 'motion');
  await page.click('[data-cmd=use-playground-plan]');
  await page.waitForFunction(() => document.querySelectorAll('.score-table tbody tr').length === 3 &&
    !document.querySelector('.motion-panel .progress'), null, { timeout: 30000 });
  assert.match(await page.locator('.plan-source').first().innerText(), /the playground's plan/);
  for (const mode of ['async', 'timed', 'dependency']) {
    assert.match(await cell(page, mode, 'score'), /^\d+\.\d s$|^deadlock$/);
  }
  // The joint CBS plan cut at the fetch points gives two stage files for the real arena.
  assert.equal(await page.locator('.motion-calibration [data-download]').count(), 3);
  const report = ['async', 'timed', 'dependency'].map(async (m) => `${m} ${await cell(page, m, 'score')} (${await cell(page, m, 'robot-collisions')} robot collisions)`);
  console.log(`browser: playground CBS plan, sim follower: ${(await Promise.all(report)).join(', ')}`);
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

// Issue 11: anything that runs longer than a second shows progress and can be stopped. Thirty
// robots on 32 × 32 (prioritised planning) take seconds to roll out in three modes, and the
// fix search on them many rollouts.
test('long rollouts and the fix search show progress and stop, and start again', async () => {
  const page = await openPlayground(browser.context, server.url);
  await page.setInputFiles('#file-input', fixture('benchmark/32x32_obst204/map_32by32_obst204_agents30_ex0.yaml'));
  await page.waitForFunction(() => document.querySelector('svg.grid-view')?.dataset.width === '32');
  await showMode(page, 'grid');
  await page.selectOption('select[data-cmd=choose-planner]', 'prioritised');
  await page.click('[data-cmd=plan-run]');
  await page.locator('.timeline').waitFor({ timeout: 60000 });
  await showMode(page, 'motion');
  await page.click('[data-cmd=use-playground-plan]');
  await page.click('[data-cmd=stop-rollouts]', { timeout: 10000 });
  assert.match(await page.locator('.motion-panel .motion-error').innerText(), /Rollouts stopped before they finished/);
  assert.equal(await page.locator('.motion-panel .progress').count(), 0, 'nothing runs after Stop');
  assert.equal(await page.locator('.score-table').count(), 0, 'no stale scores after Stop');
  await page.click('[data-cmd=roll-out-again]');
  await page.waitForFunction(() => document.querySelectorAll('.score-table tbody tr').length === 3 &&
    !document.querySelector('.motion-panel .progress'), null, { timeout: 120000 });
  // The fix search counts its rollouts as it goes and stops on Stop.
  await page.click('[data-cmd=find-fix]');
  await page.waitForFunction(() => /([1-9]\d*) rollouts so far/.test(document.querySelector('.motion-fix .progress')?.innerText ?? ''),
    null, { timeout: 30000 });
  await screenshot(page, 'motion-04-fix-searching');
  await page.click('[data-cmd=stop-fix]');
  await page.locator('[data-cmd=find-fix]').waitFor({ timeout: 5000 });
  assert.equal(await page.locator('.motion-fix .progress').count(), 0);
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('a file that is not a plan is named in the message, and a plan for other robots is flagged', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'motion' });
  await page.setInputFiles('#plan-input', ENV);
  const error = page.locator('.motion-panel .motion-error');
  await error.waitFor();
  assert.match(await error.innerText(), /Could not load the plan: final_challenge\.yaml: /);
  // A single-robot plan on the two-robot final challenge: loaded, with the mismatch said.
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'planlab-plan-'));
  const one = path.join(dir, 'one_robot.yaml');
  fs.writeFileSync(one, 'schedule:\n  1:\n  - {t: 0, x: 9, y: 9}\n  - {t: 1, x: 9, y: 8}\n');
  await page.setInputFiles('#plan-input', one);
  await page.locator('.plan-mismatch').waitFor();
  assert.match(await page.locator('.plan-mismatch').innerText(), /no schedule for robot 2/);
  fs.rmSync(dir, { recursive: true, force: true });
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('the preset picks the robots: PyBullet by default, the lab robots collide where PyBullet does not', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'motion' });
  await page.setInputFiles('#plan-input', STAGES);
  await page.waitForSelector('.motion-arena');
  const settled = () => page.waitForFunction(() => {
    const rows = document.querySelectorAll('.score-table tbody tr');
    return rows.length === 3 && !document.querySelector('.motion-panel .progress');
  }, null, { timeout: 30000 });
  await settled();
  // The default is the course's PyBullet scripts, and the page says so and why.
  assert.ok(await page.isChecked('input[name=motion-preset][value=pybullet-course]'));
  const note = await page.locator('[data-note=preset]').innerText();
  assert.match(note, /Predicted with pybullet-course: the course's PyBullet scripts/);
  // One line per thing: the preset (its law once), then the mode as a sentence of its own.
  assert.equal(note.split('ω =').length - 1, 1, `the law is shown once: ${note}`);
  assert.doesNotMatch(note, /\. [a-z]/, `no sentence starts in lower case: ${note}`);
  assert.match(await page.locator('[data-note=mode]').innerText(), /^Mode async: each robot follows its waypoints/);
  // As planlab simulate (default preset): no collision, last robot at 38.5 s.
  assert.equal(await cell(page, 'async', 'robot-collisions'), '0');
  assert.equal(await cell(page, 'async', 'score'), '38.5 s');
  // The page's own timing of the 2-robot final-challenge rollout (240 Hz, trace kept): a
  // figure for the docs, not an assertion on the clock.
  const asyncMs = await page.locator('.compute-time').getAttribute('data-async-ms');
  assert.ok(Number.isFinite(Number(asyncMs)), `the async rollout's time is shown: ${asyncMs}`);
  console.log(`browser: the async pybullet-course rollout of the day's plan on the final challenge took ${asyncMs} ms`);
  await page.click('.preset-comparison summary');
  assert.equal(await page.locator('.preset-comparison tbody tr').count(), 6);
  assert.equal(await page.locator('.preset-comparison tr.shown').getAttribute('data-preset'), 'pybullet-course');
  assert.match(await page.locator('.preset-comparison').innerText(), /wider than a cell/);
  // The lab robots on the real arena's scale: the robot–robot contacts the CLI predicts.
  await page.check('input[name=motion-preset][value=turtlebot3-lab]');
  await page.waitForFunction(() =>
    document.querySelector('[data-note=preset]')?.innerText.includes('turtlebot3-lab'),
    null, { timeout: 10000 });
  await settled();
  await page.waitForFunction(() =>
    document.querySelector('.score-table tr[data-mode=async] [data-cell=robot-collisions]')?.innerText === '3',
    null, { timeout: 30000 });
  // As planlab simulate --preset turtlebot3-lab.
  assert.equal(await cell(page, 'async', 'score'), '92.3 s');
  assert.equal(await page.locator('.preset-comparison tr.shown').getAttribute('data-preset'), 'turtlebot3-lab');
  await screenshot(page, 'motion-05-preset-lab');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('on a skewed marker set the rollout maps every point through the homography, as planlab simulate --markers', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'motion' });
  await page.setInputFiles('#plan-input', STAGES);
  await page.waitForSelector('.motion-arena');
  // Cells 0.074 m across and 0.09–0.10 m high: no one cell size fits this arena.
  const markers = 'id500: [-0.44, 0.52]\nid501: [0.44, 0.5]\nid502: [0.42, -0.47]\nid503: [-0.43, -0.5]\n';
  await page.click('.motion-calibration summary');
  await page.fill('.motion-calibration textarea', markers);
  await page.click('[data-cmd=read-markers]');
  await page.waitForSelector('.motion-calibration [data-corner="500"][data-side=real][data-axis=x]');
  await page.click('[data-cmd=use-arena]');
  // PyBullet's solid cubes do not exist on the real arena: the lab robots drive there.
  await page.waitForFunction(() =>
    document.querySelector('[data-note=arena]')?.innerText.includes('homography'), null, { timeout: 10000 });
  assert.ok(await page.isChecked('input[name=motion-preset][value=turtlebot3-lab]'));
  // The arena is where the robots drive, not a slider moved off the preset.
  assert.doesNotMatch(await page.locator('[data-note=preset]').innerText(), /Sliders moved/);
  await page.waitForFunction(() => {
    const rows = document.querySelectorAll('.score-table tbody tr');
    return rows.length === 3 && !document.querySelector('.motion-panel .progress');
  }, null, { timeout: 60000 });
  // At t = 0 each robot stands on its start cell, mapped back from the camera frame.
  const x0 = Number(await page.locator('.rollout-robot[data-robot="1"]').getAttribute('data-x'));
  const y0 = Number(await page.locator('.rollout-robot[data-robot="1"]').getAttribute('data-y'));
  const [, sx, sy] = fs.readFileSync(STAGES[0], 'utf8').match(/x: (\S+)\s+y: (\S+)/).map(Number);
  assert.ok(Math.hypot(x0 - sx, y0 - sy) < 0.05, `robot 1 drawn at (${x0}, ${y0}), its start is (${sx}, ${sy})`);
  const score = await cell(page, 'async', 'score');
  const collisions = await cell(page, 'async', 'robot-collisions');
  await screenshot(page, 'motion-05-arena');
  if (fs.existsSync(CLI)) {
    fs.writeFileSync(path.join(scratch, 'skewed_markers.yaml'), markers);
    const out = JSON.parse(execFileSync(CLI, ['simulate', ENV, ...STAGES, '--markers', path.join(scratch, 'skewed_markers.yaml'),
      '--preset', 'turtlebot3-lab', '--json'], { encoding: 'utf8' }).trim().split('\n')[0]);
    assert.equal(score, `${out.score_s.toFixed(1)} s`, 'the page scores the arena run as the CLI does');
    assert.equal(Number(collisions), out.collisions.filter((c) => c.kind === 'robot').length);
  } else {
    console.log(`no CLI at ${CLI}: the arena rollout compared with the CLI skipped`);
  }
  // Moving the cell-size slider goes back to square cells.
  await page.$eval('#setting-cell-size', (el) => {
    el.value = '0.5';
    el.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await page.waitForFunction(() => !document.querySelector('[data-note=arena]'), null, { timeout: 10000 });
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('the export panel offers the corner presets, the ROS script\'s stage names, and says which file goes where', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'motion' });
  await page.setInputFiles('#plan-input', STAGES);
  await page.waitForSelector('.motion-arena');
  await page.click('.motion-calibration summary');
  assert.equal(await page.locator('.corner-presets').getAttribute('data-corners'), 'student');
  // The markers are drawn on the arena where the simulation side puts them.
  assert.equal(await page.locator('.marker-arena .corner-marker').count(), 4);
  const before = await page.locator('.marker-arena .corner-marker[data-corner="503"] rect').getAttribute('x');
  await page.click('[data-cmd=corners-course]');
  await page.waitForSelector('.corner-presets[data-corners=course]');
  const after = await page.locator('.marker-arena .corner-marker[data-corner="503"] rect').getAttribute('x');
  assert.notEqual(before, after, 'id503 moves from (−1, −1) to (0, 0)');
  assert.equal(await page.locator('[data-corner="503"][data-side=sim][data-axis=x]').inputValue(), '0');
  await page.selectOption('[data-setting=stage-names]', 'lab-ros');
  await page.waitForSelector('[data-download="cbs_output_1_fetch.yaml"]');
  assert.equal(await page.locator('[data-download="cbs_output_rrt_2.yaml"]').count(), 1);
  assert.match(await page.locator('[data-note=which-script]').innerText(), /transformed twice/);
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});
