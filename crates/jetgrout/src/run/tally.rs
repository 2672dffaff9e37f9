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

/// The solver statistics and wall time of a run so far.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Tally {
    pub(super) cg_total: u64,
    pub(super) cg_max: usize,
    pub(super) residual_max: f64,
    pub(super) unconverged: u64,
    pub(super) first_unconverged: Option<Unconverged>,
    pub(super) viscosity_total: u64,
    pub(super) viscosity_max: usize,
    /// Σ particles over the steps taken.
    pub(super) particle_steps: f64,
    /// Wall time of the earlier sessions of a resumed run (s).
    pub(super) earlier_wall_s: f64,
    /// The steps at which the run was resumed.
    pub(super) resumed_at_steps: Vec<u64>,
}

impl Tally {
    /// Counts one step of a simulation of `particles` particles.
    pub(super) fn record(&mut self, r: &StepReport, particles: usize) {
        self.particle_steps += particles as f64;
        self.cg_total += r.pressure.iterations as u64;
        self.cg_max = self.cg_max.max(r.pressure.iterations);
        self.residual_max = self.residual_max.max(r.pressure.relative_residual);
        self.unconverged += u64::from(!r.pressure.converged);
        if let Some(v) = r.viscosity {
            self.viscosity_total += v.iterations as u64;
            self.viscosity_max = self.viscosity_max.max(v.iterations);
            self.unconverged += u64::from(!v.converged);
        }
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
