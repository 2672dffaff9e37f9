//! Spray settings from pump pressure and flow (Eqs. 1–2), and an analytical estimate of the
//! jet's cutting reach.
//!
//! - Eq. 1, Bernoulli: P = ρ v²/2, so the jet velocity is v = √(2P/ρ);
//! - Eq. 2, volumetric flow: Q = A v, so each of N nozzles has A = Q/(N v).
//!
//! The reach estimate follows the free turbulent jet: past its potential core the
//! centreline velocity of a round jet decays as u(x) = K u0 d/x with K ≈ 6.2 (Rajaratnam 1976,
//! *Turbulent Jets*, Elsevier, ch. 3), and the jet erodes the soil while its dynamic pressure
//! ρ u(x)²/2 exceeds a critical pressure of the soil (the erosion-threshold idea of Modoni,
//! Croce & Mongiovì 2006, Géotechnique 56(5), 335–347). Here that pressure is the yield value
//! τy = qu/2 of the bi-viscosity model (the stress at which the model's ground starts to
//! flow), so x_max = K d u0 √(ρ/(2τy)), and the column diameter is that of the rod plus twice
//! x_max.

use serde::Serialize;

/// K of the centreline decay u/u0 = K d/x of a round turbulent jet (Rajaratnam 1976).
pub const CENTRELINE_DECAY: f64 = 6.2;

/// The spray settings of one stage.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spray {
    pub pressure_pa: f64,
    pub density_kg_per_m3: f64,
    pub flow_m3_per_s: f64,
    pub nozzles: u32,
    /// Jet velocity (Eq. 1).
    pub velocity_m_per_s: f64,
    /// Area of one nozzle (Eq. 2).
    pub nozzle_area_m2: f64,
    pub nozzle_diameter_mm: f64,
    /// Momentum flux of all nozzles, ρ Q v (N).
    pub momentum_flux_n: f64,
    /// Hydraulic power P Q (kW).
    pub power_kw: f64,
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SprayError {
    #[error("{name} must be a positive number, got {value}")]
    NotPositive { name: &'static str, value: f64 },
}

fn positive(name: &'static str, value: f64) -> Result<f64, SprayError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SprayError::NotPositive { name, value })
    }
}

impl Spray {
    /// From pump pressure, slurry density, total flow and nozzle count.
    pub fn from_flow(
        pressure_pa: f64,
        density_kg_per_m3: f64,
        flow_m3_per_s: f64,
        nozzles: u32,
    ) -> Result<Self, SprayError> {
        let p = positive("pressure", pressure_pa)?;
        let rho = positive("density", density_kg_per_m3)?;
        let q = positive("flow", flow_m3_per_s)?;
        positive("nozzle count", nozzles as f64)?;
        let v = (2.0 * p / rho).sqrt();
        let area = q / (nozzles as f64 * v);
        Ok(Self {
            pressure_pa: p,
            density_kg_per_m3: rho,
            flow_m3_per_s: q,
            nozzles,
            velocity_m_per_s: v,
            nozzle_area_m2: area,
            nozzle_diameter_mm: 1e3 * (4.0 * area / std::f64::consts::PI).sqrt(),
            momentum_flux_n: rho * q * v,
            power_kw: p * q / 1e3,
        })
    }

    /// From pump pressure, density and the diameter of each of `nozzles` nozzles: the flow.
    pub fn from_nozzle(
        pressure_pa: f64,
        density_kg_per_m3: f64,
        nozzle_diameter_m: f64,
        nozzles: u32,
    ) -> Result<Self, SprayError> {
        let p = positive("pressure", pressure_pa)?;
        let rho = positive("density", density_kg_per_m3)?;
        let d = positive("nozzle diameter", nozzle_diameter_m)?;
        positive("nozzle count", nozzles as f64)?;
        let v = (2.0 * p / rho).sqrt();
        let q = nozzles as f64 * std::f64::consts::PI * d * d / 4.0 * v;
        Self::from_flow(p, rho, q, nozzles)
    }

    /// The analytical cutting reach from the nozzle (m) in a soil of yield value
    /// `yield_value_pa`: 0 when even the nozzle's dynamic pressure is below it.
    pub fn reach_m(&self, yield_value_pa: f64) -> f64 {
        let dynamic = 0.5 * self.density_kg_per_m3 * self.velocity_m_per_s.powi(2);
        if dynamic <= yield_value_pa {
            return 0.0;
        }
        let d = 1e-3 * self.nozzle_diameter_mm;
        let x = CENTRELINE_DECAY
            * d
            * self.velocity_m_per_s
            * (self.density_kg_per_m3 / (2.0 * yield_value_pa)).sqrt();
        // Inside the potential core (x < K d) the velocity has not started to decay.
        x.max(CENTRELINE_DECAY * d)
    }

    /// Centreline velocity at distance `x_m` from the nozzle (m/s).
    pub fn centreline_velocity_m_per_s(&self, x_m: f64) -> f64 {
        let d = 1e-3 * self.nozzle_diameter_mm;
        self.velocity_m_per_s * (CENTRELINE_DECAY * d / x_m).min(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 1: 9.4 MPa water → 137.5 m/s, 18.0 MPa slurry (1500 kg/m³) → 155.0 m/s, within
    /// 0.5 %.
    #[test]
    fn table_1_velocities() {
        let water = Spray::from_flow(9.4e6, 1000.0, 80e-3 / 60.0, 1).unwrap();
        assert!((water.velocity_m_per_s / 137.5 - 1.0).abs() < 0.005);
        let slurry = Spray::from_flow(18e6, 1500.0, 90e-3 / 60.0, 1).unwrap();
        assert!((slurry.velocity_m_per_s / 155.0 - 1.0).abs() < 0.005);
        // Q = A v, P Q, ρ Q v.
        let a = slurry.nozzle_area_m2 * slurry.velocity_m_per_s;
        assert!((a - 1.5e-3).abs() < 1e-12);
        assert!((slurry.power_kw - 27.0).abs() < 1e-9);
        assert!((slurry.momentum_flux_n - 1500.0 * 1.5e-3 * slurry.velocity_m_per_s).abs() < 1e-9);
    }

    #[test]
    fn nozzle_diameter_round_trips() {
        let a = Spray::from_flow(18e6, 1500.0, 90e-3 / 60.0, 2).unwrap();
        let b = Spray::from_nozzle(18e6, 1500.0, 1e-3 * a.nozzle_diameter_mm, 2).unwrap();
        assert!((b.flow_m3_per_s / a.flow_m3_per_s - 1.0).abs() < 1e-12);
    }

    #[test]
    fn reach_falls_as_the_soil_gets_stronger() {
        let s = Spray::from_flow(18e6, 1500.0, 90e-3 / 60.0, 1).unwrap();
        let weak = s.reach_m(15e3);
        let strong = s.reach_m(60e3);
        // x ∝ τy^(-1/2).
        assert!((weak / strong - 2.0).abs() < 1e-9);
        assert_eq!(s.reach_m(1e12), 0.0);
    }

    #[test]
    fn zero_flow_is_named() {
        let e = Spray::from_flow(18e6, 1500.0, 0.0, 1).unwrap_err();
        assert_eq!(e.to_string(), "flow must be a positive number, got 0");
    }
}
