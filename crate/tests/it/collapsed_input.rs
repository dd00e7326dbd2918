//! Mutants of `simplify::collapse::has_repeat` (→ false, `||` → `&&`) survived the unit tests:
//! none fed simplify a triangle that repeats a vertex. Such input triangles (first = second,
//! first = third) never reach the output, by either method.
use meshscope::obj::load;
use meshscope::simplify::{simplify, Method, Options, Target};
use meshscope::testing::octa_ball_obj;
use meshscope::{MaterialLibraries, Progress};

#[test]
fn triangles_repeating_a_vertex_never_reach_the_output() {
    let obj = format!("{}f 1 1 2\nf 3 4 3\nf 5 6 6\n", octa_ball_obj(3));
    let m = load(obj.as_bytes(), &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh;
    for method in [Method::Qem, Method::Classic] {
        let target = Target { ratio: Some(0.9), triangles: None, max_error: None, ..Target::default() };
        let o = Options { method, target, ..Options::default() };
        let r = simplify(&m, &o, &mut Progress::none()).unwrap();
        let bad: Vec<_> = r.mesh.triangles().iter().filter(|t| t[0] == t[1] || t[1] == t[2] || t[2] == t[0]).collect();
        assert!(bad.is_empty(), "{method:?}: {bad:?}");
        assert!(r.mesh.triangles().len() < m.triangles().len());
    }
}
