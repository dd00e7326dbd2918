//! Bounding spheres: Ritter's (the 2012 method), the exact minimal one (Welzl's algorithm with
//! move-to-front), the 2012 sphere hierarchy and the volume of a union of spheres.
//!
//! - [`ritter`]: two far points give a first diameter, one pass grows the sphere over the
//!   points that stick out. Fast, a few per cent too large.
//! - [`minimal`]: Welzl's algorithm in Gärtner's move-to-front form: a loop over the points that
//!   recurses only when a point is outside, adding it to the support set, so the recursion depth
//!   is at most 4 whatever the number of points (no stack overflow on 100k points). The points are
//!   shuffled with a fixed seed first (expected linear time, deterministic output). Duplicate
//!   and cospherical points are harmless: a point counts as outside only beyond a tolerance of
//!   1e-12 × the points' extent, and a degenerate support set (collinear or coplanar, from
//!   rounding) falls back to the smallest ball of its subsets that holds all of them. The radius
//!   returned is the largest distance from the centre to any point, so every point is inside.
//! - [`SphereTree`]: as in 2012, the triangles whose centroid lies left of the parent sphere's
//!   centre on the level's axis (x, y, z in turn, level 0 on x) go to the left child `2i + 1`, the
//!   rest to the right `2i + 2`; each child's sphere is fitted to its triangles' vertices, by
//!   Ritter or exactly ([`SphereFit`]). The triangle lists are one permutation partitioned in
//!   place, each node a range of it.
//! - [`union_volume`]: the spheres of a level overlap, so their union is measured on a grid of
//!   cell centres over the spheres' joint bbox (which also holds child spheres that stick out of
//!   their parent's). Each grid row (a line along x) asks a 2-D bucket grid of the spheres (over
//!   y, z) for the few spheres it meets, turns them into x intervals, merges them and counts the
//!   grid points inside arithmetically: rows × spheres-per-row, never points × spheres.

use crate::bounds::Aabb;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::progress::{Progress, ProgressStage};
use glam::{DVec3, Vec3};
use serde::{Deserialize, Serialize, Serializer};
use tsify_next::Tsify;

fn ser_dvec3<S: Serializer>(v: &DVec3, s: S) -> std::result::Result<S::Ok, S::Error> {
    [v.x, v.y, v.z].serialize(s)
}

/// A ball: `center` and `radius` in model units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase")]
pub struct Sphere {
    #[serde(serialize_with = "ser_dvec3")]
    #[tsify(type = "[number, number, number]")]
    pub center: DVec3,
    pub radius: f64,
}

impl Sphere {
    pub fn new(center: DVec3, radius: f64) -> Sphere {
        Sphere { center, radius }
    }

    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3)
    }

    pub fn contains(&self, p: DVec3, tolerance: f64) -> bool {
        p.distance(self.center) <= self.radius + tolerance
    }

    /// The sphere's bbox, rounded outward to f32.
    pub fn bbox(&self) -> Aabb {
        let r = DVec3::splat(self.radius);
        let lo = (self.center - r).as_vec3();
        let hi = (self.center + r).as_vec3();
        Aabb::new(
            Vec3::new(lo.x.next_down(), lo.y.next_down(), lo.z.next_down()),
            Vec3::new(hi.x.next_up(), hi.y.next_up(), hi.z.next_up()),
        )
    }
}

/// Ritter's bounding sphere; `None` for no points (no sphere, rather than a radius of −1).
pub fn ritter(points: &[Vec3]) -> Option<Sphere> {
    if points.is_empty() {
        return None;
    }
    let pts = points.iter().map(|p| p.as_dvec3());
    let x = points[0].as_dvec3();
    let far = |from: DVec3| {
        pts.clone()
            .fold((from, -1.0), |best, p| {
                let d = p.distance_squared(from);
                if d > best.1 {
                    (p, d)
                } else {
                    best
                }
            })
            .0
    };
    let y = far(x);
    let z = far(y);
    let mut c = (y + z) * 0.5;
    let mut r = y.distance(z) * 0.5;
    for p in pts.clone() {
        let d = p.distance(c);
        if d > r {
            let nr = (r + d) * 0.5;
            c += (p - c) * ((d - nr) / d);
            r = nr;
        }
    }
    // Rounding in the growth steps may leave an earlier point an ulp outside.
    let r = pts.fold(r, |m, p| m.max(p.distance(c)));
    Some(Sphere::new(c, r))
}

/// The exact minimal bounding sphere (Welzl, move-to-front); `None` for no points.
pub fn minimal(points: &[Vec3]) -> Option<Sphere> {
    minimal_with_support(points).map(|(s, _)| s)
}

/// The exact minimal sphere and the indices (into `points`) of its support: the 1–4 points
/// that define it, all on its surface; `None` for no points.
pub fn minimal_with_support(points: &[Vec3]) -> Option<(Sphere, Vec<usize>)> {
    if points.is_empty() {
        return None;
    }
    let pts: Vec<DVec3> = points.iter().map(|p| p.as_dvec3()).collect();
    let bbox = Aabb::of_points(points.iter().copied());
    let tol = 1e-12 * bbox.diagonal().max(bbox.min.abs().max(bbox.max.abs()).max_element() as f64);
    let mut order: Vec<u32> = (0..pts.len() as u32).collect();
    // Fisher–Yates with a fixed seed (SplitMix64): expected linear time, same answer every run.
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    for i in (1..order.len()).rev() {
        let j = (splitmix(&mut state) % (i as u64 + 1)) as usize;
        order.swap(i, j);
    }
    let mut support = [0u32; 4];
    let ball = mtf(&pts, &mut order, pts.len(), &mut support, 0, tol);
    let center = ball.center;
    let radius = pts.iter().fold(0f64, |m, p| m.max(p.distance(center)));
    let mut ids: Vec<usize> = ball.support.iter().map(|&i| i as usize).collect();
    ids.sort_unstable();
    ids.dedup();
    Some((Sphere::new(center, radius), ids))
}

fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[derive(Clone, Debug)]
struct Ball {
    center: DVec3,
    radius: f64,
    support: Vec<u32>,
}

impl Ball {
    fn outside(&self, p: DVec3, tol: f64) -> bool {
        self.radius < 0.0 || p.distance(self.center) > self.radius + tol
    }
}

/// mb(order[..end], support[..ns]): the smallest ball holding the first `end` points (in the
/// current move-to-front order) with the `ns` support points on its surface.
fn mtf(pts: &[DVec3], order: &mut [u32], end: usize, support: &mut [u32; 4], ns: usize, tol: f64) -> Ball {
    let mut ball = ball_on(pts, &support[..ns], tol);
    if ns == 4 {
        return ball;
    }
    let mut i = 0;
    while i < end {
        let pi = order[i];
        if ball.outside(pts[pi as usize], tol) {
            support[ns] = pi;
            ball = mtf(pts, order, i, support, ns + 1, tol);
            order[..=i].rotate_right(1);
        }
        i += 1;
    }
    ball
}

/// The smallest ball with all of `s` (0–4 points) on its surface; for a degenerate set, the
/// smallest ball of a subset that holds them all.
fn ball_on(pts: &[DVec3], s: &[u32], tol: f64) -> Ball {
    let p = |k: usize| pts[s[k] as usize];
    let exact = match s.len() {
        0 => Some((DVec3::ZERO, -1.0)),
        1 => Some((p(0), 0.0)),
        2 => Some(((p(0) + p(1)) * 0.5, p(0).distance(p(1)) * 0.5)),
        3 => {
            let (a, b) = (p(1) - p(0), p(2) - p(0));
            let n = a.cross(b);
            let n2 = n.length_squared();
            if n2 <= 1e-24 * a.length_squared() * b.length_squared() {
                None
            } else {
                let o = (b * a.length_squared() - a * b.length_squared()).cross(n) / (2.0 * n2);
                Some((p(0) + o, o.length()))
            }
        }
        _ => {
            let (a, b, c) = (p(1) - p(0), p(2) - p(0), p(3) - p(0));
            let det = a.dot(b.cross(c));
            if det.abs() <= 1e-12 * a.length() * b.length() * c.length() {
                None
            } else {
                let o = (b.cross(c) * a.length_squared()
                    + c.cross(a) * b.length_squared()
                    + a.cross(b) * c.length_squared())
                    / (2.0 * det);
                Some((p(0) + o, o.length()))
            }
        }
    };
    if let Some((center, radius)) = exact {
        return Ball { center, radius, support: s.to_vec() };
    }
    // Degenerate: try every proper subset of size ≥ 2, keep the smallest ball holding all.
    let mut best: Option<Ball> = None;
    let n = s.len();
    for mask in 1u32..(1 << n) - 1 {
        if mask.count_ones() < 2 {
            continue;
        }
        let sub: Vec<u32> = (0..n).filter(|k| mask & (1 << k) != 0).map(|k| s[k]).collect();
        let b = ball_on(pts, &sub, tol);
        if s.iter().all(|&q| !b.outside(pts[q as usize], tol * 4.0))
            && best.as_ref().is_none_or(|x| b.radius < x.radius)
        {
            best = Some(b);
        }
    }
    best.unwrap_or_else(|| {
        // Cannot happen for 3 or 4 points (the diametral ball of the farthest pair of collinear
        // points holds them), kept as a safe answer.
        let c = s.iter().map(|&q| pts[q as usize]).sum::<DVec3>() / n as f64;
        let r = s.iter().fold(0f64, |m, &q| m.max(pts[q as usize].distance(c)));
        Ball { center: c, radius: r, support: s.to_vec() }
    })
}

/// Ritter's and the exact sphere of a mesh's vertices (those some triangle uses), and how much
/// larger Ritter's radius is, in per cent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase")]
pub struct BoundingSpheres {
    pub ritter: Sphere,
    pub exact: Sphere,
    pub ritter_excess_percent: f64,
}

/// The vertices some triangle uses, once each, in index order.
pub fn used_points(mesh: &Mesh) -> Vec<Vec3> {
    let mut used = vec![false; mesh.positions().len()];
    for t in mesh.triangles() {
        for &v in t {
            used[v as usize] = true;
        }
    }
    mesh.positions().iter().zip(&used).filter(|(_, &u)| u).map(|(p, _)| *p).collect()
}

/// `None` for a mesh whose triangles use no point (one without triangles).
pub fn bounding_spheres(mesh: &Mesh) -> Option<BoundingSpheres> {
    let pts = used_points(mesh);
    let (r, e) = (ritter(&pts)?, minimal(&pts)?);
    let excess = if e.radius > 0.0 { (r.radius / e.radius - 1.0) * 100.0 } else { 0.0 };
    Some(BoundingSpheres { ritter: r, exact: e, ritter_excess_percent: excess })
}

/// How each node's sphere is fitted to its triangles' vertices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase")]
pub enum SphereFit {
    Ritter,
    Exact,
}

