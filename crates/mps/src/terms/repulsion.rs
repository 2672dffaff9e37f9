//! Pair repulsion against particle pairing (the repulsive part of the dynamic particle
//! collision, as in Jandaghian, Siaben & Shakibaeinia, "Stability and accuracy of the weakly
//! compressible SPH with particle regularization techniques", arXiv:2110.10076): two
//! fluid particles closer than l0 are pushed apart by a background pressure
//! p_b = λ |p_i + p_j| χ_ij, χ_ij = √(l0/r − 1) (the MPS weight with support l0, 1 at l0/2),
//! δu_i = (Δt/ρ_i) Σ_j p_b r_ij/|r_ij|². On a lattice at spacing l0 it is zero, so it does not
//! touch a fluid at rest; it acts on pairs that close in, which the corrected pressure
//! gradient, having no repulsion of its own, lets grow. Walls count as partners of infinite
//! mass. Each particle gathers its own change from the old state: parallel, deterministic.

use super::{Context, Correction};
use crate::neighbours::CHUNK;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use rayon::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairRepulsion {
    /// λ, dimensionless.
    pub coefficient: f64,
}

impl PairRepulsion {
    /// Kicks the fluid particles apart; `dv` is a work buffer.
    pub fn apply<const D: usize>(
        &self,
        ctx: &Context<D>,
        p: &mut Particles<D>,
        dv: &mut Vec<Vect<D>>,
    ) {
        let l0 = ctx.kernel.spacing_m;
        let l02 = l0 * l0;
        let lambda = self.coefficient;
        dv.clear();
        dv.resize(p.len(), Vect::<D>::zeros());
        let pp = &*p;
        dv.par_iter_mut()
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, dvi)| {
                if pp.kind[i] != Kind::Fluid {
                    return;
                }
                let rho = ctx.density(pp, i);
                for &j in ctx.neighbours.of(i) {
                    let j = j as usize;
                    if pp.kind[j] == Kind::Dummy {
                        continue;
                    }
                    let r = ctx.domain.delta(&pp.position[j], &pp.position[i]);
                    let r2 = r.norm_squared();
                    if r2 >= l02 || r2 == 0.0 {
                        continue;
                    }
                    let chi = (l0 / r2.sqrt() - 1.0).sqrt();
                    let pb = lambda * (pp.pressure[i] + pp.pressure[j]).abs() * chi;
                    *dvi += r * (ctx.dt * pb / (rho * r2));
                }
            });
        p.kick(dv, ctx.dt);
    }
}

impl<const D: usize> Correction<D> for PairRepulsion {
    fn name(&self) -> &'static str {
        "pair repulsion"
    }

    /// Counts nothing: returns 0.
    fn apply(&self, ctx: &Context<D>, p: &mut Particles<D>, work: &mut Vec<Vect<D>>) -> usize {
        PairRepulsion::apply(self, ctx, p, work);
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terms::fixture::{DENSITY, L0, pair};

    /// A pair 0.8 l0 apart at 100 Pa each is pushed apart by (Δt/ρ) λ (p_i + p_j) χ /r with
    /// χ = √(l0/r − 1) = 0.5, equal and opposite; at l0 apart nothing happens.
    #[test]
    fn a_close_pair_is_pushed_apart_and_a_lattice_pair_is_not() {
        let run = |gap: f64| {
            let (lat, mut p) = pair::<2>(gap);
            p.pressure.fill(100.0);
            PairRepulsion { coefficient: 0.05 }.apply(&lat.ctx(1e-4), &mut p, &mut Vec::new());
            (p.velocity[0], p.velocity[1])
        };
        let (u0, u1) = run(0.8);
        let expected = 1e-4 / DENSITY * 0.05 * 200.0 * 0.5 / (0.8 * L0);
        assert!(
            (u0[0] / -expected - 1.0).abs() < 1e-12,
            "{u0:?}, expected {expected}"
        );
        assert!((u0 + u1).norm() < 1e-15 && u0[1] == 0.0);
        let (u0, u1) = run(1.0);
        assert_eq!((u0, u1), (Vect::zeros(), Vect::zeros()));
    }
}
