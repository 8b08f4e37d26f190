// Issue 11's layout: one mode at a time, its arena and its detail view both wholly in the
// viewport at 1400×900 and 1920×1080, each mode with something in it (a plain-CBS tree, a
// grown RRT* tree, a continuous CBS plan, a rollout, an NMPC run, the comparator's table);
// the mode keys (Shift+1 …) and the URL (?mode=…) that remembers the mode; presentation mode's
// text sizes. Screenshots of every mode at both sizes land in tests/e2e/screenshots/.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { sharedPlayground, openPlayground, screenshot, showMode, eventually, ctGeometry } from './harness.mjs';

const { server, browser } = sharedPlayground();

/** Each mode: what to do in it so that it shows something, its arena and its detail view. */
const MODES = [
  {
    mode: 'edit', arena: 'svg.grid-view', detail: '.sidebar > .robots',
    fill: async () => {},
  },
  {
    mode: 'grid', arena: 'svg.grid-view', detail: '.ct-panel .ct-tree',
    fill: async (page) => {
      await page.selectOption('select[aria-label="Load an example scenario"]', { label: 'Two rooms, one door' });
      await page.click('[data-cmd=cbs-classic]');
      await page.click('[data-cmd=plan-run]');
      await page.locator('.timeline').waitFor({ timeout: 60000 });
    },
  },
  {
    mode: 'rrt', arena: 'svg.rrt-tree', detail: '.rrt-side',
    fill: async (page) => {
      for (let i = 0; i < 5; i++) await page.click('#rrt-step-100');
      await eventually(async () => assert.match(await page.locator('.rrt-status .samples').innerText(), /500/), 20000);
    },
  },
  {
    mode: 'ccbs', arena: 'svg.grid-view', detail: '.continuous-cbs-panel .ccbs-tree',
    fill: async (page) => {
      await page.selectOption('select[aria-label="Load an example scenario"]', { label: 'Final challenge (lab)' });
      await page.click('#ccbs-run');
      await page.waitForFunction(() => /conflict-free plan|gave up|no plan/i.test(document.querySelector('.ccbs-status')?.innerText ?? ''), null, { timeout: 120000 });
    },
  },
  {
    mode: 'motion', arena: 'svg.motion-arena', detail: '.score-table',
    fill: async (page) => {
      await page.click('[data-cmd=use-playground-plan]');
      await page.waitForFunction(() => document.querySelectorAll('.score-table tbody tr').length === 3 &&
        !document.querySelector('.motion-panel .progress'), null, { timeout: 60000 });
    },
  },
  {
    mode: 'nmpc', arena: 'svg.nmpc-arena', detail: '.nmpc-panel .nmpc-robots',
    fill: async (page) => {
      await page.click('[data-cmd=nmpc-run]');
      await page.waitForFunction(() => document.querySelector('.nmpc-status')?.dataset.status === 'running', null, { timeout: 20000 });
      await page.click('[data-cmd=nmpc-pause]');
    },
  },
  {
    mode: 'compare', arena: '.compare-plots svg', detail: '.compare-table',
    fill: async (page) => {
      await page.click('#compare-run');
      await page.waitForFunction(() => document.querySelectorAll('.compare-table tr.pending').length === 0
        && document.querySelectorAll('.compare-table tbody tr').length > 0, null, { timeout: 120000 });
    },
  },
];

/** Throws unless `selector`'s box lies wholly inside the viewport. */
async function assertInView(page, selector, what) {
  const box = await page.locator(selector).first().boundingBox();
  assert.ok(box, `${what}: ${selector} is not shown`);
  const { width, height } = page.viewportSize();
  const fits = box.x >= -0.5 && box.y >= -0.5 && box.x + box.width <= width + 0.5 && box.y + box.height <= height + 0.5;
  assert.ok(fits, `${what}: ${selector} at (${box.x.toFixed(0)}, ${box.y.toFixed(0)}) ${box.width.toFixed(0)}×${box.height.toFixed(0)} is not wholly inside ${width}×${height}`);
}

