//! Reverse parameter fitting and sensitivity sweeps on the virtual UCT ([`crate::uct`]).
//!
//! **Which parameter the fit moves, and why.** The paper fits by hand, moving the plastic
//! viscosity ηp or the critical shear rate γ̇c. Both move the strength only while the
//! specimen stays on its rigid branch: once it yields, the load is 2τy + 3ηp ε̇ and saturates
//! (measured: at τy = 50 kPa, ηp from 22,730 to 28,250 Pa·s moves the strength by a few per
//! cent at most once γ̇c < 1.5 ε̇). A target above that plateau cannot be bracketed by ηp or
//! γ̇c at all. The fit therefore moves the yield value τy with Cy and γ̇c held at the
//! guideline's values, so that ηp = 2 Cy τy/γ̇c follows (Eq. 8): σ/τy then depends only on
//! ε̇/γ̇c, the strength is proportional to τy, and a bracket always exists.
//!
//! The root finder is the Illinois variant of regula falsi (Dowell & Jarratt 1971), written
//! here because each evaluation is a whole simulation whose history is reported; no crate
//! offers a bracketing solver with per-evaluation callbacks and records.

use crate::guideline::SoilParameters;
use crate::uct::{self, CurvePoint, UctError, UctSettings};
use rayon::prelude::*;
use serde::Serialize;

/// One evaluation of the fit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitIteration {
    pub parameters: SoilParameters,
    pub simulated_qu_pa: f64,
    pub strain_at_peak: f64,
    #[serde(skip)]
    pub curve: Vec<CurvePoint>,
}

/// The outcome of a fit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FitResult {
    pub target_qu_pa: f64,
    pub fitted: SoilParameters,
    pub simulated_qu_pa: f64,
    pub iterations: Vec<FitIteration>,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FitError {
    #[error(transparent)]
    Uct(#[from] UctError),
    #[error("{0}")]
    Parameters(String),
    #[error("the fit could not bracket qu = {target_kpa:.2} kPa; it tried yield values {tried}")]
    NoBracket { target_kpa: f64, tried: String },
    #[error(
        "the fit did not reach 1 % of qu = {target_kpa:.2} kPa in {iterations} simulations; it tried {tried}"
    )]
    NotConverged {
        target_kpa: f64,
        iterations: usize,
        tried: String,
    },
}

/// Relative tolerance on the simulated qu.
pub const TOLERANCE: f64 = 0.01;
const MAX_EVALUATIONS: usize = 12;

