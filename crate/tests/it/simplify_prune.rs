//! Prune through `simplify` (both engines): small far-away pieces go with it and stay without
//! it, large pieces always stay, the report counts what went, and a max-error bound still holds.

use glam::Vec3;
use meshscope::mesh::Mesh;
use meshscope::simplify::{self, Options, Pruned, Simplified, SimplifyQuality, Target};
use meshscope::testing::{octa_ball_obj, single_part};
use meshscope::{MaterialLibraries, Progress};

fn ball(subdivisions: u32, radius: f32, at: Vec3) -> Mesh {
    let m = meshscope::obj::load(
        octa_ball_obj(subdivisions).as_bytes(),
        &MaterialLibraries::default(),
        &mut Progress::none(),
    )
    .unwrap()
    .mesh;
    single_part(m.positions().iter().map(|p| *p * radius + at).collect(), m.triangles().to_vec())
}

fn join(meshes: &[Mesh]) -> Mesh {
    let (mut p, mut t) = (Vec::new(), Vec::new());
    for m in meshes {
        let base = p.len() as u32;
        p.extend_from_slice(m.positions());
        t.extend(m.triangles().iter().map(|tri| tri.map(|v| v + base)));
    }
    single_part(p, t)
}

/// A 2048-triangle unit ball and five 32-triangle specks of radius 0.004, two to three units away.
fn ball_and_specks() -> Mesh {
    let mut parts = vec![ball(4, 1.0, Vec3::ZERO)];
    for k in 0..5 {
        let a = k as f32 * 1.3;
        parts.push(ball(1, 0.004, Vec3::new(2.5 * a.cos(), 2.0, 2.5 * a.sin())));
    }
    join(&parts)
}

/// Connected pieces of a mesh (through shared vertices).
fn pieces(m: &Mesh) -> usize {
    let mut parent: Vec<usize> = (0..m.positions().len()).collect();
    fn root(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            x = p[x];
        }
        x
    }
    for t in m.triangles() {
        for k in 1..3 {
            let (a, b) = (root(&mut parent, t[0] as usize), root(&mut parent, t[k] as usize));
            parent[a.max(b)] = a.min(b);
        }
    }
    (0..parent.len()).filter(|&v| root(&mut parent, v) == v).count()
}

fn run(m: &Mesh, o: Options) -> Simplified {
    simplify::simplify(m, &o, &mut Progress::none()).unwrap()
}

fn at(ratio: f64, quality: SimplifyQuality, prune: bool) -> Options {
    Options { target: Target::ratio(ratio), quality, prune, ..Options::default() }
}

#[test]
fn specks_go_with_prune_and_stay_without_in_both_engines() {
    let m = ball_and_specks();
    assert_eq!(pieces(&m), 6);
    let n = m.triangles().len();
    for quality in [SimplifyQuality::Best, SimplifyQuality::Fast] {
        let with = run(&m, at(0.25, quality, true));
        assert_eq!(with.pruned, Pruned { parts: 5, triangles: 160 }, "{quality:?}");
        assert_eq!(pieces(&with.mesh), 1, "{quality:?}");
        assert_eq!(with.triangles_in, n);
        // The specks' triangles count toward the target: the ball keeps them.
        let want = (0.25 * n as f64).round() as usize;
        assert!(with.triangles_out <= want && with.triangles_out + 8 >= want, "{quality:?}: {}", with.triangles_out);
        assert!(with.stop.reached(), "{quality:?}: {:?}", with.stop);
        let without = run(&m, at(0.25, quality, false));
        assert_eq!(without.pruned, Pruned::default());
        assert_eq!(pieces(&without.mesh), 6, "{quality:?}");
    }
}

#[test]
fn large_pieces_are_never_pruned() {
    // A second ball, a third the size: far above any error a 25% or 2% run reaches.
    let m = join(&[ball(4, 1.0, Vec3::ZERO), ball(3, 0.33, Vec3::new(3.0, 0.0, 0.0))]);
    for quality in [SimplifyQuality::Best, SimplifyQuality::Fast] {
        for ratio in [0.25, 0.02] {
            let r = run(&m, at(ratio, quality, true));
            assert_eq!(r.pruned, Pruned::default(), "{quality:?} {ratio}");
            assert_eq!(pieces(&r.mesh), 2, "{quality:?} {ratio}");
        }
    }
    // One piece: nothing to prune, the same result as without.
    let one = ball(4, 1.0, Vec3::ZERO);
    let (a, b) = (run(&one, at(0.1, SimplifyQuality::Best, true)), run(&one, at(0.1, SimplifyQuality::Best, false)));
    assert_eq!(a.mesh.triangles(), b.mesh.triangles());
    assert_eq!(a.mesh.positions(), b.mesh.positions());
}

#[test]
fn a_max_error_bound_still_holds_with_prune_on() {
    let m = ball_and_specks();
    let bound = 0.004;
    let r = run(&m, Options { target: Target { max_error: Some(bound), ..Target::NONE }, ..Options::default() });
    let d = r.measured_error.expect("measured");
    assert!(d.max <= bound, "{} > {bound}", d.max);
    // Removing a speck would move its surface 2–3 units: never under a bound.
    assert_eq!(r.pruned, Pruned::default());
    assert_eq!(pieces(&r.mesh), 6);
}
