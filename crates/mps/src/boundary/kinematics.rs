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

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// A body turning at ω and moving at V gives its particles V + ω × r; a quarter turn
    /// carries its particle, its nozzle's position and direction, and its outlet with it,
    /// while a fluid particle moves by u dt.
    #[test]
    fn a_turning_body_carries_its_particles_nozzles_and_outlets() {
        let mut rod = Body::new("rod", Vect::<2>::zeros());
        rod.angular_velocity_rad_per_s = FRAC_PI_2;
        rod.velocity_m_per_s = Vect::<2>::new(0.0, 0.5);
        let mut bodies = [rod];
        let mut p = Particles::<2>::default();
        p.push(Kind::Wall, 0, Vect::<2>::new(0.1, 0.0));
        p.body[0] = 0;
        p.push(Kind::Fluid, 0, Vect::<2>::new(1.0, 1.0));
        p.velocity[1] = Vect::<2>::new(0.2, 0.0);
        set_body_velocities(&bodies, &mut p);
        assert!((p.velocity[0] - Vect::<2>::new(0.0, 0.5 + 0.1 * FRAC_PI_2)).norm() < 1e-15);
        assert_eq!(p.velocity[1], Vect::<2>::new(0.2, 0.0));
        let mut nozzles = [Nozzle {
            material: 0,
            body: Some(0),
            position_m: Vect::<2>::new(0.1, 0.0),
            direction: Vect::<2>::new(1.0, 0.0),
            speed_m_per_s: 1.0,
            flow_m3_per_s: 0.0,
            across: 1,
            pending_m3: 0.0,
            impulse_n_s: 0.0,
            lost_m3: 0.0,
            active: true,
        }];
        let ball = crate::geometry::Shape::Ball {
            centre: Vect::<2>::zeros(),
            radius: 0.05,
        };
        let mut outlets = [Outlet::new(ball, Some(0))];
        advance(&mut bodies, &mut nozzles, &mut outlets, &mut p, 1.0);
        let expected = Vect::<2>::new(0.0, 0.1 + 0.5);
        assert!(
            (p.position[0] - expected).norm() < 1e-12,
            "{:?}",
            p.position[0]
        );
        assert!((nozzles[0].position_m - expected).norm() < 1e-12);
        assert!((nozzles[0].direction - Vect::<2>::new(0.0, 1.0)).norm() < 1e-12);
        assert!((bodies[0].centre_m - Vect::<2>::new(0.0, 0.5)).norm() < 1e-15);
        assert!(outlets[0].shape.contains(&Vect::<2>::new(0.0, 0.5), 0.0));
        assert!((p.position[1] - Vect::<2>::new(1.2, 1.0)).norm() < 1e-15);
    }
}
