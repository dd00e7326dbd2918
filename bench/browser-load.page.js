// The in-page half of bench/browser-load.bench.mjs (bench-only: the bench's server adds it to the
// built app's index.html; dist never has it). It picks the generated torus through the app's own
// file input, as a user's pick does, times each step from the marks below and posts them to the
// bench's server, so a run needs no driver attached to the browser: a DevTools protocol client
// (Playwright) is what the bench compares against, not what it measures with.
//
// Query: `bench-n` (triangles of the torus the server generated), `bench-loads` (loads of it
// in this page, default 1), `bench-collide` (after two or more loads, time three collide
// queries between the first two copies).

const params = new URLSearchParams(location.search);
const n = Number(params.get('bench-n'));
const loads = Number(params.get('bench-loads') ?? 1);
const collide = params.has('bench-collide');
const cardSelector = `.card.model[data-triangles="${n}"]`;

/** Marks for one load: the pick (the input's change event), the worker call's start and end,
 * the first and last progress message of each core stage (the worker posts one at every new
 * stage), and the card's appearance. The app's calls are wrapped, not changed. */
function instrument(core, input) {
  const marks = { stages: {}, ends: {} };
  input.addEventListener('change', () => (marks.pick = performance.now()), { capture: true, once: true });
  const call = core.call;
  core.call = (method, args, options = {}) => {
    if (method !== 'load') return call.call(core, method, args, options);
    core.call = call;
    marks.callStart = performance.now();
    const onProgress = options.onProgress;
    const wrapped = {
      ...options,
      onProgress: (stage, fraction) => {
        marks.stages[stage] ??= performance.now();
        marks.ends[stage] = performance.now();
        onProgress?.(stage, fraction);
      },
    };
    return call.call(core, method, args, wrapped).then((r) => {
      marks.callEnd = performance.now();
      return r;
    });
  };
  return marks;
}

/** The steps of one load from its marks, ms. */
function steps(m) {
  const s = m.stages;
  const parsing = s.parsing ?? m.callStart;
  const indexing = s.indexing ?? m.callEnd;
  const measuring = s.measuring ?? indexing;
  // A stage ends with its `fraction 1` message (always posted); the draw buffers follow.
  const measured = m.ends.measuring ?? measuring;
  return {
    read: m.callStart - m.pick,
    in: parsing - m.callStart,
    parse: indexing - parsing,
    mesh: measuring - indexing,
    stats: measured - measuring,
    out: m.callEnd - measured,
    page: m.card - m.callEnd,
    sum: m.card - m.pick,
  };
}

/** The browser's CPU ms per thread name, read by the bench's server. */
const cpu = async () => (await fetch('./bench-cpu')).json();

const frame = () => new Promise((r) => requestAnimationFrame(r));

/** Resolves when `count` cards of the torus are on screen, with the time it saw the last. */
function cards(count) {
  return new Promise((resolve) => {
    const check = (observer) => {
      if (document.querySelectorAll(cardSelector).length < count) return false;
      observer?.disconnect();
      resolve(performance.now());
      return true;
    };
    if (check(null)) return;
    new MutationObserver((_, o) => check(o)).observe(document.body, { childList: true, subtree: true, attributes: true });
  });
}

async function run() {
  while (document.body.dataset.ready !== 'true') await new Promise((r) => setTimeout(r, 20));
  const { app } = window.meshscope;
  const input = document.querySelector('#file-input');
  const bytes = await (await fetch(`./bench-torus.obj?n=${n}`)).arrayBuffer();
  const file = new File([bytes], `torus-${n}.obj`, { type: 'model/obj' });
  const result = { threads: (await app.core.call('memory', {})).threads, loads: [] };
  for (let k = 1; k <= loads; k++) {
    const cpuBefore = await cpu();
    const marks = instrument(app.core, input);
    const shown = cards(k);
    const picked = new DataTransfer();
    picked.items.add(file);
    input.files = picked.files;
    // For Chromium's log (`--enable-logging=stderr`): where V8's trace lines fall in the load.
    console.log(`bench: pick ${k}`);
    input.dispatchEvent(new Event('change', { bubbles: true }));
    marks.card = await shown;
    console.log(`bench: card ${k}`);
    // Two frames: the model is drawn, not only listed (SwiftShader rasterises on the CPU).
    await frame();
    await frame();
    const drawn = performance.now() - marks.pick;
    const cpuAfter = await cpu();
    const used = (name) => (cpuAfter[name] ?? 0) - (cpuBefore[name] ?? 0);
    result.loads.push({ ...steps(marks), drawn, raw: Object.fromEntries(Object.keys(cpuAfter).map((k) => [k, used(k)]).filter(([, v]) => v > 0)), cpuWorker: used('DedicatedWorker'), cpuV8: used('ThreadPoolForeg'), cpuAll: Object.keys(cpuAfter).reduce((sum, k) => sum + used(k), 0) });
  }
  const memory = await app.core.call('memory', {});
  result.bytes = memory.wasmBytes / n;
  if (collide) result.collide = await collideTwice(app);
  return result;
}

/** Three collide queries between the first two copies, the second moved into the first: the
 * first call builds both trees and meets whatever tier the query code is in after the loads. */
async function collideTwice(app) {
  const [a, b] = app.scene.models.slice(0, 2).map((e) => e.id);
  const at = (position) => ({ placement: { position, rotation: [0, 0, 0], scale: 1 } });
  await app.core.call('update', { id: a, patch: at([0, 0, 0]) });
  await app.core.call('update', { id: b, patch: at([0.3, 0.2, 0]) });
  const calls = [];
  for (let i = 0; i < 3; i++) {
    const t = performance.now();
    const { report } = await app.core.call('collide', { a, b, method: { kind: 'bvtt' } });
    calls.push({ call: performance.now() - t, query: report.ms, build: report.buildMs, pairs: report.count });
  }
  return calls;
}

run().then(
  (result) => fetch('./bench-result', { method: 'POST', body: JSON.stringify(result) }),
  (err) => fetch('./bench-result', { method: 'POST', body: JSON.stringify({ error: String(err?.stack ?? err) }) }),
);
