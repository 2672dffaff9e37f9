//! The `[column]` section: which materials and rod make the soilcrete column, and how to
//! measure it.

/// How a run's column is measured: in 2D the plane of the model matters.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plane {
    /// 3D: slices normal to the vertical axis.
    Solid,
    /// 2D top view (a horizontal slab): one slice round the rod axis.
    Horizontal,
    /// 2D side view through the rod axis: one slice per particle row.
    Vertical,
}

/// The `[column]` section of a case, in SI and material indices.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnSpec {
    /// The ground material.
    pub ground: usize,
    /// The grout materials (those the stages spray into the ground as cement slurry).
    pub grout: Vec<usize>,
    /// The rod, whose centre gives the column axis.
    pub body: usize,
    pub plane: Plane,
    /// The ground surface height (m); above it is discharged mud. Infinite in a slab.
    pub surface_m: f64,
    pub rod_radius_m: f64,
    /// The radius over which a particle's grout fraction is taken.
    pub mixing_distance_m: f64,
    /// The grout fraction from which a particle is soilcrete.
    pub grout_fraction: f64,
}
