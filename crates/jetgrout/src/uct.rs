//! The virtual unconfined compression test (UCT), after JIS A 1216 and ASTM D2166.
//!
//! A specimen of the soil (a cylinder in 3D, a plane-strain rectangle in 2D) stands between
//! two rigid platens, each a moving body of the engine ([`mps::bodies`]). The bottom platen is
//! fixed; the top one moves down at the constant speed ε̇·H0. The axial stress is the force
//! of the specimen on the top platen divided by the area corrected for strain, A0/(1 − ε)
//! (constant volume), with A0 the nominal area (πD²/4, or D per metre in plane strain). The
//! free-surface particles have p = 0, which puts the traction-free surface at their centres
//! (as the hydrostatic tank's pressure is ρg times the depth below its surface particles), so
//! the specimen is built with its outermost particle centres on the nominal diameter.
//! The top platen comes up to speed as a test machine's does: from rest, at a constant
//! acceleration, over the first `ramp_strain` of strain; the curve includes that start-up.
//! qu is the largest stress of the curve, at the strain where it lies; the test stops as
//! JIS A 1216 says: at 15 % strain, 2 % of strain past the peak, or when the load has fallen
//! to 2/3 of the peak.
//!
//! Why the strain rate matters (see docs/verification-uct.md): below its critical shear rate
//! the ground is a Newtonian fluid of viscosity ηp/ε, so a homogeneous compression at axial
//! rate ε̇ carries 3 (ηp/ε) ε̇ (in 3D); above it, with the Tresca invariant γ̇ = 1.5 ε̇, it
//! carries 2τy + 3ηp ε̇ ≈ qu. The two branches meet at ε̇ = γ̇c/1.5.

use crate::guideline::SoilParameters;
use crate::model::{BodySpec, Case, MaterialSpec, Region, RegionKind, RegionShape, Scheme};
use mps::geometry;
use mps::solve::Preconditioner;
use mps::terms::pressure::PressureGradient;
use mps::terms::viscosity::ViscousForm;
use mps::{Config, Domain, Kind, Rheology, ShearRateInvariant, Simulation, StepError, Vect};
use serde::Serialize;

/// The default axial strain rate, 1.45 %/min: the rate implied by the paper's Table 3 and
/// its 60 kPa result (σ·γ̇c nearly constant, 34–37 Pa/s), just above the rate γ̇c/1.5 at
/// which a guideline soil (γ̇c = 3.54e-4 1/s) leaves its rigid branch, so that it yields at
/// 2τy = qu. At the JIS 1 %/min the same soil stays rigid and carries about 0.7 qu.
pub const DEFAULT_STRAIN_RATE_PER_S: f64 = 0.0145 / 60.0;

/// Settings of a virtual UCT.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UctSettings {
    /// 2 (plane strain) or 3 (cylinder).
    pub dimension: usize,
    pub diameter_m: f64,
    pub height_m: f64,
    pub spacing_m: f64,
    /// Axial strain rate ε̇ of the top platen, from the initial height (1/s).
    pub strain_rate_per_s: f64,
    /// Largest strain increment of one time step.
    pub strain_per_step: f64,
    /// The platen accelerates uniformly from rest to its test speed while the specimen
    /// takes this much strain (0: full speed from the first step).
    pub ramp_strain: f64,
    /// The test stops at this strain if it has not stopped before (JIS: 15 %).
    pub max_strain: f64,
    pub density_kg_per_m3: f64,
    pub invariant: ShearRateInvariant,
    /// The viscous operator (docs/verification-uct.md: the Laplacian form carries only half
    /// the viscous stress of a pure strain).
    pub viscous_form: ViscousForm,
    /// The preconditioner of the implicit viscosity solve (docs/performance.md: the
    /// multigrid takes fewer iterations, Jacobi less time).
    pub viscosity_preconditioner: Preconditioner,
}

