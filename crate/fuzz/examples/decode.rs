//! Prints what a fuzz input decodes to, as OBJ text, so a crash becomes a readable repro test:
//! `cargo run --example decode -- bounds_levels fuzz/artifacts/bounds_levels/crash-…`
//! (soups for `collide` and `bounds_levels`; `collide` prints both soups as two parts).

use libfuzzer_sys::arbitrary::Unstructured;
use meshscope_fuzz::soup;

fn obj(tris: &[[glam::Vec3; 3]], first: usize) -> String {
    let mut s = String::new();
    for t in tris {
        for p in t {
            s += &format!("v {:?} {:?} {:?}\n", p.x, p.y, p.z);
        }
    }
    for i in 0..tris.len() {
        let k = first + 3 * i;
        s += &format!("f {} {} {}\n", k + 1, k + 2, k + 3);
    }
    s
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, target, file] = &args[..] else { panic!("usage: decode TARGET FILE") };
    let data = std::fs::read(file).unwrap();
    let mut u = Unstructured::new(&data);
    match target.as_str() {
        "bounds_levels" => {
            let t = soup(&mut u, 40, &[]).unwrap();
            print!("{}", obj(&t, 0));
            let levels: u32 = u.int_in_range(0..=8).unwrap();
            let fixed: bool = u.arbitrary().unwrap();
            let shrunk: bool = u.arbitrary().unwrap();
            println!(
                "# levels {levels} split {} fit {}",
                if fixed { "fixed" } else { "varying" },
                if shrunk { "shrunk" } else { "half" }
            );
        }
        "collide" => {
            let a = soup(&mut u, 10, &[]).unwrap();
            let b = soup(&mut u, 10, &a).unwrap();
            print!("g a\n{}g b\n{}", obj(&a, 0), obj(&b, 3 * a.len()));
            // As the target draws them: both identity, one pose for both, or one each.
            let poses = match u.int_in_range(0..=2).unwrap() {
                0 => vec![],
                1 => vec![meshscope_fuzz::pose(&mut u).unwrap()],
                _ => vec![meshscope_fuzz::pose(&mut u).unwrap(), meshscope_fuzz::pose(&mut u).unwrap()],
            };
            println!(
                "# poses (column-major; none: identity; one: both) {:?}",
                poses.iter().map(|p| p.to_cols_array()).collect::<Vec<_>>()
            );
        }
        other => panic!("no decoder for {other}"),
    }
}
