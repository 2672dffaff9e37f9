//! Initial particle arrangements: shapes filled on a cubic lattice, and walls made of wall
//! particles (pressure solved) backed by dummy layers deep enough for every kernel.
//!
//! Lattice points sit at (k + ½)·l0 on every axis, so a box from 0 to L holds exactly L/l0
//! particles per axis and a wall built around it puts its effective surface (midway between
//! the last fluid and the first wall layer) on the box face.

use crate::domain::Domain;
use crate::mesh::TriangleMesh;
use crate::particles::{Kind, Particles};
use crate::vector::Vect;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A region of space.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Shape<const D: usize> {
    /// Axis-aligned box.
    Box { min: Vect<D>, max: Vect<D> },
    /// Cylinder from `base` along the unit vector `axis` (in 2D, a rectangle of width 2r).
    Cylinder {
        base: Vect<D>,
        axis: Vect<D>,
        radius: f64,
        height: f64,
    },
    /// Ball: a disc in 2D, a sphere in 3D.
    Ball { centre: Vect<D>, radius: f64 },
    /// The inside of a closed triangle mesh (3D only), e.g. from an STL file. Not saved in
    /// a checkpoint's state: only outlets are, and an outlet is never a mesh.
    #[serde(skip)]
    Mesh(Arc<TriangleMesh>),
    /// The walls of a tank whose inside is the box `inner_min..inner_max`, as thick as the
    /// kernel needs; `open_top` leaves the top face open up to the domain's top.
    Tank {
        inner_min: Vect<D>,
        inner_max: Vect<D>,
        open_top: bool,
    },
}

impl<const D: usize> Shape<D> {
    /// Whether `p` lies inside; `wall_thickness` sizes tank walls.
    pub fn contains(&self, p: &Vect<D>, wall_thickness: f64) -> bool {
        match self {
            Shape::Box { min, max } => (0..D).all(|a| p[a] >= min[a] && p[a] <= max[a]),
            Shape::Cylinder {
                base,
                axis,
                radius,
                height,
            } => {
                let d = p - base;
                let along = d.dot(axis);
                along >= 0.0 && along <= *height && (d - axis * along).norm() <= *radius
            }
            Shape::Ball { centre, radius } => (p - centre).norm() <= *radius,
            Shape::Mesh(m) => D == 3 && m.contains([p[0], p[1], p[2]]),
            Shape::Tank {
                inner_min,
                inner_max,
                open_top,
            } => {
                let top = D - 1;
                let inside_outer = (0..D).all(|a| {
                    let hi = if a == top && *open_top {
                        f64::INFINITY
                    } else {
                        inner_max[a] + wall_thickness
                    };
                    p[a] >= inner_min[a] - wall_thickness && p[a] <= hi
                });
                let inside_inner = (0..D).all(|a| {
                    let hi = if a == top && *open_top {
                        f64::INFINITY
                    } else {
                        inner_max[a]
                    };
                    p[a] > inner_min[a] && p[a] < hi
                });
                inside_outer && !inside_inner
            }
        }
    }

    /// Moves the shape by `d`.
    pub fn translate(&mut self, d: &Vect<D>) {
        match self {
            Shape::Box { min, max }
            | Shape::Tank {
                inner_min: min,
                inner_max: max,
                ..
            } => {
                *min += d;
                *max += d;
            }
            Shape::Cylinder { base: c, .. } | Shape::Ball { centre: c, .. } => *c += d,
            Shape::Mesh(m) => Arc::make_mut(m).translate([d[0], d[1], d[2]]),
        }
    }

    /// Bounding box (tank walls included); may extend to infinity for an open tank.
    pub fn bounds(&self, wall_thickness: f64) -> (Vect<D>, Vect<D>) {
        match self {
            Shape::Box { min, max } => (*min, *max),
            Shape::Cylinder {
                base,
                axis,
                radius,
                height,
            } => {
                // The end discs reach r √(1 − e_a²) along axis a (e the unit axis).
                let top = base + axis * *height;
                let mut lo = base.inf(&top);
                let mut hi = base.sup(&top);
                for a in 0..D {
                    let reach = radius * (1.0 - axis[a] * axis[a]).max(0.0).sqrt();
                    lo[a] -= reach;
                    hi[a] += reach;
                }
                (lo, hi)
            }
            Shape::Ball { centre, radius } => {
                (centre.add_scalar(-radius), centre.add_scalar(*radius))
            }
            Shape::Mesh(m) => {
                let (lo, hi) = m.bounds();
                (
                    Vect::<D>::from_fn(|a, _| lo[a.min(2)]),
                    Vect::<D>::from_fn(|a, _| hi[a.min(2)]),
                )
            }
            Shape::Tank {
                inner_min,
                inner_max,
                open_top,
            } => {
                let mut lo = *inner_min;
                let mut hi = *inner_max;
                lo.add_scalar_mut(-wall_thickness);
                hi.add_scalar_mut(wall_thickness);
                if *open_top {
                    hi[D - 1] = f64::INFINITY;
                }
                (lo, hi)
            }
        }
    }

