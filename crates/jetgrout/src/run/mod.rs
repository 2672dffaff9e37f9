//! Turning a [`Case`] into an engine simulation, and running it with outputs:
//! `vtk/` (VTU frames + `particles.pvd`), `frames/` (CSV frames + `times.csv`), `final.csv`
//! and `summary.json`.

mod folder;
mod numerics;
mod outputs;
mod setup;

pub use numerics::configure;
pub use setup::{apply_stage, build};

use crate::model::{Case, Scheme};
use crate::pictures;
use crate::soilcrete::{self, Column, Estimate, Tracker};
use folder::Folder;
pub use folder::{MANIFEST, check as check_output_folder};
use mps::Kind;
use mps::io::csv;
use outputs::{Outputs, frame, io_err, soilcrete_field};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{0}")]
    Setup(String),
    #[error("cannot write {path}: {reason}")]
    Output { path: String, reason: String },
    #[error("{message}; the frames written so far are kept in {out}")]
    BlewUp { message: String, out: String },
    #[error("{0}")]
    FolderInUse(String),
}

/// Options of a run beyond the case file.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    /// Overrides the case's CSV frame interval.
    pub csv_every_s: Option<f64>,
    /// Replace the files of an earlier run in `out_dir` (those its manifest lists).
    pub overwrite: bool,
    /// Set from elsewhere (a signal handler) to stop the run after its current step: it
    /// then writes its final outputs with status `"interrupted"`.
    pub stop: Option<Arc<AtomicBool>>,
}

/// What the progress display gets after each step.
pub struct Progress {
    pub time_s: f64,
    pub end_time_s: f64,
    pub step: u64,
    pub cg_iterations: usize,
}

/// The first solve of a run that stopped short of its tolerance.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Unconverged {
    pub step: u64,
    pub time_s: f64,
    /// `"pressure"` or `"viscosity"`.
    pub solve: &'static str,
    pub iterations: usize,
    pub relative_residual: f64,
}

/// The content of `summary.json`.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Summary {
    pub case: String,
    pub dimension: usize,
    /// The named numerics scheme, and the `[numerics]` keys the case overrode.
    pub scheme: Scheme,
    pub numerics_overrides: Vec<String>,
    /// `"completed"`, `"unconverged"` (some solve stopped short of its tolerance),
    /// `"interrupted"` (stopped through [`RunOptions::stop`]) or `"blew up"`.
    pub status: String,
    pub error: Option<String>,
    pub particles: usize,
    pub fluid_particles: usize,
    pub wall_particles: usize,
    pub dummy_particles: usize,
    pub removed_particles: usize,
    /// Particles the nozzles emitted.
    pub emitted_particles: usize,
    /// Volume the nozzles gave up because the way was shut (m³; m² per metre in 2D).
    pub nozzle_volume_lost_m3: f64,
    pub steps: u64,
    pub simulated_time_s: f64,
    pub wall_time_s: f64,
    pub particle_steps_per_s: f64,
    pub mean_cg_iterations: f64,
    pub max_cg_iterations: usize,
    pub max_cg_relative_residual: f64,
    pub unconverged_solves: u64,
    /// The first of them (the status is then `"unconverged"`).
    pub first_unconverged: Option<Unconverged>,
    /// Mean and largest PCG iterations of the implicit viscosity (slowest component); zero
    /// when the viscosity is explicit.
    pub mean_viscosity_iterations: f64,
    pub max_viscosity_iterations: usize,
    pub neighbour_list_builds: u64,
    pub threads: usize,
    pub vtk_frames: usize,
    pub csv_frames: usize,
    /// The force of the fluid on each body in the last step.
    pub bodies: Vec<BodyLoad>,
    /// The soilcrete column's largest diameter and height (cases with a `[column]`).
    pub column_diameter_m: Option<f64>,
    pub column_height_m: Option<f64>,
    /// The whole measurement (slices, volume, mud discharged).
    pub column: Option<Column>,
    /// The analytical estimate of the column beside it (of the real jet, in a reduced case).
    pub estimate: Option<Estimate>,
    /// The reduced model the case ran in (`[reduction]`), if any.
    pub reduction: Option<crate::model::Reduction>,
    /// The pictures written.
    pub pictures: Vec<String>,
}