for (const [width, height] of [[1400, 900], [1920, 1080]]) {
  test(`every mode's arena and detail are in view at ${width}×${height}`, async () => {
    const page = await openPlayground(browser.context, server.url);
    await page.setViewportSize({ width, height });
    for (const { mode, arena, detail, fill } of MODES) {
      await showMode(page, mode);
      await fill(page);
      await page.evaluate(() => window.scrollTo(0, 0));
      await screenshot(page, `mode-${width}-${mode}`);
      await assertInView(page, arena, `${mode} at ${width}×${height}`);
      await assertInView(page, detail, `${mode} at ${width}×${height}`);
      assert.equal(new URL(page.url()).searchParams.get('mode'), mode, 'the URL names the mode');
    }
    assert.deepEqual(page.pageErrors, []);
    await page.close();
  });
}

test('Shift+digit switches modes, the URL brings the mode back, p presents', async () => {
  const page = await openPlayground(browser.context, server.url);
  assert.equal(await page.locator('.app').getAttribute('data-mode'), 'grid', 'the page opens on the grid planners');
  await page.locator('body').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('Shift+Digit3');
  await page.waitForSelector('.app[data-mode=rrt]');
  assert.ok(await page.locator('svg.rrt-tree').isVisible());
  assert.ok(!(await page.locator('svg.grid-view').isVisible()), 'one mode at a time');
  await page.keyboard.press('Shift+Digit7');
  await page.waitForSelector('.app[data-mode=compare]');
  await page.keyboard.press('p');
  await page.waitForSelector('.app.presenting');
  assert.equal(new URL(page.url()).search, '?mode=compare&present');
  await page.reload();
  await page.waitForSelector('.app[data-mode=compare].presenting');
  await page.keyboard.press('p');
  await page.waitForSelector('.app:not(.presenting)');
  // The tabs are buttons: a keyboard user reaches them with Tab and presses them.
  await page.locator('.mode-tab[data-mode=edit]').focus();
  await page.keyboard.press('Enter');
  await page.waitForSelector('.app[data-mode=edit]');
  assert.equal(await page.locator('.mode-tab[aria-selected=true]').getAttribute('data-mode'), 'edit');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

test('presentation mode: text of at least 18 px at 1920×1080, editing hidden, keys working', async () => {
  const page = await openPlayground(browser.context, server.url);
  await page.setViewportSize({ width: 1920, height: 1080 });
  await page.locator('.present-toggle').click();
  await page.waitForSelector('.app.presenting');
  assert.ok(!(await page.locator('.toolbar').isVisible()), 'the editing toolbar is hidden');
  // A constraint tree to read: plain CBS on the teaching example (the examples menu is editing
  // chrome, so the scenario is loaded before presenting).
  await page.locator('.present-toggle').click();
  await page.selectOption('select[aria-label="Load an example scenario"]', { label: 'Two rooms, one door' });
  await page.click('[data-cmd=cbs-classic]');
  await page.keyboard.press('p');
  await page.waitForSelector('.app.presenting');
  await page.click('[data-cmd=plan-run]');
  await page.locator('.timeline').waitFor({ timeout: 60000 });
  for (const mode of ['grid', 'rrt', 'ccbs', 'motion', 'nmpc', 'compare']) {
    await showMode(page, mode);
    // Every visible piece of text in the page (HTML and the arena's SVG labels).
    const small = await page.evaluate(() => {
      const found = [];
      const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
      for (let n = walker.nextNode(); n; n = walker.nextNode()) {
        if (!n.textContent.trim()) continue;
        const el = n.parentElement;
        const rect = el.getBoundingClientRect();
        if (rect.width === 0 || rect.height === 0 || getComputedStyle(el).visibility === 'hidden') continue;
        if (el.closest('svg')) {
          // SVG text scales with its drawing: its drawn height is what the audience sees.
          if (rect.height < 18) found.push(`"${n.textContent.trim().slice(0, 20)}" ${rect.height.toFixed(1)} px high in svg.${el.closest('svg').className.baseVal}`);
          continue;
        }
        const size = parseFloat(getComputedStyle(el).fontSize);
        if (size < 18) found.push(`"${n.textContent.trim().slice(0, 30)}" at ${size} px (${el.tagName.toLowerCase()}.${el.className})`);
      }
      return found;
    });
    assert.deepEqual(small, [], `${mode}: text under 18 px`);
    if (mode === 'grid') {
      // The constraint tree's canvas writes its boxes at the sizes it reports.
      const tree = await ctGeometry(page);
      assert.ok(tree.boxes.some((b) => b.text), 'the tree\'s boxes are written');
      assert.ok(tree.label_px >= 18 && tree.head_px >= 18, `tree text at ${tree.label_px} and ${tree.head_px} px`);
    }
    await screenshot(page, `present-1920-${mode}`);
  }
  await page.keyboard.press('Shift+Digit2');
  await page.waitForSelector('.app[data-mode=grid].presenting');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});

/** Presses Tab until `predicate` (run in the page on the focused element) holds. */
async function tabTo(page, predicate, what) {
  for (let i = 0; i < 80; i++) {
    await page.keyboard.press('Tab');
    if (await page.evaluate(predicate)) return;
  }
  throw new Error(`Tab never reached ${what}`);
}

test('keyboard only: edit a wall, plan, step the constraint tree, inspect a node, play back', async () => {
  const page = await openPlayground(browser.context, server.url);
  // Edit: Shift+1, Tab to the arena, paint a wall with the cursor.
  await page.keyboard.press('Shift+Digit1');
  await page.waitForSelector('.app[data-mode=edit]');
  await tabTo(page, () => document.activeElement?.classList.contains('grid-view'), 'the arena');
  await page.keyboard.press('w');
  // The cursor starts at the top-left cell (0, 9); the bottom-right corner (9, 0) is out of
  // every robot's way.
  for (let i = 0; i < 9; i++) await page.keyboard.press('ArrowRight');
  for (let i = 0; i < 9; i++) await page.keyboard.press('ArrowDown');
  await page.keyboard.press('Enter');
  await page.waitForSelector('rect.cell.wall[data-x="9"][data-y="0"]');
  // Plan: Shift+2, Tab to Step, three steps of CBS.
  await page.keyboard.press('Shift+Digit2');
  await page.waitForSelector('.app[data-mode=grid]');
  await page.locator('.mode-tab[data-mode=grid]').focus();
  await tabTo(page, () => document.activeElement?.dataset.cmd === 'cbs-classic', 'Classic CBS');
  await page.keyboard.press('Enter');
  await tabTo(page, () => document.activeElement?.dataset.cmd === 'plan-step', 'Step');
  for (let i = 0; i < 3; i++) await page.keyboard.press('Enter');
  await page.waitForFunction(() => JSON.parse(document.querySelector('.ct-tree canvas')?.ctGeometry() ?? '{"boxes": []}').boxes.length >= 3);
  assert.match(await page.locator('.ct-narration').innerText(), /^Last step: Node \d/);
  // Inspect a node of the tree: Tab to the tree, Home (the root), ArrowDown (its first
  // child), Enter.
  await tabTo(page, () => document.activeElement?.matches('.ct-tree canvas'), 'the constraint tree');
  await page.keyboard.press('Home');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => /Node 1\b/.test(document.querySelector('.node-details')?.innerText ?? ''));
  // Run to the end (Shift+Tab back to Run) unless the steps already found the plan, then
  // play back with the arrow keys.
  if ((await page.locator('[data-outcome=solved]').count()) === 0) {
    let onRun = false;
    for (let i = 0; i < 80 && !onRun; i++) {
      await page.keyboard.press('Shift+Tab');
      onRun = await page.evaluate(() => document.activeElement?.dataset.cmd === 'plan-run');
    }
    assert.ok(onRun, 'Shift+Tab reaches Run');
    await page.keyboard.press('Enter');
  }
  await page.locator('[data-outcome=solved]').waitFor({ timeout: 30000 });
  await page.locator('.timeline').waitFor();
  // While the tree has focus its arrow keys move its cursor: Shift+Tab leaves it first.
  if (await page.evaluate(() => document.activeElement?.matches('.ct-tree canvas'))) await page.keyboard.press('Shift+Tab');
  for (let i = 0; i < 3; i++) await page.keyboard.press('ArrowRight');
  await page.waitForFunction(() => /^t = 3\.0 /.test(document.querySelector('.timeline .time').innerText));
  await screenshot(page, 'keyboard-only-run');
  assert.equal(await page.locator('.tool.active').getAttribute('data-tool'), 'wall', 'no stray key press changed the tool');
  assert.deepEqual(page.pageErrors, []);
  await page.close();
});