/// The 2012 sphere hierarchy in one implicit array (children of `i` at `2i + 1`, `2i + 2`).
#[derive(Debug, Clone)]
pub struct SphereTree {
    levels: u32,
    fit: SphereFit,
    spheres: Vec<Option<Sphere>>,
    ranges: Vec<(u32, u32)>,
    order: Vec<u32>,
}

impl SphereTree {
    /// Builds the tree; an error for `levels > 12`.
    pub fn build(mesh: &Mesh, levels: u32, fit: SphereFit) -> Result<SphereTree> {
        Self::build_with_progress(mesh, levels, fit, &mut Progress::none())
    }

    /// Stage "sphere levels".
    pub fn build_with_progress(
        mesh: &Mesh,
        levels: u32,
        fit: SphereFit,
        progress: &mut Progress,
    ) -> Result<SphereTree> {
        use crate::bvh::levels::{level_range, node_count, MAX_LEVELS};
        if levels > MAX_LEVELS {
            return Err(Error::InvalidArgument(format!("sphere levels {levels}: expected 0 to {MAX_LEVELS}")));
        }
        let n = node_count(levels);
        let tris = mesh.triangles();
        let centroids: Vec<DVec3> =
            (0..tris.len()).map(|t| mesh.corners(t).iter().map(|p| p.as_dvec3()).sum::<DVec3>() / 3.0).collect();
        let mut order: Vec<u32> = (0..tris.len() as u32).collect();
        let mut ranges = vec![(0u32, 0u32); n];
        let mut spheres: Vec<Option<Sphere>> = vec![None; n];
        let mut stamp = vec![u32::MAX; mesh.positions().len()];
        let mut pts: Vec<Vec3> = Vec::new();
        let mut fit_range = |order: &[u32], node: usize, pts: &mut Vec<Vec3>| -> Option<Sphere> {
            if order.is_empty() {
                return None;
            }
            pts.clear();
            for &t in order {
                for &v in &tris[t as usize] {
                    if stamp[v as usize] != node as u32 {
                        stamp[v as usize] = node as u32;
                        pts.push(mesh.positions()[v as usize]);
                    }
                }
            }
            match fit {
                SphereFit::Ritter => ritter(pts),
                SphereFit::Exact => minimal(pts),
            }
        };
        ranges[0] = (0, tris.len() as u32);
        spheres[0] = fit_range(&order, 0, &mut pts);
        progress.report(ProgressStage::SphereLevels, 0.0)?;
        for level in 0..levels {
            let axis = (level % 3) as usize;
            for i in level_range(level) {
                let (s, e) = ranges[i];
                let Some(parent) = spheres[i] else {
                    ranges[2 * i + 1] = (s, s);
                    ranges[2 * i + 2] = (s, s);
                    continue;
                };
                let c = parent.center[axis];
                let slice = &mut order[s as usize..e as usize];
                // In-place partition: centroids left of the centre first.
                let mut m = 0;
                for k in 0..slice.len() {
                    if centroids[slice[k] as usize][axis] < c {
                        slice.swap(m, k);
                        m += 1;
                    }
                }
                let mid = s + m as u32;
                ranges[2 * i + 1] = (s, mid);
                ranges[2 * i + 2] = (mid, e);
                spheres[2 * i + 1] = fit_range(&order[s as usize..mid as usize], 2 * i + 1, &mut pts);
                spheres[2 * i + 2] = fit_range(&order[mid as usize..e as usize], 2 * i + 2, &mut pts);
            }
            progress.report(ProgressStage::SphereLevels, (level + 1) as f64 / levels as f64)?;
        }
        Ok(SphereTree { levels, fit, spheres, ranges, order })
    }

    /// Bytes the tree holds: node spheres, triangle ranges and the triangle order.
    pub fn heap_bytes(&self) -> usize {
        self.spheres.capacity() * std::mem::size_of::<Option<Sphere>>()
            + self.ranges.capacity() * std::mem::size_of::<(u32, u32)>()
            + self.order.capacity() * 4
    }

    pub fn levels(&self) -> u32 {
        self.levels
    }

    pub fn fit(&self) -> SphereFit {
        self.fit
    }

    pub fn node_sphere(&self, i: usize) -> Option<Sphere> {
        self.spheres[i]
    }

    /// The triangles of node `i` (each triangle is in exactly one node per level).
    pub fn node_triangles(&self, i: usize) -> &[u32] {
        let (s, e) = self.ranges[i];
        &self.order[s as usize..e as usize]
    }

    /// The spheres of a level with their node index (empty nodes left out).
    pub fn level_spheres(&self, level: u32) -> impl Iterator<Item = (usize, Sphere)> + '_ {
        let range = if level <= self.levels { crate::bvh::levels::level_range(level) } else { 0..0 };
        range.filter_map(move |i| self.spheres[i].map(|s| (i, s)))
    }

    /// `[cx, cy, cz, r]` per sphere of a level, for instanced drawing.
    pub fn level_sphere_array(&self, level: u32) -> Vec<f32> {
        let mut out = Vec::new();
        for (_, s) in self.level_spheres(level) {
            out.extend_from_slice(&[s.center.x as f32, s.center.y as f32, s.center.z as f32, s.radius as f32]);
        }
        out
    }
}

/// A grid estimate of the volume of a union of spheres.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase")]
pub struct UnionVolume {
    pub volume: f64,
    /// Grid step (the longest side of the spheres' bbox / resolution).
    pub step: f64,
    pub rows: u64,
    pub points: u64,
    pub inside: u64,
}

