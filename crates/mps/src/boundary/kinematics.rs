//! Body kinematics: the prescribed rigid motion of the bodies, given to their particles, and
//! carried to the nozzles and outlets mounted on them (see [`crate::bodies`]).

use crate::bodies::{Body, NO_BODY, Nozzle, Outlet};
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use rayon::prelude::*;

/// Gives every body particle its body's rigid velocity.
pub(crate) fn set_body_velocities<const D: usize>(bodies: &[Body<D>], p: &mut Particles<D>) {
    if bodies.is_empty() {
        return;
    }
    p.velocity
        .par_iter_mut()
        .zip(p.position.par_iter().zip(p.body.par_iter()))
        .for_each(|(u, (x, b))| {
            if *b != NO_BODY {
                *u = bodies[*b as usize].velocity_at(x);
            }
        });
}

/// Moves everything over `dt`: fluid particles by their velocity, body particles and the
/// nozzles on a body rigidly with it, then the outlets on a body with its centre, then the
/// centres (the rotation axes).
pub(crate) fn advance<const D: usize>(
    bodies: &mut [Body<D>],
    nozzles: &mut [Nozzle<D>],
    outlets: &mut [Outlet<D>],
    p: &mut Particles<D>,
    dt: f64,
) {
    let centres: Vec<Vect<D>> = bodies
        .iter()
        .map(|b| b.centre_m + b.velocity_m_per_s * dt)
        .collect();
    for n in nozzles.iter_mut() {
        if let Some(b) = n.body {
            let tip = bodies[b].displace(&(n.position_m + n.direction), dt);
            n.position_m = bodies[b].displace(&n.position_m, dt);
            n.direction = (tip - n.position_m).normalize();
        }
    }
    let rigid = &*bodies;
    p.velocity
        .par_iter()
        .zip(p.position.par_iter_mut())
        .zip(p.kind.par_iter().zip(p.body.par_iter()))
        .for_each(|((u, x), (k, b))| {
            if *k == Kind::Fluid {
                *x += *u * dt;
            } else if *b != NO_BODY {
                *x = rigid[*b as usize].displace(x, dt);
            }
        });
    // The rotation axes, and the outlets, move with their bodies.
    for o in outlets.iter_mut() {
        if let Some(b) = o.body {
            o.shape.translate(&(centres[b] - bodies[b].centre_m));
        }
    }
    for (b, c) in bodies.iter_mut().zip(centres) {
        b.centre_m = c;
    }
}