impl Default for UctSettings {
    /// 50 × 100 mm specimen (JIS A 1216) in 3D at 5 mm spacing, 1.45 %/min, 0.05 % strain a
    /// step, ground of 1600 kg/m³ (Table 2), Tresca shear rate.
    fn default() -> Self {
        Self {
            dimension: 3,
            diameter_m: 0.05,
            height_m: 0.1,
            spacing_m: 0.005,
            strain_rate_per_s: DEFAULT_STRAIN_RATE_PER_S,
            strain_per_step: 5e-4,
            ramp_strain: DEFAULT_RAMP_STRAIN,
            max_strain: 0.15,
            density_kg_per_m3: 1600.0,
            invariant: ShearRateInvariant::Tresca,
            viscous_form: ViscousForm::Stress,
            viscosity_preconditioner: Preconditioner::Jacobi,
        }
    }
}

/// Why the test stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// 2 % of strain past the peak.
    PastPeak,
    /// The load fell to 2/3 of the peak.
    LoadDrop,
    /// The largest strain was reached without either.
    MaxStrain,
}

/// One point of the stress–strain curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CurvePoint {
    pub strain: f64,
    pub stress_pa: f64,
    /// Force of the specimen on the bottom platen over the same area: the top stress plus
    /// the specimen's weight, a check of the force measurement.
    pub bottom_stress_pa: f64,
}

impl CurvePoint {
    /// The point as the plots and reports draw it: (strain in %, stress in kPa).
    pub fn percent_kpa(&self) -> (f64, f64) {
        (100.0 * self.strain, self.stress_pa / 1e3)
    }
}

/// The outcome of a virtual UCT.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct UctResult {
    pub curve: Vec<CurvePoint>,
    /// qu: the largest stress of the curve (Pa).
    pub peak_stress_pa: f64,
    pub strain_at_peak: f64,
    pub stop: StopReason,
    pub particles: usize,
    pub specimen_particles: usize,
    pub steps: u64,
    /// Largest and mean viscosity-solver iterations over the steps.
    pub max_viscosity_iterations: usize,
    pub mean_viscosity_iterations: f64,
    pub mean_pressure_iterations: f64,
    pub max_pressure_iterations: usize,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum UctError {
    #[error("{0}")]
    Setup(String),
    #[error("the compression test blew up at {strain_percent:.3} % strain: {source}")]
    BlewUp {
        strain_percent: f64,
        #[source]
        source: StepError,
    },
}

impl UctSettings {
    /// The specimen's nominal cross-section: πD²/4 for the cylinder, D (m² per metre of
    /// depth) in plane strain.
    pub fn nominal_area_m2(&self) -> f64 {
        if self.dimension == 2 {
            self.diameter_m
        } else {
            0.25 * std::f64::consts::PI * self.diameter_m.powi(2)
        }
    }

    /// Checks the settings; names the first bad one.
    pub fn check(&self) -> Result<(), UctError> {
        let bad = |what: &str, v: f64| {
            Err(UctError::Setup(format!(
                "{what} must be a positive number, got {v}"
            )))
        };
        for (what, v) in [
            ("diameter", self.diameter_m),
            ("height", self.height_m),
            ("spacing", self.spacing_m),
            ("strain rate", self.strain_rate_per_s),
            ("strain per step", self.strain_per_step),
            ("largest strain", self.max_strain),
            ("density", self.density_kg_per_m3),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(what, v);
            }
        }
        if !(self.ramp_strain.is_finite() && (0.0..self.max_strain).contains(&self.ramp_strain)) {
            return Err(UctError::Setup(format!(
                "ramp strain {} must be at least 0 and below the largest strain {}",
                self.ramp_strain, self.max_strain
            )));
        }
        if self.dimension != 2 && self.dimension != 3 {
            return Err(UctError::Setup(format!(
                "dimension must be 2 or 3, got {}",
                self.dimension
            )));
        }
        let across = self.diameter_m / self.spacing_m;
        if across < 4.0 || self.height_m / self.spacing_m < 8.0 {
            return Err(UctError::Setup(format!(
                "a specimen of {} × {} mm at spacing {} mm is too small: it needs at least 4 particles across and 8 up (it has {:.1} and {:.1})",
                self.diameter_m * 1e3,
                self.height_m * 1e3,
                self.spacing_m * 1e3,
                across,
                self.height_m / self.spacing_m
            )));
        }
        if across > 200.0 || self.height_m / self.spacing_m > 400.0 {
            return Err(UctError::Setup(format!(
                "spacing {} mm gives {:.0} particles across the specimen; use at most 200",
                self.spacing_m * 1e3,
                across
            )));
        }
        if !(0.01..0.9).contains(&self.max_strain) {
            return Err(UctError::Setup(format!(
                "largest strain {} must lie between 0.01 and 0.9",
                self.max_strain
            )));
        }
        Ok(())
    }
}

