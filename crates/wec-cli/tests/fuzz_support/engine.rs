//! A small mutation fuzzer for the file readers (issue 11, "fuzzing as a habit").
//!
//! Stable Rust, no dependency: `cargo-fuzz` needs nightly and a C++ toolchain for libFuzzer,
//! and the readers here are line-oriented text parsers that a structure-aware mutator
//! (numbers replaced by hostile numbers, lines dropped, repeated, swapped, cut) reaches
//! faster than a coverage-guided bit flipper starting from the same seeds.
//!
//! Every input is run under `catch_unwind`; a panic, an input slower than
//! [`Config::slow_seconds`], or (in the binaries that install [`CappedAlloc`]) a single
//! allocation above the cap is a failure, written to the failure directory for
//! reproduction. Readers must return `Ok` or an error; both are fine.
//!
//! Used by `tests/fuzz.rs` (a short run in CI) and `examples/fuzz.rs` (the long run).

// Each user of this module calls a different subset.
#![allow(dead_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::fs;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicI32, AtomicPtr, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The largest single allocation a reader may make on a fuzz input (inputs are ≤ ~100 kB):
/// 256 MiB. Above it [`CappedAlloc`] prints the current target and aborts the process.
pub const ALLOC_CAP: usize = 256 << 20;

/// A global allocator that refuses (and reports) any single allocation above
/// [`ALLOC_CAP`]: an allocation sized by a count read from a file, unbounded by the file.
pub struct CappedAlloc;

/// The message of the last panic caught (set by the engine's panic hook).
static LAST_PANIC: Mutex<String> = Mutex::new(String::new());

/// Largest single allocation seen [bytes].
pub static LARGEST_ALLOC: AtomicUsize = AtomicUsize::new(0);

/// The input being run: where it lives (valid while [`CURRENT_LEN`] > 0) and a file opened
/// before the run (its raw descriptor) that the allocation cap writes it to before aborting.
/// Writing every input to disk beforehand instead cost ~4 ms per input on ext4 (a rewrite of
/// a truncated file is flushed, `auto_da_alloc`), more than the readers themselves.
static CURRENT_PTR: AtomicPtr<u8> = AtomicPtr::new(std::ptr::null_mut());
static CURRENT_LEN: AtomicUsize = AtomicUsize::new(0);
static CURRENT_FD: AtomicI32 = AtomicI32::new(-1);

/// Write the current input to the pre-opened failure file without allocating (called just
/// before an abort).
fn dump_current() {
    use std::io::{Seek, Write};
    use std::os::fd::FromRawFd;
    let fd = CURRENT_FD.load(Ordering::SeqCst);
    let len = CURRENT_LEN.load(Ordering::SeqCst);
    let ptr = CURRENT_PTR.load(Ordering::SeqCst);
    if fd < 0 || ptr.is_null() {
        return;
    }
    // SAFETY: the descriptor is ours and stays open (ManuallyDrop); the input outlives the
    // run of the reader, which is where this is called from.
    let mut f = std::mem::ManuallyDrop::new(unsafe { fs::File::from_raw_fd(fd) });
    let bytes = unsafe { std::slice::from_raw_parts(ptr, len) };
    let _ = f.set_len(0);
    let _ = f.seek(std::io::SeekFrom::Start(0));
    let _ = f.write_all(bytes);
    let _ = f.sync_all();
}

fn cap_exceeded(msg: &[u8]) -> ! {
    dump_current();
    let _ = std::io::Write::write_all(&mut std::io::stderr(), msg);
    std::process::abort();
}