/// Counts the grid points (cell centres, step = longest side of the spheres' joint bbox /
/// `resolution`) inside at least one sphere; volume = count × step³. `resolution` 1 to
/// `LIMITS.max_sphere_grid`.
pub fn union_volume(spheres: &[Sphere], resolution: u32) -> Result<UnionVolume> {
    let max = crate::schema::LIMITS.max_sphere_grid;
    if !(1..=max).contains(&resolution) {
        return Err(Error::InvalidArgument(format!("union grid resolution {resolution}: expected 1 to {max}")));
    }
    let spheres: Vec<Sphere> = spheres.iter().copied().filter(|s| s.radius >= 0.0).collect();
    let zero = UnionVolume { volume: 0.0, step: 0.0, rows: 0, points: 0, inside: 0 };
    if spheres.is_empty() {
        return Ok(zero);
    }
    let mut lo = DVec3::INFINITY;
    let mut hi = DVec3::NEG_INFINITY;
    for s in &spheres {
        lo = lo.min(s.center - s.radius);
        hi = hi.max(s.center + s.radius);
    }
    let size = hi - lo;
    let h = size.max_element() / resolution as f64;
    if h <= 0.0 {
        return Ok(zero);
    }
    let counts = (size / h).ceil().max(DVec3::ONE);
    let (nx, ny, nz) = (counts.x as i64, counts.y as i64, counts.z as i64);
    // Grid centred on the bbox.
    let origin = (lo + hi) * 0.5 - counts * h * 0.5;
    // Buckets over (y, z): about 2 per sphere, at most 256 per axis.
    let b = ((spheres.len() as f64).sqrt() * 1.5).ceil().clamp(1.0, 256.0) as usize;
    let (by, bz) = (b.min(ny as usize), b.min(nz as usize));
    let (sy, sz) = (ny as f64 * h / by as f64, nz as f64 * h / bz as f64);
    let cell = |v: f64, o: f64, s: f64, n: usize| (((v - o) / s).floor().max(0.0) as usize).min(n - 1);
    let mut offsets = vec![0u32; by * bz + 1];
    let span = |s: &Sphere| {
        (
            cell(s.center.y - s.radius, origin.y, sy, by),
            cell(s.center.y + s.radius, origin.y, sy, by),
            cell(s.center.z - s.radius, origin.z, sz, bz),
            cell(s.center.z + s.radius, origin.z, sz, bz),
        )
    };
    for s in &spheres {
        let (y0, y1, z0, z1) = span(s);
        for z in z0..=z1 {
            for y in y0..=y1 {
                offsets[z * by + y + 1] += 1;
            }
        }
    }
    for i in 1..offsets.len() {
        offsets[i] += offsets[i - 1];
    }
    let mut fill = offsets.clone();
    let mut items = vec![0u32; *offsets.last().unwrap() as usize];
    for (k, s) in spheres.iter().enumerate() {
        let (y0, y1, z0, z1) = span(s);
        for z in z0..=z1 {
            for y in y0..=y1 {
                let slot = &mut fill[z * by + y];
                items[*slot as usize] = k as u32;
                *slot += 1;
            }
        }
    }
    let mut inside = 0u64;
    let mut intervals: Vec<(f64, f64)> = Vec::new();
    for k in 0..nz {
        let z = origin.z + (k as f64 + 0.5) * h;
        let bzi = cell(z, origin.z, sz, bz);
        for j in 0..ny {
            let y = origin.y + (j as f64 + 0.5) * h;
            let byi = cell(y, origin.y, sy, by);
            let bucket = bzi * by + byi;
            intervals.clear();
            for &si in &items[offsets[bucket] as usize..offsets[bucket + 1] as usize] {
                let s = &spheres[si as usize];
                let d2 = (y - s.center.y).powi(2) + (z - s.center.z).powi(2);
                let r2 = s.radius * s.radius;
                if d2 <= r2 {
                    let w = (r2 - d2).sqrt();
                    intervals.push((s.center.x - w, s.center.x + w));
                }
            }
            intervals.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
            let mut cur: Option<(f64, f64)> = None;
            for &(a, e) in &intervals {
                match &mut cur {
                    Some(c) if a <= c.1 => c.1 = c.1.max(e),
                    _ => {
                        if let Some(c) = cur {
                            inside += count_points(c, origin.x, h, nx);
                        }
                        cur = Some((a, e));
                    }
                }
            }
            if let Some(c) = cur {
                inside += count_points(c, origin.x, h, nx);
            }
        }
    }
    Ok(UnionVolume {
        volume: inside as f64 * h * h * h,
        step: h,
        rows: (ny * nz) as u64,
        points: (nx * ny * nz) as u64,
        inside,
    })
}

