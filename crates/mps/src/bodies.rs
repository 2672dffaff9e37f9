//! Rigid bodies made of wall and dummy particles that move with a prescribed motion (the
//! platens of a compression test, a grouting rod), and the loads the fluid puts on them.
//!
//! A body's particles carry its rigid velocity u = v + ω e × (x − c), with e the axis normal
//! to the plane of the first two axes (the vertical z in 3D, the out-of-plane axis in 2D), so
//! the no-slip viscous term and the pressure equation see the moving wall. Each step the
//! particles are rotated exactly by ω Δt about c and translated by v Δt; c moves with v.
//! The schedule (what v and ω are at a given time) belongs to the caller, who may change
//! them between steps.
//!
//! The load on a body is the force its particles exert on the fluid, with the sign reversed:
//! the pair terms of the pressure gradient and of the viscous Laplacian in which a body
//! particle appears, times the fluid particle's mass ρ l0^D (N in 3D, N/m in 2D). Contributions
//! are gathered per fluid particle and summed in index order, so loads do not depend on the
//! thread count.

use crate::geometry::Shape;
pub use crate::particles::NO_BODY;
use crate::vector::Vect;
use serde::{Deserialize, Serialize};

/// A rigid body's motion and the load of the last step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body<const D: usize> {
    pub name: String,
    pub velocity_m_per_s: Vect<D>,
    /// Angular velocity about the axis normal to the plane of axes 0 and 1 (rad/s,
    /// anticlockwise seen from +z).
    pub angular_velocity_rad_per_s: f64,
    /// A point of the rotation axis; moves with the body.
    pub centre_m: Vect<D>,
    /// Force of the fluid on the body in the last step: pressure part.
    pub pressure_force_n: Vect<D>,
    /// Force of the fluid on the body in the last step: viscous part.
    pub viscous_force_n: Vect<D>,
}

impl<const D: usize> Body<D> {
    /// A body at rest whose rotation axis passes through `centre_m`.
    pub fn new(name: impl Into<String>, centre_m: Vect<D>) -> Self {
        Self {
            name: name.into(),
            velocity_m_per_s: Vect::<D>::zeros(),
            angular_velocity_rad_per_s: 0.0,
            centre_m,
            pressure_force_n: Vect::<D>::zeros(),
            viscous_force_n: Vect::<D>::zeros(),
        }
    }

    /// Total force of the fluid on the body in the last step.
    pub fn force_n(&self) -> Vect<D> {
        self.pressure_force_n + self.viscous_force_n
    }

    /// The rigid velocity at `x`.
    pub fn velocity_at(&self, x: &Vect<D>) -> Vect<D> {
        let mut u = self.velocity_m_per_s;
        let w = self.angular_velocity_rad_per_s;
        if w != 0.0 {
            let r = x - self.centre_m;
            u[0] -= w * r[1];
            u[1] += w * r[0];
        }
        u
    }

    /// Where the point `x` of the body is after `dt`.
    pub fn displace(&self, x: &Vect<D>, dt: f64) -> Vect<D> {
        let mut out = *x;
        let angle = self.angular_velocity_rad_per_s * dt;
        if angle != 0.0 {
            let (s, c) = angle.sin_cos();
            let r = x - self.centre_m;
            out[0] = self.centre_m[0] + c * r[0] - s * r[1];
            out[1] = self.centre_m[1] + s * r[0] + c * r[1];
        }
        out + self.velocity_m_per_s * dt
    }
}

/// An inflow nozzle: emits fluid particles of `material` at `speed_m_per_s` along
/// `direction`, at the volume flow `flow_m3_per_s`, from `position_m`; on a body it moves and
/// turns with it and adds the body's velocity to the jet's.
///
/// A nozzle narrower than a particle keeps both the mass flux ρQ and the momentum flux ρQv:
/// it emits rows of particles at the true jet speed v, as often as the emitted volume needs
/// (one row of n particles of volume l0^D each time Q·t grows by n l0^D), so that the jet
/// is a train of particles spaced v n l0^D/Q apart, more than l0 when the nozzle is small.
/// Slowing the jet to fill a wider opening would keep the mass flux but lose momentum flux.
///
/// A row is emitted only into free space: two particles at one point would make the number
/// density unbounded. When fluid is in the way (a jet into water or into ground), the nozzle
/// drives it: the particles within 0.9 l0 of the row are brought up to the jet velocity along
/// the jet, as the jet's front, until the space is clear. The impulse they get is drawn from
/// the momentum the jet has delivered so far (ρQv per second, less what the emitted rows
/// carried), so the nozzle never puts in more momentum than the jet has, and the volume not
/// yet emitted follows as soon as the way is clear, up to two rows of it; beyond that it
/// is given up and counted in `lost_m3`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Nozzle<const D: usize> {
    pub material: u16,
    /// The body it is mounted on, if any (its position then moves with the body).
    pub body: Option<usize>,
    pub position_m: Vect<D>,
    /// Unit vector of the jet.
    pub direction: Vect<D>,
    pub speed_m_per_s: f64,
    pub flow_m3_per_s: f64,
    /// Particles across the jet (rounded nozzle width over l0, at least 1).
    pub across: usize,
    /// Volume accumulated but not yet emitted (m³, or m² in 2D).
    pub pending_m3: f64,
    /// Momentum delivered by the jet but not yet given to particles (N·s, or N·s/m in 2D).
    pub impulse_n_s: f64,
    /// Volume given up while the way was shut for longer than two rows (m³, m² in 2D).
    pub lost_m3: f64,
    /// Whether the nozzle sprays now (a process schedule switches it).
    pub active: bool,
}

