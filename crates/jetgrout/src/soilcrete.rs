//! The soilcrete column a jet grouting run leaves, read from the particles.
//!
//! **Criterion.** A particle is soilcrete when it is grout (a particle of a sprayed
//! material) still inside the ground, or ground that was cut and mixed: it moved at least
//! one particle spacing from where it started (a cut particle is carried away, an uncut
//! one creeps far less) and has a grout particle within the mixing distance (1.5 l0 by
//! default). Grout and ground above the ground surface, or taken by an outlet, are the mud
//! discharged.
//!
//! **Measurement.** The column's axis is the vertical through the rod's centre. It is cut
//! into horizontal slices one spacing thick (in a 2D horizontal slab, the slab is the one
//! slice; in a 2D vertical section, each row of particles is one). In each slice the edge
//! of the column in direction θ is the farthest soilcrete particle from the axis within a
//! sector of 10° (in a vertical section, the two sides). The slice's diameter is the
//! largest sum of the edges in opposite directions, as a calliper measures it; its mean
//! diameter is twice the mean edge. The column's diameter is the largest slice diameter,
//! its height the vertical extent of the slices whose diameter exceeds the rod's by two
//! spacings, its volume the soilcrete particles' volume.

use crate::model::{Case, ColumnSpec, Plane};
use crate::spray::Spray;
use mps::{Kind, Rheology, Simulation, Vect};
use serde::Serialize;
use std::collections::HashMap;
use std::f64::consts::PI;

/// One horizontal slice of the column.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Slice {
    /// Height of the slice centre (m; 0 in a horizontal slab).
    pub z_m: f64,
    pub diameter_m: f64,
    pub mean_diameter_m: f64,
    pub particles: usize,
}

/// The measured column.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Column {
    pub column_diameter_m: f64,
    /// The mean diameter of the slice with the largest diameter.
    pub mean_diameter_m: f64,
    /// Depth below the surface of the slice with the largest diameter (m; 0 in a slab).
    pub depth_of_largest_m: f64,
    pub column_height_m: f64,
    /// Volume of soilcrete (m³; m² per metre in 2D).
    pub volume_m3: f64,
    /// Volume of mud discharged (above the surface or into outlets), per material name.
    pub discharged_m3: Vec<(String, f64)>,
    pub soilcrete_particles: usize,
    pub slices: Vec<Slice>,
}

/// The analytical column estimate beside a run ([`Spray::reach_m`]).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Estimate {
    pub jet_velocity_m_per_s: f64,
    pub nozzle_diameter_mm: f64,
    pub yield_value_pa: f64,
    pub reach_m: f64,
    pub column_diameter_m: f64,
}

/// The turbulent-jet estimate for the fastest grout jet of `case` (stages first, then the
/// nozzles' own settings) in its ground; `None` without a `[column]`, a grout jet or a
/// ground with a yield value.
pub fn estimate(case: &Case) -> Option<Estimate> {
    let spec = case.column.as_ref()?;
    let tau = match case.materials[spec.ground].rheology {
        Rheology::Bingham {
            yield_stress_pa, ..
        } => yield_stress_pa,
        Rheology::Newtonian { .. } => return None,
    };
    let diameter_m = case
        .nozzles
        .iter()
        .filter(|n| n.body == Some(spec.body))
        .map(|n| n.diameter_m)
        .fold(0.0, f64::max);
    let (material, speed) = rod_jets(case, spec.body)
        .filter(|(m, _)| spec.grout.contains(m))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    // The estimate is of the real jet, whatever the model reduces (crate::reduction).
    let (diameter_m, speed) = match &case.reduction {
        Some(r) => r.faithful_jet(diameter_m, speed),
        None => (diameter_m, speed),
    };
    let rho = case.materials[material].density_kg_per_m3;
    let spray = Spray::from_nozzle(0.5 * rho * speed * speed, rho, diameter_m, 1).ok()?;
    let reach = spray.reach_m(tau);
    Some(Estimate {
        jet_velocity_m_per_s: speed,
        nozzle_diameter_mm: spray.nozzle_diameter_mm,
        yield_value_pa: tau,
        reach_m: reach,
        column_diameter_m: 2.0 * spec.rod_radius_m + 2.0 * reach,
    })
}

