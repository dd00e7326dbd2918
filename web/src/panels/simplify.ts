// The Simplify panel, for the selected model: method (qem / classic), a target (% of the
// original's triangles, a triangle count, or a max error for qem), lock border; Apply, and "One
// pass" for classic. Each result is a new model (a level) made by one command: shown in place of
// its source, one undo step. The stage table lists the levels of the selected model's original
// as they are made (pass, triangles, % of original, error to the original, folds), the chart
// plots error against triangles, and Download OBJ saves the selected level. Work runs in the
// worker, with progress and Cancel; the result line belongs to the model it is about.
//
// What shows is scene state and changes only through commands: choosing a level in the table
// and Reset (back to the original) are undo steps. "Show original" is not: it flips what is
// drawn while the level stays selected, a view of the original that the cards, the history and
// the collision check do not see, and it ends as soon as anything else is selected or shown.

import type { App } from '../app';
import type { Tool } from './tools';
import { LevelCommand, showAlone } from '../commands/level';
import { CoreError } from '../worker/client';
import type { Defaults, SimplifyOptions, SimplifyReport } from '../worker/protocol';
import { given } from '../state/defaults';
import type { ModelEntry } from '../state/scene';
import { Chart } from './chart';
import { h } from './dom';
import { download } from './download';
import { count, num } from './format';

/** One row of the stage table: a stage of a level (classic passes made in one Apply are several
 * rows of one level; only the last stands for the level in the scene). The level's numbers are
 * the core's (`ModelInfo.level`); the error and folds come from the report that made it. */
interface Row {
  level: number;
  /** The level's last stage: the row that selects the level. */
  last: boolean;
  method: 'qem' | 'classic';
  /** Pass number counted from the original (classic), null for qem. */
  pass: number | null;
  triangles: number;
  percent: number;
  max: number | null;
  mean: number | null;
  folds: number | null;
  /** Self-intersecting pairs the level has beyond its original's, and its triangles turned
   * over against the original's surface (the last stage only). */
  newSelf: number | null;
  flipped: number | null;
}

type TargetKind = 'percent' | 'triangles' | 'error';

const pct = (x: number) => `${num(x * 100)}%`;

export const simplifyTool: Tool = { id: 'simplify', title: 'Simplify', setup: setupSimplifyPanel };