/// Grid points `origin + (i + 0.5) h`, `0 ≤ i < n`, inside the closed interval `[a, b]`.
fn count_points((a, b): (f64, f64), origin: f64, h: f64, n: i64) -> u64 {
    let lo = ((a - origin) / h - 0.5).ceil().max(0.0) as i64;
    let hi = (((b - origin) / h - 0.5).floor() as i64).min(n - 1);
    (hi - lo + 1).max(0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube_points() -> Vec<Vec3> {
        (0..8).map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32)).collect()
    }

    /// The smell: no points gave a "sphere" of radius −1 that every caller had to know about.
    #[test]
    fn no_points_no_sphere() {
        assert_eq!(ritter(&[]), None);
        assert_eq!(minimal(&[]), None);
        assert!(minimal_with_support(&[]).is_none());
        assert_eq!(ritter(&[Vec3::ONE]).map(|s| (s.center, s.radius)), Some((DVec3::ONE, 0.0)));
    }

    #[test]
    fn sphere_tree_bad_input_is_an_error_not_a_panic() {
        let m = crate::testing::cube(1.0, Vec3::ZERO);
        for levels in [13, 63, 64, u32::MAX] {
            assert!(matches!(SphereTree::build(&m, levels, SphereFit::Ritter), Err(Error::InvalidArgument(_))));
        }
        // Coordinates near the f32 limit: a tree of finite spheres.
        let p = vec![Vec3::splat(-3.3e38), Vec3::new(3.3e38, -3.3e38, 0.0), Vec3::new(0.0, 3.3e38, 3.3e38)];
        let m = Mesh::new(p, vec![[0, 1, 2]], vec![0], vec![crate::mesh::Part { name: None, color: None }]).unwrap();
        for fit in [SphereFit::Ritter, SphereFit::Exact] {
            let t = SphereTree::build(&m, 12, fit).unwrap();
            assert!(t.level_spheres(12).all(|(_, s)| s.center.is_finite() && s.radius.is_finite()));
        }
    }

    #[test]
    fn cube_spheres_are_half_the_diagonal() {
        let r = ritter(&cube_points()).unwrap();
        let (m, support) = minimal_with_support(&cube_points()).unwrap();
        let want = 3f64.sqrt() / 2.0;
        assert!((r.radius - want).abs() < 1e-12);
        assert!((m.radius - want).abs() < 1e-12);
        assert!(m.center.distance(DVec3::splat(0.5)) < 1e-12);
        assert!((2..=4).contains(&support.len()));
    }

    #[test]
    fn duplicates_and_cospherical_points() {
        // 2,000 points on a circle of radius 2 in z = 1, each repeated: radius 2 exactly.
        let mut p = Vec::new();
        for k in 0..2000 {
            let a = k as f32 * 0.00314159;
            let q = Vec3::new(2.0 * a.cos(), 2.0 * a.sin(), 1.0);
            p.push(q);
            p.push(q);
        }
        // Not a full circle (a ≤ 6.28), so the exact radius is that of the arc's chord span:
        // the arc covers more than a half circle, so the minimal circle is the circle itself.
        let (m, support) = minimal_with_support(&p).unwrap();
        assert!((m.radius - 2.0).abs() < 1e-6, "{}", m.radius);
        assert!((2..=4).contains(&support.len()));
        assert!(m.radius <= ritter(&p).unwrap().radius * (1.0 + 1e-9));
    }

    #[test]
    fn collinear_points() {
        let p: Vec<Vec3> = (0..100).map(|i| Vec3::new(i as f32, 2.0 * i as f32, 0.0)).collect();
        let m = minimal(&p).unwrap();
        let want = (99f64 * 99.0 * 5.0).sqrt() / 2.0;
        assert!((m.radius - want).abs() < 1e-9 * want);
    }

    #[test]
    fn deep_inputs_do_not_overflow_the_stack() {
        // 200,000 points on a sphere: the recursion is bounded by the support size.
        let mut state = 7u64;
        let p: Vec<Vec3> = (0..200_000)
            .map(|_| {
                let u = (splitmix(&mut state) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
                let t = (splitmix(&mut state) >> 11) as f64 / (1u64 << 53) as f64 * std::f64::consts::TAU;
                let s = (1.0 - u * u).sqrt();
                Vec3::new((s * t.cos()) as f32, (s * t.sin()) as f32, u as f32)
            })
            .collect();
        let m = minimal(&p).unwrap();
        assert!(m.radius <= 1.0 + 1e-6 && m.radius > 0.99);
    }

    #[test]
    fn union_of_one_ball_and_of_disjoint_balls() {
        let s = Sphere::new(DVec3::new(1.0, 2.0, 3.0), 0.5);
        let u = union_volume(&[s], 200).unwrap();
        assert!((u.volume / s.volume() - 1.0).abs() < 0.003, "{}", u.volume / s.volume());
        assert_eq!(u.rows, 200 * 200);
        // Two copies: the union is one ball.
        let u2 = union_volume(&[s, s], 200).unwrap();
        assert_eq!(u2.inside, u.inside);
        // Two far apart balls: twice.
        let t = Sphere::new(DVec3::new(11.0, 2.0, 3.0), 0.5);
        let u3 = union_volume(&[s, t], 1000).unwrap();
        assert!((u3.volume / (2.0 * s.volume()) - 1.0).abs() < 0.01, "{}", u3.volume / (2.0 * s.volume()));
    }

    /// At unit size and 50 times larger (a bucket then spans several units of y and z).
    #[test]
    fn union_matches_brute_force_counting() {
        let mut state = 3u64;
        let mut f = || (splitmix(&mut state) >> 11) as f64 / (1u64 << 53) as f64;
        let unit: Vec<Sphere> =
            (0..60).map(|_| Sphere::new(DVec3::new(f() * 4.0, f() * 3.0, f() * 2.0), 0.1 + f() * 0.6)).collect();
        for scale in [1.0, 50.0] {
            let spheres: Vec<Sphere> = unit.iter().map(|s| Sphere::new(s.center * scale, s.radius * scale)).collect();
            union_equals_counting_every_point(&spheres);
        }
    }

    fn union_equals_counting_every_point(spheres: &[Sphere]) {
        let u = union_volume(spheres, 40).unwrap();
        // Same grid, points × spheres.
        let mut lo = DVec3::INFINITY;
        let mut hi = DVec3::NEG_INFINITY;
        for s in spheres {
            lo = lo.min(s.center - s.radius);
            hi = hi.max(s.center + s.radius);
        }
        let h = u.step;
        let counts = ((hi - lo) / h).ceil().max(DVec3::ONE);
        let origin = (lo + hi) * 0.5 - counts * h * 0.5;
        let mut inside = 0;
        for k in 0..counts.z as i64 {
            for j in 0..counts.y as i64 {
                for i in 0..counts.x as i64 {
                    let p = origin + (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * h;
                    inside += spheres.iter().any(|s| p.distance_squared(s.center) <= s.radius * s.radius) as u64;
                }
            }
        }
        assert_eq!(u.inside, inside);
    }

    /// A grid of `n`×`n` quads in z = 0, its corner at `at` (away from the origin, so a centroid
    /// computed at the wrong scale lands on the wrong side of every split).
    fn offset_grid(n: u32, at: Vec3) -> Mesh {
        let mut p = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                p.push(at + Vec3::new(i as f32, j as f32, 0.3 * ((i * 7 + j * 3) % 5) as f32));
            }
        }
        let id = |i: u32, j: u32| j * (n + 1) + i;
        let mut t = Vec::new();
        for j in 0..n {
            for i in 0..n {
                t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
                t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        crate::testing::single_part(p, t)
    }

    /// The split rule: a node's triangles go to its first child when their centroid lies below
    /// the node sphere's centre on the level's axis (x, y, z in turn), else to the second; each
    /// level holds every triangle once; each node's sphere contains its triangles.
    #[test]
    fn sphere_tree_children_split_at_the_parent_centre_by_centroid() {
        let m = offset_grid(12, Vec3::new(40.0, -25.0, 7.0));
        let levels = 5;
        let tree = SphereTree::build(&m, levels, SphereFit::Ritter).unwrap();
        let centroid = |t: u32| m.corners(t as usize).iter().map(|p| p.as_dvec3()).sum::<DVec3>() / 3.0;
        let mut split_both_ways = 0;
        for level in 0..=levels {
            let mut seen = vec![0u32; m.triangles().len()];
            for i in crate::bvh::levels::level_range(level) {
                for &t in tree.node_triangles(i) {
                    seen[t as usize] += 1;
                }
                if let Some(s) = tree.node_sphere(i) {
                    for &t in tree.node_triangles(i) {
                        for c in m.corners(t as usize) {
                            assert!(c.as_dvec3().distance(s.center) <= s.radius * (1.0 + 1e-9) + 1e-9);
                        }
                    }
                }
                if level == levels {
                    continue;
                }
                let Some(parent) = tree.node_sphere(i) else { continue };
                let axis = (level % 3) as usize;
                let (left, right) = (tree.node_triangles(2 * i + 1), tree.node_triangles(2 * i + 2));
                assert!(left.iter().all(|&t| centroid(t)[axis] < parent.center[axis]), "node {i}");
                assert!(right.iter().all(|&t| centroid(t)[axis] >= parent.center[axis]), "node {i}");
                if !left.is_empty() && !right.is_empty() {
                    split_both_ways += 1;
                }
            }
            assert!(seen.iter().all(|&k| k == 1), "level {level}: every triangle exactly once");
        }
        assert!(split_both_ways >= 10, "the grid is cut, not passed whole to one side ({split_both_ways})");
        // A centroid exactly on the centre is not left of it: the isosceles triangle's centroid
        // and circumcentre share x = 0.5 (both exact in f64).
        let tri = crate::testing::single_part(vec![Vec3::ZERO, Vec3::X, Vec3::new(0.5, 1.0, 0.0)], vec![[0, 1, 2]]);
        let t = SphereTree::build(&tri, 1, SphereFit::Exact).unwrap();
        assert_eq!(t.node_sphere(0).unwrap().center.x, 0.5);
        assert_eq!((t.node_triangles(1), t.node_triangles(2)), (&[][..], &[0][..]));
    }

    /// The union grid's counts: one sphere of radius 1 at resolution r is an r × r × r grid of
    /// cell centres (r² rows), and the inside count matches a direct test of every point.
    #[test]
    fn union_grid_counts_are_the_grid_it_samples() {
        let s = Sphere { center: DVec3::new(3.0, -2.0, 5.0), radius: 1.0 };
        for r in [1u32, 2, 7, 16] {
            let u = union_volume(&[s], r).unwrap();
            let r64 = r as u64;
            assert_eq!((u.points, u.rows), (r64 * r64 * r64, r64 * r64), "resolution {r}");
            assert!((u.step - 2.0 / r as f64).abs() < 1e-12);
            let mut inside = 0;
            for k in 0..r {
                for j in 0..r {
                    for i in 0..r {
                        let p = s.center - 1.0 + (DVec3::new(i as f64, j as f64, k as f64) + 0.5) * u.step;
                        if p.distance_squared(s.center) <= 1.0 {
                            inside += 1;
                        }
                    }
                }
            }
            assert_eq!(u.inside, inside, "resolution {r}");
        }
    }

    /// Within `tolerance` of the surface counts as inside, and no farther.
    #[test]
    fn contains_is_the_closed_ball_grown_by_the_tolerance() {
        let s = Sphere::new(DVec3::new(1.0, 2.0, 3.0), 2.0);
        let at = |d: f64| s.center + DVec3::new(0.0, d, 0.0);
        assert!(s.contains(s.center, 0.0) && s.contains(at(2.0), 0.0));
        assert!(!s.contains(at(2.0 + 1e-9), 0.0));
        assert!(s.contains(at(2.0005), 1e-3));
        assert!(!s.contains(at(2.002), 1e-3));
    }

    /// The f32 box holds the f64 ball (rounded outward) and is no more than a few f32 steps wider.
    #[test]
    fn bbox_holds_the_ball_and_is_a_few_f32_steps_wider() {
        let s = Sphere::new(DVec3::new(1.1, -2.3, 3.7), 0.7);
        let b = s.bbox();
        for k in 0..3 {
            let (lo, hi) = (s.center[k] - s.radius, s.center[k] + s.radius);
            let (bl, bh) = (b.min[k] as f64, b.max[k] as f64);
            assert!(bl <= lo && bh >= hi, "axis {k}: [{bl}, {bh}] against [{lo}, {hi}]");
            let step = |v: f64| (v as f32).abs().next_up() as f64 - (v as f32).abs() as f64;
            assert!(lo - bl <= 2.0 * step(lo) && bh - hi <= 2.0 * step(hi), "axis {k}");
        }
    }

    /// Scaling by a power of two is exact in floating point, and both spheres are defined by
    /// the points alone (the exact one's tolerance is relative to their extent), so the sphere
    /// of scaled points is the scaled sphere bit for bit; the far-point searches of Ritter's
    /// first diameter must not depend on the spread either (a seed distance of +1 instead of −1
    /// skips them below unit spread).
    #[test]
    fn both_spheres_are_exactly_scale_free_under_powers_of_two() {
        let mut state = 11u64;
        let mut f = || ((splitmix(&mut state) >> 40) as f32 / (1u64 << 24) as f32) * 0.9;
        let mut p: Vec<Vec3> = (0..300).map(|_| Vec3::new(f(), f(), f())).collect();
        // And a cospherical ring, where the tolerance decides which points count as outside.
        p.extend((0..64).map(|k| {
            let a = k as f32 * std::f32::consts::TAU / 64.0;
            Vec3::new(0.45 + 0.5 * a.cos(), 0.45 + 0.5 * a.sin(), 0.45)
        }));
        // And a tetrahedron round its circumcentre: a support of four.
        let tetra = [[0.1, 0.0, 1.0], [0.94, 0.05, -0.34], [-0.5, 0.8, -0.3], [-0.45, -0.8, -0.36]];
        let tetra: Vec<Vec3> = tetra.iter().map(|&c| Vec3::from_array(c)).collect();
        assert_eq!(minimal_with_support(&tetra).unwrap().1.len(), 4);
        for p in [p, tetra] {
            let (r, e) = (ritter(&p).unwrap(), minimal_with_support(&p).unwrap());
            for k in [-30, -20, -6, 4, 20, 30] {
                let scale = 2f32.powi(k);
                let q: Vec<Vec3> = p.iter().map(|&v| v * scale).collect();
                let s = scale as f64;
                let rq = ritter(&q).unwrap();
                assert_eq!((rq.center, rq.radius), (r.center * s, r.radius * s), "Ritter 2^{k}");
                let (eq, support) = minimal_with_support(&q).unwrap();
                assert_eq!((eq.center, eq.radius, &support), (e.0.center * s, e.0.radius * s, &e.1), "exact 2^{k}");
            }
        }
    }

    /// Ritter's growth step: a point outside moves the sphere just enough to reach it, so the
    /// grown sphere is tangent inside to the one before and passes through the point. Three
    /// points: the first diameter is the farthest pair from the first point, the third grows it.
    #[test]
    fn ritters_growth_step_reaches_the_point_and_keeps_the_old_sphere_inside() {
        let (a, b, p) = (Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.2, 3.0, 0.5));
        // From a, p is farthest (d² 10.69 against 4); from p, a (10.69 against 9.89).
        let (a64, p64) = (a.as_dvec3(), p.as_dvec3());
        let old = Sphere::new((a64 + p64) * 0.5, a64.distance(p64) * 0.5);
        let s = ritter(&[a, b, p]).unwrap();
        assert!(b.as_dvec3().distance(old.center) > old.radius, "b is outside the first sphere");
        assert!((s.center.distance(b.as_dvec3()) - s.radius).abs() < 1e-12, "{s:?}");
        assert!((s.center.distance(old.center) + old.radius - s.radius).abs() < 1e-12, "{s:?}");
        // Equally far points: the first in input order, so a mirror-symmetric input gives the
        // same sphere every time (p is as far from a as from b; a comes first).
        let p = Vec3::new(0.0, 3.0, 0.0);
        assert!(ritter(&[a, b, p]).unwrap().center.x < 0.0);
        assert!(ritter(&[b, a, p]).unwrap().center.x > 0.0);
    }

    /// All points at the origin make the tolerance 0: a point on the ball must still count as
    /// inside, or every duplicate recurses to the full support (quartic in the point count).
    #[test]
    fn points_all_at_the_origin_are_a_ball_of_radius_zero() {
        let (s, support) = minimal_with_support(&vec![Vec3::ZERO; 20_000]).unwrap();
        assert_eq!((s.center, s.radius, support.len()), (DVec3::ZERO, 0.0, 1));
    }

    /// A degenerate support set (collinear or coplanar by rounding) falls back to the smallest
    /// ball of a proper subset that holds every point. Called directly: exact inputs never get
    /// there (a collinear set never needs three support points, nor a coplanar one four).
    #[test]
    fn degenerate_support_sets_fall_back_to_the_smallest_subset_ball() {
        let tol = 1e-12;
        // Collinear, the middle point off centre: the outer pair's diametral ball.
        let line = [DVec3::ZERO, DVec3::new(0.3, 0.6, 0.0), DVec3::new(1.0, 2.0, 0.0)];
        let b = ball_on(&line, &[0, 1, 2], tol);
        assert!(b.center.distance(DVec3::new(0.5, 1.0, 0.0)) < 1e-15, "{b:?}");
        assert!((b.radius - 5f64.sqrt() / 2.0).abs() < 1e-15, "{b:?}");
        // Four in a plane: the circumcircle of the equilateral 1, 2, 3 (radius 1) holds point 0,
        // and so does the larger circle through 0, 1, 2, the first subset tried.
        let h = 3f64.sqrt() / 2.0;
        let (c, p1) = (DVec3::new(-0.1, -0.2 * h, 0.0), DVec3::X);
        let p0 = c + DVec3::new(0.5, h, 0.0) * p1.distance(c);
        let quad = [p0, p1, DVec3::new(-0.5, h, 0.0), DVec3::new(-0.5, -h, 0.0)];
        let first = ball_on(&quad, &[0, 1, 2], tol);
        assert!(first.radius > 1.1 && quad.iter().all(|&q| !first.outside(q, tol)), "{first:?}");
        let b = ball_on(&quad, &[0, 1, 2, 3], tol);
        assert!(b.center.length() < 1e-12 && (b.radius - 1.0).abs() < 1e-12, "{b:?}");
        // A point beyond the pair by 1 tolerance is inside it (subsets hold the points within 4):
        // the pair's ball, not the larger one through that point.
        let past = [DVec3::ZERO, DVec3::new(1.001, 0.0, 0.0), DVec3::X];
        let b = ball_on(&past, &[0, 1, 2], 1e-3);
        assert_eq!((b.center, b.radius), (DVec3::new(0.5, 0.0, 0.0), 0.5), "{b:?}");
        // One point three times: a ball of radius 0 on it.
        let b = ball_on(&[DVec3::ONE; 3], &[0, 1, 2], tol);
        assert_eq!((b.center, b.radius), (DVec3::ONE, 0.0));
    }

    /// The spheres are of the vertices the triangles use (an unused vertex far away changes
    /// nothing), and the excess is Ritter's radius over the exact one, in per cent; a mesh of
    /// one point has an exact radius of 0 and no excess rather than a division by zero.
    #[test]
    fn bounding_spheres_of_the_used_vertices_and_ritters_excess() {
        let m = offset_grid(6, Vec3::new(2.0, 1.0, -3.0));
        let mut p = m.positions().to_vec();
        p.push(Vec3::splat(500.0));
        let with_unused = crate::testing::single_part(p, m.triangles().to_vec());
        assert_eq!(used_points(&with_unused), m.positions().to_vec());
        let b = bounding_spheres(&with_unused).unwrap();
        assert_eq!(b.exact, minimal(m.positions()).unwrap());
        assert_eq!(b.ritter, ritter(m.positions()).unwrap());
        assert!(b.ritter.radius > b.exact.radius * 1.001, "{b:?}");
        assert_eq!(b.ritter_excess_percent, (b.ritter.radius / b.exact.radius - 1.0) * 100.0);
        let point = crate::testing::single_part(vec![Vec3::ONE; 3], vec![[0, 1, 2]]);
        let b = bounding_spheres(&point).unwrap();
        assert_eq!((b.exact.radius, b.ritter.radius, b.ritter_excess_percent), (0.0, 0.0, 0.0));
    }

    /// What the tree says of itself: its depth and fit, its bytes (the node spheres and ranges
    /// of 2^(L+1) − 1 nodes, one index per triangle), each level's spheres as `[cx, cy, cz, r]`
    /// in f32, nothing past its depth, and progress 0, 1/L, …, 1 by level.
    #[test]
    fn sphere_tree_reports_its_shape_bytes_and_progress() {
        let m = offset_grid(5, Vec3::new(-4.0, 9.0, 1.0));
        let levels = 4;
        let mut seen = Vec::new();
        let mut cb = |stage: ProgressStage, f: f64| {
            assert_eq!(stage, ProgressStage::SphereLevels);
            seen.push(f);
            true
        };
        let t = SphereTree::build_with_progress(&m, levels, SphereFit::Exact, &mut Progress::new(&mut cb)).unwrap();
        assert_eq!(seen, [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!((t.levels(), t.fit()), (levels, SphereFit::Exact));
        let nodes = 31;
        let want = nodes * (std::mem::size_of::<Option<Sphere>>() + 8) + m.triangles().len() * 4;
        assert_eq!(t.heap_bytes(), want);
        for level in 0..=levels {
            let spheres: Vec<Sphere> = t.level_spheres(level).map(|(_, s)| s).collect();
            assert!(!spheres.is_empty());
            let want: Vec<f32> = spheres
                .iter()
                .flat_map(|s| [s.center.x as f32, s.center.y as f32, s.center.z as f32, s.radius as f32])
                .collect();
            assert_eq!(t.level_sphere_array(level), want, "level {level}");
        }
        assert_eq!(t.level_spheres(levels + 1).count(), 0);
        assert!(t.level_sphere_array(levels + 1).is_empty());
        let r = SphereTree::build(&m, 2, SphereFit::Ritter).unwrap();
        assert_eq!((r.levels(), r.fit()), (2, SphereFit::Ritter));
    }
}
