//! Uniform body force (gravity, or a driving pressure gradient in a periodic channel).

use super::{Context, ExplicitTerm};
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use rayon::prelude::*;

pub struct Gravity<const D: usize> {
    pub acceleration_m_per_s2: Vect<D>,
}

impl<const D: usize> ExplicitTerm<D> for Gravity<D> {
    fn name(&self) -> &'static str {
        "gravity"
    }

    fn accelerate(&self, _ctx: &Context<D>, p: &Particles<D>, acc: &mut [Vect<D>]) {
        let g = self.acceleration_m_per_s2;
        acc.par_iter_mut().zip(&p.kind).for_each(|(a, k)| {
            if *k == Kind::Fluid {
                *a += g;
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::terms::fixture::{L0, lattice};

    /// Fluid particles take the body acceleration; wall particles take none.
    #[test]
    fn gravity_accelerates_the_fluid_only() {
        let (lat, p) = lattice::<2>(2, |x| {
            Some(if x[1] < -0.5 * L0 {
                Kind::Wall
            } else {
                Kind::Fluid
            })
        });
        let g = Vect::<2>::new(0.5, -9.81);
        let mut acc = vec![Vect::<2>::zeros(); p.len()];
        Gravity {
            acceleration_m_per_s2: g,
        }
        .accelerate(&lat.ctx(1e-3), &p, &mut acc);
        for (i, a) in acc.iter().enumerate() {
            let expected = if p.kind[i] == Kind::Fluid {
                g
            } else {
                Vect::zeros()
            };
            assert_eq!(*a, expected, "particle {i}");
        }
    }
}
