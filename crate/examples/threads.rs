//! Native thread scaling of what `par` runs: the same call on pools of 1, 2, … threads, min of
//! N, same process. `cargo run --release --features threads,testing --example threads [FILE] [N]`.
#[cfg(feature = "threads")]
fn main() {
    use meshscope::bvh::Bvh;
    use meshscope::par::with_threads;
    use meshscope::progress::Progress;
    use meshscope::volume::sampled;
    use std::time::Instant;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let file = args.first().map_or("armadillo-100k.obj", |s| s.as_str());
    let reps: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(7);
    let Some(mesh) = meshscope::testing::load_model(file) else {
        eprintln!("no {file} in the shared models");
        return;
    };
    let once = |f: &dyn Fn()| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64() * 1e3
    };
    let best = |f: &dyn Fn()| (0..reps).map(|_| once(f)).fold(f64::INFINITY, f64::min);
    let bvh = Bvh::build(&mesh);
    let side = mesh.bbox().size().max_element();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("{file}: {} triangles, {cores} cores", mesh.triangles().len());
    for n in 1..=cores.max(2) {
        let (build, volume) = with_threads(n, || {
            let build = best(&|| drop(Bvh::build(&mesh)));
            let volume = best(&|| drop(sampled::sampled_volume(&mesh, &bvh, side / 128.0, &mut Progress::none())));
            (build, volume)
        });
        println!("threads {n}: tree build {build:.2} ms, sampled volume side/128 {volume:.2} ms");
    }
}

#[cfg(not(feature = "threads"))]
fn main() {
    eprintln!("build with --features threads");
}
