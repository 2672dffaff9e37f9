//! The physical terms of the time step, each behind a small interface so that a new law
//! (a rheology, surface tension, another pressure solver) goes into one file.

pub mod collision;
pub mod free_surface;
pub mod gravity;
pub mod pressure;
pub mod repulsion;
pub mod shifting;
pub mod surface_tension;
pub mod viscosity;

use crate::bodies::{Loads, NO_BODY};
use crate::domain::Domain;
use crate::kernel::Kernel;
use crate::material::Material;
use crate::neighbours::{CHUNK, Neighbours};
use crate::operators::for_each_within;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;

/// What every term may read during a step.
pub struct Context<'a, const D: usize> {
    pub domain: &'a Domain<D>,
    pub kernel: &'a Kernel,
    pub materials: &'a [Material],
    pub neighbours: &'a Neighbours<D>,
    /// The time step (s).
    pub dt: f64,
    /// The body acceleration acting on the fluid (gravity), m/s².
    pub gravity_m_per_s2: Vect<D>,
}

impl<const D: usize> Context<'_, D> {
    /// Density of particle `j` as seen from particle `i` in pair terms: a wall takes the
    /// density of the fluid it touches, so that walls do not change the fluid's pressure.
    #[inline(always)]
    fn pair_density(&self, p: &Particles<D>, i: usize, j: usize) -> f64 {
        let own = |k: usize| self.materials[p.material[k] as usize].density_kg_per_m3;
        match (p.kind[i], p.kind[j]) {
            (Kind::Fluid, Kind::Fluid) | (Kind::Wall | Kind::Dummy, Kind::Wall | Kind::Dummy) => {
                own(j)
            }
            (Kind::Fluid, _) => own(i),
            (_, Kind::Fluid) => own(j),
        }
    }

    /// The interface density of a pair, (ρ_i + ρ_j)/2 with walls seen as the fluid they touch;
    /// symmetric in i and j.
    #[inline(always)]
    pub fn interface_density(&self, p: &Particles<D>, i: usize, j: usize) -> f64 {
        0.5 * (self.pair_density(p, i, j) + self.pair_density(p, j, i))
    }

    pub fn density(&self, p: &Particles<D>, i: usize) -> f64 {
        self.materials[p.material[i] as usize].density_kg_per_m3
    }
}

/// An explicit acceleration (gravity, explicit viscosity): adds to `acc`
/// for fluid particles, from the state at the start of the step.
pub trait ExplicitTerm<const D: usize>: Send + Sync {
    fn name(&self) -> &'static str;
    fn accelerate(&self, ctx: &Context<D>, p: &Particles<D>, acc: &mut [Vect<D>]);
    /// The largest stable time step this term allows (s), if it limits one.
    fn max_time_step(&self, _ctx: &Context<D>, _p: &Particles<D>) -> Option<f64> {
        None
    }
}

/// A correction of the particle state between the parts of the pressure projection
/// (collision, pair repulsion, shifting): it moves or kicks fluid particles in place, with
/// `work` as a buffer of its own. The step applies its list of corrections in order, at a
/// fixed point of the projection (see [`Simulation::step`](crate::Simulation::step)).
pub trait Correction<const D: usize>: Send + Sync {
    fn name(&self) -> &'static str;
    /// Applies the correction; returns how many particles or pairs it acted on, where it
    /// counts them (the collisions), else 0.
    fn apply(&self, ctx: &Context<D>, p: &mut Particles<D>, work: &mut Vec<Vect<D>>) -> usize;
}

/// Fills `loads` with the force of the fluid on each moving body: for every fluid particle
/// `i`, `pair(i)` gives the force on the body of each neighbour `j` within `re` that belongs
/// to one, from `(j, r_ij, |r_ij|², w_ij)`.
pub(crate) fn gather_body_loads<const D: usize, F, G>(
    ctx: &Context<D>,
    p: &Particles<D>,
    re: f64,
    loads: &mut Loads<D>,
    pair: F,
) where
    F: Fn(usize) -> G + Sync,
    G: FnMut(usize, Vect<D>, f64, f64) -> Vect<D>,
{
    use rayon::prelude::*;
    loads
        .par_per_particle()
        .enumerate()
        .with_min_len(CHUNK)
        .for_each(|(i, slot)| {
            if p.kind[i] != Kind::Fluid {
                return;
            }
            let mut force = pair(i);
            for_each_within(
                ctx.domain,
                ctx.neighbours,
                &p.position,
                i,
                re,
                |j, r, r2, w| {
                    let b = p.body[j];
                    if b != NO_BODY {
                        slot[b as usize] += force(j, r, r2, w);
                    }
                },
            );
        });
}
