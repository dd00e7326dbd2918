//! The error-vs-triangles curve of one qem run. The collapse sequence visits every triangle
//! count from the input down to the result, and the largest error estimate so far is the error
//! of the level that stopping there would give: one run draws the whole curve. It is thinned
//! to about `POINTS` points as it goes (a point whenever the count has fallen by another
//! 1/POINTS of the span), so a million collapses cost a few dozen pushes.

use serde::Serialize;
use tsify_next::Tsify;

/// About this many points per run (plus the first and the last).
const POINTS: usize = 64;

/// One point of the curve: the triangles left and the largest error estimate of the collapses
/// so far, relative to the bbox diagonal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct CurvePoint {
    pub triangles: usize,
    pub error: f64,
}

/// The running curve, in the engine's units until `finish`.
#[derive(Debug, Clone, Default)]
pub(super) struct ErrorCurve {
    points: Vec<(usize, f64)>,
    next: usize,
    step: usize,
}

impl ErrorCurve {
    /// A curve starting at `live` triangles with no error.
    pub(super) fn new(live: usize) -> Self {
        let step = (live / POINTS).max(1);
        Self { points: vec![(live, 0.0)], next: live.saturating_sub(step), step }
    }

    /// After a collapse: `live` triangles left, `max_err` the largest estimate so far.
    #[inline]
    pub(super) fn sample(&mut self, live: usize, max_err: f64) {
        if live <= self.next {
            self.points.push((live, max_err));
            self.next = live.saturating_sub(self.step);
        }
    }

    /// The points down to the result (`live`, `max_err`), errors divided by `scale` (the bbox
    /// diagonal in the engine's units).
    pub(super) fn finish(mut self, live: usize, max_err: f64, scale: f64) -> Vec<CurvePoint> {
        if self.points.last().is_none_or(|&(t, _)| t != live) {
            self.points.push((live, max_err));
        }
        let s = if scale > 0.0 { 1.0 / scale } else { 0.0 };
        self.points.into_iter().map(|(triangles, e)| CurvePoint { triangles, error: e * s }).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinned_to_about_points_falling_in_triangles_rising_in_error() {
        let mut c = ErrorCurve::new(10_000);
        let mut err = 0.0;
        for live in (1_000..10_000).rev().step_by(2) {
            err += 1e-4;
            c.sample(live, err);
        }
        let p = c.finish(1_000, err, 2.0);
        assert!(p.len() > POINTS / 2 && p.len() <= POINTS + 2, "{}", p.len());
        assert_eq!((p[0].triangles, p[0].error), (10_000, 0.0));
        assert_eq!(p.last().map(|q| q.triangles), Some(1_000));
        assert!((p.last().unwrap().error - err / 2.0).abs() < 1e-12);
        assert!(p.windows(2).all(|w| w[1].triangles < w[0].triangles && w[1].error >= w[0].error));
    }

    #[test]
    fn a_run_with_no_collapse_is_one_point() {
        let p = ErrorCurve::new(12).finish(12, 0.0, 1.0);
        assert_eq!(p, vec![CurvePoint { triangles: 12, error: 0.0 }]);
    }
}
