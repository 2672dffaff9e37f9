//! Collision treatment against clumping (Koshizuka & Oka 1996; Lee et al. 2011): two
//! particles closer than `distance_ratio · l0` that still approach exchange momentum along
//! their line of centres with restitution `e`; walls have infinite mass. Each particle
//! gathers its own change from the old velocities, so the pass is parallel and deterministic.
//!
//! Pair collisions alone do not close a wall: in 3D a fluid particle fits through the middle
//! of four wall particles, l0/√2 from each, farther than the collision distance. A wall guard
//! therefore also keeps every fluid particle at least half the collision distance in front of
//! the wall surface, which it finds from the wall particles' stored depth behind it
//! (distance d_i = min_j (|r_ij| − d_j), normal along r_ij of that j): a particle closer than
//! that is put back on it and loses its approaching normal velocity, with restitution `e`.

use super::{Context, Correction};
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
                for &j in ctx.neighbours.within(i, d) {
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
        hits + self.guard_walls(ctx, p)
    }

    /// The wall guard; returns the number of particles it moved.
    fn guard_walls<const D: usize>(&self, ctx: &Context<D>, p: &mut Particles<D>) -> usize {
        let min_distance = 0.5 * self.distance_ratio * ctx.kernel.spacing_m;
        let e = self.restitution;
        let pp = &*p;
        let fixes: Vec<(usize, Vect<D>, Vect<D>)> = (0..pp.len())
            .into_par_iter()
            .with_min_len(CHUNK)
            .filter_map(|i| {
                if pp.kind[i] != Kind::Fluid {
                    return None;
                }
                let mut best: Option<(f64, Vect<D>)> = None;
                for &j in ctx.neighbours.of(i) {
                    let j = j as usize;
                    if pp.kind[j] == Kind::Fluid {
                        continue;
                    }
                    let r = ctx.domain.delta(&pp.position[j], &pp.position[i]);
                    let len = r.norm();
                    let d = len - pp.wall_distance_m[j];
                    if len > 0.0 && best.is_none_or(|(b, _)| d < b) {
                        best = Some((d, r / len));
                    }
                }
                let (d, n) = best?;
                if d >= min_distance {
                    return None;
                }
                let approach = pp.velocity[i].dot(&n);
                let dv = if approach < 0.0 {
                    -n * ((1.0 + e) * approach)
                } else {
                    Vect::<D>::zeros()
                };
                Some((i, n * (min_distance - d), dv))
            })
            .collect();
        for (i, dx, dv) in &fixes {
            p.position[*i] += dx;
            p.velocity[*i] += dv;
        }
        fixes.len()
    }
}

impl<const D: usize> Correction<D> for Collision {
    fn name(&self) -> &'static str {
        "collision"
    }

    fn apply(&self, ctx: &Context<D>, p: &mut Particles<D>, work: &mut Vec<Vect<D>>) -> usize {
        Collision::apply(self, ctx, p, work)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terms::fixture::pair;

    /// Two equal particles 0.4 l0 apart closing at 2 m/s leave at 2e m/s (e = 0.2), with
    /// their momentum kept; a pair that separates, or one farther than 0.5 l0, is left alone.
    #[test]
    fn a_closing_pair_bounces_with_the_restitution_and_keeps_its_momentum() {
        let run = |gap: f64, speed: f64| {
            let (lat, mut p) = pair::<2>(gap);
            p.velocity[0][0] = speed;
            p.velocity[1][0] = -speed;
            let hits = Collision {
                distance_ratio: 0.5,
                restitution: 0.2,
            }
            .apply(&lat.ctx(1e-4), &mut p, &mut Vec::new());
            (hits, p.velocity[0][0], p.velocity[1][0])
        };
        let (hits, u0, u1) = run(0.4, 1.0);
        assert!(hits > 0);
        assert!(
            (u0 + 0.2).abs() < 1e-12 && (u1 - 0.2).abs() < 1e-12,
            "{u0} {u1}"
        );
        assert!((u0 + u1).abs() < 1e-12);
        assert_eq!(run(0.4, -1.0), (0, -1.0, 1.0));
        assert_eq!(run(0.6, 1.0), (0, 1.0, -1.0));
    }
}