/// Fits τy (with ηp from Eq. 8) until the virtual UCT gives `target_qu_pa` within 1 %.
/// `progress` is told each evaluation as it finishes.
pub fn fit(
    target_qu_pa: f64,
    yield_parameter: f64,
    critical_shear_rate_per_s: f64,
    settings: &UctSettings,
    mut progress: impl FnMut(&FitIteration),
) -> Result<FitResult, FitError> {
    let mut history: Vec<FitIteration> = Vec::new();
    let mut evaluate = |history: &mut Vec<FitIteration>, tau: f64| -> Result<f64, FitError> {
        let params = SoilParameters::from_qu(2.0 * tau, yield_parameter, critical_shear_rate_per_s)
            .map_err(|e| FitError::Parameters(e.to_string()))?;
        let r = uct::run(&params.rheology(), settings, |_, _| {})?;
        let it = FitIteration {
            parameters: params,
            simulated_qu_pa: r.peak_stress_pa,
            strain_at_peak: r.strain_at_peak,
            curve: r.curve,
        };
        progress(&it);
        history.push(it);
        Ok(r.peak_stress_pa / target_qu_pa - 1.0)
    };
    let tried = |h: &[FitIteration]| {
        h.iter()
            .map(|i| {
                format!(
                    "{:.0} Pa → {:.2} kPa",
                    i.parameters.yield_value_pa,
                    i.simulated_qu_pa / 1e3
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    // The guideline first, then proportional steps (σ ∝ τy), aimed 2 % past the target,
    // until the sign changes.
    let mut a = 0.5 * target_qu_pa;
    let mut fa = evaluate(&mut history, a)?;
    let mut converged = fa.abs() <= TOLERANCE;
    let (mut b, mut fb) = (a, fa);
    while !converged && fa.signum() == fb.signum() {
        if history.len() >= 5 {
            return Err(FitError::NoBracket {
                target_kpa: target_qu_pa / 1e3,
                tried: tried(&history),
            });
        }
        let next = (b / (1.0 + fb) * (1.0 - 0.02 * fb.signum())).clamp(0.1 * b, 10.0 * b);
        let f_next = evaluate(&mut history, next)?;
        converged = f_next.abs() <= TOLERANCE;
        if f_next.signum() == fb.signum() {
            (a, fa) = (next, f_next);
        }
        (b, fb) = (next, f_next);
    }
    // Illinois regula falsi on the bracket [a, b], fa and fb of opposite signs.
    let mut last_replaced = 0;
    while !converged {
        if history.len() >= MAX_EVALUATIONS {
            return Err(FitError::NotConverged {
                target_kpa: target_qu_pa / 1e3,
                iterations: history.len(),
                tried: tried(&history),
            });
        }
        let c = (a * fb - b * fa) / (fb - fa);
        let fc = evaluate(&mut history, c)?;
        converged = fc.abs() <= TOLERANCE;
        if fc.signum() == fb.signum() {
            (b, fb) = (c, fc);
            if last_replaced == 2 {
                fa *= 0.5;
            }
            last_replaced = 2;
        } else {
            (a, fa) = (c, fc);
            if last_replaced == 1 {
                fb *= 0.5;
            }
            last_replaced = 1;
        }
    }
    let best = history
        .iter()
        .min_by(|x, y| {
            let d = |i: &FitIteration| (i.simulated_qu_pa / target_qu_pa - 1.0).abs();
            d(x).total_cmp(&d(y))
        })
        .expect("at least one evaluation")
        .clone();
    Ok(FitResult {
        target_qu_pa,
        fitted: best.parameters,
        simulated_qu_pa: best.simulated_qu_pa,
        iterations: history,
    })
}

/// The parameter a sweep varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepParameter {
    YieldParameter,
    CriticalShearRate,
    PlasticViscosity,
}

/// One row of a sweep: the parameters and the test's outcome (the paper's Table 3 columns).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepRow {
    pub parameters: SoilParameters,
    pub simulated_qu_pa: f64,
    pub strain_at_peak: f64,
    #[serde(skip)]
    pub curve: Vec<CurvePoint>,
}

/// Runs the UCT for each value of `parameter` (in parallel), the others as in `base`.
pub fn sweep(
    base: &SoilParameters,
    parameter: SweepParameter,
    values: &[f64],
    settings: &UctSettings,
) -> Result<Vec<SweepRow>, FitError> {
    values
        .par_iter()
        .map(|&v| {
            let (tau, eta, cy) = (
                base.yield_value_pa,
                base.plastic_viscosity_pa_s,
                base.yield_parameter,
            );
            let law = match parameter {
                SweepParameter::YieldParameter => mps::Rheology::bingham(tau, eta, v),
                SweepParameter::PlasticViscosity => mps::Rheology::bingham(tau, v, cy),
                SweepParameter::CriticalShearRate => {
                    // The paper's rule (Section 4.1.1): τy and Cy fixed, ηp moves γ̇c.
                    mps::Rheology::bingham(tau, 2.0 * cy * tau / v, cy)
                }
            }
            .map_err(|e| FitError::Parameters(e.to_string()))?;
            let r = uct::run(&law, settings, |_, _| {})?;
            Ok(SweepRow {
                parameters: SoilParameters::of(2.0 * tau, &law),
                simulated_qu_pa: r.peak_stress_pa,
                strain_at_peak: r.strain_at_peak,
                curve: r.curve,
            })
        })
        .collect()
}
