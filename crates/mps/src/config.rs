//! The settings of a run: the numerical and physical choices a [`Simulation`] is built from,
//! made from a [`Numerics`] ([`Config::from_numerics`]), whose defaults are the engine's.
//!
//! [`Simulation`]: crate::Simulation

use crate::domain::Domain;
use crate::kernel::Kernel;
use crate::rheology::ShearRateInvariant;
use crate::settings::{Numerics, PressureScheme, SourceTerm, TimeStepping};
use crate::solve::SolverSettings;
use crate::terms::Correction;
use crate::terms::collision::Collision;
use crate::terms::free_surface::FreeSurface;
use crate::terms::pressure::{PpeSource, PressureSettings};
use crate::terms::repulsion::PairRepulsion;
use crate::terms::shifting::Shifting;
use crate::terms::viscosity::ViscousForm;
use crate::vector::Vect;

/// Numerical and physical settings of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Config<const D: usize> {
    pub domain: Domain<D>,
    pub kernel: Kernel,
    pub gravity_m_per_s2: Vect<D>,
    /// The time-step limits.
    pub time: TimeStepping,
    pub pressure: PressureSettings,
    /// `None` switches the collision treatment off.
    pub collision: Option<Collision>,
    /// Repulsion of fluid pairs closer than l0 after the pressure correction; `None`: off.
    pub pair_repulsion: Option<PairRepulsion>,
    /// Particle shifting after each step; `None` switches it off.
    pub shifting: Option<Shifting>,
    pub free_surface: FreeSurface,
    /// Verlet skin of the neighbour list, in units of l0.
    pub neighbour_skin_ratio: f64,
    /// Reorder particles by cell every this many steps (0: never).
    pub reorder_every: u64,
    /// A fluid particle faster than this stops the run (blow-up guard).
    pub max_velocity_m_per_s: f64,
    pub viscosity: ViscosityScheme,
    /// The discrete viscous operator: the MPS Laplacian or the stress form.
    pub viscous_form: ViscousForm,
    /// Start each implicit viscosity solve from the velocity the last solve gave the particle
    /// (see `terms::viscosity`): in slow viscous flow, as in the compression test, it cuts
    /// the iterations by 4. Off by default: it moves results within the solver tolerance, and
    /// the default jet grouting case, so perturbed, blew up at t = 0.249 s
    /// (docs/performance.md).
    pub viscous_warm_start: bool,
    /// How the strain-rate tensor becomes the shear rate of the rheology laws.
    pub shear_rate_invariant: ShearRateInvariant,
    /// Smagorinsky constant C_s of the sub-particle-scale eddy viscosity (`None`: off). With
    /// it the viscous step is implicit (the eddy viscosity is not known in advance).
    pub smagorinsky: Option<f64>,
}

/// How the viscous term is integrated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ViscosityScheme {
    /// Explicit, limited to dt ≤ 0.2 l0²/ν by the largest viscosity of any material.
    Explicit,
    /// Backward Euler by PCG, with the viscosities of the start of the step (lagged); no
    /// time-step limit.
    Implicit(SolverSettings),
    /// Explicit when its limit, for the largest viscosity of any material, is no shorter than
    /// the user's largest time step (water at the usual spacings); implicit otherwise.
    Auto(SolverSettings),
}

impl<const D: usize> Config<D> {
    /// The engine's defaults ([`Numerics::default`]) for spacing `l0` in `domain`.
    pub fn new(domain: Domain<D>, spacing_m: f64) -> Self {
        Self::from_numerics(domain, spacing_m, &Numerics::default())
    }

    /// The terms of a step as `n` sets them, for spacing `l0` in `domain`; the time-step
    /// limits ([`TimeStepping::default`]) and gravity (−9.81 m/s² on the last axis) are not
    /// numerics and are set on the result.
    pub fn from_numerics(domain: Domain<D>, spacing_m: f64, n: &Numerics) -> Self {
        let mut gravity = Vect::<D>::zeros();
        gravity[D - 1] = -9.81;
        Self {
            domain,
            kernel: n.kernel(D, spacing_m),
            gravity_m_per_s2: gravity,
            time: TimeStepping::default(),
            pressure: n.pressure(),
            collision: n.collision.then_some(Collision {
                distance_ratio: n.collision_distance,
                restitution: n.restitution,
            }),
            pair_repulsion: (n.pair_repulsion > 0.0).then_some(PairRepulsion {
                coefficient: n.pair_repulsion,
            }),
            shifting: (n.shifting > 0.0).then_some(Shifting {
                coefficient: n.shifting,
            }),
            free_surface: n.free_surface(),
            neighbour_skin_ratio: n.neighbour_skin,
            reorder_every: n.reorder_every,
            max_velocity_m_per_s: n.max_velocity_m_per_s,
            viscosity: ViscosityScheme::Auto(SolverSettings {
                relative_tolerance: 1e-8,
                max_iterations: 5000,
                preconditioner: n.viscosity_preconditioner,
            }),
            viscous_form: n.viscous_form,
            viscous_warm_start: false,
            shear_rate_invariant: ShearRateInvariant::default(),
            smagorinsky: (n.smagorinsky > 0.0).then_some(n.smagorinsky),
        }
    }
}

