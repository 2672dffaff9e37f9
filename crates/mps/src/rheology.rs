//! Viscosity laws: Newtonian, and the Bingham bi-viscosity model of the jet grouting guideline
//! (Shakya & Inazumi; Eqs. 5–10 of the reference paper), plus the shear-rate invariant that
//! feeds them.
//!
//! The bi-viscosity model regularises Bingham's law τ = τy + ηp γ̇ (Eq. 5) by two branches:
//! - fluid, γ̇ ≥ γ̇c: apparent viscosity η = ηp + τy/γ̇ (Eq. 6);
//! - rigid, γ̇ < γ̇c: η = ηp/ε, a large Newtonian viscosity (Eq. 7 as the paper means it,
//!   the viscosity introduced to regularise the model).
//!
//! The critical shear rate is γ̇c = 2 Cy τy/ηp (Eq. 8), with Cy the yield parameter. The
//! regularisation parameter is ε = 2Cy/(1 + 2Cy) (Eq. 10), which is Eq. 9,
//! γ̇c = τy ε/(ηp (1 − ε)), solved for ε. With these values the two branches meet at γ̇c:
//! ηp + τy/γ̇c = ηp (1 + 1/(2Cy)) = ηp/ε. As Cy → 0 the model tends to the ideal Bingham fluid.
//! Table 2 models cement slurry (Bingham fluid) and ground (Bingham bi-viscosity) with the
//! same law and Cy = 1e-4, so [`Rheology::Bingham`] is this law too.

use nalgebra::SMatrix;

/// A viscosity law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rheology {
    Newtonian {
        viscosity_pa_s: f64,
    },
    /// Bingham fluid regularised by the bi-viscosity model (Eqs. 6–10).
    Bingham {
        yield_stress_pa: f64,
        plastic_viscosity_pa_s: f64,
        /// Cy (dimensionless).
        yield_parameter: f64,
    },
}

/// Why a set of rheology parameters is impossible.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RheologyError {
    #[error("{name} must be a finite number above zero, not {value}")]
    NotPositive { name: &'static str, value: f64 },
}

fn positive(name: &'static str, value: f64) -> Result<f64, RheologyError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(RheologyError::NotPositive { name, value })
    }
}

impl Rheology {
    /// A Bingham bi-viscosity law from (τy, ηp, Cy).
    pub fn bingham(
        yield_stress_pa: f64,
        plastic_viscosity_pa_s: f64,
        yield_parameter: f64,
    ) -> Result<Self, RheologyError> {
        Ok(Self::Bingham {
            yield_stress_pa: positive("yield stress", yield_stress_pa)?,
            plastic_viscosity_pa_s: positive("plastic viscosity", plastic_viscosity_pa_s)?,
            yield_parameter: positive("yield parameter", yield_parameter)?,
        })
    }

    /// A Bingham bi-viscosity law from (τy, ηp, γ̇c): Cy = γ̇c ηp/(2 τy), by Eq. 8.
    pub fn bingham_from_critical_shear_rate(
        yield_stress_pa: f64,
        plastic_viscosity_pa_s: f64,
        critical_shear_rate_per_s: f64,
    ) -> Result<Self, RheologyError> {
        let tau = positive("yield stress", yield_stress_pa)?;
        let eta = positive("plastic viscosity", plastic_viscosity_pa_s)?;
        let rate = positive("critical shear rate", critical_shear_rate_per_s)?;
        Self::bingham(tau, eta, rate * eta / (2.0 * tau))
    }

    /// γ̇c = 2 Cy τy/ηp (Eq. 8); `None` for a Newtonian fluid.
    pub fn critical_shear_rate_per_s(&self) -> Option<f64> {
        match *self {
            Self::Newtonian { .. } => None,
            Self::Bingham {
                yield_stress_pa,
                plastic_viscosity_pa_s,
                yield_parameter,
            } => Some(2.0 * yield_parameter * yield_stress_pa / plastic_viscosity_pa_s),
        }
    }

    /// ε = 2Cy/(1 + 2Cy) (Eq. 10); `None` for a Newtonian fluid.
    pub fn epsilon(&self) -> Option<f64> {
        match *self {
            Self::Newtonian { .. } => None,
            Self::Bingham {
                yield_parameter, ..
            } => Some(2.0 * yield_parameter / (1.0 + 2.0 * yield_parameter)),
        }
    }

    /// The viscosity of the rigid branch, ηp/ε; for a Newtonian fluid, its viscosity.
    pub fn rigid_viscosity_pa_s(&self) -> f64 {
        match *self {
            Self::Newtonian { viscosity_pa_s } => viscosity_pa_s,
            Self::Bingham {
                plastic_viscosity_pa_s,
                ..
            } => plastic_viscosity_pa_s / self.epsilon().expect("Bingham has ε"),
        }
    }

