//! Issue 3, validation 1, as a figure: the flow curves τ = η(γ̇) γ̇ of Table 2's cement
//! slurry and ground (Bingham bi-viscosity, Eqs. 5–10) from the library materials, against
//! the Bingham line τy + ηp γ̇, with ε, γ̇c and the rigid viscosity computed here from Cy
//! (Eqs. 8–10). The numbers for Table 2 are also unit tests in `crates/mps/src/rheology.rs`.

use crate::common::{save, save_csv};
use jetgrout::library;
use jetgrout::plots::{Plot, Series, Style};
use mps::Rheology;

#[test]
fn flow_curves_of_table_2_follow_the_bi_viscosity_law() {
    let mut series = Vec::new();
    let mut rows = Vec::new();
    for (k, name) in ["cement-slurry", "ground-60kPa"].into_iter().enumerate() {
        let m = library::find(name).unwrap();
        let Rheology::Bingham {
            yield_stress_pa,
            plastic_viscosity_pa_s,
            yield_parameter,
        } = m.rheology
        else {
            panic!("{name} is not Bingham")
        };
        // Eqs. 8–10 from Cy alone: ε = 2Cy/(1 + 2Cy), γ̇c = 2Cy τy/ηp, rigid viscosity ηp/ε.
        let cy = yield_parameter;
        let critical = 2.0 * cy * yield_stress_pa / plastic_viscosity_pa_s;
        let rigid = plastic_viscosity_pa_s * (1.0 + 2.0 * cy) / (2.0 * cy);
        assert!((m.rheology.critical_shear_rate_per_s().unwrap() / critical - 1.0).abs() < 1e-12);
        assert!((m.rheology.rigid_viscosity_pa_s() / rigid - 1.0).abs() < 1e-12);
        let (mut curve, mut line) = (Vec::new(), Vec::new());
        for i in 0..=120 {
            let rate = 10f64.powf(-8.0 + 0.1 * i as f64);
            let stress = m.rheology.apparent_viscosity_pa_s(rate) * rate;
            // Below γ̇c the rigid branch η = ηp/ε (Eq. 10), above it τy + ηp γ̇ (Eq. 6).
            let expected = if rate < critical {
                rigid * rate
            } else {
                yield_stress_pa + plastic_viscosity_pa_s * rate
            };
            assert!(
                (stress / expected - 1.0).abs() < 1e-12,
                "{name} at {rate:e} 1/s: {stress} Pa against {expected} Pa"
            );
            curve.push((rate.log10(), stress.log10()));
            if rate >= critical {
                line.push((rate.log10(), expected.log10()));
            }
            rows.push(vec![k as f64, rate, stress]);
        }
        // The branches meet at γ̇c: the stress there is τy (1 + 2 Cy) on both sides.
        let at_critical = yield_stress_pa * (1.0 + 2.0 * cy);
        for stress in [
            m.rheology.rigid_viscosity_pa_s() * critical,
            m.rheology.apparent_viscosity_pa_s(critical) * critical,
        ] {
            assert!(
                (stress / at_critical - 1.0).abs() < 1e-9,
                "{name}: {stress} Pa at γ̇c against τy (1 + 2Cy) = {at_critical} Pa"
            );
        }
        series.push(Series {
            label: format!("{name}: η(γ̇) γ̇, γ̇c = {critical:.3e} 1/s"),
            points: curve,
            style: Style::Line,
        });
        series.push(Series {
            label: format!("{name}: τy + ηp γ̇"),
            points: line,
            style: Style::Dashed,
        });
    }
    save_csv(
        "rheology-flow-curves.csv",
        "material(0 slurry, 1 ground),shear_rate_per_s,stress_pa",
        &rows,
    );
    save(
        &Plot {
            title: "Flow curves of Table 2 (Bingham bi-viscosity, Eqs. 5–10)".into(),
            x_label: "log10 shear rate (1/s)".into(),
            y_label: "log10 shear stress (Pa)".into(),
            series,
            x_range: Some((-8.0, 4.0)),
            y_range: None,
        },
        "rheology-flow-curves.png",
    );
}
