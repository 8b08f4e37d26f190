// Shared set-up for the end-to-end tests: a tiny static server for dist/ on 127.0.0.1 (a
// random free port) and headless Debian Chromium driven by playwright-core, with a fresh
// profile per test file so localStorage starts empty.
import http from 'node:http';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { before, after } from 'node:test';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
export const repoRoot = path.resolve(here, '../..');
export const distDir = path.join(repoRoot, 'dist');
// The lab files and benchmarks the tests import live in the repository (tests/fixtures/).
export const fixturesDir = path.join(repoRoot, 'tests', 'fixtures');
export const screenshotDir = path.join(here, 'screenshots');

const MIME = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.wasm': 'application/wasm',
  '.css': 'text/css; charset=utf-8',
  '.yaml': 'application/x-yaml; charset=utf-8',
  '.svg': 'image/svg+xml',
};

/** Serves dist/; resolves to { url, close }. Files whose path matches `missing` (a RegExp)
 * are answered 404, as a host that lost them would. */
export function serveDist({ missing } = {}) {
  if (!fs.existsSync(path.join(distDir, 'index.html'))) {
    throw new Error(`no ${distDir}/index.html: run tests/e2e/run.sh (it builds dist/ first)`);
  }
  const server = http.createServer((req, res) => {
    const urlPath = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    let file = path.normalize(path.join(distDir, urlPath));
    if (!file.startsWith(distDir)) {
      res.writeHead(403).end();
      return;
    }
    if (missing?.test(urlPath)) {
      res.writeHead(404).end('not found');
      return;
    }
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    fs.readFile(file, (err, body) => {
      if (err) {
        res.writeHead(404).end('not found');
        return;
      }
      res.writeHead(200, { 'content-type': MIME[path.extname(file)] ?? 'application/octet-stream' });
      res.end(body);
    });
  });
  return new Promise((resolve) => {
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      resolve({ url: `http://127.0.0.1:${port}/`, close: () => new Promise((r) => server.close(r)) });
    });
  });
}

/** The static server and the browser that every test of the calling file shares: started
 * before its first test, closed after its last. The two objects are filled in by `before`
 * ({ url, close } and { context, close }). */
export function sharedPlayground() {
  const server = {};
  const browser = {};
  before(async () => {
    Object.assign(server, await serveDist());
    Object.assign(browser, await launchBrowser());
  });
  after(async () => {
    await browser.close?.();
    await server.close?.();
  });
  return { server, browser };
}

/** A scratch folder for the calling file's tests, removed after its last test. */
export function scratchDir(prefix) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), prefix));
  after(() => fs.rmSync(dir, { recursive: true, force: true }));
  return dir;
}

