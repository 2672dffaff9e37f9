//! The case model: plain, checked data of a case in SI units and indices, with no parsing,
//! so that the reader (`case_file`), the run and the analyses all build on it.

mod column;
mod process;
mod region;
mod scheme;

pub use column::{ColumnSpec, Plane};
pub use process::{BodySpec, NozzleSpec, RodJet, SpraySpec, StageSpec, rod_jets};
pub use region::{Region, RegionKind, RegionShape};
pub use scheme::Scheme;

use mps::Rheology;

#[derive(Clone, Debug, PartialEq)]
pub struct MaterialSpec {
    pub name: String,
    pub density_kg_per_m3: f64,
    pub rheology: Rheology,
    pub surface_tension_n_per_m: f64,
}

/// Numerical settings, in SI; defaults in [`Numerics::default`].
#[derive(Clone, Debug, PartialEq)]
pub struct Numerics {
    pub re_number_density: f64,
    pub re_laplacian: f64,
    /// `true`: the PPE source is the number-density error alone, relaxed by
    /// `density_relaxation` (Koshizuka & Oka; MPS-Basic); `false`: the mixed source with
    /// `source_blend` (Tanaka & Masunaga).
    pub number_density_source: bool,
    pub source_blend: f64,
    pub density_relaxation: f64,
    pub max_density_error: f64,
    pub compressibility_per_pa: f64,
    pub ppe_tolerance: f64,
    pub ppe_max_iterations: usize,
    /// `true`: the PPE's conjugate gradient is preconditioned by one multigrid V-cycle;
    /// `false`: by Jacobi.
    pub ppe_multigrid: bool,
    /// The same for the implicit viscosity solve.
    pub viscosity_multigrid: bool,
    pub clamp_negative_pressure: bool,
    /// `true`: the corrected gradient; `false`: Koshizuka's minimum-pressure gradient.
    pub corrected_gradient: bool,
    /// `true`: wall pressures extrapolated from the fluid; `false`: solved.
    pub extrapolated_wall_pressure: bool,
    /// `true`: the rotational incremental scheme with a traction-free surface; `false`: the
    /// classic projection.
    pub incremental_pressure: bool,
    /// `true`: the stress form ∇·(2ηD) of the viscous term (and, in the incremental scheme,
    /// p = 0 at free surfaces); `false`: the MPS Laplacian η∇²u.
    pub stress_viscosity: bool,
    /// Smagorinsky constant of the sub-particle-scale turbulence model (0: off).
    pub smagorinsky: f64,
    /// Shifting coefficient A (0: off).
    pub shifting: f64,
    /// Pair repulsion λ ([`mps::terms::repulsion`]; 0: off).
    pub pair_repulsion: f64,
    pub collision: bool,
    pub collision_distance: f64,
    pub restitution: f64,
    pub surface_number_density_ratio: f64,
    pub surface_neighbour_ratio: f64,
    pub neighbour_skin: f64,
    pub reorder_every: u64,
    pub max_velocity_m_per_s: f64,
}

impl Default for Numerics {
    fn default() -> Self {
        Self {
            re_number_density: 2.1,
            re_laplacian: 3.1,
            number_density_source: false,
            source_blend: 0.05,
            density_relaxation: 0.2,
            max_density_error: 0.2,
            compressibility_per_pa: 0.45e-9,
            ppe_tolerance: 1e-6,
            ppe_max_iterations: 2000,
            ppe_multigrid: false,
            viscosity_multigrid: false,
            clamp_negative_pressure: true,
            corrected_gradient: false,
            extrapolated_wall_pressure: false,
            incremental_pressure: false,
            stress_viscosity: false,
            smagorinsky: 0.0,
            shifting: 0.0,
            pair_repulsion: 0.0,
            collision: true,
            collision_distance: 0.5,
            restitution: 0.2,
            surface_number_density_ratio: 0.97,
            surface_neighbour_ratio: 0.85,
            neighbour_skin: 0.3,
            reorder_every: 25,
            max_velocity_m_per_s: 500.0,
        }
    }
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
    pub max_time_step_s: f64,
    pub min_time_step_s: f64,
    /// The start-up ramp: the first step, each later one at most 5 % longer
    /// ([`mps::Config::first_time_step_s`]); `None` starts at the full step.
    pub first_time_step_s: Option<f64>,
    pub courant: f64,
    /// The named scheme the numerics start from, and the `[numerics]` keys that override it.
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
