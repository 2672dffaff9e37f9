//! Turning a [`Case`] into an engine simulation, and running it with outputs:
//! `vtk/` (VTU frames + `particles.pvd`), `frames/` (CSV frames + `times.csv`), `final.csv`
//! and `summary.json`.

mod checkpoint;
mod folder;
mod outputs;
pub mod report;
mod setup;
mod tally;

pub use setup::{apply_stage, build, build_with, preflight};

use crate::model::{Case, Scheme};
use crate::pictures;
use crate::soilcrete::{self, Column, Estimate, Tracker};
pub use checkpoint::CHECKPOINT;
use checkpoint::{Checkpoint, Identity};
use folder::Folder;
pub use folder::{MANIFEST, check as check_output_folder};
use mps::Kind;
use mps::io::csv;
use outputs::{Outputs, frame, io_err, soilcrete_fields};
use serde::Serialize;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use tally::Tally;
pub use tally::{Escape, Solve, Unconverged};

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
    /// Continue the run whose checkpoint `out_dir` holds (see [`checkpoint`]).
    pub resume: bool,
    /// Write a checkpoint whenever this much wall time (s) has passed since the last; runs
    /// write one at their end and when stopped in any case.
    pub checkpoint_every_s: Option<f64>,
    /// The text of the case file and where it was read from (its path, or the embedded
    /// case's name), kept in the folder (`case.toml`) and shown in the report.
    pub case_file: Option<(String, String)>,
    /// The command that started the run, for the report.
    pub command: Option<String>,
}

