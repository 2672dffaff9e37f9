//! The one mapping from a case's [`Numerics`] to the engine's [`Config`], shared by every run
//! (case runs and the compression test), so that a named scheme means the same everywhere.

use crate::model::Numerics;
use mps::simulation::ViscosityScheme;
use mps::solve::Preconditioner;
use mps::terms::collision::Collision;
use mps::terms::pressure::{PpeSource, PressureGradient, WallPressure};
use mps::terms::repulsion::PairRepulsion;
use mps::terms::shifting::Shifting;
use mps::terms::viscosity::ViscousForm;
use mps::{Config, Kernel};

/// The engine kernels of `n` for spacing `l0` in `D` dimensions.
pub fn kernel<const D: usize>(n: &Numerics, l0: f64) -> Kernel {
    Kernel::new(D, l0, n.re_number_density, n.re_laplacian)
}

/// Sets every numerics field of `config` from `n`; what it does not cover (domain, time
/// step, gravity, the viscous solver) is left as it is.
pub fn configure<const D: usize>(n: &Numerics, l0: f64, config: &mut Config<D>) {
    config.kernel = kernel::<D>(n, l0);
    config.pressure.source = if n.number_density_source {
        PpeSource::NumberDensity {
            relaxation: n.density_relaxation,
        }
    } else {
        PpeSource::Mixed {
            blend: n.source_blend,
        }
    };
    config.pressure.max_density_error = n.max_density_error;
    config.pressure.compressibility_per_pa = n.compressibility_per_pa;
    config.pressure.solver.relative_tolerance = n.ppe_tolerance;
    config.pressure.solver.max_iterations = n.ppe_max_iterations;
    config.pressure.solver.preconditioner = Preconditioner::multigrid_if(n.ppe_multigrid);
    if let ViscosityScheme::Implicit(s) | ViscosityScheme::Auto(s) = &mut config.viscosity {
        s.preconditioner = Preconditioner::multigrid_if(n.viscosity_multigrid);
    }
    config.pressure.clamp_negative = n.clamp_negative_pressure;
    config.pressure.gradient = if n.corrected_gradient {
        PressureGradient::Corrected
    } else {
        PressureGradient::MinimumPressure
    };
    config.pressure.wall_pressure = if n.extrapolated_wall_pressure {
        WallPressure::Extrapolated
    } else {
        WallPressure::Solved
    };
    config.pressure.incremental = n.incremental_pressure;
    config.viscous_form = if n.stress_viscosity {
        ViscousForm::Stress
    } else {
        ViscousForm::Laplacian
    };
    config.smagorinsky = (n.smagorinsky > 0.0).then_some(n.smagorinsky);
    config.pair_repulsion = (n.pair_repulsion > 0.0).then_some(PairRepulsion {
        coefficient: n.pair_repulsion,
    });
    config.shifting = (n.shifting > 0.0).then_some(Shifting {
        coefficient: n.shifting,
    });
    config.collision = n.collision.then_some(Collision {
        distance_ratio: n.collision_distance,
        restitution: n.restitution,
    });
    config.free_surface.number_density_ratio = n.surface_number_density_ratio;
    config.free_surface.neighbour_ratio = n.surface_neighbour_ratio;
    config.neighbour_skin_ratio = n.neighbour_skin;
    config.reorder_every = n.reorder_every;
    config.max_velocity_m_per_s = n.max_velocity_m_per_s;
}

#[cfg(test)]
mod tests {
    use super::*;
    use mps::Domain;
    use mps::Vect;

    /// The default numerics leave the engine's own defaults unchanged: the two agree, so a
    /// default lives in one place in effect (the engine's, which [`Numerics::default`] mirrors).
    #[test]
    fn default_numerics_configure_the_engine_defaults() {
        let l0 = 0.01;
        let fresh = Config::<2>::new(Domain::new(Vect::zeros(), Vect::repeat(1.0)), l0);
        let mut configured = fresh.clone();
        configure(&Numerics::default(), l0, &mut configured);
        assert_eq!(configured, fresh);
    }

    #[test]
    fn the_preconditioner_keys_reach_both_solvers() {
        let l0 = 0.01;
        let mut config = Config::<2>::new(Domain::new(Vect::zeros(), Vect::repeat(1.0)), l0);
        let n = Numerics {
            ppe_multigrid: true,
            viscosity_multigrid: true,
            ..Numerics::default()
        };
        configure(&n, l0, &mut config);
        assert_eq!(
            config.pressure.solver.preconditioner,
            Preconditioner::Multigrid
        );
        let ViscosityScheme::Auto(s) = config.viscosity else {
            panic!("{:?}", config.viscosity)
        };
        assert_eq!(s.preconditioner, Preconditioner::Multigrid);
    }
}
