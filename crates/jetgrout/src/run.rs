//! Turning a [`Case`] into an engine simulation, and running it with outputs:
//! `vtk/` (VTU frames + `particles.pvd`), `frames/` (CSV frames + `times.csv`), `final.csv`
//! and `summary.json`.

use crate::model::{Case, RegionKind, RegionShape, Scheme};
use crate::pictures;
use crate::soilcrete::{self, Column, Estimate, Tracker};
use mps::bodies::{Body, Nozzle, Outlet};
use mps::geometry::{self, GeometryError, Region, Role, Shape};
use mps::io::{Field, Frame, csv, vtu};
use mps::terms::collision::Collision;
use mps::terms::pressure::{PpeSource, PressureGradient, WallPressure};
use mps::terms::repulsion::PairRepulsion;
use mps::terms::shifting::Shifting;
use mps::terms::viscosity::ViscousForm;
use mps::{Config, Domain, Kernel, Kind, Material, Simulation, Vect};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("{0}")]
    Setup(String),
    #[error("cannot write {path}: {reason}")]
    Output { path: String, reason: String },
    #[error("{message}; the frames written so far are kept in {out}")]
    BlewUp { message: String, out: String },
}

/// Bytes of memory one particle needs, counting its neighbour list and PPE row.
fn bytes_per_particle(dim: usize) -> f64 {
    if dim == 2 { 1_000.0 } else { 4_000.0 }
}

fn available_memory_bytes() -> f64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| {
                    l.split_whitespace()
                        .nth(1)
                        .and_then(|k| k.parse::<f64>().ok())
                })
        })
        .map_or(8.0 * 1024f64.powi(3), |kib| kib * 1024.0)
}

fn vect<const D: usize>(v: &[f64]) -> Vect<D> {
    Vect::<D>::from_iterator(v.iter().copied())
}

