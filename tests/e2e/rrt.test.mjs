// Issue 5's playground part through the real page: the RRT panel grows a tree on the final
// challenge (step 100 samples and count the SVG edges, play to the end, best path and the
// RRT* cost plot), seeds (a new seed gives a different tree, the same seed the same tree),
// the in-browser time per 10 000 RRT* samples (printed for the report), and the comparator
// (table filled for every chosen planner, side-by-side plots, SVG download).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { sharedPlayground, openPlayground, screenshot, showMode, eventually } from './harness.mjs';

const { server, browser } = sharedPlayground();

/** Edges in every stage's tree: the counts the trees' canvas holds (data-edges), checked
 * against the edges its last paint stroked (data-drawn). */
async function treeEdges(page) {
  const canvas = page.locator('.rrt-arena canvas.tree-edges');
  return eventually(async () => {
    const [edges, drawn] = await Promise.all([canvas.getAttribute('data-edges'), canvas.getAttribute('data-drawn')]);
    const total = edges.split(',').reduce((n, e) => n + Number(e), 0);
    assert.equal(Number(drawn), total, `${drawn} edges stroked, data-edges ${edges}`);
    return total;
  });
}

/** A hash of every edge of every stage's tree (the canvas's data-shape). */
async function treeShape(page) {
  return page.locator('.rrt-arena canvas.tree-edges').getAttribute('data-shape');
}

async function samplesShown(page) {
  const text = await page.locator('.rrt-status .samples').innerText();
  return Number(text.replace(/\D/g, ''));
}

async function nodesShown(page) {
  const nodes = await page.locator('.rrt-stages tbody tr td:nth-child(3)').allInnerTexts();
  return nodes.reduce((n, t) => n + Number(t), 0);
}

async function openRrtPanel(page) {
  await showMode(page, 'rrt');
  await page.waitForSelector('svg.rrt-tree');
}

