//! Regions: where a case puts fluid, walls, voids and outlets.

use mps::geometry::Shape;
use mps::mesh::TriangleMesh;
use mps::{Domain, Vect};
use std::sync::Arc;

/// The geometry of a region, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub enum RegionShape {
    Box {
        min: Vec<f64>,
        max: Vec<f64>,
    },
    Cylinder {
        base: Vec<f64>,
        axis: Vec<f64>,
        radius_m: f64,
        height_m: f64,
    },
    Tank {
        inner_min: Vec<f64>,
        inner_max: Vec<f64>,
        open_top: bool,
    },
    /// A disc in 2D, a sphere in 3D.
    Ball {
        centre: Vec<f64>,
        radius_m: f64,
    },
    /// A closed triangle mesh read from an STL file (3D), in metres.
    Mesh(Arc<TriangleMesh>),
}

impl RegionShape {
    /// The engine's shape (`D` must be the case's dimension).
    pub fn to_engine<const D: usize>(&self) -> Shape<D> {
        let vect = |v: &[f64]| Vect::<D>::from_iterator(v.iter().copied());
        match self {
            RegionShape::Box { min, max } => Shape::Box {
                min: vect(min),
                max: vect(max),
            },
            RegionShape::Cylinder {
                base,
                axis,
                radius_m,
                height_m,
            } => Shape::Cylinder {
                base: vect(base),
                axis: vect(axis),
                radius: *radius_m,
                height: *height_m,
            },
            RegionShape::Tank {
                inner_min,
                inner_max,
                open_top,
            } => Shape::Tank {
                inner_min: vect(inner_min),
                inner_max: vect(inner_max),
                open_top: *open_top,
            },
            RegionShape::Ball { centre, radius_m } => Shape::Ball {
                centre: vect(centre),
                radius: *radius_m,
            },
            RegionShape::Mesh(m) => Shape::Mesh(m.clone()),
        }
    }

    /// Where the shape reaches outside the box `min..max` of a `dimension`-D domain, by the
    /// engine's own test ([`Shape::axis_outside`]): the axis, and the shape's extent along
    /// it (tank walls `wall_thickness` thick included).
    pub fn outside(
        &self,
        dimension: usize,
        (min, max): (&[f64], &[f64]),
        wall_thickness: f64,
        spacing: f64,
    ) -> Option<(usize, f64, f64)> {
        fn of<const D: usize>(
            s: &RegionShape,
            (min, max): (&[f64], &[f64]),
            t: f64,
            spacing: f64,
        ) -> Option<(usize, f64, f64)> {
            let vect = |v: &[f64]| Vect::<D>::from_iterator(v.iter().copied());
            let shape = s.to_engine::<D>();
            let a = shape.axis_outside(&Domain::new(vect(min), vect(max)), t, spacing)?;
            let (lo, hi) = shape.bounds(t);
            Some((a, lo[a], hi[a]))
        }
        match dimension {
            2 => of::<2>(self, (min, max), wall_thickness, spacing),
            _ => of::<3>(self, (min, max), wall_thickness, spacing),
        }
    }

    /// One line for messages.
    pub fn describe(&self) -> String {
        match self {
            RegionShape::Box { min, max } => format!("box {min:?}..{max:?}"),
            RegionShape::Cylinder {
                base,
                radius_m,
                height_m,
                ..
            } => format!("cylinder at {base:?}, r {radius_m}, h {height_m}"),
            RegionShape::Tank {
                inner_min,
                inner_max,
                ..
            } => format!("tank {inner_min:?}..{inner_max:?}"),
            RegionShape::Ball { centre, radius_m } => format!("ball at {centre:?}, r {radius_m}"),
            RegionShape::Mesh(m) => format!("STL mesh spanning {:?}", m.bounds()),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RegionKind {
    Fluid,
    Wall,
    /// Empty space cut out of the fluid regions before it (a borehole).
    Void,
    /// Fluid that enters it leaves the model, counted per material (mud escaping up a
    /// borehole that a horizontal slab does not resolve).
    Outlet,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Region {
    pub kind: RegionKind,
    pub shape: RegionShape,
    /// Index into [`Case::materials`](super::Case::materials) (0 for voids and outlets, which
    /// have none).
    pub material: usize,
    /// Index into [`Case::bodies`](super::Case::bodies) for a wall that moves.
    pub body: Option<usize>,
}