/// What the progress display gets after each step.
pub struct Progress {
    pub time_s: f64,
    pub end_time_s: f64,
    pub step: u64,
    pub cg_iterations: usize,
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
    /// Fluid particles that left the domain through its bounds, and the first step at which
    /// any did (outlets are counted in the column's mud discharged, not here).
    pub removed_particles: usize,
    pub first_escape: Option<Escape>,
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
    /// The steps at which the run was resumed from a checkpoint (empty: run in one go).
    pub resumed_at_steps: Vec<u64>,
    /// The jetgrout version, the command and the case file's path (or embedded name).
    pub version: String,
    pub command: Option<String>,
    pub case_source: Option<String>,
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
    // The tracker and the counts are of the initial state, on a resumed run too.
    let tracker = case.column.clone().map(|c| Tracker::new(c, &sim));
    let p = &sim.particles;
    let counts = (
        p.len(),
        p.count(Kind::Fluid),
        p.count(Kind::Wall),
        p.count(Kind::Dummy),
    );
    let csv_every = opts.csv_every_s.or(case.csv_every_s);
    let vtk_every = case.vtk_every_s.unwrap_or(case.end_time_s / 20.0);
    let id = Identity::new(case, csv_every, vtk_every);
    let (mut out, mut tally) = if opts.resume {
        let folder = Folder::resume(&opts.out_dir)?;
        let cp = checkpoint::read::<D>(&opts.out_dir, &id)?;
        sim.restore(cp.state)
            .map_err(|e| RunError::Setup(format!("cannot resume: {e}")))?;
        let mut tally = cp.tally;
        tally.resumed_at_steps.push(sim.steps());
        (Outputs::resume(folder, cp.cursors)?, tally)
    } else {
        let folder = Folder::take(&opts.out_dir, opts.overwrite)?;
        (Outputs::new(folder, csv_every.is_some())?, Tally::default())
    };
    if let Some((text, _)) = &opts.case_file {
        let path = out.folder.file(report::CASE_COPY)?;
        std::fs::write(&path, text).map_err(io_err(&path))?;
    }
    let started = Instant::now();
    let mut last_checkpoint = started;
    let eps = 1e-12 * case.end_time_s;
    let mut failure = None;
    let mut interrupted = false;
    // The loop's state between two steps, at its top once the due frames are written, is
    // what a checkpoint holds: a resumed run enters the loop there.
    let save = |out: &mut Outputs, sim: &mps::Simulation<D>, tally: &Tally| {
        let mut tally = tally.clone();
        tally.earlier_wall_s += started.elapsed().as_secs_f64();
        let cp = Checkpoint {
            state: sim.state(),
            tally,
            cursors: out.cursors.clone(),
        };
        checkpoint::write(&mut out.folder, &id, &cp)
    };
    // Frames are written at the first step at or after their time, so that the output
    // schedule never shortens a step: the run is the same with any frames or none.
    let due = |t: f64, next: &mut f64, every: f64| {
        let due = t + eps >= *next;
        while t + eps >= *next {
            *next += every;
        }
        due
    };
    loop {
        let t = sim.time_s();
        if due(t, &mut out.cursors.next_vtk_s, vtk_every) {
            out.vtk(&sim, tracker.as_ref())?;
        }
        if let Some(every) = csv_every
            && due(t, &mut out.cursors.next_csv_s, every)
        {
            out.csv(&sim)?;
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
        if opts
            .checkpoint_every_s
            .is_some_and(|every| last_checkpoint.elapsed().as_secs_f64() >= every)
        {
            save(&mut out, &sim, &tally)?;
            last_checkpoint = Instant::now();
        }
        // Nozzles switch on and off at step boundaries; the schedule's stages end on them.
        for (n, spec) in sim.nozzles.iter_mut().zip(&case.nozzles) {
            n.active = t >= spec.start_s && t < spec.end_s;
        }
        let target = case.end_time_s.min(apply_stage(case, &mut sim, t));
        let (n, removed) = (sim.particles.len(), sim.removed());
        match sim.step_towards(target) {
            Ok(r) => {
                tally.record(&r, n, sim.removed() - removed);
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
    // A run that did not blow up ends with a checkpoint, from which it can be resumed
    // (when interrupted) or its outputs written again.
    if failure.is_none() {
        save(&mut out, &sim, &tally)?;
    }
    let wall = tally.earlier_wall_s + started.elapsed().as_secs_f64();
    let final_csv = out.folder.file("final.csv")?;
    let field = tracker.as_ref().map(|t| t.field(&sim));
    csv::write(&final_csv, &frame(&sim, &soilcrete_fields(field.as_ref())))
        .map_err(io_err(&final_csv))?;
    let column = tracker
        .as_ref()
        .zip(field.as_ref())
        .map(|(t, f)| t.measure(&sim, f));
    let mut pictures = Vec::new();
    if let (Some(t), Some(f), Some(c)) = (&tracker, &field, &column) {
        let path = out.folder.file("column.csv")?;
        let mut text =
            String::from("z_m,diameter_m,calliper_diameter_m,particles,grout_fraction\n");
        for s in &c.slices {
            text += &format!(
                "{},{},{},{},{}\n",
                s.z_m, s.diameter_m, s.calliper_diameter_m, s.particles, s.grout_fraction
            );
        }
        std::fs::write(&path, text).map_err(io_err(&path))?;
        if c.soilcrete_particles > 0 {
            let written =
                pictures::write(&opts.out_dir, &sim, t, &f.soilcrete, c).map_err(|e| {
                    RunError::Output {
                        path: opts.out_dir.display().to_string(),
                        reason: e.to_string(),
                    }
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
    let (cg_total, cg_max) = tally.history.pressure_iterations();
    let (viscosity_total, viscosity_max) = tally.history.viscosity_iterations();
    let summary = Summary {
        case: case.name.clone(),
        dimension: D,
        scheme: case.scheme,
        numerics_overrides: case.numerics_overrides.clone(),
        status: if failure.is_some() {
            "blew up".into()
        } else if interrupted {
            "interrupted".into()
        } else if tally.unconverged > 0 {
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
        first_escape: tally.first_escape.clone(),
        emitted_particles: sim.emitted(),
        nozzle_volume_lost_m3: sim.nozzles.iter().fold(0.0, |a, n| a + n.lost_m3),
        steps,
        simulated_time_s: sim.time_s(),
        wall_time_s: wall,
        particle_steps_per_s: if wall > 0.0 {
            tally.particle_steps / wall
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
            viscosity_total as f64 / steps as f64
        } else {
            0.0
        },
        max_viscosity_iterations: viscosity_max,
        max_cg_relative_residual: tally.residual_max,
        unconverged_solves: tally.unconverged,
        first_unconverged: tally.first_unconverged.clone(),
        resumed_at_steps: tally.resumed_at_steps.clone(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        command: opts.command.clone(),
        case_source: opts.case_file.as_ref().map(|(_, source)| source.clone()),
        neighbour_list_builds: sim.neighbour_builds(),
        threads: rayon::current_num_threads(),
        vtk_frames: out.cursors.vtk.len(),
        csv_frames: out.cursors.csv.len(),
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
    let path = out.folder.file(report::STEPS)?;
    std::fs::write(&path, tally.history.csv()).map_err(io_err(&path))?;
    let path = out.folder.file(report::REPORT)?;
    let html = report::page(&opts.out_dir, Some(case)).map_err(|reason| RunError::Output {
        path: path.display().to_string(),
        reason,
    })?;
    std::fs::write(&path, html).map_err(io_err(&path))?;
    match failure {
        Some(message) => Err(RunError::BlewUp {
            message,
            out: opts.out_dir.display().to_string(),
        }),
        None => Ok(summary),
    }
}
