//! The soilcrete column a jet grouting run leaves, read from the particles.
//!
//! **Field** ([`field`]). Each fluid particle in the ground carries its grout fraction: the
//! share of grout among the fluid particles within the mixing distance (1.5 l0 by default).
//! Soilcrete is grout or cut ground whose grout fraction reaches the `[column]` threshold
//! (0.1 by default). Grout and ground above the ground surface, or taken by an outlet, are
//! the mud discharged.
//!
//! **Measurement** ([`measure`]). The column's axis is the vertical through the rod's centre.
//! It is cut into horizontal slices one spacing thick (in a 2D horizontal slab, the slab is
//! the one slice; in a 2D vertical section, each row of particles is one). A slice's
//! diameter is that of the circle of the same area as its soilcrete and the rod's cross
//! section (in a vertical section, the width of soilcrete and rod), so a few particles flung
//! far do not set it. The slices wider than the rod plus two spacings are the formed column:
//! its height is their number times the spacing, its diameter the largest of theirs, with
//! their mean and spread. The calliper diameter of the farthest particles in opposite 10°
//! sectors is reported beside it.

mod field;
mod measure;

pub use field::{Field, Tracker};

use crate::model::Case;
use crate::spray::Spray;
use mps::Rheology;
use serde::Serialize;

/// One horizontal slice of the column.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Slice {
    /// Height of the slice centre (m; 0 in a horizontal slab).
    pub z_m: f64,
    /// The area-equivalent diameter of soilcrete and rod (the width in a vertical section).
    pub diameter_m: f64,
    /// The largest sum of the farthest soilcrete in opposite sectors, as a calliper.
    pub calliper_diameter_m: f64,
    /// Soilcrete particles in the slice.
    pub particles: usize,
    /// The mean grout fraction of the slice's soilcrete.
    pub grout_fraction: f64,
}

/// The measured column.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Column {
    /// The largest slice diameter (area-equivalent).
    pub column_diameter_m: f64,
    /// The mean diameter of the formed slices (in a slab, of the one slice).
    pub mean_diameter_m: f64,
    /// The standard deviation of the formed slices' diameters.
    pub diameter_spread_m: f64,
    /// The largest calliper diameter of any slice (the farthest particles).
    pub calliper_diameter_m: f64,
    /// Depth below the surface of the slice with the largest diameter (m; 0 in a slab).
    pub depth_of_largest_m: f64,
    /// The formed slices' number times the spacing (0 in a slab).
    pub column_height_m: f64,
    pub formed_slices: usize,
    /// The grout fraction that makes a particle soilcrete.
    pub grout_fraction_threshold: f64,
    /// The mean grout fraction of the soilcrete.
    pub mean_grout_fraction: f64,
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
    let (material, speed) = crate::model::rod_jets(&case.stages, &case.nozzles, spec.body)
        .filter(|j| spec.grout.contains(&j.material))
        .map(|j| (j.material, j.speed_m_per_s))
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

/// The slice with the largest diameter.
pub fn largest(slices: &[Slice]) -> Option<&Slice> {
    slices
        .iter()
        .max_by(|a, b| a.diameter_m.total_cmp(&b.diameter_m))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Case;
    use crate::run::build;
    use mps::{Kind, Vect};
    use std::f64::consts::PI;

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

    fn is_slurry(case: &Case, sim: &mps::Simulation<2>, i: usize) -> bool {
        sim.particles.kind[i] == Kind::Fluid
            && sim.particles.material[i] as usize == case.column.as_ref().unwrap().grout[0]
    }

    #[test]
    fn a_slurry_disc_measures_its_diameter() {
        let case = slab("horizontal");
        let sim = build::<2>(&case).expect("builds");
        let tracker = Tracker::new(case.column.clone().unwrap(), &sim);
        let field = tracker.field(&sim);
        let column = tracker.measure(&sim, &field);
        // Uncut ground next to the slurry is not soilcrete: only the slurry counts.
        let slurry = (0..sim.particles.len())
            .filter(|&i| is_slurry(&case, &sim, i))
            .count();
        assert_eq!(column.soilcrete_particles, slurry);
        // The slurry's area and the rod's cross section make a circle of radius 0.1 m, to
        // the lattice's resolution.
        let rod = (0..sim.particles.len())
            .filter(|&i| sim.particles.body[i] == 0)
            .count();
        let area = (slurry + rod) as f64 * 1e-4;
        assert!((column.column_diameter_m - 2.0 * (area / PI).sqrt()).abs() < 1e-12);
        assert!((column.column_diameter_m - 0.2).abs() < 0.005, "{column:?}");
        assert_eq!(column.mean_diameter_m, column.column_diameter_m);
        // Lattice points at (k + ½) l0 within r = 0.1 m reach 0.095 m on the axes; their
        // outer faces lie at 0.1 m.
        assert!(
            (column.calliper_diameter_m - 0.2).abs() < 0.01,
            "{column:?}"
        );
        assert_eq!(column.column_height_m, 0.0);
    }

    #[test]
    fn the_grout_fraction_is_the_share_of_grout_round_a_particle() {
        let case = slab("horizontal");
        let mut sim = build::<2>(&case).expect("builds");
        let tracker = Tracker::new(case.column.clone().unwrap(), &sim);
        let p = &sim.particles;
        let at = |x: f64, y: f64| {
            (0..p.len())
                .find(|&i| (p.position[i] - Vect::<2>::from([x, y])).norm() < 1e-9)
                .unwrap()
        };
        let (centre, inner, outer) = (at(0.055, 0.005), at(0.205, 0.005), at(0.255, 0.005));
        // Ground carried into the slurry is cut and mixed; ground carried out of the disc is
        // cut but holds no grout.
        sim.particles.position[inner] = Vect::<2>::from([0.05, 0.01]);
        sim.particles.position[outer] = Vect::<2>::from([0.25, 0.06]);
        let field = tracker.field(&sim);
        // Nine slurry particles of the lattice round the centre, and the ground carried in.
        assert_eq!(field.grout_fraction[centre], 0.9);
        assert!(field.grout_fraction[inner] > 0.5 && field.soilcrete[inner] == 1.0);
        assert_eq!(field.grout_fraction[outer], 0.0);
        assert_eq!(field.soilcrete[outer], 0.0);
        // Slurry at the disc's edge has ground round it, and is still soilcrete.
        let edge = (0..sim.particles.len())
            .filter(|&i| is_slurry(&case, &sim, i))
            .min_by(|&a, &b| field.grout_fraction[a].total_cmp(&field.grout_fraction[b]))
            .unwrap();
        assert!(field.grout_fraction[edge] < 0.7 && field.soilcrete[edge] == 1.0);
    }

    #[test]
    fn a_vertical_section_measures_rows() {
        let case = slab("vertical");
        let sim = build::<2>(&case).expect("builds");
        let tracker = Tracker::new(case.column.clone().unwrap(), &sim);
        let field = tracker.field(&sim);
        let column = tracker.measure(&sim, &field);
        // The widest row of the disc is its middle one, 0.2 m across; the formed height is
        // the rows wider than the rod plus two spacings (0.06 m): chords over 0.06 m.
        assert!((column.column_diameter_m - 0.2).abs() < 0.011, "{column:?}");
        let height = 2.0 * (0.1f64.powi(2) - 0.03f64.powi(2)).sqrt();
        assert!(
            (column.column_height_m - height).abs() <= 0.02,
            "{column:?}"
        );
        assert_eq!(column.column_height_m, column.formed_slices as f64 * 0.01);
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
