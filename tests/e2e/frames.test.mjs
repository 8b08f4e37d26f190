// Issue 11's frame budget, measured (not asserted: a busy machine stretches every frame): in
// each mode, the page's own heaviest work — a long plain CBS, RRT* to 10 000 samples,
// continuous CBS, the rollouts, NMPC at 20 ticks per frame, the comparator, live replanning
// while walls are drawn, and CBS on a 32 × 32 map with 30 robots — runs while the page records
// the gaps between its animation frames. The longest gap per mode is printed as a table
// ("frame gaps: …"); the README quotes a quiet machine's figures. Each mode must at least keep
// drawing (several frames while it works), which is what a frozen page would fail.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { sharedPlayground, openPlayground, showMode, fixture, dragCells, startFrames, stopFrames, corridorWithPlainCbs } from './harness.mjs';

const { server, browser } = sharedPlayground();

/** The frames seen, the longest gap and the 99th percentile gap (ms) of a recording. */
function frameFigures({ gaps }) {
  const sorted = gaps.slice().sort((x, y) => x - y);
  return { frames: gaps.length, longest: Math.max(0, ...gaps), p99: sorted[Math.floor(gaps.length * 0.99)] ?? 0 };
}

/** Plans the scenario on screen with the grid planners (CBS) and shows `mode`. */
async function planThenShow(page, mode) {
  await showMode(page, 'grid');
  await page.click('[data-cmd=plan-run]');
  await page.locator('.timeline').waitFor({ timeout: 30000 });
  await showMode(page, mode);
}

/** Waits until `done` holds in the page or `ms` pass, whichever is first. */
async function runFor(page, done, ms) {
  await page.waitForFunction(done, null, { timeout: ms }).catch(() => {});
}

const WORKLOADS = [
  {
    name: 'edit: drawing walls (live replanning)',
    setup: (page) => planThenShow(page, 'edit'),
    work: async (page) => {
      await page.keyboard.press('w');
      await dragCells(page, [[0, 5], [1, 5], [2, 5], [3, 5], [4, 5], [5, 5]]);
      await page.keyboard.press('Control+z');
      await dragCells(page, [[5, 7], [6, 7], [7, 7]]);
    },
  },
  {
    name: 'grid: plain CBS, 4 robots in a corridor',
    setup: (page) => corridorWithPlainCbs(page, 9, 4, [[0, 8], [8, 0], [1, 7], [7, 1]]),
    work: async (page) => {
      await page.click('[data-cmd=plan-run]');
      await runFor(page, () => document.querySelector('[data-outcome]'), 2500);
    },
  },
  {
    name: 'grid: CBS on 32 × 32 with 30 robots',
    setup: async (page) => {
      await showMode(page, 'edit');
      await page.setInputFiles('#file-input', fixture('benchmark/32x32_obst204/map_32by32_obst204_agents30_ex0.yaml'));
      await page.waitForFunction(() => document.querySelector('svg.grid-view')?.dataset.width === '32');
      await showMode(page, 'grid');
    },
    work: async (page) => {
      await page.click('[data-cmd=plan-run]');
      await runFor(page, () => document.querySelector('[data-outcome]'), 10000);
    },
  },
  {
    name: 'rrt: RRT* to 10 000 samples',
    setup: async (page) => { await showMode(page, 'rrt'); },
    work: async (page) => {
      await page.click('#rrt-play');
      await runFor(page, () => document.querySelector('#rrt-play')?.disabled, 15000);
    },
  },
  {
    name: 'ccbs: CBS over RRT* on the final challenge',
    setup: async (page) => { await showMode(page, 'ccbs'); },
    work: async (page) => {
      await page.click('#ccbs-run');
      await runFor(page, () => /conflict-free plan|gave up|no plan/i.test(document.querySelector('.ccbs-status')?.innerText ?? ''), 30000);
    },
  },
  {
    name: 'motion: rollouts of the playground plan',
    setup: (page) => planThenShow(page, 'motion'),
    work: async (page) => {
      await page.click('[data-cmd=use-playground-plan]');
      await runFor(page, () => document.querySelectorAll('.score-table tbody tr').length === 3 && !document.querySelector('.motion-panel .progress'), 30000);
    },
  },
  {
    name: 'nmpc: 20 ticks per frame',
    setup: async (page) => {
      await showMode(page, 'nmpc');
      await page.selectOption('select[aria-label="Control ticks per animation frame"]', '20');
    },
    work: async (page) => {
      await page.click('[data-cmd=nmpc-run]');
      await runFor(page, () => document.querySelector('.nmpc-status')?.dataset.status === 'done', 4000);
      await page.click('[data-cmd=nmpc-pause]').catch(() => {});
    },
  },
  {
    name: 'compare: all five, 10 000 samples per stage',
    setup: async (page) => {
      await showMode(page, 'compare');
      await page.click('#compare-cbs-rrt');
      // Five times the default, so the comparison runs for seconds rather than a few frames.
      await page.fill('#compare-samples', '10000');
    },
    work: async (page) => {
      await page.click('#compare-run');
      await runFor(page, () => document.querySelectorAll('.compare-table tr.pending').length === 0
        && document.querySelectorAll('.compare-table tbody tr').length === 5, 60000);
    },
  },
];

test('the longest frame gap in every mode, measured while its heaviest work runs', async () => {
  const rows = [];
  for (const { name, setup, work } of WORKLOADS) {
    // A fresh page each: one mode's leftovers do not load the next one's frames.
    const page = await openPlayground(browser.context, server.url);
    await page.setViewportSize({ width: 1400, height: 900 });
    await setup(page);
    await startFrames(page);
    const started = Date.now();
    await work(page);
    const seconds = (Date.now() - started) / 1000;
    const { frames, longest, p99 } = frameFigures(await stopFrames(page));
    rows.push({ name, seconds, frames, longest, p99 });
    assert.ok(frames >= 3, `${name}: only ${frames} frames in ${seconds.toFixed(1)} s (the page froze)`);
    assert.deepEqual(page.pageErrors, [], name);
    await page.close();
  }
  console.log('frame gaps (1400 × 900, headless Chromium; longest and 99th percentile gap between animation frames while the work ran):');
  for (const r of rows) {
    console.log(`  ${r.name.padEnd(44)} ${r.seconds.toFixed(1).padStart(5)} s  ${String(r.frames).padStart(5)} frames  longest ${r.longest.toFixed(1).padStart(7)} ms  p99 ${r.p99.toFixed(1).padStart(6)} ms`);
  }
});