/// Builds the engine simulation of a case (dimension `D` must match the case).
pub fn build<const D: usize>(case: &Case) -> Result<Simulation<D>, RunError> {
    assert_eq!(
        case.dimension, D,
        "build::<{D}> called for a {}D case",
        case.dimension
    );
    let n = &case.numerics;
    let mut domain = Domain::<D>::new(vect(&case.domain_min), vect(&case.domain_max));
    for a in 0..D {
        domain.periodic[a] = case.periodic[a];
    }
    let kernel = Kernel::new(D, case.spacing_m, n.re_number_density, n.re_laplacian);
    let regions: Vec<Region<D>> = case
        .regions
        .iter()
        .filter(|r| r.kind != RegionKind::Outlet)
        .map(|r| Region {
            shape: shape(&r.shape),
            role: match r.kind {
                RegionKind::Fluid => Role::Fluid,
                RegionKind::Void => Role::Void,
                _ => Role::Wall,
            },
            material: r.material as u16,
            body: r.body.map_or(mps::NO_BODY, |b| b as u16),
        })
        .collect();
    let estimate = geometry::estimate_count(&domain, case.spacing_m, kernel.re_max(), &regions);
    let need = estimate * bytes_per_particle(D);
    let have = available_memory_bytes();
    if need > 0.8 * have {
        return Err(RunError::Setup(format!(
            "spacing {} m would create about {:.3e} particles needing about {:.1} GiB, more than the {:.1} GiB of memory available; use a coarser spacing",
            case.spacing_m,
            estimate,
            need / 1024f64.powi(3),
            have / 1024f64.powi(3)
        )));
    }
    let particles = geometry::fill(&domain, case.spacing_m, kernel.re_max(), &regions).map_err(|e| {
        RunError::Setup(match e {
            GeometryError::OutsideDomain { index } => {
                // The index counts the regions handed to the engine, outlets left out.
                let index = (0..case.regions.len())
                    .filter(|&k| case.regions[k].kind != RegionKind::Outlet)
                    .nth(index)
                    .unwrap_or(index);
                format!(
                "region[{index}] ({}) lies outside the domain (tank walls add {:.4} m around the tank)",
                describe(&case.regions[index].shape),
                geometry::wall_depth(kernel.re_max(), case.spacing_m).ceil() * case.spacing_m
            )
            }
            GeometryError::NoFluid => "no fluid particle: every fluid region lies inside a wall or outside the domain".into(),
        })
    })?;
    let mut config = Config::new(domain, case.spacing_m);
    config.kernel = kernel;
    config.gravity_m_per_s2 = vect(&case.gravity_m_per_s2);
    config.courant = case.courant;
    config.max_time_step_s = case.max_time_step_s;
    config.min_time_step_s = case.min_time_step_s;
    config.first_time_step_s = case.first_time_step_s;
    config.pressure.source = if n.number_density_source {
        PpeSource::NumberDensity {
            relaxation: n.density_relaxation,
        }
    } else {
        PpeSource::Mixed {
            blend: n.source_blend,
        }
    };
    config.pressure.max_density_error = n.max_density_error;
    config.pressure.compressibility_per_pa = n.compressibility_per_pa;
    config.pressure.solver.relative_tolerance = n.ppe_tolerance;
    config.pressure.solver.max_iterations = n.ppe_max_iterations;
    config.pressure.clamp_negative = n.clamp_negative_pressure;
    config.pressure.gradient = if n.corrected_gradient {
        PressureGradient::Corrected
    } else {
        PressureGradient::MinimumPressure
    };
    config.pressure.wall_pressure = if n.extrapolated_wall_pressure {
        WallPressure::Extrapolated
    } else {
        WallPressure::Solved
    };
    config.pressure.incremental = n.incremental_pressure;
    config.viscous_form = if n.stress_viscosity {
        ViscousForm::Stress
    } else {
        ViscousForm::Laplacian
    };
    config.smagorinsky = (n.smagorinsky > 0.0).then_some(n.smagorinsky);
    config.pair_repulsion = (n.pair_repulsion > 0.0).then_some(PairRepulsion {
        coefficient: n.pair_repulsion,
    });
    config.shifting = (n.shifting > 0.0).then_some(Shifting {
        coefficient: n.shifting,
    });
    config.collision = n.collision.then_some(Collision {
        distance_ratio: n.collision_distance,
        restitution: n.restitution,
    });
    config.free_surface.number_density_ratio = n.surface_number_density_ratio;
    config.free_surface.neighbour_ratio = n.surface_neighbour_ratio;
    config.neighbour_skin_ratio = n.neighbour_skin;
    config.reorder_every = n.reorder_every;
    config.max_velocity_m_per_s = n.max_velocity_m_per_s;
    let materials = case
        .materials
        .iter()
        .map(|m| {
            Material::new(&m.name, m.density_kg_per_m3, m.rheology)
                .with_surface_tension(m.surface_tension_n_per_m)
        })
        .collect();
    let mut sim = Simulation::new(config, particles, materials);
    sim.set_bodies(
        case.bodies
            .iter()
            .map(|b| {
                let mut body = Body::new(b.name.clone(), vect(&b.centre_m));
                body.velocity_m_per_s = vect(&b.velocity_m_per_s);
                body.angular_velocity_rad_per_s = b.angular_velocity_rad_per_s;
                body
            })
            .collect(),
    );
    sim.outlets = case
        .regions
        .iter()
        .filter(|r| r.kind == RegionKind::Outlet)
        .map(|r| Outlet::new(shape(&r.shape), r.body))
        .collect();
    sim.nozzles = case
        .nozzles
        .iter()
        .map(|n| Nozzle {
            material: n.material as u16,
            body: n.body,
            position_m: vect(&n.position_m),
            direction: vect(&n.direction),
            speed_m_per_s: n.speed_m_per_s,
            flow_m3_per_s: n.flow_m3_per_s,
            // Rounded up, so that one row per 0.9 l0 of travel carries at least Q.
            across: ((n.diameter_m / case.spacing_m - 1e-9).ceil() as usize).max(1),
            pending_m3: 0.0,
            impulse_n_s: 0.0,
            lost_m3: 0.0,
            active: n.start_s <= 0.0,
        })
        .collect();
    Ok(sim)
}

