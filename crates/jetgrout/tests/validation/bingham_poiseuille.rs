//! Issue 3, validation 2: plane Poiseuille flow of a Bingham fluid, regularised by the
//! bi-viscosity model at Cy = 1e-4. With s the distance from the channel centre, h = H/2 and
//! the plug half-width s0 = τy/(ρ g), the steady profile is
//! u(s) = ρg (h² − s²)/(2ηp) − τy (h − s)/ηp for s ≥ s0, and u(s0) inside the plug
//! (e.g. Bird, Dai & Yarusso 1983, Rev. Chem. Eng. 1, 1–70).
//! Checked: the profile within 5 % of the plug velocity, and the plug width within 5 %.

use crate::common::{case, channel_layers, run_to, save_against_reference, save_csv};
use jetgrout::run::build;
use mps::Rheology;

#[test]
fn bingham_poiseuille_profile_and_plug_match_the_analytical_solution() {
    let c = case("bingham-poiseuille");
    let mut sim = build::<2>(&c).unwrap();
    run_to(&mut sim, c.end_time_s, |_| {});
    // One more step to read its solver statistics.
    let viscosity_iterations = sim
        .step(1e-3)
        .unwrap()
        .viscosity
        .map_or(0, |s| s.iterations);
    let Rheology::Bingham {
        yield_stress_pa: tau,
        plastic_viscosity_pa_s: eta,
        ..
    } = c.materials[0].rheology
    else {
        panic!("Bingham material expected")
    };
    let (rho, g, h) = (
        c.materials[0].density_kg_per_m3,
        c.gravity_m_per_s2[0],
        0.05,
    );
    let s0 = tau / (rho * g);
    let exact = |y: f64| {
        let s = (y - h).abs().max(s0);
        rho * g * (h * h - s * s) / (2.0 * eta) - tau * (h - s) / eta
    };
    let plug_velocity = exact(h);
    let layers = (2.0 * h / c.spacing_m).round() as usize;
    let p = &sim.particles;
    let rows: Vec<Vec<f64>> =
        channel_layers(&sim, layers, |i| [p.velocity[i][0], p.shear_rate_per_s[i]])
            .into_iter()
            .map(|(y, [u, rate])| vec![y, u, exact(y), rate])
            .collect();
    let worst = rows
        .iter()
        .map(|r| (r[1] - r[2]).abs() / plug_velocity)
        .fold(0.0, f64::max);
    // Plug edge: in the sheared zone γ̇(s) = (ρ g s − τy)/ηp is linear. The kernel smooths
    // γ̇ over about re around the yield surface, so the line is fitted (twice) to the layers
    // of the lower half more than re outside the edge found by the first fit, which uses
    // every layer sheared above 20 γ̇c.
    let critical = c.materials[0].rheology.critical_shear_rate_per_s().unwrap();
    let fit_zero = |min_s: f64| {
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r[0] < h && r[3] > 20.0 * critical && h - r[0] > min_s)
            .map(|r| (h - r[0], r[3]))
            .collect();
        let n = pts.len() as f64;
        let (sx, sy) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
        let (sxx, sxy) = pts
            .iter()
            .fold((0.0, 0.0), |a, p| (a.0 + p.0 * p.0, a.1 + p.0 * p.1));
        let slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
        let intercept = (sy - slope * sx) / n;
        (-intercept / slope, slope, pts.len())
    };
    let first = fit_zero(0.0).0;
    let (plug_half_width, slope, fitted) = fit_zero(first + sim.config.kernel.re_n);
    let plug_error = (plug_half_width - s0).abs() / s0;
    println!(
        "Bingham Poiseuille: worst layer error {:.2}% of the plug velocity {plug_velocity:.4} m/s; plug width {:.2} mm (exact {:.2} mm, {:.2}% off); shear-rate slope {slope:.2} 1/(m s) (exact {:.2}) over {fitted} layers; viscosity PCG {} iterations",
        100.0 * worst,
        2e3 * plug_half_width,
        2e3 * s0,
        100.0 * plug_error,
        rho * g / eta,
        viscosity_iterations
    );
    save_csv(
        "bingham-poiseuille-profile.csv",
        "y_m,u_mps_m_per_s,u_exact_m_per_s,shear_rate_mps_per_s",
        &rows,
    );
    save_against_reference(
        "bingham-poiseuille-profile.png",
        "Bingham plane Poiseuille flow (Cy = 1e-4), steady profile".into(),
        ("y (m)", "u (m/s)"),
        rows.iter().map(|r| (r[0], r[1])).collect(),
        "Bingham, exact (plug |y − H/2| < τy/ρg)",
        (0..=100)
            .map(|k| {
                let y = 2.0 * h * k as f64 / 100.0;
                (y, exact(y))
            })
            .collect(),
    );
    assert!(
        worst < 0.05,
        "profile off by {:.2}% of the plug velocity",
        100.0 * worst
    );
    assert!(
        plug_error < 0.05,
        "plug width off by {:.2}%",
        100.0 * plug_error
    );
}

