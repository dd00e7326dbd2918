//! Inspection kernels against brute force: self-intersections (random soups full of shared
//! vertices, coplanar and zero-area triangles; perturbed real meshes; every shared model),
//! defects by location, section planes.
//! The model tests skip when `../shared/models` is absent (fail instead under CI=true).

use glam::Vec3;
use meshscope::bvh::Bvh;
use meshscope::collide::self_intersect::{brute_force_self, embedded_fans, self_intersections};
use meshscope::testing::{load_model, single_part};
use meshscope::Mesh;
use proptest::prelude::*;

fn same_as_brute_force(mesh: &Mesh) -> usize {
    let fast = self_intersections(mesh, &Bvh::build(mesh));
    let slow = brute_force_self(mesh);
    assert_eq!(fast.pairs, slow.pairs);
    assert!(fast.pairs.windows(2).all(|w| w[0] < w[1]) && fast.pairs.iter().all(|p| p[0] < p[1]));
    fast.pairs.len()
}

/// A copy of `mesh` with new positions (same triangles and parts).
fn with_positions(mesh: &Mesh, positions: Vec<Vec3>) -> Mesh {
    Mesh::new(positions, mesh.triangles().to_vec(), mesh.triangle_parts().to_vec(), mesh.parts().to_vec()).unwrap()
}

/// A copy of `mesh` with extra triangles appended (one part).
fn with_triangles(mesh: &Mesh, extra: &[[u32; 3]]) -> Mesh {
    let mut t = mesh.triangles().to_vec();
    t.extend_from_slice(extra);
    single_part(mesh.positions().to_vec(), t)
}

/// Small-integer corners over a small vertex pool: shared vertices and edges, coplanar folds,
/// collinear and repeated corners, duplicates.
fn pooled_soup() -> impl Strategy<Value = Mesh> {
    (
        prop::collection::vec(prop::array::uniform3(0u8..4), 4..14),
        prop::collection::vec(prop::array::uniform3(0usize..64), 1..40),
    )
        .prop_map(|(pool, picks)| {
            let positions: Vec<Vec3> = pool.iter().map(|p| Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)).collect();
            let n = positions.len();
            let tris = picks.iter().map(|t| t.map(|i| (i % n) as u32)).collect();
            single_part(positions, tris)
        })
}

/// The 4 × 4 cells of a 5 × 5 vertex grid, two triangles each, all turning the same way.
fn grid_triangles() -> Vec<[u32; 3]> {
    let mut tris = Vec::new();
    for y in 0..4u32 {
        for x in 0..4u32 {
            let v = y * 5 + x;
            tris.push([v, v + 1, v + 6]);
            tris.push([v, v + 6, v + 5]);
        }
    }
    tris
}