fn shape<const D: usize>(s: &RegionShape) -> Shape<D> {
    match s {
        RegionShape::Box { min, max } => Shape::Box {
            min: vect(min),
            max: vect(max),
        },
        RegionShape::Cylinder {
            base,
            axis,
            radius_m,
            height_m,
        } => Shape::Cylinder {
            base: vect(base),
            axis: vect(axis),
            radius: *radius_m,
            height: *height_m,
        },
        RegionShape::Tank {
            inner_min,
            inner_max,
            open_top,
        } => Shape::Tank {
            inner_min: vect(inner_min),
            inner_max: vect(inner_max),
            open_top: *open_top,
        },
        RegionShape::Ball { centre, radius_m } => Shape::Ball {
            centre: vect(centre),
            radius: *radius_m,
        },
        RegionShape::Mesh(m) => Shape::Mesh(m.clone()),
    }
}

fn describe(s: &RegionShape) -> String {
    match s {
        RegionShape::Box { min, max } => format!("box {min:?}..{max:?}"),
        RegionShape::Cylinder {
            base,
            radius_m,
            height_m,
            ..
        } => format!("cylinder at {base:?}, r {radius_m}, h {height_m}"),
        RegionShape::Tank {
            inner_min,
            inner_max,
            ..
        } => format!("tank {inner_min:?}..{inner_max:?}"),
        RegionShape::Ball { centre, radius_m } => format!("ball at {centre:?}, r {radius_m}"),
        RegionShape::Mesh(m) => format!("STL mesh spanning {:?}", m.bounds()),
    }
}

/// Sets the motion of the scheduled bodies and the spray of their nozzles for time `t`
/// (after the last stage they stop and their nozzles close); returns the end of the current
/// stage (infinite without one).
pub fn apply_stage<const D: usize>(case: &Case, sim: &mut Simulation<D>, t: f64) -> f64 {
    let eps = 1e-9;
    let mut start = 0.0;
    let mut current = None;
    for st in &case.stages {
        if current.is_none() && t < start + st.duration_s - eps {
            current = Some((st, start + st.duration_s));
        }
        start += st.duration_s;
    }
    for st in &case.stages {
        let b = &mut sim.bodies[st.body];
        b.velocity_m_per_s = Vect::<D>::zeros();
        b.angular_velocity_rad_per_s = 0.0;
        for n in sim.nozzles.iter_mut().filter(|n| n.body == Some(st.body)) {
            n.active = false;
        }
    }
    let Some((st, end)) = current else {
        return f64::INFINITY;
    };
    let b = &mut sim.bodies[st.body];
    b.velocity_m_per_s[D - 1] = st.vertical_speed_m_per_s;
    b.angular_velocity_rad_per_s = st.angular_velocity_rad_per_s;
    if let Some(spray) = &st.spray {
        let count = sim
            .nozzles
            .iter()
            .filter(|n| n.body == Some(st.body))
            .count();
        for n in sim.nozzles.iter_mut().filter(|n| n.body == Some(st.body)) {
            n.active = true;
            n.material = spray.material as u16;
            n.speed_m_per_s = spray.speed_m_per_s;
            n.flow_m3_per_s = spray.flow_m3_per_s / count as f64;
        }
    }
    end
}

/// Options of a run beyond the case file.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    /// Overrides the case's CSV frame interval.
    pub csv_every_s: Option<f64>,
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

struct Outputs {
    dir: PathBuf,
    vtk: Vec<(f64, String)>,
    csv: usize,
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> RunError + '_ {
    move |e| RunError::Output {
        path: path.display().to_string(),
        reason: e.to_string(),
    }
}

