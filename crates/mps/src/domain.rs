//! The simulation box: particles outside it are removed (and counted); periodic axes wrap.

use crate::vector::Vect;

/// An axis-aligned box, optionally periodic along some axes.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain<const D: usize> {
    pub min: Vect<D>,
    pub max: Vect<D>,
    pub periodic: [bool; D],
}

impl<const D: usize> Domain<D> {
    pub fn new(min: Vect<D>, max: Vect<D>) -> Self {
        Self {
            min,
            max,
            periodic: [false; D],
        }
    }

    pub fn extent(&self) -> Vect<D> {
        self.max - self.min
    }

    /// Whether `p` lies inside the box (periodic axes always count as inside).
    pub fn contains(&self, p: &Vect<D>) -> bool {
        (0..D).all(|a| self.periodic[a] || (p[a] >= self.min[a] && p[a] <= self.max[a]))
    }

    /// `xj - xi`, taking the nearest periodic image along periodic axes.
    #[inline(always)]
    pub fn delta(&self, xi: &Vect<D>, xj: &Vect<D>) -> Vect<D> {
        let mut d = xj - xi;
        for a in 0..D {
            if self.periodic[a] {
                let l = self.max[a] - self.min[a];
                if d[a] > 0.5 * l {
                    d[a] -= l;
                } else if d[a] < -0.5 * l {
                    d[a] += l;
                }
            }
        }
        d
    }

    /// Moves a position back into the box along periodic axes.
    pub fn wrap(&self, p: &mut Vect<D>) {
        for a in 0..D {
            if self.periodic[a] {
                let l = self.max[a] - self.min[a];
                p[a] = self.min[a] + (p[a] - self.min[a]).rem_euclid(l);
            }
        }
    }

    pub fn has_periodic_axis(&self) -> bool {
        self.periodic.iter().any(|&p| p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periodic_delta_takes_nearest_image() {
        let mut d = Domain::<2>::new(Vect::<2>::new(0.0, 0.0), Vect::<2>::new(1.0, 1.0));
        d.periodic[0] = true;
        let r = d.delta(&Vect::<2>::new(0.05, 0.5), &Vect::<2>::new(0.95, 0.5));
        assert!((r[0] + 0.1).abs() < 1e-12);
        let mut p = Vect::<2>::new(1.02, 0.5);
        d.wrap(&mut p);
        assert!((p[0] - 0.02).abs() < 1e-12);
        assert!(!d.contains(&Vect::<2>::new(0.5, 1.2)));
        assert!(d.contains(&Vect::<2>::new(3.0, 0.5)));
    }
}