    /// The largest viscosity the law can return (the rigid one), for time-step limits.
    pub fn max_viscosity_pa_s(&self) -> f64 {
        self.rigid_viscosity_pa_s()
    }

    /// Apparent viscosity at shear rate γ̇ (Eqs. 6–7).
    pub fn apparent_viscosity_pa_s(&self, shear_rate_per_s: f64) -> f64 {
        match *self {
            Self::Newtonian { viscosity_pa_s } => viscosity_pa_s,
            Self::Bingham {
                yield_stress_pa,
                plastic_viscosity_pa_s,
                ..
            } => {
                let critical = self.critical_shear_rate_per_s().expect("Bingham has γ̇c");
                if shear_rate_per_s >= critical {
                    plastic_viscosity_pa_s + yield_stress_pa / shear_rate_per_s
                } else {
                    self.rigid_viscosity_pa_s()
                }
            }
        }
    }
}

/// How a strain-rate tensor D becomes the scalar shear rate γ̇ of the laws.
///
/// Under uniaxial compression at axial rate ε̇ the law yields, with τ = η γ̇ and σ = 3 η ε̇,
/// at σ = √3 τy ≈ 0.87 qu with [`VonMises`](Self::VonMises) (γ̇ = √3 ε̇) and at σ = 2 τy = qu
/// with [`Tresca`](Self::Tresca) (γ̇ = 1.5 ε̇). The guideline's τy = qu/2 assumes Tresca. Both
/// give γ̇ for simple shear.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ShearRateInvariant {
    /// γ̇ = √(2 D:D).
    VonMises,
    /// γ̇ = d_max − d_min, the difference of the extreme principal strain rates.
    #[default]
    Tresca,
}

impl ShearRateInvariant {
    /// γ̇ of the symmetric strain-rate tensor `d` (1/s).
    pub fn of<const D: usize>(self, d: &SMatrix<f64, D, D>) -> f64 {
        match self {
            Self::VonMises => (2.0 * d.component_mul(d).sum()).sqrt(),
            Self::Tresca => principal_spread(d),
        }
    }
}

