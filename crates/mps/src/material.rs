//! Materials as the engine sees them: a name, a density and a viscosity law.

use crate::rheology::Rheology;

/// One material, referred to by index from every particle.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The name used in case files and written in the `material` column of outputs.
    pub name: String,
    pub density_kg_per_m3: f64,
    pub rheology: Rheology,
    /// Surface tension against the empty space of a free surface (N/m).
    pub surface_tension_n_per_m: f64,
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
            surface_tension_n_per_m: 0.0,
        }
    }

    /// The same material with surface tension `sigma` (N/m).
    pub fn with_surface_tension(mut self, sigma_n_per_m: f64) -> Self {
        self.surface_tension_n_per_m = sigma_n_per_m;
        self
    }

    /// The largest kinematic viscosity η/ρ the law can give (m²/s), for time-step limits.
    pub fn max_kinematic_viscosity_m2_per_s(&self) -> f64 {
        self.rheology.max_viscosity_pa_s() / self.density_kg_per_m3
    }
}
