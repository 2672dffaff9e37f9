//! `jetgrout uct`, `fit` and `sweep`: the virtual compression test and what is built on it.

use crate::quantity;
use indicatif::{ProgressBar, ProgressStyle};
use jetgrout::fit::{self, FitIteration, SweepParameter};
use jetgrout::guideline::{self, SoilParameters};
use jetgrout::plots::{Plot, Series, Style, write_png};
use jetgrout::soil_report::{self as report, Made};
use jetgrout::uct::{self, CurvePoint, UctSettings};
use jetgrout::units::Dimension;
use mps::ShearRateInvariant;
use mps::terms::viscosity::ViscousForm;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The test's settings, shared by `uct`, `fit` and `sweep`.
#[derive(clap::Args, Clone)]
pub struct UctArgs {
    /// Axial strain rate, e.g. "1.45 %/min" or "2.4e-4" (1/s).
    #[arg(long, allow_hyphen_values = true, default_value = "1.45 %/min")]
    strain_rate: String,
    /// Particle spacing, e.g. "5 mm".
    #[arg(long, allow_hyphen_values = true, default_value = "5 mm")]
    spacing: String,
    /// Largest strain of one time step, e.g. "0.05 %".
    #[arg(long, allow_hyphen_values = true, default_value = "0.05 %")]
    strain_per_step: String,
    /// Strain over which the platen comes up to speed from rest, e.g. "0.1 %" ("0": full
    /// speed from the first step).
    #[arg(long, allow_hyphen_values = true, default_value = "0.1 %")]
    ramp_strain: String,
    /// Specimen diameter (width in 2D).
    #[arg(long, allow_hyphen_values = true, default_value = "50 mm")]
    diameter: String,
    /// Specimen height.
    #[arg(long, allow_hyphen_values = true, default_value = "100 mm")]
    height: String,
    /// 3 (cylinder) or 2 (plane strain).
    #[arg(long, default_value_t = 3)]
    dimension: usize,
    /// Shear-rate invariant of the rheology: tresca or von-mises.
    #[arg(long, allow_hyphen_values = true, default_value = "tresca")]
    invariant: String,
    /// Viscous operator: stress (∇·(2ηD), verified) or laplacian (η∇²u, which carries too
    /// little in 3D; kept for comparison).
    #[arg(long, allow_hyphen_values = true, default_value = "stress")]
    viscous_form: String,
    /// Soil density, e.g. "1600 kg/m3".
    #[arg(long, allow_hyphen_values = true, default_value = "1600 kg/m3")]
    density: String,
    /// Output directory.
    #[arg(long)]
    out: Option<PathBuf>,
    /// One JSON object on stdout instead of text.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

impl UctArgs {
    fn settings(&self) -> Result<UctSettings, String> {
        let invariant = match self.invariant.as_str() {
            "tresca" => ShearRateInvariant::Tresca,
            "von-mises" => ShearRateInvariant::VonMises,
            other => {
                return Err(format!(
                    "--invariant: \"{other}\" is neither \"tresca\" nor \"von-mises\""
                ));
            }
        };
        let viscous_form = match self.viscous_form.as_str() {
            "stress" => ViscousForm::Stress,
            "laplacian" => ViscousForm::Laplacian,
            other => {
                return Err(format!(
                    "--viscous-form: \"{other}\" is neither \"stress\" nor \"laplacian\""
                ));
            }
        };
        let s = UctSettings {
            dimension: self.dimension,
            diameter_m: quantity("diameter", &self.diameter, Dimension::Length)?,
            height_m: quantity("height", &self.height, Dimension::Length)?,
            spacing_m: quantity("spacing", &self.spacing, Dimension::Length)?,
            strain_rate_per_s: quantity("strain-rate", &self.strain_rate, Dimension::Rate)?,
            density_kg_per_m3: quantity("density", &self.density, Dimension::Density)?,
            strain_per_step: quantity(
                "strain-per-step",
                &self.strain_per_step,
                Dimension::Dimensionless,
            )?,
            ramp_strain: quantity("ramp-strain", &self.ramp_strain, Dimension::Dimensionless)?,
            invariant,
            viscous_form,
            ..UctSettings::default()
        };
        s.check().map_err(|e| e.to_string())?;
        Ok(s)
    }

