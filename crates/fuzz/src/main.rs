//! `fuzz-cases`: a structure-aware fuzzer of the case reader, on stable Rust.
//!
//! It starts from the embedded cases, mutates them, and hands each input to
//! [`Case::from_toml`], which parses, converts units and makes every check of the reader,
//! then a case that reads well to [`jetgrout::run::preflight`], the set-up's checks before
//! any allocation (the memory of the particles and of the cell grid).
//! Most mutations work on the TOML tree (a value replaced by an edge value or by another
//! key's value, a key deleted or added, an array cut or grown, a unit swapped), so that the
//! inputs get past the TOML syntax into the checks; the rest work on the text (bytes
//! inserted, deleted or repeated, lines swapped), for the syntax errors. Inputs that read
//! well join the corpus, so that mutations compound. A panic, an empty message or an input
//! that takes over a second fails the run, and each is saved to the output folder.
//!
//! cargo-fuzz would need nightly Rust and libFuzzer; this needs neither, and the same seed
//! gives the same inputs.

mod mutate;

use clap::Parser;
use jetgrout::cases;
use jetgrout::model::Case;
use rand::SeedableRng;
use rand::rngs::SmallRng;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(about = "Fuzz jetgrout's case reader with inputs mutated from the embedded cases")]
struct Args {
    /// How many inputs to try.
    #[arg(long, default_value_t = 1_000_000)]
    inputs: u64,
    /// The seed of the generator (the same seed gives the same inputs).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Where failing inputs are saved.
    #[arg(long, default_value = "target/fuzz-cases")]
    out: PathBuf,
}

/// How long one input may take to read.
const SLOW: Duration = Duration::from_secs(1);
/// The most inputs kept in the corpus besides the embedded cases.
const CORPUS_CAP: usize = 4_000;

/// Where the panic hook leaves the message and place of the last panic.
static LAST_PANIC: Mutex<Option<String>> = Mutex::new(None);

#[derive(Default)]
struct Tally {
    read: u64,
    refused: u64,
    failures: Vec<(String, String)>,
    /// Refusals by the key (or kind of error) they name.
    keys: BTreeMap<String, u64>,
    slowest: Duration,
}

fn main() -> std::process::ExitCode {
    let args = Args::parse();
    std::panic::set_hook(Box::new(|info| {
        *LAST_PANIC.lock().unwrap_or_else(|e| e.into_inner()) = Some(info.to_string());
    }));
    let seeds: Vec<String> = cases::CASES.iter().map(|(_, t)| t.to_string()).collect();
    let mut corpus = seeds.clone();
    let mut rng = SmallRng::seed_from_u64(args.seed);
    let mut tally = Tally::default();
    let started = Instant::now();
    for k in 0..args.inputs {
        let input = mutate::input(&mut rng, &corpus);
        let t0 = Instant::now();
        // The reader, then the set-up's checks before any allocation.
        let result = std::panic::catch_unwind(|| {
            Case::from_toml(&input, "fuzz.toml")
                .map_err(|e| e.to_string())
                .and_then(|case| jetgrout::run::preflight(&case).map_err(|e| e.to_string()))
        });
        let took = t0.elapsed();
        tally.slowest = tally.slowest.max(took);
        match result {
            Ok(Ok(_)) => {
                tally.read += 1;
                if corpus.len() < seeds.len() + CORPUS_CAP {
                    corpus.push(input.clone());
                } else {
                    let slot = seeds.len() + (k as usize % CORPUS_CAP);
                    corpus[slot] = input.clone();
                }
            }
            Ok(Err(message)) => {
                tally.refused += 1;
                if message.trim().is_empty() {
                    tally
                        .failures
                        .push(("an empty message".into(), input.clone()));
                }
                *tally.keys.entry(class(&message)).or_default() += 1;
            }
            Err(_) => {
                let what = LAST_PANIC
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .take()
                    .unwrap_or_default();
                tally
                    .failures
                    .push((format!("a panic: {what}"), input.clone()));
            }
        }
        if took > SLOW {
            tally
                .failures
                .push((format!("{:.1} s to read", took.as_secs_f64()), input));
        }
        if (k + 1) % (args.inputs / 10).max(1) == 0 {
            eprintln!(
                "{} inputs, {} read, {} refused, {} failures, {:.0} s",
                k + 1,
                tally.read,
                tally.refused,
                tally.failures.len(),
                started.elapsed().as_secs_f64()
            );
        }
    }
    report(&args, &tally, started.elapsed())
}

/// What a refusal names: the key of `file:line: \`key\`: ...` without its indices, or the
/// kind of error.
fn class(message: &str) -> String {
    let key = message
        .split('`')
        .nth(1)
        .filter(|_| message.contains(": `"));
    match key {
        Some(k) => k
            .split('.')
            .map(|part| part.split('[').next().unwrap_or(part))
            .collect::<Vec<_>>()
            .join("."),
        None if message.contains("TOML parse error") => {
            "(TOML: syntax, type or unknown key)".into()
        }
        None if message.contains("neighbour search") => "(set-up: cell grid)".into(),
        None if message.contains("particles needing") => "(set-up: particles)".into(),
        None => "(other)".into(),
    }
}

fn report(args: &Args, tally: &Tally, wall: Duration) -> std::process::ExitCode {
    let n = args.inputs;
    println!(
        "fuzz-cases: {n} inputs (seed {}) in {:.1} s ({:.0} inputs/s): {} read, {} refused, {} failures; slowest input {:.1} ms",
        args.seed,
        wall.as_secs_f64(),
        n as f64 / wall.as_secs_f64(),
        tally.read,
        tally.refused,
        tally.failures.len(),
        tally.slowest.as_secs_f64() * 1e3
    );
    println!("refusals by key ({} keys and kinds):", tally.keys.len());
    for (key, count) in &tally.keys {
        println!("  {count:>9}  {key}");
    }
    if tally.failures.is_empty() {
        return std::process::ExitCode::SUCCESS;
    }
    if let Err(e) = std::fs::create_dir_all(&args.out) {
        eprintln!("error: cannot create {}: {e}", args.out.display());
    }
    for (k, (what, input)) in tally.failures.iter().enumerate().take(100) {
        let path = args.out.join(format!("failure-{k:03}.toml"));
        let saved = std::fs::write(&path, input).map_or_else(
            |e| format!("(not saved: {e})"),
            |_| path.display().to_string(),
        );
        eprintln!("failure: {what}; input in {saved}");
    }
    std::process::ExitCode::FAILURE
}
