//! `jetgrout bench --scaling`: the speed-up of all threads over one on the 2D dam break at
//! 10 mm (issue 19). `COPIES` identical runs on one thread and as many on all threads share
//! one process, each on its own rayon pool, and advance in turns of `TURN_STEPS` steps,
//! one run after the other. The runs are identical bit for bit, so each turn is the same
//! work in every copy, and the fastest copy of each turn leaves out the moments the host
//! slowed it. On a shared host, whose second core comes and goes within a second, this
//! repeats to a few percent where separate runs spread by a third; it leans towards the
//! pool that needs fewer free cores (docs/performance.md). The final particles of all
//! copies must agree bit for bit.

use jetgrout::model::Case;
use jetgrout::run::build;
use mps::{Particles, Simulation};
use serde::Serialize;
use std::time::Instant;

/// Steps a run takes before the next one's turn: about 40 ms of wall time on one thread,
/// long against a pool's wake-up and short against the host's drift.
const TURN_STEPS: usize = 10;

/// Identical runs of each thread count: the fastest of each turn counts.
const COPIES: usize = 3;

/// A run within this of its end has reached it (as `jetgrout run` reads its schedule).
const EPS: f64 = 1e-9;

/// What the comparison measured.
#[derive(Serialize)]
struct Scaling {
    case: String,
    spacing_m: f64,
    particles: usize,
    steps: u64,
    threads: usize,
    /// The sums over the turns of each turn's fastest copy.
    one_thread_s: f64,
    threads_s: f64,
    speed_up: f64,
    /// The same from the copies' mean times.
    mean_one_thread_s: f64,
    mean_threads_s: f64,
}

/// Runs `case` (the embedded 10 mm dam break, 1 s) on one thread and on `threads`,
/// interleaved, and prints what it measured.
pub fn run(case: &Case, threads: usize, json: bool) -> Result<(), String> {
    let r = measure(case, threads)?;
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?
        );
    } else {
        println!(
            "{} at {} m, {} particles, {} steps, fastest of {COPIES} copies a turn: 1 thread {:.3} s, {threads} threads {:.3} s, speed-up {:.3} (the copies' means: {:.3} s, {:.3} s, {:.3})",
            r.case,
            r.spacing_m,
            r.particles,
            r.steps,
            r.one_thread_s,
            r.threads_s,
            r.speed_up,
            r.mean_one_thread_s,
            r.mean_threads_s,
            r.mean_one_thread_s / r.mean_threads_s,
        );
    }
    Ok(())
}

/// Runs `case` to its end in `COPIES` copies on one thread and as many on `threads`;
/// an error if a step fails or the copies end apart by a bit.
fn measure(case: &Case, threads: usize) -> Result<Scaling, String> {
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| e.to_string())
    };
    let pools = [pool(1)?, pool(threads)?];
    let mut sims = (0..2 * COPIES)
        .map(|_| build::<2>(case).map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    let particles = sims[0].particles.len();
    // Driven from a thread outside every pool, so that no pool's worker waits on it.
    let seconds = std::thread::scope(|scope| {
        scope
            .spawn(|| interleave(&pools, &mut sims, case.end_time_s))
            .join()
            .map_err(|_| "the scaling run panicked".to_string())?
    })?;
    let p = &sims[0].particles;
    let bits = |q: &Particles<2>, i: usize| {
        (
            q.position[i].map(f64::to_bits),
            q.velocity[i].map(f64::to_bits),
            q.pressure[i].to_bits(),
        )
    };
    let same =
        |q: &Particles<2>| q.len() == p.len() && (0..p.len()).all(|i| bits(q, i) == bits(p, i));
    if !sims.iter().all(|s| same(&s.particles)) {
        return Err(format!(
            "the runs on 1 and {threads} threads ended with different particles"
        ));
    }
    Ok(Scaling {
        case: case.name.clone(),
        spacing_m: case.spacing_m,
        particles,
        steps: sims[0].steps(),
        threads,
        one_thread_s: seconds.fastest[0],
        threads_s: seconds.fastest[1],
        speed_up: seconds.fastest[0] / seconds.fastest[1],
        mean_one_thread_s: seconds.mean[0],
        mean_threads_s: seconds.mean[1],
    })
}

/// Wall times of the two thread counts.
struct Seconds {
    /// Summed over the turns, each turn's fastest copy.
    fastest: [f64; 2],
    /// The copies' mean.
    mean: [f64; 2],
}

/// Advances the runs to `end` in turns, run `i` on `pools[i % 2]`, the order of the runs
/// rotating from turn to turn.
fn interleave(
    pools: &[rayon::ThreadPool; 2],
    sims: &mut [Simulation<2>],
    end: f64,
) -> Result<Seconds, String> {
    let mut t = Seconds {
        fastest: [0.0; 2],
        mean: [0.0; 2],
    };
    let n = sims.len();
    let mut turn = 0;
    while sims[0].time_s() + EPS < end {
        let mut fastest = [f64::INFINITY; 2];
        for k in 0..n {
            let i = (k + turn) % n;
            let sim = &mut sims[i];
            let start = Instant::now();
            pools[i % 2].install(|| {
                for _ in 0..TURN_STEPS {
                    if sim.time_s() + EPS >= end {
                        break;
                    }
                    sim.step_towards(end)
                        .map_err(|e| format!("step {}: {e}", sim.steps()))?;
                }
                Ok::<(), String>(())
            })?;
            let s = start.elapsed().as_secs_f64();
            fastest[i % 2] = fastest[i % 2].min(s);
            t.mean[i % 2] += s / COPIES as f64;
        }
        (0..2).for_each(|c| t.fastest[c] += fastest[c]);
        turn += 1;
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The copies on one thread and on two end with the same particles, bit for bit, and
    /// every turn is timed.
    #[test]
    fn copies_on_one_and_two_threads_agree_bit_for_bit() {
        let (mut case, _) = crate::embedded("dam-break").unwrap();
        case.end_time_s = 0.02;
        let r = measure(&case, 2).unwrap();
        assert!(r.steps >= 2 * TURN_STEPS as u64, "{} steps", r.steps);
        assert_eq!(r.particles, 1982);
        // A turn's fastest copy takes no longer than the copies' mean.
        assert!(r.one_thread_s > 0.0 && r.one_thread_s <= r.mean_one_thread_s);
        assert!(r.threads_s > 0.0 && r.threads_s <= r.mean_threads_s);
    }
}