test('stepping grows the tree: 100 samples, then 100 more', async () => {
  const page = await openPlayground(browser.context, server.url);
  await openRrtPanel(page);
  assert.equal(await samplesShown(page), 0);
  assert.equal(await treeEdges(page), 0);
  await page.click('#rrt-step-100');
  await eventually(async () => assert.equal(await samplesShown(page), 100));
  const after100 = await treeEdges(page);
  // Each sample adds at most one node (rejections add none: from the start's corner most
  // steps run into the walls), and every node but a root hangs on one edge.
  assert.ok(after100 > 0 && after100 <= 100, `${after100} edges after 100 samples`);
  assert.equal(after100, (await nodesShown(page)) - 2, 'edges = nodes − one root per stage');
  // The markers are drawn over the tree, not covered by it: the trees' canvas lies under the
  // SVG of walls and stops, in the same square.
  const layers = await page.evaluate(() => {
    const canvas = document.querySelector('.rrt-arena canvas.tree-edges');
    const svg = document.querySelector('.rrt-arena svg.rrt-tree');
    const [c, v] = [canvas.getBoundingClientRect(), svg.getBoundingClientRect()];
    return { under: !!(canvas.compareDocumentPosition(svg) & Node.DOCUMENT_POSITION_FOLLOWING) && !!svg.querySelector('g.stops'),
      same: [c.left - v.left, c.top - v.top, c.width - v.width, c.height - v.height].every((d) => Math.abs(d) < 0.5) };
  });
  assert.deepEqual(layers, { under: true, same: true });
  await page.click('#rrt-step');
  await eventually(async () => assert.equal(await samplesShown(page), 101));
  assert.equal(await page.locator('svg.rrt-tree circle.last-sample').count(), 1);
  await page.click('#rrt-step-100');
  await eventually(async () => assert.equal(await samplesShown(page), 201));
  assert.ok((await treeEdges(page)) > after100, 'the tree grew');
  const rewired = Number(await page.locator('svg.rrt-tree path.rewired').getAttribute('data-edges'));
  assert.ok(rewired > 0, 'RRT* rewired edges in these steps (seed 1), and they are highlighted');
  // Keyboard: the buttons are ordinary buttons.
  await page.focus('#rrt-step');
  await page.keyboard.press('Enter');
  await eventually(async () => assert.equal(await samplesShown(page), 202));
  await page.locator('.rrt-panel h2').scrollIntoViewIfNeeded();
  await page.evaluate(() => window.scrollBy(0, document.querySelector('.rrt-panel h2').getBoundingClientRect().top - 8));
  await screenshot(page, 'rrt-01-after-202-samples');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('play to the end: every stage has a best path, the cost plot falls towards the optimum', async () => {
  const page = await openPlayground(browser.context, server.url);
  await openRrtPanel(page);
  await page.fill('#rrt-samples', '4000');
  await eventually(async () => assert.match(await page.locator('output[for=rrt-samples]').innerText(), /4000/));
  await page.selectOption('#rrt-speed', { label: 'as fast as possible' });
  const started = Date.now();
  await page.click('#rrt-play');
  await page.waitForFunction(() => document.querySelector('#rrt-play').disabled, null, { timeout: 30000 });
  console.log(`RRT* 2 stages × 4000 samples played to the end in ${Date.now() - started} ms (drawing included)`);
  assert.match(await page.locator('.rrt-status').innerText(), /finished: every stage has a path/);
  assert.equal(await samplesShown(page), 8000);
  assert.equal(await page.locator('svg.rrt-tree polyline.best-path').count(), 2);
  assert.equal(await page.locator('svg.rrt-tree path.rewired').getAttribute('data-edges'), '0', 'highlights end with the search');
  const lines = page.locator('svg.cost-plot polyline.cost-line');
  assert.equal(await lines.count(), 2);
  assert.equal(await page.locator('svg.cost-plot line.optimum').count(), 2);
  // Best costs never rise, and are no shorter than the exact shortest path.
  const stages = await page.locator('.rrt-stages tbody tr').evaluateAll((rows) =>
    rows.map((r) => [...r.querySelectorAll('td')].map((td) => td.innerText)),
  );
  for (const [stage, , , best, exact] of stages) {
    assert.ok(Number(best) >= Number(exact) - 1e-9, `stage ${stage}: ${best} < exact ${exact}`);
    assert.ok(Number(best) < Number(exact) * 1.15, `stage ${stage}: ${best} far above exact ${exact}`);
  }
  const ys = await lines.first().evaluate((l) => l.getAttribute('points').trim().split(/\s+/).map((p) => Number(p.split(',')[1])));
  for (let i = 1; i < ys.length; i++) assert.ok(ys[i] >= ys[i - 1] - 1e-9, 'SVG y grows downwards as the cost falls');
  const live = await page.locator('.rrt-status').innerText();
  console.log(`live figure: ${live.match(/[\d.]+ ms of planning per 10 000 samples so far/)?.[0]}`);
  await screenshot(page, 'rrt-02-played-to-the-end');
  await page.setViewportSize({ width: 390, height: 844 });
  await page.locator('.rrt-panel h2').scrollIntoViewIfNeeded();
  await screenshot(page, 'rrt-02-played-to-the-end-phone');
  const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  assert.ok(overflow <= 0, `the page is ${overflow} px wider than a phone`);
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('a new seed gives a different tree; the same seed gives the same tree', async () => {
  const page = await openPlayground(browser.context, server.url);
  await openRrtPanel(page);
  const grow = async () => {
    await page.click('#rrt-step-100');
    await eventually(async () => assert.equal(await samplesShown(page), 100));
    return treeShape(page);
  };
  await page.fill('#rrt-seed', '42');
  const first = await grow();
  await page.click('#rrt-reset');
  await eventually(async () => assert.equal(await samplesShown(page), 0));
  assert.equal(await grow(), first, 'reset and regrow with seed 42');
  await page.click('#rrt-new-seed');
  await eventually(async () => assert.notEqual(await page.locator('output[for=rrt-seed]').innerText(), '42'));
  const other = await grow();
  assert.notEqual(other, first, 'another seed grows another tree');
  await page.fill('#rrt-seed', '42');
  assert.equal(await grow(), first, 'seed 42 again gives the first tree');
  // RRT stops at its first path; RRT* would keep going.
  await page.selectOption('#rrt-algo', 'rrt');
  await page.selectOption('#rrt-speed', { label: 'as fast as possible' });
  await page.click('#rrt-play');
  await page.waitForFunction(() => document.querySelector('#rrt-play').disabled, null, { timeout: 30000 });
  assert.ok((await samplesShown(page)) < 2 * 10000, 'RRT stopped before its budget');
  assert.equal(await page.locator('svg.cost-plot').count(), 0, 'no cost plot for RRT');
  await screenshot(page, 'rrt-03-rrt-first-paths');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('RRT* time per 10 000 samples in this browser', async () => {
  const page = await openPlayground(browser.context, server.url);
  await openRrtPanel(page);
  const figures = [];
  for (let i = 0; i < 5; i++) {
    await page.click('#rrt-measure');
    const ms = await eventually(async () => {
      const shown = page.locator('.rrt-measured');
      assert.equal(await shown.getAttribute('data-run'), String(i + 1));
      return Number(await shown.getAttribute('data-ms-per-ten-k'));
    });
    assert.ok(Number.isFinite(ms) && ms > 0, `measured ${ms}`);
    figures.push(ms);
  }
  await page.locator('.rrt-measured').scrollIntoViewIfNeeded();
  const text = await page.locator('.rrt-measured').innerText();
  assert.match(text, /robot 1: [\d.]+ vs exact [\d.]+/);
  assert.match(text, /median of 5 runs [\d.]+ ms, fastest [\d.]+ ms/);
  figures.sort((a, b) => a - b);
  console.log(`in-browser RRT* ms per 10 000 samples over 5 runs: ${figures.map((f) => f.toFixed(1)).join(', ')} (median ${figures[2].toFixed(1)})`);
  console.log(`measurement text: ${text}`);
  await screenshot(page, 'rrt-04-measured');
  await page.close();
});

test('the comparator fills its table and draws one plot per planner', async () => {
  const page = await openPlayground(browser.context, server.url);
  await showMode(page, 'compare');
  await page.click('#compare-cbs-rrt'); // all five planners
  await page.click('#compare-run');
  await page.waitForFunction(() => document.querySelectorAll('.compare-table tr.pending').length === 0
    && document.querySelectorAll('.compare-table tbody tr').length === 5, null, { timeout: 60000 });
  const rows = await page.locator('.compare-table tbody tr').evaluateAll((trs) =>
    trs.map((tr) => ({ planner: tr.dataset.planner, failed: tr.classList.contains('failed'), cells: [...tr.querySelectorAll('td')].map((td) => td.innerText) })),
  );
  console.log('comparator on the final challenge (2000 samples per stage, seed 1):');
  for (const r of rows) console.log(`  ${r.planner.padEnd(13)} ${r.cells.join('  ')}`);
  assert.deepEqual(rows.map((r) => r.planner), ['rrt', 'rrt-star', 'cbs-rrt', 'cbs-rrt-star', 'hybrid']);
  for (const r of rows.filter((r) => r.planner.startsWith('cbs') || r.planner === 'hybrid')) {
    assert.equal(r.failed, false, `${r.planner}: ${r.cells.join(' ')}`);
  }
  for (const r of rows.filter((r) => !r.failed)) {
    const [length, ms, nodes] = r.cells.map(Number);
    assert.ok(length > 0 && ms >= 0 && nodes > 0, `${r.planner}: ${r.cells.join(' ')}`);
  }
  // Every planner's panel, with the plan's paths (one per robot) where it found one.
  assert.equal(await page.locator('.compare-plots svg g[id^=panel-]').count(), 5);
  const planned = rows.filter((r) => !r.failed).length;
  assert.equal(await page.locator('.compare-plots svg polyline').count(), 2 * planned);
  // Each robot in the grid's colour (the comparator drew its own palette).
  const gridColours = await page.locator('svg.grid-view g.robot .marker-goal').evaluateAll((ms) =>
    ms.map((m) => (m.querySelector('[stroke]') ?? m).getAttribute('stroke')?.toLowerCase()));
  const pathColours = await page.locator('.compare-plots svg g[id^=panel-]').first().locator('polyline')
    .evaluateAll((ps) => ps.map((p) => p.getAttribute('stroke').toLowerCase()));
  assert.deepEqual(pathColours, gridColours.slice(0, pathColours.length), `${pathColours} vs ${gridColours}`);
  await page.locator('.compare-plots').scrollIntoViewIfNeeded();
  await screenshot(page, 'rrt-05-comparator');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#compare-download')]);
  assert.equal(download.suggestedFilename(), 'planlab-compare.svg');
  const svg = fs.readFileSync(await download.path(), 'utf8');
  assert.match(svg, /^<svg xmlns="http:\/\/www.w3.org\/2000\/svg"/);
  assert.equal((svg.match(/<g id="panel-/g) ?? []).length, 5);

  // Hybrid with RRT* on every stage is CBS over RRT*: same seed, same plan and figures.
  await page.click('.hybrid-stages summary');
  for (const id of ['hybrid-0-0', 'hybrid-1-0']) await page.selectOption(`#${id}`, 'rrt-star');
  assert.equal(await page.locator('#hybrid-0-1').inputValue(), 'rrt-star', 'the goal stage defaults to RRT*');
  await screenshot(page, 'rrt-06-hybrid-stages');
  await page.click('#compare-rrt');
  await page.click('#compare-rrt-star');
  await page.click('#compare-cbs-rrt');
  await page.click('#compare-run');
  await page.waitForFunction(() => document.querySelectorAll('.compare-table tr.pending').length === 0
    && document.querySelectorAll('.compare-table tbody tr').length === 2, null, { timeout: 60000 });
  const figures = async (planner) => {
    const cells = await page.locator(`.compare-table tr[data-planner="${planner}"] td`).allInnerTexts();
    return [cells[0], ...cells.slice(2)]; // all but the time
  };
  assert.deepEqual(await figures('hybrid'), await figures('cbs-rrt-star'));
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});
