//! Explicit viscous diffusion with the MPS Laplacian (Koshizuka & Oka 1996):
//! a_i = (1/ρ_i) (2D/(λ n0)) Σ_j η_ij (u_j − u_i) w_ij, with the harmonic mean
//! η_ij = 2 η_i η_j/(η_i + η_j) between materials. Walls take the fluid's viscosity and act as
//! no-slip boundaries through the extrapolated wall velocity of Morris, Fox & Zhu (1997),
//! J. Comput. Phys. 136, 214–226: a wall particle at distance d_j behind the wall surface
//! carries u_j = u_w − (d_j/d_i)(u_i − u_w) for a fluid particle at distance d_i in front of
//! it, i.e. u_i − u_j = (1 + d_j/d_i)(u_i − u_w), with d_i kept at or above l0/2 (the
//! distance of the first fluid layer; Morris caps the factor instead, at 1.5, which on this
//! lattice leaves a 6 % error in the Poiseuille profile). Walls simply at rest let the flow
//! slip by about 0.7 l0 (a 14.6 % error in the same test).

use super::{Context, ExplicitTerm};
use crate::neighbours::CHUNK;
use crate::operators::for_each_within;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use rayon::prelude::*;

/// Diffusion number limit of the explicit scheme: dt ≤ C l0²/ν.
const DIFFUSION_NUMBER: f64 = 0.2;

/// The velocity difference u_i − u_j between fluid particle `i` and neighbour `j`, with the
/// Morris extrapolation when `j` belongs to a wall. `fluid_wall_distance_m` is d_i.
#[inline]
pub fn velocity_difference<const D: usize>(
    p: &Particles<D>,
    i: usize,
    j: usize,
    fluid_wall_distance_m: f64,
) -> Vect<D> {
    let du = p.velocity[i] - p.velocity[j];
    if p.kind[j] == Kind::Fluid {
        du
    } else {
        du * (1.0 + p.wall_distance_m[j] / fluid_wall_distance_m)
    }
}

/// d_i: the distance from fluid particle `i` to the nearest wall surface within `re`,
/// estimated as min_j (|r_ij| − d_j) over wall and dummy neighbours (exact for flat walls);
/// infinite when no wall is near.
pub fn distance_to_wall<const D: usize>(
    ctx: &Context<D>,
    p: &Particles<D>,
    i: usize,
    re: f64,
) -> f64 {
    let mut d = f64::INFINITY;
    for_each_within(
        ctx.domain,
        ctx.neighbours,
        &p.position,
        i,
        re,
        |j, _, r2, _| {
            if p.kind[j] != Kind::Fluid {
                d = d.min(r2.sqrt() - p.wall_distance_m[j]);
            }
        },
    );
    // Closer than the first lattice layer the extrapolation would grow without bound.
    d.max(0.5 * ctx.kernel.spacing_m)
}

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
                let ei = eta(i);
                let di = distance_to_wall(ctx, p, i, re);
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
                        sum -= velocity_difference(p, i, j, di) * (e * w);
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