/// The default start-up of the platen: up to speed after 0.1 % of strain.
pub const DEFAULT_RAMP_STRAIN: f64 = 0.001;

/// The body index of each platen.
const BOTTOM: usize = 0;
const TOP: usize = 1;

/// The test as a case: the specimen between its platens, each a body, on the creeping-flow
/// scheme, built through the same set-up as every case run ([`crate::run::build_with`]).
fn case_of<const D: usize>(soil: &Rheology, s: &UctSettings) -> Case {
    let l0 = s.spacing_m;
    let r = 0.5 * s.diameter_m;
    let h = s.height_m;
    // The engine's defaults for what a case sets and the test does not (gravity, Courant
    // number, the smallest step); the platens are as thick as the scheme's kernel reaches.
    let defaults = Config::<D>::new(Domain::new(Vect::zeros(), Vect::zeros()), l0);
    let numerics = Scheme::CreepingFlow.numerics();
    let thickness = geometry::wall_thickness(numerics.kernel(D, l0).re_max(), l0);
    // The platens reach a radius beyond the specimen for the barrelling of large strains.
    let reach = 1.6 * r + 2.0 * l0;
    // The lattice points lie at (k + 1/2) l0; an axis through one of them puts particle
    // centres on the nominal surface when the radius is a multiple of l0.
    let mut base = vec![0.5 * l0; D];
    base[D - 1] = 0.0;
    let around = |z0: f64, z1: f64| {
        let mut min: Vec<f64> = base.iter().map(|b| b - reach).collect();
        let mut max: Vec<f64> = base.iter().map(|b| b + reach).collect();
        (min[D - 1], max[D - 1]) = (z0, z1);
        (min, max)
    };
    let platen = |z0: f64, body: usize| {
        let (min, max) = around(z0, z0 + thickness);
        Region {
            kind: RegionKind::Wall,
            shape: RegionShape::Box { min, max },
            material: 1,
            body: Some(body),
        }
    };
    let mut axis = vec![0.0; D];
    axis[D - 1] = 1.0;
    let specimen = Region {
        kind: RegionKind::Fluid,
        shape: RegionShape::Cylinder {
            base: base.clone(),
            axis,
            radius_m: r + 0.5 * l0,
            height_m: h,
        },
        material: 0,
        body: None,
    };
    let (domain_min, domain_max) = around(-thickness, h + thickness);
    let material = |name: &str, rheology: Rheology| MaterialSpec {
        name: name.into(),
        density_kg_per_m3: s.density_kg_per_m3,
        rheology,
        surface_tension_n_per_m: 0.0,
    };
    let body = |name: &str, z: f64| {
        let mut centre_m = vec![0.0; D];
        centre_m[D - 1] = z;
        BodySpec {
            name: name.into(),
            centre_m,
            velocity_m_per_s: vec![0.0; D],
            angular_velocity_rad_per_s: 0.0,
        }
    };
    let dt = s.strain_per_step / s.strain_rate_per_s;
    Case {
        name: "uct".into(),
        description: "virtual unconfined compression test".into(),
        dimension: D,
        spacing_m: l0,
        end_time_s: s.max_strain / s.strain_rate_per_s,
        gravity_m_per_s2: defaults.gravity_m_per_s2.iter().copied().collect(),
        domain_min,
        domain_max,
        periodic: vec![false; D],
        time: mps::TimeStepping {
            max_step_s: dt,
            ..defaults.time
        },
        scheme: Scheme::CreepingFlow,
        numerics_overrides: Vec::new(),
        numerics,
        vtk_every_s: None,
        csv_every_s: None,
        materials: vec![
            material("soil", *soil),
            material(
                "platen",
                Rheology::Newtonian {
                    viscosity_pa_s: 0.0,
                },
            ),
        ],
        regions: vec![platen(-thickness, BOTTOM), platen(h, TOP), specimen],
        nozzles: Vec::new(),
        bodies: vec![body("bottom platen", 0.0), body("top platen", h)],
        stages: Vec::new(),
        column: None,
        reduction: None,
        warnings: Vec::new(),
    }
}

