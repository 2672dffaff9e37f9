//! `jetgrout run` and `demo`: the run's options, its output folder, the signals that stop
//! it, the progress bar, and how it ends (the exit codes).

use indicatif::{ProgressBar, ProgressStyle};
use jetgrout::model::Case;
use jetgrout::run::{Progress, RunOptions, Solve, Summary, run};
use jetgrout::units::{self, Dimension};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(clap::Args, Clone, Default)]
pub struct RunArgs {
    /// Output directory (default: out/<case name>).
    #[arg(long, conflicts_with = "resume")]
    out: Option<PathBuf>,
    /// Continue the run whose outputs and checkpoint are in DIR, with the case (and flags)
    /// that started it; it finishes as the run would have without the stop, bit for bit.
    #[arg(long, value_name = "DIR", conflicts_with = "overwrite")]
    resume: Option<PathBuf>,
    /// Write a checkpoint every this much wall time, e.g. "30 s" (default "10 min"; runs
    /// also write one when stopped and at their end).
    #[arg(long, value_name = "TIME")]
    checkpoint_every: Option<String>,
    /// Write CSV frames every this many simulated seconds (overrides the case file).
    #[arg(long, value_name = "SECONDS")]
    csv_every: Option<f64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Replace an earlier run's outputs in the output directory: the files its manifest
    /// (jetgrout-outputs.txt) lists are removed first; nothing else is touched.
    #[arg(long)]
    overwrite: bool,
    /// Exit 0 even when some pressure or viscosity solve stopped short of its tolerance
    /// (by default such a run ends with status "unconverged" and exit code 3).
    #[arg(long)]
    accept_unconverged: bool,
}

/// The wall time between two checkpoints when `--checkpoint-every` is not given.
const DEFAULT_CHECKPOINT_EVERY: &str = "10 min";

/// Why the command failed, and its exit code: 2 for bad input or a run that blew up, 3 for
/// a run whose solves did not all converge.
pub enum Failure {
    Input(String),
    Unconverged(String),
    /// Stopped by SIGINT (exit 130) or SIGTERM (exit 143).
    Interrupted(String, u8),
}

/// SIGINT and SIGTERM stop a run after its current step (a second SIGINT ends the process at
/// once, exit 130): `stop` is what the run watches, the others say which signal came.
struct Signals {
    stop: Arc<AtomicBool>,
    interrupt: Arc<AtomicBool>,
    terminate: Arc<AtomicBool>,
}

impl Signals {
    fn register() -> Result<Self, String> {
        use signal_hook::consts::{SIGINT, SIGTERM};
        use signal_hook::flag;
        let s = Signals {
            stop: Arc::new(AtomicBool::new(false)),
            interrupt: Arc::new(AtomicBool::new(false)),
            terminate: Arc::new(AtomicBool::new(false)),
        };
        let err = |e: std::io::Error| format!("cannot install the signal handlers: {e}");
        flag::register_conditional_shutdown(SIGINT, 130, s.interrupt.clone()).map_err(err)?;
        for (signal, which) in [(SIGINT, &s.interrupt), (SIGTERM, &s.terminate)] {
            flag::register(signal, which.clone()).map_err(err)?;
            flag::register(signal, s.stop.clone()).map_err(err)?;
        }
        Ok(s)
    }

    /// The exit code of a run they stopped: 128 + the signal's number.
    fn exit_code(&self) -> u8 {
        if self.terminate.load(Ordering::Relaxed) && !self.interrupt.load(Ordering::Relaxed) {
            143
        } else {
            130
        }
    }
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure::Input(message)
    }
}

/// The case's `name` as the folder under out/ that a run without `--out` writes to: one plain
/// path component, so that a run never writes outside out/.
fn plain_folder_name(name: &str) -> Result<&str, String> {
    let plain = !name.is_empty()
        && name != "."
        && name != ".."
        && !name
            .chars()
            .any(|c| matches!(c, '/' | '\\' | ':') || c.is_control());
    if plain {
        Ok(name)
    } else {
        Err(format!(
            "the case's `name` = {name:?} is not a plain folder name, and a run without --out writes to out/<name>; use a name without '/', '\\', ':' or '..', or pass --out"
        ))
    }
}

