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

impl Default for FreeSurface {
    fn default() -> Self {
        Self {
            number_density_ratio: 0.97,
            neighbour_ratio: 0.85,
        }
    }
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
