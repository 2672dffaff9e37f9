//! Outflow: the periodic axes wrap, and fluid particles that left the domain or entered an
//! outlet are removed.

use crate::bodies::Outlet;
use crate::domain::Domain;
use crate::particles::{Kind, Particles};
use rayon::prelude::*;

/// The particles one pass removed.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Removed {
    /// All of them: out of the domain and into outlets.
    pub total: usize,
    /// Those that left the domain.
    pub out_of_domain: usize,
}

/// Wraps periodic axes and removes fluid particles that left the domain or entered an
/// outlet; each outlet counts those it took.
pub(crate) fn remove_escaped<const D: usize>(
    domain: &Domain<D>,
    outlets: &mut [Outlet<D>],
    particles: &mut Particles<D>,
) -> Removed {
    if domain.has_periodic_axis() {
        particles
            .position
            .par_iter_mut()
            .for_each(|x| domain.wrap(x));
    }
    let p = &*particles;
    let shapes = &*outlets;
    // Which outlet takes each particle (usize::MAX: it left the domain; None: it stays).
    let taken: Vec<Option<usize>> = (0..p.len())
        .into_par_iter()
        .map(|i| {
            let x = &p.position[i];
            if !domain.contains(x) {
                return Some(usize::MAX);
            }
            if p.kind[i] != Kind::Fluid {
                return None;
            }
            shapes.iter().position(|o| o.shape.contains(x, 0.0))
        })
        .collect();
    let mut keep = Vec::with_capacity(p.len());
    let mut out_of_domain = 0;
    for (i, t) in taken.iter().enumerate() {
        match t {
            None => keep.push(i as u32),
            Some(usize::MAX) => out_of_domain += 1,
            Some(o) => outlets[*o].count(p.material[i]),
        }
    }
    let total = p.len() - keep.len();
    if total > 0 {
        particles.permute(&keep);
    }
    Removed {
        total,
        out_of_domain,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Shape;
    use crate::vector::Vect;

    /// Fluid outside the domain and fluid inside an outlet go, each counted where it went;
    /// a wall particle in the outlet and fluid elsewhere stay; a periodic axis wraps.
    #[test]
    fn escaped_fluid_is_removed_and_counted() {
        let mut domain = Domain::<2>::new(Vect::<2>::new(-1.0, -1.0), Vect::<2>::new(1.0, 1.0));
        domain.periodic[0] = true;
        let ball = Shape::Ball {
            centre: Vect::<2>::new(0.5, 0.5),
            radius: 0.1,
        };
        let mut outlets = [Outlet::new(ball, None)];
        let mut p = Particles::<2>::default();
        p.push(Kind::Fluid, 1, Vect::<2>::new(0.0, 1.5)); // above the domain
        p.push(Kind::Fluid, 1, Vect::<2>::new(0.5, 0.55)); // in the outlet
        p.push(Kind::Wall, 0, Vect::<2>::new(0.45, 0.5)); // a wall in the outlet
        p.push(Kind::Fluid, 0, Vect::<2>::new(1.25, 0.0)); // across the periodic axis
        p.push(Kind::Fluid, 0, Vect::<2>::new(-0.5, -0.5));
        let removed = remove_escaped(&domain, &mut outlets, &mut p);
        assert_eq!(
            removed,
            Removed {
                total: 2,
                out_of_domain: 1
            }
        );
        assert_eq!(outlets[0].removed, vec![0, 1]);
        assert_eq!(p.id, vec![2, 3, 4]);
        assert!((p.position[1] - Vect::<2>::new(-0.75, 0.0)).norm() < 1e-12);
    }
}
