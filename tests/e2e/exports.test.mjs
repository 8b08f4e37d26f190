// What the playground downloads is exactly what the CLI writes for the same input: env.yaml
// for an imported two-stage pair, the per-stage files of a plan with fetch points, and the
// cbs_output.yaml of a plan found in the page (statistics included; only runtime_s differs).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { sharedPlayground, scratchDir, openPlayground, showMode, fixture } from './harness.mjs';

const cli = process.env.PLANLAB_CLI;
const { server, browser } = sharedPlayground();
const dir = scratchDir('planlab-export-');

async function download(page, selector) {
  const [d] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  const file = path.join(dir, `web-${d.suggestedFilename()}`);
  await d.saveAs(file);
  return fs.readFileSync(file, 'utf8');
}

test('env.yaml of an imported two-stage pair equals planlab convert --stages', { skip: !cli && 'PLANLAB_CLI not set (run.sh sets it)' }, async () => {
  const stages = 'lab/student/turtlebot_simulation_pybullet/final_challenge';
  const [s1, s2] = [fixture(`${stages}/env_2.yaml`), fixture(`${stages}/env_2_stage.yaml`)];
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  await page.setInputFiles('#file-input', [s1, s2]);
  await page.waitForFunction(() => /env_2\.yaml \+ env_2_stage\.yaml/.test(document.querySelector('.source').innerText));
  const web = await download(page, '[data-cmd=export-env]');
  const out = path.join(dir, 'cli-env.yaml');
  execFileSync(cli, ['convert', '--stages', s1, s2, '-o', out]);
  assert.equal(web, fs.readFileSync(out, 'utf8'));
  await page.close();
});

test('stage files of a plan with fetch points equal planlab convert --split', { skip: !cli && 'PLANLAB_CLI not set (run.sh sets it)' }, async () => {
  const env = 'agents:\n- name: 1\n  start: [0, 0]\n  fetch: [[2, 0]]\n  goal: [1, 0]\nmap:\n  dimensions: [3, 2]\n  obstacles: []\n';
  const plan = 'cost: 4\nschedule:\n  1:\n  - {t: 0, x: 0, y: 0}\n  - {t: 1, x: 1, y: 0}\n  - {t: 2, x: 2, y: 0}\n  - {t: 3, x: 1, y: 0}\n';
  fs.writeFileSync(path.join(dir, 'env.yaml'), env);
  fs.writeFileSync(path.join(dir, 'plan.yaml'), plan);
  const page = await openPlayground(browser.context, server.url);
  await page.setInputFiles('#file-input', [path.join(dir, 'env.yaml'), path.join(dir, 'plan.yaml')]);
  await page.locator('[data-cmd=export-stages]').waitFor();
  const downloads = [];
  page.on('download', (d) => downloads.push(d));
  await page.click('[data-cmd=export-stages]');
  for (let i = 0; i < 50 && downloads.length < 2; i++) await new Promise((r) => setTimeout(r, 100));
  assert.deepEqual(downloads.map((d) => d.suggestedFilename()), ['cbs_output_fetch_1.yaml', 'cbs_output_fetch_2.yaml']);
  execFileSync(cli, ['convert', '--split', path.join(dir, 'plan.yaml'), '--scenario', path.join(dir, 'env.yaml'), '-o', path.join(dir, 'cbs_output.yaml')]);
  for (const d of downloads) {
    const web = path.join(dir, `web-${d.suggestedFilename()}`);
    await d.saveAs(web);
    assert.equal(fs.readFileSync(web, 'utf8'), fs.readFileSync(path.join(dir, d.suggestedFilename()), 'utf8'), d.suggestedFilename());
  }
  // cbs_output.yaml itself: what write_plan gives, as `planlab` reads it back.
  const cbs = await download(page, '[data-cmd=export-plan]');
  assert.match(cbs, /^cost: 4\nschedule:\n {2}1:\n {2}- t: 0\n/);
  await page.close();
});

// runtime_s is each side's own measurement of the planning time; everything else must match.
const maskRuntime = (text) => text.replace(/^( {2}runtime_s: ).*$/m, '$1(masked)');

for (const [choice, algo] of [['cbs', 'cbs'], ['staged', 'cbs-staged']]) {
  test(`cbs_output.yaml planned in the page with ${algo} equals planlab plan --algo ${algo} but for runtime_s`, { skip: !cli && 'PLANLAB_CLI not set (run.sh sets it)' }, async () => {
    const stages = 'lab/student/turtlebot_simulation_pybullet/final_challenge';
    const page = await openPlayground(browser.context, server.url);
    await page.setInputFiles('#file-input', [fixture(`${stages}/env_2.yaml`), fixture(`${stages}/env_2_stage.yaml`)]);
    await page.waitForFunction(() => /env_2\.yaml \+ env_2_stage\.yaml/.test(document.querySelector('.source').innerText));
    await page.selectOption('select[aria-label="Planner"]', choice);
    await page.click('[data-cmd=plan-run]');
    // The staged plan has a seam conflict: the page says so as the CLI does, not "Solved".
    const outcome = algo === 'cbs-staged' ? 'violations' : 'solved';
    await page.locator(`[data-outcome=${outcome}]`).waitFor({ timeout: 20000 });
    if (algo === 'cbs-staged') {
      const said = await page.locator('[data-outcome=violations]').innerText();
      assert.match(said, /the independent check finds 1 problem/);
      assert.match(said, /t = 24: robots 1 and 2 are both at \(6, 0\)/);
      assert.match(said, /each stage on its own/);
    }
    const web = await download(page, '[data-cmd=export-plan]');
    await showMode(page, 'edit');
    const env = path.join(dir, `${algo}-env.yaml`);
    fs.writeFileSync(env, await download(page, '[data-cmd=export-env]'));
    const out = path.join(dir, `cli-${algo}.yaml`);
    // The staged plan has a seam conflict (t = 24, both robots at (6, 0)): the CLI writes it
    // and says so with exit code 1, as the page marks it on the timeline.
    const run = spawnSync(cli, ['plan', env, '--algo', algo, '-o', out], { encoding: 'utf8' });
    if (algo === 'cbs-staged') {
      assert.equal(run.status, 1, run.stderr);
      assert.match(run.stderr, /t = 24: robots 1 and 2 are both at \(6, 0\)/);
    } else {
      assert.equal(run.status, 0, run.stderr);
    }
    const expected = fs.readFileSync(out, 'utf8');
    assert.match(web, new RegExp(`\nstatistics:\n  algorithm: ${algo}\n`));
    assert.match(web, /\n {2}runtime_s: \d/);
    assert.equal(maskRuntime(web), maskRuntime(expected));
    await page.close();
  });
}