impl Outputs {
    fn new(dir: &Path, csv: bool) -> Result<Self, RunError> {
        for sub in [dir.to_path_buf(), dir.join("vtk")]
            .iter()
            .chain(csv.then(|| dir.join("frames")).iter())
        {
            std::fs::create_dir_all(sub).map_err(io_err(sub))?;
        }
        if csv {
            let t = dir.join("frames/times.csv");
            std::fs::write(&t, "frame,time_s\n").map_err(io_err(&t))?;
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            vtk: Vec::new(),
            csv: 0,
        })
    }

    fn vtk<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
        tracker: Option<&Tracker>,
    ) -> Result<(), RunError> {
        let name = format!("frame_{:05}.vtu", self.vtk.len());
        let path = self.dir.join("vtk").join(&name);
        let flags = tracker.map(|t| t.flags(sim));
        vtu::write(&path, &frame(sim, &soilcrete_field(&flags))).map_err(io_err(&path))?;
        self.vtk.push((sim.time_s(), name));
        // Rewritten after every frame, so that a run that stops early leaves a valid series.
        let pvd = self.dir.join("vtk/particles.pvd");
        vtu::write_pvd(&pvd, &self.vtk).map_err(io_err(&pvd))
    }

    fn csv<const D: usize>(&mut self, sim: &Simulation<D>) -> Result<(), RunError> {
        let path = self.dir.join(format!("frames/frame_{:05}.csv", self.csv));
        csv::write(&path, &frame(sim, &[])).map_err(io_err(&path))?;
        let times = self.dir.join("frames/times.csv");
        let line = format!("{},{}\n", self.csv, sim.time_s());
        use std::io::Write;
        std::fs::OpenOptions::new()
            .append(true)
            .open(&times)
            .and_then(|mut f| f.write_all(line.as_bytes()))
            .map_err(io_err(&times))?;
        self.csv += 1;
        Ok(())
    }
}

fn frame<'a, const D: usize>(sim: &'a Simulation<D>, extra: &'a [Field<'a>]) -> Frame<'a, D> {
    Frame {
        particles: &sim.particles,
        materials: &sim.materials,
        extra,
    }
}

fn soilcrete_field(flags: &Option<Vec<f64>>) -> Vec<Field<'_>> {
    flags
        .iter()
        .map(|f| Field {
            name: "soilcrete",
            values: f,
        })
        .collect()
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
    let mut out = Outputs::new(&opts.out_dir, csv_every.is_some())?;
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
    // The frames are written at the first step at or after each output time, so that the
    // output schedule never shortens a step (Simulation::step_towards): the run is the same
    // with any frames or none.
    let due = |t: f64, next: &mut f64, every: f64| {
        let due = t + eps >= *next;
        while t + eps >= *next {
            *next += every;
        }
        due
    };
    loop {
        let t = sim.time_s();
        if due(t, &mut next_vtk, vtk_every) {
            out.vtk(&sim, tracker.as_ref())?;
        }
        if let Some(every) = csv_every
            && due(t, &mut next_csv, every)
        {
            out.csv(&sim)?;
        }
        if t + eps >= case.end_time_s {
            break;
        }
        // Nozzles switch on and off at step boundaries; the schedule's stages end on them.
        for (n, spec) in sim.nozzles.iter_mut().zip(&case.nozzles) {
            n.active = t >= spec.start_s && t < spec.end_s;
        }
        let target = case.end_time_s.min(apply_stage(case, &mut sim, t));
        let n = sim.particles.len() as f64;
        match sim.step_towards(target) {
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
    let final_csv = opts.out_dir.join("final.csv");
    let flags = tracker.as_ref().map(|t| t.flags(&sim));
    csv::write(&final_csv, &frame(&sim, &soilcrete_field(&flags))).map_err(io_err(&final_csv))?;
    let column = tracker
        .as_ref()
        .zip(flags.as_ref())
        .map(|(t, f)| t.measure(&sim, f));
    let mut pictures = Vec::new();
    if let (Some(t), Some(f), Some(c)) = (&tracker, &flags, &column) {
        let path = opts.out_dir.join("column.csv");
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
    let path = opts.out_dir.join("summary.json");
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