/// The load on one body at the end of a run (N in 3D, N/m in 2D).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct BodyLoad {
    pub name: String,
    pub force_n: Vec<f64>,
    pub pressure_force_n: Vec<f64>,
    pub viscous_force_n: Vec<f64>,
    /// Where its rotation axis is at the end.
    pub centre_m: Vec<f64>,
}

/// Runs a case to its end time, writing every output into `opts.out_dir`.
pub fn run(
    case: &Case,
    opts: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Summary, RunError> {
    match case.dimension {
        2 => run_dim::<2>(case, opts, progress),
        _ => run_dim::<3>(case, opts, progress),
    }
}

fn run_dim<const D: usize>(
    case: &Case,
    opts: &RunOptions,
    progress: &mut dyn FnMut(&Progress),
) -> Result<Summary, RunError> {
    let mut sim = build::<D>(case)?;
    let tracker = case.column.clone().map(|c| Tracker::new(c, &sim));
    let csv_every = opts.csv_every_s.or(case.csv_every_s);
    let vtk_every = case.vtk_every_s.unwrap_or(case.end_time_s / 20.0);
    let folder = Folder::take(&opts.out_dir, opts.overwrite)?;
    let mut out = Outputs::new(folder, csv_every.is_some())?;
    let p = &sim.particles;
    let counts = (
        p.len(),
        p.count(Kind::Fluid),
        p.count(Kind::Wall),
        p.count(Kind::Dummy),
    );
    let (mut next_vtk, mut next_csv) = (0.0, 0.0);
    let (mut cg_total, mut cg_max, mut res_max, mut unconverged, mut particle_steps) =
        (0u64, 0usize, 0.0f64, 0u64, 0f64);
    let (mut visc_total, mut visc_max) = (0u64, 0usize);
    let started = Instant::now();
    let eps = 1e-12 * case.end_time_s;
    let mut failure = None;
    let mut first_unconverged = None;
    let mut interrupted = false;
    // Steps land on output times, so the output schedule changes the run; writing frames
    // at the first step past their time instead waits for a stable viscoplastic scheme
    // (docs/validation.md, dam break).
    loop {
        let t = sim.time_s();
        if t + eps >= next_vtk {
            out.vtk(&sim, tracker.as_ref())?;
            next_vtk += vtk_every;
        }
        if let Some(every) = csv_every
            && t + eps >= next_csv
        {
            out.csv(&sim)?;
            next_csv += every;
        }
        if t + eps >= case.end_time_s {
            break;
        }
        if opts
            .stop
            .as_ref()
            .is_some_and(|s| s.load(Ordering::Relaxed))
        {
            interrupted = true;
            break;
        }
        let mut target = next_vtk.min(case.end_time_s);
        if csv_every.is_some() {
            target = target.min(next_csv);
        }
        // Nozzles switch on and off at step boundaries; the schedule's stages end on them.
        for (n, spec) in sim.nozzles.iter_mut().zip(&case.nozzles) {
            n.active = t >= spec.start_s && t < spec.end_s;
        }
        target = target.min(apply_stage(case, &mut sim, t));
        let n = sim.particles.len() as f64;
        match sim.step(target - t) {
            Ok(r) => {
                particle_steps += n;
                cg_total += r.pressure.iterations as u64;
                cg_max = cg_max.max(r.pressure.iterations);
                res_max = res_max.max(r.pressure.relative_residual);
                unconverged += u64::from(!r.pressure.converged);
                if let Some(v) = r.viscosity {
                    visc_total += v.iterations as u64;
                    visc_max = visc_max.max(v.iterations);
                    unconverged += u64::from(!v.converged);
                }
                let solves = [("pressure", Some(r.pressure)), ("viscosity", r.viscosity)];
                if first_unconverged.is_none()
                    && let Some((solve, Some(stats))) = solves
                        .into_iter()
                        .find(|(_, v)| v.is_some_and(|v| !v.converged))
                {
                    first_unconverged = Some(Unconverged {
                        step: r.step,
                        time_s: r.time_s,
                        solve,
                        iterations: stats.iterations,
                        relative_residual: stats.relative_residual,
                    });
                }
                progress(&Progress {
                    time_s: r.time_s,
                    end_time_s: case.end_time_s,
                    step: r.step,
                    cg_iterations: r.pressure.iterations,
                });
            }
            Err(e) => {
                failure = Some(e.to_string());
                break;
            }
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let final_csv = out.folder.file("final.csv")?;
    let flags = tracker.as_ref().map(|t| t.flags(&sim));
    csv::write(&final_csv, &frame(&sim, &soilcrete_field(&flags))).map_err(io_err(&final_csv))?;
    let column = tracker
        .as_ref()
        .zip(flags.as_ref())
        .map(|(t, f)| t.measure(&sim, f));
    let mut pictures = Vec::new();
    if let (Some(t), Some(f), Some(c)) = (&tracker, &flags, &column) {
        let path = out.folder.file("column.csv")?;
        let mut text = String::from("z_m,diameter_m,mean_diameter_m,particles\n");
        for s in &c.slices {
            text += &format!(
                "{},{},{},{}\n",
                s.z_m, s.diameter_m, s.mean_diameter_m, s.particles
            );
        }
        std::fs::write(&path, text).map_err(io_err(&path))?;
        if c.soilcrete_particles > 0 {
            let written =
                pictures::write(&opts.out_dir, &sim, t, f, c).map_err(|e| RunError::Output {
                    path: opts.out_dir.display().to_string(),
                    reason: e.to_string(),
                })?;
            for p in &written {
                if let Some(name) = p.file_name().and_then(|n| n.to_str()) {
                    out.folder.file(name)?;
                }
            }
            pictures = written.iter().map(|p| p.display().to_string()).collect();
        }
    }
    let steps = sim.steps();
    let summary = Summary {
        case: case.name.clone(),
        dimension: D,
        scheme: case.scheme,
        numerics_overrides: case.numerics_overrides.clone(),
        status: if failure.is_some() {
            "blew up".into()
        } else if interrupted {
            "interrupted".into()
        } else if unconverged > 0 {
            "unconverged".into()
        } else {
            "completed".into()
        },
        error: failure.clone(),
        particles: counts.0,
        fluid_particles: counts.1,
        wall_particles: counts.2,
        dummy_particles: counts.3,
        removed_particles: sim.removed(),
        emitted_particles: sim.emitted(),
        nozzle_volume_lost_m3: sim.nozzles.iter().fold(0.0, |a, n| a + n.lost_m3),
        steps,
        simulated_time_s: sim.time_s(),
        wall_time_s: wall,
        particle_steps_per_s: if wall > 0.0 {
            particle_steps / wall
        } else {
            0.0
        },
        mean_cg_iterations: if steps > 0 {
            cg_total as f64 / steps as f64
        } else {
            0.0
        },
        max_cg_iterations: cg_max,
        mean_viscosity_iterations: if steps > 0 {
            visc_total as f64 / steps as f64
        } else {
            0.0
        },
        max_viscosity_iterations: visc_max,
        max_cg_relative_residual: res_max,
        unconverged_solves: unconverged,
        first_unconverged,
        neighbour_list_builds: sim.neighbour_builds(),
        threads: rayon::current_num_threads(),
        vtk_frames: out.vtk.len(),
        csv_frames: out.csv,
        bodies: sim
            .bodies
            .iter()
            .map(|b| BodyLoad {
                name: b.name.clone(),
                force_n: b.force_n().iter().copied().collect(),
                pressure_force_n: b.pressure_force_n.iter().copied().collect(),
                viscous_force_n: b.viscous_force_n.iter().copied().collect(),
                centre_m: b.centre_m.iter().copied().collect(),
            })
            .collect(),
        column_diameter_m: column.as_ref().map(|c| c.column_diameter_m),
        column_height_m: column.as_ref().map(|c| c.column_height_m),
        column,
        estimate: soilcrete::estimate(case),
        reduction: case.reduction,
        pictures,
    };
    let path = out.folder.file("summary.json")?;
    let json = serde_json::to_string_pretty(&summary).map_err(|e| RunError::Output {
        path: path.display().to_string(),
        reason: e.to_string(),
    })?;
    std::fs::write(&path, json + "\n").map_err(io_err(&path))?;
    match failure {
        Some(message) => Err(RunError::BlewUp {
            message,
            out: opts.out_dir.display().to_string(),
        }),
        None => Ok(summary),
    }
}
