//! The grout fraction of every particle, and which particles are soilcrete.
//!
//! The grout fraction of a fluid particle below the ground surface is the share of grout
//! among the fluid particles within the mixing distance of it, itself included: the volume
//! fraction of grout in the mixture round it, coarse-grained over the mixing distance. A
//! particle is soilcrete when that fraction reaches the stated threshold and it is grout or
//! cut ground (ground that moved at least one spacing from where it started; uncut ground
//! creeps far less). The field is read from the particles as they are, so it does not depend
//! on when frames were written.

use crate::model::{ColumnSpec, Plane};
use mps::{Kind, Simulation, Vect};
use std::collections::HashMap;

/// Remembers where each ground particle started, to tell cut particles from uncut ones.
pub struct Tracker {
    spec: ColumnSpec,
    start: HashMap<u32, Vec<f64>>,
}

/// The per-particle fields of the column.
pub struct Field {
    /// The grout fraction (0 for walls and for fluid above the surface).
    pub grout_fraction: Vec<f64>,
    /// 1 for each soilcrete particle, 0 for the others.
    pub soilcrete: Vec<f64>,
}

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

    /// The grout fraction and the soilcrete flags of `sim`'s particles (module doc).
    pub fn field<const D: usize>(&self, sim: &Simulation<D>) -> Field {
        let p = &sim.particles;
        let l0 = sim.config.kernel.spacing_m;
        let s = &self.spec;
        let top = D - 1;
        let inside = |i: usize| {
            p.kind[i] == Kind::Fluid
                && (s.plane == Plane::Horizontal || p.position[i][top] <= s.surface_m)
        };
        let is_grout = |i: usize| s.grout.contains(&(p.material[i] as usize));
        // Fluid particles hashed on cells one mixing distance wide.
        let h = s.mixing_distance_m;
        let cell = |x: &Vect<D>| -> [i64; D] { std::array::from_fn(|a| (x[a] / h).floor() as i64) };
        let mut grid: HashMap<[i64; D], Vec<usize>> = HashMap::new();
        for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid) {
            grid.entry(cell(&p.position[i])).or_default().push(i);
        }
        let fraction = |i: usize| {
            let c = cell(&p.position[i]);
            let (mut grout, mut all) = (0usize, 0usize);
            // The 3^D cells round particle i: digit a of k (base 3) offsets axis a.
            for k in 0..3usize.pow(D as u32) {
                let key: [i64; D] =
                    std::array::from_fn(|a| c[a] + (k / 3usize.pow(a as u32) % 3) as i64 - 1);
                for &j in grid.get(&key).into_iter().flatten() {
                    if (p.position[j] - p.position[i]).norm() <= h {
                        all += 1;
                        grout += usize::from(is_grout(j));
                    }
                }
            }
            grout as f64 / all as f64
        };
        let grout_fraction: Vec<f64> = (0..p.len())
            .map(|i| if inside(i) { fraction(i) } else { 0.0 })
            .collect();
        let cut = |i: usize| {
            self.start.get(&p.id[i]).is_some_and(|x0| {
                let d2: f64 = (0..D).map(|a| (p.position[i][a] - x0[a]).powi(2)).sum();
                d2 >= l0 * l0
            })
        };
        let soilcrete = (0..p.len())
            .map(|i| {
                let mixed = grout_fraction[i] >= s.grout_fraction;
                f64::from(u8::from(inside(i) && mixed && (is_grout(i) || cut(i))))
            })
            .collect();
        Field {
            grout_fraction,
            soilcrete,
        }
    }
}
