//! The long fuzzing run of the file readers (issue 11; docs/reliability.md):
//!
//! ```text
//! cargo run --release -p wec-cli --example fuzz -- [ITERATIONS] [SEED] [TARGET]
//! ```
//!
//! runs ITERATIONS (default 1 000 000) mutated inputs per target (or only TARGET: wamit,
//! hydro-json, gdf, nemoh, stl, spectrum-csv, case-toml, cli-args) and prints one line per
//! target. `cli-args` runs the built binary (`WEC_BIN`, default `target/release/wec`: build
//! it first with `cargo build --release -p wec-cli`); it is only run when named or when the
//! binary exists. Failing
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
    // Scratch directory (`WEC_FUZZ_WORK`: one per concurrent run).
    let work = std::env::var_os("WEC_FUZZ_WORK")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| root.join("target/fuzz-work"));
    let cfg = engine::Config {
        iterations,
        seed,
        slow_seconds: 30.0,
        failure_dir: root.join("target/fuzz-failures"),
    };
    let mut failed = false;
    let mut targets = engine::all_targets(&work);
    let bin = std::env::var_os("WEC_BIN")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| root.join("target/release/wec"));
    if bin.exists() {
        targets.push(engine::cli_target(
            bin,
            &work.join("cli"),
            cfg.slow_seconds + 5.0,
        ));
    } else if only.as_deref() == Some("cli-args") {
        eprintln!(
            "fuzz: {} not found; build it with cargo build --release -p wec-cli",
            bin.display()
        );
        std::process::exit(2);
    }
    // Chunks of CHUNK inputs (seeds first in each, a fresh RNG stream per chunk), with the
    // running totals printed after each, so that a run stopped early still reports its count.
    const CHUNK: u64 = 20_000;
    for mut t in targets {
        if only.as_deref().is_some_and(|o| o != t.name) {
            continue;
        }
        let t0 = std::time::Instant::now();
        let mut total = engine::Outcome::default();
        let mut k = 0u64;
        while total.inputs < iterations {
            let n = CHUNK.min(iterations - total.inputs);
            let o = engine::fuzz(
                &mut t,
                &engine::Config {
                    iterations: n,
                    seed: seed.wrapping_add(k.wrapping_mul(0x9e37_79b9)),
                    slow_seconds: cfg.slow_seconds,
                    failure_dir: cfg.failure_dir.clone(),
                },
            );
            k += 1;
            total.inputs += o.inputs;
            total.accepted += o.accepted;
            total.panics += o.panics;
            total.slow += o.slow;
            total.slowest = total.slowest.max(o.slowest);
            total.failures.extend(o.failures);
            println!(
                "{}: {} inputs, {} accepted, {} panics, {} slow (> {} s), slowest {:.3} s, largest \
                 allocation {} bytes, {:.0} s",
                t.name,
                total.inputs,
                total.accepted,
                total.panics,
                total.slow,
                cfg.slow_seconds,
                total.slowest,
                engine::LARGEST_ALLOC.load(std::sync::atomic::Ordering::Relaxed),
                t0.elapsed().as_secs_f64()
            );
            use std::io::Write as _;
            let _ = std::io::stdout().flush();
        }
        for f in &total.failures {
            println!("  failure: {}", f.display());
        }
        failed |= !total.failures.is_empty();
    }
    std::process::exit(i32::from(failed));
}
