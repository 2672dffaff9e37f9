//! The reports of the virtual compression test (`uct`), the reverse fit (`fit`) and the
//! sensitivity sweep (`sweep`): the curves, qu, the fit's history, the sweep's table beside
//! the paper's Table 3 where the sweep is the paper's.

use crate::fit::{FitResult, SweepRow};
use crate::guideline::SoilParameters;
use crate::html::{Chart, Page, sig};
use crate::uct::{CurvePoint, UctResult, UctSettings};

/// The paper's Table 3: the sweep of the critical shear rate (through ηp) at τy = 50 kPa,
/// Cy = 1e-4 (l0 0.5 mm, initial step 0.05 s): ηp (Pa·s), γ̇c (1/s), output strength (kPa),
/// strain (%).
const TABLE_3: [(f64, f64, f64, f64); 5] = [
    (23_810.0, 2.0 * 0.00021, 87.1, 1.215),
    (22_730.0, 2.0 * 0.00022, 84.67, 1.23),
    (26_315.0, 2.0 * 0.00019, 92.79, 1.182),
    (27_780.0, 2.0 * 0.00018, 96.2, 1.163),
    (28_250.0, 2.0 * 0.000177, 97.29, 1.158),
];

/// What every soil report states about how it was made.
pub struct Made<'a> {
    pub settings: &'a UctSettings,
    pub wall_s: f64,
    pub command: &'a str,
}

fn curve(c: &[CurvePoint]) -> Vec<(f64, f64)> {
    c.iter().map(CurvePoint::percent_kpa).collect()
}

fn parameters(p: &mut Page, s: &SoilParameters) {
    p.facts(&[
        ("yield value τy", format!("{} Pa", sig(s.yield_value_pa, 5))),
        (
            "plastic viscosity ηp",
            format!("{} Pa·s", sig(s.plastic_viscosity_pa_s, 5)),
        ),
        ("yield parameter Cy", sig(s.yield_parameter, 3)),
        (
            "critical shear rate γ̇c (Eq. 8)",
            format!("{} 1/s", sig(s.critical_shear_rate_per_s, 4)),
        ),
        (
            "rigid viscosity η0",
            format!("{} Pa·s", sig(s.rigid_viscosity_pa_s, 4)),
        ),
    ]);
}

fn made(p: &mut Page, m: &Made) {
    p.heading("How it was made");
    let s = m.settings;
    p.facts(&[
        ("command", m.command.to_string()),
        (
            "specimen",
            format!(
                "{}D, {} mm across, {} mm high",
                s.dimension,
                sig(s.diameter_m * 1e3, 4),
                sig(s.height_m * 1e3, 4)
            ),
        ),
        (
            "particle spacing",
            format!("{} mm", sig(s.spacing_m * 1e3, 4)),
        ),
        (
            "strain rate",
            format!("{} 1/s", sig(s.strain_rate_per_s, 4)),
        ),
        (
            "strain per step, largest strain",
            format!(
                "{} %, {} %",
                sig(100.0 * s.strain_per_step, 3),
                sig(100.0 * s.max_strain, 3)
            ),
        ),
        ("wall time", format!("{:.1} s", m.wall_s)),
        ("jetgrout version", env!("CARGO_PKG_VERSION").into()),
    ]);
}

/// The page of one compression test.
pub fn uct_page(params: &SoilParameters, r: &UctResult, homogeneous_pa: f64, m: &Made) -> String {
    let mut p = Page::new(
        "jetgrout: virtual unconfined compression test",
        "JIS A 1216 on a Bingham bi-viscosity specimen: the stress–strain curve and qu",
    );
    p.cards(&[
        (
            "qu (peak stress)",
            format!("{} kPa", sig(r.peak_stress_pa / 1e3, 4)),
            "",
        ),
        (
            "strain at the peak",
            format!("{} %", sig(100.0 * r.strain_at_peak, 3)),
            "",
        ),
        (
            "homogeneous-compression reference",
            format!("{} kPa", sig(homogeneous_pa / 1e3, 4)),
            "",
        ),
        ("stopped", format!("{:?}", r.stop), ""),
    ]);
    p.heading("The soil");
    parameters(&mut p, params);
    p.heading("The curve");
    p.chart(
        &Chart::new("Stress against strain", "strain (%)", "stress (kPa)")
            .series("jetgrout", curve(&r.curve)),
    );
    p.facts(&[
        (
            "particles (in the specimen)",
            format!("{} ({})", r.particles, r.specimen_particles),
        ),
        ("steps", r.steps.to_string()),
        (
            "viscosity iterations, mean / max",
            format!(
                "{:.1} / {}",
                r.mean_viscosity_iterations, r.max_viscosity_iterations
            ),
        ),
        (
            "PPE iterations, mean / max",
            format!(
                "{:.1} / {}",
                r.mean_pressure_iterations, r.max_pressure_iterations
            ),
        ),
    ]);
    made(&mut p, m);
    p.html()
}

