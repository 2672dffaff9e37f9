//! Regions: where a case puts fluid, walls, voids and outlets.

use mps::mesh::TriangleMesh;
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