unsafe impl GlobalAlloc for CappedAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.size() > ALLOC_CAP {
            // No allocation from here: write the input and a fixed message, then abort.
            cap_exceeded(b"fuzz: single allocation above the cap; input in the failure directory (current.*)\n");
        }
        LARGEST_ALLOC.fetch_max(layout.size(), Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > ALLOC_CAP {
            cap_exceeded(b"fuzz: single reallocation above the cap; input in the failure directory (current.*)\n");
        }
        LARGEST_ALLOC.fetch_max(new_size, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// xoshiro-like 64-bit generator (SplitMix64): deterministic runs from a seed.
pub struct Rng(u64);

impl Rng {
    /// Seeded generator.
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    /// Next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `0..n` (`n ≥ 1`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Hostile tokens a careless or hostile user writes.
const TOKENS: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "infinity",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "4294967295",
    "1000000000000000000",
    "1e18",
    "0x10",
    "1,5",
    "--",
    "-",
    "+",
    "E",
    "1E",
    "1.0E+",
    ".",
    "",
    " ",
    "\t",
    "\u{feff}",
    "\0",
    "\u{fffd}",
    "é",
    "\"",
    "\\",
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "null",
    "true",
    "[]",
    "{}",
    "#",
    "\r\n",
    "\n",
];

/// One mutation of `input` (bytes), structure-aware for text.
pub fn mutate(rng: &mut Rng, input: &[u8]) -> Vec<u8> {
    let mut v = input.to_vec();
    let n_mut = 1 + rng.below(4);
    for _ in 0..n_mut {
        let len = v.len();
        match rng.below(12) {
            // Flip a bit.
            0 if len > 0 => {
                let i = rng.below(len);
                v[i] ^= 1 << rng.below(8);
            }
            // Replace a byte.
            1 if len > 0 => {
                let i = rng.below(len);
                v[i] = rng.next() as u8;
            }
            // Truncate.
            2 if len > 0 => {
                let k = rng.below(len);
                v.truncate(k);
            }
            // Delete a range.
            3 if len > 1 => {
                let a = rng.below(len);
                let b = (a + 1 + rng.below(64)).min(len);
                v.drain(a..b);
            }
            // Duplicate a range.
            4 if len > 1 => {
                let a = rng.below(len);
                let b = (a + 1 + rng.below(256)).min(len);
                let chunk = v[a..b].to_vec();
                let at = rng.below(len);
                v.splice(at..at, chunk);
            }
            // Insert a hostile token.
            5 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                let at = rng.below(len + 1);
                v.splice(at..at, t.iter().copied());
            }
            // Replace a whitespace-delimited word by a hostile token.
            6..=8 => {
                let words = word_spans(&v);
                if !words.is_empty() {
                    let (a, b) = words[rng.below(words.len())];
                    let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                    v.splice(a..b, t.iter().copied());
                }
            }
            // Line operations: drop, repeat, swap.
            _ => {
                let lines = line_spans(&v);
                if lines.len() > 1 {
                    let i = rng.below(lines.len());
                    let (a, b) = lines[i];
                    match rng.below(3) {
                        0 => {
                            v.drain(a..b);
                        }
                        1 => {
                            let l = v[a..b].to_vec();
                            v.splice(b..b, l);
                        }
                        _ => {
                            let j = rng.below(lines.len());
                            let (c, d) = lines[j];
                            if j > i && c >= b {
                                let l1 = v[a..b].to_vec();
                                let l2 = v[c..d].to_vec();
                                v.splice(c..d, l1);
                                v.splice(a..b, l2);
                            }
                        }
                    }
                }
            }
        }
    }
    v
}

/// One structure-aware mutation of a binary file (NetCDF classic: big-endian header; HDF5:
/// little-endian superblock and object headers): integers at 4- and 8-byte positions
/// (sizes, counts, offsets) replaced by boundary values or nudged, bytes flipped, ranges
/// copied, inserted or deleted (shifting every later offset), truncation. Positions are
/// drawn from the first 4 KiB (the headers) half of the time.
pub fn mutate_binary(rng: &mut Rng, input: &[u8], big_endian: bool) -> Vec<u8> {
    let mut v = input.to_vec();
    let n_mut = 1 + rng.below(3);
    for _ in 0..n_mut {
        let len = v.len();
        if len < 16 {
            v.extend((0..16).map(|_| rng.next() as u8));
            continue;
        }
        let pos = |rng: &mut Rng, w: usize| -> usize {
            let span = if rng.below(2) == 0 {
                len.min(4096)
            } else {
                len
            };
            let p = rng.below(span.saturating_sub(w).max(1));
            if rng.below(2) == 0 {
                p & !(w - 1)
            } else {
                p
            }
        };
        match rng.below(10) {
            // An integer field set to a boundary value.
            0..=2 => {
                let w = if rng.below(2) == 0 { 4 } else { 8 };
                let p = pos(rng, w);
                let vals: [u64; 12] = [
                    0,
                    1,
                    2,
                    0x7f,
                    0xff,
                    0xffff,
                    0x7fff_ffff,
                    0xffff_ffff,
                    0x8000_0000,
                    u64::MAX,
                    len as u64,
                    (len as u64).wrapping_add(rng.below(64) as u64),
                ];
                let x = vals[rng.below(vals.len())];
                write_int(&mut v, p, w, x, big_endian);
            }
            // An integer field nudged by a small amount (an off-by-some size or offset).
            3..=4 => {
                let w = if rng.below(2) == 0 { 4 } else { 8 };
                let p = pos(rng, w);
                let x = read_int(&v, p, w, big_endian);
                let d = 1 + rng.below(16) as u64;
                let y = if rng.below(2) == 0 {
                    x.wrapping_add(d)
                } else {
                    x.wrapping_sub(d)
                };
                write_int(&mut v, p, w, y, big_endian);
            }
            // Flip bits / set a byte.
            5 => {
                let p = pos(rng, 1);
                v[p] ^= 1 << rng.below(8);
            }
            6 => {
                let p = pos(rng, 1);
                v[p] = rng.next() as u8;
            }
            // Truncate (anywhere, or near the end).
            7 => {
                let k = if rng.below(2) == 0 {
                    rng.below(len)
                } else {
                    len - 1 - rng.below(len.min(64))
                };
                v.truncate(k);
            }
            // Copy a range over another (a header or a block repeated).
            8 => {
                let a = rng.below(len);
                let n = (1 + rng.below(64)).min(len - a);
                let b = rng.below(len - n + 1);
                let chunk = v[a..a + n].to_vec();
                v[b..b + n].copy_from_slice(&chunk);
            }
            // Insert or delete bytes (every later offset now points elsewhere).
            _ => {
                let p = pos(rng, 1);
                if rng.below(2) == 0 {
                    let n = 1 + rng.below(16);
                    v.splice(p..p, (0..n).map(|_| rng.next() as u8));
                } else {
                    let n = (1 + rng.below(16)).min(len - p);
                    v.drain(p..p + n);
                }
            }
        }
    }
    v
}

fn read_int(v: &[u8], p: usize, w: usize, big_endian: bool) -> u64 {
    let mut x = 0u64;
    for k in 0..w {
        let b = v.get(p + k).copied().unwrap_or(0) as u64;
        x |= if big_endian {
            b << (8 * (w - 1 - k))
        } else {
            b << (8 * k)
        };
    }
    x
}

fn write_int(v: &mut [u8], p: usize, w: usize, x: u64, big_endian: bool) {
    for k in 0..w {
        let b = if big_endian {
            (x >> (8 * (w - 1 - k))) as u8
        } else {
            (x >> (8 * k)) as u8
        };
        if let Some(slot) = v.get_mut(p + k) {
            *slot = b;
        }
    }
}

/// One mutation of an argument list (one argument per line): mostly whole-argument
/// operations — a value replaced by a hostile token, an argument dropped, repeated or moved,
/// a flag of `dict` (the seeds' flags) inserted with a value — and sometimes [`mutate`]'s
/// byte and word operations, so that most inputs get past the parser to the range checks
/// and the models.
pub fn mutate_args(rng: &mut Rng, input: &[u8], dict: &[Vec<u8>]) -> Vec<u8> {
    if rng.below(5) == 0 {
        return mutate(rng, input);
    }
    let mut args: Vec<Vec<u8>> = input.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
    for _ in 0..1 + rng.below(3) {
        let n = args.len();
        match rng.below(6) {
            // A value (not a flag) replaced by a hostile token.
            0 | 1 => {
                let values: Vec<usize> = (1..n).filter(|&i| !args[i].starts_with(b"-")).collect();
                if !values.is_empty() {
                    let i = values[rng.below(values.len())];
                    args[i] = TOKENS[rng.below(TOKENS.len())].as_bytes().to_vec();
                }
            }
            // A flag from the dictionary with a hostile or seed value.
            2 if !dict.is_empty() => {
                let at = 1 + rng.below(n.max(1));
                let f = dict[rng.below(dict.len())].clone();
                let v = TOKENS[rng.below(TOKENS.len())].as_bytes().to_vec();
                let at = at.min(args.len());
                args.splice(at..at, [f, v]);
            }
            // Drop an argument (not the subcommand).
            3 if n > 2 => {
                args.remove(1 + rng.below(n - 1));
            }
            // Repeat one.
            4 if n > 1 => {
                let i = 1 + rng.below(n - 1);
                let a = args[i].clone();
                args.insert(i, a);
            }
            // Move one.
            _ if n > 2 => {
                let i = 1 + rng.below(n - 1);
                let a = args.remove(i);
                let j = 1 + rng.below(n - 1);
                args.insert(j.min(args.len()), a);
            }
            _ => {}
        }
    }
    args.join(&b'\n')
}

fn word_spans(v: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, &c) in v.iter().enumerate() {
        let ws = c.is_ascii_whitespace() || c == b',' || c == b'[' || c == b']';
        match (start, ws) {
            (None, false) => start = Some(i),
            (Some(s), true) => {
                out.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s, v.len()));
    }
    out
}

