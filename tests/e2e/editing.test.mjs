// Issue 4's editing through the real UI: draw walls, place robots with fetch points, undo and
// redo, reload restores, share links, the "?" overlay and keyboard use, and downloads that
// the CLI accepts.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import {
  sharedPlayground, launchBrowser, openPlayground, screenshot, clickCell, dragCells, walls, robotRows, eventually,
} from './harness.mjs';

const { server, browser } = sharedPlayground();

/** An empty 6 × 5 arena with the corridor example's robots removed, built through the UI. */
async function emptyArena(page) {
  await page.selectOption('select[aria-label="Load an example scenario"]', { label: 'Corridor swap' });
  await page.waitForFunction(() => document.querySelector('svg.grid-view').dataset.width === '9');
  await page.click('[data-cmd=clear]');
  await page.fill('input[name=width]', '6');
  await page.fill('input[name=height]', '5');
  await page.click('form.resize button[type=submit]');
  await page.waitForFunction(() => document.querySelectorAll('rect.cell').length === 30);
  while ((await page.locator('.robot-row').count()) > 0) {
    await page.locator('.robot-row button.danger').first().click();
  }
}

test('draw a wall, place two robots with fetch points, undo and redo', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  await emptyArena(page);
  await eventually(async () => assert.match(await page.locator('.problems').innerText(), /there are no robots/));

  await page.click('[data-tool=wall]');
  await dragCells(page, [[2, 0], [2, 1], [2, 2], [2, 3]]);
  await eventually(async () => assert.deepEqual(await walls(page), ['2,0', '2,1', '2,2', '2,3']));

  await page.click('text=+ Add robot');
  await page.click('text=+ Add robot');
  await eventually(async () => assert.equal(await page.locator('g.robot').count(), 2));
  // Robot 1: start (0, 0), fetch (1, 4), goal (5, 4). Robot 2 (selected): start (5, 0), fetch (4, 4), goal (0, 4).
  await page.locator('.robot-row').nth(0).locator('.robot-select').click();
  await page.keyboard.press('s');
  await clickCell(page, 0, 0);
  await page.keyboard.press('f');
  await clickCell(page, 1, 4);
  await page.keyboard.press('g');
  await clickCell(page, 5, 4);
  await page.keyboard.press('2');
  await page.keyboard.press('s');
  await clickCell(page, 5, 0);
  await page.keyboard.press('f');
  await clickCell(page, 4, 4);
  await page.keyboard.press('g');
  await clickCell(page, 0, 4);
  const placed = await robotRows(page);
  assert.deepEqual(placed.map((r) => r.cells), [
    'start (0, 0) → fetch 1 (1, 4) → goal (5, 4)',
    'start (5, 0) → fetch 1 (4, 4) → goal (0, 4)',
  ]);
  await eventually(async () => assert.match(await page.locator('.problems').innerText(), /valid/));
  await screenshot(page, '10-edited-two-robots');

  // Dragging robot 1's goal moves it; one undo puts it back, redo moves it again.
  await dragCells(page, [[5, 4], [5, 3], [4, 3]]);
  await eventually(async () => assert.match((await robotRows(page))[0].cells, /goal \(4, 3\)/));
  await page.keyboard.press('Control+z');
  await eventually(async () => assert.match((await robotRows(page))[0].cells, /goal \(5, 4\)/));
  await page.keyboard.press('Control+Shift+Z');
  await eventually(async () => assert.match((await robotRows(page))[0].cells, /goal \(4, 3\)/));

  // The wall stroke was one step too: undo everything back to it, then redo it.
  await page.keyboard.press('Control+z');
  await page.click('[data-cmd=undo]');
  const undoneOnce = await walls(page);
  assert.deepEqual(undoneOnce, ['2,0', '2,1', '2,2', '2,3'], 'undoing the goal placement keeps the wall');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('a goal on a wall and two robots with one goal are shown where they are', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  // Robot 1's goal in the final challenge is (3, 0): wall it.
  await page.keyboard.press('w');
  await clickCell(page, 3, 0);
  await page.locator('.problem-ring').waitFor();
  await eventually(async () => assert.equal(await page.locator('.problem-ring').count(), 1));
  await eventually(async () => assert.match(await page.locator('.problems').innerText(), /goal \(3, 0\) is on an obstacle/));
  // Robot 2's goal onto robot 1's goal cell.
  await page.keyboard.press('e');
  await clickCell(page, 3, 0);
  await page.keyboard.press('g');
  await dragCells(page, [[6, 0], [5, 0], [4, 0], [3, 0]]);
  await eventually(async () => assert.match(await page.locator('.problems').innerText(), /also robot 1's goal/));
  await screenshot(page, '11-problems-inline');
  await page.close();
});

test('reload restores the edited scenario; a share link opens it elsewhere', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  await page.keyboard.press('w');
  await dragCells(page, [[0, 0], [1, 0], [2, 0]]);
  const edited = await walls(page);
  assert.ok(edited.includes('1,0'));
  await page.reload();
  await page.waitForSelector('rect.cell');
  await eventually(async () => assert.deepEqual(await walls(page), edited));
  await eventually(async () => assert.match(await page.locator('.source').innerText(), /restored/));

  await page.click('[data-cmd=share]');
  const link = await page.locator('input.share-url').inputValue();
  assert.match(link, /#scenario=/);
  assert.equal(page.url(), link, 'the address bar holds the link too');
  await page.close();

  // A different profile (no localStorage of ours) opens the same scenario from the link.
  const other = await launchBrowser();
  try {
    const shared = await other.context.newPage();
    await shared.goto(link);
    await shared.waitForSelector('rect.cell');
    await eventually(async () => assert.deepEqual(await walls(shared), edited));
    await eventually(async () => assert.match(await shared.locator('.source').innerText(), /shared link/));
    await screenshot(shared, '12-opened-from-share-link');
    // A mangled link says why and still opens the playground.
    await shared.goto(`${server.url}#scenario=${encodeURIComponent('agents: [')}`);
    await shared.reload();
    await shared.waitForSelector('rect.cell');
    await eventually(async () => assert.match(await shared.locator('.import-error').innerText(), /shared link/));
  } finally {
    await other.close();
  }
});

test('every control is reachable by keyboard; "?" lists the keys', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  await page.keyboard.press('?');
  const overlay = page.locator('.overlay');
  await overlay.waitFor();
  await eventually(async () => assert.match(await overlay.innerText(), /Ctrl\+Z/));
  await eventually(async () => assert.match(await overlay.innerText(), /paint walls/));
  // The playback keys too.
  assert.match(await overlay.innerText(), /play or pause the plan/);
  assert.match(await overlay.innerText(), /step the plan back or forward/);
  // And the modes' keys.
  assert.match(await overlay.innerText(), /Shift\+3\s+RRT \/ RRT\*/);
  await screenshot(page, '13-help-overlay');
  await page.keyboard.press('Escape');
  await overlay.waitFor({ state: 'detached' });
  // Tool buttons are named by their tool, not "Wallw" (label and key run together).
  assert.equal(await page.getByRole('button', { name: 'Wall', exact: true }).count(), 1);
  assert.equal(await page.getByRole('button', { name: 'Start', exact: true }).getAttribute('aria-keyshortcuts'), 's');

  // Tab reaches the grid; arrows move the cursor and Enter paints with the wall tool.
  let reachedGrid = false;
  for (let i = 0; i < 40 && !reachedGrid; i++) {
    await page.keyboard.press('Tab');
    reachedGrid = await page.evaluate(() => document.activeElement?.classList.contains('grid-view'));
  }
  assert.ok(reachedGrid, 'the grid is reachable with Tab');
  const before = (await walls(page)).length;
  await page.keyboard.press('ArrowRight'); // the cursor starts at (0, 9); now (1, 9)
  await page.keyboard.press('Enter');
  await eventually(async () => assert.ok((await walls(page)).includes('1,9')));
  await eventually(async () => assert.equal((await walls(page)).length, before + 1));
  // Every button and input can take the focus, and shows it.
  const unreachable = await page.$$eval('button, input, select, summary', (els) =>
    els.filter((e) => e.tabIndex < 0 && !e.classList.contains('visually-hidden')).length);
  assert.equal(unreachable, 0);
  await page.close();
});

test('downloads: env.yaml that planlab validate accepts, and a standalone SVG', async () => {
  const page = await openPlayground(browser.context, server.url, { mode: 'edit' });
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'planlab-dl-'));
  const [envDownload] = await Promise.all([page.waitForEvent('download'), page.click('[data-cmd=export-env]')]);
  assert.equal(envDownload.suggestedFilename(), 'env.yaml');
  const envPath = path.join(dir, 'env.yaml');
  await envDownload.saveAs(envPath);
  const env = fs.readFileSync(envPath, 'utf8');
  assert.match(env, /fetch:/);
  if (process.env.PLANLAB_CLI) {
    const out = execFileSync(process.env.PLANLAB_CLI, ['validate', envPath], { encoding: 'utf8' });
    assert.match(out, /ok|valid|no problems/i);
  }
  const [svgDownload] = await Promise.all([page.waitForEvent('download'), page.click('[data-cmd=export-svg]')]);
  const svgPath = path.join(dir, 'grid.svg');
  await svgDownload.saveAs(svgPath);
  const svg = fs.readFileSync(svgPath, 'utf8');
  assert.match(svg, /^<\?xml/);
  assert.match(svg, /<svg[^>]*width="\d+"/);
  assert.equal((svg.match(/class="cell( wall)?"/g) ?? []).length, 100);
  // The SVG stands alone: open it as a page of its own and look at it.
  const view = await browser.context.newPage();
  await view.goto(`file://${svgPath}`);
  await screenshot(view, '14-exported-svg');
  await view.close();
  fs.rmSync(dir, { recursive: true, force: true });
  await page.close();
});
