//! Soil parameters from the unconfined compressive strength qu: the guideline of Shakya &
//! Inazumi as completed in the reference paper (Sections 3.2.1 and 4.1).
//!
//! - yield value τy = qu/2, for every soil;
//! - yield parameter Cy = 1e-4;
//! - critical shear rate γ̇c = 2 × 0.000177 1/s, for every soil;
//! - hence the plastic viscosity ηp = 2 Cy τy/γ̇c (Eq. 8 solved for ηp).
//!
//! For qu = 60 kPa this gives ηp = 16,949 Pa·s. Table 2 rounds it to 17,000.

use mps::{Rheology, RheologyError};
use serde::Serialize;

/// Cy of the guideline.
pub const YIELD_PARAMETER: f64 = 1e-4;
/// γ̇c of the guideline (1/s): the paper's 2 × 0.000177.
pub const CRITICAL_SHEAR_RATE_PER_S: f64 = 2.0 * 0.000177;

/// The bi-viscosity parameters of a soil, with the derived ones (the keys of
/// `jetgrout params --json`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SoilParameters {
    pub unconfined_compressive_strength_pa: f64,
    pub yield_value_pa: f64,
    pub plastic_viscosity_pa_s: f64,
    pub yield_parameter: f64,
    pub epsilon: f64,
    pub critical_shear_rate_per_s: f64,
    pub rigid_viscosity_pa_s: f64,
}

impl SoilParameters {
    /// The guideline for strength `qu_pa`, with Cy and γ̇c as given (the guideline's values
    /// are [`YIELD_PARAMETER`] and [`CRITICAL_SHEAR_RATE_PER_S`]).
    pub fn from_qu(
        qu_pa: f64,
        yield_parameter: f64,
        critical_shear_rate_per_s: f64,
    ) -> Result<Self, RheologyError> {
        let tau = 0.5 * qu_pa;
        if !(tau.is_finite() && tau > 0.0) {
            return Err(RheologyError::NotPositive {
                name: "unconfined compressive strength",
                value: qu_pa,
            });
        }
        if !(critical_shear_rate_per_s.is_finite() && critical_shear_rate_per_s > 0.0) {
            return Err(RheologyError::NotPositive {
                name: "critical shear rate",
                value: critical_shear_rate_per_s,
            });
        }
        // Checked here, before ηp = 2 Cy τy / γ̇c, so that a zero Cy is named, not the ηp it gives.
        if !(yield_parameter.is_finite() && yield_parameter > 0.0) {
            return Err(RheologyError::NotPositive {
                name: "yield parameter (Cy)",
                value: yield_parameter,
            });
        }
        let eta = 2.0 * yield_parameter * tau / critical_shear_rate_per_s;
        let law = Rheology::bingham(tau, eta, yield_parameter)?;
        Ok(Self::of(qu_pa, &law))
    }

    /// The parameters of a Bingham bi-viscosity law (qu = 2 τy).
    pub fn of(qu_pa: f64, law: &Rheology) -> Self {
        let Rheology::Bingham {
            yield_stress_pa,
            plastic_viscosity_pa_s,
            yield_parameter,
        } = *law
        else {
            unreachable!("soil parameters come from a Bingham law")
        };
        Self {
            unconfined_compressive_strength_pa: qu_pa,
            yield_value_pa: yield_stress_pa,
            plastic_viscosity_pa_s,
            yield_parameter,
            epsilon: law.epsilon().expect("Bingham has ε"),
            critical_shear_rate_per_s: law.critical_shear_rate_per_s().expect("Bingham has γ̇c"),
            rigid_viscosity_pa_s: law.rigid_viscosity_pa_s(),
        }
    }

    /// The law these parameters describe.
    pub fn rheology(&self) -> Rheology {
        Rheology::Bingham {
            yield_stress_pa: self.yield_value_pa,
            plastic_viscosity_pa_s: self.plastic_viscosity_pa_s,
            yield_parameter: self.yield_parameter,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 2's ground (qu = 60 kPa): τy = 30 kPa, ηp = 17,000 Pa·s, Cy = 1e-4.
    #[test]
    fn guideline_reproduces_table_2() {
        let s = SoilParameters::from_qu(60e3, YIELD_PARAMETER, CRITICAL_SHEAR_RATE_PER_S).unwrap();
        assert_eq!(s.yield_value_pa, 30e3);
        assert!((s.plastic_viscosity_pa_s - 16_949.15).abs() < 0.01);
        assert!((s.plastic_viscosity_pa_s / 17_000.0 - 1.0).abs() < 0.005);
        assert!((s.rigid_viscosity_pa_s / 8.475e7 - 1.0).abs() < 1e-3);
        assert_eq!(
            s.rheology().critical_shear_rate_per_s().unwrap(),
            s.critical_shear_rate_per_s
        );
    }

    /// Table 3: τy = 50 kPa, Cy = 1e-4, and five γ̇c → ηp within 1 %.
    #[test]
    fn guideline_reproduces_table_3() {
        for (rate, eta) in [
            (2.0 * 0.00021, 23_810.0),
            (2.0 * 0.00022, 22_730.0),
            (2.0 * 0.00019, 26_315.0),
            (2.0 * 0.00018, 27_780.0),
            (2.0 * 0.000177, 28_250.0),
        ] {
            let s = SoilParameters::from_qu(100e3, YIELD_PARAMETER, rate).unwrap();
            assert!(
                (s.plastic_viscosity_pa_s / eta - 1.0).abs() < 0.01,
                "{rate}"
            );
        }
    }

    /// Table 4, new simulation: samples 1 and 2 (τy 12,900 and 19,743 Pa) → ηp 7,300 and
    /// 11,200 Pa·s within 1 %.
    #[test]
    fn guideline_reproduces_table_4() {
        for (tau, eta) in [(12_900.0, 7_300.0), (19_743.0, 11_200.0)] {
            let s = SoilParameters::from_qu(2.0 * tau, YIELD_PARAMETER, CRITICAL_SHEAR_RATE_PER_S)
                .unwrap();
            assert!((s.plastic_viscosity_pa_s / eta - 1.0).abs() < 0.01, "{tau}");
        }
    }

    #[test]
    fn bad_strength_is_named() {
        let e =
            SoilParameters::from_qu(-5.0, YIELD_PARAMETER, CRITICAL_SHEAR_RATE_PER_S).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("unconfined compressive strength must be")
        );
    }
}