    fn out_dir(&self, default: &str) -> Result<PathBuf, String> {
        let dir = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(default));
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("cannot create output directory {}: {e}", dir.display()))?;
        Ok(dir)
    }

    fn bar(&self, length: u64) -> ProgressBar {
        let bar = if self.quiet || self.json {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(length)
        };
        if let Ok(style) =
            ProgressStyle::with_template("{spinner} [{elapsed_precise}] {wide_bar} {msg}")
        {
            bar.set_style(style);
        }
        bar
    }
}

/// The soil of `uct`: the guideline from qu, or explicit parameters.
#[derive(clap::Args, Clone)]
pub struct SoilArgs {
    /// Unconfined compressive strength: the guideline's parameters (τy = qu/2).
    #[arg(long, allow_hyphen_values = true)]
    qu: Option<String>,
    /// Yield value τy (instead of --qu).
    #[arg(long, allow_hyphen_values = true)]
    yield_value: Option<String>,
    /// Plastic viscosity ηp (with --yield-value), e.g. "17000 Pa s".
    #[arg(long, allow_hyphen_values = true)]
    plastic_viscosity: Option<String>,
    /// Yield parameter Cy.
    #[arg(long, default_value_t = guideline::YIELD_PARAMETER)]
    yield_parameter: f64,
    /// Critical shear rate γ̇c (with --qu), e.g. "3.54e-4".
    #[arg(long, allow_hyphen_values = true)]
    critical_shear_rate: Option<String>,
}

impl SoilArgs {
    pub fn parameters(&self) -> Result<SoilParameters, String> {
        let rate = match &self.critical_shear_rate {
            Some(r) => quantity("critical-shear-rate", r, Dimension::Rate)?,
            None => guideline::CRITICAL_SHEAR_RATE_PER_S,
        };
        match (&self.qu, &self.yield_value, &self.plastic_viscosity) {
            (Some(qu), None, None) => {
                let qu = qu_pa(qu)?;
                SoilParameters::from_qu(qu, self.yield_parameter, rate).map_err(|e| e.to_string())
            }
            (None, Some(tau), Some(eta)) => {
                let tau = quantity("yield-value", tau, Dimension::Pressure)?;
                let eta = quantity("plastic-viscosity", eta, Dimension::Viscosity)?;
                let law = mps::Rheology::bingham(tau, eta, self.yield_parameter)
                    .map_err(|e| e.to_string())?;
                Ok(SoilParameters::of(2.0 * tau, &law))
            }
            _ => Err(
                "give either --qu, or --yield-value with --plastic-viscosity (and optionally --yield-parameter)"
                    .into(),
            ),
        }
    }
}

/// qu from the command line, within (0, 100 MPa]. A plain number is read in Pa, and one
/// below 1,000 (under 1 kPa, no soil) is refused as ambiguous: "60" meant 60 kPa.
pub fn qu_pa(text: &str) -> Result<f64, String> {
    if let Ok(plain) = text.trim().parse::<f64>()
        && plain.abs() < 1e3
        && plain != 0.0
    {
        return Err(format!(
            "--qu {text} has no unit and would be {plain} Pa; write it with its unit, e.g. \"{plain} kPa\""
        ));
    }
    let qu = quantity("qu", text, Dimension::Pressure)?;
    if !(qu.is_finite() && qu > 0.0) {
        return Err(format!("--qu must be positive, got {text}"));
    }
    if qu > 100e6 {
        return Err(format!(
            "--qu {text} is above 100 MPa, beyond any soil (a plain number is in Pa; write \"60 kPa\")"
        ));
    }
    Ok(qu)
}

fn parameters_json(p: &SoilParameters) -> serde_json::Value {
    json!({
        "yield_value_pa": p.yield_value_pa,
        "plastic_viscosity_pa_s": p.plastic_viscosity_pa_s,
        "yield_parameter": p.yield_parameter,
        "epsilon": p.epsilon,
        "critical_shear_rate_per_s": p.critical_shear_rate_per_s,
        "rigid_viscosity_pa_s": p.rigid_viscosity_pa_s,
    })
}

