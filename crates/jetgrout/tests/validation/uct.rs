//! Verification of the virtual unconfined compression test (docs/verification-uct.md).
//!
//! References: the analytical stress of a homogeneous incompressible compression, 4ηε̇ in
//! plane strain and 3ηε̇ for a cylinder; the paper's Tables 3 and 4 and its five soils.

use crate::common::{save, save_csv};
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

/// The paper's five soils (kPa values of its Table 4).
const FIVE_SOILS_PA: [f64; 5] = [25.8e3, 39.5e3, 61.55e3, 100e3, 366.19e3];
/// The fitted yield value against the guideline's qu/2: measured 3.8–6.7 % below it for the
/// five soils (2026-12-17, docs/verification-uct.md), bar 8 %.
const BAR_FITTED_YIELD_VALUE: f64 = 0.08;

/// One soil's test with the guideline's parameters: target qu, peak stress, strain at peak,
/// and the curve as (strain, stress) pairs.
struct GuidelineRun {
    qu_pa: f64,
    peak_pa: f64,
    strain_at_peak: f64,
    curve: Vec<(f64, f64)>,
}

/// Writes the five soils' table and curves for `dimension`; returns the worst
/// |simulated/target − 1|.
fn report_five_soils(dimension: usize, runs: &[GuidelineRun]) -> f64 {
    let mut rows = Vec::new();
    let mut series = Vec::new();
    let mut worst: f64 = 0.0;
    for r in runs {
        let ratio = r.peak_pa / r.qu_pa;
        println!(
            "{dimension}D qu {:.2} kPa: simulated {:.2} kPa ({:.3} qu) at {:.3} % strain",
            r.qu_pa / 1e3,
            r.peak_pa / 1e3,
            ratio,
            100.0 * r.strain_at_peak
        );
        rows.push(vec![
            r.qu_pa / 1e3,
            r.peak_pa / 1e3,
            100.0 * r.strain_at_peak,
        ]);
        series.push(Series {
            label: format!("qu {:.1} kPa", r.qu_pa / 1e3),
            points: r
                .curve
                .iter()
                .map(|(e, s)| (100.0 * e, s / r.qu_pa))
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
    let s = UctSettings {
        dimension: 2,
        spacing_m: 0.00125,
        ..UctSettings::default()
    };
    let runs: Vec<GuidelineRun> = FIVE_SOILS_PA
        .iter()
        .map(|&qu| {
            let r = uct::run(&uct::guideline_soil(qu).unwrap(), &s, |_, _| {}).unwrap();
            GuidelineRun {
                qu_pa: qu,
                peak_pa: r.peak_stress_pa,
                strain_at_peak: r.strain_at_peak,
                curve: r.curve.iter().map(|c| (c.strain, c.stress_pa)).collect(),
            }
        })
        .collect();
    let worst = report_five_soils(2, &runs);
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

/// For each of the paper's five soils (50 × 100 mm cylinder at the default 5 mm) the
/// guideline's parameters, the fit's first evaluation, give qu within 10 %; the fit reaches
/// 1 % of the target and records its history; and its fitted law, run again (the weakest
/// soil, the one the fit moves most), gives the reported strength to the bit.
#[test]
fn guideline_within_ten_percent_and_fit_within_one_percent() {
    let s = UctSettings::default();
    let mut rows = Vec::new();
    let mut guideline_runs = Vec::new();
    let mut worst_tau: f64 = 0.0;
    for (k, qu) in FIVE_SOILS_PA.into_iter().enumerate() {
        let r = fit::fit(
            qu,
            guideline::YIELD_PARAMETER,
            guideline::CRITICAL_SHEAR_RATE_PER_S,
            &s,
            |_| {},
        )
        .unwrap();
        let first = &r.iterations[0];
        assert_eq!(first.parameters.yield_value_pa, qu / 2.0);
        guideline_runs.push(GuidelineRun {
            qu_pa: qu,
            peak_pa: first.simulated_qu_pa,
            strain_at_peak: first.strain_at_peak,
            curve: first
                .curve
                .iter()
                .map(|c| (c.strain, c.stress_pa))
                .collect(),
        });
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
        if k == 0 {
            let again = uct::run(&r.fitted.rheology(), &s, |_, _| {}).unwrap();
            assert_eq!(again.peak_stress_pa, r.simulated_qu_pa);
            // qu is the largest stress of the curve the test writes, at its strain.
            let top = again
                .curve
                .iter()
                .max_by(|a, b| a.stress_pa.total_cmp(&b.stress_pa))
                .unwrap();
            assert_eq!(
                (top.stress_pa, top.strain),
                (again.peak_stress_pa, again.strain_at_peak)
            );
        }
        let tau_ratio = r.fitted.yield_value_pa / (qu / 2.0);
        worst_tau = worst_tau.max((tau_ratio - 1.0).abs());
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
    println!(
        "fitted τy within {:.2} % of the guideline's qu/2",
        100.0 * worst_tau
    );
    assert!(
        worst_tau <= BAR_FITTED_YIELD_VALUE,
        "fitted τy off qu/2 by {:.2} %",
        100.0 * worst_tau
    );
    let worst = report_five_soils(3, &guideline_runs);
    assert!(
        worst < 0.10,
        "guideline: worst soil off by {:.1} %",
        100.0 * worst
    );
}

/// Issue 19: the compression test at 5 mm (3D, qu = 60 kPa) on the multigrid viscosity
/// solve, which keeps the rigid motions: fewer than 15 iterations a step on average
/// (measured 13.0; Jacobi 27.2), and the stress–strain curve of the Jacobi solve within
/// 1e-6 of its peak (measured 1.3e-7; both solves to 1e-8).
#[test]
fn multigrid_viscosity_keeps_the_curve_in_fewer_than_15_iterations() {
    let soil = uct::guideline_soil(60e3).unwrap();
    let jacobi = uct::run(&soil, &UctSettings::default(), |_, _| {}).unwrap();
    let s = UctSettings {
        viscosity_preconditioner: mps::solve::Preconditioner::Multigrid,
        ..UctSettings::default()
    };
    let multigrid = uct::run(&soil, &s, |_, _| {}).unwrap();
    let worst = jacobi
        .curve
        .iter()
        .zip(&multigrid.curve)
        .map(|(a, b)| (a.stress_pa - b.stress_pa).abs())
        .fold(0.0, f64::max);
    println!(
        "viscosity iterations a step: multigrid {:.1}, Jacobi {:.1}; largest curve difference {:.2e} of the peak",
        multigrid.mean_viscosity_iterations,
        jacobi.mean_viscosity_iterations,
        worst / jacobi.peak_stress_pa
    );
    assert_eq!(jacobi.curve.len(), multigrid.curve.len());
    assert!(multigrid.mean_viscosity_iterations < 15.0);
    assert!(worst < 1e-6 * jacobi.peak_stress_pa, "{worst} Pa");
}