impl<const D: usize> Nozzle<D> {
    /// The points of one emitted row: `across` points spaced l0 apart, centred on the
    /// nozzle, across the jet (in 3D, in the plane through the vertical axis when the jet is
    /// horizontal, a square patch otherwise).
    pub fn row(&self, spacing_m: f64) -> Vec<Vect<D>> {
        let mut side = Vect::<D>::zeros();
        // A direction normal to the jet: the vertical for horizontal jets, else axis 0.
        side[D - 1] = 1.0;
        if self.direction[D - 1].abs() > 0.9 {
            side = Vect::<D>::zeros();
            side[0] = 1.0;
        }
        let side = (side - self.direction * side.dot(&self.direction)).normalize();
        let n = self.across;
        let offsets: Vec<f64> = (0..n)
            .map(|k| (k as f64 - 0.5 * (n as f64 - 1.0)) * spacing_m)
            .collect();
        if D == 2 {
            return offsets
                .iter()
                .map(|o| self.position_m + side * *o)
                .collect();
        }
        let other = {
            let mut c = Vect::<D>::zeros();
            // The cross product direction × side, written for D = 3.
            c[0] = self.direction[1] * side[2] - self.direction[2] * side[1];
            c[1] = self.direction[2] * side[0] - self.direction[0] * side[2];
            c[2] = self.direction[0] * side[1] - self.direction[1] * side[0];
            c
        };
        let mut out = Vec::new();
        for a in &offsets {
            for b in &offsets {
                out.push(self.position_m + side * *a + other * *b);
            }
        }
        out
    }
}

/// An outflow: fluid particles that enter its shape leave the simulation, counted per
/// material. It stands for an escape path the model does not resolve, such as the annulus
/// of a borehole through which mud rises to the surface, in a horizontal-slab model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outlet<const D: usize> {
    pub shape: Shape<D>,
    /// The body it moves with, if any (it follows the body's centre, not its rotation, so
    /// give it a shape symmetric about the body's axis).
    pub body: Option<usize>,
    /// Particles removed so far, per material index.
    pub removed: Vec<usize>,
}

impl<const D: usize> Outlet<D> {
    /// An outlet that has removed nothing yet.
    pub fn new(shape: Shape<D>, body: Option<usize>) -> Self {
        Self {
            shape,
            body,
            removed: Vec::new(),
        }
    }

    /// Records one removed particle of `material`.
    pub fn count(&mut self, material: u16) {
        let m = material as usize;
        if self.removed.len() <= m {
            self.removed.resize(m + 1, 0);
        }
        self.removed[m] += 1;
    }
}

/// Per-fluid-particle load contributions, one slot per body, summed in index order.
#[derive(Clone, Debug, Default)]
pub struct Loads<const D: usize> {
    bodies: usize,
    slots: Vec<Vect<D>>,
}

impl<const D: usize> Loads<D> {
    /// Zeroed slots for `particles` particles and `bodies` bodies.
    pub fn reset(&mut self, particles: usize, bodies: usize) {
        self.bodies = bodies;
        self.slots.clear();
        self.slots.resize(particles * bodies, Vect::<D>::zeros());
    }

    /// The slots of every particle in turn (`bodies` entries each), in parallel.
    pub fn par_per_particle(&mut self) -> rayon::slice::ChunksMut<'_, Vect<D>> {
        use rayon::prelude::*;
        self.slots.par_chunks_mut(self.bodies.max(1))
    }

    /// Sum over particles for body `b`, in index order.
    pub fn total(&self, b: usize) -> Vect<D> {
        self.slots
            .iter()
            .skip(b)
            .step_by(self.bodies.max(1))
            .fold(Vect::<D>::zeros(), |s, f| s + f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    #[test]
    fn rotation_is_exact_and_velocity_is_tangential() {
        let mut b = Body::<3>::new("rod", Vect::<3>::new(1.0, 1.0, 0.0));
        b.angular_velocity_rad_per_s = std::f64::consts::FRAC_PI_2;
        b.velocity_m_per_s = Vect::<3>::new(0.0, 0.0, -0.5);
        let x = Vect::<3>::new(2.0, 1.0, 3.0);
        let y = b.displace(&x, 1.0);
        assert!((y - Vect::<3>::new(1.0, 2.0, 2.5)).norm() < 1e-12);
        let u = b.velocity_at(&x);
        assert!((u - Vect::<3>::new(0.0, std::f64::consts::FRAC_PI_2, -0.5)).norm() < 1e-12);
    }

    #[test]
    fn nozzle_rows_are_centred_across_the_jet() {
        let n = Nozzle::<3> {
            material: 0,
            body: None,
            position_m: Vect::<3>::new(0.0, 0.0, 1.0),
            direction: Vect::<3>::new(1.0, 0.0, 0.0),
            speed_m_per_s: 10.0,
            flow_m3_per_s: 1e-3,
            across: 2,
            pending_m3: 0.0,
            impulse_n_s: 0.0,
            lost_m3: 0.0,
            active: true,
        };
        let row = n.row(0.01);
        assert_eq!(row.len(), 4);
        let centre = row.iter().fold(Vect::<3>::zeros(), |s, x| s + x) / 4.0;
        assert!((centre - n.position_m).norm() < 1e-12);
        assert!(row.iter().all(|x| x[0].abs() < 1e-12));
    }

    #[test]
    fn loads_sum_per_body() {
        let mut l = Loads::<2>::default();
        l.reset(3, 2);
        l.par_per_particle().enumerate().for_each(|(i, s)| {
            s[0] = Vect::<2>::new(i as f64, 0.0);
            s[1] = Vect::<2>::new(0.0, 1.0);
        });
        assert_eq!(l.total(0), Vect::<2>::new(3.0, 0.0));
        assert_eq!(l.total(1), Vect::<2>::new(0.0, 3.0));
    }
}
