//! `jetgrout`: the command line. A thin front over the `jetgrout` and `mps` crates; every
//! error is one message on stderr and exit code 2 (3 for a run with unconverged solves, 130
//! or 143 for one stopped by SIGINT or SIGTERM; docs/reliability.md).

mod bench;
mod plot;
mod run;
mod scaling;
mod soil;

use clap::{Parser, Subcommand};
use jetgrout::cases;
use jetgrout::guideline::{self, SoilParameters};
use jetgrout::model::Case;
use jetgrout::spray::Spray;
use jetgrout::units::{self, Dimension};
use run::{Failure, RunArgs, run_case};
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
    /// Soil bi-viscosity parameters from the unconfined compressive strength (the guideline).
    Params {
        /// Unconfined compressive strength qu, e.g. "60kPa" (a plain number is in Pa).
        #[arg(long, allow_hyphen_values = true)]
        qu: String,
        /// Yield parameter Cy.
        #[arg(long, default_value_t = guideline::YIELD_PARAMETER)]
        yield_parameter: f64,
        /// Critical shear rate γ̇c, e.g. "3.54e-4" (1/s) or "0.02124 1/min".
        #[arg(long, allow_hyphen_values = true)]
        critical_shear_rate: Option<String>,
        /// One JSON object on stdout instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Virtual unconfined compression test (JIS A 1216): stress–strain curve and qu.
    Uct {
        #[command(flatten)]
        soil: soil::SoilArgs,
        #[command(flatten)]
        args: soil::UctArgs,
    },
    /// Reverse fitting: the yield value (ηp following Eq. 8) whose virtual UCT gives qu.
    Fit {
        /// The target unconfined compressive strength, e.g. "60 kPa".
        #[arg(long, allow_hyphen_values = true)]
        qu: String,
        #[command(flatten)]
        args: soil::UctArgs,
    },
    /// Sensitivity sweep over one parameter, the others fixed (like the paper's Table 3).
    Sweep {
        #[command(flatten)]
        soil: soil::SoilArgs,
        /// yield-parameter, critical-shear-rate or plastic-viscosity.
        #[arg(long, allow_hyphen_values = true)]
        parameter: String,
        /// Comma-separated values, e.g. "4.2e-4,4.4e-4,3.8e-4".
        #[arg(long, allow_hyphen_values = true)]
        values: String,
        #[command(flatten)]
        args: soil::UctArgs,
    },
    /// Spray settings from pressure and flow (Eqs. 1–2): velocity, nozzle size, momentum, power.
    Spray {
        #[command(flatten)]
        jet: JetArgs,
        /// One JSON object on stdout instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Analytical cutting reach of the jet in a soil of strength qu (turbulent-jet decay).
    Estimate {
        #[command(flatten)]
        jet: JetArgs,
        /// Unconfined compressive strength of the soil (the yield value is qu/2).
        #[arg(long, allow_hyphen_values = true)]
        qu: String,
        /// Rod diameter, added to twice the reach for the column diameter.
        #[arg(long, allow_hyphen_values = true, default_value = "0 m")]
        rod_diameter: String,
        /// One JSON object on stdout instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Write a run folder's report.html again, from its summary, case copy and outputs.
    Report {
        /// The run's output folder.
        dir: PathBuf,
    },
    /// Chart columns of a CSV file (a run's column.csv, a UCT curve, a study table) as a PNG.
    Plot(plot::PlotArgs),
    /// Measure particle-steps per second and PPE iterations on the dam-break cases.
    Bench {
        /// Only the coarsest cases, few steps (a smoke test).
        #[arg(long)]
        quick: bool,
        /// One JSON object a case, with the keys of summary.json.
        #[arg(long)]
        json: bool,
        /// Precondition the case runs' PPE (the case key `ppe_preconditioner = "multigrid"`)
        /// and the compression test's viscosity solve by one multigrid V-cycle instead of
        /// Jacobi, to compare the two.
        #[arg(long)]
        multigrid: bool,
        /// Instead of the table: the speed-up of all threads (`RAYON_NUM_THREADS`, at least
        /// 2) over one on the 10 mm dam break, both runs in one process in alternate turns,
        /// so that both see the machine in the same seconds.
        #[arg(long, conflicts_with_all = ["quick", "multigrid"])]
        scaling: bool,
    },
}

/// A jet: pump pressure, density, and the flow or the nozzle diameter.
#[derive(clap::Args, Clone)]
struct JetArgs {
    /// Pump (jet) pressure, e.g. "18 MPa".
    #[arg(long, allow_hyphen_values = true)]
    pressure: String,
    /// Density of the jetted fluid, e.g. "1500 kg/m3" (a plain number is kg/m³).
    #[arg(long, allow_hyphen_values = true)]
    density: String,
    /// Total flow, e.g. "90 L/min".
    #[arg(long, allow_hyphen_values = true, conflicts_with = "nozzle_diameter")]
    flow: Option<String>,
    /// Diameter of each nozzle, e.g. "3.5 mm" (instead of --flow).
    #[arg(long, allow_hyphen_values = true)]
    nozzle_diameter: Option<String>,
    /// Number of nozzles.
    #[arg(long, default_value_t = 1)]
    nozzles: u32,
}

impl JetArgs {
    fn spray(&self) -> Result<Spray, String> {
        let p = quantity("pressure", &self.pressure, Dimension::Pressure)?;
        let rho = quantity("density", &self.density, Dimension::Density)?;
        let s = match (&self.flow, &self.nozzle_diameter) {
            (Some(q), None) => Spray::from_flow(
                p,
                rho,
                quantity("flow", q, Dimension::FlowRate)?,
                self.nozzles,
            ),
            (None, Some(d)) => Spray::from_nozzle(
                p,
                rho,
                quantity("nozzle-diameter", d, Dimension::Length)?,
                self.nozzles,
            ),
            _ => return Err("give --flow or --nozzle-diameter".into()),
        };
        s.map_err(|e| e.to_string())
    }
}

#[derive(Subcommand)]
enum CaseAction {
    /// Names and descriptions of the embedded cases.
    List,
    /// Print an embedded case file.
    Show { name: String },
    /// Print every setting of a numerics scheme (free-surface, viscoplastic or
    /// creeping-flow) as a [numerics] section.
    Scheme { name: String },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // The main thread joins rayon's pool as one of its workers, so every step runs on it and
    // its parallel loops start where its serial parts left the data, instead of handing
    // each step to whichever worker wakes (docs/performance.md). An error means the pool
    // already exists, which only a test harness does.
    let _ = rayon::ThreadPoolBuilder::new()
        .use_current_thread()
        .build_global();
    match execute(cli.command.unwrap_or(Command::Run {
        case: None,
        args: RunArgs::default(),
    })) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Unconverged(message)) => {
            eprintln!("error: {message}");
            ExitCode::from(3)
        }
        Err(Failure::Interrupted(message, code)) => {
            eprintln!("{message}");
            ExitCode::from(code)
        }
    }
}