/// Builds the specimen between its platens, with the test's own viscous solve.
fn build<const D: usize>(
    soil: &Rheology,
    s: &UctSettings,
) -> Result<(Simulation<D>, f64), UctError> {
    let sim = crate::run::build_with::<D>(&case_of::<D>(soil, s), |config| {
        config.shear_rate_invariant = s.invariant;
        // With the Laplacian viscous term (an option of the test) the surface pressure is
        // the viscous normal stress, which the minimum-pressure gradient carries
        // (docs/verification-uct.md).
        if s.viscous_form == ViscousForm::Laplacian {
            config.viscous_form = ViscousForm::Laplacian;
            config.pressure.gradient = PressureGradient::MinimumPressure;
        }
        // Slow creep: the last solve's velocities are the better start (docs/performance.md).
        config.viscous_warm_start = true;
        config.viscosity = mps::simulation::ViscosityScheme::Implicit(mps::solve::SolverSettings {
            relative_tolerance: 1e-8,
            max_iterations: 20_000,
            preconditioner: s.viscosity_preconditioner,
        });
    })
    .map_err(|e| UctError::Setup(e.to_string()))?;
    Ok((sim, s.nominal_area_m2()))
}

/// Runs the test on `soil`; `progress(strain, stress_pa)` is called after every step.
pub fn run(
    soil: &Rheology,
    settings: &UctSettings,
    progress: impl FnMut(f64, f64),
) -> Result<UctResult, UctError> {
    settings.check()?;
    match settings.dimension {
        2 => run_in::<2>(soil, settings, progress),
        _ => run_in::<3>(soil, settings, progress),
    }
}

