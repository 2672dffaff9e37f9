//! Particle number density and free-surface detection.
//!
//! A fluid or wall particle is on the free surface (Dirichlet p = 0) when its number density
//! falls below β·n0 (Koshizuka & Oka 1996, β = 0.97) or when it has fewer than
//! `neighbour_ratio`·N0 neighbours within re (the neighbour-count criterion of
//! Tanaka & Masunaga 2010 and Lee et al. 2011), which catches splashes and thin sheets whose
//! number density is close to n0.

use super::Context;
use crate::neighbours::CHUNK;
use crate::operators::for_each_within;
use crate::particles::{Kind, Particles};
use rayon::prelude::*;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeSurface {
    /// β: surface when n < β n0.
    pub number_density_ratio: f64,
    /// Surface when the neighbour count is below this fraction of the full-lattice count.
    pub neighbour_ratio: f64,
}

impl FreeSurface {
    /// Computes the number density of every non-dummy particle and its surface flag.
    pub fn detect<const D: usize>(&self, ctx: &Context<D>, p: &mut Particles<D>) {
        let re = ctx.kernel.re_n;
        let n_limit = self.number_density_ratio * ctx.kernel.n0;
        let count_limit = self.neighbour_ratio * ctx.kernel.neighbours0 as f64;
        let (pos, kind) = (&p.position, &p.kind);
        p.number_density
            .par_iter_mut()
            .zip(p.free_surface.par_iter_mut())
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, (n, surface))| {
                if kind[i] == Kind::Dummy {
                    *n = ctx.kernel.n0;
                    *surface = false;
                    return;
                }
                let (mut sum, mut count) = (0.0, 0usize);
                for_each_within(ctx.domain, ctx.neighbours, pos, i, re, |_, _, _, w| {
                    sum += w;
                    count += 1;
                });
                *n = sum;
                *surface = sum < n_limit || (count as f64) < count_limit;
            });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terms::fixture::{L0, at, lattice};
    use crate::vector::Vect;

    /// In a 9 × 9 block the centre has the lattice's n0 and is inside; the edge rows fall
    /// below β n0 and are on the surface. The corners of the next ring lack 2 of their 12
    /// neighbours, which the neighbour-count criterion (0.85) flags and β alone does not.
    /// Both particles of a lone pair are on the surface.
    #[test]
    fn the_edges_of_a_block_are_free_surface_and_its_centre_is_not() {
        for neighbour_ratio in [0.85, 0.0] {
            let (lat, mut p) = lattice::<2>(4, |_| Some(Kind::Fluid));
            let ctx = lat.ctx(1e-3);
            let criterion = FreeSurface {
                neighbour_ratio,
                ..crate::Numerics::default().free_surface()
            };
            criterion.detect(&ctx, &mut p);
            let centre = at(&p, Vect::<2>::zeros());
            assert!((p.number_density[centre] / ctx.kernel.n0 - 1.0).abs() < 1e-12);
            for i in 0..p.len() {
                let x = p.position[i].abs() / L0;
                let edge = x.max() > 3.5;
                let corner = x.min() > 2.5 && neighbour_ratio > 0.0;
                assert_eq!(p.free_surface[i], edge || corner, "{:?}", p.position[i]);
            }
        }
        let (lat, mut pair) =
            lattice::<2>(1, |x| (x[1] == 0.0 && x[0] >= 0.0).then_some(Kind::Fluid));
        crate::Numerics::default()
            .free_surface()
            .detect(&lat.ctx(1e-3), &mut pair);
        assert!(pair.free_surface.iter().all(|&s| s));
    }
}
