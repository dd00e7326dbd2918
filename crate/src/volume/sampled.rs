//! The 2012 sampled volume: a grid of cell centres with step `h` over the model's bbox; a
//! point is inside when a ray from it to infinity crosses the surface an odd number of times;
//! volume = points inside × h³.
//!
//! Cost: the points of one grid row (a line along the bbox's longest axis) share one line, so
//! the sampler casts **one** line per row through the BVH ([`Bvh::line_crossings`]: every
//! crossing of the whole line, decided with exact, symbolically perturbed signs so lines
//! through edges and vertices count consistently), sorts the crossings and counts the row's
//! points between crossings 2m and 2m + 1 arithmetically. The cost is rows × (log n + the
//! row's crossings), independent of the number of points per row; the
//! [`SampledVolume::line_queries`] field and a test pin that to `rows`.
//!
//! The grid is centred on the bbox: `ceil(size / h)` cells per axis (at least one), so it
//! covers the bbox and every point outside the bbox is outside the surface anyway.
//!
//! **Parts.** When every part (`o`/`g` group) is a closed surface of its own, parity is taken
//! per part and the inside counts are summed: that is what the exact (divergence) volume
//! measures, which adds the parts' volumes even where they overlap (`car.obj`'s parts do).
//! `union_volume` counts a point once when it is inside any part (the space the model fills).
//! Otherwise (one part, or parts that are open pieces of one closed surface) parity is taken
//! over the whole surface and the two numbers are equal.
//!
//! Parity is only a volume for a closed surface. For one with boundary edges the count is
//! still returned, with `parity_valid = false` and a `warning` the UI can show; rows crossed an
//! odd number of times (`odd_rows`, a sign of an open surface) count their last crossing as
//! leading inside to the end of the row.

use crate::bvh::Bvh;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::progress::{Progress, ProgressStage};
use crate::topology::Topology;
use glam::DVec3;
use serde::Serialize;
use tsify_next::Tsify;

/// More rows than this (2048²) is refused: a step that fine takes minutes.
pub const MAX_ROWS: u64 = 1 << 22;
/// Planes of rows per `par::map` item, and items per wave (between progress reports).
const PLANES: usize = 4;
const WAVE: usize = 16;

/// Whatever answers "all crossings of this whole line": the BVH, or a counting wrapper in tests.
pub trait LineQuery: Sync {
    /// Pushes (t, triangle) for every crossing of `origin + t·dir`, t over all reals, unsorted.
    fn line_crossings(&self, mesh: &Mesh, origin: DVec3, dir: DVec3, out: &mut Vec<(f64, u32)>);
}

impl LineQuery for Bvh {
    fn line_crossings(&self, mesh: &Mesh, origin: DVec3, dir: DVec3, out: &mut Vec<(f64, u32)>) {
        Bvh::line_crossings(self, mesh, origin, dir, out)
    }
}

/// One sampled volume.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[tsify(missing_as_null)]
#[serde(rename_all = "camelCase")]
pub struct SampledVolume {
    /// points_inside × step³ (model units³): comparable to the exact volume.
    pub volume: f64,
    /// union_points_inside × step³: the space inside at least one part.
    pub union_volume: f64,
    pub step: f64,
    /// Grid points per axis (x, y, z).
    pub grid: [u32; 3],
    /// The axis the rows run along (0, 1, 2: the bbox's longest).
    pub row_axis: u32,
    pub rows: u64,
    pub points: u64,
    /// Σ over parity groups (parts, or the whole surface) of the points inside.
    pub points_inside: u64,
    /// Points inside at least one group.
    pub union_points_inside: u64,
    /// True when parity was taken per part (every part closed, more than one part).
    pub per_part: bool,
    /// Line queries made through the BVH: equals `rows`.
    pub line_queries: u64,
    /// Rows whose line crossed the surface an odd number of times (0 for a closed surface).
    pub odd_rows: u64,
    /// False when the surface has boundary edges: parity then says nothing about inside.
    pub parity_valid: bool,
    pub warning: Option<String>,
}

/// Sampled volume at step `h` (model units). Stage "sampled volume".
pub fn sampled_volume(mesh: &Mesh, bvh: &impl LineQuery, step: f64, progress: &mut Progress) -> Result<SampledVolume> {
    let topo = Topology::of(mesh);
    let per_part = parts_are_closed(mesh);
    sample(mesh, bvh, step, &topo, per_part, progress)
}

