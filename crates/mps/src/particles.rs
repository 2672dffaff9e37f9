//! Particle storage as a structure of arrays, suited to parallel gather loops.

use crate::vector::Vect;
use serde::{Deserialize, Serialize};

/// The body id of a particle that belongs to no body (fixed walls and fluid).
pub const NO_BODY: u16 = u16::MAX;

/// What a particle is to the solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum Kind {
    /// Moves with the flow; carries all terms.
    Fluid = 0,
    /// Wall particle: fixed, pressure solved (Koshizuka & Oka 1996).
    Wall = 1,
    /// Dummy particle behind a wall: completes the number density only.
    Dummy = 2,
}

/// All particles of a run. Every array has one entry per particle; `id` is stable across the
/// reorderings that keep neighbours close in memory.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Particles<const D: usize> {
    pub id: Vec<u32>,
    pub kind: Vec<Kind>,
    pub material: Vec<u16>,
    pub position: Vec<Vect<D>>,
    pub velocity: Vec<Vect<D>>,
    pub pressure: Vec<f64>,
    pub number_density: Vec<f64>,
    pub free_surface: Vec<bool>,
    /// Distance from a wall or dummy particle to the wall surface (m), zero for fluid: used to
    /// extrapolate the fluid velocity into walls (Morris et al. 1997).
    pub wall_distance_m: Vec<f64>,
    /// Apparent viscosity (Pa·s) from the particle's rheology and shear rate.
    pub viscosity_pa_s: Vec<f64>,
    /// Shear rate γ̇ (1/s) of the last rheology update.
    pub shear_rate_per_s: Vec<f64>,
    /// The moving body a wall or dummy particle belongs to ([`NO_BODY`] for none).
    pub body: Vec<u16>,
    /// The velocity the last implicit viscosity solve gave (before the pressure correction),
    /// the next solve's initial guess; NaN until the particle's first solve.
    pub viscous_velocity: Vec<Vect<D>>,
}

impl<const D: usize> Particles<D> {
    pub fn len(&self) -> usize {
        self.position.len()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Appends a particle at rest; its id is its index at the time of insertion.
    pub fn push(&mut self, kind: Kind, material: u16, position: Vect<D>) {
        self.id.push(self.position.len() as u32);
        self.kind.push(kind);
        self.material.push(material);
        self.position.push(position);
        self.velocity.push(Vect::<D>::zeros());
        self.pressure.push(0.0);
        self.number_density.push(0.0);
        self.free_surface.push(false);
        self.wall_distance_m.push(0.0);
        self.viscosity_pa_s.push(0.0);
        self.shear_rate_per_s.push(0.0);
        self.body.push(NO_BODY);
        self.viscous_velocity.push(Vect::<D>::repeat(f64::NAN));
    }

    /// Appends a wall or dummy particle `wall_distance_m` behind the wall surface.
    pub fn push_wall(
        &mut self,
        kind: Kind,
        material: u16,
        position: Vect<D>,
        wall_distance_m: f64,
    ) {
        self.push(kind, material, position);
        *self.wall_distance_m.last_mut().expect("just pushed") = wall_distance_m;
    }

    /// Applies velocity changes `dv` and moves each particle by `dv · dt` (the position
    /// update of a velocity correction within a step).
    pub fn kick(&mut self, dv: &[Vect<D>], dt: f64) {
        use rayon::prelude::*;
        self.velocity
            .par_iter_mut()
            .zip(self.position.par_iter_mut())
            .zip(dv.par_iter())
            .for_each(|((u, x), d)| {
                *u += d;
                *x += d * dt;
            });
    }

    pub fn count(&self, kind: Kind) -> usize {
        self.kind.iter().filter(|&&k| k == kind).count()
    }

    /// Reorders every array so that new index `i` holds old particle `order[i]`; entries not
    /// listed in `order` are dropped.
    pub fn permute(&mut self, order: &[u32]) {
        fn apply<T: Clone>(v: &mut Vec<T>, order: &[u32]) {
            let out: Vec<T> = order.iter().map(|&i| v[i as usize].clone()).collect();
            *v = out;
        }
        apply(&mut self.id, order);
        apply(&mut self.kind, order);
        apply(&mut self.material, order);
        apply(&mut self.position, order);
        apply(&mut self.velocity, order);
        apply(&mut self.pressure, order);
        apply(&mut self.number_density, order);
        apply(&mut self.free_surface, order);
        apply(&mut self.wall_distance_m, order);
        apply(&mut self.viscosity_pa_s, order);
        apply(&mut self.shear_rate_per_s, order);
        apply(&mut self.body, order);
        apply(&mut self.viscous_velocity, order);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn permute_reorders_and_drops() {
        let mut p = Particles::<2>::default();
        for i in 0..3 {
            p.push(Kind::Fluid, 0, Vect::<2>::new(i as f64, 0.0));
        }
        p.permute(&[2, 0]);
        assert_eq!(p.id, vec![2, 0]);
        assert_eq!(p.position[0][0], 2.0);
        assert_eq!(p.len(), 2);
    }
}