fn line_spans(v: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut a = 0;
    for (i, &c) in v.iter().enumerate() {
        if c == b'\n' {
            out.push((a, i + 1));
            a = i + 1;
        }
    }
    if a < v.len() {
        out.push((a, v.len()));
    }
    out
}

/// Runs one input: `true` when the reader accepted it.
pub type RunFn = Box<dyn FnMut(&[u8]) -> bool>;

/// A fuzz target: seeds and a function that runs one input (returning whether the reader
/// accepted it; errors are fine).
pub struct Target {
    /// Name (used in reports and failure files).
    pub name: &'static str,
    /// Seed inputs (real files or generated ones).
    pub seeds: Vec<Vec<u8>>,
    /// Run one input; `Ok(true)` accepted, `Ok(false)` refused with an error.
    pub run: RunFn,
    /// How inputs are mutated.
    pub kind: Kind,
}

/// The mutator a target uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Text: [`mutate`].
    Text,
    /// Binary, big-endian integers (NetCDF classic): [`mutate_binary`].
    BinaryBe,
    /// Binary, little-endian integers (HDF5): [`mutate_binary`].
    BinaryLe,
    /// An argument list, one per line: [`mutate_args`] with the seeds' flags.
    Args,
}

/// Run settings.
pub struct Config {
    /// Inputs to run per target.
    pub iterations: u64,
    /// RNG seed.
    pub seed: u64,
    /// An input taking longer than this is a failure (a hang) [s].
    pub slow_seconds: f64,
    /// Where failing inputs are written.
    pub failure_dir: PathBuf,
}

/// What a run found.
#[derive(Debug, Default, Clone)]
pub struct Outcome {
    /// Inputs run.
    pub inputs: u64,
    /// Inputs the reader accepted (the rest were refused with an error).
    pub accepted: u64,
    /// Panics (the input is saved).
    pub panics: u64,
    /// Inputs slower than the limit.
    pub slow: u64,
    /// Slowest input [s].
    pub slowest: f64,
    /// Failure files written.
    pub failures: Vec<PathBuf>,
}

/// Fuzz `target` by `cfg`: seeds first, then mutations of seeds and of accepted inputs.
pub fn fuzz(target: &mut Target, cfg: &Config) -> Outcome {
    let mut rng = Rng::new(cfg.seed ^ hash(target.name));
    let mut out = Outcome::default();
    let mut pool: Vec<Vec<u8>> = target.seeds.clone();
    // The flags of the seeds (for Kind::Args).
    let mut seen_panics: Vec<String> = Vec::new();
    let mut dict: Vec<Vec<u8>> = Vec::new();
    for a in target.seeds.iter().flat_map(|s| s.split(|&b| b == b'\n')) {
        if a.starts_with(b"--") && !dict.iter().any(|d| d == a) {
            dict.push(a.to_vec());
        }
    }
    let _ = fs::create_dir_all(&cfg.failure_dir);
    let current = cfg.failure_dir.join(format!("current.{}", target.name));
    // Opened once; written only when the allocation cap aborts (dump_current).
    let current_file = fs::File::create(&current).ok();
    if let Some(f) = &current_file {
        use std::os::fd::AsRawFd;
        CURRENT_FD.store(f.as_raw_fd(), Ordering::SeqCst);
    }
    let watch = Watchdog::start(
        cfg.failure_dir.join(format!("hang-{}", target.name)),
        cfg.slow_seconds,
    );
    // Panics are caught and counted; the hook keeps the message and location (written
    // beside the saved input) instead of printing each one.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|info| {
        if let Ok(mut m) = LAST_PANIC.lock() {
            *m = info.to_string();
        }
    }));
    for k in 0..cfg.iterations {
        let input = if (k as usize) < target.seeds.len() {
            target.seeds[k as usize].clone()
        } else {
            let base = &pool[rng.below(pool.len())];
            match target.kind {
                Kind::Text => mutate(&mut rng, base),
                Kind::BinaryBe => mutate_binary(&mut rng, base, true),
                Kind::BinaryLe => mutate_binary(&mut rng, base, false),
                Kind::Args => mutate_args(&mut rng, base, &dict),
            }
        };
        CURRENT_LEN.store(input.len(), Ordering::SeqCst);
        CURRENT_PTR.store(input.as_ptr() as *mut u8, Ordering::SeqCst);
        watch.begin(&input);
        let t0 = Instant::now();
        let r = catch_unwind(AssertUnwindSafe(|| (target.run)(&input)));
        let dt = t0.elapsed().as_secs_f64();
        watch.end();
        CURRENT_PTR.store(std::ptr::null_mut(), Ordering::SeqCst);
        CURRENT_LEN.store(0, Ordering::SeqCst);
        out.inputs += 1;
        out.slowest = out.slowest.max(dt);
        match r {
            Ok(true) => {
                out.accepted += 1;
                if pool.len() < 256 && input.len() < 200_000 {
                    pool.push(input.clone());
                }
            }
            Ok(false) => {}
            Err(_) => {
                out.panics += 1;
                let msg = LAST_PANIC.lock().map(|m| m.clone()).unwrap_or_default();
                // The first panic at each location is saved (a bug fails many inputs).
                let place = msg.lines().next().unwrap_or("").to_string();
                if !seen_panics.contains(&place) && seen_panics.len() < 100 {
                    seen_panics.push(place);
                    let p = cfg
                        .failure_dir
                        .join(format!("panic-{}-{}-{k}", target.name, cfg.seed));
                    let _ = fs::write(&p, &input);
                    let _ = fs::write(p.with_extension("msg"), &msg);
                    out.failures.push(p);
                }
            }
        }
        if dt > cfg.slow_seconds {
            out.slow += 1;
            let p = cfg
                .failure_dir
                .join(format!("slow-{}-{}-{k}", target.name, cfg.seed));
            let _ = fs::write(&p, &input);
            out.failures.push(p);
        }
    }
    std::panic::set_hook(hook);
    CURRENT_FD.store(-1, Ordering::SeqCst);
    drop(current_file);
    let _ = fs::remove_file(&current);
    out
}

