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

/// A small lattice for the terms' unit tests: particles on the points within `k` spacings
/// of the origin (per axis), and what a [`Context`] borrows.
#[cfg(test)]
pub(crate) mod fixture {
    use super::Context;
    use crate::domain::Domain;
    use crate::kernel::Kernel;
    use crate::material::Material;
    use crate::neighbours::Neighbours;
    use crate::particles::{Kind, Particles};
    use crate::vector::Vect;

    pub const L0: f64 = 0.01;
    pub const DENSITY: f64 = 1000.0;

    pub struct Lattice<const D: usize> {
        domain: Domain<D>,
        kernel: Kernel,
        materials: Vec<Material>,
        neighbours: Neighbours<D>,
    }

    /// The lattice points within `k` spacings of the origin, as `kind(x)` places them
    /// (`None`: no particle), all of one Newtonian material of 1e-3 Pa·s.
    pub fn lattice<const D: usize>(
        k: i64,
        kind: impl Fn(&Vect<D>) -> Option<Kind>,
    ) -> (Lattice<D>, Particles<D>) {
        let mut p = Particles::<D>::default();
        for c in 0..(2 * k + 1).pow(D as u32) {
            let mut x = Vect::<D>::zeros();
            let mut rest = c;
            for a in 0..D {
                x[a] = ((rest % (2 * k + 1)) - k) as f64 * L0;
                rest /= 2 * k + 1;
            }
            if let Some(kind) = kind(&x) {
                p.push(kind, 0, x);
            }
        }
        let extent = Vect::<D>::repeat((k + 4) as f64 * L0);
        let kernel = Kernel::new(D, L0, 2.1, 3.1);
        let neighbours = Neighbours::new(kernel.re_min(), kernel.re_max(), 0.0);
        let mut lattice = Lattice {
            domain: Domain::new(-extent, extent),
            kernel,
            materials: vec![Material::newtonian("liquid", DENSITY, 1e-3)],
            neighbours,
        };
        lattice.refresh(&p);
        (lattice, p)
    }

    impl<const D: usize> Lattice<D> {
        /// Rebuilds the neighbour list after particles moved.
        pub fn refresh(&mut self, p: &Particles<D>) {
            self.neighbours = Neighbours::new(self.kernel.re_min(), self.kernel.re_max(), 0.0);
            self.neighbours.ensure(&self.domain, &p.position, &p.kind);
        }

        pub fn ctx(&self, dt: f64) -> Context<'_, D> {
            Context {
                domain: &self.domain,
                kernel: &self.kernel,
                materials: &self.materials,
                neighbours: &self.neighbours,
                dt,
                gravity_m_per_s2: Vect::<D>::zeros(),
            }
        }
    }

    /// Two fluid particles on the x axis, `gap` spacings apart: particle 0 at −l0, particle 1
    /// to its right.
    pub fn pair<const D: usize>(gap: f64) -> (Lattice<D>, Particles<D>) {
        let (mut lat, mut p) = lattice::<D>(1, |x| {
            (x.iter().skip(1).all(|&c| c == 0.0) && x[0] <= 0.0).then_some(Kind::Fluid)
        });
        p.position[1][0] = p.position[0][0] + gap * L0;
        lat.refresh(&p);
        (lat, p)
    }

    /// The index of the particle at `x` (to 1e-9 l0).
    pub fn at<const D: usize>(p: &Particles<D>, x: Vect<D>) -> usize {
        (0..p.len())
            .find(|&i| (p.position[i] - x).norm() < 1e-9 * L0)
            .expect("a particle there")
    }
}
