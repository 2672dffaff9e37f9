//! Unit tests of the viscous terms, explicit and implicit, on a small lattice.

use super::*;
use crate::solve::SolverSettings;
use crate::terms::fixture::{DENSITY, L0, lattice};

/// The explicit viscous acceleration of u = (y²/L0, 0) is 2ν/L0 along x in both forms
/// (∇²u = (2/L0, 0), ∇·u = 0), for every particle with a full neighbourhood.
#[test]
fn the_viscous_acceleration_of_a_parabolic_shear_is_two_nu() {
    let eta = 0.5;
    for form in [ViscousForm::Laplacian, ViscousForm::Stress] {
        let (lat, mut p) = lattice::<2>(6, |_| Some(Kind::Fluid));
        for i in 0..p.len() {
            p.velocity[i][0] = p.position[i][1].powi(2) / L0;
            p.viscosity_pa_s[i] = eta;
        }
        let mut acc = vec![Vect::<2>::zeros(); p.len()];
        ExplicitViscosity { form }.accelerate(&lat.ctx(1e-3), &p, &mut acc);
        let expected = 2.0 * eta / DENSITY / L0;
        for i in (0..p.len()).filter(|&i| p.position[i].abs().max() < 2.9 * L0) {
            let error = (acc[i] - Vect::<2>::new(expected, 0.0)).norm() / expected;
            assert!(
                error < 1e-10,
                "{form:?}: error {error} at {:?}",
                p.position[i]
            );
        }
    }
}

/// One backward-Euler step of the implicit solve, for both forms, on the same parabolic
/// shear u = (y²/L0, 0) of a free 13 × 13 block (no walls):
/// - at a small ν Δt/l0² (5e-6) the change per step is the explicit acceleration 2ν/L0
///   for every particle with a full neighbourhood, to 1e-7 (backward Euler's O(ν Δt/l0²);
///   measured 5.5e-8 with the Laplacian, 1.1e-8 with the stress form);
/// - at a stiff ν Δt/l0² of 500 the pair exchanges still conserve momentum (to 1e-12 of
///   Σ|u|; measured 2e-13) and dissipate energy, and no speed grows.
#[test]
fn the_implicit_step_matches_the_explicit_rate_and_conserves_momentum() {
    let eta = 0.5;
    let solver = SolverSettings {
        relative_tolerance: 1e-12,
        max_iterations: 10_000,
        preconditioner: Preconditioner::Jacobi,
    };
    for form in [ViscousForm::Laplacian, ViscousForm::Stress] {
        for (dt, stiff) in [(1e-6, false), (100.0, true)] {
            let (lat, mut p) = lattice::<2>(6, |_| Some(Kind::Fluid));
            for i in 0..p.len() {
                p.velocity[i][0] = p.position[i][1].powi(2) / L0;
                p.viscosity_pa_s[i] = eta;
            }
            let before = p.velocity.clone();
            let stats = ImplicitViscosity::new(solver, form, false)
                .solve(&lat.ctx(dt), &mut p)
                .expect("fluid with viscosity");
            assert!(stats.converged, "{form:?}, dt {dt}: {stats:?}");
            if !stiff {
                let expected = 2.0 * eta / DENSITY / L0;
                for i in (0..p.len()).filter(|&i| p.position[i].abs().max() < 2.9 * L0) {
                    let rate = (p.velocity[i] - before[i]) / dt;
                    let error = (rate - Vect::<2>::new(expected, 0.0)).norm() / expected;
                    assert!(
                        error < 1e-7,
                        "{form:?}: error {error} at {:?}",
                        p.position[i]
                    );
                }
                continue;
            }
            let sum = |u: &[Vect<2>]| u.iter().fold(Vect::<2>::zeros(), |a, v| a + v);
            let scale: f64 = before.iter().map(|v| v.norm()).sum();
            let drift = (sum(&p.velocity) - sum(&before)).norm() / scale;
            assert!(drift < 1e-12, "{form:?}: momentum drift {drift}");
            let energy = |u: &[Vect<2>]| u.iter().map(|v| v.norm_squared()).sum::<f64>();
            assert!(
                energy(&p.velocity) < energy(&before),
                "{form:?}: energy grew"
            );
            let fastest = |u: &[Vect<2>]| u.iter().map(|v| v.norm()).fold(0.0, f64::max);
            assert!(
                fastest(&p.velocity) <= fastest(&before),
                "{form:?}: a speed grew"
            );
        }
    }
}