/// The jets a rod sprays, as (material, speed): those of the spraying stages and those the
/// nozzles mounted on `body` have of their own.
pub fn rod_jets(case: &Case, body: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
    let stages = case
        .stages
        .iter()
        .filter_map(|st| st.spray.as_ref())
        .map(|sp| (sp.material, sp.speed_m_per_s));
    let nozzles = case
        .nozzles
        .iter()
        .filter(move |n| n.body == Some(body))
        .map(|n| (n.material, n.speed_m_per_s));
    stages.chain(nozzles)
}

/// The slice with the largest diameter.
pub fn largest(slices: &[Slice]) -> Option<&Slice> {
    slices
        .iter()
        .max_by(|a, b| a.diameter_m.total_cmp(&b.diameter_m))
}

/// Remembers where each ground particle started, to tell cut particles from uncut ones.
pub struct Tracker {
    spec: ColumnSpec,
    start: HashMap<u32, Vec<f64>>,
}

const SECTORS: usize = 36;

impl Tracker {
    /// Records the start positions of the ground particles of `sim`.
    pub fn new<const D: usize>(spec: ColumnSpec, sim: &Simulation<D>) -> Self {
        let p = &sim.particles;
        let start = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid && p.material[i] as usize == spec.ground)
            .map(|i| (p.id[i], p.position[i].iter().copied().collect()))
            .collect();
        Self { spec, start }
    }

    pub fn spec(&self) -> &ColumnSpec {
        &self.spec
    }

    /// 1 for each soilcrete particle of `sim`, 0 for the others.
    pub fn flags<const D: usize>(&self, sim: &Simulation<D>) -> Vec<f64> {
        let p = &sim.particles;
        let l0 = sim.config.kernel.spacing_m;
        let s = &self.spec;
        let top = D - 1;
        let below = |i: usize| s.plane == Plane::Horizontal || p.position[i][top] <= s.surface_m;
        let is_grout =
            |i: usize| p.kind[i] == Kind::Fluid && s.grout.contains(&(p.material[i] as usize));
        // Grout particles hashed on cells one mixing distance wide.
        let h = s.mixing_distance_m;
        let cell = |x: &Vect<D>| -> [i64; D] { std::array::from_fn(|a| (x[a] / h).floor() as i64) };
        let mut grid: HashMap<[i64; D], Vec<usize>> = HashMap::new();
        for i in (0..p.len()).filter(|&i| is_grout(i)) {
            grid.entry(cell(&p.position[i])).or_default().push(i);
        }
        let mixed = |i: usize| {
            let c = cell(&p.position[i]);
            // The 3^D cells round particle i: digit a of k (base 3) offsets axis a.
            (0..3usize.pow(D as u32)).any(|k| {
                let key: [i64; D] =
                    std::array::from_fn(|a| c[a] + (k / 3usize.pow(a as u32) % 3) as i64 - 1);
                grid.get(&key).is_some_and(|v| {
                    v.iter()
                        .any(|&j| (p.position[j] - p.position[i]).norm() <= h)
                })
            })
        };
        (0..p.len())
            .map(|i| {
                if p.kind[i] != Kind::Fluid || !below(i) {
                    return 0.0;
                }
                if is_grout(i) {
                    return 1.0;
                }
                let cut = self.start.get(&p.id[i]).is_some_and(|x0| {
                    let d2: f64 = (0..D).map(|a| (p.position[i][a] - x0[a]).powi(2)).sum();
                    d2 >= l0 * l0
                });
                f64::from(u8::from(cut && mixed(i)))
            })
            .collect()
    }

    /// Measures the column from the soilcrete `flags` (see the module doc).
    pub fn measure<const D: usize>(&self, sim: &Simulation<D>, flags: &[f64]) -> Column {
        let p = &sim.particles;
        let s = &self.spec;
        let l0 = sim.config.kernel.spacing_m;
        let axis = sim.bodies[s.body].centre_m;
        let top = D - 1;
        let slice_of = |x: &Vect<D>| match s.plane {
            Plane::Horizontal => 0,
            _ => (x[top] / l0).floor() as i64,
        };
        // Per slice: the farthest soilcrete particle in each sector, and the count.
        let mut slices: std::collections::BTreeMap<i64, ([f64; SECTORS], usize)> =
            Default::default();
        let mut count = 0;
        for i in (0..p.len()).filter(|&i| flags[i] > 0.5) {
            count += 1;
            let x = &p.position[i];
            let (r, theta) = match s.plane {
                Plane::Vertical => {
                    let dx = x[0] - axis[0];
                    (dx.abs(), if dx >= 0.0 { 0.0 } else { PI })
                }
                _ => {
                    let (dx, dy) = (x[0] - axis[0], x[1] - axis[1]);
                    (dx.hypot(dy), dy.atan2(dx).rem_euclid(2.0 * PI))
                }
            };
            let sector = ((theta / (2.0 * PI) * SECTORS as f64) as usize).min(SECTORS - 1);
            let e = slices
                .entry(slice_of(x))
                .or_insert(([s.rod_radius_m; SECTORS], 0));
            // The particle's outer face, half a spacing beyond its centre.
            e.0[sector] = e.0[sector].max(r + 0.5 * l0);
            e.1 += 1;
        }
        let slices: Vec<Slice> = slices
            .into_iter()
            .map(|(k, (edge, n))| {
                let half = SECTORS / 2;
                let (diameter, mean) = if s.plane == Plane::Vertical {
                    (edge[0] + edge[half], edge[0] + edge[half])
                } else {
                    let d = (0..half)
                        .map(|j| edge[j] + edge[j + half])
                        .fold(0.0, f64::max);
                    (d, 2.0 * edge.iter().sum::<f64>() / SECTORS as f64)
                };
                Slice {
                    z_m: if s.plane == Plane::Horizontal {
                        0.0
                    } else {
                        (k as f64 + 0.5) * l0
                    },
                    diameter_m: diameter,
                    mean_diameter_m: mean,
                    particles: n,
                }
            })
            .collect();
        let largest = largest(&slices);
        let formed: Vec<&Slice> = slices
            .iter()
            .filter(|sl| sl.diameter_m > 2.0 * s.rod_radius_m + 2.0 * l0)
            .collect();
        let height = match (formed.first(), formed.last(), s.plane) {
            (_, _, Plane::Horizontal) => 0.0,
            (Some(a), Some(b), _) => b.z_m - a.z_m + l0,
            _ => 0.0,
        };
        let volume = l0.powi(D as i32);
        let mut discharged: Vec<(String, f64)> = sim
            .materials
            .iter()
            .map(|m| (m.name.clone(), 0.0))
            .collect();
        for o in &sim.outlets {
            for (m, n) in o.removed.iter().enumerate() {
                discharged[m].1 += *n as f64 * volume;
            }
        }
        if s.plane != Plane::Horizontal {
            for i in 0..p.len() {
                if p.kind[i] == Kind::Fluid && p.position[i][top] > s.surface_m {
                    discharged[p.material[i] as usize].1 += volume;
                }
            }
        }
        discharged.retain(|(_, v)| *v > 0.0);
        Column {
            column_diameter_m: largest.map_or(0.0, |l| l.diameter_m),
            mean_diameter_m: largest.map_or(0.0, |l| l.mean_diameter_m),
            depth_of_largest_m: match (largest, s.plane) {
                (Some(l), Plane::Solid | Plane::Vertical) => s.surface_m - l.z_m,
                _ => 0.0,
            },
            column_height_m: height,
            volume_m3: count as f64 * volume,
            discharged_m3: discharged,
            soilcrete_particles: count,
            slices,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Case;
    use crate::run::build;

    /// A 2D slab: ground with a disc of slurry of radius 0.1 m round a rod at the origin.
    fn slab(plane: &str) -> Case {
        let text = format!(
            r#"
dimension = 2
spacing = "10 mm"
end_time = 0.1
gravity = [0, 0]
[domain]
min = [-0.4, -0.4]
max = [0.4, 0.4]
[materials.steel]
density = 1000
[materials.slurry]
density = 1500
viscosity = 0.28
[materials.ground]
density = 1600
yield_stress = "30 kPa"
plastic_viscosity = "17000 Pa s"
yield_parameter = 1e-4
[[body]]
name = "rod"
centre = [0, 0]
[[region]]
kind = "fluid"
material = "ground"
min = [-0.3, -0.3]
max = [0.3, 0.3]
[[region]]
kind = "fluid"
material = "slurry"
shape = "ball"
centre = [0, 0]
radius = 0.1
[[region]]
kind = "wall"
material = "steel"
shape = "ball"
centre = [0, 0]
radius = 0.02
body = "rod"
[column]
ground = "ground"
grout = ["slurry"]
body = "rod"
rod_radius = "20 mm"
plane = "{plane}"
surface = 0.3
"#
        );
        Case::from_toml(&text, "slab.toml").expect("valid case")
    }

    #[test]
    fn a_slurry_disc_measures_its_diameter() {
        let case = slab("horizontal");
        let sim = build::<2>(&case).expect("builds");
        let tracker = Tracker::new(case.column.clone().unwrap(), &sim);
        let flags = tracker.flags(&sim);
        let column = tracker.measure(&sim, &flags);
        // Lattice points at (k + ½) l0 within r = 0.1 m reach 0.095 m on the axes; their
        // outer faces lie at 0.1 m.
        assert!((column.column_diameter_m - 0.2).abs() < 0.01, "{column:?}");
        assert!((column.mean_diameter_m - 0.2).abs() < 0.01, "{column:?}");
        // Uncut ground next to the slurry is not soilcrete: only the slurry counts.
        let slurry = sim
            .particles
            .material
            .iter()
            .zip(&sim.particles.kind)
            .filter(|(m, k)| {
                **m as usize == case.column.as_ref().unwrap().grout[0] && **k == Kind::Fluid
            })
            .count();
        assert_eq!(column.soilcrete_particles, slurry);
        assert_eq!(column.column_height_m, 0.0);
    }

    #[test]
    fn a_vertical_section_measures_rows() {
        let case = slab("vertical");
        let sim = build::<2>(&case).expect("builds");
        let tracker = Tracker::new(case.column.clone().unwrap(), &sim);
        let flags = tracker.flags(&sim);
        let column = tracker.measure(&sim, &flags);
        // The widest row of the disc is its middle one, 0.2 m across; the formed height is
        // the rows wider than the rod plus two spacings (0.06 m): chords over 0.06 m.
        assert!((column.column_diameter_m - 0.2).abs() < 0.011, "{column:?}");
        let height = 2.0 * (0.1f64.powi(2) - 0.03f64.powi(2)).sqrt();
        assert!(
            (column.column_height_m - height).abs() <= 0.02,
            "{column:?}"
        );
    }

    #[test]
    fn the_estimate_uses_the_grout_jet() {
        let mut case = slab("horizontal");
        assert_eq!(estimate(&case), None, "no nozzle, no estimate");
        case.nozzles.push(crate::model::NozzleSpec {
            material: case.column.as_ref().unwrap().grout[0],
            position_m: vec![0.03, 0.0],
            direction: vec![1.0, 0.0],
            diameter_m: 3.5e-3,
            speed_m_per_s: 155.0,
            flow_m3_per_s: 0.5,
            start_s: 0.0,
            end_s: 1.0,
            body: Some(0),
        });
        let e = estimate(&case).expect("a grout jet");
        // x = 6.2 d u0 √(ρ/2τy) = 6.2 · 3.5e-3 · 155 · √(1500/60000).
        let reach = 6.2 * 3.5e-3 * 155.0 * (1500.0f64 / 60000.0).sqrt();
        assert!((e.reach_m - reach).abs() < 1e-9 * reach);
        assert!((e.column_diameter_m - (0.04 + 2.0 * reach)).abs() < 1e-9);
    }
}
