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

#[cfg(test)]
mod tests {
    use super::*;

    fn nozzle(flow: f64) -> Nozzle<2> {
        Nozzle {
            material: 0,
            body: None,
            position_m: Vect::<2>::zeros(),
            direction: Vect::<2>::new(1.0, 0.0),
            speed_m_per_s: 10.0,
            flow_m3_per_s: flow,
            across: 1,
            pending_m3: 0.0,
            impulse_n_s: 0.0,
            lost_m3: 0.0,
            active: true,
        }
    }

    /// A sub-particle nozzle (Q = 0.1 l0 v) emits one particle each time Q t reaches l0²,
    /// at the jet speed, with fresh ids; into a particle in its way it emits nothing and
    /// gives that particle the momentum the jet delivered, never more.
    #[test]
    fn a_nozzle_emits_its_volume_at_the_jet_speed_and_drives_what_is_in_the_way() {
        let (l0, dt) = (0.01, 1e-3);
        let materials = [Material::newtonian("water", 1000.0, 1e-3)];
        let mut n = [nozzle(0.1 * l0 * 10.0)];
        let mut p = Particles::<2>::default();
        let mut next_id = 7;
        let mut emitted = 0;
        for _ in 0..100 {
            emitted += emit(&mut n, &[], &materials, l0, &mut p, &mut next_id, dt);
            p.position.iter_mut().for_each(|x| x[0] += 10.0 * dt);
        }
        // 100 steps deliver Q t = 1e-3 m² = 10 particles of l0².
        assert_eq!(emitted, 10);
        assert_eq!(p.id, (7..17).collect::<Vec<u32>>());
        assert!(p.velocity.iter().all(|u| *u == Vect::<2>::new(10.0, 0.0)));
        let mut blocked = Particles::<2>::default();
        blocked.push(Kind::Fluid, 0, Vect::<2>::new(0.2 * l0, 0.0));
        let mut n = [nozzle(0.1 * l0 * 10.0)];
        let mut momentum = 0.0;
        for _ in 0..20 {
            assert_eq!(
                emit(&mut n, &[], &materials, l0, &mut blocked, &mut next_id, dt),
                0
            );
            momentum += 1000.0 * n[0].flow_m3_per_s * 10.0 * dt;
            let given = 1000.0 * l0 * l0 * blocked.velocity[0][0];
            assert!(given <= momentum * (1.0 + 1e-12), "{given} > {momentum}");
        }
        assert!((blocked.velocity[0][0] - 10.0).abs() < 1e-12);
    }
}
