//! Validation 4: plane Poiseuille flow in a periodic channel driven by a body force. The
//! steady profile u(y) = g y (H − y)/(2ν) is matched within 5% of its peak.

mod common;

use common::{case, run_to, save, save_csv};
use jetgrout::plots::{Plot, Series, Style};
use jetgrout::run::build;
use mps::Kind;

#[test]
fn poiseuille_profile_matches_parabola() {
    let c = case("poiseuille");
    let mut sim = build::<2>(&c).unwrap();
    run_to(&mut sim, c.end_time_s, |_| {});
    let (h, g) = (0.1, c.gravity_m_per_s2[0]);
    let nu = c.materials[0].rheology.rigid_viscosity_pa_s() / c.materials[0].density_kg_per_m3;
    let exact = |y: f64| g * y * (h - y) / (2.0 * nu);
    let peak = exact(0.5 * h);
    let p = &sim.particles;
    let l0 = c.spacing_m;
    let layers = (h / l0).round() as usize;
    let mut sums = vec![(0.0, 0usize); layers];
    for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid) {
        let k = ((p.position[i][1] / l0).floor().max(0.0) as usize).min(layers - 1);
        sums[k].0 += p.velocity[i][0];
        sums[k].1 += 1;
    }
    let rows: Vec<Vec<f64>> = sums
        .iter()
        .enumerate()
        .filter(|(_, s)| s.1 > 0)
        .map(|(k, s)| {
            let y = (k as f64 + 0.5) * l0;
            vec![y, s.0 / s.1 as f64, exact(y)]
        })
        .collect();
    let worst = rows
        .iter()
        .map(|r| (r[1] - r[2]).abs() / peak)
        .fold(0.0, f64::max);
    println!(
        "Poiseuille: worst layer error {:.2}% of the peak velocity {peak:.4} m/s",
        100.0 * worst
    );
    save_csv(
        "poiseuille-profile.csv",
        "y_m,u_mps_m_per_s,u_exact_m_per_s",
        &rows,
    );
    save(
        &Plot {
            title: "Plane Poiseuille flow, steady profile".into(),
            x_label: "y (m)".into(),
            y_label: "u (m/s)".into(),
            series: vec![
                Series {
                    label: "MPS, layer mean".into(),
                    points: rows.iter().map(|r| (r[0], r[1])).collect(),
                    style: Style::Markers,
                },
                Series {
                    label: "g y (H − y) / (2ν)".into(),
                    points: (0..=50)
                        .map(|k| {
                            let y = h * k as f64 / 50.0;
                            (y, exact(y))
                        })
                        .collect(),
                    style: Style::Line,
                },
            ],
            x_range: None,
            y_range: None,
        },
        "poiseuille-profile.png",
    );
    assert!(worst < 0.05, "profile off by {:.2}% of peak", 100.0 * worst);
}
