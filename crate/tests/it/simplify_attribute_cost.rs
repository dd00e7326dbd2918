//! Attribute-weighted costs through `simplify` (both engines): weights 0 are the positions-only
//! run bit for bit, weights above 0 change the collapses and lower the UV misfit.

use meshscope::mesh::{CornerAttribute, Mesh};
use meshscope::simplify::{self, AttributeWeights, Options, Simplified, SimplifyQuality, Target};
use meshscope::testing::octa_ball_obj;
use meshscope::{MaterialLibraries, Progress};

/// A 2048-triangle unit ball, and the same with a smooth seamless UV field that is far from
/// linear in position.
fn balls() -> (Mesh, Mesh) {
    let m = meshscope::obj::load(octa_ball_obj(4).as_bytes(), &MaterialLibraries::default(), &mut Progress::none())
        .unwrap()
        .mesh;
    let uv: Vec<[f32; 2]> =
        m.positions().iter().map(|p| [0.5 + 0.5 * (3.0 * p.x).sin() * p.y, 0.5 + 0.4 * p.z * p.z]).collect();
    let textured = m.clone().with_uvs(CornerAttribute::per_vertex(uv, m.triangles())).unwrap();
    (m, textured)
}

fn run(m: &Mesh, quality: SimplifyQuality, uv: f64) -> Simplified {
    let o = Options {
        target: Target::ratio(0.1),
        quality,
        attribute_weights: AttributeWeights { uv, normal: 1.0 },
        ..Options::default()
    };
    simplify::simplify(m, &o, &mut Progress::none()).unwrap()
}

/// Mean |Δuv| at the output triangles' centroids (UVs interpolated there) against the field
/// the UVs were made from, at the centroid's projection on the ball.
fn uv_misfit(r: &Simplified) -> f32 {
    let uv = r.mesh.uvs().unwrap();
    let n = r.mesh.triangles().len();
    let mut sum = 0f32;
    for t in 0..n {
        let (p, u) = (r.mesh.corners(t), uv.triangle(t));
        let q = ((p[0] + p[1] + p[2]) / 3.0).normalize();
        let want = [0.5 + 0.5 * (3.0 * q.x).sin() * q.y, 0.5 + 0.4 * q.z * q.z];
        let got = [(u[0][0] + u[1][0] + u[2][0]) / 3.0, (u[0][1] + u[1][1] + u[2][1]) / 3.0];
        sum += (got[0] - want[0]).hypot(got[1] - want[1]);
    }
    sum / n as f32
}

#[test]
fn weights_zero_are_the_positions_only_run_bit_for_bit() {
    let (plain, textured) = balls();
    for quality in [SimplifyQuality::Best, SimplifyQuality::Fast] {
        let a = run(&plain, quality, 10.0);
        let b = run(&textured, quality, 0.0);
        assert_eq!(a.mesh.triangles(), b.mesh.triangles(), "{quality:?}");
        assert_eq!(a.mesh.positions(), b.mesh.positions(), "{quality:?}");
        assert_eq!(a.max_error_estimate.to_bits(), b.max_error_estimate.to_bits(), "{quality:?}");
        // Weighed, the UVs change which collapses are made.
        let c = run(&textured, quality, 10.0);
        assert_ne!(c.mesh.positions(), b.mesh.positions(), "{quality:?}: the weight is read");
    }
}

#[test]
fn a_uv_weight_lowers_the_uv_misfit_in_both_engines() {
    let (_, textured) = balls();
    for quality in [SimplifyQuality::Best, SimplifyQuality::Fast] {
        let (off, on) = (uv_misfit(&run(&textured, quality, 0.0)), uv_misfit(&run(&textured, quality, 100.0)));
        eprintln!("{quality:?}: mean |Δuv| {on} with weight 100, {off} with 0");
        assert!(on < off, "{quality:?}: {on} vs {off} without");
    }
}
