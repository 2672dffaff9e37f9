//! What a run counts as it goes (solver statistics, wall time) and where its outputs stand:
//! the run loop's own state, which a checkpoint carries.

use mps::StepReport;
use serde::{Deserialize, Serialize};

/// Which solve of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Solve {
    Pressure,
    Viscosity,
}

impl Solve {
    pub fn name(self) -> &'static str {
        match self {
            Solve::Pressure => "pressure",
            Solve::Viscosity => "viscosity",
        }
    }
}

/// The first solve of a run that stopped short of its tolerance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Unconverged {
    pub step: u64,
    pub time_s: f64,
    pub solve: Solve,
    pub iterations: usize,
    pub relative_residual: f64,
}

/// The first step at which fluid left the domain through its bounds (and was removed).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Escape {
    pub step: u64,
    pub time_s: f64,
    /// Particles that left in that step.
    pub particles: usize,
}

/// The solver statistics and wall time of a run so far (the iteration totals and maxima
/// are the step history's, [`History::pressure_iterations`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Tally {
    pub(super) residual_max: f64,
    pub(super) unconverged: u64,
    pub(super) first_unconverged: Option<Unconverged>,
    pub(super) first_escape: Option<Escape>,
    /// Σ particles over the steps taken.
    pub(super) particle_steps: f64,
    /// Wall time of the earlier sessions of a resumed run (s).
    pub(super) earlier_wall_s: f64,
    /// The steps at which the run was resumed.
    pub(super) resumed_at_steps: Vec<u64>,
    pub(super) history: History,
}

impl Tally {
    /// Counts one step of a simulation of `particles` particles, of which `escaped` left
    /// the domain through its bounds in that step.
    pub(super) fn record(&mut self, r: &StepReport, particles: usize, escaped: usize) {
        self.history.record(r);
        if escaped > 0 && self.first_escape.is_none() {
            self.first_escape = Some(Escape {
                step: r.step,
                time_s: r.time_s,
                particles: escaped,
            });
        }
        self.particle_steps += particles as f64;
        self.residual_max = self.residual_max.max(r.pressure.relative_residual);
        self.unconverged += u64::from(!r.pressure.converged);
        self.unconverged += u64::from(r.viscosity.is_some_and(|v| !v.converged));
        let solves = [
            (Solve::Pressure, Some(r.pressure)),
            (Solve::Viscosity, r.viscosity),
        ];
        if self.first_unconverged.is_none()
            && let Some((solve, Some(stats))) = solves
                .into_iter()
                .find(|(_, v)| v.is_some_and(|v| !v.converged))
        {
            self.first_unconverged = Some(Unconverged {
                step: r.step,
                time_s: r.time_s,
                solve,
                iterations: stats.iterations,
                relative_residual: stats.relative_residual,
            });
        }
    }
}

/// Where the outputs stand: the next frame times and the frames written.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Cursors {
    pub(super) next_vtk_s: f64,
    pub(super) next_csv_s: f64,
    /// The VTU frames written, with their times.
    pub(super) vtk: Vec<(f64, String)>,
    /// The times of the CSV frames written.
    pub(super) csv: Vec<f64>,
}

/// The most points the step history keeps.
const BINS: usize = 2048;

/// The history of the time step and the solver iterations, in at most [`BINS`] bins of
/// consecutive steps: when they are all full, neighbours merge and each bin takes twice as
/// many steps, so a run of any length keeps a history of bounded size (`steps.csv`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct History {
    per_bin: u64,
    bins: Vec<Bin>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Bin {
    steps: u64,
    t_end_s: f64,
    dt_min_s: f64,
    dt_sum_s: f64,
    cg_sum: u64,
    cg_max: usize,
    viscosity_sum: u64,
    viscosity_max: usize,
}

impl Bin {
    fn new() -> Self {
        Bin {
            steps: 0,
            t_end_s: 0.0,
            dt_min_s: f64::INFINITY,
            dt_sum_s: 0.0,
            cg_sum: 0,
            cg_max: 0,
            viscosity_sum: 0,
            viscosity_max: 0,
        }
    }