/// The text of an embedded case.
fn embedded_text(name: &str) -> Result<&'static str, String> {
    cases::find(name).ok_or_else(|| {
        format!(
            "no embedded case \"{name}\" (available: {})",
            cases::names().join(", ")
        )
    })
}

/// An embedded case, read, with its text.
fn embedded(name: &str) -> Result<(Case, &'static str), String> {
    let text = embedded_text(name)?;
    Ok((
        Case::from_toml(text, name).map_err(|e| e.to_string())?,
        text,
    ))
}

/// The command line as typed, with the program named `jetgrout`, for the reports.
pub fn command_line() -> String {
    let quote = |a: String| {
        if a.is_empty() || a.contains([' ', '"', '\'', '$', '\\']) {
            format!("'{}'", a.replace('\'', "'\\''"))
        } else {
            a
        }
    };
    let args: Vec<String> = std::env::args().skip(1).map(quote).collect();
    format!("jetgrout {}", args.join(" "))
        .trim_end()
        .to_string()
}

fn execute(command: Command) -> Result<(), Failure> {
    let done: Result<(), String> = match command {
        Command::Run { case, args } => {
            let (case, text, source, command) = match case {
                Some(path) => {
                    let (case, text) = Case::from_file(&path).map_err(|e| e.to_string())?;
                    let source = path.display().to_string();
                    let command = format!("jetgrout run {source}");
                    (case, text, source, command)
                }
                None => {
                    let (case, text) = embedded(cases::DEFAULT)?;
                    let source = cases::DEFAULT.to_string();
                    (case, text.to_string(), source, "jetgrout run".to_string())
                }
            };
            return run_case(&case, &args, &command, (text, source));
        }
        Command::Demo { name, args } => {
            let (case, text) = embedded(&name)?;
            let resume = format!("jetgrout demo {name}");
            return run_case(&case, &args, &resume, (text.to_string(), name));
        }
        Command::Report { dir } => {
            let html = jetgrout::run::report::page(&dir, None)?;
            let path = dir.join(jetgrout::run::report::REPORT);
            std::fs::write(&path, html)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            println!("{}", path.display());
            Ok(())
        }
        Command::Case {
            action: CaseAction::List,
        } => {
            for name in cases::names() {
                println!("{name:16} {}", embedded(name)?.0.description);
            }
            Ok(())
        }
        Command::Case {
            action: CaseAction::Show { name },
        } => {
            print!("{}", embedded_text(&name)?);
            Ok(())
        }
        Command::Case {
            action: CaseAction::Scheme { name },
        } => {
            let scheme = mps::Scheme::from_name(&name).ok_or_else(|| {
                format!("no scheme \"{name}\" (available: {})", mps::Scheme::names())
            })?;
            print!("{}", jetgrout::case_file::scheme_section(scheme));
            Ok(())
        }
        Command::Bench {
            scaling: true,
            json,
            ..
        } => embedded("dam-break")
            .and_then(|(case, _)| scaling::run(&case, rayon::current_num_threads().max(2), json)),
        Command::Bench {
            quick,
            json,
            multigrid,
            scaling: false,
        } => bench::run(quick, json, multigrid),
        Command::Plot(a) => plot::plot(&a),
        Command::Uct { soil, args } => soil::run_uct(&soil, &args),
        Command::Spray { jet, json } => spray(&jet, json),
        Command::Estimate {
            jet,
            qu,
            rod_diameter,
            json,
        } => estimate(&jet, &qu, &rod_diameter, json),
        Command::Fit { qu, args } => soil::run_fit(&qu, &args),
        Command::Sweep {
            soil,
            parameter,
            values,
            args,
        } => soil::run_sweep(&soil, &parameter, &values, &args),
        Command::Params {
            qu,
            yield_parameter,
            critical_shear_rate,
            json,
        } => params(&qu, yield_parameter, critical_shear_rate.as_deref(), json),
    };
    done.map_err(Failure::Input)
}

