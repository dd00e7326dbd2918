//! Random points → the exact minimal sphere (Welzl) contains them all, its support lies on its
//! surface, and it is no larger than Ritter's, which contains them all too. Points come as
//! small lattices (cospherical and coplanar ties), clusters far from the origin, or raw f32s.
#![no_main]

use glam::Vec3;
use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use meshscope::sphere::{minimal_with_support, ritter};
use meshscope_fuzz::magnitude;

fn points(u: &mut Unstructured) -> Result<Vec<Vec3>> {
    let n = u.int_in_range(1..=48)?;
    let mode = u.int_in_range(0..=2)?;
    let offset = Vec3::splat(u.int_in_range(-3i32..=3)? as f32 * 1e5);
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let p = match mode {
            0 => Vec3::new(
                u.int_in_range(-2i32..=2)? as f32,
                u.int_in_range(-2i32..=2)? as f32,
                u.int_in_range(-2i32..=2)? as f32,
            ),
            1 => {
                offset
                    + Vec3::new(
                        u.arbitrary::<i16>()? as f32,
                        u.arbitrary::<i16>()? as f32,
                        u.arbitrary::<i16>()? as f32,
                    ) / 256.0
            }
            _ => Vec3::new(u.arbitrary()?, u.arbitrary()?, u.arbitrary()?),
        };
        if p.is_finite() {
            out.push(p);
        }
    }
    Ok(out)
}

fuzz_target!(|data: &[u8]| {
    let Ok(pts) = points(&mut Unstructured::new(data)) else { return };
    if pts.is_empty() {
        return;
    }
    // Non-empty points always have a sphere: None here is a bug.
    let (exact, support) = minimal_with_support(&pts).expect("points give a sphere");
    let rit = ritter(&pts).expect("points give a sphere");
    assert!(exact.radius.is_finite() && exact.radius >= 0.0 && exact.center.is_finite(), "{exact:?}");
    let tol = 1e-9 * exact.radius + 1e-10 * magnitude(&pts);
    for p in &pts {
        assert!(exact.contains(p.as_dvec3(), tol), "exact {exact:?} misses {p}");
        assert!(rit.contains(p.as_dvec3(), tol), "Ritter {rit:?} misses {p}");
    }
    assert!((1..=4).contains(&support.len()), "support {support:?}");
    for &i in &support {
        let d = pts[i].as_dvec3().distance(exact.center);
        assert!((d - exact.radius).abs() <= tol, "support point {i} at {d}, radius {}", exact.radius);
    }
    assert!(exact.radius <= rit.radius + tol, "exact {} > Ritter {}", exact.radius, rit.radius);
});