    fn merge(&mut self, later: &Bin) {
        self.steps += later.steps;
        self.t_end_s = later.t_end_s;
        self.dt_min_s = self.dt_min_s.min(later.dt_min_s);
        self.dt_sum_s += later.dt_sum_s;
        self.cg_sum += later.cg_sum;
        self.cg_max = self.cg_max.max(later.cg_max);
        self.viscosity_sum += later.viscosity_sum;
        self.viscosity_max = self.viscosity_max.max(later.viscosity_max);
    }
}

impl History {
    fn record(&mut self, r: &StepReport) {
        self.per_bin = self.per_bin.max(1);
        let full = |h: &History| h.bins.last().is_none_or(|b| b.steps >= h.per_bin);
        if full(self) && self.bins.len() == BINS {
            let merged = self
                .bins
                .chunks(2)
                .map(|pair| {
                    let mut b = pair[0].clone();
                    pair.iter().skip(1).for_each(|later| b.merge(later));
                    b
                })
                .collect();
            self.bins = merged;
            self.per_bin *= 2;
        }
        if full(self) {
            self.bins.push(Bin::new());
        }
        let visc = r.viscosity.map_or(0, |v| v.iterations);
        let step = Bin {
            steps: 1,
            t_end_s: r.time_s,
            dt_min_s: r.dt_s,
            dt_sum_s: r.dt_s,
            cg_sum: r.pressure.iterations as u64,
            cg_max: r.pressure.iterations,
            viscosity_sum: visc as u64,
            viscosity_max: visc,
        };
        if let Some(b) = self.bins.last_mut() {
            b.merge(&step);
        }
    }

    /// The PPE iterations of all steps: their sum and the largest.
    pub(super) fn pressure_iterations(&self) -> (u64, usize) {
        let sum = self.bins.iter().map(|b| b.cg_sum).sum();
        (sum, self.bins.iter().map(|b| b.cg_max).max().unwrap_or(0))
    }

    /// The implicit viscosity's iterations of all steps: their sum and the largest.
    pub(super) fn viscosity_iterations(&self) -> (u64, usize) {
        let sum = self.bins.iter().map(|b| b.viscosity_sum).sum();
        (
            sum,
            self.bins.iter().map(|b| b.viscosity_max).max().unwrap_or(0),
        )
    }

    /// The history as CSV, one line a bin.
    pub(super) fn csv(&self) -> String {
        let mut text = String::from(
            "steps,t_end_s,dt_min_s,dt_mean_s,cg_mean,cg_max,viscosity_mean,viscosity_max\n",
        );
        for b in &self.bins {
            let n = b.steps.max(1) as f64;
            text += &format!(
                "{},{},{},{},{},{},{},{}\n",
                b.steps,
                b.t_end_s,
                b.dt_min_s,
                b.dt_sum_s / n,
                b.cg_sum as f64 / n,
                b.cg_max,
                b.viscosity_sum as f64 / n,
                b.viscosity_max
            );
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mps::solve::SolveStats;

    /// A history longer than its bins keeps at most [`BINS`] of them, every step counted
    /// and the extremes kept.
    #[test]
    fn a_long_history_merges_its_bins() {
        let mut h = History::default();
        for k in 0..5_000u64 {
            let r = StepReport {
                step: k + 1,
                time_s: (k + 1) as f64 * 1e-3,
                dt_s: if k == 4_321 { 1e-6 } else { 1e-3 },
                pressure: SolveStats {
                    iterations: (k % 7) as usize,
                    relative_residual: 0.0,
                    converged: true,
                },
                ..Default::default()
            };
            h.record(&r);
        }
        assert!(h.bins.len() <= BINS);
        assert_eq!(h.bins.iter().map(|b| b.steps).sum::<u64>(), 5_000);
        assert_eq!(h.per_bin, 4);
        assert_eq!(h.bins.iter().map(|b| b.cg_max).max(), Some(6));
        let expected: u64 = (0..5_000u64).map(|k| k % 7).sum();
        assert_eq!(h.pressure_iterations(), (expected, 6));
        let smallest = h.bins.iter().map(|b| b.dt_min_s).fold(1.0, f64::min);
        assert_eq!(smallest, 1e-6);
        assert_eq!(h.csv().lines().count(), h.bins.len() + 1);
    }
}