/// A thread that notices an input running longer than the slow limit while it still runs
/// (a true hang would otherwise stop the run with nothing saved): it writes a copy of the
/// input to `hang-TARGET` in the failure directory and says so on stderr, once per input.
struct Watchdog {
    state: Arc<WatchState>,
}

struct WatchState {
    /// Milliseconds since `epoch` when the current input started; 0 when idle.
    started_ms: AtomicU64,
    /// Incremented per input (so each one is reported at most once).
    generation: AtomicU64,
    /// A copy of the current input.
    input: Mutex<Vec<u8>>,
    epoch: Instant,
    stop: std::sync::atomic::AtomicBool,
}

impl Watchdog {
    fn start(path: PathBuf, slow_seconds: f64) -> Watchdog {
        let state = Arc::new(WatchState {
            started_ms: AtomicU64::new(0),
            generation: AtomicU64::new(0),
            input: Mutex::new(Vec::new()),
            epoch: Instant::now(),
            stop: std::sync::atomic::AtomicBool::new(false),
        });
        let s = Arc::clone(&state);
        std::thread::spawn(move || {
            let mut reported = u64::MAX;
            while !s.stop.load(Ordering::Relaxed) {
                std::thread::sleep(std::time::Duration::from_millis(500));
                let t = s.started_ms.load(Ordering::SeqCst);
                let g = s.generation.load(Ordering::SeqCst);
                if t == 0 || g == reported {
                    continue;
                }
                let now = s.epoch.elapsed().as_millis() as u64;
                if (now.saturating_sub(t)) as f64 > 1000.0 * slow_seconds {
                    if let Ok(buf) = s.input.lock() {
                        let _ = fs::write(&path, &*buf);
                    }
                    reported = g;
                    let _ = std::io::Write::write_all(
                        &mut std::io::stderr(),
                        format!(
                            "fuzz: an input has run for more than {slow_seconds} s; copy in {}\n",
                            path.display()
                        )
                        .as_bytes(),
                    );
                }
            }
        });
        Watchdog { state }
    }

    fn begin(&self, input: &[u8]) {
        if let Ok(mut buf) = self.state.input.lock() {
            buf.clear();
            buf.extend_from_slice(input);
        }
        self.state.generation.fetch_add(1, Ordering::SeqCst);
        let now = self.state.epoch.elapsed().as_millis() as u64;
        self.state.started_ms.store(now.max(1), Ordering::SeqCst);
    }

    fn end(&self) {
        self.state.started_ms.store(0, Ordering::SeqCst);
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.state.stop.store(true, Ordering::Relaxed);
    }
}

fn hash(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x1000_0000_01b3)
    })
}

/// The repository root (from this crate's manifest directory).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every reader target, seeded with the repository's real files (RM3 WAMIT trimmed to four
/// frequency groups so that one input is small, the Ex. 3.3 HydroData JSON, a sampled
/// hemisphere JSON) and generated meshes (GDF, NEMOH, ASCII and binary STL), spectrum CSV.
/// `work` is a private scratch directory for the path-based readers.
pub fn all_targets(work: &Path) -> Vec<Target> {
    let _ = fs::create_dir_all(work);
    vec![
        wamit_target(work),
        hydro_json_target(work),
        gdf_target(),
        nemoh_target(),
        stl_target(),
        spectrum_target(),
        case_toml_target(),
        netcdf_classic_target(),
        netcdf4_target(),
        bemio_target(),
        aqwa_target(),
    ]
}

/// `data` at the frequencies `keep` (indices) only.
fn keep_frequencies(data: &wec_hydro::HydroData, keep: &[usize]) -> wec_hydro::HydroData {
    let mut d = data.clone();
    d.omega = keep.iter().map(|&k| data.omega[k]).collect();
    d.added_mass = keep.iter().map(|&k| data.added_mass[k].clone()).collect();
    d.radiation_damping = keep
        .iter()
        .map(|&k| data.radiation_damping[k].clone())
        .collect();
    d.excitation = data
        .excitation
        .iter()
        .map(|h| keep.iter().map(|&k| h[k].clone()).collect())
        .collect();
    d
}

/// Small data sets for the binary writers' seeds: the analytic hemisphere at 6 frequencies
/// and the Capytaine cylinder (6 DOFs) at 6 of its 525.
fn small_data_sets() -> Vec<wec_hydro::HydroData> {
    let h = wec_hydro::Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let omega: Vec<f64> = (1..=6).map(|k| 0.4 * k as f64).collect();
    let hemi = wec_hydro::sample_hydrodynamics(&h, &omega, &[0.0]).unwrap();
    let cyl = wec_hydro::formats::netcdf::read_capytaine_nc(
        &repo_root().join("data/bem-formats/capytaine/cylinder_hydrodynamics.nc"),
    )
    .expect("Capytaine cylinder");
    let n = cyl.omega.len();
    let keep: Vec<usize> = (1..=6).map(|k| k * (n - 1) / 7).collect();
    vec![hemi, keep_frequencies(&cyl, &keep)]
}

