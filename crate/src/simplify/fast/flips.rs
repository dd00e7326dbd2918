//! The collapse's flip check (meshoptimizer's, with the best engine's normal limit), four
//! triangles at a time: the guards' ring walks gather the triangles that move, lane by lane,
//! and one check of `Vec4`s (SSE2 natively, simd128 in WASM) judges four as soon as they are
//! gathered. One at a time it
//! was about 80 instructions a triangle, 312k triangles on armadillo-100k 10%: a third of the
//! collapses' instructions. Each lane does the scalar check's operations in its order (no
//! fused multiply-add), so the verdicts are the scalar check's, bit for bit.

use glam::{BVec4A, Vec3, Vec4};

/// Triangles `[o, a, b]` whose corner `o` moves to one point. Each block holds four
/// triangles' nine coordinates, coordinate by coordinate, a lane each.
#[derive(Default)]
pub(super) struct Flips {
    blocks: Vec<[f32; 36]>,
    n: usize,
}

impl Flips {
    pub(super) fn clear(&mut self) {
        self.n = 0;
    }

    #[inline(always)]
    pub(super) fn push(&mut self, o: Vec3, a: Vec3, b: Vec3) {
        let (block, lane) = (self.n / 4, self.n % 4);
        if block == self.blocks.len() {
            self.blocks.push([0.0; 36]);
        }
        let s = &mut self.blocks[block];
        for (k, x) in [o.x, o.y, o.z, a.x, a.y, a.z, b.x, b.y, b.z].into_iter().enumerate() {
            s[k * 4 + lane] = x;
        }
        self.n += 1;
    }

    /// [`Flips::push`], then judges the block it filled, if it filled one: `false` if a
    /// triangle of it may not have its `o` moved to `p` (see [`lanes_ok`]). A walk that stops
    /// at the first `false` skips the rest of its ring.
    #[inline(always)]
    pub(super) fn push_ok(&mut self, o: Vec3, a: Vec3, b: Vec3, p: Vec3, cos_limit: f32) -> bool {
        self.push(o, a, b);
        !self.n.is_multiple_of(4) || lanes_ok(&self.blocks[self.n / 4 - 1], p, cos_limit) == 0xf
    }

    /// The triangles of the block [`Flips::push_ok`] has not judged yet (fewer than four): may
    /// each have its `o` moved to `p`?
    pub(super) fn rest_ok(&self, p: Vec3, cos_limit: f32) -> bool {
        let rest = self.n % 4;
        // The block's unused lanes hold stale or zero triangles: not read.
        let want = (1 << rest) - 1;
        rest == 0 || lanes_ok(&self.blocks[self.n / 4], p, cos_limit) & want == want
    }
}

