// The Collide tab: every intersecting triangle pair between the selected model and the others,
// live while the user moves a model (gizmo or the numeric fields), highlighted on both sides, and
// the curve where the surfaces cross drawn as lines (the core's intersection segments; "see
// through" draws them through the surfaces); the
// list of colliding model pairs when the scene holds more than two models; the 2012 "levels"
// experiment as a chart; and the 2012 experiments table (levels of detail, N copies).
//
// Which pairs are checked: the **focus** model (the selected one, else the first visible) against
// every other visible model, for the highlight and the count; with more than two models, every
// pair of visible models is also checked (placed boxes first, so far-apart pairs cost nothing)
// for the list. Each scene change asks the worker through `latest('collide')`: while a query
// runs, newer requests replace the waiting one, so a drag never queues work and the main thread
// never waits. The count and the query time stay visible on every tab (mirrored in the footer).
//
// A live step's cost is kept as spans (`performance.now()`, page and worker) for the bench
// (bench/live-collide.bench.mjs): request → reply, the worker's handler, the core's query and
// segments, the page's highlight and line updates.

import type { App } from '../app';
import type { Tool } from './tools';
import { CoreError } from '../worker/client';
import { AfterSteps } from '../commands/history';
import type { CollideMethod, Defaults, LevelsReport, SceneCollision } from '../worker/protocol';
import { Highlights, HIGHLIGHT_FOCUS, HIGHLIGHT_OTHER, side } from '../viewer/highlight';
import { CONTACT_COLOR, ContactLines } from '../viewer/contacts';
import { Chart } from './chart';
import { h } from './dom';
import { download, fileName } from './download';
import { count } from './format';

/** A levels row's pair count: from a timed run, or "—" when every run of the row was skipped. */
const timedPairs = (...runs: ({ skipped: boolean; count: number | null } | undefined)[]): string => {
  const timed = runs.find((r) => r && !r.skipped && r.count !== null);
  return timed?.count != null ? timed.count.toLocaleString('en-US') : '—';
};
const ms = (x: number | null | undefined) => (x === null || x === undefined ? '—' : x < 10 ? x.toFixed(2) : x < 100 ? x.toFixed(1) : x.toFixed(0));
const hex = (c: number) => `#${c.toString(16).padStart(6, '0')}`;

declare global {
  interface Window {
    /** Test hooks of the collide panel: not an API. */
    meshscopeCollide?: {
      highlights: Highlights;
      lines: ContactLines;
      last: () => SceneCollision | null;
      requests: () => number;
      /** Results shown so far. */
      shown: () => number;
      /** No request waiting or running. */
      idle: () => boolean;
      /** One entry per result shown, oldest first (cleared by the caller). */
      spans: LiveSpan[];
    };
  }
}

/** How long a frame may wait for the collision of the change it draws, ms. */
const HOLD_MS = 60;

/** Where one live step's time went, ms. */
export interface LiveSpan {
  /** From the scene change to the reply on the page (the worker's queue, the call, transfers). */
  roundTrip: number;
  /** The worker's handler (core call and conversion). */
  worker: number;
  /** The core's queries and segment construction. */
  query: number;
  segments: number;
  /** Distinct triangles per side and the highlight uploads on the page. */
  highlight: number;
  lines: number;
  pairs: number;
}

export const collideTool: Tool = { id: 'collide', title: 'Collide', setup: setupCollidePanel };

