//! The long fuzzing run of the file readers (issue 11; docs/reliability.md):
//!
//! ```text
//! cargo run --release -p wec-cli --example fuzz -- [ITERATIONS] [SEED] [TARGET]
//! ```
//!
//! runs ITERATIONS (default 1 000 000) mutated inputs per target (or only TARGET: wamit,
//! hydro-json, gdf, nemoh, stl, spectrum-csv) and prints one line per target. Failing
//! inputs are written to `target/fuzz-failures/`. A single allocation above 256 MiB aborts
//! with a message (the input is `target/fuzz-failures/current.TARGET`).

#[path = "../tests/fuzz_support/engine.rs"]
mod engine;

#[global_allocator]
static ALLOC: engine::CappedAlloc = engine::CappedAlloc;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let iterations: u64 = args
        .get(1)
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_000_000);
    let seed: u64 = args.get(2).and_then(|v| v.parse().ok()).unwrap_or(1);
    let only = args.get(3).cloned();
    let root = engine::repo_root();
    let work = root.join("target/fuzz-work");
    let cfg = engine::Config {
        iterations,
        seed,
        slow_seconds: 30.0,
        failure_dir: root.join("target/fuzz-failures"),
    };
    let mut failed = false;
    for mut t in engine::all_targets(&work) {
        if only.as_deref().is_some_and(|o| o != t.name) {
            continue;
        }
        let t0 = std::time::Instant::now();
        let o = engine::fuzz(&mut t, &cfg);
        println!(
            "{}: {} inputs, {} accepted, {} panics, {} slow (> {} s), slowest {:.3} s, largest \
             allocation {} bytes, {:.0} s",
            t.name,
            o.inputs,
            o.accepted,
            o.panics,
            o.slow,
            cfg.slow_seconds,
            o.slowest,
            engine::LARGEST_ALLOC.load(std::sync::atomic::Ordering::Relaxed),
            t0.elapsed().as_secs_f64()
        );
        for f in &o.failures {
            println!("  failure: {}", f.display());
        }
        failed |= !o.failures.is_empty();
    }
    std::process::exit(i32::from(failed));
}