/// d_max − d_min of a symmetric 2×2 or 3×3 tensor, in closed form (the 3×3 case by the
/// trigonometric solution of the characteristic cubic, Smith 1961, Commun. ACM 4, 168):
/// it runs per particle per step, where an iterative eigen-solver would cost more.
fn principal_spread<const D: usize>(d: &SMatrix<f64, D, D>) -> f64 {
    match D {
        1 => 0.0,
        2 => 2.0 * (0.25 * (d[(0, 0)] - d[(1, 1)]).powi(2) + d[(0, 1)].powi(2)).sqrt(),
        3 => {
            let q = d.trace() / 3.0;
            let off = d[(0, 1)].powi(2) + d[(0, 2)].powi(2) + d[(1, 2)].powi(2);
            let p2 = (0..3).map(|k| (d[(k, k)] - q).powi(2)).sum::<f64>() + 2.0 * off;
            if p2 <= 1e-300 {
                return 0.0;
            }
            let p = (p2 / 6.0).sqrt();
            let mut b = *d;
            for k in 0..3 {
                b[(k, k)] -= q;
            }
            let det = b[(0, 0)] * (b[(1, 1)] * b[(2, 2)] - b[(1, 2)] * b[(2, 1)])
                - b[(0, 1)] * (b[(1, 0)] * b[(2, 2)] - b[(1, 2)] * b[(2, 0)])
                + b[(0, 2)] * (b[(1, 0)] * b[(2, 1)] - b[(1, 1)] * b[(2, 0)]);
            let r = (det / (2.0 * p.powi(3))).clamp(-1.0, 1.0);
            let phi = r.acos() / 3.0;
            // Largest and smallest roots: q + 2p cos φ and q + 2p cos(φ + 2π/3).
            2.0 * p * (phi.cos() - (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos())
        }
        _ => unreachable!("the engine runs in 2D or 3D"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Matrix3};

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    /// Table 2: ground, τy = 30 kPa, ηp = 17,000 Pa·s, Cy = 1e-4.
    #[test]
    fn ground_of_table_2() {
        let g = Rheology::bingham(30_000.0, 17_000.0, 1e-4).unwrap();
        // Eq. 8: 2·1e-4·30000/17000.
        assert!(close(
            g.critical_shear_rate_per_s().unwrap(),
            3.529_411_8e-4,
            1e-7
        ));
        // The guideline's 2 × 0.000177 1/s is the same rate to 0.3 %.
        assert!(close(
            g.critical_shear_rate_per_s().unwrap(),
            2.0 * 0.000177,
            3e-3
        ));
        // Eq. 10.
        assert!(close(g.epsilon().unwrap(), 1.999_600_08e-4, 1e-8));
        // Rigid viscosity ηp/ε ≈ 8.5e7 Pa·s (issue 3).
        assert!(close(g.rigid_viscosity_pa_s(), 8.501_7e7, 1e-4));
    }

    /// Table 2: cement slurry, τy = 10 Pa, ηp = 0.28 Pa·s, Cy = 1e-4.
    #[test]
    fn slurry_of_table_2() {
        let s = Rheology::bingham(10.0, 0.28, 1e-4).unwrap();
        assert!(close(
            s.critical_shear_rate_per_s().unwrap(),
            7.142_857e-3,
            1e-6
        ));
        assert!(close(s.rigid_viscosity_pa_s(), 1400.28, 1e-6));
        // Well above γ̇c the law is Bingham's: τ = η γ̇ = τy + ηp γ̇ (Eq. 5).
        let rate = 100.0;
        assert!(close(
            s.apparent_viscosity_pa_s(rate) * rate,
            10.0 + 0.28 * rate,
            1e-12
        ));
    }

    #[test]
    fn branches_meet_at_the_critical_shear_rate() {
        for &(tau, eta, cy) in &[
            (30_000.0, 17_000.0, 1e-4),
            (10.0, 0.28, 1e-4),
            (5.0, 1.0, 0.1),
        ] {
            let law = Rheology::bingham(tau, eta, cy).unwrap();
            let c = law.critical_shear_rate_per_s().unwrap();
            let fluid_side = law.apparent_viscosity_pa_s(c);
            let rigid_side = law.apparent_viscosity_pa_s(c * (1.0 - 1e-12));
            assert!(
                close(fluid_side, rigid_side, 1e-9),
                "{fluid_side} vs {rigid_side}"
            );
            // Eq. 9 gives the same γ̇c as Eq. 8.
            let e = law.epsilon().unwrap();
            assert!(close(tau * e / (eta * (1.0 - e)), c, 1e-12));
        }
    }

    #[test]
    fn critical_shear_rate_form_gives_the_same_law() {
        let a = Rheology::bingham(30_000.0, 17_000.0, 1e-4).unwrap();
        let rate = a.critical_shear_rate_per_s().unwrap();
        let b = Rheology::bingham_from_critical_shear_rate(30_000.0, 17_000.0, rate).unwrap();
        let Rheology::Bingham {
            yield_parameter, ..
        } = b
        else {
            panic!("Bingham expected")
        };
        assert!(close(yield_parameter, 1e-4, 1e-12));
    }

    #[test]
    fn impossible_parameters_are_named() {
        let e = Rheology::bingham(30_000.0, -1.0, 1e-4).unwrap_err();
        assert_eq!(
            e.to_string(),
            "plastic viscosity must be a finite number above zero, not -1"
        );
    }

    #[test]
    fn invariants_of_simple_shear_and_uniaxial_compression() {
        // Simple shear u = (γ̇ y, 0): D = [[0, γ̇/2], [γ̇/2, 0]]; both invariants give γ̇.
        let d = Matrix2::new(0.0, 0.5, 0.5, 0.0) * 2.0;
        assert!(close(ShearRateInvariant::VonMises.of(&d), 2.0, 1e-12));
        assert!(close(ShearRateInvariant::Tresca.of(&d), 2.0, 1e-12));
        // Uniaxial compression at ε̇ = 1: D = diag(1/2, 1/2, −1).
        let d = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.5, 0.5, -1.0));
        assert!(close(
            ShearRateInvariant::VonMises.of(&d),
            3f64.sqrt(),
            1e-12
        ));
        assert!(close(ShearRateInvariant::Tresca.of(&d), 1.5, 1e-12));
        // The same tensor rotated: invariants do not change.
        let q = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1).into_inner();
        let rotated = q * d * q.transpose();
        assert!(close(ShearRateInvariant::Tresca.of(&rotated), 1.5, 1e-12));
        assert!(close(
            ShearRateInvariant::VonMises.of(&rotated),
            3f64.sqrt(),
            1e-12
        ));
        // Three distinct principal rates 2, 0.5, −2.5: spread 4.5.
        let d = q * Matrix3::from_diagonal(&nalgebra::Vector3::new(2.0, 0.5, -2.5)) * q.transpose();
        assert!(close(ShearRateInvariant::Tresca.of(&d), 4.5, 1e-12));
    }
}