/// Accepted data also go through the import checks (`wec_hydro::import`: Haskind, symmetry,
/// A(∞) trend, IRF decay), on one accepted input in 8: they run on whatever a reader lets
/// through.
fn post_checks(data: &wec_hydro::HydroData, input: &[u8]) {
    // Chosen by the input's hash, so that a replayed input does the same.
    if hash_bytes(input).is_multiple_of(8) {
        let _ = wec_hydro::import::import_checks(data);
    }
}

fn hash_bytes(b: &[u8]) -> u64 {
    b.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &x| {
        (h ^ x as u64).wrapping_mul(0x1000_0000_01b3)
    })
}

/// Capytaine NetCDF classic (CDF-2, what Capytaine's scipy engine writes): seeds from this
/// crate's writer (Capytaine's layout) on [`small_data_sets`] (the real files have 525
/// frequencies, too large for one input each); the reader and `check_data`, as
/// `read_capytaine_nc` runs them, without its panic guard (a decoder panic is a finding).
fn netcdf_classic_target() -> Target {
    let seeds = small_data_sets()
        .iter()
        .map(|d| wec_hydro::formats::netcdf::capytaine_nc_bytes(d).unwrap())
        .collect();
    Target {
        name: "netcdf-classic",
        seeds,
        kind: Kind::BinaryBe,
        run: Box::new(capytaine_nc_run),
    }
}

/// One input of the NetCDF targets (classic and NetCDF-4 share the reader): the reader and
/// `check_data`, as `read_capytaine_nc` runs them, without its panic guard; accepted data
/// also go to [`post_checks`].
fn capytaine_nc_run(input: &[u8]) -> bool {
    match wec_hydro::formats::netcdf::read_capytaine_nc_bytes(input.to_vec(), "fuzz.nc")
        .and_then(|d| wec_hydro::validate::check_data(&d).map(|_| d))
    {
        Ok(d) => {
            post_checks(&d, input);
            true
        }
        Err(_) => false,
    }
}

/// Capytaine NetCDF-4 (HDF5): the real file Capytaine 3.0 wrote with netCDF4 (8 frequencies,
/// 2 headings, 37 kB).
fn netcdf4_target() -> Target {
    let real = fs::read(repo_root().join("data/bem-formats/capytaine/cylinder_netcdf4.nc"))
        .expect("NetCDF-4 cylinder");
    Target {
        name: "netcdf4",
        seeds: vec![real],
        kind: Kind::BinaryLe,
        run: Box::new(capytaine_nc_run),
    }
}

/// BEMIO `.h5`: the real file BEMIO (MATLAB) wrote for the OES sphere (2.1 MB) and this
/// crate's writer on [`small_data_sets`].
fn bemio_target() -> Target {
    let mut seeds =
        vec![fs::read(repo_root().join("data/bem-formats/bemio/sphere.h5")).expect("BEMIO sphere")];
    seeds.extend(
        small_data_sets()
            .iter()
            .map(|d| wec_hydro::formats::bemio::bemio_h5_bytes(d, None).unwrap()),
    );
    Target {
        name: "bemio-h5",
        seeds,
        kind: Kind::BinaryLe,
        run: Box::new(move |input: &[u8]| {
            match wec_hydro::formats::bemio::read_bemio_h5_bytes(input.to_vec(), "fuzz.h5") {
                Ok(d) => {
                    post_checks(&d, input);
                    true
                }
                Err(_) => false,
            }
        }),
    }
}

/// AQWA `.AH1`: the real cylinder file AQWA 2020 R1 wrote (50 frequencies, 3 headings).
fn aqwa_target() -> Target {
    let real = fs::read(repo_root().join("data/bem-formats/cylinder/aqwa/cylinder.AH1"))
        .expect("AQWA cylinder");
    let path = PathBuf::from("fuzz.AH1");
    Target {
        name: "aqwa",
        seeds: vec![real],
        kind: Kind::Text,
        // As read_text_bounded decodes a file: UTF-8, else Latin-1.
        run: Box::new(move |input: &[u8]| {
            let text: std::borrow::Cow<str> = match std::str::from_utf8(input) {
                Ok(s) => s.into(),
                Err(_) => input.iter().map(|&b| b as char).collect::<String>().into(),
            };
            match wec_hydro::formats::aqwa::read_aqwa_str(&text, &path) {
                Ok(d) => {
                    post_checks(&d, input);
                    true
                }
                Err(_) => false,
            }
        }),
    }
}

