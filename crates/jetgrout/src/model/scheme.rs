//! Named numerics schemes: complete sets of [`Numerics`], each the one its validations use.

use super::{MaterialSpec, Numerics};
use serde::Serialize;

/// A named scheme; a case names one with `[numerics] scheme`, or gets one from its
/// materials ([`Scheme::for_materials`]). Single `[numerics]` keys override its values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// Free-surface water (docs/validation.md, dam break): the number-density source of
    /// Koshizuka & Oka with MPS-Basic's relaxation 0.2, free surface by number density
    /// alone, minimum-pressure gradient, collisions. The 2D dam-break front converges with
    /// it (0.583, 0.592, 0.600 m at t = 0.2 s for l0 = 10, 5, 2.5 mm).
    FreeSurface,
    /// The engine's earlier defaults (mixed source, neighbour-count surface criterion),
    /// which the viscoplastic cases were written against; not yet one validated scheme
    /// for yield-stress materials.
    MixedSource,
}

impl Scheme {
    pub const NAMES: [&'static str; 2] = ["free-surface", "mixed-source"];

    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "free-surface" => Some(Self::FreeSurface),
            "mixed-source" => Some(Self::MixedSource),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// Free-surface water when every material is Newtonian, else the mixed-source set.
    pub fn for_materials(materials: &[MaterialSpec]) -> Self {
        if materials
            .iter()
            .all(|m| m.rheology.critical_shear_rate_per_s().is_none())
        {
            Self::FreeSurface
        } else {
            Self::MixedSource
        }
    }

    /// The scheme's settings.
    pub fn numerics(self) -> Numerics {
        let base = Numerics::default();
        match self {
            Self::FreeSurface => Numerics {
                number_density_source: true,
                surface_neighbour_ratio: 0.0,
                ..base
            },
            Self::MixedSource => base,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mps::Rheology;

    fn material(rheology: Rheology) -> MaterialSpec {
        MaterialSpec {
            name: "m".into(),
            density_kg_per_m3: 1000.0,
            rheology,
            surface_tension_n_per_m: 0.0,
        }
    }

    #[test]
    fn water_gets_the_free_surface_scheme_and_bingham_the_mixed_one() {
        let water = material(Rheology::Newtonian {
            viscosity_pa_s: 1e-3,
        });
        let slurry = material(Rheology::bingham(10.0, 0.28, 1e-4).unwrap());
        assert_eq!(
            Scheme::for_materials(std::slice::from_ref(&water)),
            Scheme::FreeSurface
        );
        assert_eq!(Scheme::for_materials(&[water, slurry]), Scheme::MixedSource);
        for name in Scheme::NAMES {
            assert_eq!(Scheme::from_name(name).unwrap().name(), name);
        }
        let n = Scheme::FreeSurface.numerics();
        assert!(n.number_density_source && n.surface_neighbour_ratio == 0.0);
        assert_eq!(Scheme::MixedSource.numerics(), Numerics::default());
    }
}
