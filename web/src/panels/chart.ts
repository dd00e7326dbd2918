// A small line/point chart over uPlot for the tool panels: numeric x (not time), one y axis,
// several named series, points joined in x order. Panels hand it plain points; it sorts them,
// aligns the series on one x array (uPlot's data layout) and redraws. The plotted points are also
// written to `data-points` (JSON) on the root, so tests read what is drawn.

import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

export interface SeriesSpec {
  label: string;
  /** Any CSS colour. */
  color: string;
  /** Formats a y value for the legend. */
  format?: (y: number) => string;
}

export interface ChartOptions {
  xLabel: string;
  yLabel: string;
  series: SeriesSpec[];
  width?: number;
  height?: number;
  /** Logarithmic x axis (e.g. triangle counts spanning decades). */
  logX?: boolean;
  /** Logarithmic y axis (times spanning decades: classic at level 3 vs bvtt). */
  logY?: boolean;
  formatX?: (x: number) => string;
  /** Integer x ticks only (levels): no 2.5 or 7.5 between them. */
  integerX?: boolean;
}

/** Tick increments for an integer axis. */
const INTEGER_INCRS = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000];

/** One point of series `series` (an index into `ChartOptions.series`). */
export interface ChartPoint {
  series: number;
  x: number;
  y: number;
}

export class Chart {
  readonly element: HTMLElement;
  private plot: uPlot | null = null;
  private points: ChartPoint[] = [];

  constructor(
    parent: HTMLElement,
    private readonly options: ChartOptions,
  ) {
    this.element = document.createElement('div');
    this.element.className = 'chart';
    this.element.dataset.points = '[]';
    parent.append(this.element);
  }

  /** Replaces every point. An empty set removes the plot (an empty uPlot shows only axes). */
  setPoints(points: ChartPoint[]): void {
    this.points = points.filter((p) => Number.isFinite(p.x) && Number.isFinite(p.y));
    this.element.dataset.points = JSON.stringify(this.points);
    this.element.hidden = this.points.length === 0;
    (this.element as HTMLElement & { chart?: Chart }).chart = this;
    if (this.points.length === 0) {
      this.plot?.destroy();
      this.plot = null;
      return;
    }
    const data = this.aligned();
    if (!this.plot) this.plot = new uPlot(this.uplotOptions(), data, this.element);
    else this.plot.setData(data);
  }

  /** The x axis's tick values as last drawn (tests: integer level ticks). uPlot keeps them on
   * the axis as `_splits`, outside its typings. */
  xTicks(): number[] {
    const axis = this.plot?.axes[0] as { _splits?: number[] } | undefined;
    return axis?._splits ?? [];
  }

  destroy(): void {
    this.plot?.destroy();
    this.plot = null;
    this.element.remove();
  }

  /** uPlot's layout: one sorted x array, one y array per series with null where it has no point. */
  private aligned(): uPlot.AlignedData {
    const xs = [...new Set(this.points.map((p) => p.x))].sort((a, b) => a - b);
    const index = new Map(xs.map((x, i) => [x, i]));
    const ys = this.options.series.map(() => xs.map((): number | null => null));
    for (const p of this.points) {
      const row = ys[p.series];
      const i = index.get(p.x);
      if (row && i !== undefined) row[i] = p.y;
    }
    return [xs, ...ys];
  }

  private uplotOptions(): uPlot.Options {
    const o = this.options;
    const fx = o.formatX ?? ((x: number) => String(x));
    const muted = getComputedStyle(document.documentElement).getPropertyValue('--muted').trim() || '#888';
    const line = getComputedStyle(document.documentElement).getPropertyValue('--line').trim() || '#444';
    const axis = (label: string, values: (u: uPlot, splits: number[]) => string[]): uPlot.Axis => ({
      label,
      stroke: muted,
      grid: { stroke: line, width: 1 },
      ticks: { stroke: line, width: 1 },
      values,
      labelSize: 18,
      size: 44,
      space: 40,
    });
    return {
      width: o.width ?? 310,
      height: o.height ?? 180,
      scales: {
        x: { time: false, ...(o.logX ? { distr: 3 as const } : {}) },
        y: o.logY
          ? { distr: 3 as const, range: (_u, min, max) => uPlot.rangeLog(Math.max(min, 1e-3), Math.max(max, 1e-3), 10, true) }
          : { range: (_u, min, max) => [Math.min(0, min), max > 0 ? max * 1.1 : 1] },
      },
      legend: { show: true, live: false },
      cursor: { drag: { x: false, y: false } },
      axes: [{ ...axis(o.xLabel, (_u, splits) => splits.map(fx)), ...(o.integerX ? { incrs: INTEGER_INCRS } : {}) }, axis(o.yLabel, (_u, splits) => splits.map((y) => (o.series[0]?.format ?? String)(y)))],
      series: [
        { label: o.xLabel, value: (_u, x) => (x === null ? '–' : fx(x)) },
        ...o.series.map(
          (s): uPlot.Series => ({
            label: s.label,
            stroke: s.color,
            width: 1.5,
            spanGaps: true,
            points: { show: true, size: 6, fill: s.color },
            value: (_u, y) => (y === null ? '–' : (s.format ?? String)(y)),
          }),
        ),
      ],
    };
  }
}
