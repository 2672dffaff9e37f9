//! Particle shifting: a small displacement of each fluid particle away from where its
//! neighbours crowd, δr_i = −A l0² (D/n0) Σ_j r_ij w_ij/|r_ij|², capped at 0.05 l0 per step.
//! It is the Fickian shifting of Lind et al. (2012), J. Comput. Phys. 231, 1499–1523, with the
//! MPS weight in place of the kernel gradient. It keeps the particle arrangement regular where
//! the corrected pressure gradient, which has no repulsion, would let particles pair up.
//! Free-surface particles and their neighbours are not shifted, so the surface does not
//! diffuse. Velocities are not interpolated to the new positions: at A = 0.005 the shift is
//! a small fraction of l0 per step.

use super::{Context, Correction};
use crate::neighbours::CHUNK;
use crate::operators::for_each_within;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use rayon::prelude::*;

/// The largest shift of one step, in l0.
const MAX_SHIFT: f64 = 0.05;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shifting {
    /// A, dimensionless.
    pub coefficient: f64,
}

impl Shifting {
    /// Moves the fluid particles; `dx` is a work buffer.
    pub fn apply<const D: usize>(
        &self,
        ctx: &Context<D>,
        p: &mut Particles<D>,
        dx: &mut Vec<Vect<D>>,
    ) {
        let l0 = ctx.kernel.spacing_m;
        let re = ctx.kernel.re_n;
        let scale = self.coefficient * l0 * l0 * ctx.kernel.gradient_coefficient();
        let pp = &*p;
        dx.clear();
        dx.resize(pp.len(), Vect::<D>::zeros());
        dx.par_iter_mut()
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, d)| {
                if pp.kind[i] != Kind::Fluid || pp.free_surface[i] {
                    return;
                }
                let mut near_surface = false;
                let mut sum = Vect::<D>::zeros();
                for_each_within(
                    ctx.domain,
                    ctx.neighbours,
                    &pp.position,
                    i,
                    re,
                    |j, r, r2, w| {
                        sum += r * (w / r2);
                        near_surface |= pp.free_surface[j] && pp.kind[j] == Kind::Fluid;
                    },
                );
                if near_surface {
                    return;
                }
                let shift = -sum * scale;
                let len = shift.norm();
                *d = if len > MAX_SHIFT * l0 {
                    shift * (MAX_SHIFT * l0 / len)
                } else {
                    shift
                };
            });
        p.position
            .par_iter_mut()
            .zip(dx.par_iter())
            .for_each(|(x, d)| *x += d);
    }
}

impl<const D: usize> Correction<D> for Shifting {
    fn name(&self) -> &'static str {
        "shifting"
    }

    /// Counts nothing: returns 0.
    fn apply(&self, ctx: &Context<D>, p: &mut Particles<D>, work: &mut Vec<Vect<D>>) -> usize {
        Shifting::apply(self, ctx, p, work);
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terms::fixture::{L0, at, lattice};

    /// In a 13 × 13 lattice with its centre particle moved 0.1 l0 along x, shifting moves it
    /// back along −x by at most 0.05 l0, and leaves a particle whose neighbourhood is a full
    /// lattice where it is.
    #[test]
    fn a_displaced_particle_is_shifted_back_and_a_regular_one_stays() {
        let (mut lat, mut p) = lattice::<2>(6, |_| Some(Kind::Fluid));
        let centre = at(&p, Vect::<2>::zeros());
        let far = at(&p, Vect::<2>::new(-3.0 * L0, 0.0));
        p.position[centre][0] = 0.1 * L0;
        lat.refresh(&p);
        let ctx = lat.ctx(1e-3);
        crate::Numerics::default()
            .free_surface()
            .detect(&ctx, &mut p);
        let before = p.position.clone();
        Shifting { coefficient: 0.005 }.apply(&ctx, &mut p, &mut Vec::new());
        let moved = p.position[centre] - before[centre];
        assert!(
            moved[0] < 0.0 && moved[0] >= -0.05 * L0 - 1e-18,
            "{moved:?}"
        );
        assert!(moved[1].abs() < 1e-18);
        assert!((p.position[far] - before[far]).norm() < 1e-15 * L0);
    }
}
