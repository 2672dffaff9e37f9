//! Materials as the engine sees them: a name, a density and a viscosity law.

use crate::rheology::Rheology;

/// One material, referred to by index from every particle.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The name used in case files and written in the `material` column of outputs.
    pub name: String,
    pub density_kg_per_m3: f64,
    pub rheology: Rheology,
}

impl Material {
    pub fn newtonian(name: &str, density_kg_per_m3: f64, viscosity_pa_s: f64) -> Self {
        Self::new(
            name,
            density_kg_per_m3,
            Rheology::Newtonian { viscosity_pa_s },
        )
    }

    pub fn new(name: &str, density_kg_per_m3: f64, rheology: Rheology) -> Self {
        Self {
            name: name.to_string(),
            density_kg_per_m3,
            rheology,
        }
    }

    /// The largest kinematic viscosity η/ρ the law can give (m²/s), for time-step limits.
    pub fn max_kinematic_viscosity_m2_per_s(&self) -> f64 {
        self.rheology.max_viscosity_pa_s() / self.density_kg_per_m3
    }
}