/// The lanes (bits) of `s` whose triangle `[o, a, b]` may have `o` moved to `p`: not to (near)
/// zero area (the sine of its widest angle under 1e-5; f32 noise is ~1e-7), and its normal
/// turned by no more than the limit.
#[inline(always)]
fn lanes_ok(s: &[f32; 36], p: Vec3, cos_limit: f32) -> u32 {
    let v = |k: usize| Vec4::from_slice(&s[k * 4..k * 4 + 4]);
    let (ox, oy, oz, ax, ay, az, bx, by, bz) = (v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8));
    let (px, py, pz) = (Vec4::splat(p.x), Vec4::splat(p.y), Vec4::splat(p.z));
    // New normal (a − p) × (b − p), old (a − o) × (b − o), in `Vec3::cross`'s order.
    let cross = |ux: Vec4, uy: Vec4, uz: Vec4, wx: Vec4, wy: Vec4, wz: Vec4| {
        (uy * wz - wy * uz, uz * wx - wz * ux, ux * wy - wx * uy)
    };
    let dot = |(ux, uy, uz): (Vec4, Vec4, Vec4), (wx, wy, wz): (Vec4, Vec4, Vec4)| ux * wx + uy * wy + uz * wz;
    let pa = (ax - px, ay - py, az - pz);
    let pb = (bx - px, by - py, bz - pz);
    let n_new = cross(pa.0, pa.1, pa.2, pb.0, pb.1, pb.2);
    let n_old = cross(ax - ox, ay - oy, az - oz, bx - ox, by - oy, bz - oz);
    let nn = dot(n_new, n_new);
    let (la, lb) = (dot(pa, pa), dot(pb, pb));
    let ab = (bx - ax, by - ay, bz - az);
    let longest = la.max(lb).max(dot(ab, ab));
    // The widest angle's sine against the longest side; false for a NaN, which is refused.
    let area: BVec4A = nn.cmpgt(Vec4::splat(1e-10) * longest * longest);
    let no = dot(n_old, n_old);
    let d = dot(n_old, n_new);
    let c2 = Vec4::splat(cos_limit * cos_limit) * no * nn;
    let front = d.cmpge(Vec4::ZERO);
    let turn = if cos_limit >= 0.0 { front & (d * d).cmpge(c2) } else { front | (d * d).cmple(c2) };
    (area & (no.cmpeq(Vec4::ZERO) | turn)).bitmask()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `tris` (`[o, a, b]`) judged as a ring walk judges them: block by block, then the rest.
    fn all_ok(f: &mut Flips, tris: &[[Vec3; 3]], p: Vec3, cos: f32) -> bool {
        f.clear();
        let mut ok = true;
        for &[o, a, b] in tris {
            ok &= f.push_ok(o, a, b, p, cos);
        }
        ok && f.rest_ok(p, cos)
    }

    /// The check one triangle at a time, as the collapses had it.
    fn move_ok(a: Vec3, b: Vec3, o: Vec3, p: Vec3, cos_limit: f32) -> bool {
        let (pa, pb) = (a - p, b - p);
        let n_new = pa.cross(pb);
        let n_old = (a - o).cross(b - o);
        let nn = n_new.length_squared();
        let (la, lb) = (pa.length_squared(), pb.length_squared());
        let longest = la.max(lb).max((b - a).length_squared());
        if nn.is_nan() || nn <= 1e-10 * longest * longest {
            return false;
        }
        let no = n_old.length_squared();
        if no == 0.0 {
            return true;
        }
        let d = n_old.dot(n_new);
        let c2 = cos_limit * cos_limit * no * nn;
        if cos_limit >= 0.0 {
            d >= 0.0 && d * d >= c2
        } else {
            d >= 0.0 || d * d <= c2
        }
    }

    #[test]
    fn four_at_a_time_agrees_with_one_at_a_time_whatever_the_count() {
        let mut s = 7u64;
        let mut r = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 40) as f32 / (1u64 << 24) as f32 - 0.5
        };
        let mut f = Flips::default();
        let (mut refused, mut passed) = (0, 0);
        for round in 0..400 {
            let n = round % 11;
            let p = Vec3::new(r(), r(), r());
            let cos = [0.5, 0.0, -0.3][round % 3];
            let mut tris = Vec::new();
            let mut want = true;
            for k in 0..n {
                let o = Vec3::new(r(), r(), r());
                let mut a = Vec3::new(r(), r(), r());
                let mut b = Vec3::new(r(), r(), r());
                // Every fifth moved onto a line (zero area), every seventh of zero area before.
                if k % 5 == 4 {
                    b = p + (a - p) * 2.0;
                } else if k % 7 == 6 {
                    a = o;
                }
                want &= move_ok(a, b, o, p, cos);
                tris.push([o, a, b]);
            }
            assert_eq!(all_ok(&mut f, &tris, p, cos), want, "round {round}");
            if want {
                passed += 1;
            } else {
                refused += 1;
            }
        }
        assert!(refused > 50 && passed > 50, "{refused} refused, {passed} passed");
        // A move onto an edge's line: zero area, refused.
        let one = [[Vec3::ZERO, Vec3::X, Vec3::Y]];
        assert!(all_ok(&mut f, &one, Vec3::new(0.1, 0.1, 0.0), 0.5));
        assert!(!all_ok(&mut f, &one, Vec3::new(0.5, 0.5, 0.0), 0.5));
        assert!(!all_ok(&mut f, &one, Vec3::new(f32::NAN, 0.0, 0.0), -1.0), "NaN is refused");
    }

    /// The area limit is a ratio, nn > 1e-10 · longest² (the sine of the widest angle under
    /// 1e-5), so it holds at every scale. Slivers in closed form, p at the widest angle, sides
    /// s·(1, 0, 0) and s·(±1, e, 0): nn = s⁴e², the longest side squared s²(1 + e²) (b beside
    /// a: the angle at p is e) or s²(4 + e²) (p between them: π − e); ratios 4e-10 and 1.6e-9
    /// passed, 6e-12 and 5.6e-11 refused.
    #[test]
    fn slivers_are_judged_by_their_widest_angle_at_every_scale() {
        let mut f = Flips::default();
        for s in [1e-3f32, 1.0, 1e3, 1e6] {
            let p = Vec3::new(3.0, -2.0, 5.0) * s;
            for (side, e, want) in [(1.0, 2e-5, true), (1.0, 2.5e-6, false), (-1.0, 1.6e-4, true), (-1.0, 3e-5, false)]
            {
                let (a, b) = (p + Vec3::new(1.0, 0.0, 0.0) * s, p + Vec3::new(side, e, 0.0) * s);
                // Anywhere off the line: the turn is no test here, only the area.
                let o = p + Vec3::new(-1.0, -1.0, 0.0) * s;
                for cos in [0.5, -0.3] {
                    assert_eq!(move_ok(a, b, o, p, cos), want, "the scalar check, scale {s}, e {e}");
                    assert_eq!(all_ok(&mut f, &[[o, a, b]], p, cos), want, "scale {s}, side {side}, e {e}, cos {cos}");
                }
            }
        }
    }

    /// A triangle of no area before the move (a corner on the others' line, or on another
    /// corner) has no normal to turn: any move that gives it area passes, whatever the limit.
    #[test]
    fn a_triangle_of_no_area_before_the_move_passes_whatever_the_limit() {
        let mut f = Flips::default();
        let (a, b) = (Vec3::new(2.0, 1.0, 0.0), Vec3::new(4.0, 1.0, 0.0));
        for o in [a, b, Vec3::new(3.0, 1.0, 0.0)] {
            for p in [Vec3::new(3.0, 2.0, 0.0), Vec3::new(3.0, 1.0, -0.5)] {
                for cos in [0.99, 0.5, 0.0, -0.3, -1.0] {
                    assert!(all_ok(&mut f, &[[o, a, b]], p, cos), "o {o}, p {p}, cos {cos}");
                }
            }
        }
    }
}
