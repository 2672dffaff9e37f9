//! Validation 4: plane Poiseuille flow in a periodic channel driven by a body force. The
//! steady profile u(y) = g y (H − y)/(2ν) is matched within 5% of its peak.

use crate::common::{case, channel_layers, run_to, save_against_reference, save_csv};
use jetgrout::run::build;

#[test]
fn poiseuille_profile_matches_parabola() {
    let c = case("poiseuille");
    let mut sim = build::<2>(&c).unwrap();
    run_to(&mut sim, c.end_time_s, |_| {});
    let (h, g) = (0.1, c.gravity_m_per_s2[0]);
    let nu = c.materials[0].rheology.rigid_viscosity_pa_s() / c.materials[0].density_kg_per_m3;
    let exact = |y: f64| g * y * (h - y) / (2.0 * nu);
    let peak = exact(0.5 * h);
    let layers = (h / c.spacing_m).round() as usize;
    let p = &sim.particles;
    let rows: Vec<Vec<f64>> = channel_layers(&sim, layers, |i| [p.velocity[i][0]])
        .into_iter()
        .map(|(y, [u])| vec![y, u, exact(y)])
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
    save_against_reference(
        "poiseuille-profile.png",
        "Plane Poiseuille flow, steady profile".into(),
        ("y (m)", "u (m/s)"),
        rows.iter().map(|r| (r[0], r[1])).collect(),
        "g y (H − y) / (2ν)",
        (0..=50)
            .map(|k| {
                let y = h * k as f64 / 50.0;
                (y, exact(y))
            })
            .collect(),
    );
    assert!(worst < 0.05, "profile off by {:.2}% of peak", 100.0 * worst);
}