/// Runs `case` as `args` say; `command` is how it was started (`jetgrout run CASE`), for
/// the line that says how to resume it.
/// `case_file` is the case's text and where it came from, kept with the outputs.
pub fn run_case(
    case: &Case,
    args: &RunArgs,
    command: &str,
    case_file: (String, String),
) -> Result<(), Failure> {
    let every = args
        .checkpoint_every
        .as_deref()
        .unwrap_or(DEFAULT_CHECKPOINT_EVERY);
    let checkpoint_every_s = units::parse(every, Dimension::Time)
        .ok()
        .filter(|s| *s > 0.0 && s.is_finite())
        .ok_or_else(|| {
            format!("--checkpoint-every must be a positive time such as \"10 min\", got {every:?}")
        })?;
    let out = match (&args.resume, &args.out) {
        (Some(dir), _) | (None, Some(dir)) => dir.clone(),
        (None, None) => PathBuf::from("out").join(plain_folder_name(&case.name)?),
    };
    if args.resume.is_none() {
        jetgrout::run::check_output_folder(&out, args.overwrite).map_err(|e| e.to_string())?;
    }
    for w in &case.warnings {
        eprintln!("warning: {w}");
    }
    if !case.numerics_overrides.is_empty() {
        eprintln!(
            "numerics: the {} scheme, with [numerics] overriding {}",
            case.scheme.name(),
            case.numerics_overrides.join(", ")
        );
    }
    if let Some(r) = &case.reduction {
        eprintln!(
            "reduced model: jets {} times wider and slower (same momentum flux), time {} times shorter (same paths)",
            r.jet_factor, r.time_factor
        );
    }
    if let Some(s) = args.csv_every
        && !(s > 0.0 && s.is_finite())
    {
        return Err(format!("--csv-every must be a positive number of seconds, got {s}").into());
    }
    let signals = Signals::register()?;
    let opts = RunOptions {
        out_dir: out.clone(),
        csv_every_s: args.csv_every,
        overwrite: args.overwrite,
        stop: Some(signals.stop.clone()),
        resume: args.resume.is_some(),
        checkpoint_every_s: Some(checkpoint_every_s),
        case_file: Some(case_file),
        command: Some(crate::command_line()),
    };
    let bar = if args.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(1000)
    };
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {wide_bar} {msg} ETA {eta}")
            .map_err(|e| e.to_string())?,
    );
    let mut update = |p: &Progress| {
        bar.set_position((1000.0 * p.time_s / p.end_time_s) as u64);
        bar.set_message(format!(
            "t = {:.4}/{} s, step {}, CG {}",
            p.time_s, p.end_time_s, p.step, p.cg_iterations
        ));
    };
    let result = run(case, &opts, &mut update);
    bar.finish_and_clear();
    let summary: Summary = result.map_err(|e| e.to_string())?;
    if !args.quiet {
        println!(
            "{}: {} particles ({} fluid), {} steps to t = {:.4} s in {:.1} s: {:.3e} particle-steps/s, CG mean {:.1} / max {} iterations; {} emitted, {} removed; outputs in {}",
            summary.case,
            summary.particles,
            summary.fluid_particles,
            summary.steps,
            summary.simulated_time_s,
            summary.wall_time_s,
            summary.particle_steps_per_s,
            summary.mean_cg_iterations,
            summary.max_cg_iterations,
            summary.emitted_particles,
            summary.removed_particles,
            out.display()
        );
    }
    if let Some(e) = &summary.first_escape {
        // Fluid leaves through the domain's bounds only where the case lets it or the run
        // has gone wrong; the run still completes, so the user is told once, on stderr.
        eprintln!(
            "warning: {} of the {} fluid particles left the domain and were removed, the first at step {} (t = {:.6} s); unless the case lets fluid go (an open top, a jet into air), the run went wrong there (docs/reliability.md)",
            summary.removed_particles,
            summary.fluid_particles + summary.emitted_particles,
            e.step,
            e.time_s
        );
    }
    if let Some(c) = &summary.column {
        println!(
            "soilcrete column (grout fraction ≥ {}): diameter {:.3} m (largest slice; formed slices {:.3} ± {:.3} m; farthest particles {:.3} m), height {:.3} m, volume {:.4} m{}, {} particles",
            c.grout_fraction_threshold,
            c.column_diameter_m,
            c.mean_diameter_m,
            c.diameter_spread_m,
            c.calliper_diameter_m,
            c.column_height_m,
            c.volume_m3,
            if summary.dimension == 3 {
                "³"
            } else {
                "² per metre"
            },
            c.soilcrete_particles
        );
    }
    if let Some(e) = &summary.estimate {
        println!(
            "analytical estimate: jet {:.1} m/s from {:.2} mm, τy {:.1} kPa: reach {:.3} m, column diameter {:.3} m",
            e.jet_velocity_m_per_s,
            e.nozzle_diameter_mm,
            e.yield_value_pa / 1e3,
            e.reach_m,
            e.column_diameter_m
        );
    }
    if summary.status == "interrupted" {
        return Err(Failure::Interrupted(
            format!(
                "interrupted at step {} (t = {:.6} s of {} s): its checkpoint, final.csv and summary.json (status \"interrupted\") are in {}; to finish it: {command} --resume {}",
                summary.steps,
                summary.simulated_time_s,
                case.end_time_s,
                out.display(),
                out.display()
            ),
            signals.exit_code(),
        ));
    }
    match &summary.first_unconverged {
        Some(u) if !args.accept_unconverged => Err(Failure::Unconverged(format!(
            "{} solves in {} steps stopped short of their tolerance, the first at step {} (t = {:.6} s): the {} solve, at relative residual {:.3e} after {} iterations; the outputs in {} are complete but may be wrong (status \"unconverged\" in summary.json); {}, or pass --accept-unconverged",
            summary.unconverged_solves,
            summary.steps,
            u.step,
            u.time_s,
            u.solve.name(),
            u.relative_residual,
            u.iterations,
            out.display(),
            if u.solve == Solve::Pressure {
                "raise [numerics] ppe_max_iterations or ppe_tolerance"
            } else {
                "shorten [time] max_step"
            }
        ))),
        _ => Ok(()),
    }
}
