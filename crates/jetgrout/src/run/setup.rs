//! The set-up of an engine run from a [`Case`]: particles, bodies, nozzles, outlets and
//! numerics, and the process schedule applied between steps.

use super::RunError;
use crate::model::{Case, RegionKind};
use mps::bodies::{Body, Nozzle, Outlet};
use mps::geometry::{self, GeometryError, Region, Role};
use mps::{Config, Domain, Kernel, Material, Simulation, Vect};

/// Bytes of memory one particle needs, counting its neighbour list and PPE row.
fn bytes_per_particle(dim: usize) -> f64 {
    if dim == 2 { 1_000.0 } else { 4_000.0 }
}

/// The share of the available memory a run may plan to take.
const MEMORY_SHARE: f64 = 0.8;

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

/// The neighbour search's cell grid spans the whole domain box, a cell no smaller than the
/// list radius, at 8 bytes a cell (its offsets and their copy during the counting sort):
/// refuses a domain whose grid would not fit in memory beside the particles (`need`
/// bytes), or would pass the grid's 32-bit cell index.
fn check_cell_grid(case: &Case, radius_m: f64, need: f64, have: f64) -> Result<(), RunError> {
    let cells: f64 = (0..case.dimension)
        .map(|a| {
            ((case.domain_max[a] - case.domain_min[a]) / radius_m)
                .ceil()
                .max(1.0)
                + 1.0
        })
        .product();
    let bytes = 8.0 * cells;
    if bytes + need > MEMORY_SHARE * have || cells > f64::from(u32::MAX) {
        return Err(RunError::Setup(format!(
            "[domain] spans {cells:.3e} cells of the neighbour search ({radius_m:.4} m each), needing about {:.1} GiB beside the particles' {:.1} GiB, more than a run may take (80 % of the {:.1} GiB of memory available) or more cells than the grid can index (4.3e9); shrink [domain] to where the particles can go (the box is gridded whole, empty or not)",
            bytes / 1024f64.powi(3),
            need / 1024f64.powi(3),
            have / 1024f64.powi(3)
        )));
    }
    Ok(())
}

fn vect<const D: usize>(v: &[f64]) -> Vect<D> {
    Vect::<D>::from_iterator(v.iter().copied())
}

/// What the set-up makes of a case before any particle: the engine's domain, kernel and
/// regions, once the memory they will take has been checked.
struct Plan<const D: usize> {
    domain: Domain<D>,
    kernel: Kernel,
    regions: Vec<Region<D>>,
}

/// The checks of the set-up that come before any allocation (the memory for the particles
/// and for the neighbour search's cell grid), without building anything.
pub fn preflight(case: &Case) -> Result<(), RunError> {
    match case.dimension {
        2 => plan::<2>(case).map(|_| ()),
        _ => plan::<3>(case).map(|_| ()),
    }
}

fn plan<const D: usize>(case: &Case) -> Result<Plan<D>, RunError> {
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
    let kernel = n.kernel(D, case.spacing_m);
    let regions: Vec<Region<D>> = case
        .regions
        .iter()
        .filter(|r| r.kind != RegionKind::Outlet)
        .map(|r| Region {
            shape: r.shape.to_engine(),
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
    // A grid too large alone is the domain's fault (where an open tank's walls, which reach
    // its top, would also make too many particles); particles too many with a grid that
    // fits alone are the spacing's; then both together.
    let radius_m = kernel.re_max() + n.neighbour_skin * case.spacing_m;
    check_cell_grid(case, radius_m, 0.0, have)?;
    if need > MEMORY_SHARE * have {
        return Err(RunError::Setup(format!(
            "spacing {} m would create about {:.3e} particles needing about {:.1} GiB, more than a run may take (80 % of the {:.1} GiB of memory available); use a coarser spacing",
            case.spacing_m,
            estimate,
            need / 1024f64.powi(3),
            have / 1024f64.powi(3)
        )));
    }
    check_cell_grid(case, radius_m, need, have)?;
    Ok(Plan {
        domain,
        kernel,
        regions,
    })
}

/// Builds the engine simulation of a case (dimension `D` must match the case).
pub fn build<const D: usize>(case: &Case) -> Result<Simulation<D>, RunError> {
    build_with(case, |_| {})
}

/// [`build`], with `adjust` given the engine's settings last, before the simulation is made
/// of them: for a harness with solver settings of its own that no case file sets (the
/// compression test's warm-started, tighter viscous solve).
pub fn build_with<const D: usize>(
    case: &Case,
    adjust: impl FnOnce(&mut Config<D>),
) -> Result<Simulation<D>, RunError> {
    let Plan {
        domain,
        kernel,
        regions,
    } = plan::<D>(case)?;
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
                case.regions[index].shape.describe(),
                geometry::wall_thickness(kernel.re_max(), case.spacing_m)
            )
            }
            GeometryError::NoFluid => "no fluid particle: every fluid region lies inside a wall or outside the domain".into(),
        })
    })?;
    let mut config = Config::from_numerics(domain, case.spacing_m, &case.numerics);
    config.gravity_m_per_s2 = vect(&case.gravity_m_per_s2);
    config.time = case.time;
    adjust(&mut config);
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
        .map(|r| Outlet::new(r.shape.to_engine(), r.body))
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
