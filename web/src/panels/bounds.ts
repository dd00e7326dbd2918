// The Bounds tab: the 2012 box and sphere hierarchies of the selected model drawn level by level,
// their coverage, the minimal and Ritter spheres, and the exact volume beside the grid-sampled one
// with its convergence as the step falls.
//
// Everything is computed in the worker (trees cached per mesh in the core), with progress and
// Cancel; the panel stays usable while a tree builds: a new setting supersedes (and cancels) the
// running request, and only the newest answer is shown. What is drawn is owned by the toolbar's
// "Bounds" toggle: opening the tab turns it on, and on other tabs the boxes and spheres are
// drawn (and follow the selection) only while it is on. Past HEAVY boxes and spheres the panel
// says the drawing is heavy, so a slow orbit has a visible cause.

import type { App } from '../app';
import type { Tool } from './tools';
import { CoreError } from '../worker/client';
import { AfterSteps } from '../commands/history';
import type { BoundsRequest, BoundsReport, ConvergenceReport, Defaults, Fit, LevelData, SphereFit, Split } from '../worker/protocol';
import { BoundsView } from '../viewer/bounds-view';
import { given } from '../state/defaults';
import { persist } from '../state/url';
import { Chart } from './chart';
import { h } from './dom';
import { download, fileName } from './download';
import { count, num, plural, precise } from './format';

/** "+0.61%", "−1.12%", and "0.00%" for what rounds to zero (never "-0.00%"). */
export function signedPercent(x: number): string {
  const t = x.toFixed(2);
  return `${Number(t) === 0 ? '0.00' : t}%`;
}

/** Boxes and spheres drawn at once past which the panel calls the drawing heavy: a 100k model's
 * every level (8,191 boxes and 7,568 spheres) orbited at 1.3 fps on software WebGL. */
const HEAVY = 3000;

interface Settings {
  boxes: boolean;
  spheres: boolean;
  level: number;
  split: Split;
  fit: Fit;
  sphereFit: SphereFit;
  all: boolean;
  /** The sampling step as a divisor of the model's longest side (the step itself is per model). */
  stepDivisor: number;
}


const FIT_NOTE =
  'Shrunk (the default): each half is shrunk to the part of its triangles inside it, so the boxes hug the surface and the coverage falls level by level towards the thin shell the surface occupies; that is what a bounding-volume hierarchy is for, and the classic collision walk tests fewer false pairs. Half: the plain halves of the parent, the spatial subdivision of the 2012 pictures, whose coverage stalls near a voxelised shell.';

export const boundsTool: Tool = { id: 'bounds', title: 'Bounds', setup: setupBoundsPanel };

