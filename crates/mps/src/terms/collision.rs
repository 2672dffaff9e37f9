//! Collision treatment against clumping (Koshizuka & Oka 1996; Lee et al. 2011): two
//! particles closer than `distance_ratio · l0` that still approach exchange momentum along
//! their line of centres with restitution `e`; walls have infinite mass. Each particle
//! gathers its own change from the old velocities, so the pass is parallel and deterministic.

use super::Context;
use crate::neighbours::CHUNK;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use rayon::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collision {
    /// Distance below which approaching particles collide, in units of l0 (Koshizuka: 0.5).
    pub distance_ratio: f64,
    /// Coefficient of restitution (Koshizuka: 0.2).
    pub restitution: f64,
}

impl Default for Collision {
    fn default() -> Self {
        Self {
            distance_ratio: 0.5,
            restitution: 0.2,
        }
    }
}

impl Collision {
    /// Corrects velocities and positions of fluid particles; returns the number of collisions.
    pub fn apply<const D: usize>(
        &self,
        ctx: &Context<D>,
        p: &mut Particles<D>,
        dv: &mut Vec<Vect<D>>,
    ) -> usize {
        let d = self.distance_ratio * ctx.kernel.spacing_m;
        let d2 = d * d;
        let e = self.restitution;
        dv.clear();
        dv.resize(p.len(), Vect::<D>::zeros());
        let pp = &*p;
        let hits: usize = dv
            .par_iter_mut()
            .enumerate()
            .with_min_len(CHUNK)
            .map(|(i, dvi)| {
                if pp.kind[i] != Kind::Fluid {
                    return 0;
                }
                let mut hits = 0;
                let mi = ctx.density(pp, i);
                for &j in ctx.neighbours.of(i) {
                    let j = j as usize;
                    let r = ctx.domain.delta(&pp.position[i], &pp.position[j]);
                    let r2 = r.norm_squared();
                    if r2 >= d2 || r2 == 0.0 {
                        continue;
                    }
                    let n = r / r2.sqrt();
                    let approach = (pp.velocity[j] - pp.velocity[i]).dot(&n);
                    if approach < 0.0 {
                        let share = if pp.kind[j] == Kind::Fluid {
                            let mj = ctx.density(pp, j);
                            mj / (mi + mj)
                        } else {
                            1.0
                        };
                        *dvi += n * ((1.0 + e) * share * approach);
                        hits += 1;
                    }
                }
                hits
            })
            .sum();
        p.kick(dv, ctx.dt);
        hits
    }
}