/// A quantity given on the command line: a number in SI or a string with a unit.
fn quantity(flag: &str, text: &str, dim: Dimension) -> Result<f64, String> {
    let value = match text.trim().parse::<f64>() {
        Ok(v) => v,
        Err(_) => units::parse(text, dim).map_err(|e| format!("--{flag}: {e}"))?,
    };
    Ok(value)
}

fn params(qu: &str, yield_parameter: f64, rate: Option<&str>, json: bool) -> Result<(), String> {
    let qu_pa = soil::qu_pa(qu)?;
    let rate = match rate {
        Some(r) => quantity("critical-shear-rate", r, Dimension::Rate)?,
        None => guideline::CRITICAL_SHEAR_RATE_PER_S,
    };
    let s = SoilParameters::from_qu(qu_pa, yield_parameter, rate).map_err(|e| e.to_string())?;
    if json {
        println!("{}", serde_json::to_string(&s).map_err(|e| e.to_string())?);
    } else {
        println!(
            "unconfined compressive strength qu  {:>12.1} kPa",
            qu_pa / 1e3
        );
        println!(
            "yield value τy = qu/2                {:>12.1} kPa",
            s.yield_value_pa / 1e3
        );
        println!(
            "yield parameter Cy                   {:>12.3e}",
            s.yield_parameter
        );
        println!(
            "critical shear rate γ̇c              {:>12.4e} 1/s",
            s.critical_shear_rate_per_s
        );
        println!(
            "plastic viscosity ηp = 2Cy τy/γ̇c    {:>12.1} Pa·s  (Eq. 8)",
            s.plastic_viscosity_pa_s
        );
        println!(
            "ε = 2Cy/(1 + 2Cy)                    {:>12.4e}      (Eq. 10)",
            s.epsilon
        );
        println!(
            "rigid viscosity ηp/ε                 {:>12.4e} Pa·s",
            s.rigid_viscosity_pa_s
        );
    }
    Ok(())
}

fn spray(jet: &JetArgs, json: bool) -> Result<(), String> {
    let s = jet.spray()?;
    if json {
        println!("{}", serde_json::to_string(&s).map_err(|e| e.to_string())?);
    } else {
        println!(
            "jet velocity v = √(2P/ρ)        {:>10.2} m/s  (Eq. 1)",
            s.velocity_m_per_s
        );
        println!(
            "flow Q                          {:>10.2} L/min",
            s.flow_m3_per_s * 6e4
        );
        println!(
            "nozzle area A = Q/(N v)         {:>10.4e} m²   (Eq. 2, {} nozzle(s))",
            s.nozzle_area_m2, s.nozzles
        );
        println!(
            "nozzle diameter                 {:>10.3} mm",
            s.nozzle_diameter_mm
        );
        println!(
            "momentum flux ρ Q v             {:>10.1} N",
            s.momentum_flux_n
        );
        println!("hydraulic power P Q             {:>10.2} kW", s.power_kw);
    }
    Ok(())
}

fn estimate(jet: &JetArgs, qu: &str, rod: &str, json: bool) -> Result<(), String> {
    let s = jet.spray()?;
    let tau = 0.5 * soil::qu_pa(qu)?;
    let rod_m = quantity("rod-diameter", rod, Dimension::Length)?;
    if !(rod_m >= 0.0 && rod_m.is_finite()) {
        return Err(format!(
            "--rod-diameter must be zero or positive, got {rod}"
        ));
    }
    let reach = s.reach_m(tau);
    let diameter = rod_m + 2.0 * reach;
    if json {
        let v = serde_json::json!({
            "reach_m": reach,
            "column_diameter_m": diameter,
            "yield_value_pa": tau,
            "centreline_decay_k": jetgrout::spray::CENTRELINE_DECAY,
            "spray": s,
        });
        println!("{v}");
    } else {
        println!(
            "jet {:.1} m/s from {} nozzle(s) of {:.2} mm; soil yield value τy = qu/2 = {:.1} kPa",
            s.velocity_m_per_s,
            s.nozzles,
            s.nozzle_diameter_mm,
            tau / 1e3
        );
        println!(
            "reach where ρu²/2 falls to τy (u = {} u0 d/x): {:.3} m; column diameter {:.3} m",
            jetgrout::spray::CENTRELINE_DECAY,
            reach,
            diameter
        );
    }
    Ok(())
}