/// Steps for the convergence chart: the bbox's longest side / each of
/// `DEFAULTS.sampling.convergence_divisors` (16 … 256).
pub fn default_steps(mesh: &Mesh) -> Vec<f64> {
    let side = mesh.bbox().size().max_element();
    crate::schema::DEFAULTS.sampling.convergence_divisors.iter().map(|d| side / d).collect()
}

/// One sampled volume per step (for the convergence chart), coarse to fine as given.
pub fn convergence(
    mesh: &Mesh,
    bvh: &impl LineQuery,
    steps: &[f64],
    progress: &mut Progress,
) -> Result<Vec<SampledVolume>> {
    let topo = Topology::of(mesh);
    let per_part = parts_are_closed(mesh);
    steps.iter().map(|&h| sample(mesh, bvh, h, &topo, per_part, progress)).collect()
}

/// More than one part, and no edge used by a single triangle of its part.
pub fn parts_are_closed(mesh: &Mesh) -> bool {
    let parts = mesh.triangle_parts();
    if mesh.triangles().is_empty() || parts.iter().all(|&p| p == parts[0]) {
        return false;
    }
    let mut keys: Vec<(u32, u64)> = Vec::with_capacity(mesh.triangles().len() * 3);
    for (t, &part) in mesh.triangles().iter().zip(parts) {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            if a != b {
                let (lo, hi) = if a < b { (a, b) } else { (b, a) };
                keys.push((part, (lo as u64) << 32 | hi as u64));
            }
        }
    }
    keys.sort_unstable();
    let mut i = 0;
    while i < keys.len() {
        let mut j = i + 1;
        while j < keys.len() && keys[j] == keys[i] {
            j += 1;
        }
        if j - i == 1 {
            return false;
        }
        i = j;
    }
    true
}

