//! Verification of the virtual unconfined compression test (docs/verification-uct.md).
//!
//! References: the analytical stress of a homogeneous incompressible compression, 4ηε̇ in
//! plane strain and 3ηε̇ for a cylinder; the paper's Tables 3 and 4 and its five soils.

mod common;

use common::{save, save_csv};
use jetgrout::fit::{self, SweepParameter};
use jetgrout::guideline::{self, SoilParameters};
use jetgrout::plots::{Plot, Series, Style};
use jetgrout::uct::{self, UctSettings};
use mps::{Rheology, ShearRateInvariant};

/// Compresses a Newtonian block of the ground's rigid viscosity to 2 % strain at spacing
/// `spacing_m`; returns the final stress over the analytical 4ηε̇ (plane strain) or 3ηε̇
/// (cylinder) at the current rate, and the platens' load difference over the specimen's
/// weight.
fn newtonian_block(dimension: usize, spacing_m: f64) -> (f64, f64) {
    let law = Rheology::Newtonian {
        viscosity_pa_s: 7e7,
    };
    let s = UctSettings {
        dimension,
        max_strain: 0.02,
        spacing_m,
        ..UctSettings::default()
    };
    let r = uct::run(&law, &s, |_, _| {}).unwrap();
    let last = r.curve.last().unwrap();
    let rate = s.strain_rate_per_s / (1.0 - last.strain);
    let analytical = uct::homogeneous_stress_pa(&law, rate, dimension, ShearRateInvariant::Tresca);
    let volume = r.specimen_particles as f64 * s.spacing_m.powi(dimension as i32);
    let weight = s.density_kg_per_m3 * 9.81 * volume / s.nominal_area_m2();
    let balance = (last.bottom_stress_pa - last.stress_pa) / weight;
    println!(
        "Newtonian 7e7 Pa·s, {dimension}D, {} mm: {:.2} kPa against {:.2} kPa ({:.3}); bottom − top = {:.3} kPa against ρgH = {:.3} kPa",
        spacing_m * 1e3,
        last.stress_pa / 1e3,
        analytical / 1e3,
        last.stress_pa / analytical,
        (last.bottom_stress_pa - last.stress_pa) / 1e3,
        weight / 1e3,
    );
    (last.stress_pa / analytical, balance)
}

/// Plane strain: the load is the analytical 4ηε̇ within 5 % (no-slip platens add a little),
/// and the two platens' loads differ by the specimen's weight within 10 %.
#[test]
fn newtonian_block_carries_the_analytical_stress_plane_strain() {
    let (ratio, balance) = newtonian_block(2, 0.005);
    assert!((ratio - 1.0).abs() < 0.05, "stress ratio {ratio:.3}");
    assert!((balance - 1.0).abs() < 0.10, "force balance {balance:.3}");
}

/// Cylinder: the load converges to the analytical 3ηε̇. At 2.5 mm (20 particles across) it
/// is within 5 %, and closer than at the default 5 mm; the platens balance the weight.
#[test]
fn newtonian_block_carries_the_analytical_stress_cylinder() {
    let (coarse, _) = newtonian_block(3, 0.005);
    let (fine, balance) = newtonian_block(3, 0.0025);
    assert!((balance - 1.0).abs() < 0.10, "force balance {balance:.3}");
    assert!(
        (fine - 1.0).abs() < 0.05,
        "stress ratio {fine:.3} at 2.5 mm"
    );
    assert!(
        (fine - 1.0).abs() < (coarse - 1.0).abs(),
        "no convergence: {coarse:.3} at 5 mm, {fine:.3} at 2.5 mm"
    );
}

/// Runs the five soils of the paper with the guideline's parameters in `dimension` at
/// `spacing_m`; returns the worst |simulated/target − 1| and writes the table and the curves.
fn five_soils(dimension: usize, spacing_m: f64) -> f64 {
    let soils = [25.8e3, 39.5e3, 61.55e3, 100e3, 366.19e3];
    let mut rows = Vec::new();
    let mut series = Vec::new();
    let mut worst: f64 = 0.0;
    for &qu in &soils {
        let law = uct::guideline_soil(qu).unwrap();
        let s = UctSettings {
            dimension,
            spacing_m,
            ..UctSettings::default()
        };
        let r = uct::run(&law, &s, |_, _| {}).unwrap();
        let ratio = r.peak_stress_pa / qu;
        println!(
            "{dimension}D qu {:.2} kPa: simulated {:.2} kPa ({:.3} qu) at {:.3} % strain",
            qu / 1e3,
            r.peak_stress_pa / 1e3,
            ratio,
            100.0 * r.strain_at_peak
        );
        rows.push(vec![
            qu / 1e3,
            r.peak_stress_pa / 1e3,
            100.0 * r.strain_at_peak,
        ]);
        series.push(Series {
            label: format!("qu {:.1} kPa", qu / 1e3),
            points: r
                .curve
                .iter()
                .map(|c| (100.0 * c.strain, c.stress_pa / qu))
                .collect(),
            style: Style::Line,
        });
        worst = worst.max((ratio - 1.0).abs());
    }
    save_csv(
        &format!("uct-five-soils-{dimension}d.csv"),
        "target_qu_kpa,simulated_qu_kpa,strain_at_peak_percent",
        &rows,
    );
    let shape = if dimension == 3 {
        "cylinder"
    } else {
        "plane strain"
    };
    save(
        &Plot {
            title: format!("virtual UCT ({shape}), guideline parameters"),
            x_label: "axial strain (%)".into(),
            y_label: "stress / target qu".into(),
            series,
            x_range: None,
            y_range: Some((0.0, 1.2)),
        },
        &format!("uct-five-soils-{dimension}d.png"),
    );
    worst
}

