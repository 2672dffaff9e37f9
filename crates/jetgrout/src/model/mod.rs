//! The case model: plain, checked data of a case in SI units and indices, with no parsing,
//! so that the reader (`case_file`), the run and the analyses all build on it.

mod column;
mod process;
mod region;

pub use column::{ColumnSpec, Plane};
pub use mps::{Numerics, Scheme};
pub use process::{BodySpec, NozzleSpec, RodJet, SpraySpec, StageSpec, rod_jets};
pub use region::{Region, RegionKind, RegionShape};

use mps::Rheology;

#[derive(Clone, Debug, PartialEq)]
pub struct MaterialSpec {
    pub name: String,
    pub density_kg_per_m3: f64,
    pub rheology: Rheology,
    pub surface_tension_n_per_m: f64,
}

/// A checked case, all quantities in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    pub name: String,
    pub description: String,
    pub dimension: usize,
    pub spacing_m: f64,
    pub end_time_s: f64,
    pub gravity_m_per_s2: Vec<f64>,
    pub domain_min: Vec<f64>,
    pub domain_max: Vec<f64>,
    pub periodic: Vec<bool>,
    /// The time-step limits (`[time]`), with the start-up ramp.
    pub time: mps::TimeStepping,
    /// The named scheme the numerics start from, and the `[numerics]` keys that override it,
    /// in alphabetical order.
    pub scheme: Scheme,
    pub numerics_overrides: Vec<String>,
    pub numerics: Numerics,
    /// Interval between VTK frames (s).
    pub vtk_every_s: Option<f64>,
    /// Interval between CSV frames (s).
    pub csv_every_s: Option<f64>,
    pub materials: Vec<MaterialSpec>,
    pub regions: Vec<Region>,
    pub nozzles: Vec<NozzleSpec>,
    pub bodies: Vec<BodySpec>,
    /// The process schedule, in order; empty: bodies keep their own motion, nozzles their
    /// own `start`/`end`.
    pub stages: Vec<StageSpec>,
    /// How to find and measure the soilcrete column (`[column]`), if the case makes one.
    pub column: Option<ColumnSpec>,
    /// The reduced model (`[reduction]`), already applied to the nozzles, stages, bodies and
    /// times above; `None` for a faithful case.
    pub reduction: Option<Reduction>,
    /// Legal but doubtful settings, for the user to read (the CLI prints them).
    pub warnings: Vec<String>,
}

/// The two factors (both ≥ 1; 1 is the faithful model).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Reduction {
    pub jet_factor: f64,
    pub time_factor: f64,
}