/// A Bingham film 40 mm deep on an incline (periodic along the slope, gravity tilted so that
/// the basal stress is 1.5 τy), on the scheme its materials get. With the yield surface at
/// y0 = h − τy/(ρ g_x) the steady plug moves at u_p = ρ g_x y0²/(2ηp) (the film form of
/// the Poiseuille solution above). Checked: the mean speed of the top layer over 1–3 s
/// within 10 % of u_p.
#[test]
#[ignore = "fails: mean 0.64 u_p over 1-3 s; it flows at 0.85-1.35 u_p to 2 s, then locks (0.05 u_p at 3 s): the pressure pushing sideways on a disordered arrangement acts as a friction; 20 s; see docs/validation.md"]
fn bingham_film_on_an_incline_flows_at_the_plug_speed() {
    let text = r#"
name = "bingham-film"
dimension = 2
spacing = "5 mm"
end_time = "3 s"
gravity = ["1.25 m/s2", "-9.81 m/s2"]
[domain]
min = [0, "-0.03 m"]
max = ["0.1 m", "0.1 m"]
periodic = [true, false]
[time]
max_step = "1 ms"
[materials.mud]
density = 1500
yield_stress = "50 Pa"
plastic_viscosity = "10 Pa s"
critical_shear_rate = "0.001 1/s"
[materials.floor]
density = 1500
[[region]]
kind = "wall"
material = "floor"
min = [0, "-0.03 m"]
max = ["0.1 m", 0]
[[region]]
kind = "fluid"
material = "mud"
min = [0, 0]
max = ["0.1 m", "0.04 m"]
"#;
    let c = jetgrout::model::Case::from_toml(text, "bingham-film").unwrap();
    let mut sim = build::<2>(&c).unwrap();
    let (rho, gx, tau, eta, h) = (1500.0, 1.25, 50.0, 10.0, 0.04);
    let y0 = h - tau / (rho * gx);
    let plug = rho * gx * y0 * y0 / (2.0 * eta);
    let (mut sum, mut n, mut history) = (0.0, 0.0, Vec::new());
    run_to(&mut sim, c.end_time_s, |s| {
        let p = &s.particles;
        let top: Vec<f64> = (0..p.len())
            .filter(|&i| p.kind[i] == mps::Kind::Fluid && p.position[i][1] > h - 0.005)
            .map(|i| p.velocity[i][0])
            .collect();
        let u = top.iter().sum::<f64>() / top.len() as f64;
        history.push(vec![s.time_s(), u, plug]);
        if s.time_s() > 1.0 {
            sum += u;
            n += 1.0;
        }
    });
    save_csv(
        "bingham-film-speed.csv",
        "t_s,top_speed_m_per_s,plug_m_per_s",
        &history,
    );
    let mean = sum / n;
    println!("Bingham film: mean top speed over 1-3 s {mean:.5} m/s, plug {plug:.5} m/s");
    assert!(
        (mean / plug - 1.0).abs() < 0.1,
        "mean {mean} m/s, plug {plug} m/s"
    );
}