/// A grid surface z = f(x, y) with random heights (a height field: every fan embedded in the
/// z projection unless a fold is added), plus random extra triangles over the same vertices.
fn folded_grid() -> impl Strategy<Value = Mesh> {
    (prop::collection::vec(-3i8..4, 25), prop::collection::vec(prop::array::uniform3(0usize..25), 0..6)).prop_map(
        |(h, extra)| {
            let positions = (0..25).map(|i| Vec3::new((i % 5) as f32, (i / 5) as f32, h[i] as f32 * 0.5)).collect();
            let mut tris = grid_triangles();
            tris.extend(extra.iter().map(|t| t.map(|i| i as u32)));
            single_part(positions, tris)
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn pooled_soups_agree_with_brute_force(mesh in pooled_soup()) {
        same_as_brute_force(&mesh);
    }

    #[test]
    fn folded_grids_agree_with_brute_force(mesh in folded_grid()) {
        same_as_brute_force(&mesh);
    }
}

#[test]
fn a_flat_grid_has_none_and_every_fan_is_embedded() {
    let p = (0..25).map(|i| Vec3::new((i % 5) as f32, (i / 5) as f32, 0.0)).collect();
    let grid = single_part(p, grid_triangles());
    assert_eq!(same_as_brute_force(&grid), 0);
    assert!(embedded_fans(&grid).iter().all(|&e| e), "interior cycles and border chains");
    // Fold the interior vertex 12 over its neighbour 13 (in the plane): its fan winds wrong
    // and the folded triangles overlap their neighbours.
    let mut p = grid.positions().to_vec();
    p[12] = Vec3::new(3.5, 2.2, 0.0);
    let folded = with_positions(&grid, p);
    assert!(!embedded_fans(&folded)[12]);
    assert!(same_as_brute_force(&folded) > 0);
}

#[test]
fn a_fan_wound_twice_is_not_embedded() {
    // Vertex 0 with a link that goes round twice (a branched cover): every triangle turns the
    // same way, but the sectors overlap.
    let mut p = vec![Vec3::ZERO];
    let k = 7;
    for i in 0..k {
        let a = (i as f32) * 4.0 * std::f32::consts::PI / k as f32;
        p.push(Vec3::new(a.cos(), a.sin(), 0.1 * i as f32));
    }
    let tris = (0..k).map(|i| [0, 1 + i, 1 + (i + 1) % k]).collect();
    let m = single_part(p, tris);
    assert!(!embedded_fans(&m)[0]);
    assert!(same_as_brute_force(&m) > 0);
}

/// Real meshes with moves that make self-intersections: vertices pushed across the surface,
/// vertices dropped onto a neighbour's plane, duplicated and flipped faces.
#[test]
fn perturbed_real_meshes_agree_with_brute_force() {
    for name in ["spot.obj", "car-infiniti-q50.obj", "teapot.obj", "suzanne.obj"] {
        let Some(mesh) = load_model(name) else { return };
        let n = mesh.positions().len();
        let diag = mesh.bbox().size().length() as f32;
        let mut seed = 0x9e3779b97f4a7c15u64 ^ n as u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for round in 0..3 {
            let mut p = mesh.positions().to_vec();
            for _ in 0..(n / 50).max(4) {
                let v = (rnd() % n as u64) as usize;
                let d = Vec3::new(rnd() as f32, rnd() as f32, rnd() as f32) / u64::MAX as f32 - 0.5;
                p[v] += d * diag * 0.05 * (round + 1) as f32;
            }
            // Snap a few vertices exactly onto another vertex's position plus an edge (exact
            // coplanar and collinear cases).
            for _ in 0..8 {
                let (a, b) = ((rnd() % n as u64) as usize, (rnd() % n as u64) as usize);
                p[a] = p[b];
            }
            let moved = with_positions(&mesh, p);
            let extra: Vec<[u32; 3]> = (0..6)
                .map(|i| {
                    let t = moved.triangles()[(rnd() % moved.triangles().len() as u64) as usize];
                    if i % 2 == 0 {
                        t
                    } else {
                        [t[0], t[2], t[1]]
                    }
                })
                .collect();
            let m = with_triangles(&moved, &extra);
            let count = same_as_brute_force(&m);
            assert!(count >= extra.len(), "{name}: duplicates are always reported");
        }
    }
}

/// Every shared model: the tree query equals brute force (models under 30k triangles), and the
/// counts stay pinned (closed scans: none; the car parts touch and cross each other).
#[test]
fn shared_models_have_their_counts() {
    let expect = [
        ("armadillo.obj", 0),
        ("car-infiniti-q50.obj", 1051),
        ("car.obj", 440),
        ("catmark_torus_creases0.obj", 0),
        ("concave_polygon.obj", 128),
        ("cornell_box.obj", 20),
        ("fandisk.obj", 0),
        ("groups.obj", 0),
        ("issue-319-002.obj", 6),
        ("reference.obj", 0),
        ("regr01.obj", 4186),
        ("spider.obj", 317),
        ("spot.obj", 0),
        ("suzanne.obj", 91),
        ("teapot.obj", 161),
        ("wallhole.obj", 58),
    ];
    for (name, want) in expect {
        let Some(mesh) = load_model(name) else { return };
        assert_eq!(same_as_brute_force(&mesh), want, "{name}");
    }
    for (name, want) in [("armadillo-100k.obj", 0), ("stanford-bunny.obj", 0)] {
        let Some(mesh) = load_model(name) else { return };
        assert_eq!(self_intersections(&mesh, &Bvh::build(&mesh)).pairs.len(), want, "{name}");
    }
}

/// The counts on every shared model: (self-intersections, boundary loops, non-manifold edges,
/// non-manifold vertices, inconsistent edges, degenerate triangles).
const DEFECTS: [(&str, [usize; 6]); 19] = [
    ("armadillo-100k.obj", [0, 0, 0, 0, 0, 0]),
    ("armadillo.obj", [0, 0, 0, 0, 0, 0]),
    ("car-infiniti-q50.obj", [1051, 163, 54, 48, 46, 0]),
    ("car-relative-indices.obj", [440, 0, 0, 0, 0, 0]),
    ("car.obj", [440, 0, 0, 0, 0, 0]),
    ("catmark_torus_creases0.obj", [0, 0, 0, 0, 0, 0]),
    ("concave_polygon.obj", [128, 2, 2, 0, 1, 0]),
    ("cornell_box.obj", [20, 2, 0, 0, 0, 0]),
    ("fandisk.obj", [0, 0, 0, 0, 0, 0]),
    ("groups.obj", [0, 0, 0, 0, 0, 0]),
    ("issue-319-002.obj", [6, 3, 0, 0, 0, 1]),
    ("reference.obj", [0, 2, 0, 0, 0, 0]),
    ("regr01.obj", [4186, 10, 35, 16, 0, 4]),
    ("spider.obj", [317, 6, 0, 0, 10, 56]),
    ("spot.obj", [0, 0, 0, 0, 0, 0]),
    ("stanford-bunny.obj", [0, 5, 0, 0, 0, 0]),
    ("suzanne.obj", [91, 4, 1, 2, 0, 0]),
    ("teapot.obj", [161, 6, 0, 1, 0, 0]),
    ("wallhole.obj", [58, 0, 1, 0, 0, 11]),
];

/// Every shared model: the defect counts, agreeing with `MeshStats` where both count the same
/// thing, every boundary edge on exactly one chain, and what prevents a volume agreeing with
/// the stats' reason.
#[test]
fn defects_of_every_shared_model() {
    use meshscope::check::{defects, DefectKind};
    use meshscope::topology::EdgeTable;
    use meshscope::MeshStats;
    for (name, want) in DEFECTS {
        let Some(mesh) = load_model(name) else { return };
        let pairs = self_intersections(&mesh, &Bvh::build(&mesh)).pairs;
        let d = defects(&mesh, &pairs);
        let c = d.counts();
        let got = [
            c.self_intersections,
            c.boundary_loops,
            c.non_manifold_edges,
            c.non_manifold_vertices,
            c.inconsistent_edges,
            c.degenerate,
        ];
        assert_eq!(got, want, "{name}");
        let s = MeshStats::of(&mesh);
        assert_eq!(c.non_manifold_edges, s.non_manifold_edges, "{name}");
        assert_eq!(c.inconsistent_edges, s.inconsistent_edges, "{name}");
        assert_eq!(c.degenerate, s.degenerate_triangles, "{name}");
        let table = EdgeTable::of(&mesh);
        let loops = d.group(DefectKind::BoundaryLoop);
        let on_loops: usize = loops.iter().map(|l| l.triangles.len()).sum();
        assert_eq!(on_loops, s.boundary_edges, "{name}: every boundary edge once");
        for l in loops {
            let n = l.vertices.len();
            let steps = if l.closed { n } else { n - 1 };
            for i in 0..steps {
                let (a, b) = (l.vertices[i], l.vertices[(i + 1) % n]);
                assert_eq!(table.find(a, b).map(|e| e.uses()), Some(1), "{name}: {a}–{b} is a boundary edge");
            }
        }
        assert_eq!(d.volume.reason, s.volume_reason, "{name}");
        assert_eq!(d.volume.blocked_by.is_empty(), s.volume.is_some(), "{name}");
    }
}

/// `PROVENANCE.md` counts on the file's indices as written; the loader merges identical
/// positions first. Where that changes nothing (car-infiniti: 54 non-manifold edges, 48
/// pinched vertices) the counts are the same; the teapot's 38 pinched vertices are fans split
/// by its 403 duplicated positions (seams through the lid and body poles): built unwelded it
/// has 38, welded 1.
#[test]
fn pinched_vertices_match_provenance() {
    use meshscope::check::pinched::pinched_vertices;
    let Some(dir) = meshscope::testing::models_dir() else { return };
    let car = load_model("car-infiniti-q50.obj").unwrap();
    assert_eq!(pinched_vertices(&car).len(), 48);
    assert_eq!(meshscope::MeshStats::of(&car).non_manifold_edges, 54);
    // The teapot's `v` and `f` lines taken as written (plain positive indices).
    let text = std::fs::read_to_string(dir.join("teapot.obj")).unwrap();
    let (mut p, mut t) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        match f.first() {
            Some(&"v") => p.push(Vec3::new(f[1].parse().unwrap(), f[2].parse().unwrap(), f[3].parse().unwrap())),
            Some(&"f") => {
                let i: Vec<u32> =
                    f[1..].iter().map(|s| s.split('/').next().unwrap().parse::<u32>().unwrap() - 1).collect();
                for k in 1..i.len() - 1 {
                    t.push([i[0], i[k], i[k + 1]]);
                }
            }
            _ => {}
        }
    }
    assert_eq!(pinched_vertices(&single_part(p, t)).len(), 38);
    assert_eq!(pinched_vertices(&load_model("teapot.obj").unwrap()).len(), 1);
}

/// An icosphere of radius 1: the icosahedron split `levels` times, pushed onto the sphere.
fn icosphere(levels: u32) -> Mesh {
    let t = (1.0 + 5f32.sqrt()) / 2.0;
    let mut p: Vec<Vec3> = [
        [-1., t, 0.],
        [1., t, 0.],
        [-1., -t, 0.],
        [1., -t, 0.],
        [0., -1., t],
        [0., 1., t],
        [0., -1., -t],
        [0., 1., -t],
        [t, 0., -1.],
        [t, 0., 1.],
        [-t, 0., -1.],
        [-t, 0., 1.],
    ]
    .iter()
    .map(|&a| Vec3::from(a).normalize())
    .collect();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..levels {
        let mut mid = std::collections::HashMap::new();
        let mut m = |a: u32, b: u32, p: &mut Vec<Vec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                p.push(((p[a as usize] + p[b as usize]) * 0.5).normalize());
                p.len() as u32 - 1
            })
        };
        f = f
            .iter()
            .flat_map(|&[a, b, c]| {
                let (ab, bc, ca) = (m(a, b, &mut p), m(b, c, &mut p), m(c, a, &mut p));
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    single_part(p, f)
}

/// A sphere's sections are circles: a fine icosphere's polygons come within its tessellation
/// of 2πρ and πρ², closed, one loop each; the cap covers the loop's area.
#[test]
fn sphere_sections_are_circles() {
    use meshscope::section::{section, Plane};
    let s = icosphere(5);
    let bvh = Bvh::build(&s);
    for h in [0.0, 0.3, -0.55, 0.8] {
        for axis in 0..3 {
            let c = section(&s, &bvh, &Plane::axis(axis, h));
            let rho = (1.0 - h * h).sqrt();
            assert_eq!(c.polylines.len(), 1);
            assert!(c.polylines[0].closed);
            let (len, area) = (2.0 * std::f64::consts::PI * rho, std::f64::consts::PI * rho * rho);
            assert!((c.length / len - 1.0).abs() < 0.005, "h {h}: length {} vs {len}", c.length);
            assert!((c.area / area - 1.0).abs() < 0.01, "h {h}: area {} vs {area}", c.area);
            assert!((c.signed_area - c.area).abs() < 1e-12);
            let cap: f64 = c
                .cap_triangles
                .iter()
                .map(|t| {
                    let [a, b, d] = t.map(|i| glam::DVec3::from_array(c.cap_points[i as usize]));
                    (b - a).cross(d - a).length() * 0.5
                })
                .sum();
            assert!((cap - c.area).abs() < 1e-9 * area, "cap {cap} vs {}", c.area);
        }
    }
    // A tilted plane through the centre: a great circle.
    let c = section(&s, &bvh, &Plane::through(glam::DVec3::ZERO, glam::DVec3::new(1.0, 2.0, -0.5)).unwrap());
    assert!((c.length / (2.0 * std::f64::consts::PI) - 1.0).abs() < 0.005);
}

/// Real meshes at random planes: the tree's section equals the one over every triangle, loops
/// of closed meshes are all closed, and the cap covers the enclosed area.
#[test]
fn sections_agree_with_brute_force() {
    use meshscope::section::{section, section_brute_force, Plane};
    let mut seed = 0x2545f4914f6cdd1du64;
    let mut r = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for name in ["spot.obj", "armadillo.obj", "fandisk.obj", "stanford-bunny.obj", "car-infiniti-q50.obj"] {
        let Some(mesh) = load_model(name) else { return };
        let bvh = Bvh::build(&mesh);
        let b = mesh.bbox();
        let closed = meshscope::MeshStats::of(&mesh).closed;
        for i in 0..12 {
            let at = b.min.as_dvec3() + (b.max - b.min).as_dvec3() * glam::DVec3::new(r(), r(), r());
            let plane = if i % 3 == 0 {
                // Axis planes through a vertex's coordinate: vertices exactly on the plane.
                let v = mesh.positions()[(r() * mesh.positions().len() as f64) as usize];
                Plane::axis(i % 3, v[i % 3] as f64)
            } else {
                Plane::through(at, glam::DVec3::new(r() - 0.5, r() - 0.5, r() - 0.5)).unwrap()
            };
            let fast = section(&mesh, &bvh, &plane);
            let slow = section_brute_force(&mesh, &plane);
            // The same triangles cut, chained the same way: equal to the bit.
            assert_eq!(fast.cut_triangles, slow.cut_triangles, "{name} {plane:?}");
            assert_eq!(fast.polylines, slow.polylines, "{name} {plane:?}");
            assert_eq!((fast.length, fast.area, &fast.cap_triangles), (slow.length, slow.area, &slow.cap_triangles));
            if closed {
                assert!(fast.polylines.iter().all(|l| l.closed), "{name}: a closed mesh's loops close");
                assert!(fast.area >= 0.0 && (fast.signed_area - fast.area).abs() <= 1e-9 * fast.area.max(1.0));
            }
            assert!(fast.nodes_visited <= bvh.node_count());
        }
    }
}

/// A pose: scale about the origin, rotation (radians, about x then y then z), translation.
fn pose(scale: f64, rot: [f64; 3], shift: [f64; 3]) -> glam::DMat4 {
    let r = glam::DQuat::from_euler(glam::EulerRot::ZYX, rot[2], rot[1], rot[0]);
    glam::DMat4::from_scale_rotation_translation(glam::DVec3::splat(scale), r, glam::DVec3::from(shift))
}

/// Clearance through both trees equals the minimum over every triangle pair, for posed real
/// meshes apart, near and touching; the closest points are that far apart.
#[test]
fn clearance_agrees_with_brute_force() {
    use meshscope::measure::{clearance, clearance_brute_force};
    let (Some(a), Some(b)) = (load_model("suzanne.obj"), load_model("groups.obj")) else { return };
    let (ta, tb) = (Bvh::build(&a), Bvh::build(&b));
    // groups.obj is about 9 wide, suzanne about 2.7: B shrunk and moved round A.
    for (i, shift) in [[4.0, 0.0, 0.0], [0.0, 2.2, 0.3], [-1.0, -1.5, 2.0], [0.3, 0.2, 0.1]].into_iter().enumerate() {
        let pose_a = pose(1.0 + 0.1 * i as f64, [0.1 * i as f64, 0.0, 0.3], [0.0; 3]);
        let pose_b = pose(0.25, [0.5, -0.2 * i as f64, 1.0], shift);
        let fast = clearance(&a, &ta, pose_a, &b, &tb, pose_b).unwrap();
        let slow = clearance_brute_force(&a, pose_a, &b, pose_b).unwrap();
        assert_eq!(fast.distance, slow.distance, "shift {shift:?}");
        assert_eq!(fast.touching, slow.touching);
        let gap = (glam::DVec3::from(fast.point_a) - glam::DVec3::from(fast.point_b)).length();
        assert!((gap - fast.distance).abs() <= 1e-9 * (1.0 + fast.distance), "{gap} vs {}", fast.distance);
        assert!(fast.triangle_pairs < slow.triangle_pairs / 10, "the trees prune: {}", fast.triangle_pairs);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Random soups, random poses: the trees' clearance is the brute force's.
    #[test]
    fn soup_clearance_agrees_with_brute_force(
        ta in prop::collection::vec(prop::array::uniform3(prop::array::uniform3(-1.0f32..1.0)), 1..40),
        tb in prop::collection::vec(prop::array::uniform3(prop::array::uniform3(-1.0f32..1.0)), 1..40),
        shift in prop::array::uniform3(-3.0f64..3.0),
        rot in prop::array::uniform3(-3.2f64..3.2),
        scale in 0.2f64..3.0,
    ) {
        use meshscope::measure::{clearance, clearance_brute_force};
        let soup = |t: &[[[f32; 3]; 3]]| {
            let p = t.iter().flatten().map(|&c| Vec3::from(c)).collect();
            single_part(p, (0..t.len() as u32).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect())
        };
        let (a, b) = (soup(&ta), soup(&tb));
        let pose_b = pose(scale, rot, shift);
        let fast = clearance(&a, &Bvh::build(&a), glam::DMat4::IDENTITY, &b, &Bvh::build(&b), pose_b).unwrap();
        let slow = clearance_brute_force(&a, glam::DMat4::IDENTITY, &b, pose_b).unwrap();
        prop_assert_eq!(fast.distance, slow.distance);
    }
}

/// The A/B ramp: each vertex's distance to the other surface through the tree equals the
/// minimum over every triangle, posed or not.
#[test]
fn vertex_distances_agree_with_brute_force() {
    use meshscope::measure::{vertex_distances, vertex_distances_brute_force};
    let (Some(a), Some(b)) = (load_model("suzanne.obj"), load_model("spot.obj")) else { return };
    let tb = Bvh::build(&b);
    for (pa, pb) in [
        (glam::DMat4::IDENTITY, glam::DMat4::IDENTITY),
        (pose(0.5, [0.3, 0.0, 0.0], [0.2, 0.0, 0.0]), pose(2.0, [0.0, 1.0, 0.5], [0.0, -0.5, 0.3])),
    ] {
        let fast = vertex_distances(&a, pa, &b, &tb, pb);
        let slow = vertex_distances_brute_force(&a, pa, &b, pb);
        assert_eq!(fast, slow);
        assert!(fast.iter().all(|d| d.is_finite() && *d >= 0.0));
    }
}

#[test]
fn flipped_faces_agree_with_brute_force() {
    use meshscope::measure::{flipped_faces, flipped_faces_brute_force};
    let (Some(a), Some(b)) = (load_model("suzanne.obj"), load_model("spot.obj")) else { return };
    let tb = Bvh::build(&b);
    // Unrelated surfaces placed apart and over each other: nearest points on faces, edges and
    // vertices of B, in every direction.
    for (pa, pb) in [
        (glam::DMat4::IDENTITY, glam::DMat4::IDENTITY),
        (pose(0.5, [0.3, 0.0, 0.0], [0.2, 0.0, 0.0]), pose(2.0, [0.0, 1.0, 0.5], [0.0, -0.5, 0.3])),
    ] {
        let fast = flipped_faces(&a, pa, &b, &tb, pb);
        assert_eq!(fast, flipped_faces_brute_force(&a, pa, &b, pb));
        assert!(fast > 0 && fast < a.triangles().len());
    }
    // Every seventh triangle of B turned over, against B: exactly those (each centroid is on
    // its own face).
    let mut t = b.triangles().to_vec();
    let mut turned = 0;
    for (k, tri) in t.iter_mut().enumerate() {
        if k % 7 == 0 {
            *tri = [tri[0], tri[2], tri[1]];
            turned += 1;
        }
    }
    let bad = with_triangles(&single_part(b.positions().to_vec(), t), &[]);
    assert_eq!(flipped_faces(&bad, glam::DMat4::IDENTITY, &b, &tb, glam::DMat4::IDENTITY), turned);
    assert_eq!(flipped_faces(&b, glam::DMat4::IDENTITY, &b, &tb, glam::DMat4::IDENTITY), 0);
}

/// `PROVENANCE.md` says car-infiniti has 5 inconsistently oriented edges (and spider 5); the
/// Check panel says 46 (and 10). Ours is the count its doc states: edges with two or more
/// triangles not walked equally often each way. Counted here apart from `topology`, on the
/// file's triangles as written (car-infiniti has no duplicated positions, so welding changes
/// nothing): 8 edges with two triangles walked the same way plus 38 of its 54 non-manifold
/// edges, whose uses do not split evenly. trimesh's `face_adjacency` (two-triangle edges)
/// finds the same 8 same-direction pairs on car-infiniti and 10 on spider. None of the other
/// counts tried gives 5: those edges grouped into connected chains (6), the faces a coherent
/// re-orientation flips (6 on car-infiniti, 4 on spider); so the 5 is PROVENANCE's own count,
/// not reproduced, and this test pins ours.
#[test]
fn inconsistent_edges_counted_apart() {
    use meshscope::check::{defects, DefectKind};
    use std::collections::HashMap;
    for (name, two, more) in [("car-infiniti-q50.obj", 8, 38), ("spider.obj", 10, 0)] {
        let Some(m) = load_model(name) else { return };
        // Per undirected edge: (uses from low to high index, uses from high to low).
        let mut e: HashMap<(u32, u32), (u32, u32)> = HashMap::new();
        for t in m.triangles() {
            if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
                continue;
            }
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let c = e.entry((a.min(b), a.max(b))).or_default();
                if a < b {
                    c.0 += 1
                } else {
                    c.1 += 1
                }
            }
        }
        let bad = |n: &dyn Fn(u32) -> bool| e.values().filter(|c| n(c.0 + c.1) && c.0 != c.1).count();
        assert_eq!((bad(&|u| u == 2), bad(&|u| u > 2)), (two, more), "{name}");
        let d = defects(&m, &[]);
        let group = d.groups.iter().find(|g| g.kind == DefectKind::InconsistentEdge).unwrap();
        let by_uses = |n: &dyn Fn(u32) -> bool| group.items.iter().filter(|i| n(i.detail)).count();
        assert_eq!((by_uses(&|u| u == 2), by_uses(&|u| u > 2)), (two, more), "{name}");
    }
}