function setupCollidePanel(root: HTMLElement, app: App, defaults: Defaults): void {
  const start = defaults.collide;
  const maxLevels = defaults.limits.maxLevels;
  const lab = defaults.experiments;
  const highlights = new Highlights(app.viewer);
  const contacts = new ContactLines(app.viewer);
  const spans: LiveSpan[] = [];
  let shownCount = 0;

  // ---- status: in the panel and in the footer
  const status = h('p', { class: 'result', 'data-collide': 'status', 'aria-live': 'polite' }, 'no collision check yet');
  const footer = h('span', { id: 'collide-status', 'data-collide': 'footer', title: 'Collision of the selected model with the others (Collide tab)' });
  document.getElementById('status')?.insertBefore(footer, document.querySelector('#status .hint'));

  // ---- controls
  const live = h('input', { type: 'checkbox', checked: true, 'data-control': 'live', 'aria-label': 'Check collisions live' });
  const method = h('select', { 'data-control': 'method', 'aria-label': 'Collision method' },
    h('option', { value: 'bvtt', selected: start.method.kind === 'bvtt' }, `bvtt (SAH trees${start.method.kind === 'bvtt' ? ', default' : ''})`),
    h('option', { value: 'classic', selected: start.method.kind === 'classic' }, 'classic 2012 (level trees)'));
  const levels = h('input', { type: 'number', min: 0, max: maxLevels, step: 1, value: start.classicLevels, 'data-control': 'levels', 'aria-label': 'Levels' });
  const split = h('select', { 'data-control': 'split', 'aria-label': 'Split rule' },
    h('option', { value: 'varying', selected: start.split === 'varying' }, 'varying axis'), h('option', { value: 'fixed', selected: start.split === 'fixed' }, 'fixed axis'));
  const classicRow = h('div', { class: 'row', hidden: start.method.kind !== 'classic' }, h('span', {}, 'Levels'), levels, split);
  const legend = h('p', { class: 'note' },
    h('span', { class: 'swatch', style: `display:inline-block;background:${hex(HIGHLIGHT_FOCUS)}` }), ' selected model  ',
    h('span', { class: 'swatch', style: `display:inline-block;background:${hex(HIGHLIGHT_OTHER)}` }), ' the others  ',
    h('span', { class: 'swatch', style: `display:inline-block;background:${hex(CONTACT_COLOR)}` }), ' where they cross');
  const showLines = h('input', { type: 'checkbox', checked: true, 'data-control': 'contact-lines', 'aria-label': 'Draw the intersection lines' });
  const seeThrough = h('input', { type: 'checkbox', 'data-control': 'see-through', 'aria-label': 'Intersection lines through the surfaces' });
  const modes = h('p', { class: 'note' }, 'Gizmo on the selected model: W move, E rotate, R scale (uniform). Or type the numbers under Placement.');
  // A slow live query (classic at low levels is quadratic) shows its progress and can be
  // cancelled; a fast one reports only its start and end, so the row never flashes.
  const liveStage = h('span', { class: 'note' });
  const liveBar = h('progress', { max: 1, value: 0 });
  const liveCancel = h('button', { 'data-action': 'cancel-collide' }, 'Cancel');
  const liveProgress = h('div', { class: 'row', 'data-collide': 'live-progress', hidden: true }, liveStage, liveBar, liveCancel);
  const list = h('ul', { 'data-collide': 'models', class: 'note' });
  const listHead = h('h3', { hidden: true }, 'Colliding model pairs');

  // ---- levels experiment
  const runLevels = h('button', { 'data-action': 'levels', title: `Query time vs levels 0–${lab.maxLevels} for classic (fixed and varying axis) and bvtt, on the current pair` }, 'Run levels experiment');
  const levelsStage = h('span', { class: 'note' });
  const levelsBar = h('progress', { max: 1, value: 0 });
  const levelsCancel = h('button', { 'data-action': 'cancel-levels' }, 'Cancel');
  const levelsProgress = h('div', { class: 'row', 'data-collide': 'levels-progress', hidden: true }, levelsStage, levelsBar, levelsCancel);
  const levelsNote = h('p', { class: 'note', 'data-collide': 'levels-note' });
  const levelsTable = h('table', { 'data-collide': 'levels-table', hidden: true });
  const chartHost = h('div', { 'data-collide': 'levels-chart' });
  const chart = new Chart(chartHost, {
    xLabel: 'levels',
    yLabel: 'query ms (log)',
    logY: true,
    integerX: true,
    series: [
      { label: 'classic fixed', color: '#e0a040', format: ms },
      { label: 'classic varying', color: '#60b0e0', format: ms },
      { label: 'bvtt', color: '#c070e0', format: ms },
    ],
  });

  // ---- the 2012 experiments table
  const lods = lab.lodRatios.map((r, k) => `LoD ${k} (${r * 100}%)`);
  const runTable = h('button', { 'data-action': 'experiments', title: `Pair counts and query times for ${lods.join(', ')} and N = ${lab.copies.join(', ')} copies of the pair side by side` }, 'Run 2012 experiments');
  const tableStage = h('span', { class: 'note' });
  const tableCancel = h('button', { 'data-action': 'cancel-experiments' }, 'Cancel');
  const tableProgress = h('div', { class: 'row', 'data-collide': 'experiments-progress', hidden: true }, tableStage, tableCancel);
  const tableNote = h('p', { class: 'note', 'data-collide': 'experiments-note' });
  const table = h('table', { 'data-collide': 'experiments-table', hidden: true });

  // The current pair list as a file: model names, then one (triangle of A, triangle of B) row
  // per pair in file-order triangle ids, as the CLI's --pairs gives them.
  const csvButton = h('button', { 'data-action': 'pairs-csv', title: 'Download the colliding triangle pairs as CSV' }, 'Pairs CSV');
  const jsonButton = h('button', { 'data-action': 'pairs-json', title: 'Download the colliding triangle pairs as JSON' }, 'Pairs JSON');
  const pairRows = () => {
    if (!last) return [];
    return last.hits
      .filter((hit) => hit.count > 0)
      .map((hit) => {
        const pairs: [number, number][] = [];
        for (let i = 0; i + 1 < hit.pairs.length; i += 2) pairs.push([hit.pairs[i]!, hit.pairs[i + 1]!]);
        return { a: nameOf(last!.focus), b: nameOf(hit.id), pairs };
      });
  };
  csvButton.addEventListener('click', () => {
    const lines = ['model_a,model_b,triangle_a,triangle_b'];
    const quote = (s: string) => `"${s.replaceAll('"', '""')}"`;
    for (const r of pairRows()) for (const [ta, tb] of r.pairs) lines.push(`${quote(r.a)},${quote(r.b)},${ta},${tb}`);
    download(fileName(fileOf(last?.focus ?? -1), 'pairs', 'csv'), new Blob([lines.join('\n') + '\n'], { type: 'text/csv' }));
  });
  jsonButton.addEventListener('click', () => {
    const body = JSON.stringify({ triangleIds: 'file order after fan triangulation', collisions: pairRows() });
    download(fileName(fileOf(last?.focus ?? -1), 'pairs', 'json'), new Blob([body], { type: 'application/json' }));
  });

  root.append(
    h('h3', {}, 'Collision'),
    status,
    liveProgress,
    h('div', { class: 'row' }, csvButton, jsonButton),
    legend,
    h('label', {}, live, 'Check live (selected model against the others)'),
    h('label', { title: 'The curve where the surfaces cross, computed exactly by the core (touching-only and coplanar pairs have none)' }, showLines, 'Intersection lines'),
    h('label', { title: 'Draw the intersection lines through the surfaces in front of them' }, seeThrough, 'See through'),
    h('label', {}, h('span', {}, 'Method'), method),
    classicRow,
    modes,
    listHead,
    list,
    h('h3', {}, 'Levels experiment (2012)'),
    h('p', { class: 'note' }, 'Query time of the current pair vs tree levels: classic with the fixed and the varying split, bvtt as a flat line. A level whose work would take over ~2 s is skipped.'),
    h('div', { class: 'row' }, runLevels),
    levelsProgress,
    levelsNote,
    chartHost,
    levelsTable,
    h('h3', {}, '2012 experiments'),
    h('p', { class: 'note' }, 'The current pair at LoD 0/1/2 (simplified to 100%, 50%, 10% by QEM) and as N = 1, 5, 10 copies of the pair side by side (copies share the meshes and trees). Nothing is added to the scene.'),
    h('div', { class: 'row' }, runTable),
    tableProgress,
    tableNote,
    table,
  );

  const currentMethod = (): CollideMethod => {
    if (method.value !== 'classic') return { kind: 'bvtt' };
    const l = Math.max(0, Math.min(maxLevels, Math.round(Number.isFinite(levels.valueAsNumber) ? levels.valueAsNumber : start.classicLevels)));
    return { kind: 'classic', levels: l, split: split.value === 'fixed' ? 'fixed' : 'varying' };
  };

  let last: SceneCollision | null = null;
  let requests = 0;
  let requestedAt = 0;
  let inFlight = 0;
  let latestSeq = 0;
  /** The running live query once it has shown its progress: what Cancel aborts. */
  let liveAbort: AbortController | null = null;

  const visibleModels = () => app.scene.models.filter((m) => m.visible);
  const focusId = (): number | null => {
    const sel = app.scene.selected;
    if (sel && sel.visible) return sel.id;
    return visibleModels()[0]?.id ?? null;
  };
  const nameOf = (id: number) => app.scene.get(id)?.name ?? `#${id}`;
  const fileOf = (id: number) => app.scene.get(id)?.fileName ?? `model-${id}.obj`;

  const setStatus = (text: string, pairs: number | null, queryMs: number | null, state: string) => {
    status.textContent = text;
    status.dataset.state = state;
    footer.textContent = `Collide: ${text}`;
    // The footer is one line and cuts a long status short: the whole of it on hover.
    footer.title = `Collide: ${text} (the selected model against the others; the Collide tab has the list)`;
    for (const el of [status, footer]) {
      if (pairs === null) delete el.dataset.pairs;
      else el.dataset.pairs = String(pairs);
      if (queryMs === null) delete el.dataset.ms;
      else el.dataset.ms = String(queryMs);
    }
  };

  const show = (r: SceneCollision & { workerMs?: number }) => {
    last = r;
    const t0 = performance.now();
    const shown = new Set<number>();
    const hits = r.hits.filter((hit) => hit.count > 0);
    for (const hit of hits) {
      highlights.set(hit.id, side(hit.pairs, 1), HIGHLIGHT_OTHER);
      shown.add(hit.id);
    }
    if (hits.length > 0) {
      // The focus side of every hit at once (one list, one upload).
      const all = new Uint32Array(hits.reduce((n, hit) => n + hit.pairs.length, 0));
      let at = 0;
      for (const hit of hits) {
        all.set(hit.pairs, at);
        at += hit.pairs.length;
      }
      highlights.set(r.focus, side(all, 0), HIGHLIGHT_FOCUS);
      shown.add(r.focus);
    }
    highlights.hideOthers(shown);
    const t1 = performance.now();
    contacts.set(hits.map((hit) => hit.segments));
    const t2 = performance.now();
    shownCount++;
    if (spans.length < 10_000) {
      spans.push({ roundTrip: t0 - requestedAt, worker: r.workerMs ?? 0, query: r.ms, segments: r.segmentsMs, highlight: t1 - t0, lines: t2 - t1, pairs: r.total });
    }
    const others = r.hits.filter((x) => x.count > 0).map((x) => nameOf(x.id));
    const what = `${count(r.total)} triangle ${r.total === 1 ? 'pair' : 'pairs'} · query ${ms(r.ms)} ms`;
    const withWhom = others.length > 0 ? ` (${nameOf(r.focus)} × ${others.join(', ')})` : '';
    const build = r.buildMs > 0 ? ` · trees built in ${ms(r.buildMs)} ms` : '';
    setStatus(what + withWhom + build, r.total, r.ms, 'done');
    // The model-pair list.
    list.replaceChildren();
    listHead.hidden = r.models === null;
    if (r.models) {
      if (r.models.length === 0) list.append(h('li', {}, 'no two models collide'));
      for (const p of r.models) {
        list.append(h('li', { 'data-a': p.a, 'data-b': p.b, 'data-pairs': p.count }, `${nameOf(p.a)} × ${nameOf(p.b)}: ${count(p.count)} pairs`));
      }
    }
  };

  const clearAll = (why: string, state = 'idle') => {
    last = null;
    highlights.clearAll();
    contacts.clear();
    list.replaceChildren();
    listHead.hidden = true;
    setStatus(why, null, null, state);
  };

  const request = async () => {
    const seq = ++latestSeq;
    // A slow query (one showing its progress) still running is for a scene or settings that
    // are gone: stopped, so this request does not wait behind it.
    liveAbort?.abort();
    if (!live.checked) {
      clearAll('live check off');
      return;
    }
    const focus = focusId();
    const ids = visibleModels().map((m) => m.id);
    if (focus === null || ids.length < 2) {
      clearAll(ids.length === 1 ? '0 pairs: only one model in view' : 'no models');
      if (ids.length === 1) setStatus('0 pairs: only one model in view', 0, 0, 'done');
      return;
    }
    requests++;
    requestedAt = performance.now();
    inFlight++;
    const abort = new AbortController();
    try {
      const call = app.core.latest('collide', 'collideScene', { focus, ids, method: currentMethod(), list: ids.length > 2 }, {
        signal: abort.signal,
        onProgress: (stage, fraction) => {
          if (seq === latestSeq && stage === 'building trees') status.dataset.state = 'building';
          if (fraction > 0 && fraction < 1) {
            liveAbort = abort;
            liveStage.textContent = `${stage}…`;
            liveBar.value = fraction;
            liveCancel.hidden = !app.core.canCancel;
            liveProgress.hidden = false;
          }
        },
      });
      // The move and its collision in one frame (a query is a few ms; a frame on a software
      // rasteriser is 100 ms or more); a slow query lets the frame go after HOLD_MS.
      app.viewer.hold(call, HOLD_MS);
      const r = await call;
      if (r.dropped) return;
      // A reply for models that are gone since: the next request redraws.
      if (!app.scene.get(r.result.focus)) return;
      show(r.result);
    } catch (err) {
      if (err instanceof CoreError && err.cancelled) {
        if (seq !== latestSeq) return;
        clearAll('collision check cancelled: move a model or change a setting to check again', 'cancelled');
        return;
      }
      if (seq !== latestSeq) return;
      const message = err instanceof Error ? err.message : String(err);
      setStatus(`collision check failed: ${message}`, null, null, 'error');
    } finally {
      inFlight--;
      if (liveAbort === abort) {
        liveAbort = null;
        liveProgress.hidden = true;
      }
    }
  };
  liveCancel.addEventListener('click', () => liveAbort?.abort());

  // One request per scene step, however many events it makes (a drag's moves are no steps).
  const trigger = new AfterSteps(app.history, () => void request());
  const schedule = trigger.pull;

  app.scene.subscribe(() => schedule());
  method.addEventListener('change', () => {
    classicRow.hidden = method.value !== 'classic';
    schedule();
  });
  levels.addEventListener('change', schedule);
  split.addEventListener('change', schedule);
  live.addEventListener('change', schedule);
  showLines.addEventListener('change', () => contacts.setVisible(showLines.checked));
  seeThrough.addEventListener('change', () => contacts.setSeeThrough(seeThrough.checked));

  /** The pair the experiments run on: the focus model and the first model it collides with (or
   * the first other visible model). */
  const currentPair = (): [number, number] | null => {
    const focus = focusId();
    if (focus === null) return null;
    const hit = last && last.focus === focus ? last.hits.find((x) => x.count > 0) : undefined;
    const other = hit?.id ?? visibleModels().find((m) => m.id !== focus)?.id;
    return other === undefined ? null : [focus, other];
  };

  // ---- levels experiment
  let levelsAbort: AbortController | null = null;
  const showLevels = (r: LevelsReport) => {
    const bvtt = r.rows[0];
    const points: { series: number; x: number; y: number }[] = [];
    const rowsBy = new Map(r.rows.filter((x) => x.levels !== null).map((x) => [`${x.split}${x.levels}`, x]));
    const body = [h('tr', {}, h('th', {}, 'levels'), h('th', {}, 'classic fixed ms'), h('th', {}, 'classic varying ms'), h('th', {}, 'bvtt ms'), h('th', {}, 'pairs'))];
    for (let l = 0; l <= 12; l++) {
      const f = rowsBy.get(`fixed${l}`);
      const v = rowsBy.get(`varying${l}`);
      if (!f && !v) continue;
      if (f && !f.skipped && f.ms !== null) points.push({ series: 0, x: l, y: f.ms });
      if (v && !v.skipped && v.ms !== null) points.push({ series: 1, x: l, y: v.ms });
      if (bvtt?.ms !== null && bvtt?.ms !== undefined) points.push({ series: 2, x: l, y: bvtt.ms });
      const cell = (x: typeof f) => h('td', { title: x ? `estimate ${x.estimate.toExponential(2)} exact tests` : '' }, x?.skipped ? 'skipped' : ms(x?.ms));
      body.push(h('tr', { 'data-level': l }, h('td', {}, String(l)), cell(f), cell(v), h('td', {}, ms(bvtt?.ms)), h('td', { 'data-stat': 'pairs' }, timedPairs(f, v))));
    }
    chart.setPoints(points);
    levelsTable.replaceChildren(...body);
    levelsTable.hidden = false;
    const skipped = r.rows.filter((x) => x.skipped).length;
    levelsNote.textContent = `${nameOf(r.a)} × ${nameOf(r.b)}: bvtt ${ms(bvtt?.ms)} ms, ${count(bvtt?.count ?? 0)} pairs; every timed level found the same pairs${skipped ? `; ${skipped} levels skipped (estimate over ${r.limit.toExponential(1)} exact tests)` : ''}.`;
    levelsNote.dataset.state = 'done';
  };
  runLevels.addEventListener('click', async () => {
    const pair = currentPair();
    if (!pair) {
      levelsNote.textContent = 'Needs two visible models.';
      return;
    }
    levelsAbort?.abort();
    const abort = new AbortController();
    levelsAbort = abort;
    levelsProgress.hidden = false;
    levelsCancel.hidden = !app.core.canCancel;
    runLevels.disabled = true;
    levelsNote.textContent = '';
    levelsNote.dataset.state = 'running';
    try {
      const r = await app.core.call('collideLevels', { a: pair[0], b: pair[1] }, {
        signal: abort.signal,
        onProgress: (stage, f) => {
          levelsStage.textContent = stage;
          levelsBar.value = f;
        },
      });
      if (levelsAbort === abort) showLevels(r);
    } catch (err) {
      if (levelsAbort !== abort) return;
      levelsNote.textContent = err instanceof CoreError && err.cancelled ? 'Cancelled.' : `Failed: ${err instanceof Error ? err.message : String(err)}`;
      levelsNote.dataset.state = err instanceof CoreError && err.cancelled ? 'cancelled' : 'error';
    } finally {
      if (levelsAbort === abort) {
        levelsAbort = null;
        levelsProgress.hidden = true;
        runLevels.disabled = false;
      }
    }
  });
  levelsCancel.addEventListener('click', () => levelsAbort?.abort());

  // ---- 2012 experiments: LoD 0/1/2 × N = 1, 5, 10
  let tableAbort: AbortController | null = null;
  runTable.addEventListener('click', () => void runExperiments());
  tableCancel.addEventListener('click', () => tableAbort?.abort());

  const runExperiments = async () => {
    const pair = currentPair();
    if (!pair) {
      tableNote.textContent = 'Needs two visible models.';
      return;
    }
    tableAbort?.abort();
    const abort = new AbortController();
    tableAbort = abort;
    tableProgress.hidden = false;
    tableCancel.hidden = !app.core.canCancel;
    runTable.disabled = true;
    tableNote.dataset.state = 'running';
    tableNote.textContent = '';
    const m = currentMethod();
    const [a, b] = pair;
    try {
      // The core runs the table (levels of detail, N copies side by side); nothing is added.
      const r = await app.core.call('experiments', { a, b, options: { method: m } }, {
        signal: abort.signal,
        onProgress: (stage) => (tableStage.textContent = `${stage}…`),
      });
      const copies = r.rows[0]?.cells.map((c) => c.copies) ?? [];
      const rows: HTMLTableRowElement[] = [h('tr', {}, h('th', {}, ''), ...copies.map((n) => h('th', {}, `${n}N pairs · ms`)))];
      for (const row of r.rows) {
        const label = `LoD ${row.lod} (${Math.round(row.ratio * 100)}%)`;
        const cells = row.cells.map((c) => h('td', { 'data-lod': label, 'data-n': c.copies, 'data-pairs': c.pairs }, `${count(c.pairs)} · ${ms(c.ms)}`));
        rows.push(h('tr', {}, h('td', {}, label), ...cells));
      }
      table.replaceChildren(...rows);
      table.hidden = false;
      const how = m.kind === 'bvtt' ? 'bvtt' : `classic, ${m.levels} levels, ${m.split}`;
      tableNote.textContent = `${nameOf(a)} × ${nameOf(b)}, ${how}: triangle pairs · query ms of all N pairs (copies ${count(Math.round(r.step * 1000) / 1000)} units apart).`;
      tableNote.dataset.state = 'done';
    } catch (err) {
      if (tableAbort !== abort) return;
      const cancelled = err instanceof CoreError && err.cancelled;
      tableNote.textContent = cancelled ? 'Cancelled.' : `Failed: ${err instanceof Error ? err.message : String(err)}`;
      tableNote.dataset.state = cancelled ? 'cancelled' : 'error';
    } finally {
      if (tableAbort === abort) {
        tableAbort = null;
        tableProgress.hidden = true;
        runTable.disabled = false;
      }
    }
  };

  window.meshscopeCollide = { highlights, lines: contacts, last: () => last, requests: () => requests, shown: () => shownCount, idle: () => inFlight === 0 && !trigger.pending, spans };
  schedule();
}