fn run_in<const D: usize>(
    soil: &Rheology,
    s: &UctSettings,
    mut progress: impl FnMut(f64, f64),
) -> Result<UctResult, UctError> {
    let (mut sim, area0) = build::<D>(soil, s)?;
    let speed = s.strain_rate_per_s * s.height_m;
    // Constant acceleration over the ramp: ε_r = v t_r / (2 H).
    let ramp_s = 2.0 * s.ramp_strain / s.strain_rate_per_s;
    let speed_at = |t: f64| {
        if t < ramp_s {
            speed * t / ramp_s
        } else {
            speed
        }
    };
    let mut curve = vec![CurvePoint {
        strain: 0.0,
        stress_pa: 0.0,
        bottom_stress_pa: 0.0,
    }];
    let (mut peak, mut at_peak) = (f64::NEG_INFINITY, 0.0);
    let (mut visc_sum, mut visc_max, mut ppe_sum, mut ppe_max) = (0usize, 0usize, 0usize, 0usize);
    let dt = s.strain_per_step / s.strain_rate_per_s;
    let stop = loop {
        let strain_now = (s.height_m - sim.bodies[TOP].centre_m[D - 1]) / s.height_m;
        // The mean speed over the step, so that the platen's travel follows the ramp exactly.
        sim.bodies[TOP].velocity_m_per_s[D - 1] = -speed_at(sim.time_s() + 0.5 * dt);
        let report = sim.step(dt).map_err(|source| UctError::BlewUp {
            strain_percent: 100.0 * strain_now,
            source,
        })?;
        let v = report.viscosity.map_or(0, |v| v.iterations);
        visc_sum += v;
        visc_max = visc_max.max(v);
        ppe_sum += report.pressure.iterations;
        ppe_max = ppe_max.max(report.pressure.iterations);
        let strain = (s.height_m - sim.bodies[TOP].centre_m[D - 1]) / s.height_m;
        let area = area0 / (1.0 - strain);
        let axial = |b: usize| sim.bodies[b].force_n()[D - 1];
        let stress = axial(TOP) / area;
        let bottom = -axial(BOTTOM) / area;
        curve.push(CurvePoint {
            strain,
            stress_pa: stress,
            bottom_stress_pa: bottom,
        });
        progress(strain, stress);
        if stress > peak {
            peak = stress;
            at_peak = strain;
        }
        if strain >= at_peak + 0.02 {
            break StopReason::PastPeak;
        }
        if stress < 2.0 / 3.0 * peak {
            break StopReason::LoadDrop;
        }
        if strain >= s.max_strain - 1e-12 {
            break StopReason::MaxStrain;
        }
    };
    let steps = sim.steps();
    Ok(UctResult {
        curve,
        peak_stress_pa: peak,
        strain_at_peak: at_peak,
        stop,
        particles: sim.particles.len(),
        specimen_particles: sim.particles.count(Kind::Fluid),
        steps,
        max_viscosity_iterations: visc_max,
        mean_viscosity_iterations: visc_sum as f64 / steps as f64,
        mean_pressure_iterations: ppe_sum as f64 / steps as f64,
        max_pressure_iterations: ppe_max,
    })
}

/// The homogeneous-compression stress of `law` at axial rate `rate` (Pa): 3η ε̇ in 3D and
/// 4η ε̇ in plane strain, with η at the shear rate `invariant` gives (Tresca: 1.5 ε̇ in 3D,
/// 2 ε̇ in 2D); the analytical reference of the virtual test without platen friction.
pub fn homogeneous_stress_pa(
    law: &Rheology,
    rate: f64,
    dimension: usize,
    invariant: ShearRateInvariant,
) -> f64 {
    let (factor, gamma) = match (dimension, invariant) {
        // Plane strain: both invariants give 2 ε̇.
        (2, _) => (4.0, 2.0 * rate),
        (_, ShearRateInvariant::Tresca) => (3.0, 1.5 * rate),
        (_, ShearRateInvariant::VonMises) => (3.0, 3f64.sqrt() * rate),
    };
    factor * law.apparent_viscosity_pa_s(gamma) * rate
}

/// The guideline soil of strength `qu_pa` as a law.
pub fn guideline_soil(qu_pa: f64) -> Result<Rheology, mps::RheologyError> {
    SoilParameters::from_qu(
        qu_pa,
        crate::guideline::YIELD_PARAMETER,
        crate::guideline::CRITICAL_SHEAR_RATE_PER_S,
    )
    .map(|p| p.rheology())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn homogeneous_stress_meets_qu_at_the_transition() {
        let law = guideline_soil(60e3).unwrap();
        let gc = law.critical_shear_rate_per_s().unwrap();
        let s = homogeneous_stress_pa(&law, gc / 1.5, 3, ShearRateInvariant::Tresca);
        // 2 (τy + ηp γ̇c) = qu (1 + 2 Cy).
        assert!((s / 60e3 - 1.0002).abs() < 1e-3, "{s}");
        let slow = homogeneous_stress_pa(&law, 0.01 / 60.0, 3, ShearRateInvariant::Tresca);
        assert!((slow / 60e3 - 0.706).abs() < 0.01, "{slow}");
    }

    #[test]
    fn tiny_specimen_is_refused() {
        let s = UctSettings {
            spacing_m: 0.02,
            ..Default::default()
        };
        let e = s.check().unwrap_err().to_string();
        assert!(e.contains("too small"), "{e}");
    }
}
