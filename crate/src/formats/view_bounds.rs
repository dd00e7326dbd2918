//! The box and sphere three.js puts on a geometry (`computeBoundingBox`,
//! `computeBoundingSphere`), computed here with the same arithmetic so the page can set them
//! instead of running three.js's per-vertex accessors over a big mesh on its main thread (some
//! 25–60 ms of a 1M-triangle load). Same numbers, bit for bit: f32 positions widened to f64 (as
//! JavaScript reads a `Float32Array`), `Math.min`/`Math.max` semantics for ±0, the centre as
//! `(min + max) * 0.5`, the radius as the square root of the largest `dx² + dy² + dz²` (added
//! left to right). Min, max and the largest distance do not depend on the order, so the pieces
//! on the pool give the one loop's result.

/// `min`, `max` (the box), `center` and `radius` (the sphere) as three.js would set them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewBounds {
    pub min: [f64; 3],
    pub max: [f64; 3],
    pub center: [f64; 3],
    pub radius: f64,
}

/// Vertices per piece on the pool.
const PIECE: usize = 1 << 15;

impl ViewBounds {
    /// Over `positions` (xyz per vertex; a trailing partial vertex is ignored, as three.js's
    /// `count` does).
    pub fn of(positions: &[f32]) -> ViewBounds {
        let n = positions.len() / 3;
        let vertex = |i: usize| [0, 1, 2].map(|k| f64::from(positions[3 * i + k]));
        let boxes = crate::par::map(crate::par::ranges(n, PIECE), |r| {
            let mut b = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
            for i in r {
                for (k, c) in vertex(i).into_iter().enumerate() {
                    b.0[k] = js_min(b.0[k], c);
                    b.1[k] = js_max(b.1[k], c);
                }
            }
            b
        });
        let (mut min, mut max) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for (lo, hi) in boxes {
            for k in 0..3 {
                min[k] = js_min(min[k], lo[k]);
                max[k] = js_max(max[k], hi[k]);
            }
        }
        // `Box3.getCenter`: the origin for an empty box.
        let empty = (0..3).any(|k| max[k] < min[k]);
        let center = if empty { [0.0; 3] } else { [0, 1, 2].map(|k| (min[k] + max[k]) * 0.5) };
        let far = crate::par::map(crate::par::ranges(n, PIECE), |r| {
            r.map(|i| {
                let v = vertex(i);
                let (dx, dy, dz) = (center[0] - v[0], center[1] - v[1], center[2] - v[2]);
                dx * dx + dy * dy + dz * dz
            })
            .fold(0.0, js_max)
        });
        ViewBounds { min, max, center, radius: far.into_iter().fold(0.0, js_max).sqrt() }
    }

    /// min, max, center (xyz each), radius: the array the page reads.
    pub fn to_array(&self) -> [f64; 10] {
        let [a, b, c] = [self.min, self.max, self.center];
        [a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2], self.radius]
    }
}

/// `Math.min` on finite values: −0 below +0.
fn js_min(a: f64, b: f64) -> f64 {
    if b < a || (b == a && b.is_sign_negative()) {
        b
    } else {
        a
    }
}

/// `Math.max` on finite values: +0 above −0.
fn js_max(a: f64, b: f64) -> f64 {
    if b > a || (b == a && a.is_sign_negative()) {
        b
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signed_zeros_follow_math_min_and_max() {
        assert!(js_min(0.0, -0.0).is_sign_negative() && js_min(-0.0, 0.0).is_sign_negative());
        assert!(js_max(0.0, -0.0).is_sign_positive() && js_max(-0.0, 0.0).is_sign_positive());
        let b = ViewBounds::of(&[0.0, -0.0, 1.0, -0.0, 0.0, 1.0]);
        assert!(b.min.iter().take(2).all(|v| v.is_sign_negative()), "{b:?}");
        assert!(b.max.iter().take(2).all(|v| v.is_sign_positive()), "{b:?}");
    }

    #[test]
    fn box_centre_and_radius() {
        let b = ViewBounds::of(&[-1.0, 0.0, 0.0, 3.0, 2.0, 0.5, 0.0, 0.0, 0.0, 7.0]);
        assert_eq!((b.min, b.max, b.center), ([-1.0, 0.0, 0.0], [3.0, 2.0, 0.5], [1.0, 1.0, 0.25]));
        assert_eq!(b.radius, (4.0f64 + 1.0 + 0.0625).sqrt(), "the farthest of the three, from the box centre");
    }

    #[test]
    fn empty_is_three_s_empty_box_and_a_zero_sphere() {
        let b = ViewBounds::of(&[]);
        assert_eq!((b.min, b.max, b.center, b.radius), ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3], [0.0; 3], 0.0));
    }
}
