//! `jetgrout`: the command line. A thin front over the `jetgrout` and `mps` crates; every
//! error is one message on stderr and exit code 2.

mod bench;

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use jetgrout::case::Case;
use jetgrout::cases;
use jetgrout::run::{Progress, RunOptions, Summary, run};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "jetgrout",
    version,
    about = "Jet grouting simulator on an MPS particle engine"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(clap::Args, Clone)]
struct RunArgs {
    /// Output directory (default: out/<case name>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write CSV frames every this many simulated seconds (overrides the case file).
    #[arg(long, value_name = "SECONDS")]
    csv_every: Option<f64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Run a case file (without one: the embedded default case).
    Run {
        case: Option<PathBuf>,
        #[command(flatten)]
        args: RunArgs,
    },
    /// List or print the embedded cases.
    Case {
        #[command(subcommand)]
        action: CaseAction,
    },
    /// Run an embedded case by name.
    Demo {
        name: String,
        #[command(flatten)]
        args: RunArgs,
    },
    /// Measure particle-steps per second and PPE iterations on the dam-break cases.
    Bench {
        /// Only the smallest case of each dimension, few steps (a smoke test).
        #[arg(long)]
        quick: bool,
    },
}

#[derive(Subcommand)]
enum CaseAction {
    /// Names and descriptions of the embedded cases.
    List,
    /// Print an embedded case file.
    Show { name: String },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match execute(cli.command.unwrap_or(Command::Run {
        case: None,
        args: RunArgs {
            out: None,
            csv_every: None,
            quiet: false,
        },
    })) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
    }
}

fn embedded(name: &str) -> Result<Case, String> {
    let text = cases::find(name).ok_or_else(|| {
        format!(
            "no embedded case \"{name}\" (available: {})",
            cases::names().join(", ")
        )
    })?;
    Case::from_toml(text, name).map_err(|e| e.to_string())
}

fn execute(command: Command) -> Result<(), String> {
    match command {
        Command::Run { case, args } => {
            let case = match case {
                Some(path) => Case::from_file(&path).map_err(|e| e.to_string())?,
                None => embedded(cases::DEFAULT)?,
            };
            run_case(&case, &args)
        }
        Command::Demo { name, args } => run_case(&embedded(&name)?, &args),
        Command::Case {
            action: CaseAction::List,
        } => {
            for name in cases::names() {
                println!("{name:16} {}", embedded(name)?.description);
            }
            Ok(())
        }
        Command::Case {
            action: CaseAction::Show { name },
        } => {
            let text = cases::find(&name).ok_or_else(|| {
                format!(
                    "no embedded case \"{name}\" (available: {})",
                    cases::names().join(", ")
                )
            })?;
            print!("{text}");
            Ok(())
        }
        Command::Bench { quick } => bench::run(quick),
    }
}

fn run_case(case: &Case, args: &RunArgs) -> Result<(), String> {
    if let Some(s) = args.csv_every
        && !(s > 0.0 && s.is_finite())
    {
        return Err(format!(
            "--csv-every must be a positive number of seconds, got {s}"
        ));
    }
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&case.name));
    let opts = RunOptions {
        out_dir: out.clone(),
        csv_every_s: args.csv_every,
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
            "{}: {} particles ({} fluid), {} steps to t = {:.4} s in {:.1} s: {:.3e} particle-steps/s, CG mean {:.1} / max {} iterations; {} removed; outputs in {}",
            summary.case,
            summary.particles,
            summary.fluid_particles,
            summary.steps,
            summary.simulated_time_s,
            summary.wall_time_s,
            summary.particle_steps_per_s,
            summary.mean_cg_iterations,
            summary.max_cg_iterations,
            summary.removed_particles,
            out.display()
        );
    }
    Ok(())
}