function setupSimplifyPanel(root: HTMLElement, app: App, defaults: Defaults): void {
  const start = defaults.simplify;
  const startRatio = 100 * given(start.target?.ratio, 'simplify.target.ratio');
  const startMethod = given(start.method, 'simplify.method');
  const field = (label: string, el: HTMLElement) => h('label', {}, h('span', { class: 'field-label' }, label), el);
  const method = h(
    'select',
    { 'data-field': 'method', 'aria-label': 'Method' },
    h('option', { value: 'qem', selected: startMethod === 'qem' }, 'qem (quadrics, guarded)'),
    h('option', { value: 'classic', selected: startMethod === 'classic' }, 'classic (2012 passes)'),
  );
  const startQuality = given(start.quality, 'simplify.quality');
  const quality = h(
    'select',
    { 'data-field': 'quality', 'aria-label': 'Quality', title: 'The qem engine: best (guarded heap, lowest error) or fast (meshoptimizer-style passes); a max-error target runs best' },
    h('option', { value: 'best', selected: startQuality === 'best' }, 'best'),
    h('option', { value: 'fast', selected: startQuality === 'fast' }, 'fast'),
  );
  const kind = h(
    'select',
    { 'data-field': 'target-kind', 'aria-label': 'Target' },
    h('option', { value: 'percent' }, '% of triangles'),
    h('option', { value: 'triangles' }, 'triangle count'),
    h('option', { value: 'error' }, 'max error (qem)'),
  );
  const ratio = h('input', { type: 'range', min: 0.5, max: 100, step: 0.5, value: startRatio, 'data-field': 'ratio', 'aria-label': 'Target: % of the original triangles' });
  const ratioOut = h('output', { 'data-field': 'ratio-value' }, `${startRatio}%`);
  const tris = h('input', { type: 'number', min: 0, step: 1, 'data-field': 'triangles', 'aria-label': 'Target triangle count' });
  const maxErr = h('input', { type: 'number', min: 0, step: 'any', value: 0.5, 'data-field': 'max-error', 'aria-label': 'Target max error (% of the bbox diagonal)' });
  const lock = h('input', { type: 'checkbox', checked: given(start.lockBorder, 'simplify.lockBorder'), 'data-field': 'lock-border', 'aria-label': 'Lock border' });
  const rowRatio = h('div', { class: 'row' }, ratio, ratioOut);
  const rowTris = field('Triangles', tris);
  const rowErr = field('Max error (% of diagonal)', maxErr);

  const apply = h('button', { 'data-action': 'apply', title: 'Simplify the original to the target (a new level)' }, 'Apply');
  const onePass = h('button', { 'data-action': 'one-pass', title: 'One 2012 pass on the selected level (a new level)' }, 'One pass');
  const cancel = h('button', { 'data-action': 'cancel', class: 'cancel', hidden: true }, 'Cancel');
  const stage = h('span', { class: 'stage' });
  const bar = h('progress', { max: 1, value: 0 });
  const progress = h('p', { 'data-simplify': 'progress', hidden: true }, stage, ' ', bar);
  const status = h('p', { class: 'result', 'data-simplify': 'status', 'aria-live': 'polite' });
  const subject = h('p', { class: 'result', 'data-simplify': 'subject' });

  const tbody = h('tbody');
  const table = h(
    'table',
    { 'data-simplify': 'stages' },
    h('thead', {}, h('tr', {}, h('th', {}, 'Pass'), h('th', {}, 'Triangles'), h('th', {}, '% of orig.'), h('th', { title: 'Two-sided surface distance to the original: max / mean, % of its bbox diagonal' }, 'Error % max / mean'), h('th', { title: 'Triangles turned over by the pass (classic)' }, 'Folds'), h('th', { title: 'Self-intersecting triangle pairs the level has beyond the original, and its triangles turned over against the original\'s surface (checked after every simplify)' }, 'New self-int. / flipped'))),
    tbody,
  );
  const compare = h('button', { 'data-action': 'compare', 'aria-pressed': 'false', title: 'Flip between this level and the original' }, 'Show original');
  const reset = h('button', { 'data-action': 'reset', title: 'Back to the original (the levels stay in the list)' }, 'Reset');
  const save = h('button', { 'data-action': 'download', title: 'Download the selected level as OBJ' }, 'Download OBJ');

  const body = h(
    'div',
    { 'data-simplify': 'body' },
    subject,
    field('Method', method),
    field('Quality (qem)', quality),
    field('Target', kind),
    rowRatio,
    rowTris,
    rowErr,
    h('label', { title: 'Boundary and part-border vertices neither move nor go (qem)' }, lock, 'Lock border'),
    h('div', { class: 'row' }, apply, onePass, cancel),
    progress,
    status,
    h('h3', {}, 'Levels'),
    table,
  );
  const empty = h('p', { class: 'result' }, 'Select a model to simplify it.');
  root.append(h('h3', {}, 'Simplify'), empty, body);
  const chart = new Chart(body, {
    xLabel: 'triangles',
    yLabel: 'max error, % diag.',
    formatX: (x) => (x >= 1000 ? `${num(x / 1000)}k` : String(Math.round(x))),
    series: [
      { label: 'qem', color: '#7fb0d8', format: (y) => num(y) },
      { label: 'classic', color: '#d58b8b', format: (y) => num(y) },
      { label: 'qem run (estimate)', color: '#a3c586', format: (y) => num(y) },
    ],
  });
  chart.element.dataset.chart = 'simplify';
  body.append(h('div', { class: 'row' }, compare, reset, save));

  /** What made each level (its error, stages, folds): results, not scene state. */
  const reports = new Map<number, SimplifyReport>();
  /** Self-intersecting pairs per entry (a mesh never changes under its id), and each level's
   * triangles turned over against its original. */
  const selfPairs = new Map<number, number>();
  const flips = new Map<number, number>();
  let busy: AbortController | null = null;
  /** "Show original" on a level: a view-only flip (the scene still shows the level). */
  let comparing: { level: number; original: number } | null = null;
  /** The last outcome, about one model: shown while that model is selected. */
  let outcome: { id: number; text: string; state?: string; triangles?: number } | null = null;

  /** The model a level's chain started from: the nearest entry up its lineage that is not a
   * level (the loaded model, or a copy of it), by the core's `origin` — still named when it
   * has left the scene. Levels, and copies of levels, group by it. */
  const baseOf = (id: number): number => {
    let m = app.scene.get(id);
    for (let hops = 0; m?.level && m.origin.kind !== 'loaded' && hops < 1000; hops++) {
      const next = app.scene.get(m.origin.source);
      if (!next) return m.origin.source;
      m = next;
    }
    return m?.id ?? id;
  };
  const lineage = (id: number) => {
    const base = baseOf(id);
    return app.scene.models.filter((m) => baseOf(m.id) === base).map((m) => m.id);
  };
  /** The report behind a level, or behind the level a copy was made of. */
  const reportOf = (m: ModelEntry): SimplifyReport | undefined => {
    let cur: ModelEntry | undefined = m;
    for (let hops = 0; cur && hops < 1000; hops++) {
      const r = reports.get(cur.id);
      if (r) return r;
      if (cur.origin.kind !== 'copyOf') return undefined;
      const source: number = cur.origin.source;
      cur = app.scene.get(source) ?? undefined;
      if (!cur) return reports.get(source);
    }
    return undefined;
  };
  const rowsOf = (m: ModelEntry): Row[] => {
    const lvl = m.level;
    if (!lvl) return [];
    const r = reportOf(m);
    const total = lvl.originalTriangles || 1;
    if (r && r.method === 'classic' && r.stages.length > 0) {
      const first = lvl.passes - r.stages.length;
      return r.stages.map((st, k) => ({ level: m.id, last: k === r.stages.length - 1, method: 'classic', pass: first + st.pass, triangles: st.triangles, percent: st.triangles / total, max: st.error.max, mean: st.error.mean, folds: st.folds, newSelf: k === r.stages.length - 1 ? newSelf(r) : null, flipped: k === r.stages.length - 1 ? (flips.get(r.id) ?? null) : null }));
    }
    return [{ level: m.id, last: true, method: lvl.method, pass: lvl.method === 'classic' ? lvl.passes : null, triangles: lvl.triangles, percent: lvl.percentOfOriginal / 100, max: r?.error.max ?? null, mean: r?.error.mean ?? null, folds: null, newSelf: r ? newSelf(r) : null, flipped: r ? (flips.get(r.id) ?? null) : null }];
  };
  const selected = () => app.scene.selected;
  const newSelf = (r: SimplifyReport): number | null => {
    const level = selfPairs.get(r.id);
    const original = selfPairs.get(r.original);
    return level === undefined || original === undefined ? null : level - original;
  };
  /** Every new level is checked for self-intersections, and its original once. */
  const checkLevel = async (r: SimplifyReport) => {
    for (const id of [r.original, r.id]) {
      if (selfPairs.has(id)) continue;
      const c = await app.core.call('selfIntersections', { id });
      selfPairs.set(id, c.report.count);
    }
    if (!flips.has(r.id)) flips.set(r.id, (await app.core.call('flippedFaces', { a: r.id, b: r.original })).count);
    render();
  };

  const tell = (id: number, text: string, state?: string, triangles?: number) => {
    outcome = { id, text, ...(state ? { state } : {}), ...(triangles !== undefined ? { triangles } : {}) };
    render();
  };

  const stopComparing = () => {
    if (!comparing) return;
    comparing = null;
    app.views.setOverride(null);
  };

  const syncTarget = () => {
    const k = kind.value as TargetKind;
    // `.tool-panel label` sets display, which beats the hidden attribute: set it directly.
    rowRatio.style.display = k === 'percent' ? '' : 'none';
    rowTris.style.display = k === 'triangles' ? '' : 'none';
    rowErr.style.display = k === 'error' ? '' : 'none';
    ratioOut.textContent = `${ratio.value}%`;
    const classic = method.value === 'classic';
    onePass.hidden = !classic;
    lock.disabled = classic;
  };

  const render = () => {
    const m = selected();
    empty.hidden = !!m;
    body.hidden = !m;
    const mine = m && outcome?.id === m.id ? outcome : null;
    status.textContent = mine?.text ?? '';
    if (mine?.state) status.dataset.state = mine.state;
    else delete status.dataset.state;
    if (mine?.triangles !== undefined) status.dataset.triangles = String(mine.triangles);
    else delete status.dataset.triangles;
    if (!m) return;
    const orig = baseOf(m.id);
    const o = app.scene.get(orig);
    const lvl = m.level;
    subject.textContent = lvl
      ? `${m.name}: ${count(m.stats.triangles)} triangles, a level of ${o?.name ?? 'a removed model'} (${count(lvl.originalTriangles)})`
      : `${m.name}: ${count(m.stats.triangles)} triangles (original)`;
    subject.dataset.triangles = String(m.stats.triangles);
    if (!tris.value || document.activeElement !== tris) tris.placeholder = String(Math.round((m.stats.triangles * startRatio) / 100));

    const live = app.scene.models.filter((x) => x.level && baseOf(x.id) === orig).flatMap(rowsOf);
    tbody.replaceChildren(
      ...live.map((r) => {
        const tr = h(
          'tr',
          { 'data-level-id': r.level, 'data-triangles': r.triangles, 'data-method': r.method, class: r.last && r.level === m.id ? 'selected' : '', title: r.last ? 'Select this level' : 'An intermediate pass of the level below' },
          h('td', {}, r.pass === null ? 'qem' : String(r.pass)),
          h('td', {}, count(r.triangles)),
          h('td', {}, `${(r.percent * 100).toFixed(1)}%`),
          h('td', { style: 'white-space: nowrap' }, r.max === null || r.mean === null ? '–' : `${num(r.max * 100)} / ${num(r.mean * 100)}`),
          h('td', {}, r.folds === null ? '–' : count(r.folds)),
          h(
            'td',
            { 'data-stat': 'new-self', ...(r.newSelf === null ? {} : { 'data-value': r.newSelf }), ...(r.flipped === null ? {} : { 'data-flipped': r.flipped }) },
            r.newSelf === null ? '–' : `${count(r.newSelf)} / ${r.flipped === null ? '…' : count(r.flipped)}`,
          ),
        );
        if (r.last) {
          tr.style.cursor = 'pointer';
          tr.addEventListener('click', () => select(r.level));
        }
        if (r.last && r.level === m.id) tr.style.fontWeight = '600';
        return tr;
      }),
    );
    // One qem run's collapse sequence is the whole error-vs-triangles curve (QEM's own
    // estimate): the selected level's, or the newest qem level's of this model.
    const qemLevels = app.scene.models.filter((x) => x.level?.method === 'qem' && baseOf(x.id) === orig);
    const run = reportOf(lvl?.method === 'qem' ? m : (qemLevels.at(-1) ?? m));
    const curve = run?.method === 'qem' ? run.curve : [];
    chart.setPoints([
      ...live.flatMap((r) => (r.max === null ? [] : [{ series: r.method === 'qem' ? 0 : 1, x: r.triangles, y: r.max * 100 }])),
      ...curve.map((p) => ({ series: 2, x: p.triangles, y: p.error * 100 })),
    ]);

    const isLevel = !!lvl;
    compare.disabled = !isLevel || !o || !!busy;
    const flipped = comparing !== null && comparing.level === m.id;
    compare.textContent = flipped ? 'Show level' : 'Show original';
    compare.setAttribute('aria-pressed', String(flipped));
    reset.disabled = !isLevel || !o || !!busy;
    apply.disabled = !!busy;
    onePass.disabled = !!busy;
    save.disabled = !!busy;
    cancel.hidden = !busy || !app.core.canCancel;
  };

  /** A row of the table: that level alone of its lineage on screen, selected (one step). */
  const select = (id: number) => {
    if (!app.scene.get(id)) return;
    stopComparing();
    void app.run(() => showAlone(app.editor, `show ${app.scene.get(id)?.name ?? 'level'}`, id, lineage(id))).then((c) => c ?? app.scene.select(id));
  };

  const options = (forPass: boolean): SimplifyOptions | string => {
    const m = method.value as 'qem' | 'classic';
    if (forPass) return { method: 'classic', passes: 1, target: {} };
    const o: SimplifyOptions = { method: m, lockBorder: lock.checked, target: {} };
    if (m === 'qem') o.quality = quality.value as 'fast' | 'best';
    switch (kind.value as TargetKind) {
      case 'percent': {
        const r = Number(ratio.value) / 100;
        if (!(r >= 0 && r <= 1)) return 'the % must be between 0 and 100';
        o.target = { ratio: r };
        break;
      }
      case 'triangles': {
        const n = tris.value === '' ? Number(tris.placeholder) : tris.valueAsNumber;
        if (!Number.isInteger(n) || n < 0) return 'the triangle count must be a whole number ≥ 0';
        o.target = { triangles: n };
        break;
      }
      case 'error': {
        if (m === 'classic') return 'classic stops by count: use % or a triangle count';
        const e = maxErr.valueAsNumber;
        if (!Number.isFinite(e) || e < 0) return 'the max error must be a number ≥ 0';
        o.target = { maxError: e / 100 };
        break;
      }
    }
    return o;
  };

  const run = async (forPass: boolean) => {
    const m = selected();
    if (!m || busy) return;
    const orig = baseOf(m.id);
    // Apply starts from the original (its targets are fractions of it); One pass goes on from
    // the selected level, so pressing it again and again fills the table pass by pass.
    const sourceId = forPass || !app.scene.get(orig) ? m.id : orig;
    const opts = options(forPass);
    if (typeof opts === 'string') {
      tell(m.id, opts, 'error');
      return;
    }
    const abort = new AbortController();
    busy = abort;
    progress.hidden = false;
    bar.value = 0;
    stage.textContent = 'starting';
    outcome = null;
    stopComparing();
    render();
    const label = `${forPass ? 'classic pass on' : 'simplify'} ${app.scene.get(sourceId)?.name ?? ''}`.trim();
    const call = {
      signal: abort.signal,
      onProgress: (st: string, f: number) => {
        stage.textContent = st;
        bar.value = f;
      },
    };
    try {
      const c = await app.history.run(() => new LevelCommand(app.editor, label, sourceId, opts, call, lineage));
      const report = c?.report;
      if (!report) return;
      reports.set(report.id, report);
      void checkLevel(report).catch((err: unknown) => app.fail(`check of ${report.id}`, err));
      const total = report.originalTriangles || 1;
      tell(
        report.id,
        `${count(report.trianglesOut)} triangles (${((100 * report.trianglesOut) / total).toFixed(1)}% of ${count(report.originalTriangles)}), ` +
          `error max ${pct(report.error.max)} / mean ${pct(report.error.mean)} of the diagonal, ${num(report.ms)} ms` +
          // The bound is held by the core's own measure, unless the level came from another level.
          (report.maxErrorBound == null
            ? ''
            : report.boundIsEstimate
              ? ` — bound ${pct(report.maxErrorBound)} held against the source level only (an estimate here)`
              : ` — within the bound ${pct(report.maxErrorBound)} (measured)`) +
          (report.pruned.parts > 0
            ? ` — pruned ${count(report.pruned.parts)} small disconnected part${report.pruned.parts === 1 ? '' : 's'} (${count(report.pruned.triangles)} triangles)`
            : '') +
          (report.stop === 'target-reached' || report.stop === 'passes-done' ? '' : ` — ${report.stopNote}`),
        'done',
        report.trianglesOut,
      );
    } catch (err) {
      if (err instanceof CoreError && err.cancelled) tell(m.id, 'Cancelled: nothing changed.', 'cancelled');
      // A crash is reported once, with what was lost, by the restart's reporter (app.onRestart).
      else tell(m.id, err instanceof Error ? err.message : String(err), 'error');
    } finally {
      busy = null;
      progress.hidden = true;
      render();
    }
  };

  method.addEventListener('change', () => {
    syncTarget();
    render();
  });
  kind.addEventListener('change', syncTarget);
  ratio.addEventListener('input', () => (ratioOut.textContent = `${ratio.value}%`));
  apply.addEventListener('click', () => void run(false));
  onePass.addEventListener('click', () => void run(true));
  cancel.addEventListener('click', () => busy?.abort());
  compare.addEventListener('click', () => {
    const m = selected();
    if (!m?.level) return;
    const orig = baseOf(m.id);
    if (!app.scene.get(orig)) return;
    if (comparing && comparing.level === m.id) stopComparing();
    else {
      comparing = { level: m.id, original: orig };
      app.views.setOverride(new Map([[m.id, false], [orig, true]]));
    }
    render();
  });
  reset.addEventListener('click', () => {
    const m = selected();
    if (!m) return;
    const orig = baseOf(m.id);
    if (!app.scene.get(orig)) return;
    stopComparing();
    void app.run(() => showAlone(app.editor, `back to ${app.scene.get(orig)?.name ?? 'the original'}`, orig, lineage(orig))).then((c) => {
      if (!c) app.scene.select(orig);
      tell(orig, 'Back to the original; the levels stay in the list.');
    });
  });
  save.addEventListener('click', () => {
    const m = selected();
    if (!m) return;
    void app.exportObj(m.id, false).then(
      (blob) => blob && download(m.fileName, blob),
      (err: unknown) => app.fail(m.name, err),
    );
  });

  app.scene.subscribe((e) => {
    // The flip lasts while its level is selected and nothing else changes what shows.
    if (comparing) {
      const c = comparing;
      const left = e.kind === 'selected' && e.id !== c.level;
      const gone = e.kind === 'removed' && (e.id === c.level || e.id === c.original);
      const shown = e.kind === 'changed' && e.patch.visible !== undefined && (e.id === c.level || e.id === c.original);
      if (left || gone || shown) stopComparing();
    }
    if (e.kind === 'removed' && outcome?.id === e.id) outcome = null;
    render();
  });
  syncTarget();
  render();
}