impl Numerics {
    /// The kernels: re of the number density and gradient, and of the Laplacian.
    pub fn kernel(&self, dimension: usize, spacing_m: f64) -> Kernel {
        Kernel::new(
            dimension,
            spacing_m,
            self.re_number_density,
            self.re_laplacian,
        )
    }

    /// The settings of the pressure solve.
    pub fn pressure(&self) -> PressureSettings {
        PressureSettings {
            gradient: self.pressure_gradient,
            wall_pressure: self.wall_pressure,
            source: match self.ppe_source {
                SourceTerm::Mixed => PpeSource::Mixed {
                    blend: self.source_blend,
                },
                SourceTerm::NumberDensity => PpeSource::NumberDensity {
                    relaxation: self.density_relaxation,
                },
            },
            compressibility_per_pa: self.compressibility_per_pa,
            solver: SolverSettings {
                relative_tolerance: self.ppe_tolerance,
                max_iterations: self.ppe_max_iterations,
                preconditioner: self.ppe_preconditioner,
            },
            clamp_negative: self.clamp_negative_pressure,
            max_density_error: self.max_density_error,
            incremental: self.pressure_scheme == PressureScheme::Incremental,
        }
    }

    /// The free-surface criteria.
    pub fn free_surface(&self) -> FreeSurface {
        FreeSurface {
            number_density_ratio: self.surface_number_density_ratio,
            neighbour_ratio: self.surface_neighbour_ratio,
        }
    }
}

/// An ordered list of corrections (see [`Correction`]).
pub(crate) type Corrections<const D: usize> = Vec<Box<dyn Correction<D>>>;

impl<const D: usize> Config<D> {
    /// The corrections applied after the predicted positions and before the number density,
    /// in order: the collision treatment.
    pub(crate) fn corrections_before_pressure(&self) -> Corrections<D> {
        let mut list: Corrections<D> = Vec::new();
        if let Some(collision) = self.collision {
            list.push(Box::new(collision));
        }
        list
    }

    /// The corrections applied after the pressure-gradient correction, in order: the pair
    /// repulsion, then shifting.
    pub(crate) fn corrections_after_pressure(&self) -> Corrections<D> {
        let mut list: Corrections<D> = Vec::new();
        if let Some(repulsion) = self.pair_repulsion {
            list.push(Box::new(repulsion));
        }
        if let Some(shifting) = self.shifting {
            list.push(Box::new(shifting));
        }
        list
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names<const D: usize>(list: &Corrections<D>) -> Vec<&'static str> {
        list.iter().map(|c| c.name()).collect()
    }

    fn config() -> Config<2> {
        let domain = Domain::new(Vect::<2>::zeros(), Vect::<2>::repeat(1.0));
        Config::new(domain, 0.01)
    }

    #[test]
    fn the_defaults_collide_before_the_pressure_and_correct_nothing_after() {
        let c = config();
        assert_eq!(names(&c.corrections_before_pressure()), ["collision"]);
        assert!(c.corrections_after_pressure().is_empty());
    }

    #[test]
    fn repulsion_comes_before_shifting_after_the_pressure() {
        let mut c = config();
        c.collision = None;
        c.pair_repulsion = Some(PairRepulsion { coefficient: 0.05 });
        c.shifting = Some(Shifting { coefficient: 0.005 });
        assert!(c.corrections_before_pressure().is_empty());
        assert_eq!(
            names(&c.corrections_after_pressure()),
            ["pair repulsion", "shifting"]
        );
        c.pair_repulsion = None;
        assert_eq!(names(&c.corrections_after_pressure()), ["shifting"]);
    }
}