    /// The first axis along which the shape (tank walls `wall_thickness` thick included)
    /// reaches outside `domain`, beyond a tolerance of 1e-9 of the spacing (or of 1 m); an
    /// open tank's top, which reaches up to the domain's top, is not outside.
    pub fn axis_outside(
        &self,
        domain: &Domain<D>,
        wall_thickness: f64,
        spacing: f64,
    ) -> Option<usize> {
        let (lo, hi) = self.bounds(wall_thickness);
        let tol = 1e-9 * spacing.max(1.0);
        (0..D).find(|&a| {
            let top_open = hi[a].is_infinite();
            lo[a] < domain.min[a] - tol || (!top_open && hi[a] > domain.max[a] + tol)
        })
    }

    /// Volume (area in 2D) of the region, tank walls included.
    pub fn volume(&self, wall_thickness: f64, domain: &Domain<D>) -> f64 {
        let (lo, hi) = self.bounds(wall_thickness);
        let clipped: f64 = (0..D)
            .map(|a| (hi[a].min(domain.max[a]) - lo[a].max(domain.min[a])).max(0.0))
            .product();
        match self {
            Shape::Cylinder { radius, height, .. } => {
                if D == 2 {
                    2.0 * radius * height
                } else {
                    std::f64::consts::PI * radius * radius * height
                }
            }
            Shape::Mesh(m) => m.volume(),
            Shape::Ball { radius, .. } => {
                if D == 2 {
                    std::f64::consts::PI * radius * radius
                } else {
                    4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
                }
            }
            _ => clipped,
        }
    }
}

/// What a region becomes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Fluid,
    /// Empty space carved out of the fluid regions listed before it.
    Void,
    Wall,
}

