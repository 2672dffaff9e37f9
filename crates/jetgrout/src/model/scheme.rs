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
    /// Slow, viscous-dominated flow of very viscous and yield-stress materials (the
    /// compression test, ground at rest): the rotational incremental pressure scheme, the
    /// stress form of the viscous term, the corrected gradient and wall pressures
    /// extrapolated from the fluid (docs/verification-uct.md). It carries the viscous stress
    /// (a Newtonian block 1.03 and 1.07 of 4ηε̇ and 3ηε̇) and slumps a Bingham block at
    /// ηp = 10 Pa·s to 0.191 m against lubrication theory's 0.192 m, but an inertial Bingham
    /// block (ηp = 1 Pa·s) blows up on it at 0.1 s (docs/validation.md), so it is named, not
    /// chosen from the materials.
    CreepingFlow,
}

impl Scheme {
    pub const NAMES: [&'static str; 3] = ["free-surface", "mixed-source", "creeping-flow"];

    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "free-surface" => Some(Self::FreeSurface),
            "mixed-source" => Some(Self::MixedSource),
            "creeping-flow" => Some(Self::CreepingFlow),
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
            Self::CreepingFlow => Numerics {
                incremental_pressure: true,
                stress_viscosity: true,
                corrected_gradient: true,
                extrapolated_wall_pressure: true,
                // The compression test was validated at this blend, and its qu moves with
                // it (docs/architecture.md, what each scheme sets).
                source_blend: 0.01,
                ..base
            },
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
        let c = Scheme::CreepingFlow.numerics();
        assert!(c.incremental_pressure && c.stress_viscosity);
        assert!(c.corrected_gradient && c.extrapolated_wall_pressure);
    }
}
