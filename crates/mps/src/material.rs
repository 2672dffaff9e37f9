//! Materials as the engine sees them: a name, a density and a viscosity law.

/// One material, referred to by index from every particle.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// The name used in case files and written in the `material` column of outputs.
    pub name: String,
    pub density_kg_per_m3: f64,
    /// Dynamic viscosity of a Newtonian fluid.
    pub viscosity_pa_s: f64,
}

impl Material {
    pub fn newtonian(name: &str, density_kg_per_m3: f64, viscosity_pa_s: f64) -> Self {
        Self {
            name: name.to_string(),
            density_kg_per_m3,
            viscosity_pa_s,
        }
    }

    /// Kinematic viscosity ν = η/ρ (m²/s).
    pub fn kinematic_viscosity_m2_per_s(&self) -> f64 {
        self.viscosity_pa_s / self.density_kg_per_m3
    }
}
