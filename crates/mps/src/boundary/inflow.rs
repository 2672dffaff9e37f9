//! Inflow: the nozzles emit rows of particles, or drive the fluid in their way (see
//! [`Nozzle`]).

use crate::bodies::{Body, Nozzle};
use crate::material::Material;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use rayon::prelude::*;

/// Emits the rows of particles the active nozzles owe after `dt`, or drives the fluid in
/// their way; new particles take ids from `next_id` on. Returns how many it emitted.
pub(crate) fn emit<const D: usize>(
    nozzles: &mut [Nozzle<D>],
    bodies: &[Body<D>],
    materials: &[Material],
    spacing_m: f64,
    particles: &mut Particles<D>,
    next_id: &mut u32,
    dt: f64,
) -> usize {
    let l0 = spacing_m;
    let volume = l0.powi(D as i32);
    let before = particles.len();
    let clear = 0.9 * l0;
    for n in nozzles.iter_mut().filter(|n| n.active) {
        let rho = materials[n.material as usize].density_kg_per_m3;
        n.pending_m3 += n.flow_m3_per_s * dt;
        n.impulse_n_s += rho * n.flow_m3_per_s * n.speed_m_per_s * dt;
        let row = n.row(l0);
        let row_volume = row.len() as f64 * volume;
        // Volume and momentum not delivered while the way was shut are not stored beyond
        // two rows' worth: a long-blocked nozzle would otherwise fire a solid burst, a
        // row every 0.9 l0, when it opens (several times the jet's momentum flux). The
        // volume given up is counted.
        let cap = 2.0 * row_volume;
        if n.pending_m3 > cap {
            n.lost_m3 += n.pending_m3 - cap;
            n.pending_m3 = cap;
        }
        n.impulse_n_s = n.impulse_n_s.min(rho * cap * n.speed_m_per_s);
        if n.pending_m3 < row_volume {
            continue;
        }
        let p = &mut *particles;
        let dir = n.direction;
        let near = |j: usize| {
            row.iter()
                .any(|x| (p.position[j] - x).norm_squared() < clear * clear)
        };
        let blockers: Vec<usize> = (0..p.len()).into_par_iter().filter(|&j| near(j)).collect();
        // A wall in the way makes the volume wait.
        if blockers.iter().any(|&j| p.kind[j] != Kind::Fluid) {
            continue;
        }
        let carried = n.body.map(|b| &bodies[b]);
        let jet = |x: &Vect<D>| {
            let mut u = dir * n.speed_m_per_s;
            if let Some(b) = carried {
                u += b.velocity_at(x);
            }
            u
        };
        if blockers.is_empty() {
            for x in &row {
                particles.push(Kind::Fluid, n.material, *x);
                *particles.velocity.last_mut().expect("just pushed") = jet(x);
                // Ids stay unique after removals: new ones continue the count.
                *particles.id.last_mut().expect("just pushed") = *next_id;
                *next_id += 1;
            }
            n.pending_m3 -= row_volume;
            n.impulse_n_s -= rho * row_volume * n.speed_m_per_s;
            continue;
        }
        for j in blockers {
            let mass = materials[p.material[j] as usize].density_kg_per_m3 * volume;
            let target = jet(&p.position[j]).dot(&dir);
            let lack = mass * (target - p.velocity[j].dot(&dir));
            let give = lack.min(n.impulse_n_s);
            if give > 0.0 {
                p.velocity[j] += dir * (give / mass);
                n.impulse_n_s -= give;
            }
        }
    }
    particles.len() - before
}
