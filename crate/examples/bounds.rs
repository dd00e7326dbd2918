//! Prints the bounds tables of the closing note: box and sphere coverage per level, Ritter vs
//! exact sphere, exact vs sampled volume, with timings.
//!
//! ```sh
//! cargo run --release --example bounds                      # armadillo.obj car.obj
//! cargo run --release --example bounds -- --steps=32,64,256 FILE.obj ...
//! ```
//! `--steps` gives the sampled volume's steps as divisors of the bbox's longest side. Files are
//! looked up as given, then in `$MESHSCOPE_MODELS` or `../shared/models`.

use meshscope::bvh::levels::{Fit, LevelTree, Split};
use meshscope::bvh::Bvh;
use meshscope::sphere::{self, Sphere, SphereFit, SphereTree};
use meshscope::topology::Topology;
use meshscope::volume::sampled;
use meshscope::volume::{coverage, enclosed_volume};
use meshscope::Progress;
use std::path::PathBuf;
use std::time::Instant;

const LEVELS: u32 = 12;
const SPHERE_GRID: u32 = 192;

fn find(name: &str) -> PathBuf {
    let p = PathBuf::from(name);
    if p.is_file() {
        return p;
    }
    let dir = std::env::var_os("MESHSCOPE_MODELS")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/models"));
    dir.join(name)
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() {
    let mut steps = vec![32.0, 64.0, 256.0];
    let mut names: Vec<String> = Vec::new();
    for a in std::env::args().skip(1) {
        match a.strip_prefix("--steps=") {
            Some(list) => steps = list.split(',').map(|x| x.parse().expect("--steps=32,64,256")).collect(),
            None => names.push(a),
        }
    }
    if names.is_empty() {
        names = vec!["armadillo.obj".into(), "car.obj".into()];
    }
    for name in names {
        let path = find(&name);
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mesh =
            meshscope::obj::load(&bytes, &meshscope::MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh;
        let exact_volume = enclosed_volume(&mesh, &Topology::of(&mesh));
        println!("\n## {name}: {} triangles, {} parts", mesh.triangles().len(), mesh.parts().len());
        let t = Instant::now();
        let bvh = Bvh::build(&mesh);
        let bvh_ms = ms(t);
        let side = mesh.bbox().size().max_element();
        // Volume: exact, then sampled at three steps.
        let exact = exact_volume.clone().ok();
        match &exact_volume {
            Ok(v) => println!("\nexact volume: {v:.6}"),
            Err(why) => println!("\nexact volume: none ({why})"),
        }
        println!("SAH BVH build: {bvh_ms:.1} ms");
        println!("\n| step (side/n) | h | rows | points | sampled | vs exact | union | odd rows | ms |");
        println!("|---|---|---|---|---|---|---|---|---|");
        let mut sampled_fine = None;
        for &n in &steps {
            let h = side / n;
            let t = Instant::now();
            let s = sampled::sampled_volume(&mesh, &bvh, h, &mut Progress::none()).unwrap();
            let took = ms(t);
            let vs = exact.map_or("-".into(), |e| format!("{:+.3}%", (s.volume / e - 1.0) * 100.0));
            println!(
                "| side/{n} | {h:.5} | {} | {} | {:.6} | {vs} | {:.6} | {} | {took:.1} |",
                s.rows, s.points, s.volume, s.union_volume, s.odd_rows
            );
            if let Some(w) = &s.warning {
                println!("  warning: {w}");
            }
            sampled_fine = Some(s.volume);
        }
        let model_volume = exact.unwrap_or_else(|| sampled_fine.unwrap());
        // Spheres.
        let pts = sphere::used_points(&mesh);
        let t = Instant::now();
        let r = sphere::ritter(&pts).expect("a model has points");
        let ritter_ms = ms(t);
        let t = Instant::now();
        let (e, support) = sphere::minimal_with_support(&pts).expect("a model has points");
        let exact_ms = ms(t);
        println!("\n| sphere | centre | radius | ms |\n|---|---|---|---|");
        println!("| Ritter | {:.5?} | {:.6} | {ritter_ms:.2} |", r.center.to_array(), r.radius);
        println!(
            "| exact (Welzl, support {}) | {:.5?} | {:.6} | {exact_ms:.2} |",
            support.len(),
            e.center.to_array(),
            e.radius
        );
        println!("Ritter's excess: {:.2}%", (r.radius / e.radius - 1.0) * 100.0);
        // Trees.
        let mut trees = Vec::new();
        for (split, fit) in [
            (Split::Varying, Fit::Shrunk),
            (Split::Fixed, Fit::Shrunk),
            (Split::Varying, Fit::Half),
            (Split::Fixed, Fit::Half),
        ] {
            let t = Instant::now();
            let tree = LevelTree::build(&mesh, LEVELS, split, fit).expect("at most 12 levels");
            println!("box tree {split:?}/{fit:?}, {LEVELS} levels: {:.1} ms", ms(t));
            trees.push(tree);
        }
        let mut sphere_trees = Vec::new();
        for fit in [SphereFit::Ritter, SphereFit::Exact] {
            let t = Instant::now();
            let tree = SphereTree::build(&mesh, LEVELS, fit).expect("at most 12 levels");
            println!("sphere tree {fit:?}, {LEVELS} levels: {:.1} ms", ms(t));
            sphere_trees.push(tree);
        }
        println!(
            "\ncoverage = Σ volume / {} volume {model_volume:.6}; sphere union on a {SPHERE_GRID}-point grid",
            if exact.is_some() { "exact" } else { "sampled" }
        );
        println!("\n| level | boxes V | V shrunk | boxes F | F shrunk | V half | F half | spheres | Ritter spheres | exact spheres |");
        println!("|---|---|---|---|---|---|---|---|---|---|");
        let mut union_ms = 0.0;
        for level in 0..=LEVELS {
            let c: Vec<f64> =
                trees.iter().map(|t| coverage(t.level_volume(level), model_volume).unwrap_or(f64::NAN)).collect();
            let mut sc = Vec::new();
            for st in &sphere_trees {
                let s: Vec<Sphere> = st.level_spheres(level).map(|(_, s)| s).collect();
                let t = Instant::now();
                sc.push(
                    coverage(sphere::union_volume(&s, SPHERE_GRID).unwrap().volume, model_volume).unwrap_or(f64::NAN),
                );
                union_ms += ms(t);
            }
            println!(
                "| {level} | {} | {:.3} | {} | {:.3} | {:.3} | {:.3} | {} | {:.3} | {:.3} |",
                trees[0].level_boxes(level).count(),
                c[0],
                trees[1].level_boxes(level).count(),
                c[1],
                c[2],
                c[3],
                sphere_trees[0].level_spheres(level).count(),
                sc[0],
                sc[1]
            );
        }
        println!("sphere union estimates: {union_ms:.1} ms for all {} levels × 2", LEVELS + 1);
    }
}
