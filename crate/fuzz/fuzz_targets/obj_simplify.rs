//! OBJ bytes → simplify, both methods. The first two bytes choose the target and options; the
//! rest is the file. Valid options never fail, and every output keeps the simplify tests'
//! invariants (`meshscope_fuzz::check_simplified`).
#![no_main]

use libfuzzer_sys::fuzz_target;
use meshscope::obj::load;
use meshscope::simplify::{simplify, Method, Options, Target};
use meshscope::{MaterialLibraries, Progress};
use meshscope_fuzz::check_simplified;

/// Bigger inputs only slow the search down; the code paths are the same.
const MAX_TRIANGLES: usize = 3000;

fuzz_target!(|data: &[u8]| {
    let [a, b, obj @ ..] = data else { return };
    let Ok(loaded) = load(obj, &MaterialLibraries::default(), &mut Progress::none()) else { return };
    let m = &loaded.mesh;
    if m.triangles().len() > MAX_TRIANGLES {
        return;
    }
    let ratio = *a as f64 / 255.0;
    let target = match b & 3 {
        0 => Target { ratio: Some(ratio), triangles: None, max_error: None, ..Target::default() },
        1 => Target { ratio: None, triangles: Some(*a as usize), max_error: None, ..Target::default() },
        2 => Target { ratio: None, triangles: None, max_error: Some(ratio * ratio * 0.1), ..Target::default() },
        _ => Target { ratio: Some(ratio), triangles: None, max_error: Some(ratio * 0.01), ..Target::default() },
    };
    let lock_border = b & 4 != 0;
    let max_normal_change_deg = [75.0, 180.0, 30.0, 1.0][((b >> 3) & 3) as usize];
    let qem = Options { method: Method::Qem, target, lock_border, passes: None, max_normal_change_deg, ..Options::default() };
    let r = simplify(m, &qem, &mut Progress::none()).unwrap_or_else(|e| panic!("qem {qem:?}: {e}"));
    check_simplified(m, &r, true);
    // Classic: a ratio (passes until it is reached) or a number of passes.
    let passes = if b & 32 != 0 { Some(1 + (b >> 6) as u32) } else { None };
    let target = Target { ratio: Some(ratio), triangles: None, max_error: None, ..Target::default() };
    let classic = Options { method: Method::Classic, target, passes, ..Options::default() };
    let r = simplify(m, &classic, &mut Progress::none()).unwrap_or_else(|e| panic!("classic {classic:?}: {e}"));
    check_simplified(m, &r, false);
});