/// The page of a reverse fit to `target_pa`.
pub fn fit_page(r: &FitResult, m: &Made) -> String {
    let target = r.target_qu_pa;
    let mut p = Page::new(
        "jetgrout: reverse fit of the soil to qu",
        "The yield value (ηp following Eq. 8) whose virtual compression test gives the target strength",
    );
    let off = 100.0 * (r.simulated_qu_pa / target - 1.0);
    p.cards(&[
        ("target qu", format!("{} kPa", sig(target / 1e3, 4)), ""),
        (
            "simulated qu",
            format!("{} kPa ({off:+.2} %)", sig(r.simulated_qu_pa / 1e3, 4)),
            "",
        ),
        (
            "fitted τy",
            format!("{} Pa", sig(r.fitted.yield_value_pa, 5)),
            "",
        ),
        ("tests", r.iterations.len().to_string(), ""),
    ]);
    p.heading("The fitted soil");
    parameters(&mut p, &r.fitted);
    p.heading("The fit's history");
    let rows: Vec<Vec<String>> = r
        .iterations
        .iter()
        .enumerate()
        .map(|(k, it)| {
            vec![
                (k + 1).to_string(),
                sig(it.parameters.yield_value_pa, 6),
                sig(it.parameters.plastic_viscosity_pa_s, 6),
                sig(it.simulated_qu_pa / 1e3, 5),
                sig(100.0 * (it.simulated_qu_pa / target - 1.0), 3),
                sig(100.0 * it.strain_at_peak, 4),
            ]
        })
        .collect();
    p.table(
        &[
            "test",
            "τy (Pa)",
            "ηp (Pa·s)",
            "qu (kPa)",
            "off target (%)",
            "strain at peak (%)",
        ],
        &rows,
    );
    let history: Vec<(f64, f64)> = r
        .iterations
        .iter()
        .enumerate()
        .map(|(k, it)| ((k + 1) as f64, it.simulated_qu_pa / 1e3))
        .collect();
    let n = history.len() as f64;
    let mut chart = Chart::new("Simulated qu by test", "test", "qu (kPa)")
        .series("simulated", history)
        .series(
            "target",
            vec![(1.0, target / 1e3), (n.max(1.0), target / 1e3)],
        );
    chart.points = true;
    p.chart(&chart);
    let mut curves = Chart::new("The tests' curves", "strain (%)", "stress (kPa)");
    for (k, it) in r.iterations.iter().enumerate() {
        curves = curves.series(
            &format!("{}: τy {} Pa", k + 1, sig(it.parameters.yield_value_pa, 5)),
            curve(&it.curve),
        );
    }
    p.chart(&curves);
    made(&mut p, m);
    p.html()
}

/// Whether a sweep is the paper's (Table 3): τy 50 kPa, Cy 1e-4.
fn is_table_3(rows: &[SweepRow]) -> bool {
    rows.iter().all(|r| {
        (r.parameters.yield_value_pa - 50_000.0).abs() < 1e-6
            && (r.parameters.yield_parameter - 1e-4).abs() < 1e-12
    })
}

/// The page of a sensitivity sweep of `parameter`.
pub fn sweep_page(parameter: &str, rows: &[SweepRow], m: &Made) -> String {
    let mut p = Page::new(
        &format!("jetgrout: sensitivity sweep of the {parameter}"),
        "One virtual compression test a value, the other parameters held",
    );
    p.heading("The sweep");
    let table: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let s = &r.parameters;
            vec![
                sig(s.yield_value_pa, 5),
                sig(s.yield_parameter, 3),
                sig(s.plastic_viscosity_pa_s, 5),
                sig(s.critical_shear_rate_per_s, 4),
                sig(r.simulated_qu_pa / 1e3, 4),
                sig(100.0 * r.strain_at_peak, 4),
            ]
        })
        .collect();
    let header = [
        "τy (Pa)",
        "Cy",
        "ηp (Pa·s)",
        "γ̇c (1/s)",
        "output strength (kPa)",
        "strain (%)",
    ];
    p.table(&header, &table);
    let mut qu = Chart::new("Output strength against γ̇c", "γ̇c (1/s)", "qu (kPa)").series(
        "jetgrout",
        rows.iter()
            .map(|r| {
                (
                    r.parameters.critical_shear_rate_per_s,
                    r.simulated_qu_pa / 1e3,
                )
            })
            .collect(),
    );
    if is_table_3(rows) {
        p.subheading("The paper's Table 3 (τy 50 kPa, Cy 1e-4)");
        let paper: Vec<Vec<String>> = TABLE_3
            .iter()
            .map(|(eta, rate, q, strain)| {
                vec![sig(*eta, 5), sig(*rate, 4), sig(*q, 4), sig(*strain, 4)]
            })
            .collect();
        p.table(
            &[
                "ηp (Pa·s)",
                "γ̇c (1/s)",
                "output strength (kPa)",
                "strain (%)",
            ],
            &paper,
        );
        qu = qu.series(
            "the paper (Table 3)",
            TABLE_3.iter().map(|t| (t.1, t.2)).collect(),
        );
    }
    qu.points = true;
    p.chart(&qu);
    let mut curves = Chart::new("The curves", "strain (%)", "stress (kPa)");
    for r in rows {
        let label = format!(
            "ηp {} Pa·s, γ̇c {} 1/s",
            sig(r.parameters.plastic_viscosity_pa_s, 5),
            sig(r.parameters.critical_shear_rate_per_s, 3)
        );
        curves = curves.series(&label, curve(&r.curve));
    }
    p.chart(&curves);
    made(&mut p, m);
    p.html()
}