fn sample(
    mesh: &Mesh,
    bvh: &impl LineQuery,
    h: f64,
    topo: &Topology,
    per_part: bool,
    progress: &mut Progress,
) -> Result<SampledVolume> {
    if !(h.is_finite() && h > 0.0) {
        return Err(Error::InvalidArgument(format!("sampling step {h}: expected a positive number")));
    }
    let bbox = mesh.bbox();
    let parity_valid = topo.is_closed();
    let warning = if parity_valid {
        None
    } else if mesh.triangles().is_empty() {
        Some("no triangles: nothing encloses a volume".to_string())
    } else {
        Some(format!(
            "open surface ({} boundary edges): ray parity does not tell inside from outside, the sampled number is not a volume",
            topo.boundary_edges
        ))
    };
    let empty = |grid| SampledVolume {
        volume: 0.0,
        union_volume: 0.0,
        step: h,
        grid,
        row_axis: 0,
        rows: 0,
        points: 0,
        points_inside: 0,
        union_points_inside: 0,
        per_part,
        line_queries: 0,
        odd_rows: 0,
        parity_valid,
        warning: warning.clone(),
    };
    if bbox.is_empty() {
        return Ok(empty([0; 3]));
    }
    let size = bbox.size();
    let counts = (size / h).ceil().max(DVec3::ONE);
    if counts.max_element() > 1e9 {
        return Err(Error::InvalidArgument(format!(
            "sampling step {h} is too fine for a model of size {:.3e}",
            size.max_element()
        )));
    }
    let n = [counts.x as u64, counts.y as u64, counts.z as u64];
    let a = bbox.longest_axis();
    let (b, c) = ((a + 1) % 3, (a + 2) % 3);
    let rows = n[b] * n[c];
    if rows > MAX_ROWS {
        return Err(Error::InvalidArgument(format!(
            "sampling step {h} gives {rows} rows (at most {MAX_ROWS}); use a step of at least {:.3e}",
            (size[b] * size[c] / MAX_ROWS as f64).sqrt()
        )));
    }
    let origin = bbox.center() - counts * h * 0.5;
    let mut dir = DVec3::ZERO;
    dir[a] = 1.0;
    let na = n[a] as i64;
    let parts = mesh.triangle_parts();
    // Points i (at t = (i + 0.5) h) with lo < t ≤ hi.
    let count = |lo: f64, hi: f64| -> u64 {
        let a = ((lo / h - 0.5).floor() + 1.0).max(0.0);
        let b = (hi / h - 0.5).floor().min((na - 1) as f64);
        if b >= a {
            (b - a) as u64 + 1
        } else {
            0
        }
    };
    // The rows of some planes k (all j): (inside, union inside, odd rows, queries). Counts
    // are integers, so the planes' sums do not depend on the order they are added in.
    let planes = |ks: std::ops::Range<usize>| -> [u64; 4] {
        let mut crossings: Vec<(f64, u32)> = Vec::new();
        let mut ts: Vec<(u32, f64)> = Vec::new();
        let mut spans: Vec<(f64, f64)> = Vec::new();
        let (mut inside, mut union_inside, mut odd_rows, mut queries) = (0u64, 0u64, 0u64, 0u64);
        for k in ks {
            for j in 0..n[b] {
                let mut o = origin;
                o[b] += (j as f64 + 0.5) * h;
                o[c] += (k as f64 + 0.5) * h;
                crossings.clear();
                bvh.line_crossings(mesh, o, dir, &mut crossings);
                queries += 1;
                ts.clear();
                ts.extend(crossings.iter().map(|&(t, tri)| (if per_part { parts[tri as usize] } else { 0 }, t)));
                ts.sort_unstable_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
                // Per group, a point is inside when an odd number of the group's crossings lie
                // before it: t_2m < t ≤ t_2m+1.
                spans.clear();
                let mut odd = false;
                let mut g = 0;
                while g < ts.len() {
                    let mut e = g;
                    while e < ts.len() && ts[e].0 == ts[g].0 {
                        e += 1;
                    }
                    let group = &ts[g..e];
                    for pair in group.chunks(2) {
                        let hi = if pair.len() == 2 { pair[1].1 } else { f64::INFINITY };
                        odd |= pair.len() == 1;
                        inside += count(pair[0].1, hi);
                        spans.push((pair[0].1, hi));
                    }
                    g = e;
                }
                odd_rows += odd as u64;
                if per_part {
                    spans.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
                    let mut cur: Option<(f64, f64)> = None;
                    for &(a, b) in &spans {
                        match &mut cur {
                            Some(c) if a <= c.1 => c.1 = c.1.max(b),
                            _ => {
                                if let Some(c) = cur {
                                    union_inside += count(c.0, c.1);
                                }
                                cur = Some((a, b));
                            }
                        }
                    }
                    if let Some(c) = cur {
                        union_inside += count(c.0, c.1);
                    }
                }
            }
        }
        [inside, union_inside, odd_rows, queries]
    };
    // Pieces of PLANES planes through `par::map`, a wave of them between progress reports.
    let (mut inside, mut union_inside, mut odd_rows, mut queries) = (0u64, 0u64, 0u64, 0u64);
    progress.report(ProgressStage::SampledVolume, 0.0)?;
    let pieces = crate::par::ranges(n[c] as usize, PLANES);
    for wave in pieces.chunks(WAVE) {
        for [i, u, o, q] in crate::par::map(wave.to_vec(), planes) {
            (inside, union_inside, odd_rows, queries) = (inside + i, union_inside + u, odd_rows + o, queries + q);
        }
        let done = wave.last().map_or(0, |r| r.end);
        progress.report(ProgressStage::SampledVolume, done as f64 / n[c] as f64)?;
    }
    progress.report(ProgressStage::SampledVolume, 1.0)?;
    if !per_part {
        union_inside = inside;
    }
    Ok(SampledVolume {
        volume: inside as f64 * h * h * h,
        union_volume: union_inside as f64 * h * h * h,
        step: h,
        grid: [n[0] as u32, n[1] as u32, n[2] as u32],
        row_axis: a as u32,
        rows,
        points: rows * n[a],
        points_inside: inside,
        union_points_inside: union_inside,
        per_part,
        line_queries: queries,
        odd_rows,
        parity_valid,
        warning,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Part;
    use glam::Vec3;
    use std::sync::atomic::{AtomicU64, Ordering};

    fn cube(scale: f32) -> Mesh {
        crate::testing::cube(scale, Vec3::ZERO)
    }

    struct Counting<'a>(&'a Bvh, AtomicU64);
    impl LineQuery for Counting<'_> {
        fn line_crossings(&self, mesh: &Mesh, origin: DVec3, dir: DVec3, out: &mut Vec<(f64, u32)>) {
            self.1.fetch_add(1, Ordering::Relaxed);
            self.0.line_crossings(mesh, origin, dir, out)
        }
    }

    #[test]
    fn cube_is_exact_even_with_rows_through_edges() {
        // A cube of side 8, step 1: rows at 0.5, 1.5, … 7.5 (exact in binary); the rows with
        // y + z = 8 run exactly through the diagonal edges of the x = 0 and x = 8 faces, and
        // count once per face thanks to the BVH's perturbed signs.
        let m = cube(8.0);
        let bvh = Bvh::build(&m);
        let counter = Counting(&bvh, AtomicU64::new(0));
        let v = sampled_volume(&m, &counter, 1.0, &mut Progress::none()).unwrap();
        assert_eq!(v.grid, [8, 8, 8]);
        assert_eq!(v.points_inside, 512);
        assert_eq!(v.volume, 512.0);
        assert_eq!(v.odd_rows, 0);
        assert!(v.parity_valid && v.warning.is_none());
        // One query per row, not per point.
        assert_eq!(v.rows, 64);
        assert_eq!(counter.1.load(Ordering::Relaxed), 64);
        assert_eq!(v.line_queries, 64);
        assert_eq!(v.points, 512);
    }

    #[test]
    fn coarse_steps_count_the_centres() {
        // The grid is centred on the bbox: step 0.4 gives 3 cells per axis, centres at 0.1,
        // 0.5, 0.9; step 0.3 gives 4, at 0.05 … 0.95: all inside.
        let m = cube(1.0);
        let bvh = Bvh::build(&m);
        let v = sampled_volume(&m, &bvh, 0.4, &mut Progress::none()).unwrap();
        assert_eq!(v.grid, [3, 3, 3]);
        assert_eq!(v.points_inside, 27);
        let v = sampled_volume(&m, &bvh, 0.3, &mut Progress::none()).unwrap();
        assert_eq!(v.points_inside, 64);
        assert!((v.volume - 64.0 * 0.027).abs() < 1e-12);
    }

    #[test]
    fn overlapping_closed_parts_sum_like_the_exact_volume() {
        // Two cubes of side 8 as two parts, the second moved by 4 along x: they share a
        // 4×8×8 block. Σ parts = 1024 (what the divergence theorem gives), union = 768.
        let a = cube(8.0);
        let mut p = a.positions().to_vec();
        p.extend(a.positions().iter().map(|q| *q + Vec3::new(4.0, 0.0, 0.0)));
        let mut t = a.triangles().to_vec();
        t.extend(a.triangles().iter().map(|f| f.map(|v| v + 8)));
        let parts = vec![Part { name: None, color: None }; 2];
        let m = Mesh::new(p, t, [vec![0; 12], vec![1; 12]].concat(), parts).unwrap();
        assert!(parts_are_closed(&m));
        let bvh = Bvh::build(&m);
        let v = sampled_volume(&m, &bvh, 1.0, &mut Progress::none()).unwrap();
        assert!(v.per_part);
        assert_eq!(v.volume, 1024.0);
        assert_eq!(v.union_volume, 768.0);
        assert_eq!(v.odd_rows, 0);
        // One part only: plain parity over the whole surface, union = volume.
        let v = sampled_volume(&cube(8.0), &Bvh::build(&cube(8.0)), 1.0, &mut Progress::none()).unwrap();
        assert!(!v.per_part);
        assert_eq!(v.union_volume, v.volume);
    }

    #[test]
    fn open_surface_is_flagged() {
        let mut m = cube(1.0);
        let p = m.positions().to_vec();
        let t = m.triangles()[..10].to_vec();
        m = Mesh::new(p, t, vec![0; 10], vec![Part { name: None, color: None }]).unwrap();
        let bvh = Bvh::build(&m);
        let v = sampled_volume(&m, &bvh, 0.1, &mut Progress::none()).unwrap();
        assert!(!v.parity_valid);
        assert!(v.warning.unwrap().contains("open surface"));
        assert!(v.odd_rows > 0);
    }

    #[test]
    fn bad_steps_are_errors() {
        let m = cube(1.0);
        let bvh = Bvh::build(&m);
        for h in [0.0, -1.0, f64::NAN, 1e-5] {
            assert!(
                matches!(sampled_volume(&m, &bvh, h, &mut Progress::none()), Err(Error::InvalidArgument(_))),
                "{h}"
            );
        }
    }

    /// The box [0, size] as one closed part (a cube scaled per axis).
    fn boxed(size: Vec3) -> Mesh {
        let c = cube(1.0);
        crate::testing::single_part(c.positions().iter().map(|p| *p * size).collect(), c.triangles().to_vec())
    }

    /// `a` as part 0 and `b` as part 1 of one mesh.
    fn two_parts(a: &Mesh, b: &Mesh) -> Mesh {
        let mut p = a.positions().to_vec();
        p.extend_from_slice(b.positions());
        let n = a.positions().len() as u32;
        let mut t = a.triangles().to_vec();
        t.extend(b.triangles().iter().map(|f| f.map(|v| v + n)));
        let parts = [vec![0; a.triangles().len()], vec![1; b.triangles().len()]].concat();
        Mesh::new(p, t, parts, vec![Part { name: None, color: None }; 2]).unwrap()
    }

    /// Lines that cross nothing: the grid's bookkeeping without the queries' cost.
    struct NoCrossings;
    impl LineQuery for NoCrossings {
        fn line_crossings(&self, _: &Mesh, _: DVec3, _: DVec3, _: &mut Vec<(f64, u32)>) {}
    }

    fn error_text(r: Result<SampledVolume>) -> String {
        match r {
            Err(Error::InvalidArgument(s)) => s,
            other => panic!("expected an invalid argument, got {other:?}"),
        }
    }

    #[test]
    fn rows_run_along_the_longest_side_whichever_axis_it_is() {
        // Boxes with x, y, z longest: the rows run along it, one per cell of the other two.
        for (size, axis) in
            [(Vec3::new(8.0, 2.0, 4.0), 0), (Vec3::new(2.0, 8.0, 4.0), 1), (Vec3::new(2.0, 4.0, 8.0), 2)]
        {
            let m = boxed(size);
            let bvh = Bvh::build(&m);
            let counter = Counting(&bvh, AtomicU64::new(0));
            let v = sampled_volume(&m, &counter, 1.0, &mut Progress::none()).unwrap();
            assert_eq!(v.grid, [size.x as u32, size.y as u32, size.z as u32], "{size}");
            assert_eq!(v.row_axis, axis, "{size}");
            assert_eq!((v.rows, v.points, v.points_inside), (8, 64, 64), "{size}");
            assert_eq!(counter.1.load(Ordering::Relaxed), 8, "{size}");
            assert_eq!((v.volume, v.union_volume, v.odd_rows), (64.0, 64.0, 0), "{size}");
        }
    }

    #[test]
    fn rows_up_to_the_limit_are_sampled_and_one_more_is_refused() {
        // 2048 × 2048 rows is the limit itself; 2049 × 2049 is refused with the step that fits.
        let m = cube(2048.0);
        let v = sampled_volume(&m, &NoCrossings, 1.0, &mut Progress::none()).unwrap();
        assert_eq!((v.rows, v.line_queries, v.points_inside), (MAX_ROWS, MAX_ROWS, 0));
        let e = error_text(sampled_volume(&m, &NoCrossings, 2048.0 / 2048.5, &mut Progress::none()));
        assert!(e.contains("gives 4198401 rows") && e.contains("use a step of at least 1.000e0"), "{e}");
    }

    #[test]
    fn the_errors_say_what_is_wrong_with_the_step() {
        let m = cube(1.0);
        let bvh = Bvh::build(&m);
        for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = error_text(sampled_volume(&m, &bvh, h, &mut Progress::none()));
            assert!(e.contains("expected a positive number"), "{h}: {e}");
        }
        // Over 1e9 cells along an axis: refused before any row is counted.
        let e = error_text(sampled_volume(&m, &NoCrossings, 1e-10, &mut Progress::none()));
        assert!(e.contains("too fine for a model of size 1.000e0"), "{e}");
    }

    #[test]
    fn no_triangles_sample_nothing_and_say_why() {
        let m = Mesh::new(vec![], vec![], vec![], vec![]).unwrap();
        let v = sampled_volume(&m, &Bvh::build(&m), 1.0, &mut Progress::none()).unwrap();
        assert_eq!((v.grid, v.rows, v.points, v.volume), ([0; 3], 0, 0, 0.0));
        assert!(!v.parity_valid);
        assert!(v.warning.unwrap().contains("no triangles"));
    }

    #[test]
    fn progress_rises_from_0_to_1_wave_by_wave() {
        // 100 planes in pieces of 4, 16 pieces a wave: two waves, at 64 and 100 planes.
        let m = cube(1.0);
        let bvh = Bvh::build(&m);
        let mut seen = Vec::new();
        {
            let mut f = |stage: ProgressStage, x: f64| {
                seen.push((stage, x));
                true
            };
            sampled_volume(&m, &bvh, 0.01, &mut Progress::new(&mut f)).unwrap();
        }
        assert!(seen.iter().all(|&(s, _)| s == ProgressStage::SampledVolume));
        let xs: Vec<f64> = seen.iter().map(|&(_, x)| x).collect();
        assert_eq!(xs, [0.0, 0.64, 1.0, 1.0]);
    }

    #[test]
    fn overlapping_parts_at_a_fine_step() {
        // Cubes of side 4 at x 0 and x 2, step 0.5: Σ parts 2 × 64, union 6 × 4 × 4.
        let m = two_parts(&cube(4.0), &crate::testing::cube(4.0, Vec3::new(2.0, 0.0, 0.0)));
        let v = sampled_volume(&m, &Bvh::build(&m), 0.5, &mut Progress::none()).unwrap();
        assert!(v.per_part);
        assert_eq!((v.points_inside, v.union_points_inside), (1024, 768));
        assert_eq!((v.volume, v.union_volume), (128.0, 96.0));
    }

    #[test]
    fn closed_parts_apart_have_a_union_equal_to_their_sum() {
        // Unit cubes at x 0 and x 3, step 0.5: each row meets [0, 1] and [3, 4], two points
        // each; the gap is outside both, so the spans are not merged across it.
        let m = two_parts(&cube(1.0), &crate::testing::cube(1.0, Vec3::new(3.0, 0.0, 0.0)));
        let v = sampled_volume(&m, &Bvh::build(&m), 0.5, &mut Progress::none()).unwrap();
        assert!(v.per_part);
        assert_eq!((v.grid, v.rows, v.points), ([8, 2, 2], 4, 32));
        assert_eq!((v.points_inside, v.union_points_inside), (16, 16));
        assert_eq!((v.volume, v.union_volume), (2.0, 2.0));
    }

    #[test]
    fn a_billion_cells_along_an_axis_is_the_last_size_sampled() {
        // The cell bound is per axis: a 1e9 × 1 × 1 box at step 1 is one row of 1e9 points,
        // counted arithmetically; the next f32 length (1e9 + 64) is refused.
        let m = boxed(Vec3::new(1e9, 1.0, 1.0));
        let v = sampled_volume(&m, &Bvh::build(&m), 1.0, &mut Progress::none()).unwrap();
        assert_eq!(
            (v.grid, v.rows, v.points, v.points_inside),
            ([1_000_000_000, 1, 1], 1, 1_000_000_000, 1_000_000_000)
        );
        let m = boxed(Vec3::new(1e9 + 64.0, 1.0, 1.0));
        let e = error_text(sampled_volume(&m, &Bvh::build(&m), 1.0, &mut Progress::none()));
        assert!(e.contains("too fine for a model of size 1.000e9"), "{e}");
    }

    #[test]
    fn an_open_part_makes_parity_whole_surface() {
        // Two parts, the second with a face missing: per-part parity would count its open
        // rows, so parity is over the whole surface.
        let b = crate::testing::cube(1.0, Vec3::new(3.0, 0.0, 0.0));
        let open = crate::testing::single_part(b.positions().to_vec(), b.triangles()[..10].to_vec());
        let m = two_parts(&cube(1.0), &open);
        assert!(!parts_are_closed(&m));
        assert!(!sampled_volume(&m, &Bvh::build(&m), 0.5, &mut Progress::none()).unwrap().per_part);
    }

    #[test]
    fn an_open_row_counts_to_the_end_of_the_row() {
        // The unit cube without its x = 1 face: every row along x crosses only x = 0, so each
        // of its 10 points counts as inside, none past the grid's end.
        let c = cube(1.0);
        let m = crate::testing::single_part(c.positions().to_vec(), c.triangles()[..10].to_vec());
        let v = sampled_volume(&m, &Bvh::build(&m), 0.1, &mut Progress::none()).unwrap();
        assert_eq!((v.rows, v.odd_rows, v.points, v.points_inside), (100, 100, 1000, 1000));
    }

    #[test]
    fn default_steps_divide_the_longest_side() {
        assert_eq!(default_steps(&boxed(Vec3::new(2.0, 8.0, 4.0))), [0.5, 0.25, 0.125, 0.0625, 0.03125]);
        let series = convergence(&cube(1.0), &Bvh::build(&cube(1.0)), &[0.4, 0.3], &mut Progress::none()).unwrap();
        assert_eq!(series.iter().map(|s| s.points_inside).collect::<Vec<_>>(), [27, 64]);
    }

    #[test]
    fn cancel_stops() {
        let m = cube(1.0);
        let bvh = Bvh::build(&m);
        let mut f = |_: ProgressStage, x: f64| x < 0.5;
        let r = sampled_volume(&m, &bvh, 0.01, &mut Progress::new(&mut f));
        assert_eq!(r, Err(Error::Cancelled));
    }
}