/** Headless Chromium with a fresh profile; resolves to { context, close }. */
export async function launchBrowser() {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'planlab-e2e-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1280, height: 720 },
    args: [
      '--headless',
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
  return {
    context,
    close: async () => {
      await context.close();
      fs.rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** Opens the playground (in `mode`, by the URL, when given) and waits for the first drawn
 * grid. Starts from an empty localStorage unless `keepStorage` is set (the reload tests).
 * Page errors are collected in `page.pageErrors`. */
export async function openPlayground(context, url, { keepStorage = false, mode } = {}) {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.text().startsWith('Failed to load resource')) errors.push(m.text());
  });
  // Failed requests are reported with their address (the console line above has none).
  page.on('response', (r) => {
    if (r.status() >= 400 && !r.url().endsWith('/no-such-page')) errors.push(`${r.status()} ${r.url()}`);
  });
  if (!keepStorage) {
    await page.goto(new URL('no-such-page', url).href);
    await page.evaluate(() => localStorage.clear());
    errors.length = 0; // the 404 of that blank page is not the playground's
  }
  await page.goto(mode ? `${url}?mode=${mode}` : url);
  await page.waitForSelector('svg.grid-view rect.cell', { state: 'attached', timeout: 20000 });
  page.pageErrors = errors;
  return page;
}

export async function screenshot(page, name) {
  fs.mkdirSync(screenshotDir, { recursive: true });
  await page.screenshot({ path: path.join(screenshotDir, `${name}.png`) });
}

export function fixture(relative) {
  return path.join(fixturesDir, relative);
}

/** The centre of grid cell (x, y) in page pixels. */
export async function cellCentre(page, x, y) {
  const cell = page.locator(`rect.cell[data-x="${x}"][data-y="${y}"]`);
  // The mouse works in viewport coordinates: a click elsewhere on the page may have scrolled
  // the grid out of view. While a plan replans live (its updates come from the planners'
  // worker whenever it is done), the cell's element may be redrawn under the scroll: find
  // it again.
  for (let tries = 1; ; tries++) {
    try {
      await cell.scrollIntoViewIfNeeded();
      break;
    } catch (e) {
      if (tries === 5 || !/not attached/.test(e.message)) throw e;
    }
  }
  const box = await cell.boundingBox();
  if (!box) throw new Error(`cell (${x}, ${y}) is not drawn`);
  return { x: box.x + box.width / 2, y: box.y + box.height / 2 };
}

/** Presses on the first cell, drags through the others in order, releases on the last. */
export async function dragCells(page, cells) {
  const [first, ...rest] = cells;
  let p = await cellCentre(page, ...first);
  await page.mouse.move(p.x, p.y);
  await page.mouse.down();
  for (const c of rest) {
    p = await cellCentre(page, ...c);
    await page.mouse.move(p.x, p.y, { steps: 4 });
  }
  await page.mouse.up();
}

export async function clickCell(page, x, y) {
  await dragCells(page, [[x, y]]);
}

/** Walls on the grid as "x,y" strings, sorted. */
export async function walls(page) {
  const cells = await page.locator('rect.cell.wall').evaluateAll((rects) =>
    rects.map((r) => `${r.dataset.x},${r.dataset.y}`),
  );
  return cells.sort();
}

/** What the robot list says about each robot: name and its cells, as shown. */
export async function robotRows(page) {
  return page.locator('.robot-row').evaluateAll((rows) =>
    rows.map((r) => ({ name: r.dataset.robot, cells: r.querySelector('.robot-cells').innerText.replace(/\s+/g, ' ').replace(/×/g, '').trim() })),
  );
}

/** Retries `check` (which throws while not yet true) for up to `ms`: yew renders in its own
 * scheduler task, so the DOM may lag a key press or click by a frame. */
export async function eventually(check, ms = 3000) {
  const until = Date.now() + ms;
  for (;;) {
    try {
      return await check();
    } catch (e) {
      if (Date.now() > until) throw e;
      await new Promise((r) => setTimeout(r, 30));
    }
  }
}

/** Switches the page to `mode` (edit, grid, rrt, ccbs, motion, nmpc, compare) by its tab. */
export async function showMode(page, mode) {
  await page.click(`.mode-tab[data-mode=${mode}]`);
  await page.waitForSelector(`.app[data-mode=${mode}]`);
}

/** Pastes a corridor `width` cells long (row 1, walls above and below) with one passing
 * pocket above column `pocket`, robots going from x to x' along it, and picks Classic CBS
 * (no heuristic, no prioritisation, no bypass, no reasoning), so the constraint tree grows. */
export async function corridorWithPlainCbs(page, width, pocket, moves) {
  const robots = moves.map(([from, to], k) => `- name: ${k + 1}\n  start: [${from}, 1]\n  goal: [${to}, 1]`);
  const walls = [];
  for (let x = 0; x < width; x++) { walls.push(`[${x}, 0]`); if (x !== pocket) walls.push(`[${x}, 2]`); }
  const yaml = `agents:\n${robots.join('\n')}\nmap:\n  dimensions: [${width}, 3]\n  obstacles: [${walls.join(', ')}]\n`;
  await showMode(page, 'edit');
  await page.click('text=Paste YAML');
  await page.fill('.paste textarea', yaml);
  await page.click('[data-cmd=import-paste]');
  await page.waitForFunction((cells) => document.querySelectorAll('rect.cell').length === cells, 3 * width);
  await showMode(page, 'grid');
  await page.click('[data-cmd=cbs-classic]');
}

/** Starts recording, in the page, the gaps between its animation frames and its long tasks
 * (main-thread tasks over 50 ms). The first frame is left out (its gap runs from an arbitrary
 * moment, not from a frame). */
export async function startFrames(page) {
  await page.evaluate(() => {
    window.longTasks = [];
    window.frameObserver?.disconnect();
    window.frameObserver = new PerformanceObserver((list) => window.longTasks.push(...list.getEntries().map((e) => e.duration)));
    window.frameObserver.observe({ type: 'longtask' });
    window.frameGaps = [];
    window.stopFrames = false;
    let last = null;
    const tick = (now) => {
      if (last !== null) window.frameGaps.push(now - last);
      last = now;
      if (!window.stopFrames) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
}

/** Stops the recording of `startFrames`: the gaps (ms) and the long tasks' durations (ms). */
export async function stopFrames(page) {
  return page.evaluate(() => {
    window.stopFrames = true;
    window.frameObserver.disconnect();
    return { gaps: window.frameGaps, longTasks: window.longTasks };
  });
}

/** What the constraint tree's canvas (in `scope`, a CSS selector) drew last, as its
 * `ctGeometry()` reports it (components/ct_tree/canvas.rs `Drawn`): the canvas's size, the
 * scale, every box, edge and fold button in CSS px from the canvas's top-left corner, and
 * where each constraint line's measured text starts and ends. */
export async function ctGeometry(page, scope = '') {
  return JSON.parse(await page.evaluate((s) => document.querySelector(`${s} .ct-tree canvas`).ctGeometry(), scope));
}

/** Clicks where the tree's canvas drew node `id`'s box (or, with `fold`, its fold
 * button); it must be in view. */
export async function clickCtNode(page, id, { scope = '', fold = false } = {}) {
  await page.locator(`${scope} .ct-tree canvas`).scrollIntoViewIfNeeded();
  const geo = await ctGeometry(page, scope);
  const canvas = await page.locator(`${scope} .ct-tree canvas`).boundingBox();
  let at;
  if (fold) {
    const f = geo.folds.find((f) => f.node === Number(id));
    assert.ok(f, `node ${id} has no fold button`);
    at = [f.x, f.y];
  } else {
    const b = geo.boxes.find((b) => b.id === Number(id));
    assert.ok(b, `node ${id} is not drawn`);
    at = [b.x + b.w / 2, b.y + b.h / 2];
  }
  assert.ok(at[0] >= 0 && at[0] <= geo.width && at[1] >= 0 && at[1] <= geo.height, `node ${id} is out of view`);
  await page.mouse.click(canvas.x + at[0], canvas.y + at[1]);
}