/// RM3 WAMIT files trimmed to the zero/infinite-frequency groups and two mid-band
/// frequencies; an input is one of `.1`, `.3`, `.hst`, `.out` (chosen by its first byte,
/// which is dropped) mutated, the others intact.
fn wamit_target(work: &Path) -> Target {
    let dir = repo_root().join("data/rm3");
    let read = |e: &str| fs::read_to_string(dir.join(format!("rm3.{e}"))).expect("RM3 data");
    let one = read("1");
    // The zero- and infinite-frequency groups (the first two) and two mid-band frequencies
    // (the lowest finite ones hold BEM-noise negative damping that the strict reader
    // refuses when they are all a DOF has).
    let keep: Vec<String> = {
        let mut pers: Vec<String> = Vec::new();
        for l in one.lines().skip(1) {
            let p = l.split_whitespace().next().unwrap_or("").to_string();
            if !pers.contains(&p) {
                pers.push(p);
            }
        }
        let mid = pers.len() / 2;
        vec![
            pers[0].clone(),
            pers[1].clone(),
            pers[mid].clone(),
            pers[mid + 1].clone(),
        ]
    };
    let trim = |t: &str| -> String {
        let mut out = String::new();
        for (i, l) in t.lines().enumerate() {
            let p = l.split_whitespace().next().unwrap_or("");
            if i == 0 || keep.iter().any(|k| k == p) {
                out.push_str(l);
                out.push('\n');
            }
        }
        out
    };
    let files: Vec<(&'static str, String)> = vec![
        ("1", trim(&one)),
        ("3", trim(&read("3"))),
        ("hst", read("hst")),
        ("out", read("out")),
    ];
    let cfg = read("cfg");
    let mmx = read("mmx");
    let seeds = files
        .iter()
        .enumerate()
        .map(|(k, (_, t))| {
            let mut v = vec![k as u8];
            v.extend_from_slice(t.as_bytes());
            v
        })
        .collect();
    let prefix = work.join("wamit/rm3");
    Target {
        name: "wamit",
        seeds,
        // In memory (wec_hydro::wamit::read_wamit_files, the parser the path reader uses):
        // the mutated file as text (as wec_waves::files::read_text decodes it: UTF-8, a
        // leading BOM dropped), the others intact.
        kind: Kind::Text,
        run: Box::new(move |input: &[u8]| {
            if input.is_empty() {
                return false;
            }
            let k = input[0] as usize % files.len();
            let Some(text) = as_text(&input[1..]) else {
                return false;
            };
            let mut set: Vec<(&str, &str)> = files
                .iter()
                .enumerate()
                .map(|(i, (e, t))| (*e, if i == k { text } else { t.as_str() }))
                .collect();
            set.push(("cfg", &cfg));
            set.push(("mmx", &mmx));
            wec_hydro::wamit::read_wamit_files(&prefix, &set, &Default::default()).is_ok()
        }),
    }
}

/// The text a file of these bytes reads as (`wec_waves::files::read_text`): UTF-8 with a
/// leading byte-order mark dropped; `None` where that reader refuses the file.
pub fn as_text(bytes: &[u8]) -> Option<&str> {
    let s = std::str::from_utf8(bytes).ok()?;
    Some(s.strip_prefix('\u{feff}').unwrap_or(s))
}

fn hydro_json_target(work: &Path) -> Target {
    let ex33 = fs::read(repo_root().join("examples/data/ex33-a5.json")).expect("Ex. 3.3 data");
    let h = wec_hydro::Hemisphere::new(5.0, 1025.0, 9.81).unwrap();
    let omega: Vec<f64> = (1..=8).map(|k| 0.3 * k as f64).collect();
    let sampled = wec_hydro::sample_hydrodynamics(&h, &omega, &[0.0]).unwrap();
    let p = work.join("seed.json");
    wec_hydro::write_hydro_json(&sampled, &p).unwrap();
    let hemi = fs::read(&p).unwrap();
    Target {
        name: "hydro-json",
        seeds: vec![ex33, hemi],
        kind: Kind::Text,
        run: Box::new(move |input: &[u8]| match as_text(input) {
            Some(text) => wec_hydro::read_hydro_json_str(text, "fuzz.json").is_ok(),
            None => false,
        }),
    }
}

/// Small generated meshes: a hemisphere (full) and a quarter box.
fn seed_meshes() -> Vec<wec_bem::Mesh> {
    use wec_bem::mesh::generate::{hemisphere, rectangular_box};
    use wec_bem::symmetry::Symmetry;
    let h = hemisphere(5.0, 12, 4)
        .unwrap()
        .mesh(Symmetry::None)
        .unwrap()
        .part;
    let b = rectangular_box(4.0, 2.0, 1.0, 4, 2, 2).unwrap();
    vec![h, b]
}

fn gdf_text(m: &wec_bem::Mesh) -> String {
    let mut s = format!("fuzz seed\n1.0 9.81\n0 0\n{}\n", m.n_panels());
    for f in &m.faces {
        let idx = f.indices();
        for k in 0..4 {
            let p = m.vertices[idx[k.min(idx.len() - 1)]];
            s.push_str(&format!("{} {} {}\n", p.x, p.y, p.z));
        }
    }
    s
}

fn nemoh_text(m: &wec_bem::Mesh) -> String {
    let mut s = String::from("2 0\n");
    for (i, p) in m.vertices.iter().enumerate() {
        s.push_str(&format!("{} {} {} {}\n", i + 1, p.x, p.y, p.z));
    }
    s.push_str("0 0 0 0\n");
    for f in &m.faces {
        let idx = f.indices();
        let q: Vec<usize> = (0..4).map(|k| idx[k.min(idx.len() - 1)] + 1).collect();
        s.push_str(&format!("{} {} {} {}\n", q[0], q[1], q[2], q[3]));
    }
    s.push_str("0 0 0 0\n");
    s
}

fn stl_ascii(m: &wec_bem::Mesh) -> String {
    let mut s = String::from("solid fuzz\n");
    for f in &m.faces {
        let idx = f.indices();
        for tri in [[0, 1, 2], [0, 2, 3]] {
            if tri[2] >= idx.len() {
                continue;
            }
            s.push_str("facet normal 0 0 0\n outer loop\n");
            for &t in &tri {
                let p = m.vertices[idx[t]];
                s.push_str(&format!("  vertex {} {} {}\n", p.x, p.y, p.z));
            }
            s.push_str(" endloop\nendfacet\n");
        }
    }
    s.push_str("endsolid fuzz\n");
    s
}

