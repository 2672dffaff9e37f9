//! The column's slices, diameter and height from the soilcrete field (the module doc of
//! [`super`] gives the definitions).

use super::{Column, Field, Slice, Tracker};
use crate::model::Plane;
use mps::{Kind, Simulation};
use std::collections::BTreeMap;
use std::f64::consts::PI;

const SECTORS: usize = 36;

/// What one slice gathers: the farthest soilcrete per sector, the count, the sum of grout
/// fractions, and the rod's particles in it.
struct Gather {
    edge: [f64; SECTORS],
    count: usize,
    fraction_sum: f64,
    rod: usize,
}

impl Tracker {
    /// Measures the column from the soilcrete `field` of `sim`.
    pub fn measure<const D: usize>(&self, sim: &Simulation<D>, field: &Field) -> Column {
        let p = &sim.particles;
        let s = self.spec();
        let l0 = sim.config.kernel.spacing_m;
        let axis = sim.bodies[s.body].centre_m;
        let top = D - 1;
        let slice_of = |i: usize| match s.plane {
            Plane::Horizontal => 0,
            _ => (p.position[i][top] / l0).floor() as i64,
        };
        let mut slices: BTreeMap<i64, Gather> = BTreeMap::new();
        let (mut count, mut fraction_sum) = (0, 0.0);
        for i in (0..p.len()).filter(|&i| field.soilcrete[i] > 0.5) {
            count += 1;
            fraction_sum += field.grout_fraction[i];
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
            let g = slices.entry(slice_of(i)).or_insert(Gather {
                edge: [s.rod_radius_m; SECTORS],
                count: 0,
                fraction_sum: 0.0,
                rod: 0,
            });
            // The particle's outer face, half a spacing beyond its centre.
            g.edge[sector] = g.edge[sector].max(r + 0.5 * l0);
            g.count += 1;
            g.fraction_sum += field.grout_fraction[i];
        }
        for i in (0..p.len()).filter(|&i| p.kind[i] != Kind::Fluid && p.body[i] as usize == s.body)
        {
            if let Some(g) = slices.get_mut(&slice_of(i)) {
                g.rod += 1;
            }
        }
        let rod_r = s.rod_radius_m;
        let slices: Vec<Slice> = slices
            .into_iter()
            .map(|(k, g)| {
                let half = SECTORS / 2;
                // Soilcrete and rod particles each stand for a lattice cell.
                let cells = (g.count + g.rod) as f64;
                let (diameter, calliper) = if s.plane == Plane::Vertical {
                    (cells * l0, g.edge[0] + g.edge[half])
                } else {
                    let area = cells * l0 * l0;
                    let calliper = (0..half)
                        .map(|j| g.edge[j] + g.edge[j + half])
                        .fold(0.0, f64::max);
                    (2.0 * (area / PI).sqrt(), calliper)
                };
                Slice {
                    z_m: if s.plane == Plane::Horizontal {
                        0.0
                    } else {
                        (k as f64 + 0.5) * l0
                    },
                    diameter_m: diameter,
                    calliper_diameter_m: calliper,
                    particles: g.count,
                    grout_fraction: g.fraction_sum / g.count as f64,
                }
            })
            .collect();
        let largest = super::largest(&slices);
        let formed: Vec<f64> = slices
            .iter()
            .map(|sl| sl.diameter_m)
            .filter(|d| *d > 2.0 * rod_r + 2.0 * l0)
            .collect();
        let (mean, spread) = match (s.plane, formed.len()) {
            (Plane::Horizontal, _) | (_, 0) => (largest.map_or(0.0, |l| l.diameter_m), 0.0),
            (_, n) => {
                let mean = formed.iter().sum::<f64>() / n as f64;
                let var =
                    formed.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / (n.max(2) - 1) as f64;
                (mean, var.sqrt())
            }
        };
        Column {
            column_diameter_m: largest.map_or(0.0, |l| l.diameter_m),
            mean_diameter_m: mean,
            diameter_spread_m: spread,
            calliper_diameter_m: slices
                .iter()
                .map(|sl| sl.calliper_diameter_m)
                .fold(0.0, f64::max),
            depth_of_largest_m: match (largest, s.plane) {
                (Some(l), Plane::Solid | Plane::Vertical) => s.surface_m - l.z_m,
                _ => 0.0,
            },
            column_height_m: if s.plane == Plane::Horizontal {
                0.0
            } else {
                formed.len() as f64 * l0
            },
            formed_slices: formed.len(),
            grout_fraction_threshold: s.grout_fraction,
            mean_grout_fraction: fraction_sum / count.max(1) as f64,
            volume_m3: count as f64 * l0.powi(D as i32),
            discharged_m3: discharged(sim, s.plane, s.surface_m),
            soilcrete_particles: count,
            slices,
        }
    }
}

/// The mud discharged, per material: taken by outlets, or fluid above the surface.
fn discharged<const D: usize>(
    sim: &Simulation<D>,
    plane: Plane,
    surface_m: f64,
) -> Vec<(String, f64)> {
    let p = &sim.particles;
    let volume = sim.config.kernel.spacing_m.powi(D as i32);
    let mut out: Vec<(String, f64)> = sim
        .materials
        .iter()
        .map(|m| (m.name.clone(), 0.0))
        .collect();
    for o in &sim.outlets {
        for (m, n) in o.removed.iter().enumerate() {
            out[m].1 += *n as f64 * volume;
        }
    }
    if plane != Plane::Horizontal {
        for i in 0..p.len() {
            if p.kind[i] == Kind::Fluid && p.position[i][D - 1] > surface_m {
                out[p.material[i] as usize].1 += volume;
            }
        }
    }
    out.retain(|(_, v)| *v > 0.0);
    out
}