/// The five soils of the paper, plane strain: within 10 % of the target. Plane strain is
/// cheap, so it runs at 1.25 mm (40 particles across): at 5 mm the weakest soil carries
/// 0.899 qu, at 1.25 mm 0.912 (docs/verification-uct.md).
#[test]
fn five_soils_with_the_guideline_plane_strain() {
    let worst = five_soils(2, 0.00125);
    assert!(worst < 0.10, "worst soil off by {:.1} %", 100.0 * worst);
}

/// The five soils of the paper, 50 × 100 mm cylinder at the default 5 mm: within 10 % of
/// the target.
#[test]
fn five_soils_with_the_guideline_cylinder() {
    let worst = five_soils(3, 0.005);
    assert!(worst < 0.10, "worst soil off by {:.1} %", 100.0 * worst);
}

/// Table 3's trend at τy = 50 kPa: a higher plastic viscosity (lower γ̇c) gives a higher
/// strength, as long as the specimen is on its rigid branch.
#[test]
fn table_3_trend_higher_viscosity_higher_strength() {
    let base = SoilParameters::from_qu(100e3, 1e-4, guideline::CRITICAL_SHEAR_RATE_PER_S).unwrap();
    let rates = [
        2.0 * 0.00022,
        2.0 * 0.00021,
        2.0 * 0.00019,
        2.0 * 0.00018,
        2.0 * 0.000177,
    ];
    let s = UctSettings {
        max_strain: 0.03,
        ..UctSettings::default()
    };
    let rows = fit::sweep(&base, SweepParameter::CriticalShearRate, &rates, &s).unwrap();
    let paper = [84.67, 87.1, 92.79, 96.2, 97.29];
    let mut table = Vec::new();
    for (r, p) in rows.iter().zip(paper) {
        println!(
            "ηp {:.0} Pa·s, γ̇c {:.3e}: {:.2} kPa at {:.3} % (paper {p} kPa)",
            r.parameters.plastic_viscosity_pa_s,
            r.parameters.critical_shear_rate_per_s,
            r.simulated_qu_pa / 1e3,
            100.0 * r.strain_at_peak
        );
        table.push(vec![
            r.parameters.plastic_viscosity_pa_s,
            r.parameters.critical_shear_rate_per_s,
            r.simulated_qu_pa / 1e3,
            100.0 * r.strain_at_peak,
            p,
        ]);
    }
    save_csv(
        "uct-table3-sweep.csv",
        "plastic_viscosity_pa_s,critical_shear_rate_per_s,simulated_qu_kpa,strain_at_peak_percent,paper_kpa",
        &table,
    );
    for w in rows.windows(2) {
        assert!(
            w[1].simulated_qu_pa > w[0].simulated_qu_pa,
            "strength fell from {:.2} to {:.2} kPa as ηp rose",
            w[0].simulated_qu_pa / 1e3,
            w[1].simulated_qu_pa / 1e3
        );
    }
}

/// For each of the paper's five soils (default cylinder) the fit reaches 1 % of the target,
/// records its history, and its fitted law, run again, gives the reported strength.
#[test]
fn fit_reaches_one_percent() {
    let s = UctSettings::default();
    let mut rows = Vec::new();
    for qu in [25.8e3, 39.5e3, 61.55e3, 100e3, 366.19e3] {
        let r = fit::fit(
            qu,
            guideline::YIELD_PARAMETER,
            guideline::CRITICAL_SHEAR_RATE_PER_S,
            &s,
            |_| {},
        )
        .unwrap();
        let again = uct::run(&r.fitted.rheology(), &s, |_, _| {}).unwrap();
        println!(
            "fit {:.2} kPa: τy {:.1} Pa ({:.3} qu/2), ηp {:.1} Pa·s → {:.3} kPa in {} simulations",
            qu / 1e3,
            r.fitted.yield_value_pa,
            r.fitted.yield_value_pa / (qu / 2.0),
            r.fitted.plastic_viscosity_pa_s,
            r.simulated_qu_pa / 1e3,
            r.iterations.len()
        );
        assert!((r.simulated_qu_pa / qu - 1.0).abs() <= fit::TOLERANCE);
        assert_eq!(again.peak_stress_pa, r.simulated_qu_pa);
        assert!(!r.iterations.is_empty());
        rows.push(vec![
            qu / 1e3,
            r.fitted.yield_value_pa,
            r.fitted.plastic_viscosity_pa_s,
            r.simulated_qu_pa / 1e3,
            r.iterations.len() as f64,
        ]);
    }
    save_csv(
        "uct-fit-five-soils-3d.csv",
        "target_qu_kpa,fitted_yield_value_pa,fitted_plastic_viscosity_pa_s,simulated_qu_kpa,simulations",
        &rows,
    );
}