function setupBoundsPanel(root: HTMLElement, app: App, defaults: Defaults): void {
  const d = defaults.bounds;
  const MAX_LEVEL = defaults.limits.maxLevels;
  const view = new BoundsView(app.viewer);
  view.setEnabled(false);
  const s: Settings = {
    boxes: true,
    spheres: false,
    level: given(d.levels, 'bounds.levels'),
    split: given(d.split, 'bounds.split'),
    fit: given(d.fit, 'bounds.fit'),
    sphereFit: given(d.sphereFit, 'bounds.sphereFit'),
    all: false,
    stepDivisor: defaults.sampling.stepDivisor,
  };

  // ---- controls
  const boxesOn = h('input', { type: 'checkbox', 'data-control': 'boxes', 'aria-label': 'Show boxes' });
  const spheresOn = h('input', { type: 'checkbox', 'data-control': 'spheres', 'aria-label': 'Show spheres' });
  const level = h('input', { type: 'range', min: 0, max: MAX_LEVEL, step: 1, 'data-control': 'level', 'aria-label': 'Level' });
  const levelOut = h('output', { 'data-stat': 'level' });
  const split = h('select', { 'data-control': 'split', 'aria-label': 'Split rule' },
    h('option', { value: 'varying' }, 'varying axis (longest side)'), h('option', { value: 'fixed' }, 'fixed axis (x → y → z)'));
  const fit = h('select', { 'data-control': 'fit', 'aria-label': 'Box fit', title: FIT_NOTE },
    h('option', { value: 'shrunk' }, 'shrunk to triangles (default)'), h('option', { value: 'half' }, 'half box'));
  const sphereFit = h('select', { 'data-control': 'sphere-fit', 'aria-label': 'Node spheres' },
    h('option', { value: 'exact' }, 'exact (Welzl)'), h('option', { value: 'ritter' }, 'Ritter (2012)'));
  const show = h('select', { 'data-control': 'show', 'aria-label': 'Levels drawn' },
    h('option', { value: 'leaves' }, 'leaf level only'), h('option', { value: 'all' }, 'all levels 0…L'));
  const stepInput = h('input', { type: 'number', step: 'any', min: 0, 'data-control': 'step', 'aria-label': 'Sampling step' });
  const stepHint = h('span', { class: 'note', 'data-stat': 'step-divisor' });
  const downloadButton = h('button', { 'data-action': 'download', title: 'Boxes and spheres of every level 0…L as JSON (collider proxies)' }, 'Download bounds JSON');

  // ---- progress
  const stage = h('span', { class: 'stage' });
  const bar = h('progress', { max: 1, value: 0 });
  const cancel = h('button', { 'data-action': 'cancel', class: 'cancel', hidden: true }, 'Cancel');
  // The row is inside a plain div: `.row` sets `display`, which would defeat `hidden`.
  const progress = h('div', { 'data-bounds': 'progress', hidden: true }, h('div', { class: 'row' }, stage, bar, cancel));
  const status = h('p', { class: 'note', 'data-stat': 'status' });

  // ---- results
  const stat = (name: string) => h('span', { 'data-stat': name }, '–');
  const boxCount = stat('boxes');
  const boxCoverage = stat('box-coverage');
  const sphereCount = stat('spheres');
  const sphereCoverage = stat('sphere-coverage');
  const summaryLevel = stat('summary-level');
  const drawn = h('span', { 'data-stat': 'drawn', class: 'note' });
  const basis = h('p', { class: 'note', 'data-stat': 'coverage-basis' });
  const table = h('table', { 'data-table': 'levels' });
  const exactSphere = stat('exact-radius');
  const ritterSphere = stat('ritter-radius');
  const excess = stat('ritter-excess');
  const exactVolume = stat('exact-volume');
  const sampledVolume = stat('sampled-volume');
  const sampledVs = h('span', { 'data-stat': 'sampled-error', class: 'note' });
  const parity = h('p', { class: 'note warning', 'data-stat': 'parity-warning', hidden: true });
  const convergenceNote = h('p', { class: 'note', 'data-stat': 'convergence' });
  const empty = h('p', { class: 'note', 'data-stat': 'no-model' }, 'Select a model to see its bounding volumes.');

  const body = h('div', { 'data-bounds': 'body' });
  root.append(h('h3', {}, 'Bounding volumes'), empty, body);
  body.append(
    h('div', { class: 'row' }, h('label', {}, boxesOn, 'Boxes'), h('label', {}, spheresOn, 'Spheres'), show),
    h('label', {}, h('span', { class: 'field-label' }, 'Level'), level, levelOut),
    h('label', {}, h('span', { class: 'field-label' }, 'Split'), split),
    h('label', {}, h('span', { class: 'field-label' }, 'Box fit'), fit),
    h('p', { class: 'note', 'data-note': 'fit' }, FIT_NOTE),
    h('label', {}, h('span', { class: 'field-label' }, 'Node spheres'), sphereFit),
    progress,
    status,
    h('p', { class: 'result', 'data-bounds': 'level-summary' },
      'Level ', summaryLevel, ': ', boxCount, ', coverage ', boxCoverage, ' · ', sphereCount, ', coverage ', sphereCoverage),
    drawn,
    basis,
  );
  const coverageChart = new Chart(body, {
    xLabel: 'level',
    yLabel: 'coverage',
    series: [
      { label: 'boxes', color: '#4fd2ff', format: (y) => num(y) },
      { label: 'spheres', color: '#ffa348', format: (y) => num(y) },
    ],
    formatX: (x) => String(x),
    integerX: true,
  });
  coverageChart.element.dataset.chart = 'coverage';
  body.append(
    h('details', {}, h('summary', {}, 'Coverage per level'), table),
    h('h3', {}, 'Bounding sphere'),
    h('p', { class: 'result' }, 'Exact (Welzl): r = ', exactSphere),
    h('p', { class: 'result' }, 'Ritter (2012): r = ', ritterSphere, ' (', excess, ' larger)'),
    h('h3', {}, 'Volume'),
    h('p', { class: 'result' }, 'Exact: ', exactVolume),
    h('label', {}, h('span', { class: 'field-label' }, 'Step h'), stepInput, stepHint),
    h('p', { class: 'result' }, 'Sampled: ', sampledVolume, ' ', sampledVs),
    parity,
  );
  // Convergence: x = log2(side / h) labelled as side / h (16, 32 … 256 fall evenly); y = the
  // sampled volume's error against the exact one in %, or the sampled volume itself when the
  // surface has no exact volume. The chart is rebuilt when that choice changes.
  const convergenceHost = h('div', { 'data-chart-host': 'convergence' });
  body.append(convergenceHost);
  let convergenceMode: 'error' | 'volume' | null = null;
  let convergenceChart: Chart | null = null;
  const convergenceChartFor = (mode: 'error' | 'volume'): Chart => {
    if (convergenceChart && convergenceMode === mode) return convergenceChart;
    convergenceChart?.destroy();
    convergenceMode = mode;
    const series =
      mode === 'error'
        ? [
            { label: 'sampled vs exact', color: '#ffa348', format: (y: number) => `${Number(y.toPrecision(2))}%` },
            { label: 'exact', color: '#a3c586', format: (y: number) => `${y.toFixed(1)}%` },
          ]
        : [{ label: 'sampled volume', color: '#ffa348', format: (y: number) => precise(y) }];
    convergenceChart = new Chart(convergenceHost, {
      xLabel: 'grid points along the longest side (side / h)',
      yLabel: mode === 'error' ? 'error (%)' : 'volume',
      series,
      formatX: (x) => String(Math.round(2 ** x)),
    });
    convergenceChart.element.dataset.chart = 'convergence';
    convergenceChart.element.dataset.mode = mode;
    return convergenceChart;
  };
  body.append(convergenceNote, h('div', { class: 'row' }, downloadButton));

  // ---- state
  /** The toolbar toggle: whether the overlay is drawn. */
  let overlayOn = false;
  let running: AbortController | null = null;
  let convergenceRun: { abort: AbortController; id: number } | null = null;
  let shown: { id: number; report: BoundsReport } | null = null;
  const convergence = new Map<number, ConvergenceReport>();
  /** Steps the user typed, per model, sent exactly as typed. */
  const typedStep = new Map<number, number>();

  const side = (id: number): number => {
    const b = app.scene.get(id)?.stats.bbox;
    if (!b) return 1;
    const longest = Math.max(b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]);
    return longest > 0 ? longest : 1;
  };
  const options = (id: number): BoundsRequest => ({
    levels: s.level,
    split: s.split,
    fit: s.fit,
    sphereFit: s.sphereFit,
    // The default step is the core's (its exact box's longest side / 128, as the CLI and the
    // convergence chart take it); a typed step goes as typed. Only another remembered divisor
    // is turned into a step here.
    step: typedStep.get(id) ?? (s.stepDivisor === defaults.sampling.stepDivisor ? null : side(id) / s.stepDivisor),
  });

  const syncControls = () => {
    boxesOn.checked = s.boxes;
    spheresOn.checked = s.spheres;
    level.value = String(s.level);
    levelOut.textContent = String(s.level);
    split.value = s.split;
    fit.value = s.fit;
    sphereFit.value = s.sphereFit;
    show.value = s.all ? 'all' : 'leaves';
    const m = app.scene.selected;
    // The step the last report used, in full: typing it back asks for the same computation.
    const used = m && shown?.id === m.id ? shown.report.volume.sampled.step : m ? (typedStep.get(m.id) ?? side(m.id) / s.stepDivisor) : null;
    if (used !== null && document.activeElement !== stepInput) stepInput.value = String(used);
    stepHint.textContent = `side / ${Number(s.stepDivisor.toPrecision(4))}`;
    view.setBoxesVisible(s.boxes);
    view.setSpheresVisible(s.spheres);
    showDrawn();
  };

  const showDrawn = () => {
    const segments = view.drawnSegments;
    drawn.dataset.segments = String(segments);
    drawn.dataset.boxes = String(segments / 12);
    drawn.dataset.spheres = String(view.drawnSpheres);
    const total = segments / 12 + view.drawnSpheres;
    const heavy = total > HEAVY;
    drawn.dataset.heavy = String(heavy);
    drawn.classList.toggle('warning', heavy);
    drawn.textContent =
      (overlayOn ? `drawn: ${plural(segments / 12, 'box', 'boxes')} (${count(segments)} edges), ${plural(view.drawnSpheres, 'sphere')}` : 'not drawn (the toolbar\'s Bounds toggle is off)') +
      (heavy ? ` — heavy: ${count(total)} boxes and spheres may slow orbiting; draw one level to make it light` : '');
  };

  const overlayButton = document.getElementById('bounds-overlay');
  const setOverlay = (on: boolean) => {
    overlayOn = on;
    view.setEnabled(on);
    overlayButton?.setAttribute('aria-pressed', String(on));
    showDrawn();
    const m = app.scene.selected;
    if (on && m && shown?.id !== m.id) void compute(m.id);
  };
  overlayButton?.addEventListener('click', () => setOverlay(!overlayOn));

  const setBusy = (on: boolean) => {
    progress.hidden = !on;
    cancel.hidden = !on || !app.core.canCancel;
    root.dataset.busy = String(on);
  };

  /** Work for the selection: while the tab shows, or the overlay is drawn on another tab. */
  const active = () => overlayOn || !root.hidden;

  const refresh = () => {
    const m = app.scene.selected;
    empty.hidden = !!m;
    body.hidden = !m;
    // Another model's chart is no longer wanted: free the worker for what the user does next.
    if (convergenceRun && convergenceRun.id !== m?.id) {
      convergenceRun.abort.abort();
      convergenceRun = null;
    }
    if (!m) {
      running?.abort();
      view.clear();
      shown = null;
      return;
    }
    if (shown && shown.id !== m.id) {
      view.clear();
      shown = null;
      clearResults();
    }
    syncControls();
    if (active()) void compute(m.id);
  };

  const clearResults = () => {
    for (const el of [boxCount, boxCoverage, sphereCount, sphereCoverage, exactSphere, ritterSphere, excess, exactVolume, sampledVolume]) el.textContent = '–';
    sampledVs.textContent = '';
    table.replaceChildren();
    coverageChart.setPoints([]);
    convergenceChart?.setPoints([]);
    convergenceNote.textContent = '';
    parity.hidden = true;
    basis.textContent = '';
    showDrawn();
  };

  /** One request for the current settings; a newer one cancels it. */
  const compute = async (id: number) => {
    running?.abort();
    const abort = new AbortController();
    running = abort;
    setBusy(true);
    stage.textContent = 'queued';
    bar.value = 0;
    status.textContent = '';
    status.dataset.state = 'running';
    try {
      const r = await app.core.latest('bounds', 'bounds', { id, options: options(id), all: s.all }, {
        signal: abort.signal,
        onProgress: (st, f) => {
          if (running !== abort) return;
          stage.textContent = st;
          bar.value = f;
        },
      });
      if (r.dropped || running !== abort || app.scene.selected?.id !== id) return;
      const { report, boxes, spheres } = r.result;
      shown = { id, report };
      view.show(id, boxes, spheres);
      syncControls();
      showReport(report);
      status.textContent = '';
      status.dataset.state = 'done';
      // The convergence chart costs more than the levels (five sampled volumes) and only the
      // tab shows it: with the overlay on over another tab it would hold the worker's queue, and
      // every scene step behind it, for a chart nobody sees. Opening the tab asks for it.
      if (convergence.has(id)) showConvergence(convergence.get(id)!, report);
      else if (!root.hidden) void computeConvergence(id);
    } catch (err) {
      if (running !== abort) return;
      if (err instanceof CoreError && err.cancelled) {
        status.textContent = 'Cancelled: nothing was built; change a setting to start again.';
        status.dataset.state = 'cancelled';
      } else {
        status.textContent = err instanceof Error ? err.message : String(err);
        status.dataset.state = 'error';
      }
    } finally {
      if (running === abort) {
        running = null;
        setBusy(false);
      }
    }
  };

  const computeConvergence = async (id: number) => {
    if (convergenceRun?.id === id) return;
    convergenceRun?.abort.abort();
    const run = { abort: new AbortController(), id };
    convergenceRun = run;
    convergenceNote.textContent = 'sampling at five steps…';
    try {
      const r = await app.core.latest('bounds-convergence', 'boundsConvergence', { id, steps: null }, { signal: run.abort.signal });
      if (r.dropped || convergenceRun !== run) return;
      convergence.set(id, r.result);
      if (shown?.id === id) showConvergence(r.result, shown.report);
    } catch (err) {
      if (convergenceRun !== run) return;
      convergenceNote.textContent = err instanceof CoreError && err.cancelled ? 'convergence cancelled' : `convergence failed: ${err instanceof Error ? err.message : String(err)}`;
    } finally {
      if (convergenceRun === run) convergenceRun = null;
    }
  };

  const fmtCoverage = (c: number | null) => (c === null ? 'n/a' : num(c));

  const showReport = (r: BoundsReport) => {
    const leaf = r.levels[r.levels.length - 1];
    if (leaf) {
      summaryLevel.textContent = String(leaf.level);
      boxCount.textContent = plural(leaf.boxes, 'box', 'boxes');
      boxCount.dataset.value = String(leaf.boxes);
      boxCoverage.textContent = fmtCoverage(leaf.coverage);
      boxCoverage.dataset.value = String(leaf.coverage);
      sphereCount.textContent = plural(leaf.spheres, 'sphere');
      sphereCount.dataset.value = String(leaf.spheres);
      sphereCoverage.textContent = fmtCoverage(leaf.sphereCoverage);
      sphereCoverage.dataset.value = String(leaf.sphereCoverage);
    }
    basis.textContent = r.coverageNote;
    basis.dataset.basis = r.coverageBasis;
    table.replaceChildren(
      h('tr', {}, h('th', {}, 'level'), h('th', {}, 'boxes'), h('th', {}, 'coverage'), h('th', {}, 'spheres'), h('th', {}, 'coverage')),
      ...r.levels.map((l) =>
        h('tr', {}, h('td', {}, String(l.level)), h('td', {}, count(l.boxes)), h('td', {}, fmtCoverage(l.coverage)), h('td', {}, count(l.spheres)), h('td', {}, fmtCoverage(l.sphereCoverage))),
      ),
    );
    coverageChart.setPoints(
      r.levels.flatMap((l) => [
        ...(l.coverage === null ? [] : [{ series: 0, x: l.level, y: l.coverage }]),
        ...(l.sphereCoverage === null ? [] : [{ series: 1, x: l.level, y: l.sphereCoverage }]),
      ]),
    );
    const sp = r.spheres;
    exactSphere.textContent = `${precise(sp.exact.radius)} at (${sp.exact.center.map(num).join(', ')})`;
    exactSphere.dataset.value = String(sp.exact.radius);
    ritterSphere.textContent = `${precise(sp.ritter.radius)} at (${sp.ritter.center.map(num).join(', ')})`;
    ritterSphere.dataset.value = String(sp.ritter.radius);
    excess.textContent = `${sp.ritterExcessPercent.toFixed(2)}%`;
    const v = r.volume;
    exactVolume.textContent = v.exact === null ? `none (${v.exactReason ?? 'no closed surface'})` : precise(v.exact);
    exactVolume.dataset.value = String(v.exact);
    sampledVolume.textContent = precise(v.sampled.volume);
    sampledVolume.dataset.value = String(v.sampled.volume);
    sampledVs.textContent =
      `at h = ${String(v.sampled.step)} (${count(v.sampled.rows)} rows, ${count(v.sampled.points)} points)` +
      (v.exact ? `, ${signedPercent((v.sampled.volume / Math.abs(v.exact) - 1) * 100)} vs exact` : '');
    sampledVs.dataset.step = String(v.sampled.step);
    parity.hidden = v.sampled.parityValid;
    parity.textContent = v.sampled.parityValid
      ? ''
      : `${v.sampled.warning ?? 'Open surface: ray parity is meaningless here.'} The sampled number (and the coverage relative to it) is only indicative.`;
    const c = convergence.get(r.id);
    if (c) showConvergence(c, r);
  };

  const showConvergence = (c: ConvergenceReport, r: BoundsReport) => {
    const exact = c.exact === null || c.exact === 0 ? null : Math.abs(c.exact);
    const samples = c.points.map((p) => ({ divisor: p.divisor, volume: p.volume }));
    const here = side(r.id) / r.volume.sampled.step;
    if (!samples.some((p) => Math.abs(p.divisor - here) < 1e-6 * here)) samples.push({ divisor: here, volume: r.volume.sampled.volume });
    const chart = convergenceChartFor(exact === null ? 'volume' : 'error');
    const sampled = samples.map((p) => ({ series: 0, x: Math.log2(p.divisor), y: exact === null ? p.volume : (p.volume / exact - 1) * 100 }));
    chart.setPoints(exact === null ? sampled : [...sampled, ...sampled.map((p) => ({ series: 1, x: p.x, y: 0 }))]);
    chart.element.dataset.exact = String(exact);
    const finest = c.points[c.points.length - 1];
    convergenceNote.textContent = !c.parityValid
      ? 'Open surface: parity sampling does not converge to a volume.'
      : finest && finest.errorPercent !== null
        ? `At side/${Math.round(finest.divisor)} the sampled volume is ${signedPercent(finest.errorPercent)} from the exact one.`
        : 'No exact volume to compare with.';
  };

  // ---- events
  const changed = () => {
    settingsChanged();
    syncControls();
    const m = app.scene.selected;
    if (m && active()) void compute(m.id);
  };
  boxesOn.addEventListener('change', () => {
    s.boxes = boxesOn.checked;
    settingsChanged();
    syncControls();
  });
  spheresOn.addEventListener('change', () => {
    s.spheres = spheresOn.checked;
    settingsChanged();
    syncControls();
  });
  level.addEventListener('input', () => {
    s.level = Math.max(0, Math.min(MAX_LEVEL, level.valueAsNumber | 0));
    changed();
  });
  split.addEventListener('change', () => {
    s.split = split.value as Split;
    changed();
  });
  fit.addEventListener('change', () => {
    s.fit = fit.value as Fit;
    changed();
  });
  sphereFit.addEventListener('change', () => {
    s.sphereFit = sphereFit.value as SphereFit;
    changed();
  });
  show.addEventListener('change', () => {
    s.all = show.value === 'all';
    changed();
  });
  stepInput.addEventListener('change', () => {
    const m = app.scene.selected;
    const hStep = stepInput.valueAsNumber;
    if (!m || !(hStep > 0)) {
      syncControls();
      return;
    }
    s.stepDivisor = side(m.id) / hStep;
    typedStep.set(m.id, hStep);
    changed();
  });
  cancel.addEventListener('click', () => {
    running?.abort();
    convergenceRun?.abort.abort();
  });
  downloadButton.addEventListener('click', () => void saveJson());

  const saveJson = async () => {
    const m = app.scene.selected;
    if (!m) return;
    const o = options(m.id);
    try {
      // The core's collider-proxy format, the one `meshscope bounds --proxies` writes.
      const json = await app.core.call('colliderProxies', { id: m.id, options: o });
      download(fileName(m.fileName, 'bounds', 'json'), new Blob([JSON.stringify(json)], { type: 'application/json' }));
    } catch (err) {
      status.textContent = `download failed: ${err instanceof Error ? err.message : String(err)}`;
    }
  };

  // Opening the tab turns the overlay on (leaving it leaves the toggle as it is).
  new MutationObserver(() => {
    if (!root.hidden) {
      setOverlay(true);
      refresh();
    }
  }).observe(root, { attributes: true, attributeFilter: ['hidden'] });

  const refreshAfterSteps = new AfterSteps(app.history, refresh).pull;
  app.scene.subscribe((e) => {
    if (e.kind === 'selected' || e.kind === 'removed') refreshAfterSteps();
    if (e.kind === 'changed' && e.id === app.scene.selected?.id) showDrawn();
  });

  const settingsChanged = persist(
    'bounds',
    () => ({ ...s }),
    (v) => {
      if (!v || typeof v !== 'object') return;
      const p = v as Partial<Settings>;
      if (typeof p.boxes === 'boolean') s.boxes = p.boxes;
      if (typeof p.spheres === 'boolean') s.spheres = p.spheres;
      if (typeof p.level === 'number' && Number.isInteger(p.level) && p.level >= 0 && p.level <= MAX_LEVEL) s.level = p.level;
      if (p.split === 'varying' || p.split === 'fixed') s.split = p.split;
      if (p.fit === 'shrunk' || p.fit === 'half') s.fit = p.fit;
      if (p.sphereFit === 'exact' || p.sphereFit === 'ritter') s.sphereFit = p.sphereFit;
      if (typeof p.all === 'boolean') s.all = p.all;
      if (typeof p.stepDivisor === 'number' && Number.isFinite(p.stepDivisor) && p.stepDivisor >= 1) s.stepDivisor = p.stepDivisor;
      syncControls();
    },
  );
  refresh();
}