fn stl_binary(m: &wec_bem::Mesh) -> Vec<u8> {
    let mut tris = Vec::new();
    for f in &m.faces {
        let idx = f.indices();
        tris.push([idx[0], idx[1], idx[2]]);
        if idx.len() == 4 {
            tris.push([idx[0], idx[2], idx[3]]);
        }
    }
    let mut v = vec![0u8; 80];
    v.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        v.extend_from_slice(&[0u8; 12]);
        for k in t {
            let p = m.vertices[k];
            for c in [p.x, p.y, p.z] {
                v.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        v.extend_from_slice(&[0, 0]);
    }
    v
}

fn gdf_target() -> Target {
    Target {
        name: "gdf",
        seeds: seed_meshes()
            .iter()
            .map(|m| gdf_text(m).into_bytes())
            .collect(),
        kind: Kind::Text,
        run: Box::new(|input: &[u8]| {
            let s = String::from_utf8_lossy(input);
            wec_bem::mesh::io::read_gdf_str(&s, "fuzz.gdf").is_ok()
        }),
    }
}

fn nemoh_target() -> Target {
    Target {
        name: "nemoh",
        seeds: seed_meshes()
            .iter()
            .map(|m| nemoh_text(m).into_bytes())
            .collect(),
        kind: Kind::Text,
        run: Box::new(|input: &[u8]| {
            let s = String::from_utf8_lossy(input);
            wec_bem::mesh::io::read_nemoh_str(&s, "fuzz.dat").is_ok()
        }),
    }
}

fn stl_target() -> Target {
    let ms = seed_meshes();
    let mut seeds: Vec<Vec<u8>> = ms.iter().map(|m| stl_ascii(m).into_bytes()).collect();
    seeds.extend(ms.iter().map(stl_binary));
    Target {
        name: "stl",
        seeds,
        kind: Kind::Text,
        run: Box::new(|input: &[u8]| wec_bem::mesh::io::read_stl_bytes(input, "fuzz.stl").is_ok()),
    }
}

fn spectrum_target() -> Target {
    let mut csv = String::from("omega,S\n");
    for k in 1..=20 {
        let w = 0.2 * k as f64;
        csv.push_str(&format!("{w},{}\n", (-(w - 1.0) * (w - 1.0)).exp()));
    }
    Target {
        name: "spectrum-csv",
        seeds: vec![csv.into_bytes()],
        kind: Kind::Text,
        run: Box::new(|input: &[u8]| wec_waves::Tabulated::from_csv_reader(input).is_ok()),
    }
}

/// Case files (`wec_case::file::parse`: the TOML schema, the resolver and the case checks):
/// the shipped hemisphere and Ex. 3.3 examples and generated cases that use every table
/// (`[control]`, `[[drag]]`, `[[mooring]]`, an irregular sea, the time domain). Parsed as if
/// in `examples/`, so that relative data paths resolve; not run.
pub fn case_toml_target() -> Target {
    let dir = repo_root().join("examples");
    let mut seeds: Vec<Vec<u8>> = [
        "hemisphere-optimal.toml",
        "hemisphere-latching.toml",
        "hemisphere-hydraulic.toml",
        "ex33.toml",
    ]
    .iter()
    .map(|n| fs::read(dir.join(n)).expect("example case"))
    .collect();
    let head = "[hydro.h]\nhemisphere = { radius = 5.0 }\ndensity = 1025.0\n\n[[body]]\nname = \"b\"\nhydro = \"h\"\n";
    seeds.push(
        format!(
            "{head}\n[[pto]]\nname = \"p\"\nbody = \"b\"\n\n[control]\nkind = \"optimal\"\nmax_force = 2e5\nmax_stroke = 1.5\nmax_velocity = 3.0\nharmonics = 8\ncollocation = 40\nobjective = \"electrical\"\nforce_limit_on = \"body\"\ndrive_train = {{ gear_ratio = 10.0, torque_constant = 5.0, winding_resistance = 0.1, inertia = 2.0, friction = 1.0 }}\n\n[[drag]]\nbody = \"b\"\ndrag_coefficient = 1.0\narea = 78.5\nwave_velocity = false\n\n[waves]\nkind = \"irregular\"\nspectrum = \"jonswap\"\nhs = 2.0\ntp = 10.0\nomega_min = 0.3\nomega_max = 1.5\ncomponents = 24\nseed = 3\n"
        )
        .into_bytes(),
    );
    seeds.push(
        format!(
            "title = \"t\"\n{head}\n[[pto]]\nname = \"p\"\nbody = \"b\"\ndamping = 1e5\nstiffness = -1e4\nmax_force = 1e5\ndeclutch_within = 0.2\nstroke_limit = [-2.0, 2.0]\nend_stop_stiffness = 1e7\n\n[[mooring]]\nbody = \"b\"\nstiffness = 1e4\ndamping = 1e3\n\n[waves]\nkind = \"regular\"\nheight = 2.0\nperiod = 8.0\nheading = 30.0\n\n[analysis]\ndomain = \"time\"\ndt = 0.05\nduration = 100.0\nramp = 10.0\nradiation = \"state-space\"\nmemory = 20.0\naverage_from = 50.0\nrecord_every = 2\n"
        )
        .into_bytes(),
    );
    let path = dir.join("fuzz-input.toml");
    Target {
        name: "case-toml",
        seeds,
        kind: Kind::Text,
        run: Box::new(move |input: &[u8]| match std::str::from_utf8(input) {
            Ok(text) => wec_case::file::parse(&path, text).is_ok(),
            Err(_) => false,
        }),
    }
}

/// The command-line layer: the built `wec` binary run on mutated argument lists (one
/// argument per line) of `freq`, `time`, `run` and `hydro`, in a scratch directory, with a
/// 512 MiB memory limit. A panic (exit 101), an abort or a signal, or a run past the time
/// limit is a failure (the child is killed at `kill_after` seconds). Inputs whose first
/// argument is another subcommand, or that name an output (`--out`, `--csv`, a `/`), are
/// not run: the fuzzer must not write outside its directory.
pub fn cli_process_target(bin: PathBuf, work: &Path, kill_after: f64) -> Target {
    let (seeds, allowed) = cli_setup(work);
    let work = work.to_path_buf();
    Target {
        name: "cli-args-process",
        seeds,
        kind: Kind::Args,
        run: Box::new(move |input: &[u8]| {
            use std::os::unix::ffi::OsStrExt;
            let args: Vec<&[u8]> = input.split(|&b| b == b'\n').collect();
            // An argument cannot hold a NUL byte (the OS cannot pass it).
            if !allowed(&args) || input.contains(&0) {
                return false;
            }
            let mut child = std::process::Command::new(&bin)
                .args(args.iter().map(|a| std::ffi::OsStr::from_bytes(a)))
                .current_dir(&work)
                .env("WEC_MEMORY_LIMIT", "512M")
                .stdin(std::process::Stdio::null())
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::null())
                .spawn()
                .expect("spawn wec");
            let t0 = Instant::now();
            let status = loop {
                if let Some(s) = child.try_wait().expect("wait") {
                    break Some(s);
                }
                if t0.elapsed().as_secs_f64() > kill_after {
                    let _ = child.kill();
                    let _ = child.wait();
                    break None;
                }
                std::thread::sleep(std::time::Duration::from_millis(1));
            };
            match status.map(|s| s.code()) {
                // Killed at the time limit: the engine records it as slow.
                None => false,
                Some(Some(0)) => true,
                Some(Some(2)) => false,
                Some(code) => {
                    panic!("wec exited with {code:?} (101: panic, 134/None: abort or signal)")
                }
            }
        }),
    }
}

