//! Native thread scaling of the load: the 1M torus (or N) through the chunked parse's phases,
//! the whole load, the topology counts and the stats, on pools of 1 and 2 threads, min of R,
//! same process. `cargo run --release --features threads,testing --example load_threads [N] [R]`.
#[cfg(feature = "threads")]
fn main() {
    use meshscope::obj::{chunked_phases, load, torus_text, MaterialLibraries};
    use meshscope::par::with_threads;
    use meshscope::topology::Topology;
    use meshscope::{MeshStats, Progress};
    use std::hint::black_box;
    use std::time::Instant;
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    let reps: usize = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(5);
    let text = torus_text(n);
    let libs = MaterialLibraries::default();
    let mesh = load(text.as_bytes(), &libs, &mut Progress::none()).unwrap().mesh;
    let once = |f: &dyn Fn()| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64() * 1e3
    };
    let best = |f: &dyn Fn()| (0..reps).map(|_| once(f)).fold(f64::INFINITY, f64::min);
    println!("{} triangles, {:.1} MB", mesh.triangles().len(), text.len() as f64 / 1e6);
    for threads in [1, 2] {
        with_threads(threads, || {
            let mut phases: Vec<(&str, f64)> = Vec::new();
            for _ in 0..reps {
                let p = chunked_phases(&text, &libs);
                if phases.is_empty() {
                    phases = p;
                } else {
                    for (a, b) in phases.iter_mut().zip(p) {
                        a.1 = a.1.min(b.1);
                    }
                }
            }
            let load_ms = best(&|| drop(black_box(load(text.as_bytes(), &libs, &mut Progress::none()).unwrap())));
            let topo = best(&|| {
                black_box(Topology::of(black_box(&mesh)));
            });
            let stats = best(&|| drop(black_box(MeshStats::of(black_box(&mesh)))));
            let p: Vec<String> = phases.iter().map(|(k, v)| format!("{k} {v:.1}")).collect();
            println!(
                "threads {threads}: load {load_ms:.1} ms [{}], topology {topo:.1}, stats {stats:.1}",
                p.join(", ")
            );
        });
    }
}

#[cfg(not(feature = "threads"))]
fn main() {
    eprintln!("build with --features threads");
}
