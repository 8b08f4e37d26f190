// Not a test: records a Chrome performance trace while one frames workload runs and prints
// the longest frames with what the main thread did in them (top-level task durations by
// event name). Usage: node tools/trace_frames.mjs grid-corridor|grid-32
import { serveDist, launchBrowser, openPlayground, showMode, fixture, corridorWithPlainCbs } from '../tests/e2e/harness.mjs';

const which = process.argv[2] ?? 'grid-corridor';
const server = await serveDist();
const browser = await launchBrowser();
const page = await openPlayground(browser.context, server.url);
await page.setViewportSize({ width: 1400, height: 900 });
if (which === 'grid-corridor') {
  await corridorWithPlainCbs(page, 9, 4, [[0, 8], [8, 0], [1, 7], [7, 1]]);
} else {
  await page.setInputFiles('#file-input', fixture('benchmark/32x32_obst204/map_32by32_obst204_agents30_ex0.yaml'));
  await page.waitForFunction(() => document.querySelector('svg.grid-view')?.dataset.width === '32');
  await showMode(page, 'grid');
}
const cdp = await page.context().newCDPSession(page);
const events = [];
cdp.on('Tracing.dataCollected', (e) => events.push(...e.value));
const done = new Promise((r) => cdp.once('Tracing.tracingComplete', r));
await cdp.send('Tracing.start', { categories: 'devtools.timeline,disabled-by-default-devtools.timeline.frame,blink.user_timing', transferMode: 'ReportEvents' });
await cdp.send('Profiler.enable');
await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
await cdp.send('Profiler.start');
await page.click('[data-cmd=plan-run]');
await page.waitForTimeout(2500);
const { profile } = await cdp.send('Profiler.stop');
await cdp.send('Tracing.end');
await done;
// Self time by function, from the sampling profile.
const self = {};
const byId = new Map(profile.nodes.map((n) => [n.id, n]));
const dt = {};
profile.samples.forEach((id, k) => { dt[id] = (dt[id] ?? 0) + (profile.timeDeltas[k] ?? 0) / 1000; });
for (const [id, ms] of Object.entries(dt)) {
  const f = byId.get(Number(id)).callFrame;
  const name = `${f.functionName || '(anon)'} ${f.url.split('/').pop()}`;
  self[name] = (self[name] ?? 0) + ms;
}
console.log('self time (ms), top 25:');
for (const [n, ms] of Object.entries(self).sort((a, b) => b[1] - a[1]).slice(0, 25)) console.log(`  ${ms.toFixed(1).padStart(8)}  ${n}`);
// The main thread's long pieces of work: events over 30 ms not inside another one.
const long = events.filter((e) => e.ph === 'X' && e.dur > 30000)
  .filter((e, _, all) => !all.some((o) => o !== e && o.tid === e.tid && o.ts <= e.ts && o.ts + o.dur >= e.ts + e.dur));
console.log(`${long.length} pieces of work over 30 ms`);
for (const t of long.slice(0, 12)) {
  const inside = events.filter((e) => e.ph === 'X' && e.tid === t.tid && e.ts >= t.ts && e.ts + e.dur <= t.ts + t.dur && e !== t);
  const by = {};
  for (const e of inside) by[e.name] = (by[e.name] ?? 0) + e.dur / 1000;
  const top = Object.entries(by).sort((a, b) => b[1] - a[1]).slice(0, 8).map(([n, d]) => `${n} ${d.toFixed(1)}`).join(', ');
  console.log(`${t.name} ${(t.dur / 1000).toFixed(1)} ms: ${top}`);
}
// Self time by function inside the longest piece of work (the profile and the trace share
// a clock).
const longest = long.slice().sort((a, b) => b.dur - a.dur)[0];
if (longest) {
  let t = profile.startTime;
  const within = {};
  profile.samples.forEach((id, k) => {
    t += profile.timeDeltas[k] ?? 0;
    if (t < longest.ts || t > longest.ts + longest.dur) return;
    const f = byId.get(id).callFrame;
    const name = `${f.functionName || '(anon)'}`.slice(0, 140);
    within[name] = (within[name] ?? 0) + (profile.timeDeltas[k + 1] ?? 0) / 1000;
  });
  console.log(`inside the longest (${longest.name} ${(longest.dur / 1000).toFixed(1)} ms), self time:`);
  for (const [n, ms] of Object.entries(within).sort((a, b) => b[1] - a[1]).slice(0, 25)) console.log(`  ${ms.toFixed(1).padStart(8)}  ${n}`);
}
await browser.context.close();
await server.close();