/// Writes a soil command's report.html into its output folder.
fn write_report(dir: &Path, html: &str) -> Result<(), String> {
    let path = dir.join("report.html");
    std::fs::write(&path, html).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn write_curve(path: &Path, curve: &[CurvePoint]) -> Result<(), String> {
    let mut text = String::from("strain_percent,stress_kpa,bottom_stress_kpa\n");
    for c in curve {
        text.push_str(&format!(
            "{},{},{}\n",
            100.0 * c.strain,
            c.stress_pa / 1e3,
            c.bottom_stress_pa / 1e3
        ));
    }
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn curve_series(label: String, curve: &[CurvePoint], style: Style) -> Series {
    Series {
        label,
        points: curve.iter().map(CurvePoint::percent_kpa).collect(),
        style,
    }
}

fn plot(path: &Path, title: String, series: Vec<Series>) -> Result<(), String> {
    let plot = Plot {
        title,
        x_label: "axial strain (%)".into(),
        y_label: "axial stress (kPa)".into(),
        series,
        x_range: None,
        y_range: None,
    };
    write_png(&plot, path).map_err(|e| e.to_string())
}

pub fn run_uct(soil: &SoilArgs, args: &UctArgs) -> Result<(), String> {
    let params = soil.parameters()?;
    let settings = args.settings()?;
    let dir = args.out_dir("uct")?;
    let bar = args.bar(1000);
    let start = Instant::now();
    let result = uct::run(&params.rheology(), &settings, |strain, stress| {
        bar.set_position((1000.0 * strain / settings.max_strain) as u64);
        bar.set_message(format!(
            "strain {:.2} %, stress {:.2} kPa",
            100.0 * strain,
            stress / 1e3
        ));
    });
    bar.finish_and_clear();
    let r = result.map_err(|e| e.to_string())?;
    let wall = start.elapsed().as_secs_f64();
    write_curve(&dir.join("stress_strain.csv"), &r.curve)?;
    let reference = uct::homogeneous_stress_pa(
        &params.rheology(),
        settings.strain_rate_per_s,
        settings.dimension,
        settings.invariant,
    );
    plot(
        &dir.join("stress_strain.png"),
        format!(
            "virtual UCT: τy {:.1} kPa, ηp {:.0} Pa·s, Cy {:.0e}",
            params.yield_value_pa / 1e3,
            params.plastic_viscosity_pa_s,
            params.yield_parameter
        ),
        vec![curve_series("jetgrout".into(), &r.curve, Style::Line)],
    )?;
    let made = Made {
        settings: &settings,
        wall_s: wall,
        command: &crate::command_line(),
    };
    write_report(&dir, &report::uct_page(&params, &r, reference, &made))?;
    if args.json {
        let v = json!({
            "peak_stress_kpa": r.peak_stress_pa / 1e3,
            "strain_at_peak_percent": 100.0 * r.strain_at_peak,
            "stop": r.stop,
            "homogeneous_stress_kpa": reference / 1e3,
            "parameters": parameters_json(&params),
            "strain_rate_per_s": settings.strain_rate_per_s,
            "spacing_m": settings.spacing_m,
            "dimension": settings.dimension,
            "particles": r.particles,
            "steps": r.steps,
            "mean_viscosity_iterations": r.mean_viscosity_iterations,
            "mean_pressure_iterations": r.mean_pressure_iterations,
            "wall_time_s": wall,
            "out": dir.display().to_string(),
        });
        println!("{v}");
    } else {
        println!(
            "peak stress {:.2} kPa at {:.3} % strain ({:?}); homogeneous-compression reference {:.2} kPa",
            r.peak_stress_pa / 1e3,
            100.0 * r.strain_at_peak,
            r.stop,
            reference / 1e3
        );
        println!(
            "{} particles ({} in the specimen), {} steps in {:.1} s; outputs in {}",
            r.particles,
            r.specimen_particles,
            r.steps,
            wall,
            dir.display()
        );
    }
    Ok(())
}

pub fn run_fit(qu: &str, args: &UctArgs) -> Result<(), String> {
    let target = qu_pa(qu)?;
    let settings = args.settings()?;
    let dir = args.out_dir("fit")?;
    let bar = args.bar(12);
    let start = Instant::now();
    let quiet = args.quiet || args.json;
    let result = fit::fit(
        target,
        guideline::YIELD_PARAMETER,
        guideline::CRITICAL_SHEAR_RATE_PER_S,
        &settings,
        |it: &FitIteration| {
            bar.inc(1);
            if !quiet {
                bar.println(format!(
                    "τy {:>10.1} Pa, ηp {:>10.1} Pa·s → qu {:.2} kPa ({:+.2} %)",
                    it.parameters.yield_value_pa,
                    it.parameters.plastic_viscosity_pa_s,
                    it.simulated_qu_pa / 1e3,
                    100.0 * (it.simulated_qu_pa / target - 1.0)
                ));
            }
        },
    );
    bar.finish_and_clear();
    let r = result.map_err(|e| e.to_string())?;
    let mut text = String::from(
        "iteration,yield_value_pa,plastic_viscosity_pa_s,simulated_qu_kpa,strain_at_peak_percent\n",
    );
    for (k, it) in r.iterations.iter().enumerate() {
        text.push_str(&format!(
            "{},{},{},{},{}\n",
            k + 1,
            it.parameters.yield_value_pa,
            it.parameters.plastic_viscosity_pa_s,
            it.simulated_qu_pa / 1e3,
            100.0 * it.strain_at_peak
        ));
    }
    let history = dir.join("fit_history.csv");
    std::fs::write(&history, text)
        .map_err(|e| format!("cannot write {}: {e}", history.display()))?;
    let mut series: Vec<Series> = r
        .iterations
        .iter()
        .enumerate()
        .map(|(k, it)| {
            curve_series(
                format!("{}: τy {:.0} Pa", k + 1, it.parameters.yield_value_pa),
                &it.curve,
                Style::Line,
            )
        })
        .collect();
    let x_max = r
        .iterations
        .iter()
        .flat_map(|i| i.curve.last())
        .map(|c| 100.0 * c.strain)
        .fold(0.0, f64::max);
    series.push(Series {
        label: format!("target qu {:.2} kPa", target / 1e3),
        points: vec![(0.0, target / 1e3), (x_max, target / 1e3)],
        style: Style::Dashed,
    });
    plot(
        &dir.join("fit_curves.png"),
        format!("fit to qu = {:.2} kPa", target / 1e3),
        series,
    )?;
    let made = Made {
        settings: &settings,
        wall_s: start.elapsed().as_secs_f64(),
        command: &crate::command_line(),
    };
    write_report(&dir, &report::fit_page(&r, &made))?;
    if args.json {
        let v = json!({
            "target_qu_kpa": target / 1e3,
            "simulated_qu_kpa": r.simulated_qu_pa / 1e3,
            "iterations": r.iterations.len(),
            "fitted": parameters_json(&r.fitted),
            "history": r.iterations.iter().map(|i| json!({
                "yield_value_pa": i.parameters.yield_value_pa,
                "plastic_viscosity_pa_s": i.parameters.plastic_viscosity_pa_s,
                "simulated_qu_kpa": i.simulated_qu_pa / 1e3,
                "strain_at_peak_percent": 100.0 * i.strain_at_peak,
            })).collect::<Vec<_>>(),
            "wall_time_s": start.elapsed().as_secs_f64(),
            "out": dir.display().to_string(),
        });
        println!("{v}");
    } else {
        println!(
            "fitted τy {:.1} Pa, ηp {:.1} Pa·s (Cy {:.0e}, γ̇c {:.3e} 1/s): simulated qu {:.2} kPa for {:.2} kPa, {} simulations in {:.1} s; outputs in {}",
            r.fitted.yield_value_pa,
            r.fitted.plastic_viscosity_pa_s,
            r.fitted.yield_parameter,
            r.fitted.critical_shear_rate_per_s,
            r.simulated_qu_pa / 1e3,
            target / 1e3,
            r.iterations.len(),
            start.elapsed().as_secs_f64(),
            dir.display()
        );
    }
    Ok(())
}

pub fn run_sweep(
    soil: &SoilArgs,
    parameter: &str,
    values: &str,
    args: &UctArgs,
) -> Result<(), String> {
    let base = soil.parameters()?;
    let settings = args.settings()?;
    let parameter_name = parameter;
    let (parameter, dim) = match parameter {
        "yield-parameter" => (SweepParameter::YieldParameter, None),
        "critical-shear-rate" => (SweepParameter::CriticalShearRate, Some(Dimension::Rate)),
        "plastic-viscosity" => (SweepParameter::PlasticViscosity, Some(Dimension::Viscosity)),
        other => {
            return Err(format!(
                "--parameter: \"{other}\" is not one of yield-parameter, critical-shear-rate, plastic-viscosity"
            ));
        }
    };
    let values: Vec<f64> = values
        .split(',')
        .map(|v| match dim {
            Some(d) => quantity("values", v, d),
            None => v
                .trim()
                .parse::<f64>()
                .map_err(|_| format!("--values: \"{v}\" is not a number")),
        })
        .collect::<Result<_, _>>()?;
    if values.is_empty() {
        return Err("--values needs at least one value".into());
    }
    let dir = args.out_dir("sweep")?;
    let start = Instant::now();
    let rows = fit::sweep(&base, parameter, &values, &settings).map_err(|e| e.to_string())?;
    let mut text = String::from(
        "yield_value_pa,yield_parameter,plastic_viscosity_pa_s,critical_shear_rate_per_s,output_strength_kpa,strain_percent\n",
    );
    for r in &rows {
        let p = &r.parameters;
        text.push_str(&format!(
            "{},{},{},{},{},{}\n",
            p.yield_value_pa,
            p.yield_parameter,
            p.plastic_viscosity_pa_s,
            p.critical_shear_rate_per_s,
            r.simulated_qu_pa / 1e3,
            100.0 * r.strain_at_peak
        ));
    }
    let table = dir.join("sweep.csv");
    std::fs::write(&table, &text).map_err(|e| format!("cannot write {}: {e}", table.display()))?;
    let series = rows
        .iter()
        .map(|r| {
            let p = &r.parameters;
            curve_series(
                format!(
                    "Cy {:.0e}, ηp {:.0}, γ̇c {:.2e}",
                    p.yield_parameter, p.plastic_viscosity_pa_s, p.critical_shear_rate_per_s
                ),
                &r.curve,
                Style::Line,
            )
        })
        .collect();
    plot(&dir.join("sweep.png"), "sensitivity sweep".into(), series)?;
    let made = Made {
        settings: &settings,
        wall_s: start.elapsed().as_secs_f64(),
        command: &crate::command_line(),
    };
    let name = parameter_name.replace('-', " ");
    write_report(&dir, &report::sweep_page(&name, &rows, &made))?;
    if args.json {
        let v = json!({
            "rows": rows.iter().map(|r| json!({
                "parameters": parameters_json(&r.parameters),
                "simulated_qu_kpa": r.simulated_qu_pa / 1e3,
                "strain_at_peak_percent": 100.0 * r.strain_at_peak,
            })).collect::<Vec<_>>(),
            "wall_time_s": start.elapsed().as_secs_f64(),
            "out": dir.display().to_string(),
        });
        println!("{v}");
    } else {
        println!(
            "{:>10} {:>8} {:>12} {:>12} {:>12} {:>9}",
            "τy (Pa)", "Cy", "ηp (Pa·s)", "γ̇c (1/s)", "qu (kPa)", "strain %"
        );
        for r in &rows {
            let p = &r.parameters;
            println!(
                "{:>10.0} {:>8.1e} {:>12.0} {:>12.3e} {:>12.2} {:>9.3}",
                p.yield_value_pa,
                p.yield_parameter,
                p.plastic_viscosity_pa_s,
                p.critical_shear_rate_per_s,
                r.simulated_qu_pa / 1e3,
                100.0 * r.strain_at_peak
            );
        }
        println!(
            "{} tests in {:.1} s; outputs in {}",
            rows.len(),
            start.elapsed().as_secs_f64(),
            dir.display()
        );
    }
    Ok(())
}
