//! Explicit viscous diffusion with the MPS Laplacian (Koshizuka & Oka 1996):
//! a_i = (1/ρ_i) (2D/(λ n0)) Σ_j η_ij (u_j − u_i) w_ij, with the harmonic mean
//! η_ij = 2 η_i η_j/(η_i + η_j) between materials (walls take the fluid's viscosity, so they
//! act as no-slip boundaries moving with their own velocity).

use super::{Context, ExplicitTerm};
use crate::neighbours::CHUNK;
use crate::operators::for_each_within;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use rayon::prelude::*;

/// Diffusion number limit of the explicit scheme: dt ≤ C l0²/ν.
const DIFFUSION_NUMBER: f64 = 0.2;

pub struct ExplicitViscosity;

impl<const D: usize> ExplicitTerm<D> for ExplicitViscosity {
    fn name(&self) -> &'static str {
        "viscosity (explicit)"
    }

    fn accelerate(&self, ctx: &Context<D>, p: &Particles<D>, acc: &mut [Vect<D>]) {
        let re = ctx.kernel.re_lap;
        let coef = ctx.kernel.laplacian_coefficient();
        let eta = |k: usize| ctx.materials[p.material[k] as usize].viscosity_pa_s;
        acc.par_iter_mut()
            .enumerate()
            .with_min_len(CHUNK)
            .for_each(|(i, a)| {
                if p.kind[i] != Kind::Fluid {
                    return;
                }
                let (ui, ei) = (&p.velocity[i], eta(i));
                let mut sum = Vect::<D>::zeros();
                for_each_within(
                    ctx.domain,
                    ctx.neighbours,
                    &p.position,
                    i,
                    re,
                    |j, _, _, w| {
                        let ej = if p.kind[j] == Kind::Fluid { eta(j) } else { ei };
                        let e = if ei + ej > 0.0 {
                            2.0 * ei * ej / (ei + ej)
                        } else {
                            0.0
                        };
                        sum += (p.velocity[j] - ui) * (e * w);
                    },
                );
                *a += sum * (coef / ctx.density(p, i));
            });
    }

    fn max_time_step(&self, ctx: &Context<D>, _p: &Particles<D>) -> Option<f64> {
        let nu = ctx
            .materials
            .iter()
            .map(|m| m.kinematic_viscosity_m2_per_s())
            .fold(0.0, f64::max);
        (nu > 0.0).then(|| DIFFUSION_NUMBER * ctx.kernel.spacing_m.powi(2) / nu)
    }
}
