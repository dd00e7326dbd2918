//! Found by `cargo fuzz` (obj_simplify): a valid file with coordinates near the f32 limit makes
//! classic simplify panic ("compaction keeps … finite positions valid: vertex 0 has a
//! non-finite coordinate") instead of answering: its midpoint `(a + b) * 0.5` is computed in
//! f32 and overflows. qem places vertices in f64 and passes. Fixed: the midpoint halves each
//! end before the sum.
use meshscope::obj::load;
use meshscope::simplify::{simplify, Method, Options, Target};
use meshscope::{MaterialLibraries, Progress};

const HUGE_TETRA: &str = "v -3e38 -3e38 -3e38\nv 3e38 -3e38 -3e38\nv -3e38 3e38 -3e38\nv -3e38 -3e38 3e38\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";

fn simplified_positions_are_finite(method: Method) {
    let m = load(HUGE_TETRA.as_bytes(), &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh;
    let target = Target { ratio: Some(0.1), triangles: None, max_error: None, ..Target::default() };
    let o = Options { method, target, passes: Some(1), ..Options::default() };
    let r = std::panic::catch_unwind(|| simplify(&m, &o, &mut Progress::none()));
    let r = r.unwrap_or_else(|_| panic!("{method:?} panicked on a valid file"));
    if let Ok(r) = r {
        assert!(r.mesh.positions().iter().all(|p| p.is_finite()));
    }
}

#[test]
fn qem_near_the_f32_limit_does_not_panic() {
    simplified_positions_are_finite(Method::Qem);
}

#[test]
fn classic_near_the_f32_limit_does_not_panic() {
    simplified_positions_are_finite(Method::Classic);
}
