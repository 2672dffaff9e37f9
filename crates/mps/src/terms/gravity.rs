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