/// A shape filled with one material in one role.
#[derive(Clone, Debug, PartialEq)]
pub struct Region<const D: usize> {
    pub shape: Shape<D>,
    pub role: Role,
    pub material: u16,
    /// For a wall: the moving body its particles belong to ([`crate::NO_BODY`]: fixed).
    pub body: u16,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GeometryError {
    #[error("region {index} lies (partly) outside the domain")]
    OutsideDomain { index: usize },
    #[error("the case has no fluid particle")]
    NoFluid,
}

/// How deep (in l0) walls must reach behind their surface for kernels of radius `re_max`.
pub fn wall_depth(re_max: f64, spacing: f64) -> f64 {
    re_max / spacing + 0.5
}

/// How thick [`fill`] builds walls (m): [`wall_depth`] rounded up to whole spacings.
pub fn wall_thickness(re_max: f64, spacing: f64) -> f64 {
    wall_depth(re_max, spacing).ceil() * spacing
}

/// Fills the regions on the lattice of spacing `l0`. Later fluid (and void) regions take
/// precedence over earlier ones; walls take precedence over fluid. Wall particles within
/// √D·l0 of open space become [`Kind::Wall`], deeper ones [`Kind::Dummy`] up to
/// [`wall_depth`], the rest is dropped.
/// Fluid regions that all fall inside walls or outside the domain are an error; no fluid
/// region at all is not (the fluid may come from nozzles).
pub fn fill<const D: usize>(
    domain: &Domain<D>,
    spacing: f64,
    re_max: f64,
    regions: &[Region<D>],
) -> Result<Particles<D>, GeometryError> {
    let depth = wall_depth(re_max, spacing);
    let thickness = wall_thickness(re_max, spacing);
    if let Some(index) = regions
        .iter()
        .position(|r| r.shape.axis_outside(domain, thickness, spacing).is_some())
    {
        return Err(GeometryError::OutsideDomain { index });
    }
    let walls: Vec<&Region<D>> = regions.iter().filter(|r| r.role == Role::Wall).collect();
    let solid = |p: &Vect<D>| walls.iter().any(|r| r.shape.contains(p, thickness));
    let open = |p: &Vect<D>| domain.contains(p) && !solid(p);
    let offsets = sorted_offsets::<D>(depth);
    let mut particles = Particles::<D>::default();

    for (w, region) in walls.iter().enumerate() {
        for_each_lattice_point(domain, spacing, &region.shape.bounds(thickness), |p| {
            // Count each point for the first wall region that holds it.
            if !region.shape.contains(p, thickness)
                || walls[..w].iter().any(|r| r.shape.contains(p, thickness))
            {
                return;
            }
            let nearest_open = offsets
                .iter()
                .find(|(off, _)| open(&(p + off * spacing)))
                .map(|(_, d)| *d);
            // The wall surface lies midway between the last open and the first solid point.
            let kind = match nearest_open {
                Some(d) if d <= (D as f64).sqrt() + 1e-9 => (Kind::Wall, d),
                Some(d) => (Kind::Dummy, d),
                None => return,
            };
            particles.push_wall(kind.0, region.material, *p, (kind.1 - 0.5) * spacing);
            *particles.body.last_mut().expect("just pushed") = region.body;
        });
    }
    let fluids: Vec<&Region<D>> = regions.iter().filter(|r| r.role != Role::Wall).collect();
    let mut any_fluid = false;
    for (f, region) in fluids.iter().enumerate() {
        if region.role == Role::Void {
            continue;
        }
        for_each_lattice_point(domain, spacing, &region.shape.bounds(thickness), |p| {
            if region.shape.contains(p, thickness)
                && !solid(p)
                && !fluids[f + 1..]
                    .iter()
                    .any(|r| r.shape.contains(p, thickness))
            {
                particles.push(Kind::Fluid, region.material, *p);
                any_fluid = true;
            }
        });
    }
    if !any_fluid && fluids.iter().any(|r| r.role == Role::Fluid) {
        return Err(GeometryError::NoFluid);
    }
    Ok(particles)
}

/// Rough particle count of the regions, for a memory check before filling.
pub fn estimate_count<const D: usize>(
    domain: &Domain<D>,
    spacing: f64,
    re_max: f64,
    regions: &[Region<D>],
) -> f64 {
    let thickness = wall_thickness(re_max, spacing);
    regions
        .iter()
        .map(|r| r.shape.volume(thickness, domain))
        .sum::<f64>()
        / spacing.powi(D as i32)
}

/// Integer lattice offsets within `radius` (in l0), nearest first, with their lengths.
fn sorted_offsets<const D: usize>(radius: f64) -> Vec<(Vect<D>, f64)> {
    let k = radius.ceil() as i64;
    let mut out = Vec::new();
    let side = (2 * k + 1) as usize;
    for code in 0..side.pow(D as u32) {
        let mut c = code;
        let mut off = Vect::<D>::zeros();
        for a in 0..D {
            off[a] = (c % side) as f64 - k as f64;
            c /= side;
        }
        let d = off.norm();
        if d > 0.0 && d <= radius + 1e-9 {
            out.push((off, d));
        }
    }
    out.sort_by(|a, b| a.1.total_cmp(&b.1));
    out
}

/// Visits the lattice points (k + ½)·l0 inside `bounds` ∩ domain.
fn for_each_lattice_point<const D: usize>(
    domain: &Domain<D>,
    l0: f64,
    bounds: &(Vect<D>, Vect<D>),
    mut f: impl FnMut(&Vect<D>),
) {
    let mut lo = [0i64; D];
    let mut n = [0usize; D];
    for a in 0..D {
        let min = bounds.0[a].max(domain.min[a]);
        let max = bounds.1[a].min(domain.max[a]);
        lo[a] = (min / l0 - 0.5 - 1e-9).ceil() as i64;
        let hi = (max / l0 - 0.5 + 1e-9).floor() as i64;
        n[a] = (hi - lo[a] + 1).max(0) as usize;
    }
    let total: usize = n.iter().product();
    for code in 0..total {
        let mut c = code;
        let mut p = Vect::<D>::zeros();
        for a in 0..D {
            p[a] = (lo[a] + (c % n[a]) as i64) as f64 * l0 + 0.5 * l0;
            c /= n[a];
        }
        f(&p);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bodies::NO_BODY;

    fn v(x: f64, y: f64) -> Vect<2> {
        Vect::<2>::new(x, y)
    }

    #[test]
    fn tank_and_column_have_expected_counts() {
        let l0 = 0.025;
        // The domain ends at the tank's outer faces, so only the inner faces are wetted.
        let domain = Domain::new(v(-0.1, -0.1), v(1.1, 0.8));
        let regions = vec![
            Region {
                shape: Shape::Tank {
                    inner_min: v(0.0, 0.0),
                    inner_max: v(1.0, 0.6),
                    open_top: true,
                },
                role: Role::Wall,
                material: 1,
                body: NO_BODY,
            },
            Region {
                shape: Shape::Box {
                    min: v(0.0, 0.0),
                    max: v(0.25, 0.5),
                },
                role: Role::Fluid,
                material: 0,
                body: NO_BODY,
            },
        ];
        let p = fill(&domain, l0, 3.1 * l0, &regions).unwrap();
        assert_eq!(p.count(Kind::Fluid), 10 * 20);
        // One wall layer: floor 40 + 2 corners + two side walls up to the domain top (y < 0.8: 32 each).
        assert_eq!(p.count(Kind::Wall), 40 + 2 + 2 * 32);
        // Every fluid particle sees a full kernel support of wall or dummy below it.
        assert!(p.count(Kind::Dummy) > 2 * p.count(Kind::Wall));
    }

    #[test]
    fn region_outside_domain_is_an_error() {
        let domain = Domain::new(v(0.0, 0.0), v(1.0, 1.0));
        let regions = vec![Region {
            shape: Shape::Box {
                min: v(0.5, 0.5),
                max: v(1.5, 0.9),
            },
            role: Role::Fluid,
            material: 0,
            body: NO_BODY,
        }];
        assert_eq!(
            fill(&domain, 0.1, 0.21, &regions).unwrap_err(),
            GeometryError::OutsideDomain { index: 0 }
        );
    }
}
