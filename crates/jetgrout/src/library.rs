//! The material library: Table 2 of the reference paper, by name, for case files
//! (`material = "ground-60kPa"` in a region, with no `[materials]` table needed).

use crate::model::MaterialSpec;
use mps::Rheology;

/// Names of the library materials.
pub fn names() -> Vec<&'static str> {
    vec!["water", "cement-slurry", "ground-60kPa"]
}

/// A library material by name.
pub fn find(name: &str) -> Option<MaterialSpec> {
    let (density, rheology, surface_tension) = match name {
        // Table 2: Newtonian, 1000 kg/m³, 0.10 N/m (water at 20 °C has 1.0 mPa·s).
        "water" => (
            1000.0,
            Rheology::Newtonian {
                viscosity_pa_s: 1e-3,
            },
            0.10,
        ),
        // Table 2: Bingham, 1500 kg/m³, w/c 1.0, τy 10 Pa, ηp 0.28 Pa·s, Cy 1e-4, 0.10 N/m.
        "cement-slurry" => (1500.0, Rheology::bingham(10.0, 0.28, 1e-4).ok()?, 0.10),
        // Table 2: bi-viscosity, 1600 kg/m³, τy 30 kPa, ηp 17,000 Pa·s, Cy 1e-4, 0.002 N/m.
        "ground-60kPa" => (1600.0, Rheology::bingham(30e3, 17e3, 1e-4).ok()?, 0.002),
        _ => return None,
    };
    Some(MaterialSpec {
        name: name.to_string(),
        density_kg_per_m3: density,
        rheology,
        surface_tension_n_per_m: surface_tension,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_is_found_with_table_2_densities() {
        let densities: Vec<f64> = names()
            .iter()
            .map(|n| find(n).expect("listed").density_kg_per_m3)
            .collect();
        assert_eq!(densities, vec![1000.0, 1500.0, 1600.0]);
        assert!(find("granite").is_none());
    }

    #[test]
    fn ground_is_rigid_below_the_critical_shear_rate() {
        let g = find("ground-60kPa").unwrap().rheology;
        assert!((g.apparent_viscosity_pa_s(1e-5) / 8.5017e7 - 1.0).abs() < 1e-4);
    }
}