/// The memory limit of the in-process command-line target (below [`ALLOC_CAP`], so that a
/// job the limit lets through cannot trip the allocation cap by its legitimate arrays):
/// 200 MiB.
pub const CLI_MEMORY_LIMIT: u64 = 200 << 20;

/// The command-line layer in-process: `wec_cli::run` (the function the binary is) on the
/// mutated argument list, stdout and stderr into memory and discarded. The same seeds and
/// the same rules as [`cli_process_target`], with the memory limit set to
/// [`CLI_MEMORY_LIMIT`] before each input, and these differences: an argument may hold a
/// NUL byte (in-process it can), `--memory-limit` is not run here (raising it could let a
/// job through to an allocation above the fuzzer's cap: the process target covers the flag),
/// and the argument `case.toml` names the scratch case by its full path. A panic is caught
/// by the engine like any reader's; exit codes other than 0 and 2 are failures.
pub fn cli_target(work: &Path) -> Target {
    let (seeds, allowed) = cli_setup(work);
    let case = work.join("case.toml");
    let mut out: Vec<u8> = Vec::new();
    let mut err: Vec<u8> = Vec::new();
    // WEC_FUZZ_DEBUG: print each input's exit code and first line of stderr.
    let debug = std::env::var_os("WEC_FUZZ_DEBUG").is_some();
    Target {
        name: "cli-args",
        seeds,
        kind: Kind::Args,
        run: Box::new(move |input: &[u8]| {
            use std::os::unix::ffi::OsStrExt;
            let args: Vec<&[u8]> = input.split(|&b| b == b'\n').collect();
            if !allowed(&args) || args.iter().any(|a| a.windows(6).any(|w| w == b"memory")) {
                return false;
            }
            let argv =
                std::iter::once(std::ffi::OsString::from("wec")).chain(args.iter().map(|a| {
                    if *a == b"case.toml" {
                        case.clone().into_os_string()
                    } else {
                        std::ffi::OsStr::from_bytes(a).to_os_string()
                    }
                }));
            wec_waves::limits::set_memory_limit(CLI_MEMORY_LIMIT);
            out.clear();
            err.clear();
            let code = wec_cli::run(argv, &mut out, &mut err);
            if debug {
                eprintln!(
                    "{code}: {:?} -> {}",
                    String::from_utf8_lossy(input).replace('\n', " "),
                    String::from_utf8_lossy(&err).lines().next().unwrap_or("")
                );
            }
            match code {
                0 => true,
                2 => false,
                code => panic!("wec exited with {code}"),
            }
        }),
    }
}

/// Which argument lists the command-line targets run (see [`cli_process_target`]).
type Allowed = fn(&[&[u8]]) -> bool;

/// The scratch case and the seeds of the command-line targets, and their filter.
fn cli_setup(work: &Path) -> (Vec<Vec<u8>>, Allowed) {
    let _ = fs::create_dir_all(work);
    let case = "[hydro.h]\nhemisphere = { radius = 5.0 }\n\n[[body]]\nname = \"body\"\nhydro = \"h\"\n\n[[pto]]\nname = \"pto\"\nbody = \"body\"\n\n[control]\nkind = \"optimal\"\nmax_stroke = 1.0\n\n[waves]\nkind = \"regular\"\nperiod = 9.0\namplitude = 1.0\n";
    fs::write(work.join("case.toml"), case).expect("scratch case");
    let seeds: Vec<Vec<u8>> = [
        "freq --radius 5 --period 9 --amplitude 1 --damping 1e5 --json",
        "freq --radius 5 --period 9 --amplitude 1 --optimize damping,stiffness --json",
        "freq --radius 5 --period 9 --amplitude 1 --control optimal --max-stroke 1 --max-force 3e5 --json",
        "freq --radius 5 --spectrum pm --hs 1.5 --te 9 --optimize damping --json",
        "freq --radius 5 --spectrum jonswap --hs 2 --tp 10 --gamma 2 --omega-min 0.3 --omega-max 1.5 --components 24 --control optimal --max-velocity 2 --json",
        "time --radius 5 --period 9 --amplitude 1 --damping 1e5 --duration 60 --ramp 10 --json",
        "time --radius 5 --period 9 --amplitude 1 --pto coulomb --force 1e5 --latching-r 2 --duration 60 --json",
        "time --radius 5 --spectrum pm --hs 1.5 --te 9 --damping 1e5 --duration 120 --dt 0.2 --radiation state-space --json",
        "run case.toml --json",
        "run case.toml --domain frequency --coupling off",
        "hydro hemisphere --radius 5 --omega 0.5,1,2 --json",
        "--memory-limit 1G freq --radius 5 --period 9 --amplitude 1 --damping-star 1",
    ]
    .iter()
    .map(|s| s.replace(' ', "\n").into_bytes())
    .collect();
    fn allowed(args: &[&[u8]]) -> bool {
        let first = args
            .iter()
            .find(|a| !a.starts_with(b"-") && !a.iter().all(u8::is_ascii_digit) && *a != b"1G");
        let allowed =
            matches!(first, Some(&a) if [&b"freq"[..], b"time", b"run", b"hydro"].contains(&a));
        let writes = args.iter().any(|a| {
            a.contains(&b'/')
                || a.windows(3).any(|w| w == b"out" || w == b"csv")
                || a.windows(6).any(|w| w == b"export")
        });
        allowed && !writes
    }
    (seeds, allowed)
}
